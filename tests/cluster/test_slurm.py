#!/usr/bin/python3
"""The project's own sbatch script on a real single-node Slurm cluster
started by the test (munge, slurmctld, slurmd on this machine): the run
completes with the population_digest of a local run with the same seed.
Exits 77 (ctest: skipped) with a message when Slurm cannot be started."""
import os
import pwd
import shutil
import subprocess
import sys
import tempfile
import json
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "integration"))
from service_harness import BIN, SOURCE, free_port, run_to_completion  # noqa: E402

SKIP = 77
EXPERIMENT = """
name: "slurm"
seed: 33
population_size: 48
min_modules: 4
max_modules: 8
stop { generations: 3 }
"""


def skip(why):
    print(f"SKIPPED: {why}")
    sys.exit(SKIP)


class SlurmCluster:
    """munge + slurmctld + slurmd for one node, configured in a scratch folder."""

    def __init__(self, scratch):
        self.scratch = scratch
        self.conf = os.path.join(scratch, "slurm.conf")
        self.pids = []
        for sub in ("state", "spool"):
            os.makedirs(os.path.join(scratch, sub), exist_ok=True)
        with open(self.conf, "w") as f:
            f.write("\n".join([
                "ClusterName=molecube-test", "SlurmctldHost=localhost", "SlurmUser=root",
                "SlurmdUser=root", "AuthType=auth/munge", "CredType=cred/munge", "MpiDefault=none",
                "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none",
                "JobAcctGatherType=jobacct_gather/none",
                "AccountingStorageType=accounting_storage/none", "SchedulerType=sched/backfill",
                "SelectType=select/cons_tres", "SelectTypeParameters=CR_Core", "ReturnToService=2",
                f"SlurmctldPort={free_port()}", f"SlurmdPort={free_port()}",
                f"StateSaveLocation={scratch}/state", f"SlurmdSpoolDir={scratch}/spool",
                f"SlurmctldPidFile={scratch}/slurmctld.pid", f"SlurmdPidFile={scratch}/slurmd.pid",
                f"SlurmctldLogFile={scratch}/slurmctld.log", f"SlurmdLogFile={scratch}/slurmd.log",
                f"NodeName=localhost NodeAddr=127.0.0.1 CPUs={os.cpu_count()} State=UNKNOWN",
                "PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP", ""]))
        self.env = dict(os.environ, SLURM_CONF=self.conf)

    def start(self):
        if subprocess.run(["pgrep", "-x", "munged"], capture_output=True).returncode != 0:
            os.makedirs("/run/munge", exist_ok=True)
            shutil.chown("/run/munge", "munge", "munge")
            subprocess.run(["runuser", "-u", "munge", "--", "/usr/sbin/munged"], check=True)
            self.munged_started = True
            with open("/run/munge/munged.pid") as f:
                self.pids.append(int(f.read()))
        subprocess.run(["slurmctld", "-f", self.conf], check=True, env=self.env)
        self.pids.append(self.read_pid("slurmctld.pid"))
        subprocess.run(["slurmd", "-f", self.conf, "-N", "localhost"], check=True, env=self.env)
        self.pids.append(self.read_pid("slurmd.pid"))
        deadline = time.time() + 30
        while time.time() < deadline:
            state = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, env=self.env)
            if state.stdout.strip() in ("idle", "mixed"):
                return
            time.sleep(0.5)
        raise AssertionError("the Slurm node never became idle:\n" + open(f"{self.scratch}/slurmctld.log").read())

    def read_pid(self, name):
        path = os.path.join(self.scratch, name)
        for _ in range(100):
            if os.path.exists(path):
                with open(path) as f:
                    text = f.read().strip()
                if text:
                    return int(text)
            time.sleep(0.05)
        raise AssertionError(f"no {path}")

    def stop(self):
        # Cancel what is left, then SIGTERM each daemon and wait for it (SIGKILL after 15 s).
        subprocess.run(["scancel", "--full", "--user", "root"], env=self.env, capture_output=True)
        for pid in reversed(self.pids):
            try:
                os.kill(pid, 15)
            except ProcessLookupError:
                continue
            deadline = time.time() + 15
            while time.time() < deadline and alive(pid):
                time.sleep(0.1)
            if alive(pid):
                os.kill(pid, 9)


def alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


class Slurm(unittest.TestCase):
    def test_sbatch_runs_the_experiment(self):
        scratch = tempfile.mkdtemp(prefix="molecube-slurm-")
        experiment = os.path.join(scratch, "experiment.pbtxt")
        with open(experiment, "w") as f:
            f.write(EXPERIMENT)
        local = run_to_completion([1], EXPERIMENT)
        cluster = SlurmCluster(scratch)
        try:
            cluster.start()
        except (subprocess.CalledProcessError, AssertionError, OSError) as e:
            cluster.stop()
            raise unittest.SkipTest(f"Slurm could not be started on this machine: {e}")
        try:
            run_dir = os.path.join(scratch, "run")
            env = dict(cluster.env, MOLECUBE_BIN=BIN, MOLECUBE_PORT=str(free_port()))
            started = time.time()
            job = subprocess.run(["sbatch", "--wait", "--nodes", "1", "-D", SOURCE,
                                  f"--output={scratch}/job.log",
                                  os.path.join(SOURCE, "deploy/slurm/molecube.sbatch"), experiment, run_dir],
                                 capture_output=True, text=True, env=env, timeout=600,
                                 cwd=SOURCE)  # as a user submits: from the checkout
            log = ""
            if os.path.exists(f"{scratch}/job.log"):
                with open(f"{scratch}/job.log") as f:
                    log = f.read()
            self.assertEqual(job.returncode, 0, job.stdout + job.stderr + log)
            with open(os.path.join(run_dir, "summary.json")) as f:
                summary = json.load(f)
            self.assertEqual(summary["population_digest"], local["population_digest"], log)
            self.assertIn("CURVE", log)
            print(f"sbatch run: {time.time() - started:.1f} s, digest {summary['population_digest']}")

            # The same job again, as after a requeue: it resumes the run dir (which is
            # complete, so there is nothing left to do).
            again = subprocess.run(["sbatch", "--wait", "--nodes", "1", f"--output={scratch}/again.log",
                                    os.path.join(SOURCE, "deploy/slurm/molecube.sbatch"), experiment, run_dir],
                                   capture_output=True, text=True, env=env, timeout=600, cwd=SOURCE)
            with open(f"{scratch}/again.log") as f:
                again_log = f.read()
            self.assertEqual(again.returncode, 0, again_log)
            self.assertIn("holds a run: resuming it", again_log)
            self.assertIn("already complete", again_log)

            # Workers as a job array joining a master that runs outside Slurm.
            keys = os.path.join(scratch, "array-worker")
            subprocess.run([f"{BIN}/molecube-master", "keygen", keys], check=True, capture_output=True)
            outside = os.path.join(scratch, "outside")
            port = free_port()
            with open(os.path.join(scratch, "outside-master.log"), "w") as out:
                master = subprocess.Popen([f"{BIN}/molecube-master", "--config", experiment, "--run-dir", outside,
                                           "--bind", f"tcp://0.0.0.0:{port}", "--workers", "0",
                                           "--allow-keys", keys + ".public"], stdout=out, stderr=subprocess.STDOUT)
            for _ in range(100):
                if os.path.exists(os.path.join(outside, "master.public")):
                    break
                time.sleep(0.1)
            array = subprocess.run(["sbatch", "--array=0-1", f"--output={scratch}/array-%a.log",
                                    os.path.join(SOURCE, "deploy/slurm/workers.sbatch"), f"tcp://127.0.0.1:{port}",
                                    keys, os.path.join(outside, "master.public")],
                                   capture_output=True, text=True, env=env, timeout=60, cwd=SOURCE)
            self.assertEqual(array.returncode, 0, array.stderr)
            self.assertEqual(master.wait(timeout=600), 0)
            with open(os.path.join(outside, "summary.json")) as f:
                self.assertEqual(json.load(f)["population_digest"], local["population_digest"])
            with open(os.path.join(scratch, "outside-master.log")) as f:
                self.assertGreaterEqual(f.read().count("joined"), 1)
        finally:
            cluster.stop()


if __name__ == "__main__":
    missing = [tool for tool in ("slurmctld", "slurmd", "sbatch", "munged") if not shutil.which(tool)
               and not os.path.exists(f"/usr/sbin/{tool}")]
    if missing:
        skip(f"Slurm is not installed ({', '.join(missing)} missing); deploy/bootstrap.sh --with-cluster-tests installs it")
    if os.geteuid() != 0:
        skip("starting munge and the Slurm daemons needs root")
    try:
        pwd.getpwnam("munge")
    except KeyError:
        skip("no munge user (is munge installed?)")
    result = unittest.main(exit=False).result
    if result.skipped and result.wasSuccessful():
        skip(result.skipped[0][1])
    sys.exit(0 if result.wasSuccessful() else 1)
