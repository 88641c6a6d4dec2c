#!/usr/bin/python3
"""Golden figures: the exact fitness bits of the sample creatures and the
population_digest of a fixed small run, on 1 and on 3 workers. The other
determinism tests compare two runs of the same binary; these catch a drift
between builds (a new compiler, compiler flags, Bullet version, a change of
the simulator or of the project's random numbers).

What may legitimately change these figures, and then the new ones go here in
the same commit, with the reason in its message: a deliberate change of the
physics (worker/sim/), of a controller or the fitness formula, of a SimConfig
default, of the trial draws (common/trials.cc), of the random numbers or the
operators (common/rng.cc, master/evolution/). Nothing else should: a build
on another machine of the same Debian release must give the same bits.
The run's config is this test's own, so retuning experiments/ leaves it be.

Physics version 3 changed every figure here: the default physics became the
articulated tree in two substeps of 10 iterations, driven by the AX-12A's
DC line (1.5 N*m, 6.2 rad/s) with a position loop of 10/s, and a contact
between two bodies warm-started from no more than 10x the world's weight
(docs/simulation.md, "The default physics"). The passive block, alone on
the ground, now moves by 1e-14 modules (the tree's floating base in
floating point) where the rigid body stayed at 0 exactly."""
import json
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN, SOURCE, Run  # noqa: E402

# fitness as float.hex(), so that equality is bitwise.
EXAMPLES = {
    "walker": "0x1.97d2efa2b6acep+2",         # 6.372249516391731
    "single": "-0x1.91cf453a39300p-8",        # -0.0061311286937992815
    "passive_block": "-0x1.6b70000000000p-44",  # -8.069933610244107e-14
    "limits": "0x1.1dfb779b2fe8dp-7",         # 0.00872748699327921
}
ROBUST_SIM = ("motion_s: 8\n"
              "trials { count: 3 seed: 5 friction_range: 0.05 torque_range: 0.05 mass_range: 0.05 "
              "tilt_deg: 1 rest_angle_deg: 2 }\n")
ROBUST_WALKER = (2.2138736545245297, [3.571627001238752, 0.3630104296553971, 2.70698353267944])

GOLDEN_EXPERIMENT = """
name: "golden"
seed: 2027
population_size: 24
kept_fraction: 0.25
min_modules: 3
max_modules: 6
stop { generations: 3 }
sim {
  motion_s: 8
  trials { count: 2 friction_range: 0.05 torque_range: 0.05 mass_range: 0.05 tilt_deg: 1 rest_angle_deg: 2 }
}
"""
GOLDEN_DIGEST = "6a53cc003b16e6ef"
GOLDEN_BEST = 2.3834625434736667
# The same run under the other controllers (docs/controllers.md): they
# change with their own runtime or gene files, not with SINE's.
GOLDEN_CONTROLLERS = {
    "NEURAL": ("ebead3e9c291deae", 3.8019642788346),
    "CPG": ("4725e6abf2c5ae4b", 3.219060600882831),
}


def sim(*args):
    out = subprocess.run([f"{BIN}/molecube-sim", *args, "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


class GoldenExamples(unittest.TestCase):
    def test_the_sample_creatures_score_their_golden_bits(self):
        for name, bits in EXAMPLES.items():
            result = sim(os.path.join(SOURCE, "examples", f"{name}.pbtxt"))
            self.assertEqual(result["status"], "OK", name)
            self.assertEqual(float(result["fitness"]).hex(), bits, f"{name}: {result['fitness']!r}")

    def test_the_walkers_trials_score_their_golden_bits(self):
        run = Run()
        try:
            config = run.path("robust_sim.pbtxt")
            with open(config, "w") as f:
                f.write(ROBUST_SIM)
            result = sim(os.path.join(SOURCE, "examples", "walker.pbtxt"), "--sim-config", config)
            self.assertEqual(result["fitness"], ROBUST_WALKER[0])
            self.assertEqual([t["fitness"] for t in result["trials"]], ROBUST_WALKER[1])
        finally:
            run.close()


class GoldenRun(unittest.TestCase):
    def test_a_fixed_small_run_gives_its_golden_digest_on_one_and_three_workers(self):
        for workers in (1, 3):
            run = Run(GOLDEN_EXPERIMENT)
            try:
                run.run_dir = run.path("run")
                m = run.start("master", [f"{BIN}/molecube-master", "--config", run.config,
                                         "--run-dir", run.run_dir, "--workers", str(workers)])
                self.assertEqual(run.wait(m), 0, run.log(m))
                summary = run.summary()
                self.assertEqual(summary["population_digest"], GOLDEN_DIGEST, f"{workers} worker(s)")
                self.assertEqual(summary["best_fitness"], GOLDEN_BEST, f"{workers} worker(s)")
            finally:
                run.close()

    def test_the_same_run_under_each_other_controller_gives_its_golden_digest(self):
        for controller, (digest, best) in GOLDEN_CONTROLLERS.items():
            run = Run(GOLDEN_EXPERIMENT.replace("sim {\n", f"sim {{\n  controller: {controller}\n"))
            try:
                run.run_dir = run.path("run")
                m = run.start("master", [f"{BIN}/molecube-master", "--config", run.config,
                                         "--run-dir", run.run_dir, "--workers", "2"])
                self.assertEqual(run.wait(m), 0, run.log(m))
                summary = run.summary()
                self.assertEqual(summary["population_digest"], digest, controller)
                self.assertEqual(summary["best_fitness"], best, controller)
            finally:
                run.close()


if __name__ == "__main__":
    unittest.main()
