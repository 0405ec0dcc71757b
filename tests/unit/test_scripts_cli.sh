#!/usr/bin/env bash
# The command line of every script in deploy/ and bench/ (found by name, so a
# new script is covered without editing this file; deploy/lib.sh,
# deploy/netns_lib.sh and deploy/container/swarm_engines.sh are sourced, not run):
#   --help            exit 0, its usage on stdout (naming the script), and
#                     nothing started or built: every program a script could
#                     start (cmake, ctest, docker, apt-get, npm, node, gnuplot,
#                     ip, openssl, ...) is a stub on PATH that logs its call,
#                     SWARM_BUILD_DIR is an empty folder that must stay empty,
#                     and the working folder must stay empty too;
#   OPTION (no value) exit 2 and one line on stderr naming OPTION, for every
#                     option a script reads with need_value, and nothing
#                     started; an option loop that takes a value without
#                     need_value fails the test (a bare `shift 2` with one
#                     argument left exits 1 silently under set -e).
# usage: tests/unit/test_scripts_cli.sh SOURCE_DIR
set -uo pipefail
SRC="$(cd "${1:?usage: test_scripts_cli.sh SOURCE_DIR}" && pwd)"
SANDBOX="$(mktemp -d)"
trap 'rm -rf "$SANDBOX"' EXIT
mkdir -p "$SANDBOX/stubs" "$SANDBOX/build" "$SANDBOX/work"
CALLS="$SANDBOX/calls.log"
: > "$CALLS"
for prog in cmake ctest make ninja docker dockerd apt-get apt sudo dpkg-query npm node chromium gnuplot ip \
            debootstrap openssl stress-ng setsid fast-discovery-server ccache pgrep; do
  printf '#!/bin/sh\necho "%s $*" >> "%s"\nexit 1\n' "$prog" "$CALLS" > "$SANDBOX/stubs/$prog"
  chmod +x "$SANDBOX/stubs/$prog"
done
export PATH="$SANDBOX/stubs:$PATH" SWARM_BUILD_DIR="$SANDBOX/build" DOCKER="$SANDBOX/stubs/docker"

# The arguments a script needs before its options (positional ones).
SCENARIO="$SRC/deploy/scenarios/paper_delta.yaml"
leading_args() {
  case "$1" in
    deploy/compose_for.sh|deploy/run_swarm.sh|deploy/run_host.sh|deploy/robustness_sweep.sh|deploy/measure_dashboard.sh)
      echo "$SCENARIO";;
    deploy/make_pki.sh) echo "$SCENARIO $SANDBOX/work/pki";;
  esac
}
# The options a script reads with need_value (its own loop; the launchers also lib.sh's launcher_option).
value_options() {
  grep -oE '^ *--[a-z0-9-]+(\|--[a-z0-9-]+)*\) *need_value' "$SRC/$1" | sed -E 's/^ *//; s/\).*//; s/\|/\n/g'
  case "$1" in
    deploy/run_swarm.sh|deploy/run_host.sh)
      grep -oE '^ *--[a-z0-9-]+\) need_value' "$SRC/deploy/lib.sh" | sed -E 's/^ *//; s/\).*//';;
  esac
}

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
nothing_started() {  # WHAT
  if [ -s "$CALLS" ]; then fail "$1 started: $(tr '\n' ';' < "$CALLS")"; : > "$CALLS"; fi
  if [ -n "$(ls -A "$SANDBOX/build")" ]; then fail "$1 wrote into SWARM_BUILD_DIR: $(ls -A "$SANDBOX/build")"; rm -rf "${SANDBOX:?}/build/"*; fi
  if [ -n "$(ls -A "$SANDBOX/work")" ]; then fail "$1 wrote into the working folder: $(ls -A "$SANDBOX/work")"; rm -rf "${SANDBOX:?}/work/"*; fi
}
run() {  # SCRIPT ARGS... -> rc, out, err
  local script="$1"; shift
  ( cd "$SANDBOX/work" && case "$script" in *.py) exec python3 "$SRC/$script" "$@";; *) exec "$SRC/$script" "$@";; esac ) \
    > "$SANDBOX/out" 2> "$SANDBOX/err" < /dev/null
}

cd "$SRC"
mapfile -t SCRIPTS < <(find deploy bench -type f \( -name '*.sh' -o -name '*.py' \) ! -name lib.sh ! -name netns_lib.sh ! -name swarm_engines.sh | sort)
[ ${#SCRIPTS[@]} -ge 20 ] || fail "found only ${#SCRIPTS[@]} scripts under deploy/ and bench/"
checked_options=0
for script in "${SCRIPTS[@]}"; do
  run "$script" --help; rc=$?
  [ $rc -eq 0 ] || fail "$script --help: exit $rc ($(head -c 300 "$SANDBOX/err"))"
  grep -q "$(basename "$script")" "$SANDBOX/out" || fail "$script --help: its usage (naming $(basename "$script")) is not on stdout"
  nothing_started "$script --help"

  case "$script" in *.sh) ;; *) continue;; esac
  # An option that takes a value must go through need_value.
  while IFS= read -r line; do
    fail "$script reads an option value without need_value: $line"
  done < <(grep -nE '^ *--[a-z0-9|-]+\).*shift 2' "$script" | grep -v need_value)
  read -r -a leading <<< "$(leading_args "$script")"
  while IFS= read -r option; do
    [ -n "$option" ] || continue
    checked_options=$((checked_options + 1))
    run "$script" "${leading[@]}" "$option"; rc=$?
    lines=$(wc -l < "$SANDBOX/err")
    [ $rc -eq 2 ] || fail "$script $option (no value): exit $rc, expected 2 ($(head -c 300 "$SANDBOX/err"))"
    [ "$lines" -eq 1 ] || fail "$script $option (no value): $lines lines on stderr, expected 1: $(head -c 300 "$SANDBOX/err")"
    grep -q -- "$option" "$SANDBOX/err" || fail "$script $option (no value): the message does not name the option: $(cat "$SANDBOX/err")"
    nothing_started "$script $option (no value)"
  done < <(value_options "$script" | sort -u)
done
[ $checked_options -ge 60 ] || fail "only $checked_options options with values found: is the need_value pattern still matched?"
echo "${#SCRIPTS[@]} scripts, $checked_options options with a value checked, $failures failure(s)"
[ $failures -eq 0 ]
