#!/usr/bin/env bash
# A secured swarm across "hosts" (network namespaces on a bridge, like
# tests/deploy), --transport lan with multicast discovery, encrypted, and the
# same flight unsecured as the control; the bridge read for plaintext (tests/security/wire_capture.py on
# the bridge's ports, i.e. what any machine of the LAN could capture); a fourth host without
# credentials tries the goal. Skips (exit 77, reason printed) where namespaces
# cannot be made. Usage: test_netns_secured.sh BUILD_DIR SOURCE_DIR DOMAIN encrypt|plain
#   encrypt  secured: it settles, the goal of the ground station is applied,
#            the rogue host finds no swarm, no topic name or goal byte on the wire
#   plain    the same flight unsecured: the capture does see both (it works)
set -uo pipefail
BUILD="$1"; SRC="$2"; DOMAIN="$3"; CASE="$4"
. "$SRC/deploy/netns_lib.sh"
netns_test_start security_netns 8
COMMON=(--domain "$DOMAIN" --transport lan)
sec() { [ "$CASE" = encrypt ] && { echo --security; echo "$OUT/pki/$1"; }; return 0; }
if [ "$CASE" = encrypt ]; then
  SWARM_BUILD_DIR="$BUILD" "$SRC/deploy/make_pki.sh" "$SCEN" "$OUT/pki" > "$OUT/make_pki.log" 2>&1 || fail "make_pki.sh failed"
fi

netns_setup "qs$DOMAIN" 4
ip netns exec "$NETNS_PREFIX-sw" python3 "$SRC/tests/security/wire_capture.py" any "$DOMAIN" "$OUT/stop" "$OUT/wire.json" \
  > "$OUT/capture.log" 2>&1 &
CAPTURE=$!
for _ in $(seq 50); do [ -f "$OUT/stop.ready" ] && break; sleep 0.1; done
[ -f "$OUT/stop.ready" ] || fail "the capture did not start"

mapfile -t S < <(sec sim_world)
# No set end (the simulator is stopped below, the recorder then times out):
# the injection meets a flying swarm however fast lockstep runs here.
netns_spawn h1 "$OUT/sim_world.log" "$SIM" "$SCEN" "${COMMON[@]}" "${S[@]}" --clock lockstep --min-state-readers 4 --duration 0
SIM_PID=$NETNS_LAST_PID
for id in 1 2 3; do
  mapfile -t S < <(sec "agent_$id")
  netns_spawn "h$(( id < 3 ? 2 : 3 ))" "$OUT/agent_$id.log" "$AGENT" "$SCEN" --ids "$id" "${COMMON[@]}" "${S[@]}"
done
mapfile -t S < <(sec ground_station)
netns_spawn h1 "$OUT/ground_station.log" "$GS" "${COMMON[@]}" "${S[@]}" record "$SCEN" --run-dir "$OUT/run" \
  --duration 0 --quiet --idle-timeout 5
RECORDER=$NETNS_LAST_PID
for _ in $(seq 600); do [ -s "$OUT/run/states.csv" ] && [ "$(wc -l < "$OUT/run/states.csv")" -gt 300 ] && break; sleep 0.2; done
[ "$(wc -l < "$OUT/run/states.csv" 2>/dev/null || echo 0)" -gt 300 ] || fail "the swarm did not fly"

# The ground station's goal (from its host), with known coordinates.
mapfile -t S < <(sec ground_station)
netns_spawn h1 "$OUT/goal.log" "$GS" "${COMMON[@]}" "${S[@]}" --wait 60 goal --x 2.71828 --y -1.41421
netns_wait_pid "$NETNS_LAST_PID" 90; [ "$NETNS_RC" = 0 ] || fail "the ground station's goal: exit $NETNS_RC"
sim_time() { tail -n 1 "$OUT/run/states.csv" | cut -d, -f1; }
GOAL_T="$(sim_time)"
if [ "$CASE" = encrypt ]; then
  # A machine of the LAN without credentials: no swarm to find; it is warned.
  netns_spawn h4 "$OUT/rogue_goal.log" "$GS" "${COMMON[@]}" --wait 10 goal --x 9 --y 9
  netns_wait_pid "$NETNS_LAST_PID" 60
  [ "$NETNS_RC" = 4 ] || fail "a participant without credentials: exit $NETNS_RC, expected 4 (no swarm found)"
  grep -q "without --security: anyone on the network" "$OUT/rogue_goal.log" || fail "no warning for --transport lan without --security"
fi
# Settle after the goal (paper_delta: about 60 s), then stop the flight.
for _ in $(seq 1200); do awk -v t="$(sim_time)" -v g="$GOAL_T" 'BEGIN{exit !(t > g + 100)}' && break; sleep 0.2; done
kill -0 "$SIM_PID" 2>/dev/null || fail "sim_world ended on its own"
kill -TERM "$SIM_PID"
netns_wait_pid "$RECORDER" 120; [ "$NETNS_RC" = 0 ] || fail "ground station exit code $NETNS_RC"
grep -q '"settled": true' "$OUT/run/summary.json" || fail "summary.json does not say settled"
grep -q '"goal": \[2.71828, -1.41421\]\|"goal": \[\s*2.71828,\s*-1.41421\s*\]' "$OUT/run/summary.json" ||
  python3 -c "import json,sys; g=json.load(open(sys.argv[1]))['goal']; sys.exit(0 if g == [2.71828, -1.41421] else 1)" "$OUT/run/summary.json" ||
  fail "the goal applied is not (2.71828, -1.41421)"
touch "$OUT/stop"
wait "$CAPTURE"
[ -f "$OUT/wire.json" ] || fail "no capture result ($(cat "$OUT/capture.log"))"
echo "wire: $(cat "$OUT/wire.json")"
python3 - "$OUT/wire.json" "$CASE" <<'PY' || fail "plaintext check"
import json, sys
w, case = json.load(open(sys.argv[1])), sys.argv[2]
assert w["datagrams"] > 1000, w
if case == "encrypt":
    assert w["handshakes"] > 0, w
    assert w["topic_names"] == 0 and w["goal_x"] == 0 and w["goal_y"] == 0, w
else:
    assert w["topic_names"] > 0 and w["goal_x"] > 0 and w["goal_y"] > 0, w
PY
echo "PASS: $CASE across hosts, settled at $(grep -o '"settled_at_s": [0-9.]*' "$OUT/run/summary.json")"
