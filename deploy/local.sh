#!/usr/bin/env bash
# The one command for a laptop: bootstrap (install what is missing, build),
# then evaluate the sample walker with molecube-sim and say how to go on.
# (The distributed service and its default experiment come with the master;
# until then this shows the simulator at work.)
set -euo pipefail
root_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root_dir/deploy/bootstrap.sh"
bin="${MOLECUBE_BUILD_DIR:-$root_dir/build}/bin"
echo
echo "Evaluating examples/walker.pbtxt (5 s rest, 15 s motion, Bullet, one core):"
"$bin/molecube-sim" "$root_dir/examples/walker.pbtxt"
echo
echo "Fitness is paper eq. 2 in module units: forward (+y) progress minus half the sideways drift."
echo "Try:  $bin/molecube-sim examples/limits.pbtxt --json"
echo "      $bin/molecube-sim --random 16 --count 5     # size this machine"
