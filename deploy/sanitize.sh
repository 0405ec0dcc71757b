#!/usr/bin/env bash
# Sanitizer builds and the tests they run (issue: review findings):
#   tsan   ThreadSanitizer: the executables and the multi-process tests
#          (label multiprocess: SwarmProcesses, Mission, Robustness), where the
#          node threads (DDS listeners, control loop, recorder) really race.
#   asan   AddressSanitizer + UndefinedBehaviorSanitizer: the unit,
#          functional and closed-loop tests (--quick: unit and functional).
# Each goes into its own build directory (build-tsan, build-asan; g++, -O1 -g,
# benchmarks off). Every process writes its reports to
# <build>/sanitizer-reports/ (log_path), so a report from a process that a
# test starts and stops counts too; the run fails if ctest fails or any report
# was written, and prints the reports.
#
# --quick runs the representative part CI runs (.ci/run, after the suite):
# every unit and functional test under ASan+UBSan, and under TSan the
# lockstep, mission and kill/restart tests (see QUICK_TSAN below). Without
# --quick: the whole of both tiers, plus the closed-loop tier under ASan.
#
# Third-party code (Fast DDS, yaml-cpp, spdlog) is not instrumented. TSan
# still sees its mutexes and reports hundreds of lock cycles and "unlocks of
# an unlocked mutex" among them: deploy/sanitizers/triage.py keeps the
# reports in which our code is at fault and the run fails on those only.
# ASan/UBSan: any report fails the run; the one Fast DDS defect switched off
# is named where ASAN_OPTIONS is set, leaks in deploy/sanitizers/lsan.supp.
#
# usage: deploy/sanitize.sh [tsan|asan|all] [options] [-- ctest arguments]
#
#   tsan | asan | all   which sanitizer build to run (default all)
#   --quick             the representative part CI runs, not the whole tiers
#   --jobs N            parallel ctest jobs (default 2)
#   --build-root DIR    where build-tsan and build-asan go (default: the repository)
#   -h, --help          this text
#
# Examples:
#   deploy/sanitize.sh tsan --quick
#   deploy/sanitize.sh asan -- -R Scenario
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
swarm_script sanitize

WHICH=all; QUICK=0; JOBS=2; BUILD_ROOT="$ROOT"; EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    tsan|asan|all) WHICH="$1"; shift;;
    --quick) QUICK=1; shift;;
    --jobs) need_value "$@"; JOBS="$2"; shift 2;;
    --build-root) need_value "$@"; BUILD_ROOT="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    --) shift; EXTRA=("$@"); break;;
    *) die "unknown argument '$1' (see --help)";;
  esac
done
[[ "$JOBS" =~ ^[1-9][0-9]?$ ]] || die "--jobs must be a whole number 1..99"

# The TSan part of --quick: lockstep convergence (every thread of every node busy),
# mission injection while flying, agent kill / restart, lockstep loss and
# reordering, lockstep agent loss.
QUICK_TSAN='SwarmProcesses.PaperDeltaLockstep|Mission\.(Goal|Formation|Bad)|Robustness\.(Lockstep|KilledAgent|AgentsHold)'

CCACHE=(); command -v ccache >/dev/null && CCACHE=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

# build_and_test NAME FLAGS TARGETS CTEST-ARGS...   (TARGETS: space separated, "all" for everything)
build_and_test() {
  local name="$1" flags="$2" targets="$3"; shift 3
  local dir="$BUILD_ROOT/build-$name" reports
  reports="$dir/sanitizer-reports"
  echo "sanitize: $name: configuring and building $dir (-j2)" >&2
  cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Debug "${CCACHE[@]}" -DSWARM_BUILD_BENCH=OFF \
    -DCMAKE_CXX_FLAGS="$flags -O1 -g -fno-omit-frame-pointer" >/dev/null || fail "$name: cmake failed"
  local target_args=()
  [ "$targets" = all ] || target_args=(--target $targets)
  cmake --build "$dir" -j2 "${target_args[@]}" >"$dir/build.log" 2>&1 || { tail -n 40 "$dir/build.log" >&2; fail "$name: build failed (log: $dir/build.log)"; }
  rm -rf "$reports"; mkdir -p "$reports"
  echo "sanitize: $name: ctest $*" >&2
  local rc=0
  # A failed test runs once more, as in deploy/test.sh (and listed below).
  ( cd "$dir" && ctest --output-on-failure -j "$JOBS" --timeout 600 --repeat until-pass:2 "$@" "${EXTRA[@]}" ) 2>&1 |
    tee "$dir/ctest_last.log" || rc=1
  local retried
  retried="$(ctest_retried "$dir/ctest_last.log")"
  [ -z "$retried" ] || { echo "sanitize: $name: failed on a first attempt (run again):" >&2; sed 's/^/  /' <<< "$retried" >&2; }
  local found
  found="$(find "$reports" -type f | sort)"
  if [ -n "$found" ] && [ "$name" = tsan ]; then
    # TSan also reports inside uninstrumented Fast DDS: the triage keeps ours.
    echo "sanitize: tsan: $(wc -l <<< "$found") process(es) wrote reports; triage:" >&2
    xargs python3 "$SUPP/triage.py" <<< "$found" >&2 || rc=1
  elif [ -n "$found" ]; then
    echo "sanitize: $name: reports written (one file per reporting process):" >&2
    while IFS= read -r f; do echo "==== $f" >&2; head -n 60 "$f" >&2; done <<< "$found"
    rc=1
  fi
  [ $rc -eq 0 ] && echo "sanitize: $name: clean" >&2
  return $rc
}

SUPP="$ROOT/deploy/sanitizers"
FAILED=0
if [ "$WHICH" = tsan ] || [ "$WHICH" = all ]; then
  # second_deadlock_stack: both stacks of a lock-order report; halt_on_error=0,
  # exitcode=0: a process reports every race it finds and goes on, and exits
  # as it would have (its exit code is the test's business; the reports are
  # the triage's, as most are Fast DDS's own).
  export TSAN_OPTIONS="log_path=$BUILD_ROOT/build-tsan/sanitizer-reports/tsan suppressions=$SUPP/tsan.supp second_deadlock_stack=1 halt_on_error=0 exitcode=0"
  ARGS=(-L multiprocess); TARGETS=tier_multiprocess
  [ $QUICK -eq 1 ] && { ARGS+=(-R "$QUICK_TSAN"); TARGETS="test_swarm_processes test_mission test_robustness"; }
  build_and_test tsan "-fsanitize=thread" "$TARGETS" "${ARGS[@]}" || FAILED=1
  unset TSAN_OPTIONS
fi
if [ "$WHICH" = asan ] || [ "$WHICH" = all ]; then
  # new_delete_type_mismatch=0: Fast DDS 2.9 deletes every DataWriter's
  # statistics part (StatisticsWriterImpl, 88 bytes) through an RTPSWriter base
  # of 56 bytes, inside ~RTPSWriter, at every writer deletion: in the library,
  # not ours, and it aborts the first test that deletes a writer.
  export ASAN_OPTIONS="log_path=$BUILD_ROOT/build-asan/sanitizer-reports/asan detect_leaks=1 strict_string_checks=1 detect_stack_use_after_return=1 new_delete_type_mismatch=0"
  export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp"
  export UBSAN_OPTIONS="log_path=$BUILD_ROOT/build-asan/sanitizer-reports/ubsan print_stacktrace=1 halt_on_error=1"
  LABELS='unit|functional|closedloop'; TIERS='tier_unit tier_functional tier_closedloop'
  [ $QUICK -eq 1 ] && { LABELS='unit|functional'; TIERS='tier_unit tier_functional'; }
  build_and_test asan "-fsanitize=address,undefined -fno-sanitize-recover=all" "$TIERS" -L "$LABELS" || FAILED=1
  unset ASAN_OPTIONS LSAN_OPTIONS UBSAN_OPTIONS
fi
exit $FAILED
