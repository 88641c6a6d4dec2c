#!/usr/bin/env bash
# Starts one molecube-worker on every host of a host list, over SSH, each
# connected to the master; records each remote pid so stop-workers.sh can
# stop exactly those. A worker whose master is gone exits by itself after
# --master-timeout (300 s here), so no worker outlives its run for long.
#
#   deploy/ssh/start-workers.sh HOSTS ENDPOINT KEY_PREFIX MASTER_PUBLIC_KEY
#
# HOSTS: one host per line ("user@host" works; '#' comments). The paths of
# MOLECUBE_BIN (default: this checkout's build/bin), KEY_PREFIX.secret and
# MASTER_PUBLIC_KEY must exist on every host (shared storage, or copy them
# there first). SSH_OPTS: extra ssh options.
set -euo pipefail
if [[ $# -ne 4 ]]; then
  sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
hosts=$1 endpoint=$2 key_prefix=$3 master_key=$4
root_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin="${MOLECUBE_BIN:-$root_dir/build/bin}"
state_dir="${MOLECUBE_SSH_STATE:-$HOME/.molecube-ssh}"
mkdir -p "$state_dir"
started=0
while read -r host _; do
  [[ -z "$host" || "$host" == \#* ]] && continue
  # setsid: the worker leaves the SSH session's process group, so closing
  # the session does not kill it; its pid comes back on stdout.
  pid=$(ssh ${SSH_OPTS:-} -n "$host" \
    "setsid '$bin/molecube-worker' --connect '$endpoint' --curve-secret '$key_prefix.secret' \
       --master-key '$master_key' --master-timeout 300 > /tmp/molecube-worker.\$\$.log 2>&1 < /dev/null & echo \$!")
  echo "$host $pid" >> "$state_dir/workers"
  echo "started a worker on $host (pid $pid)"
  started=$((started + 1))
done < "$hosts"
echo "$started worker(s) started; stop them with deploy/ssh/stop-workers.sh"
