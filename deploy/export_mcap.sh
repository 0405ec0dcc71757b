#!/usr/bin/env bash
# Writes RUN_DIR/run.mcap from a run directory (docs/run_directory.md#runmcap):
# the states, commands, statuses, mission changes and world events as ROS 2
# messages of ros2/swarm_msgs (CDR, ros2msg schemas), which Foxglove, ROS 2
# (ros2 bag, with the package built) and PlotJuggler read natively, and the
# formation errors as a JSON channel.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
swarm_script export_mcap

usage() {
  cat <<'TXT'
usage: deploy/export_mcap.sh RUN_DIR [--out FILE]

  --out FILE   where to write (default RUN_DIR/run.mcap)
  -h, --help   this text

Channels (topic: type): /swarm/state: swarm_msgs/msg/SwarmState (one per
recorded tick), /swarm/command: ControlCommand and /swarm/agent_status:
AgentStatus (one per status.csv row), /swarm/world_event: WorldEvent,
/swarm/mission/{goal,obstacles,formation}: Goal, ObstacleSet, Formation
(one per revision in mission.csv), /swarm/formation_errors: JSON (errors.csv).
Log time = simulated time. Needs node and the npm package @mcap/core
(deploy/setup_mcap.sh installs it; this script runs it when it is missing).
TXT
}

[ $# -ge 1 ] || { usage >&2; exit 2; }
case "$1" in -h|--help) usage; exit 0;; esac
RUN="$1"; shift
OUT_FILE=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) need_value "$@"; OUT_FILE="$2"; shift 2;;
    -h|--help) usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
[ -d "$RUN" ] || die "run directory '$RUN' not found"
[ -f "$RUN/states.csv" ] || die "'$RUN' has no states.csv: not a run directory (docs/run_directory.md)"
[ -n "$OUT_FILE" ] || OUT_FILE="$RUN/run.mcap"
command -v node >/dev/null || die "node not found (apt-get install nodejs)"
NPM_DIR="${SWARM_NPM_DIR:-${HOME:-/root}/.cache/quadswarm/npm}"
[ -f "$NPM_DIR/node_modules/@mcap/core/package.json" ] || "$ROOT/deploy/setup_mcap.sh"
[ -f "$NPM_DIR/node_modules/@mcap/core/package.json" ] ||
  fail "the npm package @mcap/core is not installed in $NPM_DIR (deploy/setup_mcap.sh)"
NODE_PATH="$NPM_DIR/node_modules" exec node "$ROOT/deploy/mcap/export_mcap.cjs" "$RUN" "$OUT_FILE" "$ROOT/ros2/swarm_msgs/msg" "$ROOT/idl/swarm.idl"
