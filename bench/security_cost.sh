#!/usr/bin/env bash
# The cost of DDS Security (docs/security.md), security off / signed (GMAC) /
# encrypted (AES-GCM) in one run, interleaved so the machine's other work
# hits all three alike:
#   lockstep   paper_delta and grid_10 via deploy/run_swarm.sh --clock lockstep:
#              speed (simulated s per wall s), median of --repeat runs
#   realtime   paper_delta at 100 Hz: sense-to-actuate latency p50 / p99
#              (sim_world's state stamp -> the command answering it)
#   discovery  N bench/discovery_probe processes (N = 3, 30) on 127.0.0.1:
#              wall time until the slowest has matched every other's writer
#              and reader (authentication handshakes included when secured)
# Writes a markdown table to stdout (and CSV to --csv FILE), with the
# 1-minute load average when each run started.
#
#   bench/security_cost.sh [--repeat 3] [--domain 194] [--csv FILE] [--build-dir build]
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../deploy/lib.sh"
swarm_script security_cost
REPEAT=3; DOMAIN=194; CSV=""; DURATION_LOCKSTEP=60; DURATION_REALTIME=30
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) need_value "$@"; REPEAT="$2"; shift 2;;
    --domain) need_value "$@"; DOMAIN="$2"; shift 2;;
    --csv) need_value "$@"; CSV="$2"; shift 2;;
    --build-dir) need_value "$@"; BUILD="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
require_exes sim_world/sim_world agents/agent ground_station/ground_station bench/discovery_probe
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
for level in sign encrypt; do
  "$ROOT/deploy/make_pki.sh" "$ROOT/deploy/scenarios/grid_10.yaml" "$WORK/pki_$level" --level "$level" --probes 30 > /dev/null ||
    fail "make_pki.sh failed"
done
LEVELS=(off sign encrypt)
sec_of() { [ "$1" = off ] || echo "$WORK/pki_$1"; }
load() { cut -d' ' -f1 /proc/loadavg; }
RESULTS="$WORK/results.csv"
echo "measure,scenario,level,run,value,unit,load_average" > "$RESULTS"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

fly() {  # scenario level run clock duration -> run dir
  local scenario="$1" level="$2" run="$3" clock="$4" duration="$5" sec dir
  sec="$(sec_of "$level")"
  dir="$WORK/runs/$(basename "$scenario" .yaml)-$clock-$level-$run"
  "$ROOT/deploy/run_swarm.sh" "$ROOT/deploy/scenarios/$scenario" --clock "$clock" --duration "$duration" --quiet \
    --domain "$DOMAIN" --run-dir "$dir" ${sec:+--security "$sec"} > "$WORK/fly.log" 2>&1 ||
    { cat "$WORK/fly.log" >&2; fail "run_swarm $scenario $clock $level failed"; }
  echo "$dir"
}

for ((r = 1; r <= REPEAT; r++)); do
  for scenario in paper_delta.yaml grid_10.yaml; do
    for level in "${LEVELS[@]}"; do
      l="$(load)"
      dir="$(fly "$scenario" "$level" "$r" lockstep "$DURATION_LOCKSTEP")"
      speed="$(json "$dir/sim_stats.json" "d['sim_time_s'] / d['wall_time_s']")"
      echo "lockstep_speed,${scenario%.yaml},$level,$r,$speed,x real time,$l" >> "$RESULTS"
    done
  done
  for level in "${LEVELS[@]}"; do
    l="$(load)"
    dir="$(fly paper_delta.yaml "$level" "$r" realtime "$DURATION_REALTIME")"
    p50="$(json "$dir/sim_stats.json" "d['latency_ms']['p50']")"
    p99="$(json "$dir/sim_stats.json" "d['latency_ms']['p99']")"
    echo "latency_p50,paper_delta,$level,$r,$p50,ms,$l" >> "$RESULTS"
    echo "latency_p99,paper_delta,$level,$r,$p99,ms,$l" >> "$RESULTS"
  done
  for n in 3 30; do
    for level in "${LEVELS[@]}"; do
      sec="$(sec_of "$level")"
      l="$(load)"
      pids=()
      for ((i = 1; i <= n; i++)); do
        "$BUILD/bench/discovery_probe" --expect "$n" --transport udp --domain "$DOMAIN" --timeout 300 \
          ${sec:+--security "$sec/probe_$i"} > "$WORK/probe_$i.out" 2> "$WORK/probe_$i.err" &
        pids+=($!)
      done
      start=$(date +%s.%N)
      # Done when every probe printed its "matched" line (or gave up).
      for _ in $(seq 3000); do
        done_n=$(cat "$WORK"/probe_*.out 2>/dev/null | grep -c -E '^(matched|timeout)')
        [ "$done_n" -ge "$n" ] && break
        sleep 0.1
      done
      wall_ms=$(python3 -c "import sys,time; print(round((time.time() - float(sys.argv[1])) * 1e3))" "$start")
      slowest=$(cat "$WORK"/probe_*.out | sed -n 's/^matched .* after \([0-9.]*\) ms$/\1/p' | sort -g | tail -1)
      timeouts=$(cat "$WORK"/probe_*.out | grep -c '^timeout')
      stop_pids 5 "${pids[@]}"
      for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
      rm -f "$WORK"/probe_*.out "$WORK"/probe_*.err
      [ "$timeouts" -eq 0 ] || warn "$timeouts of $n probes timed out ($level)"
      echo "discovery_slowest,probes_$n,$level,$r,${slowest:-nan},ms,$l" >> "$RESULTS"
    done
  done
done

[ -n "$CSV" ] && cp "$RESULTS" "$CSV"
python3 - "$RESULTS" "$REPEAT" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
levels = ["off", "sign", "encrypt"]
keys = []
for r in rows:
    k = (r["measure"], r["scenario"], r["unit"])
    if k not in keys: keys.append(k)
names = {"lockstep_speed": "lockstep speed", "latency_p50": "realtime sense-to-actuate p50",
         "latency_p99": "realtime sense-to-actuate p99", "discovery_slowest": "discovery, slowest probe"}
print(f"median of {sys.argv[2]} interleaved runs; load average (1 min) at the runs' starts: "
      f"{min(float(r['load_average']) for r in rows):.2f} - {max(float(r['load_average']) for r in rows):.2f}\n")
print("| measure | scenario | " + " | ".join(levels) + " |")
print("|---|---|" + "---|" * len(levels))
for m, s, unit in keys:
    cells = []
    for lv in levels:
        v = [float(r["value"]) for r in rows if (r["measure"], r["scenario"], r["level"]) == (m, s, lv) and r["value"] != "nan"]
        cells.append(f"{statistics.median(v):.3g} {unit}" if v else "-")
    print(f"| {names.get(m, m)} | {s} | " + " | ".join(cells) + " |")
PY
