#!/usr/bin/env bash
# Deploy tier: paper_delta across "hosts" (network namespaces on a bridge),
# every process with its own IPC namespace and private /dev/shm, all on
# --transport lan. Skips (exit 77, reason printed) where namespaces cannot be
# made. Usage: test_netns_swarm.sh BUILD_DIR SOURCE_DIR DOMAIN CASE
#   three_hosts       sim / agents / ground station on three hosts, multicast discovery
#   shared_ip         sim_world and agent 1 share a host (an IP) but not /dev/shm; agents 2-3 elsewhere
#   local_private_shm two --transport local processes sharing an IP but not /dev/shm: they talk
#   no_multicast      multicast off on every interface, unicast discovery via --peers
#   discovery_server  multicast off everywhere, a Fast DDS Discovery Server on its own host
#   link_cut          realtime; an agent host's link down for 2 s mid-flight: failsafe, the others
#                     fly on, rejoin, re-settle (prints the recovery times)
#   peers_crowded     multicast off, --peers, six processes (bench/discovery_probe) on each of two
#                     hosts: all twelve find each other (Fast DDS' default reaches 4 per peer host)
set -uo pipefail
BUILD="$1"; SRC="$2"; DOMAIN="$3"; CASE="$4"
. "$SRC/deploy/netns_lib.sh"
netns_test_start deploy 15
settled() { grep -q '"settled": true' "$OUT/run/summary.json" 2>/dev/null; }

COMMON=(--domain "$DOMAIN" --transport lan)
# ground station exit code, with a bound on wall time
run_recorder() {  # HOST TIMEOUT EXTRA...
  local host="$1" timeout="$2"; shift 2
  netns_spawn "$host" "$OUT/ground_station.log" "$GS" "${COMMON[@]}" "$@" record "$SCEN" --run-dir "$OUT/run" \
    --duration 150 --until-settled --quiet --idle-timeout 30
  netns_wait_pid "$NETNS_LAST_PID" "$timeout"
  rc=$NETNS_RC
}
# paper_delta in lockstep: sim_world on a host, agents on hosts, the recorder
# on a host; it must end settled, with every agent there from tick 0.
spawn_sim() {  # HOST EXTRA...
  local host="$1"; shift
  netns_spawn "$host" "$OUT/sim_world.log" "$SIM" "$SCEN" "${COMMON[@]}" "$@" --clock lockstep --min-state-readers 4 --duration 150
}
spawn_agents() {  # HOST "IDS" EXTRA...
  local host="$1" id; local ids="$2"; shift 2
  for id in $ids; do netns_spawn "$host" "$OUT/agent_$id.log" "$AGENT" "$SCEN" --ids "$id" "${COMMON[@]}" "$@"; done
}
expect_settled() {  # HOST WHAT EXTRA...
  local host="$1" what="$2"; shift 2
  run_recorder "$host" 300 "$@"
  [ "$rc" = 0 ] || fail "ground station exit code $rc (0 = settled)"
  settled || fail "summary.json does not say settled"
  grep -q "agents missing" "$OUT/sim_world.log" && fail "sim_world started with agents missing"
  echo "PASS: $what settled at $(grep -o '"settled_at_s": [0-9.]*' "$OUT/run/summary.json")"
}

case "$CASE" in
  three_hosts|no_multicast)
    netns_setup "qs$DOMAIN" 3
    EXTRA=()
    if [ "$CASE" = no_multicast ]; then
      for h in h1 h2 h3; do netns_multicast_off "$h"; done
      EXTRA=(--peers "$(netns_ip 1),$(netns_ip 2),$(netns_ip 3)")
    fi
    spawn_sim h1 "${EXTRA[@]}"
    spawn_agents h2 "1 2 3" "${EXTRA[@]}"
    expect_settled h3 "$CASE" "${EXTRA[@]}"
    ;;
  shared_ip)
    netns_setup "qs$DOMAIN" 3
    spawn_sim h1
    spawn_agents h1 1
    spawn_agents h2 "2 3"
    expect_settled h3 "shared IP, private /dev/shm:"
    ;;
  local_private_shm)
    # Two --transport local processes on one IP (sim_world, agents 1-3), each with its own /dev/shm
    # (two containers on one network namespace without shared IPC): they
    # must talk. Before no mode used shared memory, Fast DDS took the dead
    # shared-memory path between them and only a warning said why.
    netns_setup "qs$DOMAIN" 1
    LOCAL=(--domain "$DOMAIN" --transport local)
    netns_spawn h1 "$OUT/agent_1.log" "$AGENT" "$SCEN" --ids 1-3 "${LOCAL[@]}"
    netns_spawn h1 "$OUT/sim_world.log" "$SIM" "$SCEN" "${LOCAL[@]}" --clock lockstep --duration 5 --start-timeout 30 \
      --stats "$OUT/sim_stats.json"
    sim_pid=$NETNS_LAST_PID
    wait "$sim_pid" || fail "sim_world failed: $(tail -3 "$OUT/sim_world.log")"
    answers=$(python3 -c "import json,sys; print(min(json.load(open(sys.argv[1]))['commands_received'].values()))" "$OUT/sim_stats.json")
    [ "$answers" -ge 500 ] || fail "the agents answered only $answers of 501 ticks: $(tail -3 "$OUT/agent_1.log")"
    echo "PASS: --transport local with private /dev/shm on one IP: every agent answered $answers of 501 ticks"
    ;;
  discovery_server)
    DS=/usr/bin/fast-discovery-server
    [ -x "$DS" ] || netns_skip "fast-discovery-server not installed (deploy/setup_deploy.sh installs fastdds-tools)"
    netns_setup "qs$DOMAIN" 4
    for h in h1 h2 h3 h4; do netns_multicast_off "$h"; done
    PORT=$((11811 + DOMAIN))
    netns_spawn h4 "$OUT/discovery_server.log" "$DS" -i 0 -l "$(netns_ip 4)" -p "$PORT"
    EXTRA=(--discovery-server "$(netns_ip 4):$PORT")
    spawn_sim h1 "${EXTRA[@]}"
    spawn_agents h2 "1 2 3" "${EXTRA[@]}"
    expect_settled h3 "discovery server, no multicast:" "${EXTRA[@]}"
    ;;
  link_cut)
    # h1: sim_world + recorder, h2: agents 1 and 3, h3: agent 2 (its cable is cut).
    netns_setup "qs$DOMAIN" 3
    netns_spawn h1 "$OUT/sim_world.log" "$SIM" "$SCEN" "${COMMON[@]}" --clock realtime --min-state-readers 4 --duration 150
    spawn_agents h2 "1 3"
    spawn_agents h3 2
    netns_spawn h1 "$OUT/ground_station.log" "$GS" "${COMMON[@]}" record "$SCEN" --run-dir "$OUT/run" \
      --duration 150 --until-settled --quiet --idle-timeout 30
    GS_PID=$NETNS_LAST_PID
    sim_time() { tail -n 1 "$OUT/run/states.csv" 2>/dev/null | cut -d, -f1 | grep -E '^[0-9.]+$' || echo 0; }
    for _ in $(seq 600); do awk "BEGIN{exit !($(sim_time) >= 15)}" && break; sleep 0.1; done
    awk "BEGIN{exit !($(sim_time) >= 15)}" || fail "the swarm did not reach t = 15 s within 60 s"
    netns_link_down h3; t_down=$(sim_time)
    sleep 2
    netns_link_up h3; t_up=$(sim_time)
    echo "link of h3 (agent 2) down at t = $t_down s, up at t = $t_up s"
    netns_wait_pid "$GS_PID" 240; rc=$NETNS_RC
    [ "$rc" = 0 ] || fail "ground station exit code $rc (0 = settled after the cut)"
    EV="$OUT/run/events.csv"
    t_enter=$(awk -F, -v d="$t_down" '$2=="failsafe_enter" && $3==2 && $1>=d {print $1; exit}' "$EV")
    t_exit=$(awk -F, -v d="$t_down" '$2=="failsafe_exit" && $3==2 && $1>=d {print $1; exit}' "$EV")
    [ -n "$t_enter" ] || fail "vehicle 2 never entered failsafe during the cut"
    [ -n "$t_exit" ] || fail "vehicle 2 never left failsafe after the link returned"
    # During the cut (a later machine stall may fail anyone safe briefly; that is not the cut's doing).
    others=$(awk -F, -v d="$t_down" -v u="$t_up" '$2=="failsafe_enter" && $3!=2 && $1>=d && $1<=u+0.5' "$EV" | wc -l)
    [ "$others" -eq 0 ] || fail "vehicles 1 or 3 entered failsafe during the cut: the others must fly on"
    for id in 1 3; do
      n=$(awk -F, -v a="$t_down" -v b="$t_up" -v id="$id" '$1>a && $1<b && $2==id && $12!="active"' "$OUT/run/states.csv" | wc -l)
      [ "$n" -eq 0 ] || fail "vehicle $id was not in normal mode during the cut"
    done
    # Re-settled: max pair error < 0.1 m held 3 s after the failsafe exit.
    col=$(head -1 "$OUT/run/errors.csv" | tr , '\n' | grep -n '^max_error$' | cut -d: -f1)
    t_recovered=$(awk -F, -v c="$col" -v x="$t_exit" 'NR>1 && $1>=x { if ($c < 0.1) { if (s < 0) s = $1; if ($1 - s >= 3) { print s; exit } } else s = -1 } BEGIN{s=-1}' "$OUT/run/errors.csv")
    [ -n "$t_recovered" ] || fail "the formation did not re-settle after the cut"
    grep -q '"collisions": 0' "$OUT/run/summary.json" || fail "collisions during the cut"
    awk -v d="$t_down" -v u="$t_up" -v e="$t_enter" -v x="$t_exit" -v r="$t_recovered" 'BEGIN{
      printf "failsafe %.2f s after the cut; failsafe exit %.2f s after the link returned; re-settled (max error < 0.1 m for 3 s) %.2f s after that\n", e-d, x-u, r-x }'
    grep -o '"settled_at_s": [0-9.]*' "$OUT/run/summary.json"
    awk -v u="$t_up" -v x="$t_exit" 'BEGIN{exit !(x - u < 5)}' || fail "rejoin took more than 5 s after the link returned"
    echo "PASS: link cut"
    ;;
  deployment)
    # deploy/run_swarm.sh --deployment on three hosts, started in reverse
    # order (agents first, the simulator's host last); then one host alone
    # must time out naming what is missing.
    netns_setup "qs$DOMAIN" 3
    DEP="$OUT/deployment.yaml"
    cat > "$DEP" <<YAML
domain: $DOMAIN
discovery: peers
hosts:
  ground:
    address: $(netns_ip 1)
    run: [sim_world, ground_station]
  uav-a:
    address: $(netns_ip 2)
    agents: 1-2
    agents_per_process: 2
  uav-b:
    address: $(netns_ip 3)
    agents: [3]
YAML
    for h in h1 h2 h3; do netns_multicast_off "$h"; done
    RS="$SRC/deploy/run_swarm.sh"
    "$RS" "$SCEN" --deployment "$DEP" --print-plan > "$OUT/plan.txt" || fail "--print-plan failed"
    grep -q "uav-a .* agent\[1,2\]" "$OUT/plan.txt" || { cat "$OUT/plan.txt"; fail "plan does not show agents 1,2 on uav-a"; }
    netns_spawn h3 "$OUT/host_uav-b.log" "$RS" "$SCEN" --deployment "$DEP" --host uav-b --build-dir "$BUILD" --out "$OUT/runs" --wait-timeout 60
    B=$NETNS_LAST_PID
    sleep 2
    netns_spawn h2 "$OUT/host_uav-a.log" "$RS" "$SCEN" --deployment "$DEP" --host uav-a --build-dir "$BUILD" --out "$OUT/runs" --wait-timeout 60
    A=$NETNS_LAST_PID
    # The ground host (simulator and recorder) comes 8 s after uav-b, so uav-b
    # waits past its first progress line (printed after 5 s) whatever the load:
    # with 2 s here an idle machine matched everything in exactly 5 s, and no
    # line was printed.
    sleep 6
    netns_spawn h1 "$OUT/host_ground.log" "$RS" "$SCEN" --deployment "$DEP" --host ground --build-dir "$BUILD" --out "$OUT/runs" --wait-timeout 60 --quiet
    G=$NETNS_LAST_PID
    netns_wait_pid "$G" 300; rc=$NETNS_RC; [ "$rc" = 0 ] || fail "host ground exit code $rc"
    netns_wait_pid "$A" 120; rc=$NETNS_RC; [ "$rc" = 0 ] || fail "host uav-a exit code $rc"
    netns_wait_pid "$B" 120; rc=$NETNS_RC; [ "$rc" = 0 ] || fail "host uav-b exit code $rc"
    summary=$(ls "$OUT"/runs/paper_delta-ground-*/run/summary.json 2>/dev/null | head -1)
    grep -q '"settled": true' "${summary:-/nonexistent}" || fail "the ground host's summary does not say settled"
    grep -q "waiting" "$OUT/host_uav-b.log" || fail "no progress line while waiting for the other hosts"
    grep -h "found its peers" "$OUT"/host_*.log
    # Alone: a clear timeout naming the missing hosts.
    netns_spawn h1 "$OUT/alone.log" "$RS" "$SCEN" --deployment "$DEP" --host ground --build-dir "$BUILD" --out "$OUT/runs" --wait-timeout 8
    netns_wait_pid "$NETNS_LAST_PID" 60; rc=$NETNS_RC
    [ "$rc" = 1 ] || fail "a host alone should end with exit 1 after --wait-timeout, got $rc"
    grep -q "timeout after 8 s" "$OUT/alone.log" && grep -q "agents 1,2 on host uav-a" "$OUT/alone.log" \
      && grep -q "agents 3 on host uav-b" "$OUT/alone.log" || { cat "$OUT/alone.log"; fail "the timeout message does not name the missing agents and hosts"; }
    sed -n '/timeout after/,$p' "$OUT/alone.log"
    echo "PASS: deployment file, three hosts in any order, timeout message"
    ;;
  peers_crowded)
    PROBE="$BUILD/bench/discovery_probe"
    [ -x "$PROBE" ] || netns_skip "$PROBE not built (SWARM_BUILD_BENCH=OFF?)"
    netns_setup "qs$DOMAIN" 2
    for h in h1 h2; do netns_multicast_off "$h"; done
    N=12
    for i in $(seq 1 $N); do
      netns_spawn "h$(( (i - 1) % 2 + 1 ))" "$OUT/probe_$i.log" "$PROBE" --expect $N "${COMMON[@]}" \
        --peers "$(netns_ip 1),$(netns_ip 2)" --timeout 60
    done
    for _ in $(seq 700); do
      [ "$(grep -l -E '^(matched|timeout)' "$OUT"/probe_*.log 2>/dev/null | wc -l)" -ge $N ] && break
      sleep 0.1
    done
    matched=$(grep -l '^matched' "$OUT"/probe_*.log 2>/dev/null | wc -l)
    [ "$matched" -eq $N ] || { grep -H . "$OUT"/probe_*.log; fail "$matched of $N processes found all the others"; }
    echo "PASS: 6 processes per host, peers, no multicast: all $N matched; slowest $(grep -h '^matched' "$OUT"/probe_*.log | awk '{print $6}' | sort -n | tail -1) ms"
    ;;
  *) echo "unknown case $CASE"; exit 2;;
esac
