#!/usr/bin/python3
"""The GA against MAP-Elites on the same number of evaluations, over seeds,
as one table (docs/quality-diversity.md): for each run, the best fitness, and
the coverage and QD score of all the creatures it evaluated, binned by the
same archive axes (those of the MAP-Elites config), so that the GA is judged
on the grid MAP-Elites fills.

    tests/bench/qd_compare.py [--seeds 3] [--out runs/qd-compare] [--bin build/bin]
        [--ga experiments/quick.pbtxt] [--qd experiments/qd-quick.pbtxt] [--workers N]

Runs each (config, seed) into OUT/<config>-<seed> unless it is complete
there already (so a second call only prints), then `molecube-master report
--archive-axes` on it. Prints a markdown table and the mean of each column.
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys


def run(binary, config, seed, run_dir, workers):
    if os.path.exists(os.path.join(run_dir, "summary.json")):
        return
    if os.path.exists(run_dir):
        sys.exit(f"qd_compare: {run_dir} exists without a summary.json: remove it or --resume it")
    print(f"running {os.path.basename(config)} seed {seed} into {run_dir} ...", file=sys.stderr)
    subprocess.run([f"{binary}/molecube-master", "--config", config, "--run-dir", run_dir, "--seed",
                    str(seed), "--workers", str(workers), "--log-level", "warn"], check=True)


def figures(binary, run_dir, axes_config):
    subprocess.run([f"{binary}/molecube-master", "report", "--run-dir", run_dir, "--archive-axes",
                    axes_config, "--no-plot"], check=True, capture_output=True)
    with open(os.path.join(run_dir, "qd.csv")) as f:
        last = list(csv.DictReader(f))[-1]
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    return {"best": summary["best_fitness"], "coverage": float(last["coverage"]),
            "occupied": int(last["occupied"]), "cells": int(last["cells"]),
            "qd_score": float(last["qd_score"]), "simulations": summary["simulations"],
            "wall": summary["wall_seconds"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--out", default="runs/qd-compare")
    parser.add_argument("--bin", default="build/bin")
    parser.add_argument("--ga", default="experiments/quick.pbtxt")
    parser.add_argument("--qd", default="experiments/qd-quick.pbtxt")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for config in (args.ga, args.qd):
        name = os.path.splitext(os.path.basename(config))[0]
        for seed in range(1, args.seeds + 1):
            run_dir = os.path.join(args.out, f"{name}-{seed}")
            run(args.bin, config, seed, run_dir, args.workers)
            rows.append((name, seed, figures(args.bin, run_dir, args.qd)))
    print("| config | seed | best fitness | cells occupied | coverage | QD score | simulations | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for name, seed, f in rows:
        print(f"| {name} | {seed} | {f['best']:.3f} | {f['occupied']} of {f['cells']} | "
              f"{100 * f['coverage']:.1f}% | {f['qd_score']:.1f} | {f['simulations']} | {f['wall']:.0f} |")
    for name in dict.fromkeys(n for n, _, _ in rows):
        fs = [f for n, _, f in rows if n == name]
        mean = lambda k: statistics.mean(f[k] for f in fs)  # noqa: E731
        print(f"| **{name} mean** | | {mean('best'):.3f} | {mean('occupied'):.1f} | "
              f"{100 * mean('coverage'):.1f}% | {mean('qd_score'):.1f} | {mean('simulations'):.0f} | "
              f"{mean('wall'):.0f} |")


if __name__ == "__main__":
    main()
