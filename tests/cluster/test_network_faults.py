#!/usr/bin/python3
"""The service across real network faults. The master and two worker
hosts live in separate network namespaces joined by veth pairs (a private
10.77.0.0/16). The tests apply 20% packet loss on one worker's link
(nftables), cut one worker host off for 30 s and then heal it, and add
100 ms of latency each way (a userspace TCP proxy). Every run completes,
and its digest equals the undisturbed run's. The test prints how long the
master took to notice each fault and the evaluations/s under each
condition (docs/reliability.md records them). Exit 77 (skipped) without
root, ip or nft."""
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "integration"))
from service_harness import BIN  # noqa: E402

SKIP = 77
PORT = 5555
EXPERIMENT = """
name: "netfaults"
seed: 44
population_size: 48
min_modules: 4
max_modules: 8
stop { generations: GENERATIONS }
"""
NAMESPACES = ("mc-master", "mc-w1", "mc-w2")


def sh(*argv, check=True):
    return subprocess.run(argv, check=check, capture_output=True, text=True)


def in_ns(ns, *argv):
    return ["ip", "netns", "exec", ns, *argv]


class Network:
    """mc-master 10.77.1.1 <-> 10.77.1.2 mc-w1; mc-master 10.77.2.1 <-> 10.77.2.2 mc-w2."""

    def __enter__(self):
        self.tearDown()
        for ns in NAMESPACES:
            sh("ip", "netns", "add", ns)
            sh(*in_ns(ns, "ip", "link", "set", "lo", "up"))
        for n, worker in ((1, "mc-w1"), (2, "mc-w2")):
            sh("ip", "link", "add", f"mcm{n}", "type", "veth", "peer", "name", f"mcw{n}")
            sh("ip", "link", "set", f"mcm{n}", "netns", "mc-master")
            sh("ip", "link", "set", f"mcw{n}", "netns", worker)
            sh(*in_ns("mc-master", "ip", "addr", "add", f"10.77.{n}.1/24", "dev", f"mcm{n}"))
            sh(*in_ns(worker, "ip", "addr", "add", f"10.77.{n}.2/24", "dev", f"mcw{n}"))
            sh(*in_ns("mc-master", "ip", "link", "set", f"mcm{n}", "up"))
            sh(*in_ns(worker, "ip", "link", "set", f"mcw{n}", "up"))
        return self

    def __exit__(self, *exc):
        self.tearDown()

    def tearDown(self):
        for ns in NAMESPACES:
            sh("ip", "netns", "delete", ns, check=False)

    @staticmethod
    def drop(ns, rule):
        """An nftables filter in the namespace: `rule` applied both ways."""
        script = ("table inet fault {\n"
                  "  chain in {\n    type filter hook input priority 0;\n    %s\n  }\n"
                  "  chain out {\n    type filter hook output priority 0;\n    %s\n  }\n}\n") % (rule, rule)
        subprocess.run(in_ns(ns, "nft", "-f", "-"), input=script, text=True, check=True)

    @staticmethod
    def heal(ns):
        sh(*in_ns(ns, "nft", "delete", "table", "inet", "fault"))


class DelayProxy:
    """Listens in a namespace and forwards to the master, each direction
    delayed by `delay_s` (chunks are released in order once old enough)."""

    def __init__(self, ns, listen_port, target, delay_s):
        self.script = os.path.join(tempfile.mkdtemp(), "proxy.py")
        with open(self.script, "w") as f:
            f.write(PROXY_SOURCE)
        self.process = subprocess.Popen(in_ns(ns, "/usr/bin/python3", self.script, str(listen_port),
                                              target[0], str(target[1]), str(delay_s)))
        time.sleep(0.5)

    def stop(self):
        self.process.kill()
        self.process.wait()


PROXY_SOURCE = r'''
import collections, socket, sys, threading, time
listen, host, port, delay = int(sys.argv[1]), sys.argv[2], int(sys.argv[3]), float(sys.argv[4])

def pump(src, dst):
    queue, cond, done = collections.deque(), threading.Condition(), [False]
    def reader():
        while True:
            data = src.recv(65536)
            with cond:
                queue.append((time.time() + delay, data))
                cond.notify()
            if not data:
                return
    threading.Thread(target=reader, daemon=True).start()
    while True:
        with cond:
            while not queue:
                cond.wait()
            due, data = queue.popleft()
        time.sleep(max(0, due - time.time()))
        if not data:
            dst.shutdown(socket.SHUT_WR)
            return
        dst.sendall(data)

server = socket.socket()
server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
server.bind(("0.0.0.0", listen))
server.listen()
while True:
    client, _ = server.accept()
    upstream = socket.create_connection((host, port))
    for a, b in ((client, upstream), (upstream, client)):
        threading.Thread(target=pump, args=(a, b), daemon=True).start()
'''


class Faults(unittest.TestCase):
    results = {}

    def run_experiment(self, name, generations, during=None, w1_endpoint=None):
        scratch = tempfile.mkdtemp(prefix=f"molecube-net-{name}-")
        config = os.path.join(scratch, "experiment.pbtxt")
        with open(config, "w") as f:
            f.write(EXPERIMENT.replace("GENERATIONS", str(generations)))
        run_dir = os.path.join(scratch, "run")
        logs = {}

        def start(key, ns, argv):
            logs[key] = os.path.join(scratch, key + ".log")
            with open(logs[key], "w") as log:
                return subprocess.Popen(in_ns(ns, *argv), stdout=log, stderr=subprocess.STDOUT)

        master = start("master", "mc-master", [f"{BIN}/molecube-master", "--config", config, "--run-dir",
                                               run_dir, "--workers", "0", "--bind", f"tcp://0.0.0.0:{PORT}",
                                               "--insecure", "--liveness-ms", "3000"])
        time.sleep(0.3)
        workers = [
            start("w1", "mc-w1", [f"{BIN}/molecube-worker", "--connect", w1_endpoint or f"tcp://10.77.1.1:{PORT}",
                                  "--threads", "1", "--master-timeout", "120", "--liveness-ms", "3000"]),
            start("w2", "mc-w2", [f"{BIN}/molecube-worker", "--connect", f"tcp://10.77.2.1:{PORT}",
                                  "--threads", "1", "--master-timeout", "120", "--liveness-ms", "3000"]),
        ]
        started = time.time()
        fault_at = None
        if during:
            fault_at = during()
        try:
            rc = master.wait(timeout=600)
        finally:
            for w in workers:
                w.kill()
                w.wait()
        with open(logs["master"]) as f:
            log = f.read()
        self.assertEqual(rc, 0, log)
        with open(os.path.join(run_dir, "summary.json")) as f:
            summary = json.load(f)
        wall = time.time() - started
        noticed = None
        if fault_at is not None:
            lost = re.search(r"^(\S+ \S+) warning worker \S+ lost", log, re.M)
            if lost:
                t = time.mktime(time.strptime(lost.group(1).split(".")[0], "%Y-%m-%d %H:%M:%S"))
                noticed = t + float("0." + lost.group(1).split(".")[1]) - fault_at
        self.noticed = noticed
        rate = summary["simulations"] / summary["wall_seconds"]
        print(f"{name}: {summary['simulations']} simulations in {wall:.1f} s, {rate:.1f} evaluations/s"
              + (f", master noticed after {noticed:.1f} s" if noticed is not None else "")
              + f", requeued {summary['requeued_tasks']}, digest {summary['population_digest']}", flush=True)
        return summary

    def test_faults(self):
        with Network() as net:
            base = {g: self.run_experiment(f"undisturbed-{g}", g) for g in (6, 16)}

            lossy = self.run_experiment("20% loss on w1", 6,
                                        during=lambda: (net.drop("mc-w1", "numgen random mod 100 < 20 drop"), time.time())[1])
            net.heal("mc-w1")
            self.assertEqual(lossy["population_digest"], base[6]["population_digest"])

            def partition():
                time.sleep(2)
                net.drop("mc-w2", "drop")
                at = time.time()
                threading.Timer(30, lambda: net.heal("mc-w2")).start()
                return at
            cut = self.run_experiment("w2 cut off for 30 s", 16, during=partition)
            time.sleep(31)  # the heal may come after the run
            self.assertEqual(cut["population_digest"], base[16]["population_digest"])
            self.assertIsNotNone(self.noticed, "the master never noticed the partition")

            proxy = DelayProxy("mc-w1", 6000, ("10.77.1.1", PORT), 0.100)
            try:
                slow = self.run_experiment("100 ms latency on w1", 6, w1_endpoint="tcp://127.0.0.1:6000")
            finally:
                proxy.stop()
            self.assertEqual(slow["population_digest"], base[6]["population_digest"])


if __name__ == "__main__":
    if os.geteuid() != 0:
        print("SKIPPED: network namespaces need root")
        sys.exit(SKIP)
    for tool in ("ip", "nft"):
        if not shutil.which(tool):
            print(f"SKIPPED: {tool} is not installed (deploy/bootstrap.sh --with-cluster-tests)")
            sys.exit(SKIP)
    if sh("ip", "netns", "add", "mc-probe", check=False).returncode != 0:
        print("SKIPPED: this machine cannot create network namespaces")
        sys.exit(SKIP)
    probe = subprocess.run(in_ns("mc-probe", "nft", "-f", "-"), input="table inet probe {\n}\n",
                           text=True, capture_output=True)
    veth = sh("ip", "link", "add", "mcprobe0", "type", "veth", "peer", "name", "mcprobe1", check=False)
    sh("ip", "link", "delete", "mcprobe0", check=False)
    sh("ip", "netns", "delete", "mc-probe", check=False)
    if veth.returncode != 0:
        print(f"SKIPPED: this machine cannot create veth pairs: {veth.stderr.strip()}")
        sys.exit(SKIP)
    if probe.returncode != 0:
        print(f"SKIPPED: nftables does not work in a network namespace here: {probe.stderr.strip()}")
        sys.exit(SKIP)
    unittest.main()
