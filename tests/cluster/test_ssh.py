#!/usr/bin/python3
"""deploy/ssh/start-workers.sh and stop-workers.sh against a real sshd
started by the test on this machine (its own host key, port and
authorized key): the workers serve a CURVE master to the end of its run
with the local run's digest, and stop-workers.sh leaves none behind.
Exit 77 (skipped) without root or sshd."""
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "integration"))
from service_harness import BIN, SOURCE, Run, free_port, run_to_completion  # noqa: E402

SKIP = 77


class Sshd:
    def __init__(self, scratch):
        self.scratch = scratch
        self.port = free_port()
        for key in ("host", "client"):
            subprocess.run(["ssh-keygen", "-q", "-t", "ed25519", "-N", "", "-f", f"{scratch}/{key}"], check=True)
        shutil.copy(f"{scratch}/client.pub", f"{scratch}/authorized_keys")
        os.chmod(f"{scratch}/authorized_keys", 0o600)
        with open(f"{scratch}/sshd_config", "w") as f:
            f.write(f"Port {self.port}\nListenAddress 127.0.0.1\nHostKey {scratch}/host\n"
                    f"AuthorizedKeysFile {scratch}/authorized_keys\nPidFile {scratch}/sshd.pid\n"
                    "PermitRootLogin prohibit-password\nPasswordAuthentication no\nUsePAM no\n"
                    "StrictModes no\n")
        os.makedirs("/run/sshd", exist_ok=True)
        subprocess.run(["/usr/sbin/sshd", "-f", f"{scratch}/sshd_config", "-E", f"{scratch}/sshd.log"], check=True)
        self.options = (f"-p {self.port} -i {scratch}/client -o StrictHostKeyChecking=no "
                        "-o UserKnownHostsFile=/dev/null -o BatchMode=yes -o LogLevel=ERROR")

    def stop(self):
        with open(f"{self.scratch}/sshd.pid") as f:
            os.kill(int(f.read()), 15)


class Ssh(unittest.TestCase):
    def test_workers_over_ssh(self):
        local = run_to_completion([1])
        scratch = tempfile.mkdtemp(prefix="molecube-ssh-")
        try:
            sshd = Sshd(scratch)
        except (subprocess.CalledProcessError, OSError) as e:
            raise unittest.SkipTest(f"sshd could not be started on this machine: {e}")
        run = Run()
        try:
            with open(f"{scratch}/hosts", "w") as f:
                f.write("# the test's sshd\nroot@127.0.0.1\n")
            subprocess.run([f"{BIN}/molecube-master", "keygen", f"{scratch}/worker"], check=True, capture_output=True)
            env = dict(os.environ, SSH_OPTS=sshd.options, MOLECUBE_BIN=BIN, MOLECUBE_SSH_STATE=f"{scratch}/state")

            def start_workers():
                return subprocess.run([os.path.join(SOURCE, "deploy/ssh/start-workers.sh"), f"{scratch}/hosts",
                                       run.endpoint, f"{scratch}/worker", f"{run.run_dir}/master.public"],
                                      env=env, capture_output=True, text=True, timeout=60)

            # 1. A whole run served by a worker started over SSH.
            port = free_port()
            run.start_master(port=port, extra=["--allow-keys", f"{scratch}/worker.public"])
            run.wait_for_log(run.master, "CURVE")
            started = start_workers()
            self.assertEqual(started.returncode, 0, started.stderr)
            self.assertIn("1 worker(s) started", started.stdout)
            self.assertEqual(run.wait(run.master), 0, run.log(run.master))
            self.assertEqual(run.summary()["population_digest"], local["population_digest"])

            # 2. stop-workers.sh stops a worker in the middle of a long run.
            run.start_master(run_dir="long", port=port, extra=[
                "--allow-keys", f"{scratch}/worker.public", "--generations", "200"])
            run.wait_for_log(run.master, "CURVE")
            self.assertEqual(start_workers().returncode, 0)
            run.wait_for_log(run.master, "joined")
            with open(f"{scratch}/state/workers") as f:
                pid = int(f.read().split()[-1])  # the last one started
            stopped = subprocess.run([os.path.join(SOURCE, "deploy/ssh/stop-workers.sh")], env=env,
                                     capture_output=True, text=True, timeout=90)
            self.assertEqual(stopped.returncode, 0, stopped.stderr)
            self.assertIn(f"stopped the worker on root@127.0.0.1 (pid {pid})", stopped.stdout)
            run.wait_for_log(run.master, "leaves \\(worker stopping\\)")
            deadline = time.time() + 10
            while time.time() < deadline and os.path.exists(f"/proc/{pid}"):
                time.sleep(0.1)
            self.assertFalse(os.path.exists(f"/proc/{pid}") and open(f"/proc/{pid}/stat").read().split()[2] != "Z")
        finally:
            run.close()
            sshd.stop()


if __name__ == "__main__":
    if os.geteuid() != 0:
        print("SKIPPED: the test's sshd needs root")
        sys.exit(SKIP)
    if not os.path.exists("/usr/sbin/sshd") or not shutil.which("ssh"):
        print("SKIPPED: openssh-server is not installed (deploy/bootstrap.sh --with-cluster-tests)")
        sys.exit(SKIP)
    result = unittest.main(exit=False).result
    if result.skipped and result.wasSuccessful():
        print(f"SKIPPED: {result.skipped[0][1]}")
        sys.exit(SKIP)
    sys.exit(0 if result.wasSuccessful() else 1)
