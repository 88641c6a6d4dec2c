#!/usr/bin/env bash
# The one command for a laptop: bootstrap (install what is missing, build),
# then run the demo experiment experiments/quick.pbtxt with a local worker
# on every core, with the live dashboard on loopback (its URL is printed;
# MOLECUBE_HTTP=ADDR:PORT picks the address, "off" turns it off), and say
# where the results are.
#   deploy/local.sh [EXPERIMENT] [extra molecube-master flags...]
set -euo pipefail
root_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
case "${1:-}" in
  -h|--help)
    sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
    exit 0 ;;
esac
"$root_dir/deploy/bootstrap.sh"
bin="${MOLECUBE_BUILD_DIR:-$root_dir/build}/bin"
experiment="${1:-$root_dir/experiments/quick.pbtxt}"
[[ $# -gt 0 ]] && shift
name=$(basename "$experiment" .pbtxt)
run_dir="$root_dir/runs/$name-$(date +%Y%m%d-%H%M%S)"

http="${MOLECUBE_HTTP:-127.0.0.1:0}"
http_flags=()
if [[ "$http" != off ]]; then
  http_flags=(--http "$http")
  # The URL, as soon as the master has written it.
  (for _ in $(seq 300); do
     if [[ -s "$run_dir/dashboard.url" ]]; then
       echo "Dashboard: $(head -n 1 "$run_dir/dashboard.url")  (open it in a browser while the run goes)"
       break
     fi
     sleep 0.1
   done) &
fi

echo
echo "Running $experiment with $(nproc) local worker(s); results in $run_dir"
"$bin/molecube-master" --config "$experiment" --run-dir "$run_dir" "${http_flags[@]}" "$@"
echo
"$bin/molecube-master" report --run-dir "$run_dir" | tail -n 15
echo
echo "Results:   $run_dir/summary.json, run.db (sqlite3; docs/run-store.md)"
echo "Figure:    $run_dir/fitness.png (best, mean and median fitness per generation)"
echo "Best:      $run_dir/best.pbtxt   (re-evaluate it: $bin/molecube-sim $run_dir/best.pbtxt)"
echo "Resume:    $bin/molecube-master --run-dir $run_dir --resume --generations 60"
echo "Dashboard: $bin/molecube-master serve --run-dir $run_dir   (the finished run, in a browser)"
