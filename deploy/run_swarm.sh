#!/usr/bin/env bash
# Launches a whole swarm for a scenario on this machine: sim_world, one agent
# process per vehicle (or several per process with --agents-per-process) and a
# recording ground_station; each process logs into the run directory. Stops
# everything at the end or on Ctrl-C; exits non-zero if any process failed or,
# with --until-settled, if the formation did not settle.
#
# usage: deploy/run_swarm.sh SCENARIO.yaml [options]
#
#   --clock lockstep|realtime   simulator clock (default lockstep: deterministic, fast)
#   --duration S                simulated seconds (default: the scenario's run.duration_s)
#   --until-settled             end as soon as the formation settled after the scenario's last timeline
#                               event (exit 3 if not by --duration)
#   --domain N                  DDS domain id 0..232 (default: $SWARM_DOMAIN or 0)
#   --transport local|udp|lan   DDS transport (default local: UDP on 127.0.0.1 only;
#                               lan: UDP only on all interfaces, multicast discovery)
#   --agents-per-process N|auto host N agents per agent process (default 1: one process per vehicle);
#                               auto: in lockstep the fastest layout measured (all agents in as few
#                               processes as 25 per process allows, docs/performance.md), said on the
#                               first line; one per vehicle in realtime, with --security or wire faults per vehicle
#   --agent-exe PATH            the agent executable (default BUILD/agents/agent), e.g. one built against the
#                               installed package with its own law (examples/my_law, docs/extending.md)
#   --status-every N            agents publish their status (status.csv) every N-th cycle, 0 = never
#                               (default 10 in lockstep: a status per cycle costs a sample and a
#                               recorder wake-up on every tick; 1 in realtime)
#   --state-faults SPEC         faults on the neighbours' states each agent receives, per link j -> i
#                               (own state is onboard, never faulted), e.g. delay=50,jitter=10,drop=0.2,seed=1
#                               (also burst=LEN_MS@FRACTION; vehicles=2,3 receivers, from=4 senders: docs/robustness.md)
#   --command-faults SPEC       faults on the commands the agents send
#   --fault-layer sim|wire      sim (lockstep default): the simulator applies the specs in simulated
#                               time, deterministic from their seeds; wire (realtime default, the only
#                               choice there): each agent applies the state spec to the neighbours of the
#                               views as they arrive, the DDS fault transport delays and drops its commands
#   --out DIR                   base directory of run directories (default runs)
#   --run-dir DIR               exact run directory
#   --build-dir DIR             where the executables are (default: build, or $SWARM_BUILD_DIR)
#   --security DIR              DDS Security (docs/security.md): each process gets its folder DIR/<name>;
#                               an empty or missing DIR (or one missing a participant of the scenario)
#                               is first filled by deploy/make_pki.sh SCENARIO DIR (keys kept)
#   --security-level encrypt|sign  what make_pki.sh makes a new DIR with (default encrypt)
#   --rt-priority N             SCHED_FIFO at priority N (1..99) for sim_world and the agents; the recorder
#                               stays normal (needs root, CAP_SYS_NICE or an rtprio limit; docs/performance.md)
#   --lock-memory               sim_world and the agents lock their memory (mlockall)
#   --dashboard PORT            also serve the live dashboard (ground_station serve, docs/dashboard.md)
#                               on http://127.0.0.1:PORT/ for the run (0: any free port)
#   --dashboard-bind ADDR       the dashboard's address (default 127.0.0.1; 0.0.0.0: every interface, warned)
#   --ros2-names                ROS 2 topic and type names on every process (rt/swarm/state,
#                               swarm_msgs::msg::dds_::SwarmState_; or SWARM_ROS2_NAMES=1): ROS 2 tools
#                               see the swarm (docs/interop.md); not with --security
#   --quiet                     no live lines
#   -h, --help                  this text
#
# Across machines or containers (one host's share, from a deployment file):
#   deploy/run_swarm.sh SCENARIO.yaml --deployment FILE --host NAME [--wait-timeout S]
#   deploy/run_swarm.sh SCENARIO.yaml --deployment FILE --print-plan
#   (deploy/run_host.sh --help; docs/deployment.md)
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
swarm_script run_swarm

[ $# -ge 1 ] || usage_error
help_if_asked "$@"
SCENARIO="$1"; shift
check_scenario_file "$SCENARIO"

# Across hosts: a deployment file says which host runs what (deploy/run_host.sh).
for arg in "$@"; do
  [ "$arg" = --deployment ] && exec "$ROOT/deploy/run_host.sh" "$SCENARIO" "$@"
done
CLOCK=lockstep; DURATION=""; UNTIL=""; DOMAIN="${SWARM_DOMAIN:-0}"; TRANSPORT="${SWARM_TRANSPORT:-local}"
PER_PROC=1; STATUS_EVERY=""; STATE_FAULTS=""; COMMAND_FAULTS=""; FAULT_LAYER=""; OUT="runs"; RUN_DIR=""; QUIET=""
AGENT_EXE=""; SECURITY=""; SECURITY_LEVEL=encrypt; DASHBOARD=""; DASHBOARD_BIND=127.0.0.1; RT_PRIORITY=""; LOCK_MEMORY=(); ROS2_NAMES=()
while [ $# -gt 0 ]; do
  case "$1" in
    --until-settled) UNTIL="--until-settled"; shift;;
    --transport) need_value "$@"; TRANSPORT="$2"; shift 2;;
    --agents-per-process) need_value "$@"; PER_PROC="$2"; shift 2;;
    --status-every) need_value "$@"; STATUS_EVERY="$2"; shift 2;;
    --agent-exe) need_value "$@"; AGENT_EXE="$2"; shift 2;;
    --state-faults) need_value "$@"; STATE_FAULTS="$2"; shift 2;;
    --command-faults) need_value "$@"; COMMAND_FAULTS="$2"; shift 2;;
    --fault-layer) need_value "$@"; FAULT_LAYER="$2"; shift 2;;
    --security) need_value "$@"; SECURITY="$2"; shift 2;;
    --security-level) need_value "$@"; SECURITY_LEVEL="$2"; shift 2;;
    --dashboard) need_value "$@"; DASHBOARD="$2"; shift 2;;
    --rt-priority) need_value "$@"; RT_PRIORITY="$2"; shift 2;;
    --lock-memory) LOCK_MEMORY=(--lock-memory); shift;;
    --dashboard-bind) need_value "$@"; DASHBOARD_BIND="$2"; shift 2;;
    --ros2-names) ROS2_NAMES=(--ros2-names); shift;;
    -h|--help) show_usage; exit 0;;
    *) launcher_option "$@"  # --clock --duration --domain --out --run-dir --build-dir --quiet (lib.sh)
       [ "$OPT_SHIFT" -gt 0 ] || die "unknown option '$1' (see --help)"
       shift "$OPT_SHIFT";;
  esac
done
check_launcher_options
[ -n "$FAULT_LAYER" ] || { [ "$CLOCK" = lockstep ] && FAULT_LAYER=sim || FAULT_LAYER=wire; }
case "$FAULT_LAYER" in sim|wire) ;; *) die "--fault-layer must be sim or wire";; esac
[ "$FAULT_LAYER" = sim ] && [ "$CLOCK" = realtime ] && die "--fault-layer sim needs --clock lockstep (realtime faults are on the wire)"
[ -n "$DOMAIN" ] || die "--domain must be 0..232"
[[ "$PER_PROC" == auto || "$PER_PROC" =~ ^[1-9][0-9]*$ ]] || die "--agents-per-process must be a whole number >= 1 or auto"
[ -n "$STATUS_EVERY" ] || { [ "$CLOCK" = lockstep ] && STATUS_EVERY=10 || STATUS_EVERY=1; }
[[ "$STATUS_EVERY" =~ ^[0-9]+$ ]] || die "--status-every must be a whole number >= 0"
[ -z "$DASHBOARD" ] || [[ "$DASHBOARD" =~ ^[0-9]+$ && "$DASHBOARD" -le 65535 ]] || die "--dashboard must be a TCP port 0..65535"
[ -z "$RT_PRIORITY" ] || [[ "$RT_PRIORITY" =~ ^[1-9][0-9]?$ ]] || die "--rt-priority must be 1..99"
# One priority for all: sim_world one above the agents was measured no better
# (docs/performance.md, realtime under a CPU hog).
RT=("${LOCK_MEMORY[@]}")
[ -n "$RT_PRIORITY" ] && RT+=(--rt-priority "$RT_PRIORITY")
require_exes sim_world/sim_world ground_station/ground_station
[ -n "$AGENT_EXE" ] || { require_exes agents/agent; AGENT_EXE="$BUILD/agents/agent"; }
[ -x "$AGENT_EXE" ] || die "--agent-exe '$AGENT_EXE' is not an executable"

# Vehicle ids and duration from the simulator, which parses and validates the
# scenario (a bad one ends here with its message).
read_scenario_ids "$SCENARIO"
read_scenario_duration "$SCENARIO"
DUR_ARGS=(--duration "$DURATION")
# --agents-per-process auto: a lockstep batch is fastest with few agent
# processes (each process is hand-offs per tick on a few cores; 25 per process
# held grid_100, docs/performance.md). Realtime keeps one process per vehicle,
# the independent agents a deployment has; so do the cases that need it.
AUTO_NOTE=""
if [ "$PER_PROC" = auto ]; then
  if [ "$CLOCK" = lockstep ] && [ -z "$SECURITY" ] && ! { [ "$FAULT_LAYER" = wire ] && [[ "$COMMAND_FAULTS" == *vehicles=* ]]; }; then
    AUTO_PROCS=$(( (${#IDS[@]} + 24) / 25 )); PER_PROC=$(( (${#IDS[@]} + AUTO_PROCS - 1) / AUTO_PROCS ))
    AUTO_NOTE="auto layout for a lockstep batch: $PER_PROC agents per process; --agents-per-process 1 for one per vehicle"
  else
    PER_PROC=1
    AUTO_NOTE="auto layout: one agent per process ($([ "$CLOCK" = realtime ] && echo "realtime" || echo "needed by --security or per-vehicle wire faults"))"
  fi
fi
NAME="$(basename "$SCENARIO" .yaml)"
[ -n "$RUN_DIR" ] || RUN_DIR="$OUT/$NAME-$(date +%Y%m%d-%H%M%S)-$$"
mkdir -p "$RUN_DIR" || die "cannot create $RUN_DIR"
cp "$SCENARIO" "$RUN_DIR/scenario.yaml"

COMMON=(--domain "$DOMAIN" --transport "$TRANSPORT" "${ROS2_NAMES[@]}")
[ -n "$SECURITY" ] && [ ${#ROS2_NAMES[@]} -gt 0 ] && die "--ros2-names with --security: not supported (the permission documents name the swarm/... topics; docs/interop.md)"

# DDS Security: one credentials folder per process (an agent process hosts one
# vehicle: its credentials may command that vehicle only).
SEC_SIM=(); SEC_GS=()
sec_agent() { :; }
if [ -n "$SECURITY" ]; then
  case "$SECURITY_LEVEL" in encrypt|sign) ;; *) die "--security-level must be encrypt or sign";; esac
  [ "$PER_PROC" -eq 1 ] || die "--security needs --agents-per-process 1 (each agent process has its own vehicle's credentials)"
  missing=0
  for name in sim_world ground_station "${IDS[@]/#/agent_}"; do [ -f "$SECURITY/$name/permissions.p7s" ] || missing=1; done
  if [ $missing -eq 1 ]; then
    "$ROOT/deploy/make_pki.sh" "$SCENARIO" "$SECURITY" --level "$SECURITY_LEVEL" > "$RUN_DIR/make_pki.log" 2>&1 ||
      { cat "$RUN_DIR/make_pki.log" >&2; die "could not make the credentials in $SECURITY"; }
    echo "run_swarm: made the credentials in $SECURITY ($SECURITY_LEVEL; deploy/make_pki.sh)"
  fi
  SEC_SIM=(--security "$SECURITY/sim_world"); SEC_GS=(--security "$SECURITY/ground_station")
  sec_agent() { echo "--security"; echo "$SECURITY/agent_$1"; }
elif [ "$TRANSPORT" = lan ]; then
  warn "--transport lan without --security: anyone on the network can read the swarm and command it (docs/security.md)"
fi

# Agent groups: PER_PROC ids per process.
GROUPS_=()
for ((i = 0; i < ${#IDS[@]}; i += PER_PROC)); do
  GROUPS_+=("$(IFS=,; echo "${IDS[*]:i:PER_PROC}")")
done
NPROCS=${#GROUPS_[@]}

PIDS=(); NAMES=(); LOGS=()
stopped=0
stop_all() {
  [ $stopped -eq 1 ] && return; stopped=1
  stop_pids 5 "${PIDS[@]}" ${GS_PID:+"$GS_PID"} ${TAIL_PID:+"$TAIL_PID"}
}
on_signal() {
  echo "run_swarm: interrupted, stopping all processes" >&2
  # The recorder first, with SIGINT, so that it writes its summary.
  [ -n "${GS_PID:-}" ] && kill -INT "$GS_PID" 2>/dev/null && wait "$GS_PID" 2>/dev/null
  stop_all; exit 130
}
trap on_signal INT TERM

# Faults. sim: sim_world applies both specs in simulated time (the state spec
# per link j -> i on the neighbours in each view). wire (realtime): each agent
# applies the state spec per link to the neighbours of the views it receives
# (agent --network-faults; own state is onboard and never faulted), and an
# agent's DDS fault transport delays and drops its commands; vehicles= of the
# command spec selects the agent processes that get it.
SIM_FAULTS=(); AGENT_FAULTS=(); AGENT_NETWORK_FAULTS=(); WIRE_FAULT_IDS=""
if [ "$FAULT_LAYER" = sim ]; then
  [ -n "$STATE_FAULTS" ] && SIM_FAULTS+=(--state-faults "$STATE_FAULTS")
  [ -n "$COMMAND_FAULTS" ] && SIM_FAULTS+=(--command-faults "$COMMAND_FAULTS")
else
  if [[ "$COMMAND_FAULTS" == *vehicles=* ]]; then
    # "delay=50,vehicles=2,3,drop=0.1" -> ids "2,3", spec "delay=50,drop=0.1"
    rest="${COMMAND_FAULTS#*vehicles=}"; kept="${COMMAND_FAULTS%%vehicles=*}"
    ids_part=""; tail_part=""
    IFS=, read -r -a items <<< "$rest"
    for item in "${items[@]}"; do
      if [ -z "$tail_part" ] && [[ "$item" != *=* ]]; then ids_part+="${ids_part:+,}$item"; else tail_part+="${tail_part:+,}$item"; fi
    done
    COMMAND_FAULTS="${kept%,}"; [ -n "$tail_part" ] && COMMAND_FAULTS+="${COMMAND_FAULTS:+,}$tail_part"
    [[ "$ids_part" == *-* ]] && die "--command-faults vehicles= on the wire takes a list of ids (2,3), not ranges"
    WIRE_FAULT_IDS=",$ids_part,"
    [ "$PER_PROC" -eq 1 ] || die "--command-faults vehicles= on the wire needs --agents-per-process 1"
  fi
  [ -n "$STATE_FAULTS" ] && AGENT_NETWORK_FAULTS=(--network-faults "$STATE_FAULTS")
  [ -n "$COMMAND_FAULTS" ] && AGENT_FAULTS=(--faults "$COMMAND_FAULTS")
fi
SIM_TRANSPORT=("${COMMON[@]}" "${SEC_SIM[@]}")
# Every process's command line, shell-quoted, one a line, in commands.txt
# (docs/run_directory.md); run as `launched CMD... > LOG &`, it becomes CMD.
: > "$RUN_DIR/commands.txt"
launched() { local line; line="$(printf '%q ' "$@")"; printf '%s\n' "${line% }" >> "$RUN_DIR/commands.txt"; exec "$@"; }

echo "run_swarm: '$NAME', ${#IDS[@]} vehicles in $NPROCS agent process(es)${AUTO_NOTE:+ ($AUTO_NOTE)}, $CLOCK clock, domain $DOMAIN, $TRANSPORT${SECURITY:+, secured by $SECURITY}, status every $STATUS_EVERY cycle(s); logs in $RUN_DIR"
launched "$BUILD/sim_world/sim_world" "$SCENARIO" --clock "$CLOCK" "${SIM_TRANSPORT[@]}" "${SIM_FAULTS[@]}" "${RT[@]}" \
  --min-state-readers $((NPROCS + 1)) "${DUR_ARGS[@]}" --stats "$RUN_DIR/sim_stats.json" > "$RUN_DIR/sim_world.log" 2>&1 &
PIDS+=($!); NAMES+=(sim_world); LOGS+=("$RUN_DIR/sim_world.log")
for g in "${GROUPS_[@]}"; do
  GROUP_FAULTS=("${AGENT_FAULTS[@]}")
  [ -n "$WIRE_FAULT_IDS" ] && [[ "$WIRE_FAULT_IDS" != *",$g,"* ]] && GROUP_FAULTS=()
  mapfile -t SEC_AGENT < <(sec_agent "$g")
  launched "$AGENT_EXE" "$SCENARIO" --ids "$g" "${COMMON[@]}" "${SEC_AGENT[@]}" --status-every "$STATUS_EVERY" "${GROUP_FAULTS[@]}" "${AGENT_NETWORK_FAULTS[@]}" "${RT[@]}" > "$RUN_DIR/agent_${g//,/_}.log" 2>&1 &
  PIDS+=($!); NAMES+=("agent $g"); LOGS+=("$RUN_DIR/agent_${g//,/_}.log")
done
launched "$BUILD/ground_station/ground_station" "${COMMON[@]}" "${SEC_GS[@]}" record "$SCENARIO" --run-dir "$RUN_DIR" "${DUR_ARGS[@]}" $UNTIL $QUIET \
  --idle-timeout 30 > "$RUN_DIR/ground_station.out" 2> "$RUN_DIR/ground_station.log" &
GS_PID=$!
if [ -n "$DASHBOARD" ]; then
  # The ground station's credentials under --security: the page may steer.
  launched "$BUILD/ground_station/ground_station" "${COMMON[@]}" "${SEC_GS[@]}" serve "$SCENARIO" --port "$DASHBOARD" \
    --bind "$DASHBOARD_BIND" > "$RUN_DIR/dashboard.log" 2>&1 &
  PIDS+=($!); NAMES+=(dashboard); LOGS+=("$RUN_DIR/dashboard.log")
  for _ in $(seq 100); do grep -q "dashboard: http://" "$RUN_DIR/dashboard.log" 2>/dev/null && break; sleep 0.1; done
  grep -h "WARNING" "$RUN_DIR/dashboard.log" >&2
  url="$(grep -o "http://[^ ]*" "$RUN_DIR/dashboard.log" | head -1)"
  [ -n "$url" ] && echo "run_swarm: dashboard at $url (log $RUN_DIR/dashboard.log)" ||
    warn "the dashboard did not start: $(tail -1 "$RUN_DIR/dashboard.log")"
fi
tail -n +1 -f --pid="$GS_PID" "$RUN_DIR/ground_station.out" &
TAIL_PID=$!

# Until the recorder ends: a process that fails meanwhile (sim_world refusing
# its --faults, an agent with a bad id) ends the whole launch with its message,
# instead of leaving the others waiting for it. sim_world ending with 0 is its
# --duration reached; the recorder then ends on its own.
FAILED=0; declare -A DONE=()
while kill -0 "$GS_PID" 2>/dev/null; do
  for i in "${!PIDS[@]}"; do
    [ -n "${DONE[$i]:-}" ] && continue
    kill -0 "${PIDS[$i]}" 2>/dev/null && continue
    wait "${PIDS[$i]}"; rc=$?; DONE[$i]=$rc
    if [ $rc -ne 0 ]; then
      echo "run_swarm: ${NAMES[$i]} $(exit_note $rc "${LOGS[$i]}")" >&2
      FAILED=1
    fi
  done
  [ $FAILED -eq 1 ] && break
  sleep 0.2
done
if [ $FAILED -eq 1 ]; then
  kill -INT "$GS_PID" 2>/dev/null  # the recorder writes what it has
fi
wait "$GS_PID"; GS_RC=$?
wait "$TAIL_PID" 2>/dev/null
stop_all
for i in "${!PIDS[@]}"; do
  [ -n "${DONE[$i]:-}" ] && continue
  wait "${PIDS[$i]}"; rc=$?
  # 143/130: ended by our TERM/INT; anything else non-zero is a failure.
  if [ $rc -ne 0 ] && [ $rc -ne 143 ] && [ $rc -ne 130 ]; then
    echo "run_swarm: ${NAMES[$i]} $(exit_note $rc "${LOGS[$i]}") (log in $RUN_DIR)" >&2; FAILED=1
  fi
done
echo "run_swarm: run directory $RUN_DIR"
[ $FAILED -eq 0 ] || exit 1
exit "$GS_RC"
