#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is needed, build,
# and fly the paper's delta formation with the real processes over DDS
# (sim_world + one agent per vehicle + a recording ground_station, lockstep),
# then print the run summary. Extra arguments go to deploy/run_swarm.sh,
# e.g. --clock realtime.
#
# usage: deploy/quickstart.sh [deploy/run_swarm.sh options]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # ROOT, BUILD, help_if_asked
help_if_asked "$@"
cd "$ROOT"
"$ROOT/deploy/setup.sh"
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  echo "quickstart: configuring $BUILD" >&2
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
echo "quickstart: building sim_world, agent, ground_station (-j2)" >&2
cmake --build "$BUILD" -j2 --target sim_world agent ground_station >/dev/null
exec "$ROOT/deploy/run_swarm.sh" "$ROOT/deploy/scenarios/paper_delta.yaml" --until-settled --build-dir "$BUILD" "$@"
