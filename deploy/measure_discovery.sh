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
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # ROOT, BUILD, die, need_value, show_usage
swarm_script measure_discovery
COUNTS=10,30,60; REPEAT=1; CSV=""; DOMAIN=230; IDLE=10
while [ $# -gt 0 ]; do
  case "$1" in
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
