#!/usr/bin/env bash
# Discovery time and traffic of N participants, multicast simple discovery vs
# a Fast DDS Discovery Server, over a real Linux bridge: 5 "hosts" (network
# namespaces; each probe with its own IPC namespace and /dev/shm), the
# participants spread round-robin over hosts 1-4, the server on host 5.
# Each participant is a bench/discovery_probe configured exactly like the
# swarm's processes (--transport lan); discovery is done when every probe has
# matched every other's writer and reader (full mesh of N^2 endpoint pairs).
# Needs root. Writes a table (markdown) to stdout and CSV to --csv FILE; the
# 1-minute load average when each run starts is in both (the machine's other
# work inflates the times; the packet and byte counts much less).
#
#   deploy/measure_discovery.sh [--counts 10,30,60] [--repeat 1] [--build-dir build] [--csv FILE] [--domain 230]
#
# --shape star: the swarm's own shape instead of a full mesh. One hub
# (--role sim_world, as the simulator) and N-1 leaves (--role leaf, as agent
# processes), each leaf done when it matched the hub, the hub when it matched
# every leaf; run twice, with every probe --role open (the discovery every
# process had before roles: announcements to every participant id of the host,
# or multicast heard by all) and with the roles. --transport local: every
# probe in one network namespace on 127.0.0.1 (what run_swarm.sh does; at
# most 115 leaves per host), packets counted on its loopback; lan: the hub on
# host 1, the leaves round-robin on hosts 2-5 with multicast discovery (or
# --peers HUB with --peers), packets counted on the bridge and every host's
# loopback. After the idle window one leaf is killed and restarted: the
# rejoin time is its time to match the hub again. At the end every probe logs
# whom it discovered: the table gives the most participants one leaf discovered.
#
#   deploy/measure_discovery.sh --shape star --transport local --counts 10,30,100
#   deploy/measure_discovery.sh --shape star --transport lan --counts 250
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # ROOT, BUILD, die, need_value, show_usage
swarm_script measure_discovery
COUNTS=10,30,60; REPEAT=1; CSV=""; DOMAIN=230; IDLE=10; SHAPE=mesh; TRANSPORT=lan; PEERS=""; MODES="open star"
while [ $# -gt 0 ]; do
  case "$1" in
    --shape) need_value "$@"; SHAPE="$2"; shift 2;;
    --transport) need_value "$@"; TRANSPORT="$2"; shift 2;;
    --peers) PEERS=1; shift;;
    --modes) need_value "$@"; MODES="${2//,/ }"; shift 2;;
    --counts) need_value "$@"; COUNTS="$2"; shift 2;;
    --repeat) need_value "$@"; REPEAT="$2"; shift 2;;
    --build-dir) need_value "$@"; BUILD="$2"; shift 2;;
    --csv) need_value "$@"; CSV="$2"; shift 2;;
    --domain) need_value "$@"; DOMAIN="$2"; shift 2;;
    --idle) need_value "$@"; IDLE="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
case "$SHAPE" in mesh|star) ;; *) die "--shape is mesh or star";; esac
case "$TRANSPORT" in local|lan) ;; *) die "--transport is local or lan";; esac
PROBE="$BUILD/bench/discovery_probe"
[ -x "$PROBE" ] || die "$PROBE not found (cmake --build build --target discovery_probe)"
DS=$(command -v fast-discovery-server) || die "fast-discovery-server not found (apt-get install fastdds-tools)"
. "$ROOT/deploy/netns_lib.sh"
netns_require
WORK=$(mktemp -d)
echo "mode,participants,run,discovery_wall_ms,slowest_probe_ms,median_probe_ms,packets,bytes,idle_packets_per_s,idle_bytes_per_s,load_average" > "$WORK/results.csv"

one_run() {  # MODE N RUN
  local mode="$1" n="$2" run="$3" extra=() i
  netns_setup "qsd$DOMAIN" 5
  if [ "$mode" = server ]; then
    netns_spawn h5 "$WORK/ds.log" "$DS" -i 0 -l "$(netns_ip 5)" -p 11811
    extra=(--discovery-server "$(netns_ip 5):11811")
    sleep 1
  fi
  local load; load=$(cut -d' ' -f1 /proc/loadavg)
  read -r p0 b0 < <(netns_bridge_traffic)
  local t0; t0=$(date +%s%N)
  for i in $(seq 1 "$n"); do
    netns_spawn "h$(( (i - 1) % 4 + 1 ))" "$WORK/probe_$i.log" "$PROBE" --expect "$n" --domain "$DOMAIN" --transport lan "${extra[@]}" --timeout 120
  done
  local done_=0
  for _ in $(seq 1300); do
    done_=$(grep -l "^matched" "$WORK"/probe_*.log 2>/dev/null | wc -l)
    [ "$done_" -ge "$n" ] && break
    grep -q "^timeout" "$WORK"/probe_*.log 2>/dev/null && break
    sleep 0.1
  done
  local t1; t1=$(date +%s%N)
  read -r p1 b1 < <(netns_bridge_traffic)
  sleep "$IDLE"
  read -r p2 b2 < <(netns_bridge_traffic)
  if [ "$done_" -lt "$n" ]; then
    echo "measure_discovery: $mode N=$n: only $done_ of $n probes matched everyone" >&2
    netns_cleanup; rm -f "$WORK"/probe_*.log; return
  fi
  local stats; stats=$(grep -h "^matched" "$WORK"/probe_*.log | awk '{print $6}' | sort -n | awk '{a[NR]=$1} END{printf "%.0f %.0f", a[NR], a[int((NR+1)/2)]}')
  echo "$mode,$n,$run,$(( (t1 - t0) / 1000000 )),${stats% *},${stats#* },$((p1 - p0)),$((b1 - b0)),$(( (p2 - p1) / IDLE )),$(( (b2 - b1) / IDLE )),$load" >> "$WORK/results.csv"
  netns_cleanup
  rm -f "$WORK"/probe_*.log "$WORK/ds.log"
}

# Packets and bytes: the bridge (lan) plus every host's loopback.
traffic() {
  local packets=0 bytes=0 p b i
  if [ "$TRANSPORT" = lan ]; then read -r packets bytes < <(netns_bridge_traffic); fi
  for i in $(seq 1 "$NETNS_HOSTS"); do
    read -r p b < <(ip netns exec "$NETNS_PREFIX-h$i" cat /sys/class/net/lo/statistics/rx_packets /sys/class/net/lo/statistics/rx_bytes | paste -sd' ')
    packets=$((packets + p)); bytes=$((bytes + b))
  done
  echo "$packets $bytes"
}

now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

# One star run: MODE (open: every probe --role open; star: hub and leaves) N RUN.
star_run() {
  local mode="$1" n="$2" run="$3" hosts=1 hub_role=open leaf_role=open i host extra=()
  [ "$TRANSPORT" = lan ] && hosts=5
  [ "$mode" = star ] && { hub_role=sim_world; leaf_role=leaf; }
  netns_setup "qsd$DOMAIN" "$hosts"
  if [ "$TRANSPORT" = lan ]; then
    extra=(--transport lan)
    [ -n "$PEERS" ] && extra+=(--peers "$(netns_ip 1)")
  else
    extra=(--transport local)
  fi
  local load; load=$(cut -d' ' -f1 /proc/loadavg)
  netns_spawn_shared h1 "$WORK/hub.log" "$PROBE" --role "$hub_role" --expect "$n" --domain "$DOMAIN" "${extra[@]}" --timeout 300
  local hub_pid=$NETNS_LAST_PID
  sleep 1
  read -r p0 b0 < <(traffic)
  local t0; t0=$(now_ms)
  declare -A leaf_pid=()
  for i in $(seq 2 "$n"); do
    host=h1; [ "$TRANSPORT" = lan ] && host="h$(( (i - 2) % 4 + 2 ))"
    netns_spawn_shared "$host" "$WORK/leaf_$i.log" "$PROBE" --role "$leaf_role" --expect 2 --domain "$DOMAIN" "${extra[@]}" --timeout 300
    leaf_pid[$i]=$NETNS_LAST_PID
  done
  local t_hub="" t_all="" deadline=$((SECONDS + 300))
  while [ $SECONDS -lt $deadline ]; do  # wall time: a loaded machine slows the greps too
    [ -z "$t_hub" ] && grep -q "^matched" "$WORK/hub.log" && t_hub=$(( $(now_ms) - t0 ))
    if [ -z "$t_all" ] && [ "$(grep -l "^matched" "$WORK"/leaf_*.log 2>/dev/null | wc -l)" -ge $((n - 1)) ]; then t_all=$(( $(now_ms) - t0 )); fi
    [ -n "$t_hub" ] && [ -n "$t_all" ] && break
    sleep 0.1
  done
  read -r p1 b1 < <(traffic)
  if [ -z "$t_hub" ] || [ -z "$t_all" ]; then
    echo "measure_discovery: star $mode N=$n: not all matched within 300 s (hub: ${t_hub:-no})" >&2
    netns_cleanup; rm -f "$WORK"/leaf_*.log "$WORK/hub.log"; return
  fi
  sleep "$IDLE"
  read -r p2 b2 < <(traffic)
  local slowest; slowest=$(grep -h "^matched" "$WORK"/leaf_*.log | awk '{print $6}' | sort -n | tail -1)
  # Rejoin: the last leaf killed, restarted on its host; its own time to match the hub.
  kill -KILL "${leaf_pid[$n]}" 2>/dev/null; sleep 1
  host=h1; [ "$TRANSPORT" = lan ] && host="h$(( (n - 2) % 4 + 2 ))"
  netns_spawn_shared "$host" "$WORK/rejoin.log" "$PROBE" --role "$leaf_role" --expect 2 --domain "$DOMAIN" "${extra[@]}" --timeout 60
  local rejoin=""
  deadline=$((SECONDS + 70))
  while [ $SECONDS -lt $deadline ]; do grep -q "^matched" "$WORK/rejoin.log" && { rejoin=$(awk '/^matched/{print $6}' "$WORK/rejoin.log"); break; }; sleep 0.1; done
  netns_cleanup  # SIGTERM: each probe logs whom it discovered
  local most; most=$(cat "$WORK"/leaf_*.log | grep -o "discovered [0-9]* participant" | awk '{print $2}' | sort -n | tail -1)
  echo "$TRANSPORT,$mode,$n,$run,$t_hub,$t_all,$slowest,$((p1 - p0)),$((b1 - b0)),$(( (p2 - p1) / IDLE )),$(( (b2 - b1) / IDLE )),${most:-?},${rejoin:-none},$load" >> "$WORK/star.csv"
  rm -f "$WORK"/leaf_*.log "$WORK/hub.log" "$WORK/rejoin.log"
}

if [ "$SHAPE" = star ]; then
  echo "transport,discovery,processes,run,hub_matched_all_ms,all_leaves_matched_ms,slowest_leaf_ms,packets_until_matched,bytes_until_matched,idle_packets_per_s,idle_bytes_per_s,most_discovered_by_a_leaf,rejoin_ms,load_average" > "$WORK/star.csv"
  for n in ${COUNTS//,/ }; do
    for r in $(seq 1 "$REPEAT"); do
      for mode in $MODES; do
        echo "measure_discovery: star, $TRANSPORT, $mode discovery, $n processes, run $r" >&2
        star_run "$mode" "$n" "$r"
      done
    done
  done
  [ -n "$CSV" ] && cp "$WORK/star.csv" "$CSV"
  echo "| transport | discovery | processes | hub matched all (ms) | all leaves matched (ms) | slowest leaf (ms) | packets until matched | idle packets/s | idle bytes/s | most participants a leaf discovered | rejoin (ms) | load average |"
  echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  tail -n +2 "$WORK/star.csv" | awk -F, '{printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, ($2=="open"?"open (before)":"star (roles)"), $3, $5, $6, $7, $8, $10, $11, $12, $13, $14}'
  rm -rf "$WORK"
  exit 0
fi

for n in ${COUNTS//,/ }; do
  for r in $(seq 1 "$REPEAT"); do
    for mode in simple server; do
      echo "measure_discovery: $mode discovery, $n participants, run $r" >&2
      one_run "$mode" "$n" "$r"
    done
  done
done
[ -n "$CSV" ] && cp "$WORK/results.csv" "$CSV"
echo "| discovery | participants | all matched (wall, ms) | slowest probe (ms) | median probe (ms) | packets until matched | bytes until matched | idle packets/s | idle bytes/s | load average |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
tail -n +2 "$WORK/results.csv" | awk -F, '{printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", ($1=="simple"?"multicast (simple)":"discovery server"), $2, $4, $5, $6, $7, $8, $9, $10, $11}'
rm -rf "$WORK"
