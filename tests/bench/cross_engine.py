#!/usr/bin/python3
"""Checks a run's elites in a second engine: re-evaluates the best genomes of
a finished run in Bullet (the run's own representation, or ARTICULATED when
the run evolved in MuJoCo) and in MuJoCo (representation MUJOCO), under the
run's own sim config, trials and aggregate included, and prints per genome
both fitnesses, their ratio, and whether the two engines move the creature
the same way: the angle between its mean displacements over the trials, and
"yes" when it is within 45 degrees. Then the share of genomes that agree,
the median ratio, the same two trial by trial (each trial's fitness and
displacement, apart from the aggregate), and each engine's cost per
evaluation, measured side by side in this one run (the same genomes,
alternating engines).

    tests/bench/cross_engine.py runs/quick-DATE [--genomes N] [--min-fitness F] [--jobs J]

The genomes are convergence.py's: the distinct ones of the run's last kept
set whose stored fitness is at least --min-fitness, at most --genomes, best
first. The ratio is MuJoCo's fitness over Bullet's for a run evolved in
Bullet, and Bullet's over MuJoCo's for one evolved in MuJoCo: the other
engine's over the run's own. An evaluation that is not OK counts as
fitness 0. The MUJOCO representation does the flat-ground tasks only
(docs/cross-engine.md): a run of another task is refused by molecube-sim,
whose message this prints. The run dir is only read.
"""
import argparse
import concurrent.futures
import json
import math
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from convergence import (elites, evaluate, physics_step_variant, read_run,  # noqa: E402
                         sim_block, value, with_value)

MUJOCO = "MUJOCO"


def displacement(result):
    """The mean over the trials of the centre of mass's displacement (module
    units, x and y), from the task's metrics; None when it has none."""
    trials = result.get("trials") or [result]
    points = [(t["dx_modules"], t["dy_modules"]) for t in trials
              if "dx_modules" in t and "dy_modules" in t]
    if not points:
        return None
    return (statistics.fmean(p[0] for p in points), statistics.fmean(p[1] for p in points))


def angle_deg(a, b):
    """The angle between two displacements (degrees); None if either is none or 0."""
    if a is None or b is None or math.hypot(*a) == 0 or math.hypot(*b) == 0:
        return None
    cos = (a[0] * b[0] + a[1] * b[1]) / (math.hypot(*a) * math.hypot(*b))
    return math.degrees(math.acos(max(-1.0, min(1.0, cos))))


def fitness(result):
    return result["fitness"] if result["status"] == "OK" else 0.0


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir")
    parser.add_argument("--genomes", type=int, default=16,
                        help="at most this many distinct genomes, best first (16)")
    parser.add_argument("--min-fitness", type=float, default=0.5,
                        help="only genomes whose stored fitness is at least this (0.5)")
    parser.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                      "..", "..", "build", "bin"),
                        help="where molecube-master and molecube-sim are (default: build/bin)")
    parser.add_argument("--mujoco-step-divisor", type=int, default=1,
                        help="MuJoCo's physics step divided by this (the solver's substeps "
                             "multiplied; default 1: the run's own step). For a run evolved in "
                             "Bullet only: it checks Bullet's elites in a finer MuJoCo")
    parser.add_argument("--jobs", type=int, default=1,
                        help="molecube-sim processes at once (default 1: the costs are then "
                             "one core's)")
    args = parser.parse_args()
    if args.genomes < 1 or args.jobs < 1 or args.mujoco_step_divisor < 1:
        parser.error("--genomes, --jobs and --mujoco-step-divisor must be at least 1")

    config, last = read_run(args.run_dir)
    db = os.path.join(args.run_dir, "run.db")
    block = sim_block(config, db)
    own = value(block, "representation", '"ARTICULATED"').strip('"')
    # Bullet's world: the run's own, or the default for a run evolved in MuJoCo.
    bullet_kind = "ARTICULATED" if own == MUJOCO else own
    own_engine, other = ("MuJoCo", bullet_kind) if own == MUJOCO else ("Bullet", MUJOCO)
    taken, rows, kept, sim = elites(args.bin, args.run_dir, config, last, args.min_fitness,
                                    args.genomes)

    name = value(config, "name", '"experiment"').strip('"')
    print(f"experiment {name}, evolved in {own_engine} ({own}), generation {last}: "
          f"{len(taken)} of {len(rows)} distinct kept genomes (of {kept} kept) with fitness "
          f">= {args.min_fitness}, each under the run's own sim config in both engines"
          + (f", MuJoCo's physics step / {args.mujoco_step_divisor}"
             if args.mujoco_step_divisor > 1 else ""))

    with tempfile.TemporaryDirectory() as tmp:
        configs = {}
        for representation in (bullet_kind, MUJOCO):
            text = with_value(block, "representation", f'"{representation}"')
            if representation == MUJOCO and args.mujoco_step_divisor > 1:
                text = physics_step_variant(text, args.mujoco_step_divisor)
            path = os.path.join(tmp, f"{representation}.pbtxt")
            with open(path, "w") as f:
                f.write(text)
            configs[representation] = path
        jobs = []
        for i, row in enumerate(taken):
            genome = os.path.join(tmp, f"genome{i}.json")
            with open(genome, "w") as f:
                json.dump(row["genome"], f)
            for representation in (bullet_kind, MUJOCO):
                jobs.append((i, representation, genome))
        results = {}
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futures = {pool.submit(evaluate, sim, genome, configs[rep],
                                   f"genome {i} in {rep}"): (i, rep)
                       for i, rep, genome in jobs}
            for future in concurrent.futures.as_completed(futures):
                results[futures[future]] = future.result()

    own_key = MUJOCO if own == MUJOCO else bullet_kind
    other_key = other
    print()
    print(f"| genome | stored | Bullet | MuJoCo | {'MuJoCo / Bullet' if own_key == bullet_kind else 'Bullet / MuJoCo'} "
          f"| Bullet displacement | MuJoCo displacement | angle | same way |")
    print("|---|---|---|---|---|---|---|---|---|")
    ratios, agree, angles = [], 0, []
    for i, row in enumerate(taken):
        bullet, mujoco = results[(i, bullet_kind)], results[(i, MUJOCO)]
        mine, theirs = results[(i, own_key)], results[(i, other_key)]
        if fitness(mine) != row["fitness"] and not (own_key == MUJOCO and
                                                    args.mujoco_step_divisor > 1):
            print(f"warning: genome {i}'s fitness in its own engine is {fitness(mine)!r}, "
                  f"not the stored {row['fitness']!r}", file=sys.stderr)
        ratio = fitness(theirs) / fitness(mine) if fitness(mine) != 0 else float("nan")
        ratios.append(ratio)
        db_, dm = displacement(bullet), displacement(mujoco)
        angle = angle_deg(db_, dm)
        same = angle is not None and angle <= 45
        agree += same
        if angle is not None:
            angles.append(angle)
        show = lambda d: "—" if d is None else f"({d[0]:+.2f}, {d[1]:+.2f})"  # noqa: E731
        print(f"| {i} | {row['fitness']:.3f} | {fitness(bullet):.3f} | {fitness(mujoco):.3f} | "
              f"{ratio:.2f} | {show(db_)} | {show(dm)} | "
              f"{'—' if angle is None else f'{angle:.0f}°'} | {'yes' if same else 'no'} |")
    finite = [r for r in ratios if not math.isnan(r)]
    # The same, trial by trial: how much of the genomes' behaviour carries
    # over, apart from the aggregate (a MIN over the trials falls with the
    # one trial that goes worst in the other engine).
    trial_ratios, trial_agree, trial_count = [], 0, 0
    for i in range(len(taken)):
        mine, theirs = results[(i, own_key)], results[(i, other_key)]
        if mine["status"] != "OK" or theirs["status"] != "OK":
            continue
        for a, b in zip(mine.get("trials") or [mine], theirs.get("trials") or [theirs]):
            trial_count += 1
            if a["fitness"] > 0:  # a share of a positive fitness, as convergence.py
                trial_ratios.append(b["fitness"] / a["fitness"])
            angle = angle_deg(*[(t["dx_modules"], t["dy_modules"]) if "dx_modules" in t else None
                                for t in (a, b)])
            trial_agree += angle is not None and angle <= 45
    print()
    print(f"direction of travel kept: {agree} of {len(taken)} genomes "
          f"({100 * agree / len(taken):.0f}%; goal >= 80%)")
    print(f"median ratio of the other engine's fitness to the run's own: "
          f"{statistics.median(finite) if finite else float('nan'):.2f} (goal >= 0.5)")
    if angles:
        print(f"median angle between the displacements: {statistics.median(angles):.0f}°")
    if trial_count:
        print(f"trial by trial: direction kept in {trial_agree} of {trial_count} trials "
              f"({100 * trial_agree / trial_count:.0f}%), median ratio "
              f"{statistics.median(trial_ratios) if trial_ratios else float('nan'):.2f}")
    bullet_ms = [results[(i, bullet_kind)]["wall_ms"] for i in range(len(taken))]
    mujoco_ms = [results[(i, MUJOCO)]["wall_ms"] for i in range(len(taken))]
    print()
    print(f"cost per evaluation (median wall time, {args.jobs} molecube-sim at once, the same "
          f"{len(taken)} genomes, every trial):")
    print("| engine | ms | ratio |")
    print("|---|---|---|")
    print(f"| Bullet ({bullet_kind}) | {statistics.median(bullet_ms):.1f} | 1.00 |")
    print(f"| MuJoCo ({MUJOCO}) | {statistics.median(mujoco_ms):.1f} | "
          f"{statistics.median(mujoco_ms) / statistics.median(bullet_ms):.2f} |")


if __name__ == "__main__":
    main()
