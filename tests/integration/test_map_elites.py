#!/usr/bin/python3
"""MAP-Elites with real masters and workers (issue 17's "done when"): a run
fills an archive, its summary has the archive's figures, the same seed gives
the same archive on 1 and on 3 workers, `report` writes archive.csv, qd.csv
and the heatmap, the viewer replays a cell's elite, and a master SIGKILLed mid-run (the test-only build stops
itself right after a checkpoint, or mid-batch, and is killed there) resumes to
the archive digest of the uninterrupted run. With --verify-elites a lying
worker is caught before its results enter the archive, which is then the
honest run's, cell for cell."""
import csv
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN, INDIVIDUAL_COLUMNS, Run, serve_with_a_liar, stored  # noqa: E402

QD_EXPERIMENT = """
name: "qd-itest"
seed: 11
algorithm: MAP_ELITES
population_size: 16
min_modules: 3
max_modules: 8
stop { generations: 6 }
map_elites {
  axes { name: "module_count" bins: 6 min: 3 max: 9 }
  axes { name: "longest_limb" bins: 7 min: 1 max: 8 }
}
sim { motion_s: 5 }
"""


def master_argv(run, workers, resume=False, extra=(), program="molecube-master"):
    argv = [f"{BIN}/{program}", "--run-dir", run.run_dir, "--workers", str(workers)]
    argv += ["--resume"] if resume else ["--config", run.config]
    return argv + list(extra)


def finished_run(workers):
    run = Run(QD_EXPERIMENT)
    run.run_dir = run.path("run")
    m = run.start("master", master_argv(run, workers))
    assert run.wait(m) == 0, run.log(m)
    return run


class MapElites(unittest.TestCase):
    def test_a_run_fills_its_archive_the_same_on_one_and_three_workers(self):
        one, three = finished_run(1), finished_run(3)
        try:
            a, b = one.summary(), three.summary()
            self.assertEqual(a["algorithm"], "MAP_ELITES")
            self.assertEqual(a["archive_cells"], 42)
            self.assertGreater(a["archive_occupied"], 10)
            self.assertAlmostEqual(a["archive_coverage"], a["archive_occupied"] / 42)
            self.assertGreater(a["qd_score"], 0)
            for key in ("archive_digest", "archive_occupied", "qd_score", "population_digest",
                        "best_fitness"):
                self.assertEqual(a[key], b[key], key)

            out = subprocess.run([f"{BIN}/molecube-master", "report", "--run-dir", one.run_dir],
                                 capture_output=True, text=True)
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertIn("MAP-Elites archive (42 cells", out.stdout)
            for name in ("archive.csv", "qd.csv", "archive.png", "best.pbtxt"):
                self.assertTrue(os.path.getsize(os.path.join(one.run_dir, name)) > 0, name)
            with open(os.path.join(one.run_dir, "archive.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(len(rows), a["archive_occupied"])
            self.assertEqual(max(float(r["fitness"]) for r in rows), a["best_fitness"])
            for r in rows:  # each elite sits in the bins of its own descriptors
                self.assertLessEqual(float(r["module_count_low"]), float(r["module_count"]))
                self.assertEqual(int(r["modules"]), int(float(r["module_count"])))
            with open(os.path.join(one.run_dir, "qd.csv")) as f:
                qd = list(csv.DictReader(f))
            self.assertEqual(len(qd), 6)
            # The viewer replays a cell's elite to its stored fitness.
            cell = rows[0]
            bins = f"{cell['module_count_bin']},{cell['longest_limb_bin']}"
            png = os.path.join(one.run_dir, "cell.png")
            out = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24",
                                  f"{BIN}/molecube-view", "--run-dir", one.run_dir, "--cell", bins,
                                  "--png", png, "--width", "160", "--height", "100"],
                                 capture_output=True, text=True)
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertIn(f"cell {bins} (id {cell['id']})", out.stdout + out.stderr)
            self.assertIn("matches the stored fitness bit for bit", out.stdout + out.stderr)
            out = subprocess.run([f"{BIN}/molecube-view", "--run-dir", one.run_dir, "--cell", "9,0",
                                  "--png", png], capture_output=True, text=True)
            self.assertEqual(out.returncode, 2)
            self.assertIn("module_count in 0-5, longest_limb in 0-6", out.stderr)
            # An elite is only ever replaced by a better one: the QD score never falls.
            scores = [float(r["qd_score"]) for r in qd]
            self.assertEqual(scores, sorted(scores))
            self.assertAlmostEqual(scores[-1], a["qd_score"])
        finally:
            one.close()
            three.close()

    def test_kills_and_resumes_give_the_archive_of_the_uninterrupted_run(self):
        reference = finished_run(2)
        crashed = Run(QD_EXPERIMENT)
        try:
            crashed.run_dir = crashed.path("run")
            m = crashed.start("session1", master_argv(crashed, 2, extra=["--stop-after-checkpoint", "2"],
                                                      program="molecube-test-master"))
            crashed.wait_stopped(m)
            m.kill()
            m.wait()
            m = crashed.start("session2", master_argv(crashed, 2, resume=True,
                                                      extra=["--stop-after-saved", "4"],
                                                      program="molecube-test-master"))
            crashed.wait_stopped(m)
            m.kill()
            m.wait()
            m = crashed.start("session3", master_argv(crashed, 2, resume=True))
            self.assertEqual(crashed.wait(m), 0, crashed.log(m))
            self.assertIn("resuming", crashed.log(m))
            got, want = crashed.summary(), reference.summary()
            self.assertEqual(got["archive_digest"], want["archive_digest"])
            self.assertEqual(got["population_digest"], want["population_digest"])
            self.assertEqual(got["generations"], 6)
            # A resumed run that is complete says the same again.
            m = crashed.start("session4", master_argv(crashed, 2, resume=True))
            self.assertEqual(crashed.wait(m), 0, crashed.log(m))
            self.assertIn("already complete", crashed.log(m))
            self.assertEqual(crashed.summary()["archive_digest"], want["archive_digest"])
        finally:
            reference.close()
            crashed.close()

    def test_a_bad_archive_axis_is_refused_with_its_field(self):
        run = Run(QD_EXPERIMENT.replace('name: "longest_limb"', 'name: "height"'))
        try:
            run.run_dir = run.path("run")
            m = run.start("master", master_argv(run, 1))
            self.assertEqual(run.wait(m), 2)
            self.assertIn("map_elites.axes[1].name = 'height' is not a descriptor", run.log(m))
        finally:
            run.close()


class VerifyElites(unittest.TestCase):
    def test_a_liar_is_caught_before_its_results_enter_the_archive(self):
        honest = finished_run(2)
        run = Run(QD_EXPERIMENT)
        try:
            master = run.start_master(extra=["--verify-elites"])
            log, liar_id = serve_with_a_liar(self, run, master)
            self.assertEqual({w for (w,) in stored(run.run_dir, "SELECT worker FROM suspect_worker")},
                             {liar_id})
            got, want = run.summary(), honest.summary()
            self.assertGreater(got["session"]["verifications"], 0)
            self.assertEqual(got["session"]["suspect_workers"], 1)
            # The archive holds the honest fitness: the same cells, elites
            # and QD score as the run without the liar.
            for key in ("archive_digest", "archive_occupied", "qd_score", "population_digest",
                        "best_fitness"):
                self.assertEqual(got[key], want[key], key)
            # And so does every stored batch (the archive's insertion log, which
            # a resume replays): no lie was kept, not even outside the archive.
            sql = f"SELECT {INDIVIDUAL_COLUMNS} FROM individual ORDER BY generation, rank"
            self.assertEqual(stored(run.run_dir, sql), stored(honest.run_dir, sql))
            self.assertNotIn(liar_id, {w for (w,) in stored(
                run.run_dir, "SELECT DISTINCT worker FROM individual WHERE status = 'OK'")})
        finally:
            honest.close()
            run.close()


if __name__ == "__main__":
    unittest.main()
