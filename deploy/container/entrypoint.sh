#!/bin/sh
# Container entrypoint (deploy/container/entrypoint.sh): runs one of the programs with the given arguments.
# A scenario given by bare name (paper_delta.yaml) is taken from the image's
# /opt/quadswarm/scenarios when no such file is in the working directory.
# SWARM_TRANSPORT defaults to lan in the image (UDP only, no /dev/shm needed).
#
# In a Docker swarm service (deploy/stack_for.sh) two more variables apply:
#   SWARM_AGENT_GROUPS + SWARM_TASK_SLOT   `agent` without --ids flies group number
#       SWARM_TASK_SLOT (the engine's {{.Task.Slot}}, 1-based) of SWARM_AGENT_GROUPS
#       (groups separated by spaces, e.g. "1,2 3,4"); a slot with no group exits 0
#       with one line, so the engine does not restart it
#   SWARM_SECURITY_ROOT   with SWARM_AGENT_GROUPS: --security ROOT/agent_<ids> (the
#       credentials the stack mounted there as secrets)
#   `recorder ARGS...`    ground_station record ARGS --run-dir /runs/attempt-N, N one more
#       than the attempts in /runs; /runs/attempts.log gets a line per attempt, naming
#       the node (SWARM_NODE, the stack's {{.Node.Hostname}}) and its exit code, and
#       says when the previous attempt ended without a summary.json (killed); a run
#       that ended (exit 0, 3 or 5) exits 0, so that the engine does not restart it
set -e
usage() {
  cat <<'TXT'
usage: docker run IMAGE PROGRAM [ARGS...]   (the image's entrypoint.sh)

  sim_world SCENARIO [options]        the simulator (sim_world --help)
  agent SCENARIO --ids N [options]    one agent process (agent --help)
  ground_station COMMAND [options]    recorder / mission injection (ground_station --help)
  recorder SCENARIO [record options]  ground_station record into /runs/attempt-N (swarm services)
  discovery-server [-i ID -l IP -p PORT]   a Fast DDS Discovery Server (default -i 0 -l 0.0.0.0 -p 11811)
  scenarios                           list the scenarios in the image
TXT
}
[ $# -ge 1 ] || { usage; exit 2; }
program="$1"; shift
case "$program" in
  sim_world|ground_station) ;;
  agent)
    if [ -n "${SWARM_AGENT_GROUPS:-}" ] && [ -n "${SWARM_TASK_SLOT:-}" ]; then
      # shellcheck disable=SC2086  # the groups are words
      n_groups=$(echo $SWARM_AGENT_GROUPS | wc -w)
      if [ "$SWARM_TASK_SLOT" -gt "$n_groups" ]; then
        echo "entrypoint: task slot $SWARM_TASK_SLOT has no vehicles: the scenario has $n_groups agent group(s), scale the service to $n_groups" >&2
        exit 0
      fi
      # shellcheck disable=SC2086
      ids=$(echo $SWARM_AGENT_GROUPS | tr ' ' '\n' | sed -n "${SWARM_TASK_SLOT}p")
      set -- "$@" --ids "$ids"
      [ -z "${SWARM_SECURITY_ROOT:-}" ] || set -- "$@" --security "$SWARM_SECURITY_ROOT/agent_$ids"
    fi;;
  recorder)
    mkdir -p /runs
    attempt=$(( $(find /runs -maxdepth 1 -name 'attempt-*' -type d | wc -l) + 1 ))
    previous="/runs/attempt-$((attempt - 1))"
    if [ -d "$previous" ] && [ ! -e "$previous/summary.json" ]; then
      echo "$(date -u +%FT%TZ) attempt-$((attempt - 1)) ended without summary.json (the recorder was killed or failed)" >> /runs/attempts.log
    fi
    echo "$(date -u +%FT%TZ) attempt-$attempt started on ${SWARM_NODE:-$(hostname)}" >> /runs/attempts.log
    set -- "$@" --run-dir "/runs/attempt-$attempt";;
  discovery-server|discovery_server)
    [ $# -gt 0 ] || set -- -i 0 -l 0.0.0.0 -p 11811
    exec /opt/quadswarm/bin/fast-discovery-server "$@";;
  scenarios) ls /opt/quadswarm/scenarios; exit 0;;
  -h|--help|help) usage; exit 0;;
  *) echo "entrypoint: unknown program '$program'" >&2; usage >&2; exit 2;;
esac
# A Discovery Server or peer given by name (a swarm service's DNS name) may not
# resolve yet when the other services start: wait for it up to
# SWARM_SERVER_WAIT_S (default 30) rather than exit and be restarted.
for server in $(echo "${SWARM_DISCOVERY_SERVER:-},${SWARM_PEERS:-}" | tr ',' ' '); do
  name="${server%:*}"
  case "$name" in *[!0-9.]*) ;; *) continue;; esac
  waited=0
  until getent hosts "$name" > /dev/null; do
    [ "$waited" -lt "${SWARM_SERVER_WAIT_S:-30}" ] || break
    sleep 1; waited=$((waited + 1))
  done
done
# Resolve bare scenario names.
n=$#
while [ "$n" -gt 0 ]; do
  a="$1"; shift; n=$((n - 1))
  case "$a" in
    *.yaml|*.yml) [ -e "$a" ] || [ ! -e "/opt/quadswarm/scenarios/$a" ] || a="/opt/quadswarm/scenarios/$a";;
  esac
  set -- "$@" "$a"
done
# The recorder: a run that ended (0 settled, 3 not settled by --duration, 5
# incomplete lockstep record) is over: exit 0, so that the engine does not start
# another attempt; summary.json and attempts.log keep the outcome. Anything else
# (a runtime error) keeps its code, and the engine restarts the recorder.
run_recorder() {
  /opt/quadswarm/bin/ground_station record "$@" &
  child=$!
  trap 'kill -TERM "$child" 2>/dev/null' TERM INT
  rc=0; wait "$child" || rc=$?
  if kill -0 "$child" 2>/dev/null; then rc=0; wait "$child" || rc=$?; fi   # woken by the trap
  echo "$(date -u +%FT%TZ) attempt-$attempt ended with exit code $rc" >> /runs/attempts.log
  case "$rc" in 0|3|5) exit 0;; *) exit "$rc";; esac
}
[ "$program" != recorder ] || run_recorder "$@"
exec "/opt/quadswarm/bin/$program" "$@"
