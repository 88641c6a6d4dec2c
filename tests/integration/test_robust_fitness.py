#!/usr/bin/python3
"""Integration tests of robust fitness (SimConfig.trials): real masters and
workers, real physics. Trial k meets the same perturbation on any number of
workers and for every genome (molecube-sim, which draws it itself, gives
every stored trial's fitness bit for bit); a master killed mid-generation
resumes with the saved trial results reused and ends with the digest of the
uninterrupted run; report's best.pbtxt reproduces the stored fitness with no
other file. Each class is one ctest test."""
import json
import os
import signal
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN, Run  # noqa: E402

SIM = """sim {
  rest_s: 2
  motion_s: 6
  trials { count: 3 friction_range: 0.05 torque_range: 0.05 mass_range: 0.05 tilt_deg: 1
           rest_angle_deg: 3 }
}
"""
ROBUST_EXPERIMENT = """
name: "robust"
seed: 31
population_size: 32
min_modules: 4
max_modules: 8
stop { generations: 3 }
""" + SIM
# Resume's: generation 1 long enough (288 trials) that the workers are
# frozen while it runs, not after it is saved whole.
RESUME_EXPERIMENT = ROBUST_EXPERIMENT.replace("population_size: 32", "population_size: 96")

# Every column of a trial row that is a function of seed and config.
TRIAL_COLUMNS = "generation, rank, trial, fitness, status, reason, steps, metrics"
INDIVIDUAL_COLUMNS = "generation, rank, id, hash, fitness, fitness_spread, status, steps"


def rows(db_path, sql):
    import sqlite3
    with sqlite3.connect(f"file:{db_path}?mode=ro", uri=True) as db:
        return db.execute(sql).fetchall()


def run_master(run, name, workers, resume=False, extra=()):
    argv = [f"{BIN}/molecube-master", "--run-dir", run.run_dir, "--workers", str(workers)]
    argv += ["--resume"] if resume else ["--config", run.config]
    return run.start(name, argv + list(extra))


def finished(workers, experiment=ROBUST_EXPERIMENT):
    run = Run(experiment)
    run.run_dir = run.path("run")
    m = run_master(run, "master", workers)
    assert run.wait(m, timeout=240) == 0, run.log(m)
    return run


class SameTrials(unittest.TestCase):
    def test_trial_k_is_the_same_on_one_and_three_workers_and_for_every_genome(self):
        one, three = finished(1), finished(3)
        try:
            db1, db3 = (os.path.join(r.run_dir, "run.db") for r in (one, three))
            for sql in (f"SELECT {TRIAL_COLUMNS} FROM individual_trial ORDER BY generation, rank, trial",
                        f"SELECT {INDIVIDUAL_COLUMNS} FROM individual ORDER BY generation, rank",
                        "SELECT trial, perturbation FROM trial ORDER BY trial"):
                self.assertEqual(rows(db1, sql), rows(db3, sql), sql)
            self.assertEqual(one.summary()["population_digest"], three.summary()["population_digest"])
            self.assertEqual(len(rows(db1, "SELECT * FROM individual_trial")), 3 * 32 * 3)
            # Trial 0 is nominal; the others are drawn from the run's seed.
            perturbations = [json.loads(p) for (p,) in rows(db1, "SELECT perturbation FROM trial ORDER BY trial")]
            self.assertEqual(perturbations[0]["friction_scale"], 1.0)
            self.assertNotEqual(perturbations[1]["friction_scale"], perturbations[2]["friction_scale"])
            # The aggregate is the mean of the trials, the spread their deviation.
            for generation, rank, fitness, spread in rows(
                    db1, "SELECT generation, rank, fitness, fitness_spread FROM individual WHERE status = 'OK'"):
                trials = [f for (f,) in rows(db1, f"SELECT fitness FROM individual_trial WHERE generation = "
                                                  f"{generation} AND rank = {rank} ORDER BY trial")]
                self.assertEqual(fitness, sum(trials) / 3)
                mean = sum(trials) / 3
                self.assertAlmostEqual(spread, (sum((t - mean) ** 2 for t in trials) / 3) ** 0.5, places=12)

            # Every genome met the same perturbation k: molecube-sim, drawing
            # trial k from the stored config itself, gives each stored trial.
            sim_config = os.path.join(one.dir, "sim.pbtxt")
            with open(sim_config, "w") as f:
                f.write(SIM.replace("sim {", "", 1).rsplit("}", 1)[0].replace("trials {", "trials { seed: 31"))
            exported = subprocess.run([f"{BIN}/molecube-master", "report", "--run-dir", one.run_dir,
                                       "--export", "2"], capture_output=True, text=True, check=True)
            individuals = [json.loads(line) for line in exported.stdout.splitlines()]
            self.assertEqual(len(individuals), 32)
            for individual in individuals[::6]:
                genome = os.path.join(one.dir, f"genome-{individual['id']}.json")
                with open(genome, "w") as f:
                    json.dump(individual["genome"], f)
                sim = json.loads(subprocess.run([f"{BIN}/molecube-sim", genome, "--sim-config", sim_config,
                                                 "--json"], capture_output=True, text=True, check=True).stdout)
                self.assertEqual(sim["fitness"], individual["fitness"])
                self.assertEqual([t["fitness"] for t in sim["trials"]],
                                 [t["fitness"] for t in individual["trials"]])
                self.assertEqual([t["perturbation"] for t in sim["trials"]],
                                 [dict(p, mass_scales=p["mass_scales"][:individual["modules"]],
                                       rest_angles_deg=p["rest_angles_deg"][:individual["modules"]])
                                  for p in perturbations])
        finally:
            one.close()
            three.close()


class Resume(unittest.TestCase):
    def test_a_master_killed_mid_generation_reuses_the_saved_trials(self):
        reference = finished(2, RESUME_EXPERIMENT)
        crashed = Run(RESUME_EXPERIMENT)
        try:
            # Remote workers, so that they can be frozen mid-generation: the
            # master dies with some trials of generation 1 saved, not all.
            m = crashed.start_master(extra=["--log-level", "debug"])
            workers = [crashed.start_worker(f"worker{i}") for i in range(2)]
            crashed.wait_for_log(m, r"saved \d+ trial result\(s\) of generation 1", timeout=120)
            for w in workers:
                os.kill(w.pid, signal.SIGSTOP)
            m.kill()
            m.wait()
            for w in workers:
                w.kill()
                w.wait()
            db = os.path.join(crashed.run_dir, "run.db")
            saved = rows(db, "SELECT trial, COUNT(*) FROM saved_result GROUP BY trial ORDER BY trial")
            self.assertTrue(saved, "no trial result saved before the kill")
            self.assertTrue(any(trial > 0 for trial, _ in saved), saved)
            count = sum(n for _, n in saved)

            m = run_master(crashed, "session2", 2, resume=True)
            self.assertEqual(crashed.wait(m, timeout=240), 0, crashed.log(m))
            self.assertIn(f"{count} trial result(s) saved before the interruption will be reused",
                          crashed.log(m))
            self.assertEqual(crashed.summary()["population_digest"], reference.summary()["population_digest"])
            sql = f"SELECT {TRIAL_COLUMNS} FROM individual_trial ORDER BY generation, rank, trial"
            self.assertEqual(rows(db, sql), rows(os.path.join(reference.run_dir, "run.db"), sql))
        finally:
            reference.close()
            crashed.close()


class VerifyTrials(unittest.TestCase):
    def test_verify_elites_checks_every_trial_and_catches_a_liar(self):
        honest = finished(1)
        run = Run(ROBUST_EXPERIMENT)
        try:
            master = run.start_master(extra=["--verify-elites"])
            for i in range(2):
                run.start_worker(f"honest{i}")
            liar = run.start_lying_worker("liar")
            self.assertEqual(run.wait(master, timeout=280), 0, run.log(master))
            log = run.log(master)
            self.assertEqual(run.summary()["population_digest"], honest.summary()["population_digest"], log)
            self.assertRegex(log, rf"worker [^ ]+:{liar.pid} is SUSPECT \(strike 1\): .* trial \d")
            self.assertGreater(run.summary()["session"]["verifications"], 0)
            sql = f"SELECT {TRIAL_COLUMNS} FROM individual_trial ORDER BY generation, rank, trial"
            self.assertEqual(rows(os.path.join(run.run_dir, "run.db"), sql),
                             rows(os.path.join(honest.run_dir, "run.db"), sql))
        finally:
            honest.close()
            run.close()


class CreatureFile(unittest.TestCase):
    def test_best_pbtxt_reproduces_the_stored_fitness_alone(self):
        run = finished(2)
        try:
            report = subprocess.run([f"{BIN}/molecube-master", "report", "--run-dir", run.run_dir,
                                     "--no-plot"], capture_output=True, text=True)
            self.assertEqual(report.returncode, 0, report.stderr)
            self.assertIn("spread", report.stdout.splitlines()[0])
            db = os.path.join(run.run_dir, "run.db")
            best, = rows(db, "SELECT fitness FROM individual WHERE generation = 2 AND rank = 0")[0]
            trials = [f for (f,) in rows(db, "SELECT fitness FROM individual_trial WHERE generation = 2 "
                                             "AND rank = 0 ORDER BY trial")]
            # Another directory: nothing but the file.
            elsewhere = os.path.join(run.dir, "elsewhere")
            os.makedirs(elsewhere)
            best_file = os.path.join(elsewhere, "best.pbtxt")
            os.rename(os.path.join(run.run_dir, "best.pbtxt"), best_file)
            sim = subprocess.run([f"{BIN}/molecube-sim", best_file, "--json"], capture_output=True,
                                 text=True, cwd=elsewhere)
            self.assertEqual(sim.returncode, 0, sim.stderr)
            out = json.loads(sim.stdout)
            self.assertEqual(out["fitness"], best)
            self.assertTrue(out["matches_stored"])
            self.assertEqual([t["fitness"] for t in out["trials"]], trials)
            # --sim-config still overrides: one nominal trial.
            nominal = os.path.join(elsewhere, "nominal.pbtxt")
            with open(nominal, "w") as f:
                f.write("rest_s: 2 motion_s: 6\n")
            out = json.loads(subprocess.run([f"{BIN}/molecube-sim", best_file, "--sim-config", nominal,
                                             "--json"], capture_output=True, text=True, check=True).stdout)
            self.assertEqual(out["fitness"], trials[0])
            self.assertEqual(len(out["trials"]), 1)
            # The viewer replays a chosen trial, bit for bit.
            view = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", f"{BIN}/molecube-view",
                                   best_file, "--trial", "2", "--png", os.path.join(elsewhere, "t2.png"),
                                   "--width", "320", "--height", "200"], capture_output=True, text=True)
            self.assertEqual(view.returncode, 0, view.stdout + view.stderr)
            self.assertIn("trial 2 of 3", view.stdout)
            self.assertIn("matches the stored fitness bit for bit", view.stdout)
            view = subprocess.run([f"{BIN}/molecube-view", best_file, "--trial", "3", "--png", "x.png"],
                                  capture_output=True, text=True)
            self.assertNotEqual(view.returncode, 0)
            self.assertIn("--trial 3", view.stdout + view.stderr)
        finally:
            run.close()

    def test_bad_trial_settings_stop_the_master_with_the_field_named(self):
        run = Run(ROBUST_EXPERIMENT.replace("tilt_deg: 1", "tilt_deg: 12"))
        try:
            run.run_dir = run.path("run")
            m = run_master(run, "master", 1)
            self.assertEqual(run.wait(m), 2, run.log(m))
            self.assertIn("sim.trials.tilt_deg = 12 is outside [0, 10]", run.log(m))
            self.assertFalse(os.path.exists(os.path.join(run.run_dir, "run.db")))
        finally:
            run.close()


if __name__ == "__main__":
    unittest.main()
