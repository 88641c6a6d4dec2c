#!/usr/bin/python3
"""`molecube-master campaign`: three seeds of experiments/quick.pbtxt on one
set of local workers. Each seed's run is the run a solo `molecube-master
--seed S` makes: the same digest, and the same genomes, fitness, parents
and trials in every row (only the worker and timing columns may differ).
A campaign killed with SIGKILL (master and workers) resumes with
`--resume` to that same result. Bad campaign input is refused with exit 2
before anything is made. With --verify-elites every run of a campaign
verifies its kept set: a lying worker among the pool's is caught and
dropped, and each run stores the honest results of its solo run."""
import json
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN, INDIVIDUAL_COLUMNS, SOURCE, Run, free_port, serve_with_a_liar, stored  # noqa: E402

QUICK = os.path.join(SOURCE, "experiments", "quick.pbtxt")
SEEDS = (1, 2, 3)
# Small, so that the whole test stays within a minute or two on 2 cores.
OVERRIDES = ["--population", "16", "--generations", "4"]

# The columns a campaign may change: who simulated, when and how long.
NOT_COMPARED = {"sim_wall_ms", "worker", "completed_at", "wall_seconds", "requeued", "workers"}


def rows(run_dir, table, order, skip=()):
    with sqlite3.connect(f"file:{run_dir}/run.db?mode=ro", uri=True) as db:
        columns = [c[1] for c in db.execute(f"PRAGMA table_info({table})")
                   if c[1] not in NOT_COMPARED and c[1] not in skip]
        return columns, db.execute(f"SELECT {', '.join(columns)} FROM {table} ORDER BY {order}").fetchall()


def digest(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)["population_digest"]


def campaign(run_dir, *extra, timeout=600):
    return subprocess.run([f"{BIN}/molecube-master", "campaign", "--run-dir", run_dir, "--workers", "2",
                           "--log-level", "info", *extra],
                          capture_output=True, text=True, timeout=timeout)


class SameAsSolo(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scratch = tempfile.mkdtemp(prefix="molecube-campaign-")
        cls.solo = {}
        for seed in SEEDS:
            run_dir = os.path.join(cls.scratch, f"solo-{seed}")
            ran = subprocess.run([f"{BIN}/molecube-master", "--config", QUICK, "--run-dir", run_dir,
                                  "--seed", str(seed), "--workers", "2", "--log-level", "warn",
                                  *OVERRIDES], capture_output=True, text=True, timeout=300)
            assert ran.returncode == 0, ran.stderr
            cls.solo[seed] = run_dir

    def assertSameRun(self, run_dir, solo_dir, resumed=False):
        self.assertEqual(digest(run_dir), digest(solo_dir), run_dir)
        # A resumed run reuses the results saved before the kill, so its
        # generation's simulation count may be lower.
        skip = ("simulations",) if resumed else ()
        for table, order in (("individual", "generation, rank"),
                             ("individual_trial", "generation, rank, trial"),
                             ("generation", "generation")):
            here = rows(run_dir, table, order, skip)
            there = rows(solo_dir, table, order, skip)
            self.assertEqual(here[0], there[0])
            self.assertGreater(len(here[1]), 0, table)
            self.assertEqual(here[1], there[1], f"{run_dir}: {table} differs from the solo run")

    def test_each_run_equals_its_solo_run(self):
        run_dir = os.path.join(self.scratch, "campaign")
        ran = campaign(run_dir, "--config", QUICK, "--seeds", "3", *OVERRIDES)
        self.assertEqual(ran.returncode, 0, ran.stderr)
        self.assertIn("3/3 runs done", ran.stderr)
        for seed in SEEDS:
            self.assertSameRun(os.path.join(run_dir, f"quick-seed-{seed}"), self.solo[seed])
        # The statistics across the seeds read it as it is.
        report = subprocess.run([f"{BIN}/molecube-master", "report", "--campaign", run_dir, "--no-plot"],
                                capture_output=True, text=True, timeout=120)
        self.assertEqual(report.returncode, 0, report.stderr)
        self.assertTrue(os.path.getsize(os.path.join(run_dir, "campaign.csv")) > 0)
        # Run again, it has nothing to do; resumed, it says all is complete.
        again = campaign(run_dir, "--config", QUICK, "--seeds", "3")
        self.assertEqual(again.returncode, 2)
        self.assertIn("--resume", again.stderr)
        done = campaign(run_dir, "--resume")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("every run of the campaign is complete", done.stderr)

    def test_a_killed_campaign_resumes_to_the_same_result(self):
        run_dir = os.path.join(self.scratch, "killed")
        log_path = os.path.join(self.scratch, "killed.log")
        with open(log_path, "w") as log:
            master = subprocess.Popen(
                [f"{BIN}/molecube-master", "campaign", "--config", QUICK, "--seeds", "3", "--run-dir",
                 run_dir, "--workers", "2", "--parallel-runs", "2", *OVERRIDES],
                stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        # Kill master and workers (one process group) once some generations
        # of some runs are saved, and others are not.
        deadline = time.time() + 300
        while time.time() < deadline:
            with open(log_path) as f:
                if f.read().count(" generation ") >= 5:
                    break
            if master.poll() is not None:
                self.fail("the campaign ended before it was killed:\n" + open(log_path).read())
            time.sleep(0.05)
        os.killpg(master.pid, signal.SIGKILL)
        master.wait()
        finished = [s for s in SEEDS if os.path.exists(os.path.join(run_dir, f"quick-seed-{s}", "summary.json"))]
        self.assertLess(len(finished), 3, "killed too late: every run had finished")
        resumed = campaign(run_dir, "--resume")
        self.assertEqual(resumed.returncode, 0, resumed.stderr)
        for seed in SEEDS:
            self.assertSameRun(os.path.join(run_dir, f"quick-seed-{seed}"), self.solo[seed], resumed=True)


class CampaignInput(unittest.TestCase):
    def refused(self, *argv):
        scratch = tempfile.mkdtemp(prefix="molecube-campaign-input-")
        run_dir = os.path.join(scratch, "c")
        ran = subprocess.run([f"{BIN}/molecube-master", "campaign", "--run-dir", run_dir, "--workers", "0",
                              *argv], capture_output=True, text=True, timeout=60)
        self.assertEqual(ran.returncode, 2, ran.stderr)
        self.assertFalse(os.path.exists(run_dir), argv)
        return ran.stderr

    def test_bad_input_is_refused_before_anything_is_made(self):
        self.assertIn("--seeds", self.refused("--config", QUICK))
        self.assertIn("--config", self.refused("--seeds", "2"))
        self.assertIn("--seed does not apply", self.refused("--config", QUICK, "--seeds", "2", "--seed", "4"))
        self.assertIn("no campaign.json", self.refused("--resume"))
        self.assertIn("/nonexistent.pbtxt", self.refused("--config", "/nonexistent.pbtxt", "--seeds", "2"))
        self.assertIn("--allow-keys", self.refused("--config", QUICK, "--seeds", "2", "--bind", "tcp://0.0.0.0:0"))
        twice = self.refused("--config", QUICK, "--config", QUICK, "--seeds", "2")
        self.assertIn("two --config files are named quick", twice)


# One trial, short simulations: seconds per run on 2 cores.
VERIFY_EXPERIMENT = """
name: "verify"
seed: 1
population_size: 16
min_modules: 3
max_modules: 8
stop { generations: 3 }
sim { motion_s: 5 }
"""
class VerifyElites(unittest.TestCase):
    def test_a_liar_in_the_pool_is_caught_and_every_run_stays_honest(self):
        run = Run(VERIFY_EXPERIMENT)
        try:
            solo = {}
            for seed in (1, 2):
                solo[seed] = run.path(f"solo-{seed}")
                ran = subprocess.run([f"{BIN}/molecube-master", "--config", run.config, "--run-dir",
                                      solo[seed], "--seed", str(seed), "--workers", "2",
                                      "--log-level", "warn"], capture_output=True, text=True, timeout=120)
                self.assertEqual(ran.returncode, 0, ran.stderr)
            run.endpoint = f"tcp://127.0.0.1:{free_port()}"
            campaign_dir = run.path("campaign")
            master = run.start("campaign", [
                f"{BIN}/molecube-master", "campaign", "--config", run.config, "--seeds", "2",
                "--run-dir", campaign_dir, "--workers", "0", "--bind", run.endpoint,
                "--verify-elites"])
            # The liar first, so that both runs' first generations go to it.
            log, liar_id = serve_with_a_liar(self, run, master)
            self.assertIn("2/2 runs done", log)
            # Each strike is in the run.db of the run whose results caught it.
            suspects = []
            verifications = 0
            sql = f"SELECT {INDIVIDUAL_COLUMNS} FROM individual ORDER BY generation, rank"
            for seed in (1, 2):
                run_dir = os.path.join(campaign_dir, f"experiment-seed-{seed}")
                suspects += [w for (w,) in stored(run_dir, "SELECT worker FROM suspect_worker")]
                with open(os.path.join(run_dir, "summary.json")) as f:
                    summary = json.load(f)
                verifications += summary["session"]["verifications"]
                self.assertEqual(summary["population_digest"], digest(solo[seed]), run_dir)
                # Every creature of every generation, not only the final
                # digest: no lie was kept.
                self.assertEqual(stored(run_dir, sql), stored(solo[seed], sql), run_dir)
            self.assertGreaterEqual(len(suspects), 2)
            self.assertEqual(set(suspects), {liar_id})
            self.assertGreater(verifications, 0)
        finally:
            run.close()


if __name__ == "__main__":
    unittest.main()
