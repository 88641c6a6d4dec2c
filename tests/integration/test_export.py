#!/usr/bin/python3
"""molecube-sim --export as a user runs it: every format of every example
is written with its meshes and sidecar, the URDF passes Debian's check_urdf,
the sidecar holds what it takes to evaluate the creature again (the same
fitness, bit for bit), and bad input exits 2 with a message that names it,
writing nothing. The files' contents against the simulator's own values are
tests/worker/export_test.cc's."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN, SOURCE  # noqa: E402

EXAMPLES = ["walker", "single", "limits", "passive_block"]


def sim(*args):
    return subprocess.run([f"{BIN}/molecube-sim", *args], capture_output=True, text=True)


class Export(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def test_every_format_of_every_example(self):
        for example in EXAMPLES:
            creature = os.path.join(SOURCE, "examples", example + ".pbtxt")
            for fmt, ext in [("urdf", "urdf"), ("mjcf", "xml"), ("sdf", "sdf")]:
                out = self.path(f"{example}.{ext}")
                done = sim(creature, "--export", fmt, "-o", out)
                self.assertEqual(done.returncode, 0, done.stderr)
                self.assertIn("links", done.stdout)
                mesh_dir = self.path(example + "_meshes")
                if example == "passive_block":  # one passive cube: a box, no mesh
                    self.assertFalse(os.path.exists(mesh_dir))
                    meshes = []
                else:
                    meshes = os.listdir(mesh_dir)
                    self.assertTrue(meshes and all(m.endswith(".stl") for m in meshes), meshes)
                with open(out) as f:
                    text = f.read()
                for mesh in meshes:
                    self.assertIn(mesh, text)
                if fmt == "urdf":
                    check = subprocess.run(["check_urdf", out], capture_output=True, text=True)
                    self.assertEqual(check.returncode, 0, check.stdout + check.stderr)
                    self.assertIn("Successfully Parsed XML", check.stdout)
            with open(self.path(example + ".molecube.json")) as f:
                sidecar = json.load(f)
            self.assertEqual(sidecar["model_name"], example)
            self.assertEqual(sidecar["controller"]["rate_hz"], 60)

    def test_the_sidecar_evaluates_to_the_creatures_fitness(self):
        creature = os.path.join(SOURCE, "examples", "walker.pbtxt")
        self.assertEqual(sim(creature, "--export", "mjcf", "-o", self.path("w.xml")).returncode, 0)
        with open(self.path("w.molecube.json")) as f:
            sidecar = json.load(f)
        with open(self.path("genome.json"), "w") as f:
            json.dump(sidecar["genome"], f)
        with open(self.path("sim.pbtxt"), "w") as f:
            f.write(sidecar["sim_config"])
        own = json.loads(sim(creature, "--json").stdout)
        again = sim(self.path("genome.json"), "--sim-config", self.path("sim.pbtxt"), "--json")
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertEqual(float(json.loads(again.stdout)["fitness"]).hex(),
                         float(own["fitness"]).hex())

    def test_bad_input_exits_2_naming_it_and_writes_nothing(self):
        walker = os.path.join(SOURCE, "examples", "walker.pbtxt")
        builder = os.path.join(SOURCE, "examples", "builder.pbtxt")
        cases = [
            ([walker, "--export", "obj", "-o", self.path("x.obj")], "--export"),
            ([walker, "--export", "urdf"], "-o FILE"),
            ([walker, "-o", self.path("x.urdf")], "--export"),
            (["--random", "3", "--export", "urdf", "-o", self.path("x.urdf")], "GENOME file"),
            ([walker, "--export", "urdf", "-o", "/proc/no/such/dir/x.urdf"], "/proc/no/such/dir"),
            ([builder, "--export", "urdf", "-o", self.path("b.urdf")], "URDF cannot hold a loop"),
        ]
        for args, named in cases:
            done = sim(*args)
            self.assertEqual(done.returncode, 2, (args, done.stdout, done.stderr))
            self.assertIn(named, done.stderr, args)
        self.assertFalse(os.path.exists(self.path("b.urdf")))
        self.assertFalse(os.path.exists(self.path("x.urdf")))


if __name__ == "__main__":
    unittest.main()
