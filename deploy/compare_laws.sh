#!/usr/bin/env bash
# Both control laws (docs/laws.md) on the same seeded safety-campaign missions
# (core/campaign.cpp), in process, and one table of what matters per law:
# collisions, obstacle entries, formation settle, rest, closest approach,
# control effort. Then a fault sweep of paper_delta under both laws (delay
# and loss of states and commands in simulated time, bench/inprocess_faults): the delta of side
# 2 m is also flocking's alpha-lattice, so the pair error means the same for
# both. Writes DIR/paper/ and DIR/flocking/ (each safety_campaign's
# missions.csv, summary.*), DIR/faults/*.json and DIR/comparison.md.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
swarm_script compare_laws

usage() {
  cat <<'TXT'
usage: deploy/compare_laws.sh [options]

  --missions N      missions per law (default 40; seeds FIRST..FIRST+N-1)
  --first-seed S    seed of the first mission (default 1)
  --jobs J          missions flown at once (default 1: the machine is shared)
  --out DIR         output directory (default runs/compare_laws)
  --skip-campaign   reuse DIR/paper and DIR/flocking of an earlier run: only the fault sweep and the table
  --build-dir DIR   where the executables are (default: build, or $SWARM_BUILD_DIR)
  -h, --help        this text
TXT
}

MISSIONS=40; FIRST=1; JOBS=1; OUT="runs/compare_laws"; SKIP_CAMPAIGN=0
while [ $# -gt 0 ]; do
  case "$1" in
    --missions) need_value "$@"; MISSIONS="$2"; shift 2;;
    --first-seed) need_value "$@"; FIRST="$2"; shift 2;;
    --jobs) need_value "$@"; JOBS="$2"; shift 2;;
    --out) need_value "$@"; OUT="$2"; shift 2;;
    --build-dir) need_value "$@"; BUILD="$2"; shift 2;;
    --skip-campaign) SKIP_CAMPAIGN=1; shift;;
    -h|--help) usage; exit 0;;
    *) die "unknown option $1 (see --help)";;
  esac
done
[[ "$MISSIONS" =~ ^[1-9][0-9]*$ ]] || die "--missions must be a whole number >= 1"
[[ "$FIRST" =~ ^[0-9]+$ ]] || die "--first-seed must be a whole number"
[[ "$JOBS" =~ ^[1-9][0-9]*$ ]] || die "--jobs must be a whole number >= 1"
require_exes tests/campaign/safety_campaign bench/inprocess_faults
mkdir -p "$OUT" || die "cannot create $OUT"

# The two laws side by side (each with --jobs J), then the table.
declare -A PID=()
for law in paper flocking; do
  [ "$SKIP_CAMPAIGN" -eq 1 ] && { [ -f "$OUT/$law/missions.csv" ] || die "--skip-campaign: no $OUT/$law/missions.csv"; continue; }
  echo "== $law: $MISSIONS missions from seed $FIRST (log $OUT/$law.log)"
  "$BUILD/tests/campaign/safety_campaign" --law "$law" --missions "$MISSIONS" --first-seed "$FIRST" --jobs "$JOBS" \
    --require-settled 0 --out "$OUT/$law" > "$OUT/$law.log" 2>&1 &
  PID[$law]=$!
done
trap 'stop_pids 5 "${PID[@]}"; exit 130' INT TERM
for law in "${!PID[@]}"; do
  wait "${PID[$law]}"; code=$?
  # 3: collisions or too few settled, a result; anything else is a failed run.
  [ "$code" -eq 0 ] || [ "$code" -eq 3 ] || fail "safety_campaign --law $law ended with $code (see $OUT/$law.log)"
done

# The fault sweep: paper_delta as the paper flies it (safety layer off), and
# the same file with controller.law: flocking.
mkdir -p "$OUT/faults"
sed 's/^controller:$/controller:\n  law: flocking/' "$ROOT/deploy/scenarios/paper_delta.yaml" > "$OUT/faults/paper_delta_flocking.yaml"
grep -q "law: flocking" "$OUT/faults/paper_delta_flocking.yaml" || fail "could not make the flocking variant of paper_delta"
for law in paper flocking; do
  scenario="$ROOT/deploy/scenarios/paper_delta.yaml"
  [ "$law" = flocking ] && scenario="$OUT/faults/paper_delta_flocking.yaml"
  for delay in 0 50 100 125 150 200 300; do
    for drop in 0 0.3; do
      spec="delay=$delay,drop=$drop,seed=1"
      "$BUILD/bench/inprocess_faults" "$scenario" --duration 200 --state-faults "$spec" --command-faults "$spec" \
        --summary "$OUT/faults/${law}_delay${delay}_drop${drop}.json" || fail "inprocess_faults $law delay=$delay drop=$drop"
    done
  done
done

python3 - "$OUT" "$MISSIONS" "$FIRST" <<'PY' | tee "$OUT/comparison.md"
import csv, math, sys
out, missions, first = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
def median(v):
    v = sorted(v)
    return float("nan") if not v else (v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2]))
print(f"Seeds {first}-{first + missions - 1}, {missions} missions per law, in process (deploy/compare_laws.sh).\n")
print("| law | collisions | obstacle entries | missions with a contact | formation settled | median settle (s) | at rest | median rest (s) | closest approach (m) | min obstacle clearance (m) | median centre-to-goal (m) | median control effort ((rad/s²)² s) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for law in ("paper", "flocking"):
    rows = list(csv.DictReader(open(f"{out}/{law}/missions.csv")))
    coll = sum(int(r["vehicle_collisions"]) for r in rows)
    entries = sum(int(r["obstacle_entries"]) for r in rows)
    contact = sum(1 for r in rows if int(r["vehicle_collisions"]) + int(r["obstacle_entries"]) > 0)
    settled = [float(r["settle_after_last_change_s"]) for r in rows if r["settled"] == "1"]
    rest = [float(r["rest_after_last_change_s"]) for r in rows if float(r["rest_after_last_change_s"]) >= 0]
    sep = min(float(r["min_separation_m"]) for r in rows)
    clear = [float(r["min_obstacle_clearance_m"]) for r in rows if r["min_obstacle_clearance_m"]]
    centre = [float(r["final_centre_goal_error_m"]) for r in rows if not math.isnan(float(r["final_centre_goal_error_m"]))]
    effort = [float(r["control_effort"]) for r in rows]
    n = len(rows)
    print(f"| {law} | {coll} | {entries} | {contact} | {len(settled)} ({100 * len(settled) / n:.0f} %) | {median(settled):.1f} | "
          f"{len(rest)} ({100 * len(rest) / n:.0f} %) | {median(rest):.1f} | {sep:.3f} | {min(clear) if clear else float('nan'):.3f} | "
          f"{median(centre):.2f} | {median(effort):.4f} |")

import json
print("\npaper_delta for 200 s, the states each agent receives and the commands it sends each delayed by D and lost "
      "with probability P in simulated time (seed 1, as deploy/robustness_sweep.sh applies a spec): final max pair "
      "error (m) / min separation (m) / collisions. Safety layer off, as paper_delta flies.\n")
laws, drops = ("paper", "flocking"), ("0", "0.3")
print("| delay D (ms) | " + " | ".join(f"{law}, P = {float(p) * 100:.0f} %" for law in laws for p in drops) + " |")
print("|---|" + "---|" * (len(laws) * len(drops)))
for d in (0, 50, 100, 125, 150, 200, 300):
    cells = []
    for law in laws:
        for p in drops:
            j = json.load(open(f"{out}/faults/{law}_delay{d}_drop{p}.json"))
            err = j["max_pair_error_m"]
            cells.append(f"{err:.3f} / {j['min_pair_separation_m']:.2f} / {j['collisions']}" if err is not None else "-")
    print(f"| {d} | " + " | ".join(cells) + " |")
PY
