#!/usr/bin/python3
"""The runtime image as a cluster would run it: a master container and two
worker containers on a podman network, CURVE keys mounted read-only, the
installed experiments/quick.pbtxt: the run ends with the local run's
population digest, served by both workers."""
import os
import re
import tempfile
import unittest

from container_harness import (GENERATIONS, IMAGE, QUICK, assert_same_run, logs, main, make_keys, podman,
                               remove_containers, wait_exit)

NETWORK = "molecube-test-net"
MASTER = "molecube-test-master"
WORKERS = ["molecube-test-worker-1", "molecube-test-worker-2"]


class Image(unittest.TestCase):
    def setUp(self):
        remove_containers(MASTER, *WORKERS)
        podman("network", "rm", "--force", NETWORK, check=False)
        podman("network", "create", NETWORK)

    def tearDown(self):
        remove_containers(MASTER, *WORKERS)
        podman("network", "rm", "--force", NETWORK, check=False)

    def test_master_and_two_workers(self):
        scratch = tempfile.mkdtemp(prefix="molecube-image-")
        keys = make_keys(os.path.join(scratch, "keys"))
        runs = os.path.join(scratch, "runs")
        os.makedirs(runs)
        os.chown(runs, 1000, 1000)
        podman("run", "--detach", "--name", MASTER, "--network", NETWORK,
               "--volume", f"{keys}:/keys:ro", "--volume", f"{runs}:/runs", IMAGE,
               "molecube-master", "--config", QUICK, "--run-dir", "/runs/quick",
               "--generations", str(GENERATIONS), "--workers", "0", "--bind", "tcp://0.0.0.0:5555",
               "--curve-secret", "/keys/master.secret", "--allow-keys", "/keys/worker.public")
        for name in WORKERS:
            podman("run", "--detach", "--name", name, "--network", NETWORK, "--volume", f"{keys}:/keys:ro",
                   IMAGE, "molecube-worker", "--connect", f"tcp://{MASTER}:5555", "--threads", "1",
                   "--curve-secret", "/keys/worker.secret", "--master-key", "/keys/master.public")
        code = wait_exit(MASTER, timeout=900)
        master_log = logs(MASTER)
        self.assertEqual(code, 0, master_log + "".join(logs(w) for w in WORKERS))
        self.assertEqual(len(re.findall(r"worker \S+ joined", master_log)), 2, master_log)
        assert_same_run(self, os.path.join(runs, "quick", "summary.json"))


if __name__ == "__main__":
    main()
