#!/usr/bin/env bash
# deploy/export_mcap.sh, read back with @mcap/core's reader and Foxglove's
# ROS 2 decoders (tests/mcap/check_mcap.cjs): message counts and values equal
# the CSV files.
#   fixture: tests/data/mcap_run, every message kind (events, a cleared goal,
#            an emptied obstacle set, an empty cell, each vehicle mode);
#   flight:  a real 4 s lockstep paper_delta flown by deploy/run_swarm.sh
#            (every status recorded), DDS domain DOMAIN.
# Skipped (77) without node or the npm packages (deploy/setup_mcap.sh).
#   tests/mcap/test_export_mcap.sh BUILD_DIR SOURCE_DIR fixture|flight [DOMAIN]
set -uo pipefail
BUILD="$1"; SRC="$2"; CASE="$3"; DOMAIN="${4:-229}"
NPM_DIR="${SWARM_NPM_DIR:-${HOME:-/root}/.cache/quadswarm/npm}"
command -v node >/dev/null || { echo "skipped: no node (apt-get install nodejs)"; exit 77; }
for p in @mcap/core @foxglove/rosmsg @foxglove/rosmsg2-serialization; do
  [ -f "$NPM_DIR/node_modules/$p/package.json" ] || { echo "skipped: npm package $p not in $NPM_DIR (deploy/setup_mcap.sh)"; exit 77; }
done
TMP="$(mktemp -d)"; trap 'rm -rf "$TMP"' EXIT
case "$CASE" in
  fixture) cp -r "$SRC/tests/data/mcap_run" "$TMP/run";;
  flight)
    SWARM_BUILD_DIR="$BUILD" "$SRC/deploy/run_swarm.sh" "$SRC/deploy/scenarios/paper_delta.yaml" --clock lockstep \
      --duration 4 --status-every 1 --domain "$DOMAIN" --run-dir "$TMP/run" --quiet > "$TMP/run_swarm.log" 2>&1 ||
      { cat "$TMP/run_swarm.log"; echo "FAILED: the flight"; exit 1; }
    [ "$(wc -l < "$TMP/run/status.csv")" -gt 100 ] || { echo "FAILED: too few statuses to test"; exit 1; };;
  *) echo "unknown case '$CASE'"; exit 2;;
esac
"$SRC/deploy/export_mcap.sh" "$TMP/run" || { echo "FAILED: export_mcap.sh"; exit 1; }
[ -s "$TMP/run/run.mcap" ] || { echo "FAILED: no run.mcap"; exit 1; }
NODE_PATH="$NPM_DIR/node_modules" node "$SRC/tests/mcap/check_mcap.cjs" "$TMP/run" "$TMP/run/run.mcap" || exit 1
# The check can fail: one value changed after the export must be found.
sed -i '2s/^\([^,]*\),\([^,]*\),\([^,]*\),/\1,\2,9\3,/' "$TMP/run/states.csv"
if NODE_PATH="$NPM_DIR/node_modules" node "$SRC/tests/mcap/check_mcap.cjs" "$TMP/run" "$TMP/run/run.mcap" > "$TMP/tampered.log" 2>&1; then
  echo "FAILED: a changed states.csv value was not noticed"; exit 1
fi
grep -q "state t=.* x " "$TMP/tampered.log" || { cat "$TMP/tampered.log"; echo "FAILED: the wrong difference reported"; exit 1; }
echo "PASS: $CASE"
