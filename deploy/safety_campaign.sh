#!/usr/bin/env bash
# The safety campaign (docs/safety.md): random seeded missions (shape, size
# 3-30, dense/sparse, 0-4 obstacles in the path, goal and formation changes)
# flown in process with the default controller, then a sample of them through
# the real processes (deploy/run_swarm.sh, lockstep). Prints the table and
# writes everything into the output directory. Exit 0 when the targets hold
# (0 collisions, 0 obstacle entries, >= 95 % settled), 3 otherwise.
#
# usage: deploy/safety_campaign.sh [options]
#
#   --missions N      missions flown in process (default 200; seeds FIRST..FIRST+N-1)
#   --first-seed S    seed of the first mission (default 1)
#   --processes K     of these, fly the first K with at most 10 vehicles also through the
#                     real processes (default 3; 0: none)
#   --domain N        DDS domain for the process runs (default 120)
#   --out DIR         output directory (default runs/safety_campaign)
#   --build-dir DIR   where the executables are (default: build, or $SWARM_BUILD_DIR)
#   -h, --help        this text
#
# Replay one mission: build/tests/campaign/safety_campaign --replay SEED > m.yaml
#                     deploy/run_swarm.sh m.yaml
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # ROOT, BUILD, die, need_value, show_usage
swarm_script safety_campaign

MISSIONS=200; FIRST=1; PROCESSES=3; DOMAIN=120; OUT="runs/safety_campaign"
while [ $# -gt 0 ]; do
  case "$1" in
    --missions) need_value "$@"; MISSIONS="$2"; shift 2;;
    --first-seed) need_value "$@"; FIRST="$2"; shift 2;;
    --processes) need_value "$@"; PROCESSES="$2"; shift 2;;
    --domain) need_value "$@"; DOMAIN="$2"; shift 2;;
    --out) need_value "$@"; OUT="$2"; shift 2;;
    --build-dir) need_value "$@"; BUILD="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
for n in "$MISSIONS" "$FIRST" "$PROCESSES" "$DOMAIN"; do [[ "$n" =~ ^[0-9]+$ ]] || die "'$n' is not a whole number"; done
CAMPAIGN="$BUILD/tests/campaign/safety_campaign"
[ -x "$CAMPAIGN" ] || die "$CAMPAIGN not built (cmake --build $BUILD -j2)"
mkdir -p "$OUT"

echo "== in process: $MISSIONS missions from seed $FIRST"
"$CAMPAIGN" --missions "$MISSIONS" --first-seed "$FIRST" --out "$OUT/in_process" --write-scenarios "$OUT/scenarios" \
  --require-settled 0.95
status=$?

if [ "$PROCESSES" -gt 0 ]; then
  echo "== through the real processes (lockstep): the first $PROCESSES missions with <= 10 vehicles"
  printf '| seed | vehicles | in process: collisions, min separation | processes: collisions, min separation, settled_at |\n|---|---|---|---|\n' > "$OUT/processes.md"
  flown=0
  while IFS=, read -r seed shape density vehicles _ _ _ _ _ _ coll entries _ minsep _; do
    [ "$seed" = seed ] && continue
    [ "$vehicles" -le 10 ] || continue
    run="$OUT/processes/campaign_$seed"
    rm -rf "$run"
    "$ROOT/deploy/run_swarm.sh" "$OUT/scenarios/campaign_$seed.yaml" --domain "$DOMAIN" --run-dir "$run" --quiet \
      --build-dir "$BUILD" >/dev/null 2>&1
    rc=$?
    line=$(python3 - "$run/summary.json" <<'PY'
import json, sys
try:
    s = json.load(open(sys.argv[1]))
    print(f"{s.get('collisions')}, {s.get('min_pair_separation_m')} m, {s.get('settled_at_s')}")
except Exception as e:
    print(f"no summary ({e})")
PY
)
    printf '| %s | %s %s %s | %s, %s m | %s (exit %s) |\n' "$seed" "$vehicles" "$density" "$shape" "$((coll + entries))" "$minsep" "$line" "$rc" | tee -a "$OUT/processes.md"
    case "$line" in 0,*) ;; *) status=3;; esac
    flown=$((flown + 1))
    [ "$flown" -ge "$PROCESSES" ] && break
  done < "$OUT/in_process/missions.csv"
fi
echo "== written: $OUT/in_process/summary.md, $OUT/in_process/missions.csv, $OUT/processes.md"
exit $status
