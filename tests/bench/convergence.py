#!/usr/bin/python3
"""Asks how much of a run's fitness is the physics and how much the
integrator: re-evaluates the best genomes of a finished run with a smaller
physics step and a solver run longer, and prints the share of its fitness
each genome keeps, beside the share it keeps when the friction moves by one
part in a million.

    tests/bench/convergence.py runs/quick-DATE [--genomes N] [--min-fitness F] [--jobs J]

The method is Erez, Tassa & Todorov (ICRA 2015, "Simulation tools for
model-based robotics"): an engine is measured against itself at smaller
steps, the converged answer standing in for the true one. A gait's fitness
that survives a step of 1/2 and 1/4 and four times the solver iterations
is a property of the modelled physics; one that does not lives on the
integrator's error. The physics step is the one the integrator takes (with
substeps, the substep); a last change halves time_step_s itself, which an
articulated world's collision and rows follow. But a walking creature is chaotic (contacts make and
break), so no change leaves its fitness exactly alone: the friction
multiplied by 1 + 1e-6, a change far below anything physical, gives the
floor that chaos sets, and a step change is only meaningful against it.

The genomes: the distinct ones (by genome content) of the run's last kept
set (the kept fraction of its last stored generation, molecube-master report
--export, in rank order) whose stored fitness is at least --min-fitness, at
most --genomes of them. Each is evaluated by molecube-sim under the run's
own sim config, trials and aggregate included, so the nominal evaluation is
the stored fitness again (a warning says when it is not), and then under
that config changed in one thing at a time. A genome's share is the changed
fitness over its nominal one; an evaluation that is not OK (UNSTABLE) counts
as share 0. With connectors on, a second table gives the share of the
genomes' trials that weld and that end welded under each config. The run
dir is only read.
"""
import argparse
import concurrent.futures
import json
import math
import os
import re
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import urllib.parse
from contextlib import closing

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from building import slot_count  # noqa: E402


def fail(message):
    sys.exit(f"convergence.py: {message}")


# ---- the text format of the stored config: enough of it to edit fields ----

# A quoted string, a comment or a brace: what brace matching must see.
TOKEN = re.compile(r'"(?:[^"\\\n]|\\.)*"|#[^\n]*|[{}]')
# One field: `name: value` or `name {` (the body follows).
ENTRY = re.compile(r'(\w+)\s*(?::\s*("(?:[^"\\\n]|\\.)*"|[^\s{}"#]+)|:?\s*\{)')


def body_end(text, start):
    """The index of the brace closing the message whose body starts at start."""
    depth = 1
    for m in TOKEN.finditer(text, start):
        depth += {"{": 1, "}": -1}.get(m.group(), 0)
        if depth == 0:
            return m.start()
    fail("unbalanced braces in the stored config")


def find(body, name):
    """The span of a top-level field of a message body: a scalar's value or a
    sub-message's body (inside its braces); None when absent."""
    i = 0
    while i < len(body):
        m = ENTRY.match(body, i)
        if m is None and body[i] == "#":  # a comment: to the end of its line
            i = body.find("\n", i) + 1 or len(body)
        elif m is None:  # white space, a separator
            i += 1
        elif m.group(2) is not None:
            if m.group(1) == name:
                return m.start(2), m.end(2)
            i = m.end()
        else:
            end = body_end(body, m.end())
            if m.group(1) == name:
                return m.end(), end
            i = end + 1
    return None


def value(body, name, default):
    span = find(body, name)
    return body[span[0]:span[1]] if span else default


def with_value(body, name, new):
    """The body with the top-level scalar `name` set to new (added if absent)."""
    span = find(body, name)
    if span is None:
        return f"{body.rstrip()}\n{name}: {new}\n"
    return body[:span[0]] + str(new) + body[span[1]:]


def with_sub(body, name, change):
    """The body with sub-message `name`'s body replaced by change(its body)."""
    start, end = find(body, name)
    return body[:start] + change(body[start:end]) + body[end:]


# ---- the three kinds of change ----

def friction_variant(block, factor):
    return with_value(block, "friction", repr(float(value(block, "friction", "0.8")) * factor))


# The schema's default substeps per time_step_s (SolverSpec.substeps,
# proto/molecube/v1/sim_config.proto): a stored config leaves out a solver
# block that holds the defaults.
DEFAULT_SUBSTEPS = 2


def physics_step_variant(block, factor):
    """The sim block with the step the integrator takes divided by factor (an
    integer). The integrator takes `solver { substeps: N }` substeps per
    time_step_s (N = DEFAULT_SUBSTEPS when the field or the block is absent),
    so its step is time_step_s / N: N is multiplied by factor and
    time_step_s, which the controller, the collision and the phases count
    in, is left alone."""
    if find(block, "solver") is not None:
        return with_sub(block, "solver", lambda solver: with_value(
            solver, "substeps", int(value(solver, "substeps", str(DEFAULT_SUBSTEPS))) * factor))
    return f"{block.rstrip()}\nsolver {{ substeps: {DEFAULT_SUBSTEPS * factor} }}\n"


def whole_step_variant(block, factor):
    """The sim block with time_step_s divided by factor (an integer) and the
    substeps left alone: every part of the step at factor times its rate,
    the collision and the rows an articulated world builds once per step
    included. The controller's ticks do not move: its rate is a field of its
    own (control { rate_hz }, 60 Hz when absent)."""
    step = float(value(block, "time_step_s", repr(1 / 60)))
    return with_value(block, "time_step_s", repr(step / factor))


# MuJoCo's iterations per step when a MUJOCO block leaves them out
# (MujocoSpec.iterations).
DEFAULT_MUJOCO_ITERATIONS = 100


def iterations_variant(block, factor):
    """The sim block with the constraint solver's iterations per step
    multiplied by factor (an integer): for representation MUJOCO, MuJoCo's
    own (`mujoco { iterations: N }`, 100 when absent); else `solver {
    iterations: N }` when the solver block names them, else the field
    solver_iterations (20 when absent)."""
    if value(block, "representation", '""').strip('"') == "MUJOCO":
        if find(block, "mujoco") is not None:
            return with_sub(block, "mujoco", lambda mujoco: with_value(
                mujoco, "iterations",
                int(value(mujoco, "iterations", str(DEFAULT_MUJOCO_ITERATIONS))) * factor))
        return f"{block.rstrip()}\nmujoco {{ iterations: {DEFAULT_MUJOCO_ITERATIONS * factor} }}\n"
    solver = find(block, "solver")
    if solver is not None and find(block[solver[0]:solver[1]], "iterations") is not None:
        return with_sub(block, "solver", lambda solver: with_value(
            solver, "iterations", int(value(solver, "iterations", "")) * factor))
    return with_value(block, "solver_iterations", int(value(block, "solver_iterations", "20")) * factor)


VARIANTS = [
    ("friction x (1 + 1e-6)", lambda b: friction_variant(b, 1 + 1e-6)),
    ("physics step / 2", lambda b: physics_step_variant(b, 2)),
    ("physics step / 4", lambda b: physics_step_variant(b, 4)),
    ("iterations x 4", lambda b: iterations_variant(b, 4)),
    ("time step / 2 (collision too)", lambda b: whole_step_variant(b, 2)),
]


# ---- the run ----

def read_run(run_dir):
    """(stored config text, last stored generation), from run.db read-only."""
    if not os.path.isdir(run_dir):
        fail(f"{run_dir}: no such run dir")
    db = os.path.join(run_dir, "run.db")
    if not os.path.isfile(db):
        fail(f"{db}: no run.db in the run dir")
    try:
        uri = "file:" + urllib.parse.quote(os.path.abspath(db)) + "?mode=ro"
        with closing(sqlite3.connect(uri, uri=True)) as con:
            config = con.execute("SELECT config FROM run").fetchone()[0]
            (last,) = con.execute("SELECT MAX(generation) FROM generation").fetchone()
    except (sqlite3.Error, TypeError) as e:
        fail(f"{db}: cannot read the run: {e}")
    if last is None:
        fail(f"{db}: no generation stored yet")
    return config, last


def kept_genomes(bin_dir, run_dir, config, last):
    """The export rows of the last kept set's distinct genomes, in rank order,
    and the kept count (population_size x kept_fraction, as the engine rounds)."""
    population = int(value(config, "population_size", "0"))
    kept = int(population * float(value(config, "kept_fraction", "0")) + 0.5)
    master = os.path.join(bin_dir, "molecube-master")
    if not os.access(master, os.X_OK):
        fail(f"{master}: no molecube-master there (build it, or name its dir with --bin)")
    out = subprocess.run([master, "report", "--run-dir", run_dir, "--export", str(last)],
                         capture_output=True, text=True)
    if out.returncode != 0:
        fail(f"molecube-master report --run-dir {run_dir} --export {last} failed: "
             f"{(out.stderr or out.stdout).strip()}")
    rows, seen = [], set()
    for line in out.stdout.splitlines():
        row = json.loads(line)
        key = json.dumps(row["genome"], sort_keys=True)
        if row["rank"] < kept and key not in seen:
            seen.add(key)
            rows.append(row)
    return rows, kept


def elites(bin_dir, run_dir, config, last, min_fitness, count):
    """The run's genomes to measure: (taken, rows, kept), taken the distinct
    genomes of the last kept set that ended OK with a stored fitness of at
    least min_fitness, best first, at most count; and molecube-sim's path.
    Exits with the reason when there are none or no molecube-sim."""
    db = os.path.join(run_dir, "run.db")
    rows, kept = kept_genomes(bin_dir, run_dir, config, last)
    taken = [r for r in rows if r["status"] == "OK" and r["fitness"] >= min_fitness][:count]
    if not taken:
        fail(f"{db}: none of the {len(rows)} distinct genomes of generation {last}'s kept set "
             f"has a fitness >= {min_fitness}")
    sim = os.path.join(bin_dir, "molecube-sim")
    if not os.access(sim, os.X_OK):
        fail(f"{sim}: no molecube-sim there (build it, or name its dir with --bin)")
    return taken, rows, kept, sim


def sim_block(config, db):
    span = find(config, "sim")
    if span is None:
        fail(f"{db}: the stored config has no sim block")
    return config[span[0]:span[1]]


def evaluate(sim, genome_path, config_path, what):
    """molecube-sim's JSON result; what names the genome and the change."""
    out = subprocess.run([sim, genome_path, "--sim-config", config_path, "--json"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        fail(f"{sim} failed (exit {out.returncode}) on {what}: {out.stderr.strip()}")
    try:
        return json.loads(out.stdout.strip().splitlines()[-1])
    except (IndexError, ValueError):
        fail(f"{sim} printed no JSON result on {what}: {out.stdout.strip()[:200]!r}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir")
    parser.add_argument("--genomes", type=int, default=16, help="at most this many distinct genomes, best first (16)")
    parser.add_argument("--min-fitness", type=float, default=0.5,
                        help="only genomes whose stored fitness is at least this, in module lengths (0.5)")
    parser.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "bin"),
                        help="where molecube-master and molecube-sim are (default: build/bin)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="molecube-sim processes at once (default: the CPU count)")
    args = parser.parse_args()
    if args.genomes < 1 or args.jobs < 1:
        parser.error("--genomes and --jobs must be at least 1")

    config, last = read_run(args.run_dir)
    db = os.path.join(args.run_dir, "run.db")
    block = sim_block(config, db)
    taken, rows, kept, sim = elites(args.bin, args.run_dir, config, last, args.min_fitness,
                                    args.genomes)

    name = value(config, "name", '"experiment"').strip('"')
    about = [f"experiment {name}"]
    if find(block, "controller"):
        controller = value(block, 'controller', '').strip('"')
        about.append(f"controller {controller}")
    if find(block, "task"):
        span = find(block, "task")
        task = value(block[span[0]:span[1]], 'type', 'LOCOMOTION').strip('"')
        about.append(f"task {task}")
    print(f"convergence of {args.run_dir}: {', '.join(about)}; generation {last}")
    print(f"took {len(taken)} of the {len(rows)} distinct genomes of the kept set ({kept} ranks), "
          f"those with a stored fitness >= {args.min_fitness}, at most {args.genomes}")

    configs = [("nominal", block)] + [(label, change(block)) for label, change in VARIANTS]
    with tempfile.TemporaryDirectory() as tmp:
        genome_files, config_files = [], []
        for i, row in enumerate(taken):
            genome_files.append(os.path.join(tmp, f"genome{i}.json"))
            with open(genome_files[-1], "w") as f:
                json.dump(row["genome"], f)
        for v, (_, text) in enumerate(configs):
            config_files.append(os.path.join(tmp, f"sim{v}.pbtxt"))
            with open(config_files[-1], "w") as f:
                f.write(text)
        # Every (change, genome) pair at once, keyed: the order they end in is no matter.
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futures = {(v, i): pool.submit(evaluate, sim, genome_files[i], config_files[v],
                                           f"genome id {row['id']} (rank {row['rank']}) under {configs[v][0]}")
                       for v in range(len(configs)) for i, row in enumerate(taken)}
            try:
                results = {key: future.result() for key, future in futures.items()}
            except BaseException:
                pool.shutdown(cancel_futures=True)  # the first failure ends the run
                raise

    # The nominal evaluation: the stored fitness again, bit for bit.
    nominal = []
    for i, row in enumerate(taken):
        r = results[(0, i)]
        named = f"genome id {row['id']} (rank {row['rank']}, hash {r.get('genome_hash', '?')})"
        if r["status"] != "OK" or r["fitness"] != row["fitness"]:
            print(f"convergence.py: warning: {named} re-evaluates to {r['status']} {r['fitness']!r}, "
                  f"stored {row['status']} {row['fitness']!r}", file=sys.stderr)
        if r["status"] != "OK" or r["fitness"] <= 0:
            print(f"convergence.py: warning: {named} has no share: its nominal fitness is "
                  f"{r['status']} {r['fitness']!r}", file=sys.stderr)
            nominal.append(None)
        else:
            nominal.append(r["fitness"])
    fitted = [f for f in nominal if f is not None]
    if not fitted:
        fail("no genome has a positive nominal fitness to take shares of")
    print(f"nominal fitness: champion {results[(0, 0)]['fitness']:.2f}, median {statistics.median(fitted):.2f}, "
          f"{sum(results[(0, i)]['fitness'] == r['fitness'] for i, r in enumerate(taken))} of {len(taken)} "
          f"equal to the stored one")

    table, cells = [], []
    for v, (label, _) in enumerate(configs[1:], start=1):
        shares, not_ok = {}, {}
        for i, n in enumerate(nominal):
            r = results[(v, i)]
            if r["status"] != "OK":
                not_ok[r["status"]] = not_ok.get(r["status"], 0) + 1
            if n is not None:
                shares[i] = r["fitness"] / n if r["status"] == "OK" else 0.0
        bad = sum(not_ok.values())
        if bad:
            kinds = ", ".join(f"{count} {status}" for status, count in sorted(not_ok.items()))
            print(f"note: {label}: {bad} of {len(taken)} evaluations not OK ({kinds}), counted as share 0")
        med = statistics.median(shares.values())
        champ = f"{shares[0]:.2f}" if 0 in shares else "-"
        table.append(f"| {label} | {med:.2f} | {champ} | {min(shares.values()):.2f} | {bad} |")
        cells.append(f"{med:.2f} / {champ}")
    print("| change | median share | champion share | min share | not OK |")
    print("|---|---|---|---|---|")
    print("\n".join(table))
    print("row for the docs (NAME | floor med / champ | step/2 med / champ | step/4 med / champ | iter x4 med / champ | time step/2 med / champ):")
    print(f"| {name} | {' | '.join(cells)} |")
    trials_table(configs, taken, results)
    welds_table(configs, taken, results)
    placed_table(configs, taken, results, build_slots(block))


def trials_table(configs, taken, results):
    """A task that moves the creature (metrics dx_modules, dy_modules): trial
    by trial, under each change, the share of the genomes' trials whose
    displacement stays within 45 degrees of the same trial's under the run's
    own config, and the median share of each trial's fitness: what of the
    behaviour a change keeps, apart from the aggregate (a MIN over the
    trials falls with the one trial that goes worst)."""
    def trials(r):
        return r.get("trials") or [r]
    if not all("dx_modules" in t for t in trials(results[(0, 0)])):
        return
    print("trial by trial:")
    print("| change | trials that keep their direction | median share of a trial's fitness |")
    print("|---|---|---|")
    for v, (label, _) in enumerate(configs[1:], start=1):
        kept, count, shares = 0, 0, []
        for i in range(len(taken)):
            if results[(0, i)]["status"] != "OK" or results[(v, i)]["status"] != "OK":
                continue
            for a, b in zip(trials(results[(0, i)]), trials(results[(v, i)])):
                count += 1
                da, db = (a["dx_modules"], a["dy_modules"]), (b["dx_modules"], b["dy_modules"])
                na, nb = math.hypot(*da), math.hypot(*db)
                if na > 0 and nb > 0:
                    cos = (da[0] * db[0] + da[1] * db[1]) / (na * nb)
                    kept += math.degrees(math.acos(max(-1.0, min(1.0, cos)))) <= 45
                if a["fitness"] > 0:
                    shares.append(b["fitness"] / a["fitness"])
        if count:
            median = f"{statistics.median(shares):.2f}" if shares else "-"
            print(f"| {label} | {kept} of {count} ({100 * kept / count:.0f}%) | {median} |")


def build_slots(block):
    """BUILD's slot count from a sim block (building.py's reading); None for
    another task."""
    task = find(block, "task")
    if not task or value(block[task[0]:task[1]], "type", "").strip('"') != "BUILD":
        return None
    return slot_count(block)


def placed_table(configs, taken, results, slots):
    """BUILD: the share of the genomes' trials that end with every slot
    filled (metric blocks_placed) under each config: whether a block lies
    placed is the step that a fitness's share hides."""
    def trials(r):
        return r.get("trials") or [r]
    if not slots:
        return
    print(f"trials that end with all {slots} slot(s) filled (genomes x trials):")
    print("| config | all placed |")
    print("|---|---|")
    for v, (label, _) in enumerate(configs):
        placed = count = 0
        for i in range(len(taken)):
            r = results[(v, i)]
            for t in trials(r):
                count += 1
                placed += r["status"] == "OK" and t["blocks_placed"] >= slots
        print(f"| {label} | {placed}/{count} |")


def welds_table(configs, taken, results):
    """With connectors: the share of the genomes' trials that weld at all
    and that end the motion welded (their metrics captures and
    welds_at_end), under each config. A weld is a threshold event, which
    the fitness's aggregate over the trials (MIN, say) turns into a cliff:
    this says how often it happens, trial by trial."""
    def trials(r):
        return r.get("trials") or [r]
    if not all("welds_at_end" in t for r in results.values() if r["status"] == "OK"
               for t in trials(r)):
        return
    print("trials that weld, and that end welded (genomes x trials):")
    print("| config | weld | end welded |")
    print("|---|---|---|")
    for v, (label, _) in enumerate(configs):
        welded = ended = count = 0
        for i in range(len(taken)):
            r = results[(v, i)]
            for t in trials(r):
                count += 1
                ok = r["status"] == "OK"
                welded += ok and t.get("captures", 0) > 0
                ended += ok and t.get("welds_at_end", 0) >= 1
        print(f"| {label} | {welded}/{count} | {ended}/{count} |")


if __name__ == "__main__":
    main()
