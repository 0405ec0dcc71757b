#!/usr/bin/env bash
# The whole deploy tier, beyond what CI runs (CI: ctest -L deploy, with the
# image built from CI's executables): the image built from source (the
# Dockerfile's builder stage, Release; domain 228) and flown with compose,
# the ctest deploy tier, and the
# discovery measurement of docs/deployment.md (10/30/60 participants,
# multicast vs Discovery Server). Needs root and a Docker daemon
# (deploy/setup_deploy.sh). Results in OUT (default runs/deploy-full-<date>).
#   deploy/deploy_full_check.sh [--build-dir DIR (default: build, or $SWARM_BUILD_DIR)] [--out DIR] [--repeat N]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # ROOT, BUILD ($SWARM_BUILD_DIR or build), die, need_value, show_usage
swarm_script deploy_full_check
OUT="$ROOT/runs/deploy-full-$(date +%Y%m%d-%H%M%S)"; REPEAT=1
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) need_value "$@"; BUILD="$2"; shift 2;;
    --out) need_value "$@"; OUT="$2"; shift 2;;
    --repeat) need_value "$@"; REPEAT="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
mkdir -p "$OUT"
"$ROOT/deploy/setup_deploy.sh"
echo "== image from source (the Dockerfile's builder stage), then compose flies paper_delta with it"
"$ROOT/tests/deploy/test_container.sh" "$BUILD" "$ROOT" 228 source | tee "$OUT/image_from_source.log" | grep -E "^(image|PASS|FAIL|SKIPPED)"
echo "== ctest -L deploy"
ctest --test-dir "$BUILD" -L deploy --output-on-failure | tee "$OUT/ctest_deploy.log" | tail -15
echo "== discovery measurement"
cmake --build "$BUILD" --target discovery_probe -j2 > /dev/null
"$ROOT/deploy/measure_discovery.sh" --build-dir "$BUILD" --repeat "$REPEAT" --csv "$OUT/discovery.csv" | tee "$OUT/discovery.md"
echo "results in $OUT"
