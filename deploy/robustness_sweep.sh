#!/usr/bin/env bash
# Flies a scenario across a grid of one-way delay x drop rate, several seeds
# per cell, the same spec on the states the agents receive and on every
# agent's commands, and tabulates how the formation copes: settle time, final
# formation error, goal error, minimum separation, collisions (mean and worst
# over the seeds). Lockstep (default): the simulator applies the faults in
# simulated time (core/link_faults.hpp), deterministic from the seeds and as
# fast as the machine allows; realtime: the DDS fault transport on the wire.
# One deploy/run_swarm.sh run per cell and seed; writes
#   OUT/sweep.csv (one row per run), OUT/sweep_cells.csv (per cell), OUT/sweep.md,
#   OUT/sweep_<metric>.png, OUT/boundary.dat, OUT/cells/<cell>_seed<N>/ (each run directory)
# A run FAILED when a collision happened or the formation did not settle
# (the scenario's run.settle_tolerance_m held for run.settle_hold_s) by the end.
#
# usage: deploy/robustness_sweep.sh SCENARIO.yaml [options]
#
#   --delays LIST         one-way delays in ms (default 0,20,50,100,150,200)
#   --drops LIST          drop probabilities (default 0,0.1,0.3,0.5,0.7)
#   --clock lockstep|realtime
#                         default lockstep: the faults act in simulated time
#                         (deterministic from the seeds, minutes for the grid).
#                         realtime: on the wire (dds/fault_injection), each run
#                         takes its duration in wall time.
#   --seeds LIST          fault seeds, one run per seed and cell (default 1,2,3;
#                         realtime: 1)
#   --seed N              the same as --seeds N
#   --extra-spec ITEMS    appended to every spec, e.g. jitter=10 or burst=200@0.05
#   --duration S          simulated seconds per run (default 90)
#   --in-process          lockstep only: fly each run in one process (build/bench/inprocess_faults)
#                         with the same simulated-time model: the same trajectories as the
#                         processes (tests/integration/test_simulated_faults.cpp), ~20x faster
#   --jobs N              runs at a time, each on its own DDS domain from --domain on
#                         (default lockstep 2, realtime 1: realtime runs compete for the CPU)
#   --quick               2 x 2 grid (delays 0,100; drops 0,0.3), 70 s per run
#   --reuse               keep runs of OUT that already have a summary.json (delete a run's
#                         directory to fly it again), then tabulate the whole grid
#   --out DIR             output directory (default runs/sweep-<scenario>-<date>-<time>)
#   --domain N            DDS domain id (default 90)
#   --build-dir DIR       where the executables are (default: build, or $SWARM_BUILD_DIR)
#   -h, --help            this text
#
# Cost: lockstep, the default 6 x 5 grid x 3 seeds of paper_delta at 90 s is a
# few minutes; realtime cells take their duration in wall time each (6 x 5 x 90 s
# = 45 minutes for one seed). Realtime runs use --transport udp (the fault layer
# needs a socket transport), the fault-free cell too, so cells differ only in
# the faults; lockstep runs use the default local transport.
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # ROOT, BUILD, die, need_value
swarm_script robustness_sweep

[ $# -ge 1 ] || usage_error
help_if_asked "$@"
SCENARIO="$1"; shift
check_scenario_file "$SCENARIO"
DELAYS="0,20,50,100,150,200"; DROPS="0,0.1,0.3,0.5,0.7"; CLOCK=lockstep; DURATION=90; SEEDS=""; EXTRA=""; JOBS=""; IN_PROCESS=0; OUT=""; DOMAIN=90; REUSE=0
while [ $# -gt 0 ]; do
  case "$1" in
    --delays) need_value "$@"; DELAYS="$2"; shift 2;;
    --drops) need_value "$@"; DROPS="$2"; shift 2;;
    --clock) need_value "$@"; CLOCK="$2"; shift 2;;
    --duration) need_value "$@"; DURATION="$2"; shift 2;;
    --seed|--seeds) need_value "$@"; SEEDS="$2"; shift 2;;
    --extra-spec) need_value "$@"; EXTRA="$2"; shift 2;;
    --jobs) need_value "$@"; JOBS="$2"; shift 2;;
    --in-process) IN_PROCESS=1; shift;;
    --quick) DELAYS="0,100"; DROPS="0,0.3"; DURATION=70; shift;;
    --reuse) REUSE=1; shift;;
    --out) need_value "$@"; OUT="$2"; shift 2;;
    --domain) need_value "$@"; DOMAIN="$2"; shift 2;;
    --build-dir) need_value "$@"; BUILD="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
case "$CLOCK" in realtime|lockstep) ;; *) die "--clock must be realtime or lockstep";; esac
[[ "$DURATION" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--duration must be a number of seconds"
[ -n "$SEEDS" ] || { [ "$CLOCK" = lockstep ] && SEEDS="1,2,3" || SEEDS="1"; }
[[ "$SEEDS" =~ ^[0-9]+(,[0-9]+)*$ ]] || die "--seeds must be whole numbers separated by commas"
[[ -z "$JOBS" || "$JOBS" =~ ^[1-9][0-9]?$ ]] || die "--jobs must be 1..99"
[ "$IN_PROCESS" -eq 0 ] || [ "$CLOCK" = lockstep ] || die "--in-process is the lockstep model (--clock lockstep)"
[ "$IN_PROCESS" -eq 0 ] || [ -x "$BUILD/bench/inprocess_faults" ] || die "$BUILD/bench/inprocess_faults not found: build first"
IFS=, read -r -a SEED_LIST <<< "$SEEDS"
[[ -z "$EXTRA" || "$EXTRA" =~ ^[a-z]+=[^,]+(,[a-z]+=[^,]+)*$ ]] || die "--extra-spec must be key=value items, e.g. jitter=10"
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

total=$(( ${#DELAY_LIST[@]} * ${#DROP_LIST[@]} * ${#SEED_LIST[@]} )); n=0
if [ "$CLOCK" = lockstep ]; then TRANSPORT_ARGS=(--fault-layer sim); else TRANSPORT_ARGS=(--transport udp --fault-layer wire); fi
[ -n "$JOBS" ] || { [ "$CLOCK" = lockstep ] && JOBS=2 || JOBS=1; }
echo "robustness_sweep: '$NAME', $CLOCK clock, ${#DELAY_LIST[@]} delays x ${#DROP_LIST[@]} drops x ${#SEED_LIST[@]} seeds, $DURATION s per run, $JOBS at a time -> $OUT"
sweep_start=$(date +%s)
# Slot j runs one launcher at a time on DDS domain DOMAIN + j.
SLOT_PID=(); for ((j = 0; j < JOBS; j++)); do SLOT_PID[j]=""; done
free_slot() {  # waits until a slot is free; sets SLOT
  while :; do
    for ((j = 0; j < JOBS; j++)); do
      if [ -z "${SLOT_PID[j]}" ] || ! kill -0 "${SLOT_PID[j]}" 2>/dev/null; then
        [ -n "${SLOT_PID[j]}" ] && wait "${SLOT_PID[j]}" 2>/dev/null
        SLOT_PID[j]=""; SLOT=$j; return
      fi
    done
    sleep 0.2
  done
}
fly_one() {  # $1 spec, $2 run directory, $3 domain, $4 label
  local start rc; start=$(date +%s)
  if [ "$IN_PROCESS" -eq 1 ]; then
    "$BUILD/bench/inprocess_faults" "$SCENARIO" --duration "$DURATION" --state-faults "$1" --command-faults "$1" \
      --summary "$2/summary.json" > "$2.out" 2>&1
    rc=$?
    cp "$2/summary.json" "$2/sim_stats.json" 2>/dev/null  # its wall_time_s
    echo "$rc" > "$2/launcher_rc"
    echo "robustness_sweep: $4 $1: exit $rc after $(( $(date +%s) - start )) s"
    return
  fi
  bash "$ROOT/deploy/run_swarm.sh" "$SCENARIO" --clock "$CLOCK" --duration "$DURATION" --domain "$3" \
    "${TRANSPORT_ARGS[@]}" --state-faults "$1" --command-faults "$1" --run-dir "$2" --build-dir "$BUILD" --quiet \
    > "$2.out" 2>&1
  rc=$?
  echo "$rc" > "$2/launcher_rc"
  echo "robustness_sweep: $4 $1: launcher exit $rc after $(( $(date +%s) - start )) s"
}
trap 'echo "robustness_sweep: interrupted" >&2; for pid in "${SLOT_PID[@]}"; do [ -n "$pid" ] && kill -INT "$pid" 2>/dev/null; done; wait; exit 130' INT TERM
for d in "${DELAY_LIST[@]}"; do
  for p in "${DROP_LIST[@]}"; do
    for seed in "${SEED_LIST[@]}"; do
      n=$((n + 1))
      cell="delay${d}_drop${p}_seed${seed}"
      dir="$OUT/cells/$cell"
      if [ "$REUSE" -eq 1 ] && [ -f "$dir/summary.json" ]; then
        echo "robustness_sweep: [$n/$total] $cell: kept (--reuse)"
        continue
      fi
      rm -rf "$dir"; mkdir -p "$dir"
      free_slot
      fly_one "delay=$d,drop=$p${EXTRA:+,$EXTRA},seed=$seed" "$dir" $((DOMAIN + SLOT)) "[$n/$total]" &
      SLOT_PID[SLOT]=$!
    done
  done
done
wait
echo "robustness_sweep: $total runs in $(( $(date +%s) - sweep_start )) s of wall time"

# Aggregate: sweep.csv (runs), sweep_cells.csv (cells), sweep.md, gnuplot data.
CLOCK_LABEL="$CLOCK"; [ "$IN_PROCESS" -eq 1 ] && CLOCK_LABEL=in-process
python3 - "$OUT" "$NAME" "$CLOCK_LABEL" "$DURATION" "$DELAYS" "$DROPS" "$SEEDS" "$EXTRA" <<'PY'
import json, math, os, sys
out, name, clock, duration, delays, drops, seeds, extra = sys.argv[1:9]
delays = delays.split(","); drops = drops.split(","); seeds = seeds.split(",")
nan = float("nan")

def num(v):
    return float(v) if isinstance(v, (int, float)) and v is not None else nan

def load(path):
    try:
        return json.load(open(path))
    except (OSError, ValueError):
        return None

runs = []
for xi, d in enumerate(delays):
    for yi, p in enumerate(drops):
        for seed in seeds:
            cell = os.path.join(out, "cells", f"delay{d}_drop{p}_seed{seed}")
            r = {"delay_ms": d, "drop": p, "seed": seed, "xi": xi, "yi": yi}
            s = load(os.path.join(cell, "summary.json"))
            stats = load(os.path.join(cell, "sim_stats.json")) or {}
            if s is None:
                r.update(settled=False, settle=nan, max_error=nan, goal_error=nan, min_separation=nan,
                         collisions=-1, status="no summary (run failed)", failsafe=-1)
            else:
                r.update(settled=bool(s.get("settled")), settle=num(s.get("settle_time_0.05_s")),
                         max_error=num(s.get("max_pair_error_m")), goal_error=num(s.get("goal_error_m")),
                         min_separation=num(s.get("min_pair_separation_m")), collisions=int(s.get("collisions", 0)),
                         failsafe=int(s.get("failsafe_events", 0)))
                r["status"] = "collision" if r["collisions"] > 0 else ("ok" if r["settled"] else "not settled")
            r["latency"] = num(stats.get("latency_ms", {}).get("p50"))
            # Realtime: ticks the simulator started more than one period late
            # (the machine, not the network, stalled the run).
            r["late"] = int(stats.get("late_ticks", -1))
            r["wall"] = num(stats.get("wall_time_s"))
            r["failed"] = r["status"] != "ok"
            runs.append(r)

def mean(v):
    v = [x for x in v if not math.isnan(x)]
    return sum(v) / len(v) if v else nan

def worst(v, pick):
    v = [x for x in v if not math.isnan(x)]
    return pick(v) if v else nan

cells = []
for xi, d in enumerate(delays):
    for yi, p in enumerate(drops):
        rs = [r for r in runs if r["xi"] == xi and r["yi"] == yi]
        failed = [r for r in rs if r["failed"]]
        c = {"delay_ms": d, "drop": p, "xi": xi, "yi": yi, "runs": len(rs), "failed_runs": len(failed),
             "settle_mean": mean([r["settle"] for r in rs]), "settle_worst": worst([r["settle"] for r in rs], max),
             "error_mean": mean([r["max_error"] for r in rs]), "error_worst": worst([r["max_error"] for r in rs], max),
             "goal_mean": mean([r["goal_error"] for r in rs]),
             "sep_mean": mean([r["min_separation"] for r in rs]), "sep_worst": worst([r["min_separation"] for r in rs], min),
             "collisions": sum(max(r["collisions"], 0) for r in rs), "failsafe": sum(max(r["failsafe"], 0) for r in rs),
             # Realtime: measured on the wire. Lockstep: wall time of the handshake, not the
             # simulated latency (that is 2 x delay, floored to the state period).
             "latency": mean([r["latency"] for r in rs]) if clock == "realtime" else nan,
             "late": sum(max(r["late"], 0) for r in rs)}
        c["status"] = "ok" if not failed else f"{len(failed)}/{len(rs)} failed: " + ", ".join(sorted({r['status'] for r in failed}))
        cells.append(c)

def f(v, digits=3):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}"

with open(os.path.join(out, "sweep.csv"), "w") as o:
    o.write("delay_ms,drop,seed,settled,settle_time_0.05_s,final_max_error_m,goal_error_m,min_separation_m,collisions,"
            "status,latency_p50_ms,failsafe_events,late_ticks,wall_time_s\n")
    for r in runs:
        o.write(f"{r['delay_ms']},{r['drop']},{r['seed']},{str(r['settled']).lower()},{f(r['settle'], 2)},{f(r['max_error'], 4)},"
                f"{f(r['goal_error'], 4)},{f(r['min_separation'], 3)},{r['collisions']},{r['status']},{f(r['latency'], 1)},"
                f"{r['failsafe']},{r['late']},{f(r['wall'], 1)}\n")
with open(os.path.join(out, "sweep_cells.csv"), "w") as o:
    o.write("delay_ms,drop,runs,failed_runs,settle_mean_s,settle_worst_s,final_error_mean_m,final_error_worst_m,"
            "goal_error_mean_m,min_separation_mean_m,min_separation_worst_m,collisions,failsafe_events,latency_p50_ms,status\n")
    for c in cells:
        o.write(f"{c['delay_ms']},{c['drop']},{c['runs']},{c['failed_runs']},{f(c['settle_mean'], 2)},{f(c['settle_worst'], 2)},"
                f"{f(c['error_mean'], 4)},{f(c['error_worst'], 4)},{f(c['goal_mean'], 4)},{f(c['sep_mean'], 3)},"
                f"{f(c['sep_worst'], 3)},{c['collisions']},{c['failsafe']},{f(c['latency'], 1)},{c['status']}\n")

layer = "simulated time (sim_world --state-faults/--command-faults)" if clock == "lockstep" else "on the wire (--faults)"
if clock == "in-process":
    layer = "simulated time, in one process (bench/inprocess_faults: the lockstep model)"
with open(os.path.join(out, "sweep.md"), "w") as m:
    m.write(f"# Robustness sweep: {name}, {clock} clock, {duration} s per run, seeds {','.join(seeds)}\n\n")
    m.write(f"Spec `delay=D,drop=P{(',' + extra) if extra else ''},seed=N` on the states and on every agent's commands, "
            f"{layer}. Mean and worst over the seeds. settle time: last time the max pair error exceeded 0.05 m, over the runs that ended within it "
            "(summary.json's settle_time_0.05_s is null for the others). "
            "FAILED: a run with a collision, or not settled by the end.\n\n")
    m.write("| delay (ms) | drop | failed runs | settle time mean / worst (s) | final max error mean / worst (m) | goal error mean (m) | min separation mean / worst (m) | collisions | failsafe events | sense-to-actuate p50 (ms) | status |\n")
    m.write("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---|\n")
    for c in cells:
        status = c["status"] if c["failed_runs"] == 0 else f"**{c['status']}**"
        m.write(f"| {c['delay_ms']} | {c['drop']} | {c['failed_runs']}/{c['runs']} | {f(c['settle_mean'], 2)} / {f(c['settle_worst'], 2)} | "
                f"{f(c['error_mean'], 4)} / {f(c['error_worst'], 4)} | {f(c['goal_mean'], 4)} | {f(c['sep_mean'], 3)} / {f(c['sep_worst'], 3)} | "
                f"{c['collisions']} | {c['failsafe']} | {f(c['latency'], 1)} | {status} |\n")
    m.write("\nSettle time mean (s) by delay (columns) and drop (rows); ✗ marks cells where a run FAILED (how many):\n\n")
    m.write("| drop \\ delay (ms) | " + " | ".join(delays) + " |\n|---|" + "---:|" * len(delays) + "\n")
    for yi, p in enumerate(drops):
        row = []
        for xi, d in enumerate(delays):
            c = next(c for c in cells if c["xi"] == xi and c["yi"] == yi)
            row.append((f(c["settle_mean"], 1) or "-") + (f" ✗{c['failed_runs']}" if c["failed_runs"] else ""))
        m.write(f"| {p} | " + " | ".join(row) + " |\n")

with open(os.path.join(out, "cells.dat"), "w") as g:
    g.write("# xi yi settle_mean max_error_mean min_separation_mean failed_runs status settle_worst error_worst sep_worst runs\n")
    for c in cells:
        def v(x): return "NaN" if math.isnan(x) else f"{x:.6g}"
        g.write(f"{c['xi']} {c['yi']} {v(c['settle_mean'])} {v(c['error_mean'])} {v(c['sep_mean'])} "
                f"{c['failed_runs']} \"{c['failed_runs']}/{c['runs']} failed\" {v(c['settle_worst'])} {v(c['error_worst'])} "
                f"{v(c['sep_worst'])} {c['runs']}\n")
# The boundary: per drop rate, the largest delay at which every run was ok
# below the first delay at which one failed.
with open(os.path.join(out, "boundary.dat"), "w") as b:
    b.write(f"# {name} {clock}: drop last_ok_delay_ms first_failed_delay_ms\n")
    for yi, p in enumerate(drops):
        row = sorted((c for c in cells if c["yi"] == yi), key=lambda c: float(c["delay_ms"]))
        last_ok, first_failed = "NaN", "NaN"
        for c in row:
            if c["failed_runs"]:
                first_failed = c["delay_ms"]
                break
            last_ok = c["delay_ms"]
        b.write(f"{p} {last_ok} {first_failed}\n")
with open(os.path.join(out, "axes.gp"), "w") as a:
    a.write("set xtics (" + ", ".join(f'"{d}" {i}' for i, d in enumerate(delays)) + ")\n")
    a.write("set ytics (" + ", ".join(f'"{p}" {i}' for i, p in enumerate(drops)) + ")\n")
    a.write(f"set xrange [-0.5:{len(delays) - 0.5}]\nset yrange [-0.5:{len(drops) - 0.5}]\n")
    a.write(f"title_suffix = \"{name}, {clock}, {duration} s, seeds {','.join(seeds)}\"\n")
PY
[ $? -eq 0 ] || die "aggregation failed"

# Heat maps: one per metric; failed cells crossed out and labelled.
plot_metric() {  # $1 column of cells.dat (mean), $2 title, $3 unit, $4 output file, $5 palette, $6 extra gnuplot commands, $7 column of the worst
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
     "" using 1:2:(column($1) == column($1) ? sprintf("%.3g", column($1)) . (column(11) > 1 ? sprintf(" (%.3g)", column($7)) : "") : "n/a") with labels font "sans,11" offset 0,1.4, \
     "" using 1:2:(column(6) > 0 ? stringcolumn(7) : "") with labels font "sans,9" offset 0,-1.4
GP
}
plot_metric 3 "Settle time, max pair error < 0.05 m: mean (worst)" "s" sweep_settle_time.png "defined (0 '#1a9850', 0.5 '#fee08b', 1 '#d73027')" "" 8
plot_metric 4 "Final max pair error: mean (worst)" "m (log scale)" sweep_final_error.png "defined (0 '#1a9850', 0.5 '#fee08b', 1 '#d73027')" \
  "set logscale cb" 9
plot_metric 5 "Minimum pair separation over the run: mean (worst)" "m" sweep_min_separation.png "defined (0 '#d73027', 0.5 '#fee08b', 1 '#1a9850')" "" 10
echo "robustness_sweep: wrote $OUT/sweep.csv, $OUT/sweep_cells.csv, $OUT/sweep.md, $OUT/boundary.dat, $OUT/sweep_{settle_time,final_error,min_separation}.png"
cat "$OUT/sweep.md"
