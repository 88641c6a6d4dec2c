"""What the container tests share: podman with the settings this kind of
machine needs (a containers.conf the tests write, the machine's own left
alone), the runtime image and the Debian packages built once per test run
by the fixture test (test_setup.py), and the local run of
experiments/quick.pbtxt that every run in a container must equal."""
import json
import os
import shutil
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "integration"))
from service_harness import BIN, SOURCE  # noqa: E402,F401

SKIP = 77
BUILD = os.path.dirname(os.path.abspath(BIN))
STATE = os.path.join(BUILD, "container-tests")   # the fixture's products
PACKAGES = os.path.join(STATE, "packages")
IMAGE = "localhost/molecube-evo:latest"
BASE = "localhost/debian:12"
GENERATIONS = 3
QUICK = "/usr/share/molecube-evo/experiments/quick.pbtxt"  # as the package installs it

# The default ulimits fail here with "setrlimit: Operation not permitted",
# crun refuses the hybrid cgroup layout, and systemd does not manage the
# containers' cgroups: so no ulimits, runc, cgroupfs.
CONTAINERS_CONF = """[containers]
default_ulimits = []
[engine]
cgroup_manager = "cgroupfs"
runtime = "runc"
[network]
network_backend = "netavark"
"""


def podman_env():
    os.makedirs(STATE, exist_ok=True)
    conf = os.path.join(STATE, "containers.conf")
    with open(conf, "w") as f:
        f.write(CONTAINERS_CONF)
    return dict(os.environ, CONTAINERS_CONF=conf)


def podman(*args, check=True, timeout=600, input=None):
    result = subprocess.run(["podman", *args], env=podman_env(), capture_output=True, text=True,
                            timeout=timeout, input=input)
    if check and result.returncode != 0:
        raise AssertionError(f"podman {' '.join(args)} failed (exit {result.returncode}):\n"
                             f"{result.stdout}\n{result.stderr}")
    return result


def why_no_containers():
    """None when podman can run containers here, else the reason."""
    if shutil.which("podman") is None:
        return "podman is not installed (deploy/bootstrap.sh --with-cluster-tests installs it)"
    if os.geteuid() != 0:
        return "the container tests run rootful podman and need root"
    info = subprocess.run(["podman", "info"], env=podman_env(), capture_output=True, text=True)
    if info.returncode != 0:
        return f"podman cannot run here: {info.stderr.strip()}"
    return None


def main():
    """unittest.main with the cluster tests' skip rule: exit 77 with the
    reason when podman cannot run containers at all, never otherwise."""
    reason = why_no_containers()
    if reason:
        print(f"SKIPPED: {reason}")
        sys.exit(SKIP)
    result = unittest.main(exit=False).result
    sys.exit(0 if result.wasSuccessful() and not result.skipped else 1)


def package(name):
    """The path of the fixture's .deb of that package name."""
    for entry in sorted(os.listdir(PACKAGES)):
        if entry.startswith(name + "_") and entry.endswith(".deb"):
            return os.path.join(PACKAGES, entry)
    raise AssertionError(f"no {name}_*.deb in {PACKAGES}: run the fixture test container_setup first")


def local_summary():
    """summary.json of the local run the fixture made (quick.pbtxt,
    GENERATIONS generations, host binaries, local workers)."""
    with open(os.path.join(STATE, "local", "summary.json")) as f:
        return json.load(f)


def assert_same_run(test, summary_path):
    """The run whose summary.json is at that path is the local run: the same
    population digest, best fitness and number of generations."""
    with open(summary_path) as f:
        summary = json.load(f)
    local = local_summary()
    for key in ("population_digest", "best_fitness", "generations", "evaluations"):
        test.assertEqual(summary[key], local[key], f"{key} of {summary_path}")


def make_keys(directory, uid=1000):
    """master and worker key pairs (molecube-master keygen), owned by the
    containers' user so that it can read them with mode 0600."""
    os.makedirs(directory, exist_ok=True)
    for name in ("master", "worker"):
        subprocess.run([f"{BIN}/molecube-master", "keygen", os.path.join(directory, name)],
                       check=True, capture_output=True)
    for entry in os.listdir(directory):
        os.chown(os.path.join(directory, entry), uid, uid)
    os.chown(directory, uid, uid)
    return directory


def remove_containers(*names):
    for name in names:
        podman("rm", "--force", "--time", "5", name, check=False)


def logs(name):
    result = podman("logs", name, check=False)
    return f"--- podman logs {name} ---\n{result.stdout}{result.stderr}"


def wait_exit(name, timeout):
    """The container's exit code once it has stopped."""
    try:
        result = podman("wait", name, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise AssertionError(f"{name} still running after {timeout} s\n{logs(name)}")
    return int(result.stdout.strip().splitlines()[-1])
