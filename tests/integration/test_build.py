#!/usr/bin/python3
"""BUILD (docs/reconfiguration.md, "Building") through the real processes,
on a shrunk copy of experiments/build-quick.pbtxt (a free block to carry to
a goal slot off the walking axis): the same digest on 1 and on 3 workers,
and after a SIGKILL mid-generation and a resume; the report's best
creature re-evaluated by molecube-sim to the stored fitness bit for bit,
its stage metrics and weld events with it; its replay carrying the goal
slot and the placed blocks of each frame; and molecube-view drawing it,
the slot a green ghost from the start of the motion; and the shipped
examples/builder.pbtxt placing its block in every trial, drawn green."""
import json
import os
import re
import sqlite3
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import (BIN, SOURCE, Run, report_best, run_master_to_end,  # noqa: E402
                             read_png, run_to_completion, sim_json, view_png)


def shrunk_build_quick():
    """experiments/build-quick.pbtxt with CI's budget: a smaller population,
    fewer generations, a shorter motion; its scene, connectors and trials as
    they are."""
    with open(os.path.join(SOURCE, "experiments", "build-quick.pbtxt")) as f:
        text = f.read()
    text = re.sub(r"population_size: \d+", "population_size: 32", text)
    text = re.sub(r"stop \{ generations: \d+ \}", "stop { generations: 3 }", text)
    return re.sub(r"motion_s: \d+", "motion_s: 8", text, count=1)


def green_pixels(rows):
    """The pixels of a frame in the greens of a goal slot's ghost edges and
    a placed block, lit or shaded: as much red as blue. The start marker's
    green is bluer and a weld's is redder, by 10 or more where it is green
    at all. Only the rows above the timeline of weld events (16 pixels from
    the bottom, its captures green ticks)."""
    return sum(1 for row in rows[:len(rows) - 28] for r, g, b in row
               if g > r + 40 and g > b + 40 and abs(r - b) <= 2)


EXPERIMENT = shrunk_build_quick()
BUILD_METRICS = ("blocks_placed", "mean_slot_distance_modules", "blocks_held_at_end",
                 "welds_formed", "stages_completed", "stage_progress")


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

        # Every trial's result names BUILD's parts; the welds it formed are
        # its captures of the block, as its events say.
        with sqlite3.connect(os.path.join(three.run_dir, "run.db")) as db:
            rows = db.execute("SELECT welds, metrics FROM individual_trial "
                              "WHERE status = 'OK'").fetchall()
        self.assertGreater(len(rows), 0)
        reached = 0
        for welds_text, metrics_text in rows:
            welds, metrics = json.loads(welds_text), json.loads(metrics_text)
            for name in BUILD_METRICS:
                self.assertIn(name, metrics)
            captured = [w for w in welds if w["cause"] == "capture" and "block" in w["other"]]
            self.assertEqual(len(captured), metrics["welds_formed"])
            # Held at the end only if some weld caught it.
            self.assertLessEqual(metrics["blocks_held_at_end"], min(1, metrics["welds_formed"]))
            reached += metrics["stages_completed"] >= 1
        self.assertGreater(reached, 0, "no creature of the run ever reached the block")


class CreatureFile(unittest.TestCase):
    def test_molecube_sim_reproduces_the_stored_fitness_and_its_replay_the_scene(self):
        run = Run(EXPERIMENT)
        try:
            summary = run_master_to_end(run)
            best = report_best(run)
            with open(best) as f:
                text = f.read()
            self.assertIn('type: "BUILD"', text)
            self.assertIn("connectors", text)
            result = sim_json(best)
            self.assertEqual(result["task"], "BUILD")
            self.assertEqual(result["fitness"].hex(), summary["best_fitness"].hex())
            with sqlite3.connect(os.path.join(run.run_dir, "run.db")) as db:
                welds, metrics = (json.loads(v) for v in db.execute(
                    "SELECT welds, metrics FROM individual WHERE rank = 0 "
                    "ORDER BY generation DESC LIMIT 1").fetchone())
            self.assertEqual(result["welds"], welds)
            for name in BUILD_METRICS:
                self.assertEqual(result[name], metrics[name], name)

            # The replay: the goal slot, two modules to the right of where
            # the block stood, and each frame's placed blocks.
            replay_path = run.path("replay.json")
            sim_json(best, "--replay-json", replay_path)
            with open(replay_path) as f:
                replay = json.load(f)
            self.assertEqual(replay["fitness"], result["trials"][0]["fitness"])
            slots = replay["scene"]["slots"]
            self.assertEqual(len(slots), 1)
            unit, size = replay["pose_unit_m"], replay["module_size_m"]
            motion = [frame for frame in replay["frames"] if frame["t"] > replay["rest_seconds"]]
            block = motion[0]["boxes"][0]
            self.assertAlmostEqual((slots[0]["pose"][0] - block[0]) * unit, 2 * size, delta=0.002)
            self.assertTrue(all("placed" in frame for frame in replay["frames"]))
            stages = {frame["stage"].split(",")[0] for frame in motion}
            self.assertIn("stage 1 of 4", stages)
            # The viewer draws the slot as a green ghost cube once the
            # motion begins, and nothing green before.
            for at, ghost in ((replay["rest_seconds"] - 1, False), (replay["rest_seconds"] + 1, True)):
                png = run.path(f"best-{at}.png")
                view_png(best, png, at=at)
                greens = green_pixels(read_png(png)[2])
                if ghost:
                    self.assertGreater(greens, 20, f"no ghost slot drawn at {at} s")
                else:
                    self.assertEqual(greens, 0, f"green drawn at {at} s, resting")
        finally:
            run.close()


class Builder(unittest.TestCase):
    """examples/builder.pbtxt, build-quick's champion, as a user watches it."""

    def test_the_shipped_builder_places_its_block_in_every_trial_and_is_drawn_green(self):
        builder = os.path.join(SOURCE, "examples", "builder.pbtxt")
        result = sim_json(builder)
        self.assertTrue(result["matches_stored"], "examples/builder.pbtxt no longer scores its "
                        "stored fitness: evolve build-quick again and copy its best.pbtxt there")
        for trial in result["trials"]:
            self.assertEqual(trial["blocks_placed"], 1, trial)
            self.assertEqual(trial["blocks_held_at_end"], 0, trial)
        run = Run(EXPERIMENT)
        try:
            replay_path = run.path("replay.json")
            sim_json(builder, "--replay-json", replay_path)
            with open(replay_path) as f:
                replay = json.load(f)
            motion = [frame for frame in replay["frames"] if frame["t"] > replay["rest_seconds"]]
            self.assertEqual(motion[0]["placed"], [])
            self.assertEqual(motion[-1]["placed"], [0])
            # Drawn: the slot's ghost at the start of the motion, and the
            # block in it, green, at the end.
            start, end = run.path("start.png"), run.path("end.png")
            view_png(builder, start, at=replay["rest_seconds"] + 1)
            view_png(builder, end, at=motion[-1]["t"])
            ghost, placed = (green_pixels(read_png(png)[2]) for png in (start, end))
            self.assertGreater(ghost, 20)
            self.assertGreater(placed, 1.8 * ghost, "the placed block is not drawn green")
        finally:
            run.close()


if __name__ == "__main__":
    unittest.main()
