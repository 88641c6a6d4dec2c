#!/usr/bin/env bash
# Runs the default test suite: bootstrap (install what is missing, build),
# then every ctest test with the default labels. Exit code = the tests'.
# Slow and benchmark targets are left out; run them with
#   ctest --test-dir build -L slow     (none yet)
#   build/tests/bench/sim_bench         (the simulation benchmark, ms)
#   tests/bench/instructions.sh         (instructions per evaluation, cachegrind)
#   tests/bench/perturbation.py RUN_DIR (a run's best genomes under changed physics)
#   tests/bench/convergence.py RUN_DIR  (a run's best genomes at a smaller step, more iterations)
#   tests/bench/status_query.py         (the dashboard's status on a 10,000-generation run.db)
#   tests/bench/python_overhead.py      (the Python package's cost beside molecube-sim)
set -euo pipefail
root_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root_dir/deploy/bootstrap.sh"
jobs=$(nproc 2>/dev/null || echo 2)
# unit and integration tests; "slow" and benchmarks are left out.
ctest --test-dir "${MOLECUBE_BUILD_DIR:-$root_dir/build}" -L '^(unit|integration)$' \
  --output-on-failure -j "$jobs"
