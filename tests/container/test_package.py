#!/usr/bin/python3
"""The Debian packages: what they hold and depend on, and the server package
installed by apt in a fresh Debian 12 container, whose installed
molecube-master runs the installed quick.pbtxt to the local run's digest."""
import os
import re
import subprocess
import tempfile
import unittest

from container_harness import BASE, GENERATIONS, QUICK, SOURCE, assert_same_run, main, package, podman

SERVER_FILES = [
    "./usr/bin/molecube-master", "./usr/bin/molecube-worker", "./usr/bin/molecube-sim",
    "./usr/bin/molecube-run-master", "./usr/share/molecube-evo/experiments/quick.pbtxt",
    "./usr/share/molecube-evo/experiments/paper.pbtxt", "./usr/share/molecube-evo/examples/walker.pbtxt",
    "./usr/share/doc/molecube-evo/README.md", "./usr/share/doc/molecube-evo/deploy.md",
    "./usr/lib/systemd/system/molecube-worker@.service",
]
PYTHON_FILES = ["./usr/lib/python3.11/dist-packages/molecube/__init__.py",
                "./usr/lib/python3.11/dist-packages/molecube/run.py",
                "./usr/lib/python3.11/dist-packages/molecube/_molecube.cpython-311-x86_64-linux-gnu.so"]
# Depends that are part of every Debian system or of the toolchain's runtime,
# beyond the libraries bootstrap --runtime installs.
BASE_LIBRARIES = {"libc6", "libgcc-s1", "libstdc++6", "passwd"}


def control_field(deb, field):
    return subprocess.run(["dpkg-deb", "--field", deb, field], capture_output=True, text=True,
                          check=True).stdout.strip()


def depends(deb):
    """The package names in Depends (alternatives and versions dropped)."""
    names = set()
    for clause in control_field(deb, "Depends").split(","):
        for alternative in clause.split("|"):
            names.add(re.sub(r"\s*\(.*\)", "", alternative).strip())
    return names


def contents(deb):
    listing = subprocess.run(["dpkg-deb", "--contents", deb], capture_output=True, text=True, check=True).stdout
    return {line.split()[-1].rstrip("/") for line in listing.splitlines()}


def runtime_libraries():
    """The packages deploy/bootstrap.sh --runtime installs, and the virtual
    names they provide (libspdlog1.10 provides libspdlog1.10-fmt9)."""
    with open(os.path.join(SOURCE, "deploy", "bootstrap.sh")) as f:
        text = f.read()
    match = re.search(r'if \[ "\$runtime_only" = 1 \]; then\s*packages=\(([^)]*)\)', text)
    names = set(match.group(1).split())
    for name in list(names):
        provides = subprocess.run(["dpkg-query", "-W", "-f=${Provides}", name], capture_output=True, text=True)
        names |= {re.sub(r"\s*\(.*\)", "", p).strip() for p in provides.stdout.split(",") if p.strip()}
    return names


class Package(unittest.TestCase):
    def test_contents_and_depends(self):
        server, viewer = package("molecube-evo"), package("molecube-evo-viewer")
        files = contents(server)
        for path in SERVER_FILES:
            self.assertIn(path, files, f"{os.path.basename(server)} lacks {path}")
        self.assertNotIn("./usr/bin/molecube-view", files)
        self.assertIn("./usr/bin/molecube-view", contents(viewer))
        for deb in (server, viewer):
            self.assertFalse([d for d in depends(deb) if d.endswith("-dev")],
                             f"{os.path.basename(deb)} depends on a -dev package: {depends(deb)}")
        self.assertFalse({d for d in depends(server) if "gl" in d.lower()},
                         f"the server package pulls in OpenGL: {depends(server)}")
        self.assertIn("libglut3.12", depends(viewer))
        self.assertIn("molecube-evo", depends(viewer))
        missing = depends(server) - runtime_libraries() - BASE_LIBRARIES
        self.assertFalse(missing, f"bootstrap.sh --runtime does not install {missing}")
        python = package("python3-molecube")
        for path in PYTHON_FILES:
            self.assertIn(path, contents(python), f"{os.path.basename(python)} lacks {path}")
        self.assertTrue({"molecube-evo", "python3-numpy", "python3-pandas"} <= depends(python),
                        depends(python))
        self.assertFalse([d for d in depends(python) if d.endswith("-dev")], depends(python))

    def test_installs_and_runs_in_fresh_debian(self):
        server, python = package("molecube-evo"), package("python3-molecube")
        scratch = tempfile.mkdtemp(prefix="molecube-deb-")
        script = (
            "set -e; apt-get update -q >/dev/null; "
            f"DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends /debs/{os.path.basename(server)}"
            " >/tmp/apt.log || { cat /tmp/apt.log; exit 1; }; "
            "getent passwd molecube; test -d /etc/molecube; "
            f"molecube-master --config {QUICK} --run-dir /out/quick --generations {GENERATIONS} --workers 2; "
            "molecube-master report --run-dir /out/quick --no-plot >/dev/null; "
            "molecube-sim /out/quick/best.pbtxt >/out/best-sim.txt; "
            # The Python package: the installed module, the installed programs.
            f"DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends /debs/{os.path.basename(python)}"
            " >/tmp/apt.log || { cat /tmp/apt.log; exit 1; }; "
            "cd /tmp && python3 -c 'import molecube; c = molecube.Creature.load(\"/out/quick/best.pbtxt\"); "
            "print(molecube.simulate(c.genome, c.sim_config).fitness == c.fitness, molecube.programs_dir())' "
            ">/out/python.txt")
        ran = podman("run", "--rm", "--network", "host", "--volume", f"{os.path.dirname(server)}:/debs:ro",
                     "--volume", f"{scratch}:/out", BASE, "bash", "-c", script, check=False, timeout=1200)
        self.assertEqual(ran.returncode, 0, f"{ran.stdout[-8000:]}\n{ran.stderr[-8000:]}")
        assert_same_run(self, os.path.join(scratch, "quick", "summary.json"))
        self.assertTrue(os.path.getsize(os.path.join(scratch, "best-sim.txt")) > 0)
        with open(os.path.join(scratch, "python.txt")) as f:
            self.assertEqual(f.read().split(), ["True", "/usr/bin"])


if __name__ == "__main__":
    main()
