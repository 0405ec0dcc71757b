#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: install what is needed,
# build everything (-j2) and run ctest (unit, functional, multi-process,
# closed-loop and fuzz tiers; each test on its own DDS domain id).
# Extra arguments go to ctest, e.g. -L unit or -R Lockstep.
#
# usage: deploy/test.sh [ctest arguments]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # ROOT, BUILD, help_if_asked
help_if_asked "$@"
cd "$ROOT"
"$ROOT/deploy/setup.sh"
# The deploy tier (ctest -L deploy): Docker, debootstrap, the Discovery Server.
"$ROOT/deploy/setup_deploy.sh"
# The browser tier (ctest -L browser): puppeteer-core from npm, for Debian's chromium.
"$ROOT/deploy/setup_browser.sh"
# The MCAP export and its test (ctest -R mcap): @mcap/core and Foxglove's ROS 2 decoders from npm.
"$ROOT/deploy/setup_mcap.sh"
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
cmake --build "$BUILD" -j2
cd "$BUILD"
# A test that fails is run once more (--repeat until-pass:2): the multi-process
# tiers run real processes on a shared 2-core machine, and one scheduling
# outlier must not hide the rest of the run. Every first-attempt failure is
# still printed in full by ctest and listed again below, so it is seen, not
# forgotten; a test that fails twice fails the run.
log="$BUILD/Testing/test_sh_last.log"
mkdir -p "$BUILD/Testing"
rc=0
ctest --output-on-failure -j2 --timeout 600 --repeat until-pass:2 "$@" 2>&1 | tee "$log" || rc=$?
retried="$(ctest_retried "$log")"
if [ -n "$retried" ]; then
  echo "test.sh: failed on a first attempt (each was run again; the summary above counts the last attempt):"
  sed 's/^/  /' <<< "$retried"
fi
exit $rc
