#!/usr/bin/python3
"""The master's own cost per new individual, from outside: real molecube-master
processes (one or more builds, side by side) at population 50,000 with 4 remote
synthetic workers of 0 ms, as in service_bench's table 6. A run of G generations
and one of G + N, both from scratch: their difference in the master's CPU time
(user + system, every thread, from wait4) and wall time is the cost of N steady
generations, start-up and generation 0 cancelling out. The builds alternate,
so a comparison is a ratio taken in one run (docs/performance.md, table 6).

Usage: tests/bench/master_cost.py [--rounds R] BIN_DIR [BIN_DIR ...]
       (a BIN_DIR holds molecube-master and molecube-worker, e.g. build/bin)
"""
import argparse
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CONFIG = os.path.join(ROOT, "experiments", "paper.pbtxt")
POPULATION = 50000
NEW_PER_GENERATION = POPULATION * 3 // 4


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_master(bin_dir, generations):
    """(master CPU seconds, wall seconds) of one run from scratch."""
    port = free_port()
    endpoint = f"tcp://127.0.0.1:{port}"
    run_dir = tempfile.mkdtemp(prefix="molecube-master-cost-")
    workers = [
        subprocess.Popen([os.path.join(bin_dir, "molecube-worker"), "--connect", endpoint,
                          "--synthetic-ms", "0", "--threads", "1", "--capacity", "64",
                          "--log-level", "warn", "--master-timeout", "30"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(4)
    ]
    start = time.monotonic()
    master = subprocess.Popen(
        [os.path.join(bin_dir, "molecube-master"), "--config", CONFIG, "--population",
         str(POPULATION), "--generations", str(generations), "--workers", "0", "--bind",
         endpoint, "--run-dir", run_dir, "--log-level", "warn"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(master.pid, 0)
    wall = time.monotonic() - start
    master.returncode = os.waitstatus_to_exitcode(status)
    for w in workers:
        w.wait(timeout=60)
    shutil.rmtree(run_dir, ignore_errors=True)
    if master.returncode != 0:
        sys.exit(f"{bin_dir}: molecube-master exited {master.returncode}")
    return usage.ru_utime + usage.ru_stime, wall


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bin_dirs", nargs="+")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--base", type=int, default=2, help="generations of the short run")
    parser.add_argument("--extra", type=int, default=4, help="generations the long run adds")
    args = parser.parse_args()
    totals = {d: [0.0, 0.0] for d in args.bin_dirs}
    for r in range(args.rounds):
        for d in args.bin_dirs:
            short_cpu, short_wall = run_master(d, args.base)
            long_cpu, long_wall = run_master(d, args.base + args.extra)
            totals[d][0] += long_cpu - short_cpu
            totals[d][1] += long_wall - short_wall
            print(f"round {r + 1}, {d}: {1e6 * (long_cpu - short_cpu) / args.extra / NEW_PER_GENERATION:.1f} "
                  f"us CPU per new individual, {(long_wall - short_wall) / args.extra:.2f} s per generation",
                  file=sys.stderr)
    generations = args.rounds * args.extra
    print(f"\n| build | wall per generation (s) | master CPU per generation (s) | us per new individual |")
    print("|---|---|---|---|")
    for d in args.bin_dirs:
        cpu, wall = totals[d]
        print(f"| {d} | {wall / generations:.2f} | {cpu / generations:.2f} | "
              f"{1e6 * cpu / generations / NEW_PER_GENERATION:.1f} |")


if __name__ == "__main__":
    main()
