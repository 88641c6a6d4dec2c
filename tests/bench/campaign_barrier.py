#!/usr/bin/python3
"""The generation barrier, one run against a campaign: how busy synthetic
workers (molecube-worker --synthetic-ms 50, one thread each) are kept by one
run of the paper's population (1024, 256 kept: 768 new creatures a
generation), and by a campaign of 4 seeds of it on the same workers. The
real master (breeding, checkpoints into run.db, the worker pool), remote
workers over loopback TCP. Busy share = simulations x 50 ms / (workers x
the master's wall time), start-up included (the workers are connected
before the master starts).

  /usr/bin/python3 tests/bench/campaign_barrier.py [--workers 2,50,200] [--generations 6]

Prints a markdown table (docs/performance.md, "Campaigns and the generation
barrier")."""
import argparse
import json
import os
import re
import shutil
import socket
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("MOLECUBE_BIN", os.path.join(ROOT, "build", "bin"))
TASK_MS = 50
CONFIG = """
name: "barrier"
seed: 1
population_size: 1024
kept_fraction: 0.25
min_modules: 8
max_modules: 30
stop {{ generations: {generations} }}
"""


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def measure(scratch, workers, generations, seeds):
    """Wall seconds and simulations of one run (seeds 0) or a campaign."""
    config = os.path.join(scratch, "barrier.pbtxt")
    with open(config, "w") as f:
        f.write(CONFIG.format(generations=generations))
    port = free_port()
    endpoint = f"tcp://127.0.0.1:{port}"
    run_dir = os.path.join(scratch, f"w{workers}-s{seeds}")
    pool = [subprocess.Popen([f"{BIN}/molecube-worker", "--connect", endpoint, "--threads", "1",
                              "--synthetic-ms", str(TASK_MS), "--master-timeout", "120",
                              "--log-level", "warn"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            for _ in range(workers)]
    time.sleep(1 + workers / 100)  # started (they connect once the master binds)
    if seeds:
        argv = [f"{BIN}/molecube-master", "campaign", "--config", config, "--seeds", str(seeds),
                "--run-dir", run_dir, "--parallel-runs", str(seeds)]
    else:
        argv = [f"{BIN}/molecube-master", "--config", config, "--run-dir", run_dir]
    argv += ["--workers", "0", "--bind", endpoint, "--log-level", "warn"]
    start = time.monotonic()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.monotonic() - start
    # The master's Shutdown ends every worker it knew; one that never got to
    # join (it connected after the end) would wait for --master-timeout.
    for p in pool:
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
    summaries = []
    for root, _, files in os.walk(run_dir):
        if "summary.json" in files:
            with open(os.path.join(root, "summary.json")) as f:
                summaries.append(json.load(f))
    simulations = sum(s["simulations"] for s in summaries)
    return wall, simulations


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", default="2,50,200", help="worker counts, comma-separated")
    parser.add_argument("--generations", type=int, default=4, help="generations of each run")
    args = parser.parse_args()
    scratch = tempfile.mkdtemp(prefix="molecube-barrier-")
    print(f"\nBusy share of synthetic workers ({TASK_MS} ms tasks): one run of population 1024 "
          f"(768 new a generation) against a campaign of 4 seeds, {args.generations} generations each")
    print("| workers | one run: wall (s) | busy share | campaign of 4: wall (s) | busy share |")
    print("|---|---|---|---|---|")
    for workers in (int(w) for w in args.workers.split(",")):
        cells = []
        for seeds in (0, 4):
            wall, simulations = measure(scratch, workers, args.generations, seeds)
            busy = simulations * TASK_MS / 1000 / (workers * wall)
            cells += [f"{wall:.1f}", f"{100 * busy:.1f}%"]
        print(f"| {workers} | " + " | ".join(cells) + " |", flush=True)
    shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
