#!/usr/bin/env bash
# Deploy tier: the swarm as a Docker swarm stack (deploy/stack_for.sh) on
# engines of this machine, each a dockerd in its own network namespace
# (deploy/container/swarm_engines.sh). The image is this build's
# (deploy/container/build_image.sh --prebuilt, on the cached base), loaded into
# each engine. Skips (exit 77, reason printed) without root, namespaces,
# dockerd or a Docker daemon to build the image on.
# Usage: test_stack.sh BUILD_DIR SOURCE_DIR DOMAIN CASE
#   lockstep      one engine: paper_delta in lockstep settles at the in-process run's time
#                 (tests/unit/test_paper_scenario.cpp: 65.97 s); a replica count that does not
#                 match is refused; scaling the agents above the scenario's groups starts nothing
#   multinode     three engines, agents on the two workers, sim_world and the recorder on the
#                 manager: lockstep paper_delta settles at the same time as on one engine
#   restart       three engines, realtime: an agent container killed at t = 15 s is restarted
#                 by the engine and rejoins (prints kill-to-rejoin times); the recorder killed
#                 and restarted says so in attempts.log; the formation re-settles
#   security      one engine, lockstep, --security: each service's DDS Security credentials
#                 (deploy/make_pki.sh, keys root-owned, mode 600) as Docker secrets readable by
#                 the image's user only; settles at the same time; no key in the image
#   drain         three engines, realtime: the worker with two agents drained at t = 15 s; the
#                 engine moves them to the other worker, they rejoin, the formation re-settles
#   lockstep_kill one engine, lockstep: an agent container killed mid-run and replaced by the
#                 engine within --answer-timeout: the simulator waits, the run is the reference
#                 run (65.97 s); with --answer-timeout 1: lost, flown on without it, rejoined
set -uo pipefail
BUILD="$(cd "$1" && pwd)"; SRC="$(cd "$2" && pwd)"; DOMAIN="$3"; CASE="$4"
. "$SRC/deploy/container/swarm_engines.sh"
engines_require
OUT="$BUILD/test_runs/deploy_stack_${CASE}-$$"; rm -rf "$OUT"; mkdir -p "$OUT"
SCEN="$SRC/deploy/scenarios/paper_delta.yaml"
TAG=quadswarm:stacktest
STACK=qs
PAPER_SETTLED_AT=65.97   # tests/unit/test_paper_scenario.cpp (in process, lockstep)
fail() {
  echo "FAIL: $*"
  for s in discovery_server sim_world agents recorder; do
    echo "--- service $s"; on_engine 1 service ps --no-trunc "${STACK}_$s" 2>&1 | head -8
    on_engine 1 service logs --raw "${STACK}_$s" 2>&1 | tail -15
  done
  exit 1
}
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.1f", b - a}'; }

if ! "$DOCKER" image inspect quadswarm-base:bookworm >/dev/null 2>&1; then
  command -v debootstrap >/dev/null || netns_skip "no base image and no debootstrap to make one (deploy/setup_deploy.sh installs it)"
fi
BASE=$("$SRC/deploy/container/make_base.sh") || fail "could not make the base image"
"$SRC/deploy/container/build_image.sh" --prebuilt "$BUILD" --base "$BASE" --tag "$TAG" > "$OUT/build.log" 2>&1 \
  || { tail -30 "$OUT/build.log"; echo "FAIL: image build failed"; exit 1; }

case "$CASE" in lockstep|lockstep_kill|security) NODES=1;; multinode|restart|drain) NODES=3;; *) echo "unknown case $CASE"; exit 2;; esac
t0=$(now)
engines_up "qsk$DOMAIN" "$NODES" "$TAG"
echo "$NODES engine(s) up, swarm formed, image loaded in $(elapsed "$t0" "$(now)") s"
RUNS="$(engine_data 1)/volumes/${STACK}_runs/_data"   # the recorder is on the manager (h1)

deploy() {  # STACK_FOR_ARGS...
  "$SRC/deploy/stack_for.sh" "$SCEN" --name "$STACK" "$@" > "$OUT/stack.yaml" || fail "stack_for.sh $*"
  on_engine 1 volume rm -f "${STACK}_runs" >/dev/null 2>&1   # a data root's earlier run
  t_deploy=$(now)
  QUADSWARM_IMAGE="$TAG" SWARM_DOMAIN="$DOMAIN" on_engine 1 stack deploy -c "$OUT/stack.yaml" "$STACK" > "$OUT/deploy.log" 2>&1 \
    || { cat "$OUT/deploy.log"; fail "docker stack deploy"; }
}
# Seconds until every task of the stack runs (or a timeout).
wait_running() {  # EXPECTED_TASKS
  for _ in $(seq 240); do
    [ "$(on_engine 1 stack ps "$STACK" --filter desired-state=running --format '{{.CurrentState}}' | grep -c '^Running')" -ge "$1" ] && return 0
    sleep 0.5
  done
  fail "fewer than $1 tasks running after 120 s"
}
# The recorder's exit (its task Complete) or a timeout; sets SUMMARY.
wait_recorder() {  # TIMEOUT_S
  local deadline=$(( $(date +%s) + $1 ))
  while [ "$(date +%s)" -lt "$deadline" ]; do
    SUMMARY=$(ls "$RUNS"/attempt-*/summary.json 2>/dev/null | tail -1)
    [ -n "$SUMMARY" ] && on_engine 1 service ps "${STACK}_recorder" --format '{{.CurrentState}}' | grep -q '^Complete' && return 0
    sleep 1
  done
  fail "the recorder did not finish within $1 s"
}
settled_at() { grep -o '"settled_at_s": [0-9.]*' "$1" | grep -o '[0-9.]*$'; }
placed_on() { on_engine 1 service ps "${STACK}_$1" --filter desired-state=running --format '{{.Node}}' | sort | uniq -c | paste -sd' '; }
copy_runs() { cp -r "$RUNS" "$OUT/runs" 2>/dev/null; }
cleanup_stack() { on_engine 1 stack rm "$STACK" >/dev/null 2>&1; }

expect_paper_time() {  # WHAT
  wait_recorder 400
  copy_runs
  grep -q '"settled": true' "$SUMMARY" || fail "$1: the summary does not say settled ($SUMMARY)"
  local t; t=$(settled_at "$SUMMARY")
  [ "$t" = "$PAPER_SETTLED_AT" ] || fail "$1: settled at $t s, the in-process lockstep run at $PAPER_SETTLED_AT s"
  echo "PASS: $1 settled at $t s (the in-process run: $PAPER_SETTLED_AT s), deploy to settled $(elapsed "$t_deploy" "$(now)") s"
}

case "$CASE" in
  lockstep)
    out=$("$SRC/deploy/stack_for.sh" "$SCEN" --replicas 2 2>&1 >/dev/null); rc=$?
    [ "$rc" = 2 ] && [ "$(echo "$out" | wc -l)" = 1 ] || fail "--replicas 2 for 3 vehicles: exit $rc, '$out' (want one line, exit 2)"
    deploy
    wait_running 6
    echo "deploy to all 6 tasks running: $(elapsed "$t_deploy" "$(now)") s"
    expect_paper_time "single-engine stack, lockstep paper_delta"
    # Scaling: a fourth replica has no vehicle group: it exits 0 at once, with one line, and stays down.
    on_engine 1 service scale -d "${STACK}_agents=4" >/dev/null 2>&1 || fail "docker service scale ${STACK}_agents=4"
    for _ in $(seq 60); do
      on_engine 1 service ps "${STACK}_agents" --filter name="${STACK}_agents.4" --format '{{.CurrentState}}' | grep -q '^Complete' && break
      sleep 0.5
    done
    on_engine 1 service ps "${STACK}_agents" --filter name="${STACK}_agents.4" --format '{{.CurrentState}}' | grep -q '^Complete' \
      || fail "replica 4 is not Complete"
    on_engine 1 service logs --raw "${STACK}_agents" 2>&1 | grep -q 'task slot 4 has no vehicles' || fail "replica 4 did not say why it stopped"
    [ "$(on_engine 1 service ps "${STACK}_agents" --filter desired-state=running --format '{{.CurrentState}}' | grep -c '^Running')" = 3 ] \
      || fail "the three agents did not keep running while scaled to 4"
    echo "PASS: scaled to 4, replica 4 stopped: $(on_engine 1 service logs --raw "${STACK}_agents" 2>&1 | grep -m1 'task slot 4')"
    ;;
  security)
    command -v openssl >/dev/null || netns_skip "no openssl for deploy/make_pki.sh"
    "$SRC/deploy/make_pki.sh" "$SCEN" "$OUT/pki" > "$OUT/pki.log" 2>&1 || { cat "$OUT/pki.log"; fail "make_pki.sh"; }
    [ "$(stat -c %u:%a "$OUT/pki/agent_2/key.pem")" = 0:600 ] || fail "make_pki.sh's key is not root's, mode 600: the test would not show that no chown is needed"
    deploy --security "$OUT/pki"
    wait_running 5   # no Discovery Server: unicast peers (deploy/stack_for.sh)
    cid=$(on_engine 1 ps -q --filter "name=${STACK}_agents.2.")
    perms=$(on_engine 1 exec "$cid" stat -c '%u %a' /run/quadswarm/security/agent_2/key.pem) || fail "no key.pem in agent 2's container"
    [ "$perms" = "10001 400" ] || fail "agent 2's key.pem is '$perms' (uid mode), want '10001 400'"
    others=$(on_engine 1 exec "$cid" sh -c 'ls /run/quadswarm/security' | paste -sd' ')
    on_engine 1 run --rm --entrypoint sh "$TAG" -c 'find / -xdev -name key.pem 2>/dev/null' | grep -q . && fail "a key.pem in the image"
    expect_paper_time "single-engine stack with DDS Security (secrets), lockstep paper_delta"
    echo "agent 2's container: key.pem uid 10001 mode 400; its credentials folders: $others"
    ;;
  multinode)
    deploy --agents-on 'node.role == worker'
    wait_running 6
    echo "deploy to all 6 tasks running on 3 engines: $(elapsed "$t_deploy" "$(now)") s"
    echo "placement: sim_world on $(placed_on sim_world); recorder on $(placed_on recorder); agents on $(placed_on agents)"
    [ "$(placed_on sim_world | awk '{print $2}')" = "qsk$DOMAIN-h1" ] || fail "sim_world is not on the manager"
    placed_on agents | grep -q "h1" && fail "an agent runs on the manager"
    expect_paper_time "three-engine stack (agents on two workers), lockstep paper_delta"
    ;;
  restart)
    deploy --clock realtime --agents-on 'node.role == worker'
    wait_running 6
    echo "deploy to all 6 tasks running on 3 engines: $(elapsed "$t_deploy" "$(now)") s"
    echo "placement: agents on $(placed_on agents)"
    sim_time() { tail -n 1 "$RUNS/attempt-1/states.csv" 2>/dev/null | cut -d, -f1 | grep -E '^[0-9.]+$' || echo 0; }
    for _ in $(seq 900); do awk "BEGIN{exit !($(sim_time) >= 15)}" && break; sleep 0.1; done
    awk "BEGIN{exit !($(sim_time) >= 15)}" || fail "the swarm did not reach t = 15 s within 90 s"
    # Agent 2: its container (on a worker) is killed; the engine starts a new task for slot 2.
    node=$(on_engine 1 service ps "${STACK}_agents" --filter name="${STACK}_agents.2" --filter desired-state=running --format '{{.Node}}')
    i=${node##*-h}
    cid=$(on_engine "$i" ps -q --filter "label=com.docker.swarm.task.name" --filter "name=${STACK}_agents.2.")
    [ -n "$cid" ] || fail "no container of ${STACK}_agents.2 on $node"
    t_kill_sim=$(sim_time); t_kill=$(now)
    on_engine "$i" kill "$cid" >/dev/null || fail "docker kill of agent 2's container"
    for _ in $(seq 300); do
      [ "$(on_engine 1 service ps "${STACK}_agents" --filter name="${STACK}_agents.2" --filter desired-state=running --format '{{.CurrentState}}' | grep -c '^Running')" = 1 ] \
        && [ -z "$(on_engine "$i" ps -q --filter id="$cid")" ] && break
      sleep 0.1
    done
    t_running=$(now)
    echo "agent 2 killed on $node at t = $t_kill_sim s; the engine had a new task running $(elapsed "$t_kill" "$t_running") s later, on $(on_engine 1 service ps "${STACK}_agents" --filter name="${STACK}_agents.2" --filter desired-state=running --format '{{.Node}}')"
    # The recorder: killed once the agent is back; the engine starts attempt-2.
    sleep 5
    rcid=$(on_engine 1 ps -q --filter "name=${STACK}_recorder.1.")
    t_rkill=$(now); on_engine 1 kill "$rcid" >/dev/null || fail "docker kill of the recorder"
    for _ in $(seq 300); do [ -d "$RUNS/attempt-2" ] && break; sleep 0.1; done
    [ -d "$RUNS/attempt-2" ] || fail "no attempt-2 after the recorder was killed"
    echo "recorder killed; attempt-2 recording $(elapsed "$t_rkill" "$(now)") s later"
    wait_recorder 300
    copy_runs
    grep -q 'attempt-1 ended without summary.json' "$RUNS/attempts.log" || fail "attempts.log does not say attempt-1 was killed"
    EV="$RUNS/attempt-1/events.csv"
    t_enter=$(awk -F, -v d="$t_kill_sim" '$2=="failsafe_enter" && $3==2 && $1>=d {print $1; exit}' "$EV")
    t_exit=$(awk -F, -v d="$t_kill_sim" '$2=="failsafe_exit" && $3==2 && $1>=d {print $1; exit}' "$EV" "$RUNS/attempt-2/events.csv")
    [ -n "$t_enter" ] || fail "vehicle 2 never entered failsafe after its agent was killed"
    [ -n "$t_exit" ] || fail "vehicle 2 never left failsafe: the restarted agent did not rejoin"
    others=$(awk -F, -v d="$t_kill_sim" -v x="$t_exit" '$2=="failsafe_enter" && $3!=2 && $1>=d && $1<=x' "$EV" | wc -l)
    [ "$others" -eq 0 ] || fail "vehicles 1 or 3 entered failsafe while agent 2 was gone"
    grep -q '"settled": true' "$SUMMARY" || fail "attempt-2's summary does not say settled"
    grep -q '"collisions": 0' "$SUMMARY" || fail "collisions"
    awk -v k="$t_kill_sim" -v e="$t_enter" -v x="$t_exit" 'BEGIN{
      printf "PASS: kill at t = %.2f s; vehicle 2 failsafe %.2f s later; rejoined (failsafe exit) %.2f s after the kill\n", k, e-k, x-k }'
    cat "$RUNS/attempts.log"
    echo "attempt-2 settled at $(settled_at "$SUMMARY") s (simulated time of the run)"
    ;;
  drain)
    deploy --clock realtime --agents-on 'node.role == worker'
    wait_running 6
    sim_time() { tail -n 1 "$RUNS/attempt-1/states.csv" 2>/dev/null | cut -d, -f1 | grep -E '^[0-9.]+$' || echo 0; }
    for _ in $(seq 900); do awk "BEGIN{exit !($(sim_time) >= 15)}" && break; sleep 0.1; done
    node=$(placed_on agents | awk '$1 == 2 {print $2}')
    [ -n "$node" ] || node=$(placed_on agents | awk '{print $2}')
    moved=$(on_engine 1 service ps "${STACK}_agents" --filter desired-state=running --filter node="$node" --format '{{.Name}}' | sed 's/.*\.//' | paste -sd' ')
    t_drain_sim=$(sim_time); t_drain=$(now)
    on_engine 1 node update --availability drain "$node" >/dev/null || fail "docker node update --availability drain $node"
    for _ in $(seq 600); do
      [ "$(on_engine 1 service ps "${STACK}_agents" --filter desired-state=running --format '{{.Node}} {{.CurrentState}}' | grep -v "^$node " | grep -c ' Running')" = 3 ] && break
      sleep 0.1
    done
    echo "drained $node (slots $moved) at t = $t_drain_sim s; all three agents running elsewhere $(elapsed "$t_drain" "$(now)") s later: $(placed_on agents)"
    wait_recorder 300
    copy_runs
    on_engine 1 node update --availability active "$node" >/dev/null
    EV="$RUNS/attempt-1/events.csv"
    for slot in $moved; do   # slot k flies vehicle k in paper_delta (ids 1 2 3, one per replica)
      t_enter=$(awk -F, -v d="$t_drain_sim" -v id="$slot" '$2=="failsafe_enter" && $3==id && $1>=d {print $1; exit}' "$EV")
      [ -n "$t_enter" ] || { echo "vehicle $slot: its agent moved within the command timeout (no failsafe)"; continue; }
      t_exit=$(awk -F, -v d="$t_drain_sim" -v id="$slot" '$2=="failsafe_exit" && $3==id && $1>=d {print $1; exit}' "$EV")
      [ -n "$t_exit" ] || fail "vehicle $slot never left failsafe after its agent moved"
      awk -v d="$t_drain_sim" -v x="$t_exit" -v id="$slot" 'BEGIN{printf "vehicle %s: failsafe exit (rejoined) %.2f s after the drain\n", id, x-d}'
    done
    grep -q '"settled": true' "$SUMMARY" || fail "not settled after the drain"
    echo "PASS: drained node's agents moved and rejoined; settled at $(settled_at "$SUMMARY") s"
    ;;
  lockstep_kill)
    # Mid-run: states.csv past ~300 kB is t = 8 s. Lockstep flies paper_delta at ~20x real
    # time here, faster than a docker kill's round trip, so the container's init (its PID 1)
    # gets the SIGKILL from this shell: the engine sees the container die (exit 137) alike.
    kill_agent_2_mid_run() {
      wait_running 6
      local cid pid
      # (A task started before the Discovery Server's name resolves exits 2 and is
      # replaced: take the container that runs now, and its pid.)
      for _ in $(seq 60); do
        cid=$(on_engine 1 ps -q --filter "name=${STACK}_agents.2.")
        pid=$([ -n "$cid" ] && on_engine 1 inspect -f '{{.State.Pid}}' "$cid" 2>/dev/null)
        [ -n "$pid" ] && [ "$pid" != 0 ] && break
        sleep 0.5
      done
      [ -n "$pid" ] && [ "$pid" != 0 ] || fail "no running container of agent 2"
      for _ in $(seq 1200); do [ "$(stat -c %s "$RUNS/attempt-1/states.csv" 2>/dev/null || echo 0)" -gt 300000 ] && break; sleep 0.05; done
      kill -KILL "$pid" || fail "kill -9 of agent 2's container (pid $pid)"
      wait_recorder 400
      sim_log=$(on_engine 1 service logs --raw "${STACK}_sim_world" 2>&1)
      [ "$(on_engine 1 service ps "${STACK}_agents" --filter name="${STACK}_agents.2" --format '{{.ID}}' | wc -l)" -ge 2 ] \
        || fail "the engine did not replace agent 2's task"
    }
    # 1. An --answer-timeout (60 s) that outlasts the engine's restart (5-19 s here, beside
    #    the default 10 s): the simulator waits for the replacement, which answers the same
    #    tick; the run is the reference run.
    deploy --answer-timeout 60
    kill_agent_2_mid_run
    echo "$sim_log" | grep -q 'agent 2 did not answer' && fail "agent 2 was declared lost: its replacement took longer than --answer-timeout 60"
    t=$(settled_at "$SUMMARY")
    [ "$t" = "$PAPER_SETTLED_AT" ] || fail "killed and replaced within the answer timeout, the run settled at $t s, not $PAPER_SETTLED_AT s"
    echo "PASS: lockstep, agent 2 killed mid-run and replaced by the engine within --answer-timeout: the simulator waited; settled at $t s, the reference"
    echo "$sim_log" | grep -E 't= *(10|20|30)[.]00 /' | cut -c1-100
    cp -r "$RUNS" "$OUT/runs_waited"
    on_engine 1 stack rm "$STACK" >/dev/null
    for _ in $(seq 120); do [ -z "$(on_engine 1 ps -aq --filter label=com.docker.stack.namespace="$STACK")" ] && break; sleep 0.5; done
    # 2. --answer-timeout 1, shorter than the restart: lost, flown on without, rejoined.
    #    Without the agent the simulator flies on at ~45x real time, and the engine's
    #    replacement took 12-19 s to start here: 3000 s of simulated time (~70 s wall)
    #    leave it the time to rejoin. The simulator's end, not the recorder's, ends this part.
    deploy --answer-timeout 1 --duration 3000
    kill_agent_2_mid_run
    for _ in $(seq 300); do
      on_engine 1 service ps "${STACK}_sim_world" --format '{{.CurrentState}}' | grep -q '^Complete' && break
      sleep 1
    done
    sim_log=$(on_engine 1 service logs --raw "${STACK}_sim_world" 2>&1)
    copy_runs
    lost=$(echo "$sim_log" | grep -m1 'agent 2 did not answer') || fail "sim_world never declared agent 2 lost"
    rejoined=$(echo "$sim_log" | grep -m1 'agent 2 answered again') || fail "the replacement agent 2 never answered: no rejoin"
    grep -q '"collisions": 0' "$SUMMARY" || fail "collisions"
    echo "$lost"; echo "$rejoined"
    echo "PASS: lockstep, --answer-timeout 1: agent 2 lost, the run flew on without it, the replacement rejoined; $(grep -o '"settled": [a-z]*' "$SUMMARY"), settled_at $(settled_at "$SUMMARY") s"
    ;;
esac
cleanup_stack
exit 0
