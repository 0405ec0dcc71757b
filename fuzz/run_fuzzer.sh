#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time on its checked-in seed corpus.
#
#   fuzz/run_fuzzer.sh BUILD_DIR TARGET SECONDS [extra libFuzzer flags...]
#
# BUILD_DIR is the fuzz project's build directory (fuzz/CMakeLists.txt);
# TARGET is fuzz_scenario or fuzz_samples. Every seed of fuzz/corpus/<kind>/
# runs first, then new inputs are explored for SECONDS. New corpus entries go
# to BUILD_DIR/corpus-TARGET (the checked-in corpus is read only), crash
# reproducers to BUILD_DIR/artifacts/. Exit 0: nothing found; non-zero: a
# finding (libFuzzer prints the input and the stack), or bad usage (2).
set -uo pipefail

[ $# -ge 3 ] || { echo "usage: $0 BUILD_DIR fuzz_scenario|fuzz_samples|fuzz_dashboard_requests SECONDS [libFuzzer flags]" >&2; exit 2; }
BUILD="$1"; TARGET="$2"; SECONDS_="$3"; shift 3
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
case "$TARGET" in
  fuzz_scenario) SEEDS="$ROOT/corpus/scenario";;
  fuzz_samples) SEEDS="$ROOT/corpus/samples";;
  fuzz_dashboard_requests) SEEDS="$ROOT/corpus/dashboard";;
  *) echo "run_fuzzer: unknown target '$TARGET'" >&2; exit 2;;
esac
[ -x "$BUILD/$TARGET" ] || { echo "run_fuzzer: $BUILD/$TARGET not built" >&2; exit 2; }
[[ "$SECONDS_" =~ ^[0-9]+$ ]] || { echo "run_fuzzer: SECONDS must be a whole number" >&2; exit 2; }

WORK="$BUILD/corpus-$TARGET"
mkdir -p "$WORK" "$BUILD/artifacts"
# -timeout: one input taking longer than 60 s is a finding (a hang). Not less:
#  grid_100.yaml takes ~1.2 s under ASan (validate_formation's triangle check is
#  quadratic in the edges) and 11 s was seen on a loaded machine.
# -rss_limit_mb: a run growing past 2 GiB is a finding (unbounded allocation).
# -max_len: scenario files of the corpus are < 16 KiB; samples are bounded by
#  the IDL (a Formation of 8192 edges is ~200 KiB), but 64 KiB reaches every branch.
exec "$BUILD/$TARGET" -max_total_time="$SECONDS_" -rss_limit_mb=2048 -timeout=60 -max_len=65536 \
  -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/$TARGET-" "$@" "$WORK" "$SEEDS"
