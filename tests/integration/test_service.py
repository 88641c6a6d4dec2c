#!/usr/bin/python3
"""Integration tests of the distributed service: real master and worker
processes over loopback TCP, real physics, real signals. Each test class
is one ctest test (tests/CMakeLists.txt)."""
import json
import os
import random
import signal
import socket
import subprocess
import sys
import time
import unittest

import zmq

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import (BIN, PROTOCOL_VERSION, SMALL_EXPERIMENT, Run, children_of, field, field_varint,  # noqa: E402
                             free_port, is_gone, run_to_completion, varint)

SUMMARY_KEYS = {"generations", "evaluations", "simulations", "best_fitness", "best_genome",
                "population_digest", "wall_seconds"}


class EndToEnd(unittest.TestCase):
    def test_run_with_two_local_workers(self):
        run = Run()
        try:
            master = run.start_master(workers=2)
            self.assertEqual(run.wait(master), 0, run.log(master))
            summary = run.summary()
            self.assertTrue(SUMMARY_KEYS <= summary.keys(), summary.keys())
            self.assertEqual(summary["generations"], 3)
            self.assertEqual(summary["evaluations"], 64 * 3)
            # Generation 0 is all new; later ones keep 16 and make 48.
            self.assertLessEqual(summary["simulations"], 64 + 2 * 48)
            self.assertEqual(summary["simulations"] + summary["session"]["deduplicated"], 64 + 2 * 48)
            self.assertRegex(summary["population_digest"], "^[0-9a-f]{16}$")

            # The stored best re-evaluated in process: the same bits.
            genome_path = run.path("best.json")
            with open(genome_path, "w") as f:
                json.dump(summary["best_genome"], f)
            sim = subprocess.run([f"{BIN}/molecube-sim", genome_path, "--json"],
                                 capture_output=True, text=True, check=True)
            self.assertEqual(json.loads(sim.stdout)["fitness"], summary["best_fitness"])
        finally:
            run.close()


class Reproducibility(unittest.TestCase):
    def test_same_digest_on_one_and_on_three_workers(self):
        one = run_to_completion([1])
        three = run_to_completion([2, 1, 1])
        self.assertEqual(one["population_digest"], three["population_digest"])
        self.assertEqual(one["best_fitness"], three["best_fitness"])


FAULT_EXPERIMENT = """
name: "faults"
seed: 11
population_size: 96
min_modules: 4
max_modules: 10
stop { generations: 4 }
"""


class Faults(unittest.TestCase):
    def test_killed_and_stopped_workers_change_nothing(self):
        undisturbed = run_to_completion([1, 1, 1], FAULT_EXPERIMENT)
        run = Run(FAULT_EXPERIMENT)
        try:
            master = run.start_master(extra=["--liveness-ms", "1500", "--heartbeat-ms", "200"])
            killed = run.start_worker("killed")
            stopped = run.start_worker("stopped", extra=["--master-timeout", "60"])
            run.start_worker("healthy")
            run.wait_for_log(master, r"joined", count=3)
            time.sleep(0.7)  # in the middle of generation 0
            os.kill(killed.pid, signal.SIGKILL)
            os.kill(stopped.pid, signal.SIGSTOP)
            time.sleep(3.0)  # well past the master's liveness timeout
            os.kill(stopped.pid, signal.SIGCONT)
            self.assertEqual(run.wait(master), 0, run.log(master))
            summary = run.summary()
            log = run.log(master)
            self.assertEqual(summary["population_digest"], undisturbed["population_digest"])
            self.assertGreaterEqual(summary["requeued_tasks"], 2, log)
            self.assertGreaterEqual(summary["session"]["dropped_late_results"], 1, log)
            self.assertIn("lost: silent for", log)
            self.assertRegex(log, r"[1-9][0-9]* requeued task\(s\), [1-9][0-9]* dropped late result")
        finally:
            run.close()


class BadPeers(unittest.TestCase):
    def test_master_survives_garbage_and_lies(self):
        undisturbed = run_to_completion([], local_workers=2)
        run = Run()
        context = zmq.Context()
        try:
            master = run.start_master(workers=2)
            run.wait_for_log(master, r"joined", count=2)

            # Not ZeroMQ at all: the handshake fails and libzmq drops the connection.
            with socket.create_connection(("127.0.0.1", run.port)) as raw:
                raw.sendall(random.Random(1).randbytes(4096))

            peer = context.socket(zmq.DEALER)
            peer.setsockopt(zmq.LINGER, 0)
            peer.connect(run.endpoint)
            peer.send(random.Random(2).randbytes(300))            # not an envelope
            peer.send(b"\x08\x01" + bytes(5 << 20))               # oversized
            peer.send_multipart([b"\x08\x01", b"\x72\x00"])        # two frames
            peer.send(field_varint(1, 99) + field(14, b""))       # protocol version 99
            self.assertTrue(peer.poll(5000), "no answer to a wrong version")
            answer = peer.recv()
            self.assertIn(field(15, b"")[:1], answer)  # an Error body
            self.assertIn(b"protocol version", answer)
            # A result for a task that was never dispatched.
            result = field(1, field_varint(1, 987654321) + field_varint(2, 1))
            peer.send(field_varint(1, PROTOCOL_VERSION) + field(13, result))

            self.assertEqual(run.wait(master), 0, run.log(master))
            summary = run.summary()
            self.assertEqual(summary["population_digest"], undisturbed["population_digest"])
            self.assertGreaterEqual(summary["session"]["dropped_bad_messages"], 4, run.log(master))
            self.assertGreaterEqual(summary["session"]["dropped_unknown_results"], 1, run.log(master))
            log = run.log(master)
            self.assertIn("oversized frame", log)
            self.assertIn("speaks protocol version 99", log)
        finally:
            context.destroy(linger=0)
            run.close()


class MasterGone(unittest.TestCase):
    def test_worker_without_master_gives_up(self):
        run = Run()
        try:
            run.endpoint = f"tcp://127.0.0.1:{free_port()}"
            start = time.time()
            worker = run.start_worker("alone", extra=["--master-timeout", "2", "--liveness-ms", "500"])
            rc = run.wait(worker, timeout=20)
            self.assertEqual(rc, 3, run.log(worker))
            self.assertLess(time.time() - start, 6)
            self.assertIn("--master-timeout 2", run.log(worker))
        finally:
            run.close()

    def test_worker_exits_when_its_master_is_killed(self):
        run = Run()
        try:
            master = run.start_master()
            worker = run.start_worker("orphan", extra=["--master-timeout", "3"])
            run.wait_for_log(master, r"joined")
            master.kill()
            self.assertEqual(run.wait(worker, timeout=20), 3, run.log(worker))
            self.assertIn("giving up", run.log(worker))
        finally:
            run.close()

    def test_worker_reconnects_to_a_new_master(self):
        run = Run()
        try:
            first = run.start_master(run_dir="first", extra=["--generations", "100"])
            worker = run.start_worker("w", extra=["--master-timeout", "60"])
            run.wait_for_log(first, r"joined")
            first.kill()
            first.wait()
            second = run.start_master(run_dir="second", port=run.port)
            self.assertEqual(run.wait(second), 0, run.log(second))
            self.assertIn("saying hello again", run.log(worker))
            self.assertEqual(run.wait(worker, timeout=20), 0, run.log(worker))
        finally:
            run.close()

    def test_worker_refused_for_its_version_says_so(self):
        context = zmq.Context()
        run = Run()
        try:
            router = context.socket(zmq.ROUTER)
            port = router.bind_to_random_port("tcp://127.0.0.1")
            run.endpoint = f"tcp://127.0.0.1:{port}"
            worker = run.start_worker("refused")
            self.assertTrue(router.poll(10000))
            identity, _ = router.recv_multipart()
            # An envelope in the worker's version, refusing it.
            error = field_varint(1, PROTOCOL_VERSION) + field(15, field_varint(1, 1) + field(2, b"version 3 only"))
            router.send_multipart([identity, error])
            self.assertEqual(run.wait(worker, timeout=20), 4, run.log(worker))
            self.assertIn("version 3 only", run.log(worker))
        finally:
            context.destroy(linger=0)
            run.close()


def task(task_id, body_words, directives):
    genome = field(1, b"".join(varint(w) for w in body_words)) + b"".join(directives)
    return field(5, field_varint(1, task_id) + field_varint(2, 1) + field(3, genome))


def task_batch(*tasks):
    # sim_config_hash (fixed64, field 3) with an all-defaults sim config.
    body = field_varint(2, 0) + bytes([3 << 3 | 1]) + (42).to_bytes(8, "little") + field(4, b"")
    return field_varint(1, PROTOCOL_VERSION) + field(12, body + b"".join(tasks))


TWO_ZERO_TERMS = field(2, field(1, b"") + field(1, b""))


class WorkerProtocol(unittest.TestCase):
    """A worker against a master played by the test, message by message."""

    def setUp(self):
        self.context = zmq.Context()
        self.router = self.context.socket(zmq.ROUTER)
        self.router.setsockopt(zmq.LINGER, 0)
        port = self.router.bind_to_random_port("tcp://127.0.0.1")
        self.run = Run()
        self.run.endpoint = f"tcp://127.0.0.1:{port}"

    def tearDown(self):
        self.context.destroy(linger=0)
        self.run.close()

    def next_message(self, tag, timeout=10):
        """The next frame from the worker whose body has field number `tag`."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.router.poll(100):
                identity, frame = self.router.recv_multipart()
                self.identity = identity
                if frame[2:3] == bytes([tag << 3 | 2]):
                    return frame
        raise AssertionError(f"no message with body {tag}:\n" + self.run.log(self.worker))

    def test_an_invalid_genome_gets_an_invalid_result(self):
        self.worker = self.run.start_worker("w")
        self.next_message(10)  # hello
        # One module with a child on its front face, and no child: truncated.
        self.router.send_multipart([self.identity, task_batch(task(7, [0x0001], [TWO_ZERO_TERMS]))])
        result = self.next_message(13)
        self.assertIn(field_varint(2, 3), result)  # status INVALID
        self.assertIn(b"truncated", result)
        self.router.send_multipart([self.identity, field_varint(1, PROTOCOL_VERSION) + field(16, b"")])
        self.assertEqual(self.run.wait(self.worker, timeout=20), 0, self.run.log(self.worker))

    def test_a_busy_master_is_not_a_gone_master(self):
        # The master says nothing for 4 s (breeding a huge generation, say):
        # the connection stays up on heartbeats, the worker waits.
        self.worker = self.run.start_worker(
            "w", extra=["--liveness-ms", "1000", "--heartbeat-ms", "200", "--master-timeout", "2"])
        self.next_message(10)
        time.sleep(4)
        self.assertIsNone(self.worker.poll(), self.run.log(self.worker))
        self.assertNotIn("lost the connection", self.run.log(self.worker))
        self.router.send_multipart([self.identity, task_batch(task(9, [0x0000], [TWO_ZERO_TERMS]))])
        self.assertIn(field_varint(1, 9), self.next_message(13))

    def test_sigterm_finishes_the_running_task_and_hands_back_the_rest(self):
        self.worker = self.run.start_worker("w", extra=["--synthetic-ms", "1500", "--capacity", "3"])
        self.next_message(10)
        single = [0x0000]
        self.router.send_multipart([self.identity, task_batch(
            task(1, single, [TWO_ZERO_TERMS]), task(2, single, [TWO_ZERO_TERMS]),
            task(3, single, [TWO_ZERO_TERMS]))])
        time.sleep(0.5)  # task 1 runs, 2 and 3 wait
        os.kill(self.worker.pid, signal.SIGTERM)
        result = self.next_message(13)
        self.assertTrue(result.startswith(field_varint(1, PROTOCOL_VERSION) + bytes([13 << 3 | 2])))
        self.assertIn(field_varint(1, 1), result)  # task 1
        goodbye = self.next_message(16)
        self.assertIn(field_varint(2, 2) + field_varint(2, 3), goodbye)  # tasks 2 and 3 handed back
        self.assertEqual(self.run.wait(self.worker, timeout=20), 0, self.run.log(self.worker))


class NoChildLeftBehind(unittest.TestCase):
    def _start(self, run):
        master = run.start_master(workers=2, extra=["--generations", "50"])
        run.wait_for_log(master, r"joined", count=2)
        children = children_of(master.pid)
        self.assertEqual(len(children), 2)
        return master, children

    def _assert_gone(self, pids):
        deadline = time.time() + 10
        while time.time() < deadline and not all(is_gone(p) for p in pids):
            time.sleep(0.05)
        self.assertTrue(all(is_gone(p) for p in pids), pids)

    def test_ctrl_c(self):
        run = Run()
        try:
            master, children = self._start(run)
            os.kill(master.pid, signal.SIGINT)
            self.assertEqual(run.wait(master, timeout=20), 130, run.log(master))
            self._assert_gone(children)
        finally:
            run.close()

    def test_sigkill_of_the_master(self):
        run = Run()
        try:
            master, children = self._start(run)
            master.kill()
            master.wait()
            self._assert_gone(children)
        finally:
            run.close()

    def test_a_dead_local_worker_is_restarted(self):
        run = Run()
        try:
            master, children = self._start(run)
            os.kill(children[0], signal.SIGKILL)
            run.wait_for_log(master, r"local worker pid \d+ ended \(signal 9\); restarting")
            run.wait_for_log(master, r"joined", count=3)
            self.assertEqual(len(children_of(master.pid)), 2)
        finally:
            run.close()


if __name__ == "__main__":
    unittest.main()
