#!/usr/bin/python3
"""The search-algorithm seam through the real processes: RANDOM_SEARCH, the
toy algorithm added in its own file only (docs/model.md), runs on real
workers over loopback with the same digest on 1 and on 2 workers, its run
dir round-trips (a stop and a resume give the same run, `report` writes a
best.pbtxt that molecube-sim replays to the stored fitness bit for bit),
and an unknown algorithm is refused by name before anything runs."""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import (BIN, SMALL_EXPERIMENT, Run, report_best,  # noqa: E402
                             resumed_digest, run_master_to_end, run_to_completion, sim_json)

RANDOM_SEARCH = SMALL_EXPERIMENT + 'algorithm: "RANDOM_SEARCH"\n'


class ToyAlgorithm(unittest.TestCase):
    def test_an_algorithm_added_in_its_own_file_runs_and_its_run_dir_round_trips(self):
        one = run_to_completion([1], RANDOM_SEARCH)
        self.assertEqual(one["algorithm"], "RANDOM_SEARCH")
        run = Run(RANDOM_SEARCH)
        try:
            summary = run_master_to_end(run, workers=2)
            self.assertEqual(summary["population_digest"], one["population_digest"])
            best = report_best(run)
            self.assertEqual(sim_json(best)["fitness"].hex(), summary["best_fitness"].hex())
        finally:
            run.close()
        # Not the GA under another name: the same seed breeds another run.
        ga = run_to_completion([1], SMALL_EXPERIMENT)
        self.assertNotEqual(ga["population_digest"], one["population_digest"])
        # Stopped after a generation and resumed from its run dir, it is the same run.
        self.assertEqual(resumed_digest(RANDOM_SEARCH), summary["population_digest"])


class UnknownAlgorithm(unittest.TestCase):
    def test_the_master_refuses_an_unknown_algorithm_by_name(self):
        run = Run(SMALL_EXPERIMENT + 'algorithm: "CMA_ES"\n')
        try:
            run.run_dir = run.path("run")
            master = run.start("master", [f"{BIN}/molecube-master", "--config", run.config,
                                          "--run-dir", run.run_dir, "--workers", "1"])
            self.assertEqual(run.wait(master, timeout=60), 2)
            self.assertIn('algorithm = "CMA_ES" is not a registered search algorithm',
                          run.log(master))
        finally:
            run.close()


if __name__ == "__main__":
    unittest.main()
