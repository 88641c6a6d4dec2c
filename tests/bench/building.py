#!/usr/bin/python3
"""How often a BUILD run's last kept set places its blocks, trial by trial:
the placement table docs/reconfiguration.md gives for build-quick.

    tests/bench/building.py runs/build-quick

Reads the run's run.db (read-only): its last stored generation's kept set
(the experiment's kept fraction of the population, in rank order), and for
each of those individuals every trial's stored metrics. Prints one line per
individual (its fitness, and per trial the blocks placed, the stages
completed, the blocks held at the end and the welds formed), then how many
place every slot in every trial, and per trial how many of the kept do.
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(__file__))
from assembly import last_kept_trials  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    args = parser.parse_args()
    generation, kept, config, individuals = last_kept_trials(args.run_dir, "building.py")
    path = os.path.join(args.run_dir, "run.db")
    if not individuals or "blocks_placed" not in individuals[min(individuals)]["trials"][0]:
        sys.exit(f"building.py: {path}: no blocks_placed metric (not a BUILD run?)")
    slots = slot_count(config)
    print(f"generation {generation}, its {kept} kept; {slots} slot(s)")
    print(f"{'rank':>4}  {'genome':16}  {'fitness':>8}  "
          "placed / stages / held at end / welds, by trial")
    every_trial, per_trial = 0, {}
    for rank, entry in sorted(individuals.items()):
        trials = entry["trials"]
        full = [t["blocks_placed"] >= slots for t in trials]
        every_trial += all(full)
        for k, placed in enumerate(full):
            per_trial[k] = per_trial.get(k, 0) + placed
        cells = "  ".join(f"{int(t['blocks_placed'])}/{int(t['stages_completed'])}/"
                          f"{int(t['blocks_held_at_end'])}/{int(t['welds_formed']):2d}"
                          for t in trials)
        print(f"{rank:>4}  {entry['hash']:16}  {entry['fitness']:8.3f}  {cells}"
              f"{'  *' if all(full) else ''}")
    print(f"{every_trial} of {len(individuals)} kept place every slot in every trial (*)")
    print("by trial: " + ", ".join(f"trial {k}: {n} of {len(individuals)}"
                                   for k, n in sorted(per_trial.items())))


def slot_count(config):
    """The slots of the stored experiment's BUILD scene: the listed ones,
    else the generator's count (default 1), read inside its `build {}`
    with the comments left out."""
    config = re.sub(r"#[^\n]*", "", config)
    start = config.find("build {")
    if start < 0:
        return 1
    depth, end = 0, start
    for end in range(start, len(config)):
        depth += {"{": 1, "}": -1}.get(config[end], 0)
        if depth == 0 and config[end] == "}":
            break
    block = config[start:end]
    listed = len(re.findall(r"\bslots\s*\{", block))
    if listed:
        return listed
    count = re.search(r"\bcount\s*:\s*(\d+)", block)
    return int(count.group(1)) if count else 1


if __name__ == "__main__":
    main()
