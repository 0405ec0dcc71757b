#!/usr/bin/env bash
# Flies a scenario across a grid of network delay x drop rate (the fault layer
# of dds/fault_injection.hpp, the same spec on the states sim_world sends and
# on the commands every agent sends) and tabulates how the formation copes:
# settle time, final formation error, goal error, minimum separation,
# collisions. One deploy/run_swarm.sh run per cell; writes
#   OUT/sweep.csv, OUT/sweep.md, OUT/sweep_<metric>.png, OUT/cells/<cell>/ (each run directory)
# A cell FAILED when a collision happened or the formation did not settle
# (the scenario's run.settle_tolerance_m held for run.settle_hold_s) by the end.
set -uo pipefail

usage() {
  cat <<'TXT'
usage: deploy/robustness_sweep.sh SCENARIO.yaml [options]

  --delays LIST         one-way delays in ms (default 0,20,50,100,200)
  --drops LIST          drop probabilities (default 0,0.1,0.3,0.5)
  --clock realtime|lockstep
                        default realtime: delay is in the control loop. In
                        lockstep delay only slows the wall clock (the simulator
                        waits for every answer and resends lost states), so a
                        lockstep sweep measures the protocol, not the law.
  --duration S          simulated seconds per cell (default 90; realtime: ~S wall seconds per cell)
  --seed N              fault RNG seed of every process (default 1)
  --quick               2 x 2 grid (delays 0,100; drops 0,0.3), 70 s per cell: ~5 minutes realtime
  --reuse               keep cells of OUT that already have a summary.json (delete a cell's
                        directory to fly it again), then tabulate the whole grid
  --out DIR             output directory (default runs/sweep-<scenario>-<date>-<time>)
  --domain N            DDS domain id (default 90)
  --build-dir DIR       where the executables are (default: build, or $SWARM_BUILD_DIR)
  -h, --help            this text

Cost: realtime cells take their duration in wall time; the default 5 x 4 grid
at 90 s is ~32 minutes. Every process of a faulted run uses --transport udp
(the fault layer needs a socket transport); the fault-free cell does too, so
cells differ only in the faults.
TXT
}

die() { echo "robustness_sweep: $*" >&2; exit 2; }

[ $# -ge 1 ] || { usage >&2; exit 2; }
case "$1" in -h|--help) usage; exit 0;; esac
SCENARIO="$1"; shift
[ -f "$SCENARIO" ] || die "scenario file '$SCENARIO' not found"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DELAYS="0,20,50,100,200"; DROPS="0,0.1,0.3,0.5"; CLOCK=realtime; DURATION=90; SEED=1; OUT=""; DOMAIN=90; REUSE=0
BUILD="${SWARM_BUILD_DIR:-$ROOT/build}"
while [ $# -gt 0 ]; do
  case "$1" in
    --delays) DELAYS="${2:-}"; shift 2;;
    --drops) DROPS="${2:-}"; shift 2;;
    --clock) CLOCK="${2:-}"; shift 2;;
    --duration) DURATION="${2:-}"; shift 2;;
    --seed) SEED="${2:-}"; shift 2;;
    --quick) DELAYS="0,100"; DROPS="0,0.3"; DURATION=70; shift;;
    --reuse) REUSE=1; shift;;
    --out) OUT="${2:-}"; shift 2;;
    --domain) DOMAIN="${2:-}"; shift 2;;
    --build-dir) BUILD="${2:-}"; shift 2;;
    -h|--help) usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
case "$CLOCK" in realtime|lockstep) ;; *) die "--clock must be realtime or lockstep";; esac
[[ "$DURATION" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--duration must be a number of seconds"
[[ "$SEED" =~ ^[0-9]+$ ]] || die "--seed must be a whole number"
IFS=, read -r -a DELAY_LIST <<< "$DELAYS"
IFS=, read -r -a DROP_LIST <<< "$DROPS"
for d in "${DELAY_LIST[@]}"; do [[ "$d" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "bad delay '$d' (ms)"; done
for p in "${DROP_LIST[@]}"; do
  [[ "$p" =~ ^(0|1|0?[.][0-9]+|1[.]0*)$ ]] || die "bad drop '$p' (a probability in [0, 1])"
done
command -v python3 >/dev/null || die "python3 not found (deploy/setup.sh installs it)"
command -v gnuplot >/dev/null || die "gnuplot not found (deploy/setup.sh installs gnuplot-nox)"
NAME="$(basename "$SCENARIO" .yaml)"
[ -n "$OUT" ] || OUT="runs/sweep-$NAME-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$OUT/cells" || die "cannot create $OUT"
OUT="$(cd "$OUT" && pwd)"

CHILD=""
trap 'echo "robustness_sweep: interrupted" >&2; [ -n "$CHILD" ] && kill -INT "$CHILD" 2>/dev/null; wait; exit 130' INT TERM

total=$(( ${#DELAY_LIST[@]} * ${#DROP_LIST[@]} )); n=0
echo "robustness_sweep: '$NAME', $CLOCK clock, ${#DELAY_LIST[@]} delays x ${#DROP_LIST[@]} drops, $DURATION s per cell -> $OUT"
for d in "${DELAY_LIST[@]}"; do
  for p in "${DROP_LIST[@]}"; do
    n=$((n + 1))
    cell="delay${d}_drop${p}"
    dir="$OUT/cells/$cell"
    if [ "$REUSE" -eq 1 ] && [ -f "$dir/summary.json" ]; then
      echo "robustness_sweep: [$n/$total] $cell: kept (--reuse)"
      continue
    fi
    rm -rf "$dir"
    spec="delay=$d,drop=$p,seed=$SEED"
    echo "robustness_sweep: [$n/$total] $spec"
    start=$(date +%s)
    bash "$ROOT/deploy/run_swarm.sh" "$SCENARIO" --clock "$CLOCK" --duration "$DURATION" --domain "$DOMAIN" \
      --transport udp --state-faults "$spec" --command-faults "$spec" --run-dir "$dir" --build-dir "$BUILD" --quiet \
      > "$OUT/cells/$cell.out" 2>&1 &
    CHILD=$!
    wait "$CHILD"; rc=$?
    CHILD=""
    echo "$rc" > "$dir/launcher_rc"
    echo "robustness_sweep:   launcher exit $rc after $(( $(date +%s) - start )) s"
  done
done

# Aggregate: sweep.csv, sweep.md, gnuplot data.
python3 - "$OUT" "$NAME" "$CLOCK" "$DURATION" "$DELAYS" "$DROPS" <<'PY'
import json, math, os, sys
out, name, clock, duration, delays, drops = sys.argv[1:7]
delays = delays.split(","); drops = drops.split(",")

def num(v):
    return float(v) if isinstance(v, (int, float)) and v is not None else float("nan")

rows = []
for xi, d in enumerate(delays):
    for yi, p in enumerate(drops):
        cell = os.path.join(out, "cells", f"delay{d}_drop{p}")
        row = {"delay_ms": d, "drop": p, "xi": xi, "yi": yi}
        try:
            s = json.load(open(os.path.join(cell, "summary.json")))
        except (OSError, ValueError):
            s = None
        try:
            stats = json.load(open(os.path.join(cell, "sim_stats.json")))
        except (OSError, ValueError):
            stats = {}
        if s is None:
            row.update(settled=False, settle=math.nan, max_error=math.nan, goal_error=math.nan,
                       min_separation=math.nan, collisions=-1, status="no summary (run failed)")
        else:
            settled = bool(s.get("settled"))
            collisions = int(s.get("collisions", 0))
            row.update(settled=settled, settle=num(s.get("settle_time_0.05_s")), max_error=num(s.get("max_pair_error_m")),
                       goal_error=num(s.get("goal_error_m")), min_separation=num(s.get("min_pair_separation_m")),
                       collisions=collisions)
            row["status"] = "collision" if collisions > 0 else ("ok" if settled else "not settled")
        lat = stats.get("latency_ms", {}).get("p50")
        row["latency"] = num(lat)
        row["failsafe"] = int(s.get("failsafe_events", 0)) if s else -1
        # Ticks the simulator started more than one period late: the machine
        # (not the network) stalled the run; a cell with many is suspect.
        row["late"] = int(stats.get("late_ticks", -1))
        row["failed"] = row["status"] != "ok"
        rows.append(row)

def f(v, digits=3):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}"

with open(os.path.join(out, "sweep.csv"), "w") as c:
    c.write("delay_ms,drop,settled,settle_time_0.05_s,final_max_error_m,goal_error_m,min_separation_m,collisions,status,"
            "latency_p50_ms,failsafe_events,late_ticks\n")
    for r in rows:
        c.write(f"{r['delay_ms']},{r['drop']},{str(r['settled']).lower()},{f(r['settle'], 2)},{f(r['max_error'], 4)},"
                f"{f(r['goal_error'], 4)},{f(r['min_separation'], 3)},{r['collisions']},{r['status']},{f(r['latency'], 1)},"
                f"{r['failsafe']},{r['late']}\n")

with open(os.path.join(out, "sweep.md"), "w") as m:
    m.write(f"# Robustness sweep: {name}, {clock} clock, {duration} s per cell\n\n")
    m.write("Same fault spec on the states (sim_world) and on every agent's commands. "
            "settle time: last time the max pair error exceeded 0.05 m. FAILED: collision, or not settled by the end. "
            "late ticks: simulator ticks started more than one period late (the machine, not the network, stalled the run).\n\n")
    m.write("| delay (ms) | drop | settled | settle time 0.05 (s) | final max error (m) | goal error (m) | min separation (m) | collisions | sense-to-actuate p50 (ms) | failsafe events | late ticks | status |\n")
    m.write("|---:|---:|:---:|---:|---:|---:|---:|---:|---:|---:|---:|:---|\n")
    for r in rows:
        status = r["status"] if not r["failed"] else f"**FAILED: {r['status']}**"
        m.write(f"| {r['delay_ms']} | {r['drop']} | {'yes' if r['settled'] else 'no'} | {f(r['settle'], 2)} | {f(r['max_error'], 4)} | "
                f"{f(r['goal_error'], 4)} | {f(r['min_separation'], 3)} | {r['collisions']} | {f(r['latency'], 1)} | "
                f"{r['failsafe']} | {r['late']} | {status} |\n")
    m.write("\nSettle time (s) by delay (columns) and drop (rows); FAILED cells marked ✗:\n\n")
    m.write("| drop \\ delay (ms) | " + " | ".join(delays) + " |\n|---|" + "---:|" * len(delays) + "\n")
    for yi, p in enumerate(drops):
        cells = []
        for xi, d in enumerate(delays):
            r = next(r for r in rows if r["xi"] == xi and r["yi"] == yi)
            cells.append((f(r["settle"], 1) or "-") + (" ✗" if r["failed"] else ""))
        m.write(f"| {p} | " + " | ".join(cells) + " |\n")

with open(os.path.join(out, "cells.dat"), "w") as g:
    g.write("# xi yi settle max_error min_separation failed status\n")
    for r in rows:
        def v(x): return "NaN" if math.isnan(x) else f"{x:.6g}"
        g.write(f"{r['xi']} {r['yi']} {v(r['settle'])} {v(r['max_error'])} {v(r['min_separation'])} "
                f"{1 if r['failed'] else 0} \"{r['status']}\"\n")
with open(os.path.join(out, "axes.gp"), "w") as a:
    a.write("set xtics (" + ", ".join(f'"{d}" {i}' for i, d in enumerate(delays)) + ")\n")
    a.write("set ytics (" + ", ".join(f'"{p}" {i}' for i, p in enumerate(drops)) + ")\n")
    a.write(f"set xrange [-0.5:{len(delays) - 0.5}]\nset yrange [-0.5:{len(drops) - 0.5}]\n")
    a.write(f"title_suffix = \"{name}, {clock}, {duration} s per cell\"\n")
PY
[ $? -eq 0 ] || die "aggregation failed"

# Heat maps: one per metric; failed cells crossed out and labelled.
plot_metric() {  # $1 column of cells.dat, $2 title, $3 unit, $4 output file, $5 palette, $6 extra gnuplot commands
  gnuplot <<GP
set terminal pngcairo size 900,620 font "sans,11" noenhanced
set output "$OUT/$4"
load "$OUT/axes.gp"
set title "$2 (" . title_suffix . ")"
set xlabel "one-way delay (ms), states and commands"
set ylabel "drop probability, states and commands"
set cblabel "$3"
set palette $5
${6:-}
set datafile missing "NaN"
unset key
set tics scale 0
plot "$OUT/cells.dat" using 1:2:$1 with image, \
     "" using 1:2:(column(6) > 0 ? 1 : NaN) with points pt 2 ps 5 lw 1 lc rgb "#404040", \
     "" using 1:2:(column($1) == column($1) ? sprintf("%.3g", column($1)) : "n/a") with labels font "sans,12" offset 0,1.6, \
     "" using 1:2:(column(6) > 0 ? "FAILED: " . stringcolumn(7) : "") with labels font "sans,10" offset 0,-1.6
GP
}
plot_metric 3 "Settle time, max pair error < 0.05 m" "s" sweep_settle_time.png "defined (0 '#1a9850', 0.5 '#fee08b', 1 '#d73027')"
plot_metric 4 "Final max pair error" "m (log scale)" sweep_final_error.png "defined (0 '#1a9850', 0.5 '#fee08b', 1 '#d73027')" \
  "set logscale cb"
plot_metric 5 "Minimum pair separation over the run" "m" sweep_min_separation.png "defined (0 '#d73027', 0.5 '#fee08b', 1 '#1a9850')"
echo "robustness_sweep: wrote $OUT/sweep.csv, $OUT/sweep.md, $OUT/sweep_{settle_time,final_error,min_separation}.png"
cat "$OUT/sweep.md"
