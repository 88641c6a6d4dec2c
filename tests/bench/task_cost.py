#!/usr/bin/python3
"""What each task costs per evaluation, against locomotion: the same random
creatures (molecube-sim --random, a fixed seed) under each task's default
scene, in turns, and one table of median wall times and their ratios to
LOCOMOTION measured in the same run (this machine is noisy: compare the
ratios, not the times).

    tests/bench/task_cost.py [--modules 10] [--count 30] [--rounds 3] [--bin build/bin]
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile

TASKS = {
    "LOCOMOTION": "",
    "PUSH": "task { type: \"PUSH\" }",
    "TARGET": "task { type: \"TARGET\" }",
    "TERRAIN ROUGH": "task { type: \"TERRAIN\" }",
    "TERRAIN STEPS": "task { type: TERRAIN terrain { kind: STEPS } }",
}


def median_wall_ms(binary, config, modules, count):
    out = subprocess.run([binary, "--sim-config", config, "--random", str(modules), "--count",
                          str(count), "--seed", "1", "--json"],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])["median_wall_ms"]


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--modules", type=int, default=10)
    parser.add_argument("--count", type=int, default=30)
    parser.add_argument("--rounds", type=int, default=3, help="turns of every task")
    parser.add_argument("--bin", default="build/bin")
    args = parser.parse_args()
    binary = os.path.join(args.bin, "molecube-sim")
    with tempfile.TemporaryDirectory() as tmp:
        configs = {}
        for name, text in TASKS.items():
            configs[name] = os.path.join(tmp, name.replace(" ", "_") + ".pbtxt")
            with open(configs[name], "w") as f:
                f.write(text + "\n")
        times = {name: [] for name in TASKS}
        for _ in range(args.rounds):
            for name in TASKS:
                times[name].append(median_wall_ms(binary, configs[name], args.modules, args.count))
    base = statistics.median(times["LOCOMOTION"])
    print(f"{args.count} random creatures of {args.modules} modules, {args.rounds} rounds, one core")
    print("| task | median wall (ms) | ratio to LOCOMOTION |")
    print("|---|---|---|")
    for name in TASKS:
        t = statistics.median(times[name])
        print(f"| {name} | {t:.1f} | {t / base:.2f} |")


if __name__ == "__main__":
    main()
