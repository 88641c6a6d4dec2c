#!/usr/bin/python3
"""The container tests' fixture (ctest FIXTURES_SETUP container), built once
per test run: the runtime image by deploy/build-image.sh (the same script a
user runs; it makes the debian:12 base image with debootstrap when no
registry is reachable, as here), the Debian packages by cpack from this
build, and the local run of experiments/quick.pbtxt that the runs in
containers must equal. Exit 77 only when podman cannot run containers."""
import os
import shutil
import subprocess
import unittest

from container_harness import (BIN, BUILD, GENERATIONS, IMAGE, PACKAGES, SOURCE, STATE, main,
                               podman, podman_env)


class Setup(unittest.TestCase):
    def test_image(self):
        built = subprocess.run([os.path.join(SOURCE, "deploy", "build-image.sh"), "--engine", "podman",
                                "--tag", IMAGE], env=podman_env(), capture_output=True, text=True,
                               timeout=3600)
        self.assertEqual(built.returncode, 0, f"{built.stdout[-6000:]}\n{built.stderr[-6000:]}")
        print(built.stdout.strip().splitlines()[-1])  # its size
        user = podman("run", "--rm", IMAGE, "id", "-u").stdout.strip()
        self.assertEqual(user, "1000", "the runtime image must not run as root")
        compilers = podman("run", "--rm", IMAGE, "sh", "-c", "command -v cc c++ gcc g++ cmake || true")
        self.assertEqual(compilers.stdout.strip(), "", "the runtime image holds a compiler")

    def test_packages(self):
        shutil.rmtree(PACKAGES, ignore_errors=True)
        packed = subprocess.run(["cpack", "--config", os.path.join(BUILD, "CPackConfig.cmake"), "-B", PACKAGES],
                                capture_output=True, text=True, timeout=900)
        self.assertEqual(packed.returncode, 0, packed.stdout + packed.stderr)
        shutil.rmtree(os.path.join(PACKAGES, "_CPack_Packages"), ignore_errors=True)
        debs = sorted(d for d in os.listdir(PACKAGES) if d.endswith(".deb"))
        self.assertEqual({d.split("_")[0] for d in debs}, {"molecube-evo", "molecube-evo-viewer", "python3-molecube"}, debs)

    def test_local_run(self):
        run_dir = os.path.join(STATE, "local")
        shutil.rmtree(run_dir, ignore_errors=True)
        ran = subprocess.run([f"{BIN}/molecube-master", "--config", os.path.join(SOURCE, "experiments", "quick.pbtxt"),
                              "--run-dir", run_dir, "--generations", str(GENERATIONS), "--workers", "2"],
                             capture_output=True, text=True, timeout=900)
        self.assertEqual(ran.returncode, 0, ran.stdout + ran.stderr)
        self.assertTrue(os.path.exists(os.path.join(run_dir, "summary.json")))


if __name__ == "__main__":
    main()
