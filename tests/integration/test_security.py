#!/usr/bin/python3
"""CURVE between master and workers, with real processes: only allowed keys
get work, plain TCP cannot talk to a CURVE master, a failed ZAP handler
admits nobody, and serving beyond loopback needs keys or --insecure. And
--verify-elites against a worker that lies."""
import os
import re
import sqlite3
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN, Run, free_port, run_to_completion  # noqa: E402


def keygen(run, name):
    subprocess.run([f"{BIN}/molecube-master", "keygen", run.path(name)], check=True,
                   capture_output=True)
    with open(run.path(name + ".public")) as f:
        return re.search(r'"(.{40})"', f.read()).group(1)


def worker_ids_in(db):
    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as c:
        return {row[0] for row in c.execute("SELECT DISTINCT worker FROM individual WHERE born = generation")}


class Security(unittest.TestCase):
    def test_only_allowed_keys_get_tasks(self):
        reference = run_to_completion([1])
        run = Run()
        try:
            allowed_key = keygen(run, "allowed")
            stranger_key = keygen(run, "stranger")
            master = run.start_master(extra=["--allow-keys", run.path("allowed.public")])
            run.wait_for_log(master, "CURVE, 1 allowed worker key")
            master_key = os.path.join(run.run_dir, "master.public")
            stranger = run.start_worker("stranger", extra=[
                "--curve-secret", run.path("stranger.secret"), "--master-key", master_key,
                "--master-timeout", "60"])
            plain = run.start_worker("plain", extra=["--master-timeout", "60"])
            run.wait_for_log(master, "refused a worker from 127.0.0.1 with key " + re.escape(stranger_key))
            allowed = run.start_worker("allowed", extra=[
                "--curve-secret", run.path("allowed.secret"), "--master-key", master_key])
            self.assertEqual(run.wait(master), 0, run.log(master))
            log = run.log(master)
            self.assertEqual(run.summary()["population_digest"], reference["population_digest"])
            joined = re.findall(r"worker (\S+) joined", log)
            self.assertEqual(joined, [f"{socket_host()}:{allowed.pid}"], log)
            self.assertEqual(worker_ids_in(os.path.join(run.run_dir, "run.db")),
                             {f"{socket_host()}:{allowed.pid}"})
            # As worker ids ("host:pid"): a bare pid may be digits of a timestamp.
            self.assertNotIn(f":{stranger.pid} ", log)
            self.assertNotIn(f":{plain.pid} ", log)
            self.assertNotIn(f"key {allowed_key}", log, "the allowed key was never refused")
        finally:
            run.close()

    def test_a_failed_authentication_handler_admits_nobody(self):
        run = Run()
        try:
            keygen(run, "first")
            keygen(run, "second")
            keys = run.path("keys")
            os.mkdir(keys)
            for name in ("first", "second"):
                os.rename(run.path(name + ".public"), os.path.join(keys, name + ".public"))
            # The test-only master's CURVE handler fails after one request.
            master = run.start_master(extra=["--allow-keys", keys, "--generations", "50",
                                             "--zap-fail-after", "1"], program="molecube-test-master")
            run.wait_for_log(master, "CURVE, 2 allowed worker key")
            master_key = os.path.join(run.run_dir, "master.public")
            first = run.start_worker("first", extra=["--curve-secret", run.path("first.secret"),
                                                     "--master-key", master_key])
            run.wait_for_log(master, "joined")
            second = run.start_worker("second", extra=["--curve-secret", run.path("second.secret"),
                                                       "--master-key", master_key])
            rc = run.wait(master, timeout=60)
            log = run.log(master)
            self.assertNotEqual(rc, 0, log)
            self.assertIn("authentication handler failed", log)
            self.assertNotIn(f":{second.pid} joined", log)
            self.assertIn(f":{first.pid} joined", log)
        finally:
            run.close()

    def test_beyond_loopback_needs_keys_or_insecure(self):
        run = Run()
        try:
            bind = f"tcp://0.0.0.0:{free_port()}"
            result = subprocess.run([f"{BIN}/molecube-master", "--config", run.config, "--run-dir",
                                     run.path("a"), "--bind", bind, "--workers", "0"],
                                    capture_output=True, text=True, timeout=30)
            self.assertEqual(result.returncode, 2)
            self.assertIn("CURVE is on: give --allow-keys", result.stderr)
            self.assertFalse(os.path.exists(run.path("a/run.db")), "a refused start leaves no run")
            result = subprocess.run([f"{BIN}/molecube-master", "--config", run.config, "--run-dir",
                                     run.path("b"), "--bind", bind, "--workers", "2", "--insecure",
                                     "--generations", "1"],
                                    capture_output=True, text=True, timeout=120)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn("SERVING PLAIN TCP BEYOND LOOPBACK", result.stderr)
        finally:
            run.close()

    def test_secret_keys_must_be_private(self):
        run = Run()
        try:
            keygen(run, "w")
            os.chmod(run.path("w.secret"), 0o644)
            run.endpoint = f"tcp://127.0.0.1:{free_port()}"
            worker = run.start_worker("w", extra=["--curve-secret", run.path("w.secret"),
                                                  "--master-key", run.path("w.public")])
            self.assertEqual(run.wait(worker, timeout=20), 2)
            self.assertIn("must be private", run.log(worker))
            self.assertEqual(os.stat(run.path("w.public")).st_mode & 0o777, 0o644)
        finally:
            run.close()


class VerifyElites(unittest.TestCase):
    def test_a_lying_worker_is_caught_and_the_result_stays_honest(self):
        honest = run_to_completion([1])
        run = Run()
        try:
            master = run.start_master(extra=["--verify-elites"])
            for i in range(3):
                run.start_worker(f"honest{i}")
            liar = run.start_lying_worker("liar")
            self.assertEqual(run.wait(master, timeout=300), 0, run.log(master))
            log = run.log(master)
            summary = run.summary()
            self.assertEqual(summary["population_digest"], honest["population_digest"], log)
            self.assertEqual(summary["best_fitness"], honest["best_fitness"])
            liar_id = f"{socket_host()}:{liar.pid}"
            self.assertIn(f"worker {liar_id} is SUSPECT", log)
            self.assertIn(f"worker {liar_id} lost: 2 results contradicted by other workers", log)
            with sqlite3.connect(f"file:{run.run_dir}/run.db?mode=ro", uri=True) as db:
                suspects = {row[0] for row in db.execute("SELECT worker FROM suspect_worker")}
            self.assertEqual(suspects, {liar_id})
            self.assertGreater(summary["session"]["verifications"], 0)
        finally:
            run.close()


def socket_host():
    import socket
    return socket.gethostname()


if __name__ == "__main__":
    unittest.main()
