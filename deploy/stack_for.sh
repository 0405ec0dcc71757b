#!/usr/bin/env bash
# Writes a Docker swarm stack file for a scenario, for `docker stack deploy`:
# the Fast DDS Discovery Server, sim_world, the agents as ONE replicated
# service (replica k flies agent group k: its vehicle ids come from the
# engine's task slot), and the recorder, on an internal overlay network.
# The scenario travels with the stack as a Docker config (any file, not only
# the image's copies); the run directory is a volume on the recorder's node.
#
# usage: deploy/stack_for.sh SCENARIO.yaml [options] > stack.yaml
#
#   --agents-per-process N  vehicle ids per agent replica (default 1): replicas = ceil(vehicles / N)
#   --replicas N            check: refused (one line, exit 2) unless it is that count
#   --clock lockstep|realtime   sim_world's clock (default lockstep)
#   --duration S            simulated seconds (default: the scenario's run.duration_s)
#   --answer-timeout S      lockstep: sim_world's --answer-timeout (default its own, 10 s): how long
#                           the simulator waits for a killed agent's replacement before flying on
#   --sim-on CONSTRAINT     placement of sim_world and the Discovery Server (default 'node.role == manager')
#   --recorder-on CONSTRAINT  placement of the recorder and so of its runs volume (default 'node.role == manager')
#   --agents-on CONSTRAINT  placement of the agents (default: any node)
#   --security DIR          DDS Security: the credentials of deploy/make_pki.sh SCENARIO DIR as
#                           Docker secrets, each service its own folder (needs --agents-per-process 1)
#   --name NAME             the stack name used in the printed commands (default quadswarm)
#
#   deploy/stack_for.sh deploy/scenarios/paper_delta.yaml > stack.yaml
#   docker stack deploy -c stack.yaml quadswarm
#   docker service logs -f quadswarm_recorder
#   docker stack rm quadswarm
#
# A constraint is a swarm placement expression: 'node.hostname == gs1',
# 'node.labels.quadswarm.sim == true' (after docker node update --label-add
# quadswarm.sim=true NODE). The image (QUADSWARM_IMAGE, default
# quadswarm:latest) must be on every node (docker save | docker load, or a
# registry). Vehicle ids come from BUILD/sim_world/sim_world --print-ids
# (SWARM_BUILD_DIR, default build/). docs/deployment.md, "Docker Swarm".
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # die, need_value, read_scenario_ids, read_scenario_duration
swarm_script stack_for
[ $# -ge 1 ] || usage_error
help_if_asked "$@"
SCENARIO="$1"; shift
check_scenario_file "$SCENARIO"
PER_PROC=1; REPLICAS=""; CLOCK=lockstep; DURATION=""; SECURITY=""; NAME=quadswarm; ANSWER_TIMEOUT=""
SIM_ON='node.role == manager'; RECORDER_ON='node.role == manager'; AGENTS_ON=""
while [ $# -gt 0 ]; do
  case "$1" in
    --agents-per-process) need_value "$@"; PER_PROC="$2"; shift 2;;
    --replicas) need_value "$@"; REPLICAS="$2"; shift 2;;
    --clock) need_value "$@"; CLOCK="$2"; shift 2;;
    --duration) need_value "$@"; DURATION="$2"; shift 2;;
    --answer-timeout) need_value "$@"; ANSWER_TIMEOUT="$2"; shift 2;;
    --sim-on) need_value "$@"; SIM_ON="$2"; shift 2;;
    --recorder-on) need_value "$@"; RECORDER_ON="$2"; shift 2;;
    --agents-on) need_value "$@"; AGENTS_ON="$2"; shift 2;;
    --security) need_value "$@"; SECURITY="$2"; shift 2;;
    --name) need_value "$@"; NAME="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
[[ "$PER_PROC" =~ ^[1-9][0-9]*$ ]] || die "--agents-per-process must be a whole number >= 1"
case "$CLOCK" in lockstep|realtime) ;; *) die "--clock must be lockstep or realtime";; esac
[ -z "$ANSWER_TIMEOUT" ] || [[ "$ANSWER_TIMEOUT" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--answer-timeout must be a number of seconds"
read_scenario_ids "$SCENARIO"
read_scenario_duration "$SCENARIO"
GROUPS_=()
for ((i = 0; i < ${#IDS[@]}; i += PER_PROC)); do GROUPS_+=("$(IFS=,; echo "${IDS[*]:i:PER_PROC}")"); done
N=${#GROUPS_[@]}
if [ -n "$REPLICAS" ] && [ "$REPLICAS" != "$N" ]; then
  die "--replicas $REPLICAS does not match the scenario: ${#IDS[@]} vehicles at $PER_PROC per agent are $N replicas"
fi
SCENARIO_ABS="$(cd "$(dirname "$SCENARIO")" && pwd)/$(basename "$SCENARIO")"
FILE="$(basename "$SCENARIO")"
IN_CONTAINER="/etc/quadswarm/$FILE"
# Configs and secrets cannot change in place: their names carry a hash of
# their content, so a changed file deploys as a new one.
short_hash() { sha256sum "$1" | cut -c1-12; }

PARTICIPANTS=(sim_world ground_station "${IDS[@]/#/agent_}")
declare -A SECRET_OF=()   # file content hash -> secret key (identical CA files are one secret)
SECRET_FILES=()
if [ -n "$SECURITY" ]; then
  [ "$PER_PROC" = 1 ] || die "--security needs --agents-per-process 1 (one vehicle's credentials per agent)"
  SECURITY="$(cd "$SECURITY" 2>/dev/null && pwd)" || die "--security: no folder $SECURITY (deploy/make_pki.sh makes it)"
  for p in "${PARTICIPANTS[@]}"; do
    [ -f "$SECURITY/$p/permissions.p7s" ] || die "--security: $SECURITY/$p missing (run deploy/make_pki.sh $SCENARIO $SECURITY)"
    for f in "$SECURITY/$p"/*; do
      [ -f "$f" ] || continue
      h="$(short_hash "$f")"
      [ -n "${SECRET_OF[$h]:-}" ] || { SECRET_OF[$h]="s_${h}"; SECRET_FILES+=("$h $f"); }
    done
  done
fi
# A service's secrets: every file of each participant folder, readable by the
# image's user only (uid 10001), at /run/quadswarm/security/<participant>/.
secrets_of() {  # PARTICIPANT...
  [ -n "$SECURITY" ] || return 0
  printf '    secrets:\n'
  local p f
  for p in "$@"; do
    for f in "$SECURITY/$p"/*; do
      [ -f "$f" ] || continue
      printf '      - {source: %s, target: /run/quadswarm/security/%s/%s, uid: "10001", gid: "10001", mode: 0400}\n' \
        "${SECRET_OF[$(short_hash "$f")]}" "$p" "$(basename "$f")"
    done
  done
}
sec_flag() { [ -n "$SECURITY" ] && echo ", --security, /run/quadswarm/security/$1"; return 0; }
constraint() {  # EXPR
  [ -n "$1" ] || return 0
  printf '      placement: {constraints: ["%s"]}\n' "$1"
}

# Discovery: the Discovery Server; with --security unicast peers instead (the
# image's fast-discovery-server has no credentials, and secured participants
# do not match through an unsecured server): every process announces itself
# to sim_world and the recorder, which answer (agents need no agent-to-agent
# discovery: they read the simulator's and the ground station's topics).
if [ -z "$SECURITY" ]; then
  DISCOVERY_ENV='  SWARM_DISCOVERY_SERVER: "discovery_server:11811"'
  DISCOVERY_SERVICE="  discovery_server:
    <<: *swarm
    command: [discovery-server, -i, \"0\", -l, \"0.0.0.0\", -p, \"11811\"]
    deploy:
      endpoint_mode: dnsrr
      restart_policy: {condition: any, delay: 1s}
$(constraint "$SIM_ON")"
else
  DISCOVERY_ENV='  SWARM_PEERS: "sim_world,recorder"'
  DISCOVERY_SERVICE=""
fi

cat <<YAML
# Generated by deploy/stack_for.sh $FILE$( [ "$PER_PROC" = 1 ] || echo " --agents-per-process $PER_PROC")$( [ "$CLOCK" = lockstep ] || echo " --clock $CLOCK")$( [ -z "$SECURITY" ] || echo " --security"):
# ${#IDS[@]} vehicles, $N agent replica(s) (replica k flies group k: ${GROUPS_[*]}).
#
#   docker stack deploy -c FILE $NAME
#   docker service logs -f ${NAME}_recorder                  # until it exits: settled, or after ${DURATION} s
#   docker service scale ${NAME}_agents=$N                      # a replica above $N exits at once (no vehicles)
#   docker stack rm $NAME
#
# The run directory: volume ${NAME}_runs on the recorder's node (${RECORDER_ON}),
# /runs/attempt-N per recorder start, /runs/attempts.log. To bring it back, on that node:
#   docker run --rm -v ${NAME}_runs:/runs --entrypoint tar IMAGE -C /runs -cf - . | tar -xf - -C DEST
#
# Network: an internal overlay, so each container has one interface (the
# overlay's) and announces only that address; discovery through the
# Discovery Server, or with --security unicast peers (overlays carry no multicast). Services use DNS round
# robin (no virtual IP, no routing mesh: nothing is published outside).
version: "3.8"

x-swarm: &swarm
  image: \${QUADSWARM_IMAGE:-quadswarm:latest}
  init: true
  networks: [swarm]

x-env: &env
  SWARM_DOMAIN: "\${SWARM_DOMAIN:-0}"
  SWARM_TRANSPORT: lan
$DISCOVERY_ENV

services:
$DISCOVERY_SERVICE
  sim_world:
    <<: *swarm
    environment: *env
    configs: [{source: scenario, target: $IN_CONTAINER, mode: 0444}]
    command: [sim_world, $IN_CONTAINER, --clock, $CLOCK, --min-state-readers, "$((N + 1))", --duration, "$DURATION"$( [ -z "$ANSWER_TIMEOUT" ] || echo ", --answer-timeout, \"$ANSWER_TIMEOUT\"")$(sec_flag sim_world)]
$(secrets_of sim_world)
    deploy:
      endpoint_mode: dnsrr
      restart_policy: {condition: on-failure, delay: 1s}
$(constraint "$SIM_ON")
  agents:
    <<: *swarm
    environment:
      <<: *env
      SWARM_AGENT_GROUPS: "${GROUPS_[*]}"
      SWARM_TASK_SLOT: "{{.Task.Slot}}"$( [ -z "$SECURITY" ] || printf '\n      SWARM_SECURITY_ROOT: /run/quadswarm/security')
    configs: [{source: scenario, target: $IN_CONTAINER, mode: 0444}]
    command: [agent, $IN_CONTAINER]
$(secrets_of "${IDS[@]/#/agent_}")
    deploy:
      replicas: $N
      endpoint_mode: dnsrr
      restart_policy: {condition: on-failure, delay: 1s}
$(constraint "$AGENTS_ON")
  recorder:
    <<: *swarm
    environment:
      <<: *env
      SWARM_NODE: "{{.Node.Hostname}}"$( [ -z "$SECURITY" ] || printf '\n      SWARM_SECURITY: /run/quadswarm/security/ground_station')
    configs: [{source: scenario, target: $IN_CONTAINER, mode: 0444}]
    volumes: [runs:/runs]
    command: [recorder, $IN_CONTAINER, --duration, "$DURATION", --until-settled, --quiet, --idle-timeout, "30"]
$(secrets_of ground_station)
    deploy:
      endpoint_mode: dnsrr
      restart_policy: {condition: on-failure, delay: 1s, max_attempts: 3}
$(constraint "$RECORDER_ON")

networks:
  swarm:
    driver: overlay
    internal: true
    attachable: true

volumes:
  runs: {}

configs:
  scenario:
    name: qs_scenario_$(short_hash "$SCENARIO_ABS")
    file: $SCENARIO_ABS
YAML
if [ -n "$SECURITY" ]; then
  echo
  echo "secrets:"
  for entry in "${SECRET_FILES[@]}"; do
    h="${entry%% *}"; f="${entry#* }"
    printf '  s_%s:\n    name: qs_%s_%s\n    file: %s\n' "$h" "$(basename "$f" | tr -c 'A-Za-z0-9_\n' _)" "$h" "$f"
  done
fi
