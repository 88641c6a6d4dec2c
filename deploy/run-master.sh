#!/usr/bin/env bash
# Starts (or, when RUN_DIR already holds a run, resumes) molecube-master:
# what a scheduler that restarts jobs needs (Slurm requeue, a Kubernetes
# pod restart, a systemd restart).
#   deploy/run-master.sh CONFIG RUN_DIR [molecube-master flags...]
# MOLECUBE_BIN: where the executables are (default: beside this script when
# installed as molecube-run-master, else build/bin of this checkout).
set -euo pipefail
usage() { sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; }
if [[ "${1:-}" == -h || "${1:-}" == --help ]]; then
  usage
  exit 0
fi
if [[ $# -lt 2 ]]; then
  usage >&2
  exit 2
fi
script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [[ -x "$script_dir/molecube-master" ]]; then
  default_bin=$script_dir
else
  default_bin=$script_dir/../build/bin
fi
bin="${MOLECUBE_BIN:-$default_bin}"
config=$1 run_dir=$2
shift 2
if [[ -e "$run_dir/run.db" ]]; then
  echo "run-master: $run_dir holds a run: resuming it" >&2
  exec "$bin/molecube-master" --config "$config" --run-dir "$run_dir" --resume "$@"
fi
exec "$bin/molecube-master" --config "$config" --run-dir "$run_dir" "$@"
