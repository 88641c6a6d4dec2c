#!/usr/bin/python3
"""The tasks (PUSH, TARGET, TERRAIN, DISTANCE) through the real processes: the same
digest on 1 and on 3 workers, each shipped experiment as a user runs it
(it evolves, `report` writes a best.pbtxt that carries its task,
molecube-sim re-evaluates it to the stored fitness bit for bit with the
task's metrics, molecube-view draws it in its scene), and a bad task
setting refused by name before anything runs."""
import json
import os
import sqlite3
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import (BIN, SMALL_EXPERIMENT, SOURCE, Run, report_best,  # noqa: E402
                             resumed_digest, run_master_to_end, run_to_completion, sim_json,
                             view_png)

TASKS = {
    "PUSH": "task { type: \"PUSH\" }",
    "TARGET": "controller: NEURAL task { type: \"TARGET\" } trials { count: 2 }",
    "TERRAIN": "task { type: \"TERRAIN\" terrain { kind: STEPS step_height_modules: 0.2 } }",
    # The smallest task with settings (docs/tasks.md): it touched only its own files.
    "DISTANCE": "task { type: \"DISTANCE\" distance { height_weight: 0.5 } }",
}
# A metric each task reports beside the centre of mass's dx, dy.
OWN_METRIC = {"PUSH": "box_dy_modules", "TARGET": "final_distance_modules",
              "TERRAIN": "dz_modules", "DISTANCE": "dz_modules"}


def experiment(task):
    return SMALL_EXPERIMENT + f"sim {{ motion_s: 6 {TASKS[task]} }}\n"


class Determinism(unittest.TestCase):
    def test_one_or_three_workers_give_the_same_run(self):
        for task in TASKS:
            one = run_to_completion([1], experiment(task))
            three = Run(experiment(task))
            try:
                summary = run_master_to_end(three, workers=3)
                self.assertEqual(summary["population_digest"], one["population_digest"], task)
                self.assertEqual(summary["best_fitness"], one["best_fitness"], task)
                # The task's metrics are stored with every result.
                with sqlite3.connect(os.path.join(three.run_dir, "run.db")) as db:
                    metrics = db.execute("SELECT metrics FROM individual WHERE rank = 0 "
                                         "ORDER BY generation DESC LIMIT 1").fetchone()[0]
                self.assertIn(OWN_METRIC[task], json.loads(metrics), task)
            finally:
                three.close()


class QuickExperiments(unittest.TestCase):
    def test_each_shipped_experiment_evolves_reports_and_replays_in_its_scene(self):
        for name, task in (("push-quick", "PUSH"), ("target-quick", "TARGET"),
                           ("terrain-quick", "TERRAIN")):
            with open(os.path.join(SOURCE, "experiments", f"{name}.pbtxt")) as f:
                run = Run(f.read())
            try:
                summary = run_master_to_end(run, "--generations", "2")
                self.assertEqual(summary["generations"], 2, name)
                best = report_best(run)
                with open(best) as f:
                    self.assertIn(f"type: \"{task}\"", f.read(), name)
                result = sim_json(best)
                self.assertEqual(result["task"], task)
                self.assertEqual(result["fitness"].hex(), summary["best_fitness"].hex(), name)
                self.assertIn(OWN_METRIC[task], result, name)
                # The dashboard's replay carries the scene.
                replay = run.path("replay.json")
                sim_json(best, "--replay-json", replay)
                with open(replay) as f:
                    scene = json.load(f)["scene"]
                self.assertEqual(scene["task"], task)
                if task == "PUSH":
                    self.assertEqual(len(scene["box_sizes"]), 1)
                if task in ("PUSH", "TARGET"):
                    self.assertEqual(len(scene["marker"]), 3)
                if task == "TERRAIN":
                    self.assertGreater(max(scene["terrain"]["heights"]), 0)
                view_png(best, run.path("best.png"))
            finally:
                run.close()


class ToyTask(unittest.TestCase):
    def test_a_task_added_in_its_own_files_runs_and_its_run_dir_round_trips(self):
        run = Run(experiment("DISTANCE"))
        try:
            summary = run_master_to_end(run, workers=2)
            best = report_best(run)
            with open(best) as f:
                text = f.read()
            self.assertIn('type: "DISTANCE"', text)
            self.assertIn("height_weight: 0.5", text)
            result = sim_json(best)
            self.assertEqual(result["task"], "DISTANCE")
            self.assertEqual(result["fitness"].hex(), summary["best_fitness"].hex())
            # The fitness is the metrics' horizontal distance plus half the rise.
            dx, dy, dz = result["dx_modules"], result["dy_modules"], result["dz_modules"]
            self.assertEqual(len(result["trials"]), 1)
            self.assertAlmostEqual(result["fitness"], (dx * dx + dy * dy) ** 0.5 + 0.5 * dz,
                                   places=9)
        finally:
            run.close()
        # Stopped after a generation and resumed from its run dir, it is the same run.
        self.assertEqual(resumed_digest(experiment("DISTANCE")), summary["population_digest"])


class BadTaskSettings(unittest.TestCase):
    def test_the_master_refuses_a_bad_task_setting_by_its_name(self):
        for setting, field in (("task { type: PUSH push { box_mass_kg: -1 } }", "task.push.box_mass_kg"),
                               ("task { type: TARGET target { bearings_deg: [0, 400] } }",
                                "task.target.bearings_deg[1]"),
                               ("representation: MULTIBODY task { type: TERRAIN }",
                                "representation = MULTIBODY is retired"),
                               ('task { type: "DISTANCE" distance { height_weight: 11 } }',
                                "task.distance.height_weight = 11 is outside [-10, 10]"),
                               ('task { type: "SWIM" }',
                                'task.type = "SWIM" is not a registered task')):
            run = Run(SMALL_EXPERIMENT + f"sim {{ {setting} }}\n")
            try:
                run.run_dir = run.path("run")
                master = run.start("master", [f"{BIN}/molecube-master", "--config", run.config,
                                              "--run-dir", run.run_dir, "--workers", "1"])
                self.assertNotEqual(run.wait(master, timeout=60), 0)
                self.assertIn(field, run.log(master))
            finally:
                run.close()


if __name__ == "__main__":
    unittest.main()
