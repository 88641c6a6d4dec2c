#!/usr/bin/env bash
# Instructions per evaluation of the simulator, counted by cachegrind (the
# same count for the same binary and inputs, whatever else the machine is
# doing): 3 random creatures of each size from a fixed seed, as the table in
# docs/simulation.md ("Speed"). Prints one markdown table. --sim-config
# measures another simulation config (a variant of the solver, say).
#
#   tests/bench/instructions.sh [--sim build/bin/molecube-sim] [--sizes "8 16 30"] [--sim-config FILE]
set -euo pipefail
root_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
sim="$root_dir/build/bin/molecube-sim"
sizes="8 16 30"
config=()
while [ $# -gt 0 ]; do
  case "$1" in
    --sim) sim="${2:?--sim needs a path}"; shift ;;
    --sizes) sizes="${2:?--sizes needs a list}"; shift ;;
    --sim-config) config=(--sim-config "${2:?--sim-config needs a file}"); shift ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "instructions.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done
command -v valgrind >/dev/null || { echo "instructions.sh: valgrind is not installed" >&2; exit 2; }
[ -x "$sim" ] || { echo "instructions.sh: $sim is not an executable (build first)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| modules | instructions per evaluation |"
echo "|---|---|"
for n in $sizes; do
  valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file="$out/cg.$n" \
    "$sim" --random "$n" --count 3 --seed 2026 "${config[@]}" > "$out/log.$n" 2>&1 ||
    { echo "instructions.sh: molecube-sim --random $n failed:" >&2; tail -5 "$out/log.$n" >&2; exit 1; }
  total=$(awk '/^summary:/ {print $2}' "$out/cg.$n")
  echo "| $n | $((total / 3 / 1000000)) M |"
done
