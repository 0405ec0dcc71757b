#!/usr/bin/env bash
# Runs every benchmark of the swarm and writes bench/results/latest.json (every
# figure + the machine) and bench/results/latest.md (tables).
#
#   bench/run_all.sh [--quick] [--repeats N] [--skip-build] [--work DIR] [--only LIST] [--no-wait]
#                    [--ablation-builds LABEL=DIR[:LAUNCHER ARGS],...]
#                    [--hog-variants LIST] [--hog-builds LABEL=DIR,...] [--scale-builds LABEL=DIR,...]
#
# --no-wait: do not wait (up to 120 s in all) for other work on the machine to
# calm down before each multi-process run.
#
# Sections (--only takes a comma list of these):
#   micro     Google Benchmark micro benchmarks + in-process whole-swarm speed
#   lockstep  paper_delta / grid_10 / grid_30 flown by the real processes via
#             deploy/run_swarm.sh --clock lockstep, median of --repeats runs,
#             plus paper_delta with its 3 agents in one process, grid_10 / grid_30
#             with all agents in one process and grid_100 as 4 x 25. Right
#             before each run, the denominator: a two-process DDS ping-pong
#             (build/bench/dds_ping_pong, swarm/state of the same N -> command,
#             the swarm's participant settings); each run's wall time per tick
#             is also given in round trips (tick / round-trip p50)
#   realtime  N = 3, 10, 30 (one agent per process) and N = 100 (25 and 10 per
#             process) at 100 Hz, --clock realtime: late cycles, CPU, RSS,
#             threads per process, sense-to-actuate latency, loop period error
#   ablation  lockstep grid_10 without the recorder, without agent status, on
#             UDP only: where the lockstep time goes. With --ablation-builds,
#             also paper_delta (1 agent per process) and grid_30 (30 in one
#             process) flown by each listed build (a copy of build/ with
#             sim_world, agents, ground_station) and extra launcher arguments
#             after ':' (e.g. base=/tmp/b0:--status-every 1): one row per change
#   scale     the data path at swarm size: in-process CPU per vehicle-tick at
#             10 / 100 / 1000 vehicles (build/bench/inprocess_scale); one agent
#             process per vehicle in lockstep (grid_30, grid_100) and in
#             realtime (grid_30, grid_100); 256 vehicles 25 per process in
#             lockstep; CPU microseconds per agent-tick beside each speed. With
#             --scale-builds LABEL=DIR,... every figure for each listed build
#             (DIR/sim_world/sim_world, DIR/agents/agent, DIR/ground_station/
#             ground_station, DIR/bench/inprocess_scale), interleaved per repeat
#   hog       realtime N = 10 while stress-ng --cpu 2 loads both cores, without
#             and with SCHED_FIFO for sim_world and the agents (variants: see
#             the section): sense-to-actuate p50/p99/max and loop-period error,
#             beside the floor: a bare 100 Hz SCHED_FIFO thread's wake-up
#             lateness and period error (build/bench/periodic_wakeup). By
#             default the variants plain,fifo,fifo_batched,fifo_sim_above;
#             --hog-variants LIST picks others (see the section), all = every one;
#             with --hog-builds LABEL=DIR,... also the fifo and fifo_batched
#             variants flown by each listed build (DIR/sim_world/sim_world,
#             DIR/agents/agent), interleaved: before/after in one run
# Discovery times come from every launch of the lockstep and realtime sections.
#
# DDS domains 110-133 only (113: ping-pong; 114-115: ablation over builds; 116-119: hog; 130-133: scale). Every process this script starts is stopped on
# exit (trap), also on Ctrl-C. Total run time: ~12-15 minutes (--quick: ~5);
# --hog-variants all adds ~12.
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/../deploy/lib.sh"  # ROOT, BUILD, die, need_value, stop_pids
swarm_script run_all
RESULTS="$ROOT/bench/results"
SCEN="$ROOT/deploy/scenarios"
REPEATS=3
QUICK=0
SKIP_BUILD=0
WORK=""
ONLY="micro,lockstep,realtime,hog,ablation,scale"
ABLATION_BUILDS=""
HOG_BUILDS=""
SCALE_BUILDS=""
HOG_VARIANTS=plain,fifo,fifo_batched,fifo_sim_above  # --hog-variants all: every variant of the section
WAIT_BUDGET=120   # s, total time we may wait for other work on the machine to calm down

while [ $# -gt 0 ]; do
  case "$1" in
    --quick) QUICK=1; REPEATS=1; shift;;
    --repeats) need_value "$@"; REPEATS="$2"; shift 2;;
    --skip-build) SKIP_BUILD=1; shift;;
    --work) need_value "$@"; WORK="$2"; shift 2;;
    --only) need_value "$@"; ONLY="$2"; shift 2;;
    --no-wait) WAIT_BUDGET=0; shift;;
    --ablation-builds) need_value "$@"; ABLATION_BUILDS="$2"; shift 2;;
    --hog-builds) need_value "$@"; HOG_BUILDS="$2"; shift 2;;
    --scale-builds) need_value "$@"; SCALE_BUILDS="$2"; shift 2;;
    --hog-variants) need_value "$@"; HOG_VARIANTS="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
want() { [[ ",$ONLY," == *",$1,"* ]]; }

[ -n "$WORK" ] || WORK="$(mktemp -d /tmp/swarm_bench.XXXXXX)"
mkdir -p "$WORK" "$RESULTS"
MANIFEST="$WORK/manifest.jsonl"
: > "$MANIFEST"
log() { echo "[$(date +%H:%M:%S)] run_all: $*" >&2; }

# ------------------------------------------------------------ process hygiene
# Every pid we start (launchers, simulator, agents, recorders, samplers) is
# listed here; cleanup TERMs them, waits up to 5 s, then KILLs what is left.
STARTED=()
track() { STARTED+=("$1"); }
children_of() { pgrep -P "$1" 2>/dev/null || true; }
cleanup() {
  local pids=() p c
  for p in "${STARTED[@]}"; do
    kill -0 "$p" 2>/dev/null || continue
    pids+=("$p")
    for c in $(children_of "$p"); do pids+=("$c"); done
  done
  [ ${#pids[@]} -eq 0 ] && return
  stop_pids 5 "${pids[@]}"
}
on_exit() { cleanup; }
on_signal() { log "interrupted: stopping every process started"; cleanup; exit 130; }
trap on_exit EXIT
trap on_signal INT TERM

# Stops the given pids (TERM, 5 s grace, KILL: deploy/lib.sh) and reaps them.
stop_and_reap() {
  local p
  stop_pids 5 "$@"
  for p in "$@"; do wait "$p" 2>/dev/null; done
}

now() { date +%s.%N; }
# "busy total" jiffies of the whole machine (/proc/stat), to tell our load from other work's.
cpu_jiffies() { awk '/^cpu /{t=0; for(i=2;i<=NF;i++) t+=$i; print t-$5-$6, t}' /proc/stat; }
machine_fields() {  # JSON fields for the manifest: load average and machine busy share over [start, end]
  local b0="$1" t0="$2" b1 t1
  read -r b1 t1 < <(cpu_jiffies)
  echo "\"machine_busy_pct\": $(awk -v b="$((b1 - b0))" -v t="$((t1 - t0))" -v n="$(nproc)" 'BEGIN{printf "%.1f", (t > 0) ? 100*n*b/t : 0}'), \"loadavg_end\": \"$(cut -d' ' -f1-3 /proc/loadavg)\""
}

# ----------------------------------------------------------------- sampling
# sample_procs OUT ROOT_PID|@PIDFILE: every 0.5 s, one line per process:
#   wall_s pid comm utime_ticks stime_ticks rss_kB threads
# With a root pid it follows that process's children and grandchildren
# (deploy/run_swarm.sh's processes); with @file it reads the pids from the file.
sample_procs() {
  local out="$1" src="$2"
  while :; do
    local pids=() t p
    if [[ "$src" == @* ]]; then
      mapfile -t pids < "${src#@}"
    else
      kill -0 "$src" 2>/dev/null || break
      for p in $(children_of "$src"); do pids+=("$p"); for c in $(children_of "$p"); do pids+=("$c"); done; done
    fi
    t=$(now)
    for p in "${pids[@]}"; do
      [ -r "/proc/$p/stat" ] || continue
      local stat rss=0 threads=0 line
      stat=$(cat "/proc/$p/stat" 2>/dev/null) || continue
      local status
      status=$(cat "/proc/$p/status" 2>/dev/null) || continue  # the process may just have ended
      while read -r line; do
        case "$line" in
          VmRSS:*) rss=${line//[!0-9]/};;
          Threads:*) threads=${line//[!0-9]/};;
        esac
      done <<< "$status"
      # comm is field 2 in parentheses; utime/stime are fields 14/15.
      local rest="${stat#*) }"
      local f=($rest)
      local comm="${stat#*(}"; comm="${comm%%)*}"
      echo "$t $p $comm ${f[11]} ${f[12]} $rss $threads"
    done >> "$out"
    sleep 0.5
  done
}

manifest() { echo "$1" >> "$MANIFEST"; }

# The machine is shared: before a multi-process run, wait (at most 15 s per
# run, WAIT_BUDGET s in all) until the whole machine was < 50 % busy over 1 s.
# Each run records the machine's busy share, so the report shows the conditions.
quiet_wait() {
  local waited=0 b0 t0 b1 t1 busy
  while [ "$WAIT_BUDGET" -gt 0 ] && [ $waited -lt 15 ]; do
    read -r b0 t0 < <(cpu_jiffies); sleep 1; read -r b1 t1 < <(cpu_jiffies)
    busy=$(( t1 > t0 ? 100 * $(nproc) * (b1 - b0) / (t1 - t0) : 0 ))
    [ "$busy" -lt 50 ] && return
    waited=$((waited + 1)); WAIT_BUDGET=$((WAIT_BUDGET - 1))
  done
}

scenario_ids() {  # the same parse deploy/run_swarm.sh uses
  awk '/^vehicles:/{v=1;next} v&&/^[^ #-]/{v=0} v&&/id:/{match($0,/id: *[0-9]+/); s=substr($0,RSTART,RLENGTH); gsub(/[^0-9]/,"",s); print s}' "$1"
}

# ------------------------------------------------------------------- build
if [ $SKIP_BUILD -eq 0 ]; then
  log "building (make -C $BUILD -j2 micro_bench dds_ping_pong periodic_wakeup sim_world agent ground_station)"
  make -C "$BUILD" -j2 micro_bench dds_ping_pong periodic_wakeup inprocess_scale sim_world agent ground_station > "$WORK/build.log" 2>&1 ||
    { log "build failed, see $WORK/build.log"; exit 1; }
fi
# The build tree is shared with other work that may relink while we run: take a
# snapshot of the executables (same layout, so run_swarm.sh --build-dir works)
# and run every benchmark from it.
SNAP="$WORK/bin"
for exe in sim_world/sim_world agents/agent ground_station/ground_station bench/micro_bench bench/dds_ping_pong \
    bench/periodic_wakeup bench/inprocess_scale; do
  for _ in $(seq 60); do [ -x "$BUILD/$exe" ] && break; sleep 1; done  # a relink in progress
  [ -x "$BUILD/$exe" ] || { log "$BUILD/$exe missing"; exit 1; }
  mkdir -p "$SNAP/$(dirname "$exe")"
  cp -p "$BUILD/$exe" "$SNAP/$exe" || { log "cannot copy $BUILD/$exe"; exit 1; }
done
cp -p "$BUILD/CMakeCache.txt" "$SNAP/" 2>/dev/null
( cd "$SNAP" && sha256sum sim_world/sim_world agents/agent ground_station/ground_station bench/micro_bench bench/dds_ping_pong \
    bench/periodic_wakeup bench/inprocess_scale > binaries.sha256 )
BUILD="$SNAP"
LOAD_START="$(cut -d' ' -f1-3 /proc/loadavg)"
T_START=$(now)
log "work directory $WORK"

# ------------------------------------------------------------------- micro
if want micro; then
  log "micro benchmarks (Google Benchmark, $REPEATS repetitions, medians)"
  reps=$REPEATS; [ "$reps" -lt 1 ] && reps=1
  "$BUILD/bench/micro_bench" --benchmark_format=json --benchmark_out="$WORK/micro.json" \
    --benchmark_out_format=json --benchmark_repetitions="$reps" --benchmark_min_time=0.3 \
    > "$WORK/micro.stdout" 2> "$WORK/micro.stderr" & mb=$!
  track $mb
  wait $mb || log "micro_bench exited with $? (see $WORK/micro.stderr)"
fi

# ------------------------------------------------------- round-trip denominator
# rtt_once VEHICLES OUT_JSON DOMAIN: one two-process DDS ping-pong (swarm/state
# with VEHICLES vehicles -> one command), the swarm's participant settings.
rtt_once() {
  local n="$1" out="$2" domain="$3" count=2000
  [ $QUICK -eq 1 ] && count=1000
  mkdir -p "$(dirname "$out")"
  "$BUILD/bench/dds_ping_pong" pong --domain "$domain" --transport local --idle-exit 1 > "${out%.json}.pong.log" 2>&1 &
  local pong=$!; track $pong
  "$BUILD/bench/dds_ping_pong" ping --domain "$domain" --transport local --vehicles "$n" --count $count --warmup 200 \
    --out "$out" > "${out%.json}.ping.log" 2>&1 || log "  ping-pong N=$n failed (see ${out%.json}.ping.log)"
  for _ in $(seq 50); do kill -0 $pong 2>/dev/null || break; sleep 0.1; done
  stop_and_reap $pong
}

# ---------------------------------------------------------------- lockstep
# run_swarm_once SECTION SCENARIO CLOCK DURATION DOMAIN PER_PROC LABEL [BUILD [LAUNCHER ARGS...]]
# Lockstep runs are preceded by their denominator (rtt_once, same N).
run_swarm_once() {
  local section="$1" name="$2" clock="$3" duration="$4" domain="$5" per="$6" label="$7" build="${8:-$BUILD}"
  local extra=("${@:9}")
  local dir="$WORK/$section/$label" t0 t1 rc rtt=""
  rm -rf "$dir"; mkdir -p "$(dirname "$dir")"
  quiet_wait
  if [ "$clock" = lockstep ]; then
    rtt="$WORK/$section/$label.rtt.json"
    rtt_once "$(scenario_ids "$SCEN/$name.yaml" | wc -l)" "$rtt" 113
  fi
  local b0 j0; read -r b0 j0 < <(cpu_jiffies)
  t0=$(now)
  # RUN_LIMIT_S (the scale section): Ctrl-C the launch after that many wall
  # seconds (it stops its processes and keeps what they wrote), so that a build
  # whose swarm cannot start or crawls ends with its figures instead of hours later.
  local limit=()
  [ -n "${RUN_LIMIT_S:-}" ] && limit=(timeout -s INT "$RUN_LIMIT_S")
  "${limit[@]}" "$ROOT/deploy/run_swarm.sh" "$SCEN/$name.yaml" --clock "$clock" --duration "$duration" --domain "$domain" \
    --agents-per-process "$per" --run-dir "$dir" --build-dir "$build" --quiet "${extra[@]}" > "$WORK/$section/$label.out" 2>&1 &
  local rs=$!
  track $rs
  sample_procs "$WORK/$section/$label.samples" "$rs" & local sp=$!
  track $sp
  wait $rs; rc=$?
  t1=$(now)
  stop_and_reap $sp
  manifest "{\"section\": \"$section\", \"label\": \"$label\", \"scenario\": \"$name\", \"clock\": \"$clock\", \"duration_s\": $duration, \"domain\": $domain, \"agents_per_process\": $per, \"launcher\": \"deploy/run_swarm.sh ${extra[*]}\", \"build\": \"$build\", \"rtt_json\": \"$rtt\", \"run_dir\": \"$dir\", \"samples\": \"$WORK/$section/$label.samples\", \"t_launch\": $t0, \"t_end\": $t1, \"rc\": $rc, $(machine_fields $b0 $j0)}"
  log "  $label: rc $rc, $(grep -ho 'end at .*real time)' "$dir/sim_world.log" 2>/dev/null | head -1)"
}

if want lockstep; then
  log "lockstep speed via deploy/run_swarm.sh ($REPEATS runs each)"
  if [ $QUICK -eq 1 ]; then DL=(20 10 5); else DL=(60 20 10); fi
  domain=110
  i=0
  for name in paper_delta grid_10 grid_30; do
    for r in $(seq "$REPEATS"); do
      run_swarm_once lockstep "$name" lockstep "${DL[$i]}" $domain 1 "${name}_p1_r$r"
      domain=$(( domain == 112 ? 110 : domain + 1 ))
    done
    i=$((i + 1))
  done
  # Several agents per process: the batching the realtime N = 100 run needs.
  for r in $(seq "$REPEATS"); do
    run_swarm_once lockstep paper_delta lockstep "${DL[0]}" $domain 3 "paper_delta_p3_r$r"; domain=$(( domain == 112 ? 110 : domain + 1 ))
    run_swarm_once lockstep grid_10 lockstep "${DL[1]}" $domain 10 "grid_10_p10_r$r"; domain=$(( domain == 112 ? 110 : domain + 1 ))
    run_swarm_once lockstep grid_30 lockstep "${DL[2]}" $domain 30 "grid_30_p30_r$r"; domain=$(( domain == 112 ? 110 : domain + 1 ))
    run_swarm_once lockstep grid_100 lockstep "${DL[2]}" $domain 25 "grid_100_p25_r$r"; domain=$(( domain == 112 ? 110 : domain + 1 ))
  done
fi

# ---------------------------------------------------------------- realtime
# The same command lines deploy/run_swarm.sh uses, launched here so that the
# pids are known for sampling, with one difference: the recorder
# (ground_station record) runs on --transport udp. With Fast DDS 2.9 data
# sharing, a burst of AgentStatus samples from a process hosting several agents
# can recycle a payload while the recorder deserialises it, and the recorder
# aborts (fastcdr BadParamException, see docs/performance.md); over UDP it gets
# its own copy. The control loop (sim_world <-> agents) is untouched: --transport local.
launch_realtime() {
  local name="$1" per="$2" duration="$3" domain="$4" label="$5" status_every="${6:-1}" prefix="${7:-}" section="${8:-realtime}"
  local rtflags="${9:-}"  # e.g. --rt-priority 10 --lock-memory, for sim_world and the agents
  local simflags="${10:-$rtflags}"  # sim_world's own, if it differs (e.g. one priority above the agents)
  # The hog section's knobs (globals, empty by default): RT_VARIANT names the
  # variant for the report, RT_BIN flies another build's sim_world and agent,
  # RT_AGENT_EXTRA adds agent flags, RT_REC_FLAGS the recorder's (it runs
  # SCHED_OTHER otherwise), RT_RANK_FROM gives agent process g
  # (0, 1, ...) SCHED_FIFO priority RT_RANK_FROM - g instead of rtflags'.
  local bin="${RT_BIN:-$BUILD}"
  local dir="$WORK/$section/$label" scen="$SCEN/$name.yaml"
  rm -rf "$dir"; mkdir -p "$dir"
  cp "$scen" "$dir/scenario.yaml"
  mapfile -t ids < <(scenario_ids "$scen")
  local groups=() k
  for ((k = 0; k < ${#ids[@]}; k += per)); do groups+=("$(IFS=,; echo "${ids[*]:k:per}")"); done
  local nprocs=${#groups[@]} pids=() t0 t1 rc b0 j0
  quiet_wait
  read -r b0 j0 < <(cpu_jiffies)
  t0=$(now)
  # shellcheck disable=SC2086  # prefix: a command and its words (chrt -f 10)
  $prefix "$bin/sim_world/sim_world" "$scen" --clock realtime --domain "$domain" --transport local \
    --min-state-readers $((nprocs + 1)) --duration "$duration" --stats "$dir/sim_stats.json" $simflags > "$dir/sim_world.log" 2>&1 &
  local sim=$!; track $sim; pids+=($sim)
  local gi=0 aflags
  for g in "${groups[@]}"; do
    aflags="$rtflags"
    [ -n "${RT_RANK_FROM:-}" ] && aflags="--rt-priority $((RT_RANK_FROM - gi)) --lock-memory"
    gi=$((gi + 1))
    # shellcheck disable=SC2086
    $prefix "$bin/agents/agent" "$scen" --ids "$g" --domain "$domain" --transport local --status-every "$status_every" \
      $aflags ${RT_AGENT_EXTRA:-} > "$dir/agent_${g//,/_}.log" 2>&1 &
    track $!; pids+=($!)
  done
  # shellcheck disable=SC2086
  "$BUILD/ground_station/ground_station" --domain "$domain" --transport udp record "$scen" --run-dir "$dir" \
    --duration "$duration" --quiet --idle-timeout 30 ${RT_REC_FLAGS:-} > "$dir/ground_station.out" 2> "$dir/ground_station.log" &
  local gs=$!; track $gs; pids+=($gs)
  printf '%s\n' "${pids[@]}" > "$dir/pids"
  sample_procs "$dir/samples" "@$dir/pids" & local sp=$!
  track $sp
  # sim_world ends by itself after the duration (start timeout 30 s).
  local limit=$(( ${duration%.*} + 90 ))
  for _ in $(seq $((limit * 10))); do kill -0 $sim 2>/dev/null || break; sleep 0.1; done
  wait $sim; rc=$?
  t1=$(now)
  # The recorder ends by itself at --duration (it flushes its CSVs): give it 10 s.
  for _ in $(seq 100); do kill -0 $gs 2>/dev/null || break; sleep 0.1; done
  stop_and_reap "${pids[@]:1}"
  stop_and_reap $sp
  manifest "{\"section\": \"$section\", ${RT_VARIANT:+\"variant\": \"$RT_VARIANT\", }\"bin\": \"$bin\", \"agent_extra\": \"${RT_AGENT_EXTRA:-}\", \"recorder_flags\": \"${RT_REC_FLAGS:-}\", \"rank_from\": \"${RT_RANK_FROM:-}\", \"prefix\": \"$prefix\", \"rtflags\": \"$rtflags\", \"simflags\": \"$simflags\", \"label\": \"$label\", \"scenario\": \"$name\", \"clock\": \"realtime\", \"duration_s\": $duration, \"domain\": $domain, \"agents_per_process\": $per, \"agent_processes\": $nprocs, \"status_every\": $status_every, \"launcher\": \"bench/run_all.sh (recorder on udp)\", \"run_dir\": \"$dir\", \"samples\": \"$dir/samples\", \"t_launch\": $t0, \"t_end\": $t1, \"rc\": $rc, $(machine_fields $b0 $j0)}"
  log "  $label: sim rc $rc, $(grep -ho 'end at .*' "$dir/sim_world.log" 2>/dev/null | head -1 | cut -c1-160)"
}

if want realtime; then
  if [ $QUICK -eq 1 ]; then DR=8; else DR=12; fi
  log "realtime scale and latency (${DR} s each, $REPEATS runs each)"
  for r in $(seq "$REPEATS"); do
    launch_realtime paper_delta 1 $DR 120 "rt_n3_p1_r$r"
    launch_realtime grid_10 1 $DR 121 "rt_n10_p1_r$r"
    launch_realtime grid_30 1 $DR 122 "rt_n30_p1_r$r"
    launch_realtime grid_100 25 $DR 123 "rt_n100_p25_r$r"
    launch_realtime grid_100 10 $DR 124 "rt_n100_p10_r$r"
  done
fi

# ------------------------------------------------------- realtime under a CPU hog
# N = 10 at 100 Hz while stress-ng loads both cores, interleaved per repeat:
#   plain; sim_world and the agents at SCHED_FIFO 10 (--rt-priority 10
#   --lock-memory; the recorder stays SCHED_OTHER); that with the ten agents in
#   one process (4 processes at one priority instead of 12); sim_world one
#   priority above the agents; agent status every 10th cycle instead of every
#   cycle; the agents on their own timer (--sync timer) instead of the state's
#   arrival, one per process and batched; one priority per process (sim_world 30, agent processes 29, 28,
#   ...: a fixed order instead of first come first served), one per process and
#   batched; the recorder at SCHED_FIFO 5 (below the swarm, above the hog),
#   one per process and batched.
# The default is the first four (--hog-variants). And the floor beside them:
# bench/periodic_wakeup, a bare 100 Hz thread on absolute deadlines
# (SCHED_FIFO 10; that waking 300 µs early and spinning to the deadline, which
# leaves only the pauses of the virtual CPU itself; with --hog-variants all
# also relative sleeps, the old pacing, and SCHED_OTHER), the best any of the
# swarm's threads can wake on this machine.
# --hog-builds LABEL=DIR,...: also the SCHED_FIFO variants (one per process,
# batched) flown by each listed build, for a before/after in the same run.
hog_floor_once() {  # LABEL PERIODIC_WAKEUP ARGS...
  local label="$1"; shift
  local out="$WORK/realtime_hog/floor_${label}_r$r.json" b0 j0
  mkdir -p "$WORK/realtime_hog"
  read -r b0 j0 < <(cpu_jiffies)
  "$BUILD/bench/periodic_wakeup" --duration "$DR" "$@" --out "$out" > "${out%.json}.log" 2>&1 ||
    log "  floor $label failed (see ${out%.json}.log)"
  echo "{\"label\": \"$label\", \"args\": \"$*\", \"json\": \"$out\", $(machine_fields $b0 $j0)}" >> "$WORK/hog_floor.jsonl"
  log "  floor $label: $(cut -c1-170 "${out%.json}.log" | tail -1)"
}

hog_variant() {  # VARIANT PER_PROC DOMAIN RTFLAGS [SIMFLAGS]; RT_* as for launch_realtime
  local variant="$1" per="$2" domain="$3" rtflags="$4" simflags="${5:-$4}"
  [[ ",$HOG_VARIANTS," == *",${variant#*__},"* || "$HOG_VARIANTS" == all ]] || return 0
  RT_VARIANT="$variant" launch_realtime grid_10 "$per" $DR "$domain" "${variant}_r$r" "${RT_STATUS_EVERY:-1}" "" \
    realtime_hog "$rtflags" "$simflags"
}

if want hog; then
  if command -v stress-ng > /dev/null && chrt -f 10 true 2> /dev/null; then
    DR=${DR:-12}; [ $QUICK -eq 1 ] && DR=8
    IFS=, read -r -a HOGB <<< "$HOG_BUILDS"
    if [ "$HOG_VARIANTS" = all ]; then launches=11; else launches=$(tr , '\n' <<< "$HOG_VARIANTS" | wc -l); fi
    launches=$(( launches + 2 * ${#HOGB[@]} ))
    log "realtime N = 10 under stress-ng --cpu 2: the floor and $launches variants ($REPEATS runs each, interleaved)"
    hog_s=$(( REPEATS * (launches * (DR + 20) + 4 * (DR + 2)) + 30 ))  # an upper bound; stopped when done
    stress-ng --cpu 2 --timeout "${hog_s}s" > "$WORK/stress-ng.log" 2>&1 &
    hog=$!; track $hog
    saved_budget=$WAIT_BUDGET; WAIT_BUDGET=0  # the machine is busy on purpose
    FIFO="--rt-priority 10 --lock-memory"
    for r in $(seq "$REPEATS"); do
      hog_floor_once fifo10_absolute --rt-priority 10 --lock-memory
      hog_floor_once fifo10_absolute_spin300 --rt-priority 10 --lock-memory --spin-us 300
      if [ "$HOG_VARIANTS" = all ]; then
        hog_floor_once fifo10_relative --rt-priority 10 --lock-memory --sleep relative
        hog_floor_once other_absolute
      fi
      hog_variant plain 1 116 ""
      hog_variant fifo 1 117 "$FIFO"
      hog_variant fifo_batched 10 118 "$FIFO"
      hog_variant fifo_sim_above 1 119 "$FIFO" "--rt-priority 11 --lock-memory"
      RT_STATUS_EVERY=10 hog_variant fifo_status10 1 116 "$FIFO"
      RT_AGENT_EXTRA="--sync timer" hog_variant fifo_timer 1 117 "$FIFO"
      RT_AGENT_EXTRA="--sync timer" hog_variant fifo_batched_timer 10 118 "$FIFO"
      RT_RANK_FROM=29 hog_variant fifo_ranked 1 118 "$FIFO" "--rt-priority 30 --lock-memory"
      RT_RANK_FROM=29 hog_variant fifo_batched_ranked 10 119 "$FIFO" "--rt-priority 30 --lock-memory"
      RT_REC_FLAGS="--rt-priority 5 --lock-memory" hog_variant fifo_recorder_rt 1 116 "$FIFO"
      RT_REC_FLAGS="--rt-priority 5 --lock-memory" hog_variant fifo_batched_recorder_rt 10 117 "$FIFO"
      for item in "${HOGB[@]}"; do
        hl="${item%%=*}"
        RT_BIN="${item#*=}" hog_variant "${hl}__fifo" 1 117 "$FIFO"
        RT_BIN="${item#*=}" hog_variant "${hl}__fifo_batched" 10 118 "$FIFO"
      done
    done
    WAIT_BUDGET=$saved_budget
    stop_and_reap $hog
  else
    log "hog section skipped: needs stress-ng and permission for SCHED_FIFO (root or CAP_SYS_NICE)"
  fi
fi

# ---------------------------------------------------------------- ablation
# Own launch of a lockstep grid_10 with one knob changed at a time.
launch_lockstep_variant() {
  local label="$1" domain="$2" recorder="$3" status_every="$4" transport="$5" per="${6:-1}"
  local name=grid_10 duration=20 dir="$WORK/ablation/$label" scen="$SCEN/grid_10.yaml"
  [ $QUICK -eq 1 ] && duration=10
  rm -rf "$dir"; mkdir -p "$dir"
  mapfile -t ids < <(scenario_ids "$scen")
  local groups=() k
  for ((k = 0; k < ${#ids[@]}; k += per)); do groups+=("$(IFS=,; echo "${ids[*]:k:per}")"); done
  local nprocs=${#groups[@]} readers=${#groups[@]} pids=() t0 t1 rc
  [ "$recorder" = yes ] && readers=$((readers + 1))
  quiet_wait
  local b0 j0; read -r b0 j0 < <(cpu_jiffies)
  t0=$(now)
  "$BUILD/sim_world/sim_world" "$scen" --clock lockstep --domain "$domain" --transport "$transport" \
    --min-state-readers $readers --duration "$duration" --stats "$dir/sim_stats.json" > "$dir/sim_world.log" 2>&1 &
  local sim=$!; track $sim; pids+=($sim)
  for g in "${groups[@]}"; do
    "$BUILD/agents/agent" "$scen" --ids "$g" --domain "$domain" --transport "$transport" --status-every "$status_every" \
      > "$dir/agent_${g//,/_}.log" 2>&1 &
    track $!; pids+=($!)
  done
  if [ "$recorder" = yes ]; then
    "$BUILD/ground_station/ground_station" --domain "$domain" --transport "$transport" record "$scen" --run-dir "$dir" \
      --duration "$duration" --quiet --idle-timeout 30 > "$dir/ground_station.out" 2> "$dir/ground_station.log" &
    track $!; pids+=($!)
  fi
  for _ in $(seq 900); do kill -0 $sim 2>/dev/null || break; sleep 0.1; done
  wait $sim; rc=$?
  t1=$(now)
  stop_and_reap "${pids[@]:1}"
  manifest "{\"section\": \"ablation\", \"label\": \"$label\", \"scenario\": \"$name\", \"clock\": \"lockstep\", \"duration_s\": $duration, \"domain\": $domain, \"agents_per_process\": $per, \"recorder\": \"$recorder\", \"status_every\": $status_every, \"transport\": \"$transport\", \"launcher\": \"bench/run_all.sh\", \"run_dir\": \"$dir\", \"t_launch\": $t0, \"t_end\": $t1, \"rc\": $rc, $(machine_fields $b0 $j0)}"
  log "  $label: rc $rc, $(grep -ho 'end at .*real time)' "$dir/sim_world.log" 2>/dev/null | head -1)"
}

if want ablation; then
  log "lockstep ablations on grid_10 ($REPEATS runs each)"
  for r in $(seq "$REPEATS"); do
    launch_lockstep_variant "baseline_r$r" 125 yes 1 local
    launch_lockstep_variant "no_recorder_r$r" 126 no 1 local
    launch_lockstep_variant "no_status_r$r" 127 yes 0 local
    launch_lockstep_variant "no_recorder_no_status_r$r" 128 no 0 local
    launch_lockstep_variant "udp_only_r$r" 129 yes 1 udp
    launch_lockstep_variant "one_process_no_recorder_no_status_r$r" 126 no 0 local 10
  done
fi

# One row per change: the same launches flown by each listed build, interleaved
# per repeat so that every build sees the same machine load.
if want ablation && [ -n "$ABLATION_BUILDS" ]; then
  log "ablation over builds ($ABLATION_BUILDS), $REPEATS runs each"
  IFS=, read -r -a ABL <<< "$ABLATION_BUILDS"
  for r in $(seq "$REPEATS"); do
    for item in "${ABL[@]}"; do
      label="${item%%=*}"; spec="${item#*=}"; bdir="${spec%%:*}"; args=""
      [[ "$spec" == *:* ]] && args="${spec#*:}"
      # shellcheck disable=SC2086  # the extra launcher arguments are words
      run_swarm_once ablation_builds paper_delta lockstep "${DL_ABL:-30}" 114 1 "${label}__paper_delta_p1_r$r" "$bdir" $args
      # shellcheck disable=SC2086
      run_swarm_once ablation_builds grid_30 lockstep "${DL_ABL30:-10}" 115 30 "${label}__grid_30_p30_r$r" "$bdir" $args
    done
  done
fi

# ------------------------------------------------------------------- scale
# The data path at swarm size (docs/performance.md "The data path at scale").
# The 256- and 1000-vehicle grids are generated into the work directory
# (bench/make_grid_scenarios.py; the shipped scenarios stop at grid_100).
if want scale; then
  SCALE_SCEN="$WORK/scale/scenarios"
  mkdir -p "$SCALE_SCEN"
  python3 "$ROOT/bench/make_grid_scenarios.py" --counts 10,100,256,1000 --directory "$SCALE_SCEN" > /dev/null ||
    die "cannot write the scale scenarios into $SCALE_SCEN"
  IFS=, read -r -a SCB <<< "${SCALE_BUILDS:-this=$BUILD}"
  log "in-process CPU per vehicle-tick at 10 / 100 / 1000 vehicles ($REPEATS runs each, medians; builds ${SCALE_BUILDS:-this})"
  for item in "${SCB[@]}"; do
    sl="${item%%=*}"; sb="${item#*=}"
    quiet_wait
    "$sb/bench/inprocess_scale" --seconds 1 --repeats "$REPEATS" "$SCALE_SCEN"/grid_{10,100,1000}.yaml \
      > "$WORK/scale/inprocess.$sl.txt" 2> "$WORK/scale/inprocess.$sl.log" ||
      log "  $sl: inprocess_scale failed (see $WORK/scale/inprocess.$sl.log)"
  done
  if [ $QUICK -eq 1 ]; then DS=(5 3 3 6); else DS=(10 5 5 10); fi
  log "one agent process per vehicle and 256 vehicles grouped ($REPEATS runs each)"
  for r in $(seq "$REPEATS"); do
    for item in "${SCB[@]}"; do
      sl="${item%%=*}"; sb="${item#*=}"
      RUN_LIMIT_S=90 run_swarm_once scale grid_30 lockstep "${DS[0]}" 130 1 "${sl}__grid_30_p1_r$r" "$sb"
      RUN_LIMIT_S=90 run_swarm_once scale grid_100 lockstep "${DS[1]}" 131 1 "${sl}__grid_100_p1_r$r" "$sb"
      SCEN="$SCALE_SCEN" RUN_LIMIT_S=90 run_swarm_once scale grid_256 lockstep "${DS[2]}" 132 25 "${sl}__grid_256_p25_r$r" "$sb"
      RT_BIN="$sb" launch_realtime grid_30 1 "${DS[3]}" 133 "${sl}__rt_grid_30_p1_r$r" 1 "" scale_realtime
      RT_BIN="$sb" launch_realtime grid_100 1 "${DS[3]}" 130 "${sl}__rt_grid_100_p1_r$r" 1 "" scale_realtime
    done
  done
fi

LOAD_END="$(cut -d' ' -f1-3 /proc/loadavg)"
T_END=$(now)
log "writing $RESULTS/latest.json and latest.md"
python3 "$ROOT/bench/report.py" --work "$WORK" --build "$BUILD" --root "$ROOT" --out "$RESULTS" \
  --load-start "$LOAD_START" --load-end "$LOAD_END" --t-start "$T_START" --t-end "$T_END" --repeats "$REPEATS" \
  || { log "report failed"; exit 1; }
log "done in $(python3 -c "print(round($T_END - $T_START))") s; raw runs in $WORK"
