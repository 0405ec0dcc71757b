# shellcheck shell=bash
# Sourced (deploy/container/swarm_engines.sh): a Docker swarm of several
# engines on this one machine, for the stack tests (tests/deploy/test_stack.sh).
# Each engine is a dockerd in its own network namespace (one of the project's
# emulated hosts, deploy/netns_lib.sh: 10.201.0.i on a bridge in its own
# namespace), with its own data root, exec root and socket; the iptables
# rules an engine would set stay in its namespace (here it sets none:
# --iptables=false). h1 is the manager, h2..hN workers joined over the bridge.
#
#   engines_require                 exit 77 (skipped) with the reason, if impossible
#   engines_up PREFIX N IMAGE       hosts PREFIX-h1..hN, an engine in each, the swarm, IMAGE loaded
#                                   into each engine from the machine's own daemon (skipped when
#                                   the engine already has that image id)
#   on_engine I DOCKER-ARGS...      the docker client against engine I (1 = the manager)
#   engine_data I                   engine I's data root (its volumes are under volumes/)
#   engines_down                    leave the swarm, stop the engines, delete the namespaces (EXIT trap)
#
# Data roots persist under $QUADSWARM_ENGINES (default /var/cache/quadswarm/engines/PREFIX-hI),
# so a later run reuses the loaded image; the swarm itself is made anew each time.

. "$(dirname "${BASH_SOURCE[0]}")/../netns_lib.sh"
ENGINES_ROOT="${QUADSWARM_ENGINES:-/var/cache/quadswarm/engines}"
ENGINES_N=0; ENGINES_PREFIX=""; ENGINE_PIDS=()
# Overlay subnets come from here (the default pool, 10.0.0.0/8, could hand out
# a subnet that collides with a real network of the machine).
ENGINES_ADDR_POOL="${QUADSWARM_ADDR_POOL:-10.210.0.0/16}"
DOCKER="${DOCKER:-$(command -v /usr/bin/docker || command -v docker || echo docker)}"

engines_require() {
  netns_require
  command -v dockerd >/dev/null || netns_skip "no dockerd (deploy/setup_deploy.sh installs docker.io)"
  command -v "$DOCKER" >/dev/null || netns_skip "no docker client (deploy/setup_deploy.sh installs docker.io)"
  timeout 20 "$DOCKER" info >/dev/null 2>&1 || netns_skip "no Docker daemon answers to take the image from (deploy/setup_deploy.sh starts one)"
}

engine_sock() { echo "/run/qs-engines/$ENGINES_PREFIX-h$1/docker.sock"; }
engine_data() { echo "$ENGINES_ROOT/$ENGINES_PREFIX-h$1"; }
on_engine() { local i="$1"; shift; DOCKER_HOST="unix://$(engine_sock "$i")" "$DOCKER" "$@"; }

engine_start() {  # I
  local i="$1" run="/run/qs-engines/$ENGINES_PREFIX-h$1"
  mkdir -p "$run" "$(engine_data "$i")"
  rm -f "$run/docker.sock" "$run/docker.pid"
  # Only the network namespace (`ip netns exec` would also mount a fresh /sys
  # for it, without the cgroup hierarchies dockerd needs), and a host name of
  # its own: the swarm's node name, which placement constraints can use.
  nsenter --net="/run/netns/$NETNS_PREFIX-h$i" unshare --uts sh -c 'hostname "$0" && exec "$@"' "$NETNS_PREFIX-h$i" \
    dockerd --data-root "$(engine_data "$i")" --exec-root "$run/exec" \
    --pidfile "$run/docker.pid" -H "unix://$run/docker.sock" --iptables=false --ip-masq=false \
    --cgroup-parent "qs-$ENGINES_PREFIX-h$i" > "$run/dockerd.log" 2>&1 &
  ENGINE_PIDS[$i]=$!
}

engine_wait() {  # I: up to 60 s for its API
  local i="$1"
  for _ in $(seq 120); do on_engine "$i" info >/dev/null 2>&1 && return 0; sleep 0.5; done
  echo "FAIL: engine h$i did not answer within 60 s; its log:"; tail -20 "/run/qs-engines/$ENGINES_PREFIX-h$i/dockerd.log"
  exit 1
}

engines_up() {  # PREFIX N IMAGE
  ENGINES_PREFIX="$1"; ENGINES_N="$2"; local image="$3" i id
  netns_setup "$ENGINES_PREFIX" "$ENGINES_N"
  trap engines_down EXIT
  for i in $(seq 1 "$ENGINES_N"); do engine_start "$i"; done
  for i in $(seq 1 "$ENGINES_N"); do
    engine_wait "$i"
    # A killed earlier run can leave its swarm state in the data root.
    [ "$(on_engine "$i" info -f '{{.Swarm.LocalNodeState}}')" = inactive ] || on_engine "$i" swarm leave --force >/dev/null
  done
  id="$("$DOCKER" image inspect -f '{{.Id}}' "$image")" || { echo "FAIL: no image $image in the machine's daemon"; exit 1; }
  for i in $(seq 1 "$ENGINES_N"); do
    [ "$(on_engine "$i" image inspect -f '{{.Id}}' "$image" 2>/dev/null)" = "$id" ] && continue
    "$DOCKER" save "$image" | on_engine "$i" load -q >/dev/null || { echo "FAIL: could not load $image into engine h$i"; exit 1; }
  done
  on_engine 1 swarm init --advertise-addr "$(netns_ip 1)" --listen-addr "$(netns_ip 1):2377" \
    --default-addr-pool "$ENGINES_ADDR_POOL" >/dev/null || { echo "FAIL: docker swarm init on h1"; exit 1; }
  local token; token="$(on_engine 1 swarm join-token -q worker)"
  for i in $(seq 2 "$ENGINES_N"); do
    on_engine "$i" swarm join --token "$token" --advertise-addr "$(netns_ip "$i")" "$(netns_ip 1):2377" >/dev/null \
      || { echo "FAIL: engine h$i could not join the swarm"; exit 1; }
  done
  for _ in $(seq 60); do
    [ "$(on_engine 1 node ls -q --filter role=worker | wc -l)" -ge $((ENGINES_N - 1)) ] && \
      ! on_engine 1 node ls --format '{{.Status}}' | grep -qv Ready && return 0
    sleep 0.5
  done
  echo "FAIL: not every engine is a Ready node:"; on_engine 1 node ls; exit 1
}

engines_down() {
  local i pid
  [ "$ENGINES_N" -gt 0 ] || { netns_cleanup; return 0; }
  for i in $(seq "$ENGINES_N" -1 1); do on_engine "$i" swarm leave --force >/dev/null 2>&1; done
  for i in $(seq 1 "$ENGINES_N"); do pid="${ENGINE_PIDS[$i]:-}"; [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null; done
  for _ in $(seq 300); do
    local alive=0
    for i in $(seq 1 "$ENGINES_N"); do pid="${ENGINE_PIDS[$i]:-}"; [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break; sleep 0.1
  done
  for i in $(seq 1 "$ENGINES_N"); do pid="${ENGINE_PIDS[$i]:-}"; [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null; done
  ENGINES_N=0
  netns_cleanup
}
