#!/usr/bin/env bash
# One Slurm job runs a whole experiment: the master on the job's first node,
# a worker on every allocated node (srun), all on CURVE with keys made in the
# run dir. RUN_DIR must be on storage every node shares. The job may be
# requeued (scontrol requeue, preemption, a node failure): it then resumes.
#
#   sbatch --nodes 4 deploy/slurm/molecube.sbatch EXPERIMENT RUN_DIR
#
# Submit from the checkout (or set MOLECUBE_ROOT to it). Environment:
# MOLECUBE_BIN (the executables, default the checkout's build/bin),
# MOLECUBE_PORT (default 5555).
#SBATCH --job-name=molecube
#SBATCH --ntasks-per-node=1
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=molecube-%j.log
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: sbatch [--nodes N] deploy/slurm/molecube.sbatch EXPERIMENT RUN_DIR" >&2
  exit 2
fi
experiment=$(realpath "$1")
run_dir=$(realpath -m "$2")
# sbatch runs a copy of this script, so it finds the checkout by
# MOLECUBE_ROOT, or by where it was submitted from.
root_dir=${MOLECUBE_ROOT:-$SLURM_SUBMIT_DIR}
if [[ ! -x "$root_dir/deploy/run-master.sh" ]]; then
  echo "molecube.sbatch: $root_dir is not a molecube-evo checkout; submit from the checkout or set MOLECUBE_ROOT" >&2
  exit 2
fi
bin="${MOLECUBE_BIN:-$root_dir/build/bin}"
port=${MOLECUBE_PORT:-5555}
master_host=$(scontrol show hostnames "$SLURM_JOB_NODELIST" | head -n 1)
mkdir -p "$run_dir/keys"

# One key pair for this job's workers; the master admits only it.
[[ -e "$run_dir/keys/slurm-worker.secret" ]] || "$bin/molecube-master" keygen "$run_dir/keys/slurm-worker"

echo "molecube.sbatch: job $SLURM_JOB_ID (restart ${SLURM_RESTART_COUNT:-0}), master on $master_host:$port, $SLURM_JOB_NUM_NODES node(s)"
MOLECUBE_BIN="$bin" "$root_dir/deploy/run-master.sh" "$experiment" "$run_dir" \
  --bind "tcp://0.0.0.0:$port" --workers 0 --allow-keys "$run_dir/keys/slurm-worker.public" &
master=$!
trap 'kill $master 2>/dev/null; wait $master' TERM INT

# The master writes its public key before it binds.
for _ in $(seq 100); do [[ -e "$run_dir/master.public" ]] && break; sleep 0.1; done
srun --ntasks-per-node=1 --kill-on-bad-exit=0 \
  "$bin/molecube-worker" --connect "tcp://$master_host:$port" \
  --curve-secret "$run_dir/keys/slurm-worker.secret" --master-key "$run_dir/master.public" \
  --master-timeout 120 &
workers=$!
status=0
wait $master || status=$?
# The master told its workers to stop; give them a moment, then end the step.
sleep 2
kill $workers 2>/dev/null || true
wait $workers 2>/dev/null || true
echo "molecube.sbatch: master exited $status; results in $run_dir"
exit $status
