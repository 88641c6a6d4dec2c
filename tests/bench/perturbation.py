#!/usr/bin/python3
"""Re-evaluates the best genomes of a finished run under small changes of the
physics, and prints one table: how much fitness the elites keep when the
friction or the motor torque moves by a few percent. Each evaluation is the
run's own: its trials and their aggregate, so a robust run's fitness is
measured as it evolved (the change scales the nominal value its trials
perturb around). For a TARGET run a second table gives the share kept at
each bearing: the trials of bearing b (k % bearings = b) under the run's
aggregate. --one-trial takes the trials out instead (one nominal trial per
evaluation, as tables measured before the trials were kept were).

    tests/bench/perturbation.py runs/quick-DATE [--genomes N | --all-ranks] [--one-trial] [--bin build/bin]

Reads the run's last stored generation (molecube-master report --export), writes
each distinct genome of its kept set (or, with --all-ranks, of the whole
generation; at most --genomes of them) to a JSON genome file, and runs
molecube-sim on it with the run's own simulation config changed by one
field at a time. Nothing in the run dir is changed.
"""
import argparse
import json
import os
import re
import sqlite3
import statistics
import subprocess
import sys
import tempfile


def stored_config(run_dir):
    """The run's experiment config (text format, every field), from run.db."""
    db = os.path.join(run_dir, "run.db")
    try:
        return sqlite3.connect(f"file:{db}?mode=ro", uri=True).execute("SELECT config FROM run").fetchone()[0]
    except sqlite3.Error as e:
        sys.exit(f"perturbation.py: {db}: {e}")


def kept_count(config):
    """population_size x kept_fraction, as the engine rounds it."""
    population = int(re.search(r"^population_size: (\d+)$", config, re.M).group(1))
    fraction = float(re.search(r"^kept_fraction: (\S+)$", config, re.M).group(1))
    return int(population * fraction + 0.5)


def sim_block(run_dir):
    """The run's simulation config (text format, every field), from run.db."""
    db = os.path.join(run_dir, "run.db")
    config = stored_config(run_dir)
    start = config.find("\nsim {")
    if start < 0:
        sys.exit(f"perturbation.py: {db}: the stored config has no sim block")
    depth, i = 0, config.index("{", start)
    for j in range(i, len(config)):
        depth += {"{": 1, "}": -1}.get(config[j], 0)
        if depth == 0:
            return config[i + 1:j]
    sys.exit(f"perturbation.py: {db}: unbalanced sim block")


def without_trials(block):
    """The sim block with its trials block removed: one nominal trial."""
    start = block.find("trials {")
    if start < 0:
        return block
    return block[:start] + block[block.index("}", start) + 1:]


def bearing_count(block):
    """The number of TARGET bearings of a sim block, or 0 for another task."""
    if not re.search(r"^\s*type: TARGET$", block, re.M):
        return 0
    return max(1, len(re.findall(r"^\s*bearings_deg: ", block, re.M)))


def aggregate_of(block):
    """The trials' aggregate as a function of a list of fitnesses."""
    match = re.search(r"^\s*aggregate: (\S+)$", block, re.M)
    name = match.group(1) if match else "MEAN"
    if name == "MIN":
        return min
    if name == "QUANTILE":
        q = float(re.search(r"^\s*quantile: (\S+)$", block, re.M).group(1))

        def quantile(values):
            v = sorted(values)
            h = q * (len(v) - 1)
            low = int(h)
            high = min(low + 1, len(v) - 1)
            return v[low] + (h - low) * (v[high] - v[low])
        return quantile
    return statistics.mean


def with_field(block, field, change):
    """The sim block with one top-level numeric field changed: change(old)."""
    pattern = re.compile(rf"^(\s*{field}: )(\S+)$", re.M)
    match = pattern.search(block)
    if not match:
        sys.exit(f"perturbation.py: the stored sim config has no {field}")
    return pattern.sub(lambda m: f"{m.group(1)}{change(float(m.group(2)))!r}", block, count=1)


def measure(run_dir, max_genomes=1000, all_ranks=False, bin_dir=None, one_trial=False, by_bearing=None):
    """Re-evaluates the run's last stored generation under each change.
    Returns (last generation, ranks or None, genomes, rows, shares): rows
    are (change, mean fitness, best, median kept share, worst kept share),
    shares the kept shares of every (genome, friction or torque change)
    pair, and rows[-2:] are the solver at 40 and 80 iterations. A list
    given as by_bearing gets, for a TARGET run, one (change, [median share
    of bearing b for each b]) per change."""
    bin_dir = bin_dir or os.path.join(os.path.dirname(__file__), "..", "..", "build", "bin")
    # The last stored generation, from run.db: summary.json is the end of a
    # session and says nothing of a run that was stopped and is resumed.
    db_path = os.path.join(run_dir, "run.db")
    try:
        with sqlite3.connect(f"file:{db_path}?mode=ro", uri=True) as db:
            (last,) = db.execute("SELECT MAX(generation) FROM generation").fetchone()
    except sqlite3.Error as e:
        sys.exit(f"perturbation.py: {db_path}: {e}")
    if last is None:
        sys.exit(f"perturbation.py: {db_path}: no generation stored yet")
    export = subprocess.run([os.path.join(bin_dir, "molecube-master"), "report", "--run-dir", run_dir,
                             "--export", str(last)], capture_output=True, text=True)
    if export.returncode != 0:
        sys.exit(f"perturbation.py: report --export {last} failed: {export.stderr.strip()}")
    # The distinct genomes by rank (a converged kept set holds many copies
    # of one).
    ranks = None if all_ranks else kept_count(stored_config(run_dir))
    genomes, seen = [], set()
    for line in export.stdout.splitlines():
        row = json.loads(line)
        if ranks is not None and row["rank"] >= ranks:
            continue
        key = json.dumps(row["genome"], sort_keys=True)
        if row["status"] == "OK" and key not in seen and len(genomes) < max_genomes:
            seen.add(key)
            genomes.append(row["genome"])

    # The run's own sim config, with one field changed at a time: the
    # friction and the motor torque by a few percent, and the solver run
    # to convergence (a fitness that lives on solver error does not keep).
    block = sim_block(run_dir)
    if one_trial:
        block = without_trials(block)
    bearings = bearing_count(block) if "trials {" in block else 0
    aggregate = aggregate_of(block)
    changes = [("nominal", block)]
    for field in ("friction", "motor_max_torque_nm"):
        for factor in (0.98, 1.02, 0.95, 1.05, 0.92, 1.08):
            changes.append((f"{field} x{factor}", with_field(block, field, lambda v, f=factor: v * f)))
    for iterations in (20, 40, 80):
        changes.append((f"solver_iterations {iterations}", with_field(block, "solver_iterations", lambda v, i=iterations: i)))
    with tempfile.TemporaryDirectory() as tmp:
        files = []
        for i, g in enumerate(genomes):
            path = os.path.join(tmp, f"g{i}.json")
            with open(path, "w") as f:
                json.dump(g, f)
            files.append(path)
        rows = []
        nominal = None
        nominal_bearings = None
        all_shares = []
        for name, text in changes:
            cfg = os.path.join(tmp, "sim.pbtxt")
            with open(cfg, "w") as f:
                f.write(text)
            fitness = []
            per_bearing = []  # per genome: the aggregate of each bearing's trials
            for path in files:
                out = subprocess.run([os.path.join(bin_dir, "molecube-sim"), path, "--sim-config", cfg, "--json"],
                                     capture_output=True, text=True)
                if out.returncode != 0:
                    sys.exit(f"perturbation.py: molecube-sim {path}: {out.stderr.strip()}")
                result = json.loads(out.stdout)
                fitness.append(result["fitness"])
                if bearings:
                    trials = result["trials"]
                    per_bearing.append([aggregate([t["fitness"] for t in trials if t["trial"] % bearings == b])
                                        for b in range(bearings)])
            if nominal is None:
                nominal = fitness
                nominal_bearings = per_bearing
            if bearings and by_bearing is not None:
                by_bearing.append((name, [statistics.median(
                    [g[b] / n[b] for g, n in zip(per_bearing, nominal_bearings) if n[b] > 0] or [float("nan")])
                    for b in range(bearings)]))
            kept = [f / n for f, n in zip(fitness, nominal) if n > 0]
            if name.startswith(("friction", "motor")):
                all_shares += kept
            rows.append((name, statistics.mean(fitness), max(fitness), statistics.median(kept), min(kept)))
    return last, ranks, genomes, rows, all_shares


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir")
    parser.add_argument("--genomes", type=int, default=1000, help="at most this many distinct genomes, best first")
    parser.add_argument("--all-ranks", action="store_true", help="the whole last generation, not only its kept set")
    parser.add_argument("--one-trial", action="store_true",
                        help="take the run's trials out: one nominal trial per evaluation")
    parser.add_argument("--bin", default=None, help="where molecube-master and molecube-sim are (default: build/bin)")
    args = parser.parse_args()
    by_bearing = []
    last, ranks, genomes, rows, all_shares = measure(args.run_dir, args.genomes, args.all_ranks, args.bin,
                                                     args.one_trial, by_bearing)
    what = "generation" if args.all_ranks else f"kept set ({ranks} ranks)"
    print(f"the {len(genomes)} distinct genomes of the {what} of {args.run_dir}, generation {last}, "
          + ("one nominal trial" if args.one_trial else "under the run's own trials and aggregate"))
    print(f"| change | mean fitness | best | median kept share | worst kept share |")
    print(f"|---|---|---|---|---|")
    for name, mean, best, med, worst in rows:
        print(f"| {name} | {mean:.2f} | {best:.2f} | {med:.2f} | {worst:.2f} |")
    print(f"median kept share over the {len(all_shares)} (genome, friction or torque change) pairs: "
          f"{statistics.median(all_shares):.2f}")
    if by_bearing:
        count = len(by_bearing[0][1])
        print(f"\nmedian share kept at each bearing (its trials under the run's aggregate):")
        print("| change | " + " | ".join(f"bearing {b}" for b in range(count)) + " |")
        print("|---|" + "---|" * count)
        for name, shares in by_bearing[1:]:
            print(f"| {name} | " + " | ".join(f"{v:.2f}" for v in shares) + " |")


if __name__ == "__main__":
    main()
