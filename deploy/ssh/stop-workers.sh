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
  outcome=$(ssh ${SSH_OPTS:-} -n "$host" \
    "kill -TERM $pid 2>/dev/null || { echo gone; exit 0; }
     for i in \$(seq 30); do kill -0 $pid 2>/dev/null || { echo stopped; exit 0; }; sleep 1; done
     kill -KILL $pid; echo killed")
  case "$outcome" in
    gone) echo "the worker on $host (pid $pid) had already exited" ;;
    stopped) echo "stopped the worker on $host (pid $pid)" ;;
    *) echo "killed the worker on $host (pid $pid): it did not stop within 30 s" ;;
  esac
done < "$state"
rm -f "$state"
