#!/usr/bin/env bash
# One host's share of a swarm spread over several machines or containers, as
# a deployment file says (deploy/deployment_plan.py describes the format).
# Run the same command on every host, in any order:
#   deploy/run_swarm.sh SCENARIO --deployment FILE --host NAME
# (run_swarm.sh hands --deployment runs to this script, deploy/run_host.sh). It starts this host's
# processes, waits for the other hosts' (discovery) with progress lines and
# ends with a message naming what is missing if they do not come within
# --wait-timeout; then it waits for its processes to end (sim_world and the
# agents at --duration, the recorder when settled or at --duration).
#
# usage: deploy/run_swarm.sh SCENARIO.yaml --deployment FILE (--host NAME | --print-plan) [options]
#
#   --deployment FILE     which host runs which processes (deploy/deployments/*.yaml)
#   --host NAME           start this host's share
#   --print-plan          print who runs where and exit
#   --clock lockstep|realtime   (default lockstep)   --duration S (default: the scenario's)
#   --domain N            override the file's DDS domain id
#   --wait-timeout S      wall seconds to wait for the other hosts (default 120)
#   --out DIR / --run-dir DIR   where this host's logs and the recording go (default runs/)
#   --build-dir DIR       where the executables are (default: build, or $SWARM_BUILD_DIR)
#   --quiet               no live lines from the recorder
#   --security DIR        DDS Security: each of this host's processes gets DIR/<name> (sim_world,
#                         ground_station, agent_<id>), copied here from the machine that ran
#                         deploy/make_pki.sh (docs/security.md); agent groups of one vehicle only
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # ROOT, BUILD, die, need_value, require_exes, stop_pids
swarm_script run_swarm  # run_swarm.sh hands --deployment runs here: its users see its name

[ $# -ge 1 ] || usage_error
help_if_asked "$@"
SCENARIO="$1"; shift
check_scenario_file "$SCENARIO"
DEPLOYMENT=""; HOST=""; PRINT=""; CLOCK=lockstep; DURATION=""; DOMAIN=""; WAIT=120; OUT=runs; RUN_DIR=""; QUIET=""; SECURITY=""
while [ $# -gt 0 ]; do
  case "$1" in
    --deployment) need_value "$@"; DEPLOYMENT="$2"; shift 2;;
    --host) need_value "$@"; HOST="$2"; shift 2;;
    --print-plan) PRINT=1; shift;;
    --wait-timeout) need_value "$@"; WAIT="$2"; shift 2;;
    --security) need_value "$@"; SECURITY="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) launcher_option "$@"  # --clock --duration --domain --out --run-dir --build-dir --quiet (lib.sh)
       [ "$OPT_SHIFT" -gt 0 ] || die "unknown option '$1' for a --deployment run (see --help)"
       shift "$OPT_SHIFT";;
  esac
done
[ -n "$DEPLOYMENT" ] || die "--deployment FILE is required"
[ -f "$DEPLOYMENT" ] || die "deployment file '$DEPLOYMENT' not found"
PLANNER=(python3 "$ROOT/deploy/deployment_plan.py" "$DEPLOYMENT" "$SCENARIO")
if [ -n "$PRINT" ]; then "${PLANNER[@]}" --print-plan; exit $?; fi
[ -n "$HOST" ] || die "--host NAME (or --print-plan) is required with --deployment"
check_launcher_options
[[ "$WAIT" =~ ^[0-9]+$ ]] && [ "$WAIT" -ge 1 ] || die "--wait-timeout must be a whole number of seconds >= 1"
PLAN="$("${PLANNER[@]}" --host "$HOST")" || exit 2

# The plan: shell-quoted lines "KEY ARGS...".
TRANSPORT=(); ROLES=(); AGENT_GROUPS=(); declare -A VEHICLE_HOST=()
while IFS= read -r line; do
  eval "set -- $line"
  key="$1"; shift
  case "$key" in
    domain) [ -n "$DOMAIN" ] || DOMAIN="$1";;
    transport) TRANSPORT=("$@");;
    agent_processes) AGENT_PROCS="$1";;
    sim_world_host) SIM_HOST="$1 ($2)";;
    ground_station_host) GS_HOST="$1 ($2)";;
    vehicle_host) VEHICLE_HOST[$1]="$2 ($3)";;
    discovery_server) ROLES+=(discovery_server); DS_ADDRESS="$1";;
    sim_world|ground_station) ROLES+=("$key");;
    agent) AGENT_GROUPS+=("$1");;
  esac
done <<< "$PLAN"
has_role() { local r; for r in "${ROLES[@]}"; do [ "$r" = "$1" ] && return 0; done; return 1; }
require_exes sim_world/sim_world agents/agent ground_station/ground_station
# The simulator parses and validates the scenario (a bad one ends here with its message).
read_scenario_duration "$SCENARIO"
NAME="$(basename "$SCENARIO" .yaml)"
[ -n "$RUN_DIR" ] || RUN_DIR="$OUT/$NAME-$HOST-$(date +%Y%m%d-%H%M%S)-$$"
mkdir -p "$RUN_DIR" || die "cannot create $RUN_DIR"
COMMON=(--domain "$DOMAIN" "${TRANSPORT[@]}")
# DDS Security: this host's folders must be here (make_pki.sh runs once, elsewhere).
sec() { [ -n "$SECURITY" ] && { echo --security; echo "$SECURITY/$1"; }; return 0; }
if [ -n "$SECURITY" ]; then
  names=()
  has_role sim_world && names+=(sim_world)
  has_role ground_station && names+=(ground_station)
  for g in "${AGENT_GROUPS[@]}"; do
    [[ "$g" == *,* ]] && die "--security: agent group $g hosts several vehicles; one vehicle per agent process (agents_per_process 1)"
    names+=("agent_$g")
  done
  for n in "${names[@]}"; do
    [ -f "$SECURITY/$n/permissions.p7s" ] || die "--security: $SECURITY/$n missing (copy it from the machine that ran deploy/make_pki.sh)"
  done
elif [[ " ${TRANSPORT[*]} " == *" lan "* ]]; then
  warn "--transport lan without --security: anyone on the network can read the swarm and command it (docs/security.md)"
fi

PIDS=(); NAMES=(); LOGS=()
stopped=0
stop_all() {
  [ $stopped -eq 1 ] && return; stopped=1
  stop_pids 5 "${PIDS[@]}"
}
trap 'echo "run_swarm: interrupted, stopping this host'"'"'s processes" >&2; stop_all; exit 130' INT TERM
start() {  # NAME LOG CMD...
  local name="$1" log="$2"; shift 2
  "$@" > "$log" 2>&1 &
  PIDS+=($!); NAMES+=("$name"); LOGS+=("$log")
}

echo "run_swarm: host '$HOST' of $DEPLOYMENT: ${ROLES[*]:-} ${AGENT_GROUPS[*]:+agents ${AGENT_GROUPS[*]}}; domain $DOMAIN, ${TRANSPORT[*]}; logs in $RUN_DIR"
if has_role discovery_server; then
  DS_BIN=$(command -v fast-discovery-server) || die "fast-discovery-server not found (apt-get install fastdds-tools)"
  ds_ip="${DS_ADDRESS%:*}"; [[ "$ds_ip" =~ ^[0-9.]+$ ]] || ds_ip=0.0.0.0
  start discovery_server "$RUN_DIR/discovery_server.log" "$DS_BIN" -i 0 -l "$ds_ip" -p "${DS_ADDRESS##*:}"
fi
if has_role sim_world; then
  mapfile -t SEC < <(sec sim_world)
  start sim_world "$RUN_DIR/sim_world.log" "$BUILD/sim_world/sim_world" "$SCENARIO" --clock "$CLOCK" "${COMMON[@]}" "${SEC[@]}" \
    --min-state-readers $((AGENT_PROCS + 1)) --start-timeout $((WAIT + 5)) --duration "$DURATION" --stats "$RUN_DIR/sim_stats.json"
  SIM_LOG="$RUN_DIR/sim_world.log"
fi
for g in "${AGENT_GROUPS[@]}"; do
  mapfile -t SEC < <(sec "agent_$g")
  start "agent $g" "$RUN_DIR/agent_${g//,/_}.log" "$BUILD/agents/agent" "$SCENARIO" --ids "$g" "${COMMON[@]}" "${SEC[@]}" --duration "$DURATION"
done
GS_PID=""
if has_role ground_station; then
  mapfile -t SEC < <(sec ground_station)
  "$BUILD/ground_station/ground_station" "${COMMON[@]}" "${SEC[@]}" record "$SCENARIO" --run-dir "$RUN_DIR/run" --duration "$DURATION" \
    --until-settled $QUIET --idle-timeout 30 > "$RUN_DIR/ground_station.out" 2> "$RUN_DIR/ground_station.log" &
  GS_PID=$!; PIDS+=($GS_PID); NAMES+=(ground_station); LOGS+=("$RUN_DIR/ground_station.log")
fi

# Waiting for the other hosts: this host is ready when its simulator matched
# every agent and the recorder, its agents received a state, its recorder recorded one.
missing_now() {
  local what=()
  if [ -n "${SIM_LOG:-}" ] && ! grep -q "agents matched" "$SIM_LOG"; then
    local ids; ids=$(grep -o 'agents of vehicles \[[0-9,]*\] missing, [0-9]* state readers (need [0-9]*' "$SIM_LOG" | tail -1)
    if [ -n "$ids" ]; then
      local v list="${ids#*[}"; list="${list%%]*}"; declare -A hosts=()
      for v in ${list//,/ }; do hosts[${VEHICLE_HOST[$v]:-?}]+="$v,"; done
      for h in "${!hosts[@]}"; do what+=("agents ${hosts[$h]%,} on host $h"); done
      local have="${ids##*missing, }"; have="${have%% *}"; local need="${ids##*need }"
      [ "$have" -ge "$need" ] || what+=("swarm/state readers: $have of $need (agent processes and the recorder on host $GS_HOST)")
    else
      what+=("sim_world here to match its agents")
    fi
  fi
  local i
  for i in "${!NAMES[@]}"; do
    case "${NAMES[$i]}" in
      agent*) grep -q "first view from the simulator" "${LOGS[$i]}" || what+=("views for ${NAMES[$i]} from sim_world on host $SIM_HOST");;
      ground_station) [ "$({ wc -l < "$RUN_DIR/run/states.csv"; } 2>/dev/null || echo 0)" -gt 1 ] || what+=("states for the recorder from sim_world on host $SIM_HOST");;
    esac
  done
  printf '%s\n' "${what[@]}"
}
t0=$(date +%s); next=5
while :; do
  missing="$(missing_now)"
  [ -z "$missing" ] && { echo "run_swarm: host '$HOST': every process has found its peers after $(( $(date +%s) - t0 )) s; flying"; break; }
  for i in "${!PIDS[@]}"; do
    if ! kill -0 "${PIDS[$i]}" 2>/dev/null; then
      echo "run_swarm: ${NAMES[$i]} ended before the swarm was complete; its log (${LOGS[$i]}):" >&2
      tail -n 5 "${LOGS[$i]}" >&2; stop_all; exit 1
    fi
  done
  waited=$(( $(date +%s) - t0 ))
  if [ "$waited" -ge "$WAIT" ]; then
    echo "run_swarm: timeout after $WAIT s on host '$HOST'; still missing:" >&2
    while IFS= read -r m; do [ -n "$m" ] && echo "  - $m"; done <<< "$missing" >&2
    echo "  Is 'run_swarm.sh ... --host NAME' running on those hosts with the same deployment file and domain $DOMAIN?" >&2
    echo "  Can the hosts reach each other (ping; UDP ports of domain $DOMAIN open, docs/deployment.md)?" >&2
    stop_all; exit 1
  fi
  if [ "$waited" -ge "$next" ]; then
    echo "run_swarm: waiting ($waited s of $WAIT) for: $(echo "$missing" | paste -sd';' | sed 's/;/; /g')"
    next=$((next + 5))
  fi
  sleep 0.5
done

# Flying: the recorder's live lines on its host; then wait for the processes.
if [ -n "$GS_PID" ]; then
  [ -n "$QUIET" ] || tail -n +1 -f --pid="$GS_PID" "$RUN_DIR/ground_station.out" &
  wait "$GS_PID"; GS_RC=$?
fi
FAILED=0
for i in "${!PIDS[@]}"; do
  [ "${NAMES[$i]}" = discovery_server ] && continue
  wait "${PIDS[$i]}"; rc=$?
  if [ $rc -ne 0 ] && [ $rc -ne 143 ] && [ $rc -ne 130 ] && [ "${PIDS[$i]}" != "$GS_PID" ]; then
    echo "run_swarm: ${NAMES[$i]} failed with exit code $rc (log ${LOGS[$i]})" >&2; FAILED=1
  fi
done
stop_all
echo "run_swarm: host '$HOST' done; logs in $RUN_DIR"
[ $FAILED -eq 0 ] || exit 1
exit "${GS_RC:-0}"
