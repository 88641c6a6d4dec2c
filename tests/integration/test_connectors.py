#!/usr/bin/python3
"""Connectors and assembly (docs/reconfiguration.md) through the real
processes, on a shrunk copy of experiments/assemble-quick.pbtxt (two copies
of each creature that can find each other and weld): the same digest on 1
and on 3 workers, and after a SIGKILL mid-generation and a resume; the weld
events stored in run.db with every result; and molecube-sim re-evaluating
the best creature to the stored fitness bit for bit, its events included,
its replay carrying the welded faces and the stages, and molecube-view
drawing it; and a run whose scene holds that champion as a partner given
in the config, reproduced the same way."""
import json
import os
import re
import sqlite3
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import (BIN, SOURCE, Run, report_best, run_master_to_end,  # noqa: E402
                             run_to_completion, sim_json, view_png)


def shrunk_assemble_quick():
    """experiments/assemble-quick.pbtxt with CI's budget: a smaller
    population, fewer generations, a shorter motion; its scene, connectors
    and trials as they are."""
    with open(os.path.join(SOURCE, "experiments", "assemble-quick.pbtxt")) as f:
        text = f.read()
    text = re.sub(r"population_size: \d+", "population_size: 32", text)
    text = re.sub(r"stop \{ generations: \d+ \}", "stop { generations: 3 }", text)
    return text.replace("sim {", "sim {\n  motion_s: 8", 1)


EXPERIMENT = shrunk_assemble_quick()


def stored_welds(run_dir, where="rank = 0 ORDER BY generation DESC LIMIT 1"):
    with sqlite3.connect(os.path.join(run_dir, "run.db")) as db:
        row = db.execute(f"SELECT welds, metrics FROM individual WHERE {where}").fetchone()
    return json.loads(row[0]), json.loads(row[1])


class Determinism(unittest.TestCase):
    def test_one_or_three_workers_and_a_kill_and_resume_give_the_same_run(self):
        one = run_to_completion([1], EXPERIMENT)
        three = Run(EXPERIMENT)
        killed = Run(EXPERIMENT)
        try:
            summary = run_master_to_end(three, workers=3)
            self.assertEqual(summary["population_digest"], one["population_digest"])
            self.assertEqual(summary["best_fitness"], one["best_fitness"])

            # Killed for real in the middle of generation 2, with some of its
            # results saved, then resumed: the uninterrupted run.
            killed.run_dir = killed.path("run")
            m = killed.start("session1", [f"{BIN}/molecube-test-master", "--config", killed.config,
                                          "--run-dir", killed.run_dir, "--workers", "2",
                                          "--stop-after-saved", "2"])
            killed.wait_stopped(m)
            m.kill()
            m.wait()
            resumed = run_master_to_end(killed, "--resume")
            self.assertEqual(resumed["population_digest"], one["population_digest"])
        finally:
            three.close()
            killed.close()

        # Every trial's result carries its events; some of the run's
        # creatures weld to their copies, and the counts agree with the events.
        with sqlite3.connect(os.path.join(three.run_dir, "run.db")) as db:
            rows = db.execute("SELECT welds, metrics FROM individual_trial "
                              "WHERE status = 'OK'").fetchall()
        captured = 0
        for welds_text, metrics_text in rows:
            welds, metrics = json.loads(welds_text), json.loads(metrics_text)
            for cause, metric in (("capture", "captures"), ("release", "releases"),
                                  ("break", "breaks")):
                self.assertEqual(sum(w["cause"] == cause for w in welds), metrics[metric])
            self.assertIn("welds_at_end", metrics)
            captured += metrics["pairs_welded_max"] > 0
        self.assertGreater(captured, 0, "no creature of the run ever welded to its copy")


def partner_block(creature):
    """The genome of a creature file as a `partners { ... }` block, by the
    command docs/reconfiguration.md gives."""
    out = subprocess.run(["awk", PARTNER_AWK, creature], capture_output=True, text=True,
                         check=True)
    assert out.stdout.startswith("partners {"), out.stdout
    return out.stdout


# docs/reconfiguration.md, "Partners": the same programs, character for character.
PARTNER_AWK = ('/^genome \\{/{f=1; print "partners {"; next} '
               'f&&/^\\}/{f=0; print "}"; next} f')
PARTNER_SED = ('s/^name: "assemble-quick"/name: "assemble-partner"/; s/copies: 2/copies: 1/; '
               '/^sim {/r partner.txt')


class CreatureFile(unittest.TestCase):
    def test_molecube_sim_reproduces_the_stored_fitness_and_events(self):
        run = Run(EXPERIMENT)
        try:
            summary = run_master_to_end(run)
            best = report_best(run)
            self.partner_run(best)
            with open(best) as f:
                self.assertIn("connectors", f.read())
            result = sim_json(best)
            self.assertEqual(result["fitness"].hex(), summary["best_fitness"].hex())
            welds, metrics = stored_welds(run.run_dir)
            self.assertEqual(result["welds"], welds)
            self.assertEqual(result["captures"], metrics["captures"])
            self.assertEqual(result["welds_at_end"], metrics["welds_at_end"])
            self.assertEqual(result["task"], "ASSEMBLE")
            self.assertIn("pairs_welded_max", result)
            # The replay carries them too, with the scene's two copies, the
            # faces welded in each frame and the task's stage.
            replay_path = run.path("replay.json")
            sim_json(best, "--replay-json", replay_path)
            with open(replay_path) as f:
                replay = json.load(f)
            self.assertEqual(replay["welds"], welds)
            self.assertEqual(replay["motion_seconds"], 8)
            frames = replay["frames"]
            self.assertTrue(all("welded" in frame for frame in frames))
            stages = {frame["stage"].split(":")[0].split(",")[0] for frame in frames
                      if "stage" in frame}
            self.assertIn("approach", stages)
            trial0 = [w for w in welds if w["trial"] == 0]
            if any(w["cause"] == "capture" for w in trial0):
                self.assertIn("welded", stages)
                shown = max(len(frame["welded"]) for frame in frames)
                self.assertGreaterEqual(shown, 2)  # both faces of a weld
                for face in replay["connector_faces"]:
                    self.assertEqual(len(face["corners"]), 12)
                    self.assertTrue("group" in face or "box" in face)
            view_png(best, run.path("best.png"))
        finally:
            run.close()

    def partner_run(self, champion):
        """One copy of each creature beside the champion given in the config,
        by the commands of docs/reconfiguration.md: the partner travels to the
        workers and welds to copies, is stored in best.pbtxt, molecube-sim
        reproduces the stored fitness from that file, and a resume with the
        partner left out is refused."""
        run = Run(EXPERIMENT)
        try:
            partner = run.path("partner.txt")
            with open(partner, "w") as f:
                f.write(partner_block(champion))
            shrunk = run.path("shrunk.pbtxt")
            with open(shrunk, "w") as f:
                # Footprints touching, so that copies of 2 generations reach
                # the partner.
                f.write(EXPERIMENT.replace("population_size: 32", "population_size: 16")
                        .replace("stop { generations: 3 }", "stop { generations: 2 }")
                        .replace("gap_modules: 2 ", "gap_modules: 0 "))
            with_partner = subprocess.run(["sed", PARTNER_SED.replace("partner.txt", partner),
                                           shrunk], capture_output=True, text=True, check=True)
            self.assertIn("copies: 1", with_partner.stdout)
            with open(run.config, "w") as f:
                f.write(with_partner.stdout)
            self.assertEqual(with_partner.stdout.count("partners {"), 1)
            summary = run_master_to_end(run, workers=2)
            best = report_best(run)
            with open(best) as f:
                self.assertIn("partners {", f.read())
            result = sim_json(best)
            self.assertEqual(result["fitness"].hex(), summary["best_fitness"].hex())
            welds, _ = stored_welds(run.run_dir)
            self.assertEqual(result["welds"], welds)

            # Some copy welded to the partner: a capture between a module
            # of the copy (below its module count) and one of the partner.
            with sqlite3.connect(os.path.join(run.run_dir, "run.db")) as db:
                rows = db.execute("SELECT modules, welds FROM individual").fetchall()
            across = sum(1 for modules, text in rows for w in json.loads(text)
                         if w["cause"] == "capture"
                         and (w["latching"]["module"] < modules) != (w["other"]["module"] < modules))
            self.assertGreater(across, 0, "no copy ever welded to the partner")

            # The partners are part of the run's config: with another, no resume.
            with open(run.config, "w") as f:
                f.write(with_partner.stdout.replace("partners {", partner_block(champion)
                                                    + "partners {", 1))
            refused = subprocess.run([f"{BIN}/molecube-master", "--config", run.config,
                                      "--run-dir", run.run_dir, "--resume", "--generations", "3"],
                                     capture_output=True, text=True)
            self.assertNotEqual(refused.returncode, 0)
            self.assertIn("differs from the stored one", refused.stderr)
            self.assertIn("partners", refused.stderr)
        finally:
            run.close()


if __name__ == "__main__":
    unittest.main()
