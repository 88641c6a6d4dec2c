#!/usr/bin/python3
"""`molecube-master report --campaign D` over a dir of real runs
(CONFIG-seed-S, two configurations of three seeds each): campaign.csv has a
row per configuration and generation whose mean and median over the seeds
are those of the runs' stored best and median fitness, and whose interval
holds the mean; the figures are drawn; the comparison at the last
generation is printed. The statistics themselves are unit-tested against
known values (tests/master/seed_statistics_test.cc)."""
import csv
import os
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN  # noqa: E402

CONFIG = """
name: "{name}"
seed: 1
population_size: {population}
min_modules: 4
max_modules: 8
stop {{ generations: 3 }}
"""


def stored(run_dir, column):
    with sqlite3.connect(f"file:{run_dir}/run.db?mode=ro", uri=True) as db:
        return [v for (v,) in db.execute(f"SELECT {column} FROM generation ORDER BY generation")]


class CampaignReport(unittest.TestCase):
    def test_statistics_over_seeds(self):
        scratch = tempfile.mkdtemp(prefix="molecube-campaign-")
        campaign = os.path.join(scratch, "campaign")
        runs = {}
        for name, population in (("wide", 16), ("narrow", 8)):
            config = os.path.join(scratch, f"{name}.pbtxt")
            with open(config, "w") as f:
                f.write(CONFIG.format(name=name, population=population))
            for seed in (1, 2, 3):
                run_dir = os.path.join(campaign, f"{name}-seed-{seed}")
                ran = subprocess.run([f"{BIN}/molecube-master", "--config", config, "--run-dir", run_dir,
                                      "--seed", str(seed), "--workers", "2", "--log-level", "warn"],
                                     capture_output=True, text=True, timeout=300)
                self.assertEqual(ran.returncode, 0, ran.stderr)
                runs.setdefault(name, []).append(run_dir)
        report = subprocess.run([f"{BIN}/molecube-master", "report", "--campaign", campaign],
                                capture_output=True, text=True, timeout=120)
        self.assertEqual(report.returncode, 0, report.stderr)
        for name in ("campaign.csv", "campaign.png", "campaign.svg"):
            self.assertTrue(os.path.getsize(os.path.join(campaign, name)) > 0, name)
        self.assertIn("Best fitness at generation 2", report.stdout)
        self.assertRegex(report.stdout,
                         r"narrow vs wide: U = [\d.]+, p = [\d.]+ exact, A12 = [\d.]+")
        with open(os.path.join(campaign, "campaign.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([(r["config"], int(r["generation"])) for r in rows],
                         [(c, g) for c in ("narrow", "wide") for g in range(3)])
        for row in rows:
            dirs = runs[row["config"]]
            g = int(row["generation"])
            best = [stored(d, "best")[g] for d in dirs]
            median = [stored(d, "median")[g] for d in dirs]
            self.assertEqual(int(row["seeds"]), 3)
            self.assertAlmostEqual(float(row["best_mean"]), statistics.mean(best), places=12)
            self.assertAlmostEqual(float(row["best_median"]), statistics.median(best), places=12)
            self.assertAlmostEqual(float(row["median_mean"]), statistics.mean(median), places=12)
            low, high = float(row["best_ci_low"]), float(row["best_ci_high"])
            self.assertLessEqual(low, statistics.mean(best))
            self.assertGreaterEqual(high, statistics.mean(best))
            # Student's t with 2 degrees of freedom: half-width 4.3027 s / sqrt(3).
            half = 4.302652729749464 * statistics.stdev(best) / 3 ** 0.5
            self.assertAlmostEqual(high - low, 2 * half, places=9)
        # --out: the same files elsewhere (a campaign dir its reader cannot write).
        out = os.path.join(campaign, "elsewhere")
        again = subprocess.run([f"{BIN}/molecube-master", "report", "--campaign", campaign, "--out", out,
                                "--no-plot"], capture_output=True, text=True, timeout=120)
        self.assertEqual(again.returncode, 0, again.stderr)
        with open(os.path.join(out, "campaign.csv")) as f, open(os.path.join(campaign, "campaign.csv")) as g:
            self.assertEqual(f.read(), g.read())

    def test_not_a_campaign(self):
        empty = tempfile.mkdtemp(prefix="molecube-campaign-")
        report = subprocess.run([f"{BIN}/molecube-master", "report", "--campaign", empty],
                                capture_output=True, text=True, timeout=60)
        self.assertEqual(report.returncode, 2)
        self.assertIn(f"--campaign {empty}: no run dir in it", report.stderr + report.stdout)


if __name__ == "__main__":
    unittest.main()
