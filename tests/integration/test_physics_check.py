#!/usr/bin/python3
"""The physics check at hello (master/dispatch/physics_check.h), with real
processes over loopback: a worker whose simulator gives other bits
(molecube-test-other-physics-worker: gravity one part in 10^6 stronger, as
another libbullet or compiler would differ) is refused before it gets a
task, exits with code 5, and the run's digest is the golden one; with
--accept-any-physics it is admitted and summary.json says the run is not
reproducible; a resumed run holds its workers to the reference it stored."""
import os
import sqlite3
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN, Run  # noqa: E402
from test_golden import GOLDEN_BEST, GOLDEN_DIGEST, GOLDEN_EXPERIMENT  # noqa: E402

WORKER_OTHER_PHYSICS = 5  # worker/service.h


class OtherPhysics(unittest.TestCase):
    def start_odd_worker(self, run, name="odd"):
        return run.start(name, [f"{BIN}/molecube-test-other-physics-worker", "--connect", run.endpoint,
                                "--threads", "1", "--master-timeout", "60"])

    def reference_rows(self, run):
        db = sqlite3.connect(f"file:{run.run_dir}/run.db?mode=ro", uri=True)
        try:
            return db.execute("SELECT item, trial, fitness, worker FROM physics_reference ORDER BY item").fetchall()
        finally:
            db.close()

    def test_a_worker_with_other_physics_is_refused_at_hello_and_the_run_is_undisturbed(self):
        run = Run(GOLDEN_EXPERIMENT)
        try:
            master = run.start_master()
            good = run.start_worker("good")
            run.wait_for_log(master, r"sets the run's physics reference")
            odd = self.start_odd_worker(run)
            self.assertEqual(run.wait(odd, timeout=60), WORKER_OTHER_PHYSICS, run.log(odd))
            self.assertEqual(run.wait(master), 0, run.log(master))
            log = run.log(master)
            self.assertRegex(log, r"refused worker \S+: its simulator gives other bits")
            self.assertRegex(log, r"calibration item 0 \(\d+ modules, trial 0\): fitness -?0x")
            self.assertIn("other bits than the run's", run.log(odd))
            summary = run.summary()
            self.assertEqual(summary["population_digest"], GOLDEN_DIGEST)
            self.assertEqual(summary["best_fitness"], GOLDEN_BEST)
            self.assertTrue(summary["reproducible"])
            self.assertEqual(summary["session"]["other_physics_refused"], 1)
            # The reference is the good worker's, kept in run.db: every item in
            # the nominal and the last trial (the config has 2).
            rows = self.reference_rows(run)
            self.assertEqual([r[1] for r in rows], [0, 1] * (len(rows) // 2))
            self.assertTrue(all(r[3].endswith(f":{good.pid}") for r in rows), rows)
        finally:
            run.close()

    def test_accept_any_physics_admits_it_and_the_summary_says_not_reproducible(self):
        run = Run(GOLDEN_EXPERIMENT)
        try:
            master = run.start_master(extra=["--accept-any-physics"])
            run.start_worker("good")
            run.wait_for_log(master, r"sets the run's physics reference")
            odd = self.start_odd_worker(run)
            self.assertEqual(run.wait(master), 0, run.log(master))
            self.assertEqual(run.wait(odd, timeout=30), 0, run.log(odd))
            self.assertIn("OTHER PHYSICS", run.log(master))
            self.assertIn("NOT REPRODUCIBLE", run.log(master))
            summary = run.summary()
            self.assertFalse(summary["reproducible"])
            self.assertEqual(len(summary["other_physics_workers"]), 1)
            self.assertTrue(summary["other_physics_workers"][0].endswith(f":{odd.pid}"))
            self.assertEqual(summary["session"]["other_physics_admitted"], 1)
        finally:
            run.close()

    def test_a_resumed_run_holds_a_new_first_worker_to_the_stored_reference(self):
        run = Run(GOLDEN_EXPERIMENT)
        try:
            master = run.start_master()
            run.start_worker("good")
            self.assertEqual(run.wait(master), 0, run.log(master))
            reference = self.reference_rows(run)
            self.assertTrue(reference)
            # Extend the run by a generation; the odd worker comes first.
            master = run.start_master(extra=["--resume", "--generations", "4"])
            odd = self.start_odd_worker(run)
            self.assertEqual(run.wait(odd, timeout=60), WORKER_OTHER_PHYSICS, run.log(odd))
            run.start_worker("good-again")
            self.assertEqual(run.wait(master), 0, run.log(master))
            self.assertNotIn("sets the run's physics reference", run.log(master))
            self.assertEqual(self.reference_rows(run), reference)
            self.assertEqual(run.summary()["generations"], 4)
        finally:
            run.close()


if __name__ == "__main__":
    unittest.main()
