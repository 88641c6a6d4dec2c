#!/usr/bin/python3
"""What the Python package costs beside molecube-sim: the same random
creatures (Genome.random, written to genome files) evaluated by molecube-sim
(its own per-evaluation wall time, the simulator alone) and by
molecube.simulate (the whole call from Python: arguments, GIL, result),
one after the other in one run, at 8, 16 and 30 modules.

    PYTHONPATH=build/python tests/bench/python_overhead.py [--count N] [--bin DIR]

Prints a table: per evaluation, molecube-sim's median wall, the median of
simulate()'s call, and their ratio; and the median of simulate()'s call less
the simulator's own wall time (result.wall_ms), the binding's overhead.

A second table: the same creatures' nominal trial driven by CreatureEnv,
each control tick given the commands their own controller gave (the
replay, which gives the same fitness bit for bit): the episode's wall
(reset and every step) against simulate()'s for that trial, and the cost
per step beyond the simulation's own.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import molecube

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--count", type=int, default=10, help="creatures per size (default 10)")
    parser.add_argument("--bin", default=str(ROOT / "build" / "bin"),
                        help="where molecube-sim is (default build/bin)")
    args = parser.parse_args()
    sim = molecube.SimConfig()
    print(f"{args.count} creatures per size, the default sim config, one core")
    print("| modules | molecube-sim: median ms | simulate(): median ms | ratio "
          "| simulate() less the simulator's wall: median ms |")
    print("|---|---|---|---|---|")
    for modules in (8, 16, 30):
        native, calls, overhead = [], [], []
        with tempfile.TemporaryDirectory() as scratch:
            for seed in range(1, args.count + 1):
                genome = molecube.Genome.random(modules, seed=seed)
                path = pathlib.Path(scratch) / f"{seed}.json"
                path.write_text(genome.to_json())
                out = subprocess.run([f"{args.bin}/molecube-sim", str(path), "--json"],
                                     check=True, capture_output=True, text=True).stdout
                native.append(json.loads(out)["wall_ms"])
                started = time.perf_counter()
                result = molecube.simulate(genome, sim)
                call_ms = (time.perf_counter() - started) * 1000
                calls.append(call_ms)
                overhead.append(call_ms - result.wall_ms)
        a, b = statistics.median(native), statistics.median(calls)
        print(f"| {modules} | {a:.1f} | {b:.1f} | {b / a:.3f} | {statistics.median(overhead):.3f} |")
    print()
    print("| modules | simulate(trial=0): median ms | CreatureEnv episode: median ms | ratio "
          "| per step beyond the simulation: median µs |")
    print("|---|---|---|---|---|")
    for modules in (8, 16, 30):
        plain, driven, per_step = [], [], []
        for seed in range(1, args.count + 1):
            genome = molecube.Genome.random(modules, seed=seed)
            t = molecube.simulate(genome, sim, trial=0, record=True).trajectory
            commands = t.commands[t.motion]
            started = time.perf_counter()
            molecube.simulate(genome, sim, trial=0)
            plain_ms = (time.perf_counter() - started) * 1000
            env = molecube.CreatureEnv(genome, sim)
            started = time.perf_counter()
            env.reset()
            for action in commands:
                env.step(action)
            driven_ms = (time.perf_counter() - started) * 1000
            plain.append(plain_ms)
            driven.append(driven_ms)
            per_step.append((driven_ms - plain_ms) * 1000 / len(commands))
        a, b = statistics.median(plain), statistics.median(driven)
        print(f"| {modules} | {a:.1f} | {b:.1f} | {b / a:.3f} | {statistics.median(per_step):.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
