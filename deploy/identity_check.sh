#!/usr/bin/env bash
# Flies one scenario in lockstep twice, on emulated hosts (network namespaces
# on a bridge, deploy/netns_lib.sh; every process with its own IPC namespace
# and /dev/shm): once with every process on one host (--transport local), once
# split over several hosts (--transport lan, multicast discovery): sim_world on
# host 1, the agent processes dealt round-robin over the agent hosts, the
# recorder on a host of its own. The two recordings must be the same: states.csv,
# errors.csv and events.csv byte for byte, and summary.json's states_digest (every
# state received, to the last bit), both records complete. docs/deployment.md,
# "Identical across hosts", says when this holds across real machines.
# Needs root (network namespaces); exits 77 with the reason where it cannot run.
#
# usage: deploy/identity_check.sh SCENARIO.yaml [options]
#   --duration S            simulated seconds (default: the scenario's run.duration_s)
#   --agent-hosts N         hosts the agent processes are dealt over (default 2; at least 2)
#   --agents-per-process K  vehicles per agent process (default 1)
#   --domain N              DDS domain id (default 217; the hosts are private, the id
#                           also names them: two checks with one id refuse to share)
#   --out DIR               where both runs go (default runs/identity-<scenario>-<pid>)
#   --build-dir DIR         where the executables are (default: build, or $SWARM_BUILD_DIR)
#   --start-timeout S       wall seconds sim_world waits for every process (default 120)
#   --split-env VAR=VALUE   an environment variable for the split run's processes only, to see what
#                           breaks identity, e.g. GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2 (libm's SSE2
#                           variants instead of its FMA ones): the check then fails
#
# Example, a longer and larger case than CI's (paper_delta, 20 s, 2 agent hosts):
#   sudo deploy/identity_check.sh deploy/scenarios/grid_30.yaml --duration 60 --agent-hosts 5 --agents-per-process 3
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # ROOT, BUILD, die, need_value, read_scenario_*
source "$ROOT/deploy/netns_lib.sh"
swarm_script identity_check

[ $# -ge 1 ] || usage_error
help_if_asked "$@"
SCENARIO="$1"; shift
check_scenario_file "$SCENARIO"
SPLIT_ENV=(); DURATION=""; AGENT_HOSTS=2; PER_PROCESS=1; DOMAIN=217; OUT=""; START_TIMEOUT=120
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) need_value "$@"; DURATION="$2"; shift 2;;
    --agent-hosts) need_value "$@"; AGENT_HOSTS="$2"; shift 2;;
    --agents-per-process) need_value "$@"; PER_PROCESS="$2"; shift 2;;
    --domain) need_value "$@"; DOMAIN="$2"; shift 2;;
    --out) need_value "$@"; OUT="$2"; shift 2;;
    --build-dir) need_value "$@"; BUILD="$2"; shift 2;;
    --start-timeout) need_value "$@"; START_TIMEOUT="$2"; shift 2;;
    --split-env) need_value "$@"; [[ "$2" == [A-Za-z_]*=* ]] || die "--split-env needs VAR=VALUE"; SPLIT_ENV+=("$2"); shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
[[ "$AGENT_HOSTS" =~ ^[0-9]+$ ]] && [ "$AGENT_HOSTS" -ge 2 ] || die "--agent-hosts must be a whole number >= 2"
[[ "$PER_PROCESS" =~ ^[0-9]+$ ]] && [ "$PER_PROCESS" -ge 1 ] || die "--agents-per-process must be a whole number >= 1"
[[ "$DOMAIN" =~ ^[0-9]+$ ]] && [ "$DOMAIN" -le 232 ] || die "--domain must be 0..232"
[[ "$START_TIMEOUT" =~ ^[0-9]+$ ]] && [ "$START_TIMEOUT" -ge 1 ] || die "--start-timeout must be a whole number of seconds >= 1"
[ -z "$DURATION" ] || [[ "$DURATION" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--duration must be a number of seconds"
require_exes sim_world/sim_world agents/agent ground_station/ground_station
netns_require
read_scenario_ids "$SCENARIO"        # IDS (sim_world validates the scenario)
read_scenario_duration "$SCENARIO"   # DURATION unless given
SIM="$BUILD/sim_world/sim_world"; AGENT="$BUILD/agents/agent"; GS="$BUILD/ground_station/ground_station"
OUT="${OUT:-runs/identity-$(basename "$SCENARIO" .yaml)-$$}"
rm -rf "$OUT"; mkdir -p "$OUT" || die "cannot create $OUT"
OUT="$(cd "$OUT" && pwd)"

# Agent processes: the vehicle ids in groups of PER_PROCESS, comma-separated.
AGENT_GROUPS=(); group=""; n=0
for id in "${IDS[@]}"; do
  group="${group:+$group,}$id"; n=$((n + 1))
  [ "$n" -eq "$PER_PROCESS" ] && { AGENT_GROUPS+=("$group"); group=""; n=0; }
done
[ -n "$group" ] && AGENT_GROUPS+=("$group")

# One flight: LAYOUT one (every process on host 1) or split (sim_world on h1,
# agent group g on host 2 + g mod AGENT_HOSTS, the recorder on the last host).
fly() {  # LAYOUT
  local layout="$1" dir="$OUT/$1" transport hosts g host
  mkdir -p "$dir"
  if [ "$layout" = one ]; then transport=local; hosts=1; else transport=lan; hosts=$((AGENT_HOSTS + 2)); fi
  local common=(--domain "$DOMAIN" --transport "$transport") run=(env)
  [ "$layout" = split ] && run+=("${SPLIT_ENV[@]}")
  netns_setup "qi$DOMAIN$layout" "$hosts"
  netns_spawn h1 "$dir/sim_world.log" "${run[@]}" "$SIM" "$SCENARIO" "${common[@]}" --clock lockstep \
    --min-state-readers $(( ${#AGENT_GROUPS[@]} + 1 )) --start-timeout "$START_TIMEOUT" --duration "$DURATION" --stats "$dir/sim_stats.json"
  local sim_pid=$NETNS_LAST_PID
  for g in "${!AGENT_GROUPS[@]}"; do
    if [ "$layout" = one ]; then host=h1; else host="h$(( 2 + g % AGENT_HOSTS ))"; fi
    netns_spawn "$host" "$dir/agent_${AGENT_GROUPS[$g]//,/_}.log" "${run[@]}" "$AGENT" "$SCENARIO" --ids "${AGENT_GROUPS[$g]}" "${common[@]}" --duration "$DURATION"
  done
  if [ "$layout" = one ]; then host=h1; else host="h$hosts"; fi
  netns_spawn "$host" "$dir/ground_station.log" "${run[@]}" "$GS" "${common[@]}" record "$SCENARIO" --run-dir "$dir/run" \
    --duration "$DURATION" --quiet --idle-timeout 60
  local gs_pid=$NETNS_LAST_PID t0=$SECONDS
  netns_wait_pid "$gs_pid" $((START_TIMEOUT + 600))
  [ "$NETNS_RC" = 0 ] || flight_failed "$dir" "the recorder ended with exit code $NETNS_RC"
  netns_wait_pid "$sim_pid" 60
  [ "$NETNS_RC" = 0 ] || flight_failed "$dir" "sim_world ended with exit code $NETNS_RC"
  echo "$layout: $hosts host(s), ${#AGENT_GROUPS[@]} agent process(es), $transport; $((SECONDS - t0)) s wall"
  netns_cleanup
}
flight_failed() {  # DIR MESSAGE
  echo "$SWARM_SCRIPT: FAIL: $2" >&2
  local f; for f in "$1"/*.log; do echo "--- $f" >&2; tail -n 8 "$f" >&2; done
  exit 1
}
key() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }

echo "$SWARM_SCRIPT: $(basename "$SCENARIO"), $DURATION simulated s, vehicles $(IFS=,; echo "${IDS[*]}"); runs in $OUT"
fly one
fly split
for layout in one split; do
  s="$OUT/$layout/run/summary.json"
  [ "$(key "$s" complete)" = True ] && [ "$(key "$s" state_ticks_missed)" = 0 ] && [ "$(key "$s" late_start_ticks)" = 0 ] ||
    fail "FAIL: the $layout-host record is not complete from tick 0 ($s)"
done
same=1
for f in states.csv errors.csv events.csv; do
  if ! cmp "$OUT/one/run/$f" "$OUT/split/run/$f"; then same=0; fi
done
d1=$(key "$OUT/one/run/summary.json" states_digest); d2=$(key "$OUT/split/run/summary.json" states_digest)
[ "$d1" = "$d2" ] || { echo "states_digest: one host $d1, split $d2"; same=0; }
samples=$(key "$OUT/one/run/summary.json" state_samples)
[ "$same" = 1 ] || fail "FAIL: the split run's states differ from the one-host run's (both in $OUT)"
echo "PASS: identical on 1 and $((AGENT_HOSTS + 2)) hosts: $samples states, states_digest $d1, states.csv $(wc -l < "$OUT/one/run/states.csv") lines byte for byte"
