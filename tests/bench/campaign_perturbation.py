#!/usr/bin/python3
"""The elites' robustness across a campaign, per configuration: for every
finished run of RUN_DIR (molecube-master campaign), perturbation.py's
re-evaluation of the best distinct genomes of its last kept set, then one
table with, per configuration over its seeds, the median share of fitness
the elites keep under a friction or torque change of 2-8%, and with the
solver at 40 and 80 iterations (each run's median share, then the median
and the range over the seeds).

    tests/bench/campaign_perturbation.py runs/CAMPAIGN [--genomes 4] [--one-trial] [--bin build/bin]

Each evaluation is the run's own (its trials and aggregate); --one-trial
takes the trials out, as the tables measured before the bench kept them.
"""
import argparse
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(__file__))
from perturbation import measure  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir")
    parser.add_argument("--genomes", type=int, default=4, help="distinct kept genomes per run, best first")
    parser.add_argument("--one-trial", action="store_true",
                        help="take each run's trials out: one nominal trial per evaluation")
    parser.add_argument("--bin", default=None)
    args = parser.parse_args()
    try:
        with open(os.path.join(args.run_dir, "campaign.json")) as f:
            campaign = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"campaign_perturbation.py: {args.run_dir}/campaign.json: {e}")
    per_config = {}
    for run in sorted(os.listdir(args.run_dir)):
        path = os.path.join(args.run_dir, run)
        if "-seed-" not in run or not os.path.exists(os.path.join(path, "summary.json")):
            continue
        config = run.rsplit("-seed-", 1)[0]
        _, _, genomes, rows, shares = measure(path, args.genomes, False, args.bin, args.one_trial)
        solver = {name: median for name, _, _, median, _ in rows if name.startswith("solver")}
        mean = {name: m for name, m, _, _, _ in rows}
        per_config.setdefault(config, []).append(
            (statistics.median(shares), solver["solver_iterations 40"], solver["solver_iterations 80"],
             mean["nominal"], mean["solver_iterations 80"]))
        print(f"{run}: {len(genomes)} genomes, friction/torque {per_config[config][-1][0]:.2f}, "
              f"solver 40 {per_config[config][-1][1]:.2f}, 80 {per_config[config][-1][2]:.2f}",
              file=sys.stderr)
    print(f"campaign {args.run_dir} ({campaign.get('seeds', '?')} seeds), the {args.genomes} best distinct "
          f"genomes of each run's last kept set")
    print("| configuration | runs | kept under friction or torque 2-8% | kept at solver 40 iterations "
          "| kept at solver 80 iterations | elites' mean fitness | the same at 80 iterations |")
    print("|---|---|---|---|---|---|---|")
    for config, values in per_config.items():
        cells = []
        for k in range(5):
            column = [v[k] for v in values]
            cells.append(f"{statistics.median(column):.2f} ({min(column):.2f}-{max(column):.2f})")
        print(f"| {config} | {len(values)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
