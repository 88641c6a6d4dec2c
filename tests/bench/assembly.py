#!/usr/bin/python3
"""How many of a connectors run's last kept set end the motion welded, in
every trial: the figure docs/reconfiguration.md gives for assemble-quick.

    tests/bench/assembly.py runs/assemble-quick

Reads the run's run.db (read-only): its last stored generation's kept set
(the experiment's kept fraction of the population, in rank order), and for
each of those individuals every trial's stored metrics. Prints one line per
individual (its fitness, and per trial welds_at_end, the seconds its robot
held together and its breaks), then how many end with a weld between parts
in every trial, and how many of the distinct genomes do.
"""
import argparse
import json
import os
import sqlite3
import sys
from contextlib import closing


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    args = parser.parse_args()
    generation, kept, config, individuals = last_kept_trials(args.run_dir, "assembly.py")
    path = os.path.join(args.run_dir, "run.db")
    if not individuals or "welds_at_end" not in individuals[min(individuals)]["trials"][0]:
        sys.exit(f"assembly.py: {path}: no welds_at_end metric (connectors off?)")
    print(f"generation {generation}, its {kept} kept")
    print(f"{'rank':>4}  {'genome':16}  {'fitness':>8}  welded at end / held s / breaks, by trial")
    ended, distinct = 0, {}
    for rank, entry in sorted(individuals.items()):
        trials = entry["trials"]
        every = all(t["welds_at_end"] >= 1 for t in trials)
        ended += every
        distinct[entry["hash"]] = every
        cells = "  ".join(f"{int(t['welds_at_end'])}/{t.get('group_held_s', 0):4.1f}/"
                          f"{int(t['breaks'])}" for t in trials)
        print(f"{rank:>4}  {entry['hash']:16}  {entry['fitness']:8.3f}  {cells}"
              f"{'  *' if every else ''}")
    print(f"{ended} of {len(individuals)} kept end welded in every trial (*); "
          f"{sum(distinct.values())} of {len(distinct)} distinct genomes")


def last_kept_trials(run_dir, tool):
    """(generation, kept count, stored experiment config, {rank: {"hash",
    "fitness", "trials": [metrics per trial]}}) of a run's last stored
    generation's kept set, read-only; exits naming `tool` when there is
    none."""
    path = os.path.join(run_dir, "run.db")
    if not os.path.exists(path):
        sys.exit(f"{tool}: no run.db in {run_dir}")
    with closing(sqlite3.connect(f"file:{path}?mode=ro", uri=True)) as db:
        config, = db.execute("SELECT config FROM run").fetchone()
        generation, = db.execute("SELECT MAX(generation) FROM generation").fetchone()
        if generation is None:
            sys.exit(f"{tool}: {path} has no generation yet")
        kept = kept_count(config)
        rows = db.execute(
            "SELECT i.rank, i.hash, i.fitness, t.trial, t.metrics FROM individual i "
            "JOIN individual_trial t USING (generation, rank) "
            "WHERE i.generation = ? AND i.rank < ? ORDER BY i.rank, t.trial",
            (generation, kept)).fetchall()
    individuals = {}
    for rank, genome_hash, fitness, trial, metrics in rows:
        entry = individuals.setdefault(rank, {"hash": genome_hash, "fitness": fitness,
                                              "trials": []})
        entry["trials"].append(json.loads(metrics))
    return generation, kept, config, individuals


def kept_count(config):
    """population_size x kept_fraction of the stored experiment (text
    format), as the engine rounds it."""
    fields = {}
    for line in config.splitlines():
        name, _, rest = line.strip().partition(":")
        if name in ("population_size", "kept_fraction") and name not in fields:
            fields[name] = float(rest.split("#")[0])
    # The schema's defaults (proto/molecube/v1/experiment.proto) where unset.
    return int(fields.get("population_size", 1024) * fields.get("kept_fraction", 0.25) + 0.5)


if __name__ == "__main__":
    main()
