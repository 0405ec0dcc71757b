# Sourced by deploy/measure_discovery.sh and the deploy tests (tests/deploy/, tests/security/): "hosts" as
# network namespaces on one Linux bridge, each process in its own IPC and
# mount namespace with a private /dev/shm (what separate machines or
# containers without `ipc: host` are). Everything lives in namespaces this
# file creates: the bridge sits in its own namespace, so no packet reaches
# the machine's real interfaces.
#
#   netns_require                      exit 77 (ctest: skipped) with the reason, if impossible
#   netns_test_start NAME TAIL         a test script's start, from its arguments BUILD SRC DOMAIN
#                                      CASE: netns_require, then SCEN, OUT (fresh), SIM, AGENT, GS
#                                      and fail MESSAGE (the last TAIL lines of each log, exit 1)
#   netns_setup PREFIX N               hosts PREFIX-h1..hN at 10.201.0.1..N/24 on a bridge
#   netns_spawn HOST LOG CMD...        start CMD in HOST (private IPC and /dev/shm), in the background
#   netns_link_down HOST / netns_link_up HOST      cut / restore HOST's cable
#   netns_multicast_off HOST           no multicast on HOST's interface (and no multicast route)
#   netns_bridge_traffic               "packets bytes" received by the bridge from all hosts
#   netns_cleanup                      stop what netns_spawn started, delete the namespaces (EXIT trap)

NETNS_PREFIX=""; NETNS_HOSTS=0; NETNS_PIDS=()
NETNS_SUBNET="${NETNS_SUBNET:-10.201.0}"

netns_skip() { echo "SKIPPED: $*"; exit 77; }

netns_require() {
  [ "$(id -u)" -eq 0 ] || netns_skip "needs root for network namespaces (CI runs as root)"
  command -v ip >/dev/null || netns_skip "iproute2 ('ip') is not installed"
  command -v unshare >/dev/null || netns_skip "unshare (util-linux) is not installed"
  local probe="qsprobe$$"
  ip netns add "$probe" 2>/dev/null || netns_skip "cannot create a network namespace here (container without CAP_SYS_ADMIN?)"
  if ! ip netns exec "$probe" unshare --ipc --mount --propagation private true 2>/dev/null; then
    ip netns del "$probe"; netns_skip "cannot create IPC/mount namespaces here"
  fi
  if ! ip link add "${probe}a" type veth peer name "${probe}b" 2>/dev/null; then
    ip netns del "$probe"; netns_skip "cannot create veth pairs here"
  fi
  ip link del "${probe}a" 2>/dev/null; ip netns del "$probe"
}

netns_test_start() {
  NETNS_FAIL_TAIL="$2"
  netns_require
  SCEN="$SRC/deploy/scenarios/paper_delta.yaml"
  OUT="$BUILD/test_runs/$1_${CASE}-$$"; rm -rf "$OUT"; mkdir -p "$OUT"
  SIM="$BUILD/sim_world/sim_world"; AGENT="$BUILD/agents/agent"; GS="$BUILD/ground_station/ground_station"
  fail() { echo "FAIL: $*"; for f in "$OUT"/*.log; do echo "--- $f"; tail -n "$NETNS_FAIL_TAIL" "$f"; done; exit 1; }
}

netns_ip() { echo "$NETNS_SUBNET.$1"; }   # address of host i

netns_setup() {
  local sw="$1-sw"
  # Another run with the same prefix (the same test domain) would share these
  # hosts and cross-talk on its domain: refuse, and leave its namespaces alone.
  if ! ip netns add "$sw" 2>/dev/null; then
    echo "FAIL: network namespace $sw exists: another run with prefix $1 (the same DDS domain) is running, or a killed one left it (ip netns del $sw ...)"
    exit 1
  fi
  NETNS_PREFIX="$1"; NETNS_HOSTS="$2"
  trap netns_cleanup EXIT
  trap 'exit 130' INT TERM
  ip -n "$sw" link add br0 type bridge
  # No IGMP snooping: with no querier on the bridge it would drop multicast.
  ip -n "$sw" link set br0 type bridge mcast_snooping 0 2>/dev/null || true
  ip -n "$sw" link set br0 up
  ip -n "$sw" link set lo up
  for i in $(seq 1 "$NETNS_HOSTS"); do
    local ns="$NETNS_PREFIX-h$i"
    ip netns add "$ns"
    ip link add "qs$$h$i" type veth peer name "qs$$p$i"
    ip link set "qs$$h$i" netns "$ns" name eth0
    ip link set "qs$$p$i" netns "$sw" name "p$i"
    ip -n "$sw" link set "p$i" master br0 up
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "$(netns_ip "$i")/24" dev eth0
    ip -n "$ns" link set eth0 up
    # Multicast (SPDP to 239.255.0.1) needs a route; there is no default route.
    ip -n "$ns" route add 224.0.0.0/4 dev eth0
  done
}

netns_spawn() {
  local host="$1" log="$2"; shift 2
  ip netns exec "$NETNS_PREFIX-$host" unshare --ipc --mount --propagation private -- \
    sh -c 'mount -t tmpfs -o size=256m tmpfs /dev/shm && exec "$@"' sh "$@" > "$log" 2>&1 &
  NETNS_PIDS+=($!)
  NETNS_LAST_PID=$!
}

# Like netns_spawn, but several processes share HOST's /dev/shm: no private namespaces.
netns_spawn_shared() {
  local host="$1" log="$2"; shift 2
  ip netns exec "$NETNS_PREFIX-$host" "$@" > "$log" 2>&1 &
  NETNS_PIDS+=($!)
  NETNS_LAST_PID=$!
}

netns_link_down() { ip -n "$NETNS_PREFIX-$1" link set eth0 down; }
netns_link_up() {
  ip -n "$NETNS_PREFIX-$1" link set eth0 up
  ip -n "$NETNS_PREFIX-$1" route replace 224.0.0.0/4 dev eth0 2>/dev/null || true
}
netns_multicast_off() {
  ip -n "$NETNS_PREFIX-$1" link set eth0 multicast off
  ip -n "$NETNS_PREFIX-$1" route del 224.0.0.0/4 dev eth0 2>/dev/null || true
}

netns_bridge_traffic() {
  local sw="$NETNS_PREFIX-sw" packets=0 bytes=0 p b
  for i in $(seq 1 "$NETNS_HOSTS"); do
    read -r p b < <(ip netns exec "$sw" cat "/sys/class/net/p$i/statistics/rx_packets" "/sys/class/net/p$i/statistics/rx_bytes" | paste -sd' ')
    packets=$((packets + p)); bytes=$((bytes + b))
  done
  echo "$packets $bytes"
}

# Waits (up to $2 s) for process $1 (started by this shell) to exit; sets
# NETNS_RC to its exit code, or "timeout". Not in $(...): only the parent can wait.
netns_wait_pid() {
  local pid="$1" timeout="$2" t=0
  NETNS_RC=timeout
  while kill -0 "$pid" 2>/dev/null; do
    sleep 0.2; t=$((t + 1))
    [ $t -ge $((timeout * 5)) ] && return
  done
  wait "$pid"; NETNS_RC=$?
}

netns_cleanup() {
  local pid
  for pid in "${NETNS_PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for _ in $(seq 50); do
    local alive=0
    for pid in "${NETNS_PIDS[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break; sleep 0.1
  done
  for pid in "${NETNS_PIDS[@]}"; do kill -KILL "$pid" 2>/dev/null; done
  NETNS_PIDS=()
  [ -n "$NETNS_PREFIX" ] || return 0
  for i in $(seq 1 "$NETNS_HOSTS"); do ip netns del "$NETNS_PREFIX-h$i" 2>/dev/null; done
  ip netns del "$NETNS_PREFIX-sw" 2>/dev/null
  return 0
}
