#!/usr/bin/python3
"""The NEURAL and CPG controllers through the real processes: the same
digest on 1 and on 3 workers, with --verify-elites, and after a resume, and each shipped experiment (experiments/neural-quick.pbtxt,
cpg-quick.pbtxt) as a user runs it: it evolves, `report` writes a best.pbtxt
that names its controller, molecube-sim re-evaluates it to the stored
fitness bit for bit and molecube-view shows it."""
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import (BIN, SMALL_EXPERIMENT, SOURCE, Run, report_best,  # noqa: E402
                             resumed_digest, run_master_to_end, run_to_completion, sim_json,
                             view_png)

CONTROLLERS = ("NEURAL", "CPG")


def experiment(controller):
    return SMALL_EXPERIMENT + f"sim {{ controller: {controller} motion_s: 6 }}\n"


class Determinism(unittest.TestCase):
    def test_one_or_three_workers_verified_or_resumed_give_the_same_run(self):
        for controller in CONTROLLERS:
            one = run_to_completion([1], experiment(controller))
            three = Run(experiment(controller))
            resumed = Run(experiment(controller))
            try:
                # Verification re-simulates the kept elites on a second worker;
                # with honest workers it changes nothing.
                verified = run_master_to_end(three, "--verify-elites", workers=3)
                self.assertEqual(verified["population_digest"], one["population_digest"], controller)
                self.assertEqual(verified["best_fitness"], one["best_fitness"], controller)
                run_master_to_end(resumed, "--generations", "2")
                again = run_master_to_end(resumed, "--resume")
                self.assertEqual(again["population_digest"], one["population_digest"], controller)
            finally:
                three.close()
                resumed.close()


class QuickExperiments(unittest.TestCase):
    def test_each_shipped_experiment_evolves_reports_and_replays(self):
        for name, controller in (("neural-quick", "NEURAL"), ("cpg-quick", "CPG")):
            with open(os.path.join(SOURCE, "experiments", f"{name}.pbtxt")) as f:
                run = Run(f.read())
            try:
                summary = run_master_to_end(run, "--generations", "2")
                self.assertEqual(summary["generations"], 2, name)
                best = report_best(run)
                with open(best) as f:
                    text = f.read()
                self.assertIn(f'controller: "{controller}"', text)
                self.assertEqual(sim_json(best)["fitness"].hex(), summary["best_fitness"].hex(), name)
                exported = subprocess.run([f"{BIN}/molecube-master", "report", "--run-dir", run.run_dir,
                                           "--export", "best"], capture_output=True, text=True)
                self.assertEqual(exported.returncode, 0, exported.stderr)
                self.assertIn(f'"controller":"{controller}"', exported.stdout.replace(" ", ""))
                view_png(best, run.path("best.png"))
            finally:
                run.close()


class ToyController(unittest.TestCase):
    """SPIN, the smallest controller with settings (docs/controllers.md): it
    touched only its own files, yet crosses the wire, evolves on real
    workers, and its run dir round-trips."""

    def test_a_controller_added_in_its_own_files_runs_and_its_run_dir_round_trips(self):
        config = SMALL_EXPERIMENT + 'sim { controller: "SPIN" spin { velocity_step: 0.25 } motion_s: 4 }\n'
        one = run_to_completion([1], config)
        run = Run(config)
        try:
            summary = run_master_to_end(run, workers=2)
            self.assertEqual(summary["population_digest"], one["population_digest"])
            best = report_best(run)
            with open(best) as f:
                text = f.read()
            self.assertIn('controller: "SPIN"', text)
            self.assertIn("velocity_step: 0.25", text)
            self.assertEqual(sim_json(best)["fitness"].hex(), summary["best_fitness"].hex())
        finally:
            run.close()
        # Stopped after a generation and resumed from its run dir, it is the same run.
        self.assertEqual(resumed_digest(config), summary["population_digest"])

    def test_a_bad_setting_is_refused_by_its_name(self):
        run = Run(SMALL_EXPERIMENT + 'sim { controller: "SPIN" spin { velocity_step: -1 } }\n')
        try:
            run.run_dir = run.path("run")
            master = run.start("master", [f"{BIN}/molecube-master", "--config", run.config,
                                          "--run-dir", run.run_dir, "--workers", "1"])
            self.assertNotEqual(run.wait(master, timeout=60), 0)
            self.assertIn("spin.velocity_step", run.log(master))
        finally:
            run.close()


if __name__ == "__main__":
    unittest.main()
