#!/usr/bin/env bash
# Stops the workers deploy/ssh/start-workers.sh started: SIGTERM (running
# tasks finish, queued ones go back to the master), then SIGKILL after 30 s
# for any that is still there.
#   deploy/ssh/stop-workers.sh
set -euo pipefail
state="${MOLECUBE_SSH_STATE:-$HOME/.molecube-ssh}/workers"
if [[ ! -s "$state" ]]; then
  echo "stop-workers: no workers recorded in $state"
  exit 0
fi
while read -r host pid; do
  ssh ${SSH_OPTS:-} -n "$host" \
    "kill -TERM $pid 2>/dev/null || exit 0; for i in \$(seq 30); do kill -0 $pid 2>/dev/null || exit 0; sleep 1; done; kill -KILL $pid" \
    && echo "stopped the worker on $host (pid $pid)"
done < "$state"
rm -f "$state"
