#!/usr/bin/python3
"""deploy/systemd/molecube-worker@.service as the package installs it, run by
a real systemd: a Debian 12 container with systemd as PID 1 (podman's
systemd mode) and the molecube-evo package installed. `systemctl start
molecube-worker@test` starts a worker that connects to a master outside the
container (on the host, CURVE), serves it tasks, and `systemctl stop` makes
it hand its queued tasks back; a host worker then finishes the run, which
ends with the local run's digest."""
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

from container_harness import (BASE, assert_same_run, logs, main, package, podman,
                               remove_containers)

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "integration"))
from service_harness import BIN, SOURCE, Run, free_port  # noqa: E402

IMAGE = "localhost/molecube-evo-systemd:test"
CONTAINER = "molecube-test-systemd"
CONTAINERFILE = f"""FROM {BASE}
COPY molecube-evo.deb /tmp/
RUN apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \\
      systemd /tmp/molecube-evo.deb && rm -rf /tmp/molecube-evo.deb /var/lib/apt/lists/*
CMD ["/lib/systemd/systemd"]
"""


def in_container(*argv, check=True):
    return podman("exec", CONTAINER, *argv, check=check, timeout=120)


class Systemd(unittest.TestCase):
    def setUp(self):
        remove_containers(CONTAINER)
        context = tempfile.mkdtemp(prefix="molecube-systemd-image-")
        shutil.copy(package("molecube-evo"), os.path.join(context, "molecube-evo.deb"))
        with open(os.path.join(context, "Containerfile"), "w") as f:
            f.write(CONTAINERFILE)
        podman("build", "--network", "host", "--tag", IMAGE, context, timeout=1200)
        # Host network: the worker reaches the master on the host's loopback.
        podman("run", "--detach", "--name", CONTAINER, "--systemd", "always", "--network", "host", IMAGE)
        deadline = time.time() + 90
        state = ""
        while time.time() < deadline:
            state = in_container("systemctl", "is-system-running", check=False).stdout.strip()
            if state in ("running", "degraded"):
                break
            time.sleep(1)
        self.assertIn(state, ("running", "degraded"), logs(CONTAINER))

    def tearDown(self):
        remove_containers(CONTAINER)

    def install_instance(self, run, keys):
        """/etc/molecube/test.* as docs/deploy.md's systemd section says."""
        env = f"MOLECUBE_ENDPOINT={run.endpoint}\nMOLECUBE_THREADS=1\n"
        podman("exec", "-i", CONTAINER, "sh", "-c", "cat > /etc/molecube/test.env", input=env)
        podman("cp", f"{keys}/worker.secret", f"{CONTAINER}:/etc/molecube/test.secret")
        podman("cp", f"{run.run_dir}/master.public", f"{CONTAINER}:/etc/molecube/test-master.public")
        in_container("chown", "molecube:molecube", "/etc/molecube/test.secret")
        in_container("chmod", "0600", "/etc/molecube/test.secret")

    def test_unit_serves_and_hands_back(self):
        scratch = tempfile.mkdtemp(prefix="molecube-systemd-")
        subprocess.run([f"{BIN}/molecube-master", "keygen", f"{scratch}/worker"], check=True,
                       capture_output=True)
        with open(os.path.join(SOURCE, "experiments", "quick.pbtxt")) as f:
            run = Run(experiment=f.read())
        try:
            run.start_master(port=free_port(), extra=["--generations", "3", "--allow-keys",
                                                      f"{scratch}/worker.public"])
            run.wait_for_log(run.master, "CURVE")
            self.install_instance(run, scratch)
            in_container("systemctl", "start", "molecube-worker@test")
            run.wait_for_log(run.master, r"worker \S+ joined", timeout=60)
            run.wait_for_log(run.master, r"generation +0:", timeout=300)  # it served a whole generation
            self.assertEqual(in_container("systemctl", "is-active", "molecube-worker@test").stdout.strip(),
                             "active")
            in_container("systemctl", "stop", "molecube-worker@test")
            # Mid-generation: one task running (it finishes), one queued (handed back).
            run.wait_for_log(run.master, r"leaves \(worker stopping\), handing back [1-9]\d* task", timeout=60)
            state = in_container("systemctl", "is-active", "molecube-worker@test", check=False).stdout.strip()
            self.assertEqual(state, "inactive", in_container("journalctl", "-u", "molecube-worker@test",
                                                             check=False).stdout)
            run.start_worker("host-worker", threads=2, extra=["--curve-secret", f"{scratch}/worker.secret",
                                                               "--master-key", f"{run.run_dir}/master.public"])
            self.assertEqual(run.wait(run.master, timeout=600), 0, run.log(run.master))
            assert_same_run(self, os.path.join(run.run_dir, "summary.json"))
        finally:
            run.close()


if __name__ == "__main__":
    main()
