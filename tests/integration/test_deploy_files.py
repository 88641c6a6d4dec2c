#!/usr/bin/python3
"""The launchers in deploy/ call molecube-master and molecube-worker with
flags that exist: every --flag given to them in the Kubernetes manifests,
the systemd unit and the shell scripts appears in that program's --help.
The files themselves run in the container tests (label container, not in
the default run); this catches the drift a user would meet first. And
`cmake --install` puts every file where docs/deploy.md says, and the
installed molecube-run-master finds the installed master beside it."""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN, SOURCE  # noqa: E402

PROGRAMS = {"molecube-worker": "molecube-worker", "molecube-master": "molecube-master",
            "molecube-run-master": "molecube-master", "run-master.sh": "molecube-master"}


def help_flags(program):
    out = subprocess.run([f"{BIN}/{program}", "--help"], capture_output=True, text=True, check=True).stdout
    return set(re.findall(r"(--[a-z][a-z0-9-]*)", out))


def invocations(path):
    """(program, [flags]) for each call of one of PROGRAMS in the file."""
    with open(path) as f:
        text = f.read()
    calls = []
    if path.endswith(".yaml"):
        for body in re.findall(r"command:\s*\[(.*?)\]", text, re.S):
            tokens = [t.strip().strip('"') for t in body.replace("\n", " ").split(",")]
            calls.append((tokens[0], [t for t in tokens[1:] if t.startswith("--")]))
        return calls
    text = re.sub(r"\\\n\s*", " ", text)  # join continued lines (shell and systemd)
    for line in text.splitlines():
        if line.lstrip().startswith("#"):
            continue
        for name in PROGRAMS:
            match = re.search(re.escape(name) + r"['\"]?\s(.*)", line)
            if match and "keygen" not in match.group(1) and "report" not in match.group(1)[:8]:
                flags = re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", match.group(1))
                calls.append((name, flags))
                break
    return calls


class DeployFiles(unittest.TestCase):
    def test_every_flag_exists(self):
        known = {program: help_flags(program) for program in set(PROGRAMS.values())}
        files = [p for p in glob.glob(os.path.join(SOURCE, "deploy", "**", "*"), recursive=True)
                 if os.path.isfile(p) and not p.endswith("Containerfile")]
        checked = 0
        for path in files:
            for name, flags in invocations(path):
                program = PROGRAMS.get(os.path.basename(name), None)
                if program is None:
                    continue
                for flag in flags:
                    checked += 1
                    self.assertIn(flag, known[program], f"{os.path.relpath(path, SOURCE)}: {name} {flag}")
        self.assertGreater(checked, 30, "the parser found too few flags to be checking anything")


INSTALLED = ["bin/molecube-master", "bin/molecube-worker", "bin/molecube-sim", "bin/molecube-run-master",
             "bin/molecube-view", "share/molecube-evo/experiments/quick.pbtxt",
             "share/molecube-evo/experiments/paper.pbtxt", "share/molecube-evo/examples/walker.pbtxt",
             "share/doc/molecube-evo/README.md", "share/doc/molecube-evo/deploy.md",
             "lib/systemd/system/molecube-worker@.service"]


class InstallRules(unittest.TestCase):
    def test_install_layout(self):
        prefix = tempfile.mkdtemp(prefix="molecube-install-")
        try:
            build = os.path.dirname(os.path.abspath(BIN))
            subprocess.run(["cmake", "--install", build, "--prefix", prefix], check=True, capture_output=True)
            for path in INSTALLED:
                self.assertTrue(os.path.isfile(os.path.join(prefix, path)), f"cmake --install puts no {path}")
            for program in ("molecube-master", "molecube-worker", "molecube-sim", "molecube-run-master"):
                self.assertTrue(os.access(os.path.join(prefix, "bin", program), os.X_OK), program)
            # The installed launcher runs the installed master (MOLECUBE_BIN unset):
            # a config that does not exist is the master's own error, naming the file.
            env = {k: v for k, v in os.environ.items() if k != "MOLECUBE_BIN"}
            ran = subprocess.run([os.path.join(prefix, "bin", "molecube-run-master"), "/nonexistent.pbtxt",
                                  os.path.join(prefix, "run")], env=env, capture_output=True, text=True)
            self.assertIn("/nonexistent.pbtxt: cannot open", ran.stderr + ran.stdout, ran.stderr)
            self.assertEqual(ran.returncode, 2)
            # The Python package, where Debian's python3 looks under the prefix
            # (lib/python3.X/dist-packages), imports and simulates from there.
            version = "python%d.%d" % sys.version_info[:2]
            site = os.path.join(prefix, "lib", version, "dist-packages")
            self.assertTrue(os.path.isfile(os.path.join(site, "molecube", "__init__.py")), site)
            env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
            env["PYTHONPATH"] = site
            ran = subprocess.run([sys.executable, "-c", "import molecube; print(molecube.__file__); "
                                  "print(molecube.simulate(molecube.Genome.random(3)).status)"],
                                 env=env, cwd=prefix, capture_output=True, text=True)
            self.assertEqual(ran.returncode, 0, ran.stderr)
            self.assertEqual(ran.stdout.split(), [os.path.join(site, "molecube", "__init__.py"), "OK"])
        finally:
            shutil.rmtree(prefix, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
