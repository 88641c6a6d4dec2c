#!/usr/bin/env bash
# Workers as a job array, joining a master that runs elsewhere (a login
# node, a VM, another job). Each array task is one worker on its node's CPUs.
#
#   sbatch --array=0-49 --cpus-per-task=16 deploy/slurm/workers.sbatch \
#       tcp://MASTER-HOST:5555 KEY_PREFIX MASTER_PUBLIC_KEY
#
# KEY_PREFIX.secret is a worker key pair the master admits (molecube-master
# keygen KEY_PREFIX; give the master --allow-keys KEY_PREFIX.public).
#SBATCH --job-name=molecube-workers
#SBATCH --ntasks=1
#SBATCH --output=molecube-workers-%A_%a.log
set -euo pipefail
if [[ $# -ne 3 ]]; then
  echo "usage: sbatch --array=0-N deploy/slurm/workers.sbatch ENDPOINT KEY_PREFIX MASTER_PUBLIC_KEY" >&2
  exit 2
fi
root_dir=${MOLECUBE_ROOT:-$SLURM_SUBMIT_DIR}  # the checkout: submit from it, or set this
bin="${MOLECUBE_BIN:-$root_dir/build/bin}"
exec "$bin/molecube-worker" --connect "$1" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --curve-secret "$2.secret" --master-key "$3" --master-timeout 300
