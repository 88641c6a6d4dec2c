#!/usr/bin/env python3
"""tools/check_layers.py: the checkout's layers point one way, and the check
fails on a copy where a lower part includes or links an upper one.

Each case copies the sources the check reads (C++ files and CMakeLists.txt of
common/ worker/ master/ viewer/) into a temporary directory, adds one
violation, and expects exit 1 with the violating file and line named."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.environ.get("MOLECUBE_SOURCE_DIR",
                        os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
CHECK = os.path.join(SOURCE, "tools", "check_layers.py")


def run(root):
    return subprocess.run([sys.executable, CHECK, root], capture_output=True, text=True)


class Layers(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp(prefix="layers-")
        for top in ("common", "worker", "master", "viewer"):
            shutil.copytree(os.path.join(SOURCE, top), os.path.join(self.root, top),
                            ignore=lambda d, names: [n for n in names if not (
                                n.endswith((".cc", ".h")) or n == "CMakeLists.txt"
                                or os.path.isdir(os.path.join(d, n)))])

    def tearDown(self):
        shutil.rmtree(self.root)

    def append(self, path, text):
        with open(os.path.join(self.root, path), "a", encoding="utf-8") as f:
            f.write(text)

    def test_PointOneWay(self):
        out = run(SOURCE)
        self.assertEqual(out.returncode, 0, out.stdout + out.stderr)
        out = run(self.root)  # the copy as it is
        self.assertEqual(out.returncode, 0, out.stdout + out.stderr)

    def test_SimIncludingTheStoreFails(self):
        self.append("worker/sim/simulator.cc", '#include "master/store/run_store.h"\n')
        out = run(self.root)
        self.assertEqual(out.returncode, 1, out.stdout)
        self.assertIn("worker/sim/simulator.cc:", out.stdout)
        self.assertIn("worker/sim includes master/store/run_store.h", out.stdout)

    def test_CommonIncludingTheSimFails(self):
        self.append("common/genome.h", '#include "worker/sim/simulator.h"\n')
        out = run(self.root)
        self.assertEqual(out.returncode, 1, out.stdout)
        self.assertIn("common/genome.h:", out.stdout)

    def test_ViewerUsesOnlyTheStoresReadOnlyApi(self):
        self.append("viewer/renderer.cc", '#include "master/store/run_store.h"\n')
        out = run(self.root)
        self.assertEqual(out.returncode, 1, out.stdout)
        self.assertIn("viewer/renderer.cc:", out.stdout)

    def test_EvolutionLinkingThePhysicsFails(self):
        self.append("master/evolution/CMakeLists.txt",
                    "target_link_libraries(molecube_evolution PRIVATE molecube_sim)\n")
        out = run(self.root)
        self.assertEqual(out.returncode, 1, out.stdout)
        self.assertIn("master/evolution/CMakeLists.txt:", out.stdout)
        self.assertIn("molecube_evolution (master/evolution) links molecube_sim", out.stdout)


if __name__ == "__main__":
    unittest.main()
