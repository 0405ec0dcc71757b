# shellcheck shell=bash
# What the deploy/ and bench/ scripts share. Source it, never run it:
#   source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"            # from deploy/
#   source "$(dirname "${BASH_SOURCE[0]}")/../deploy/lib.sh"  # from bench/
#   swarm_script NAME
# Then:
#   ROOT                  the repository (this file's parent directory)
#   BUILD                 $SWARM_BUILD_DIR, else ROOT/build (a script may override it)
#   die MSG               "NAME: MSG" on stderr, exit 2 (bad usage or input)
#   fail MSG              "NAME: MSG" on stderr, exit 1 (a run that went wrong)
#   warn MSG              "NAME: warning: MSG" on stderr
#   need_value "$@"       in an option loop, before `shift 2`: dies unless the
#                         option in $1 has a value in $2 (not another --option)
#   require_exes EXE...   dies unless each BUILD/EXE is an executable (build hint)
#   stop_pids GRACE PID...  SIGTERM to each, up to GRACE seconds for all to end,
#                         then SIGKILL to what is left (`wait PID` afterwards
#                         still gives each one's exit code)
#   exit_note CODE LOG    "ended with exit code CODE: <the first error line of LOG>"
#   launcher_option "$@"  in run_swarm.sh's and run_host.sh's option loops: the
#                         options both launchers take (--clock --duration
#                         --domain --out --run-dir --build-dir --quiet); sets
#                         CLOCK DURATION DOMAIN OUT RUN_DIR BUILD QUIET, and
#                         OPT_SHIFT to the words it used (0: not one of them)
#   check_launcher_options  the checks of those values (DOMAIN, DURATION may be empty)
#   show_usage            the script's help: its header comment (the lines after
#                         the #! line, up to the first line that is not a comment)
#   help_if_asked "$@"    -h or --help as the first argument: show_usage, exit 0
#   usage_error           show_usage on stderr, exit 2 (no arguments where some are needed)
#   check_scenario_file F dies unless F is an existing file
#   read_scenario_ids F   IDS: the vehicle ids of scenario F, from sim_world --print-ids
#                         (sim_world --check's script form: a bad file ends here with its one line, exit 2)
#   read_scenario_duration F   DURATION, unless already set: F's run.duration_s (sim_world)

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${SWARM_BUILD_DIR:-$ROOT/build}"
SWARM_SCRIPT="${SWARM_SCRIPT:-$(basename "$0" .sh)}"

swarm_script() { SWARM_SCRIPT="$1"; }

show_usage() {
  sed -n '2,$ { /^#/!q; s/^# \{0,1\}//; p; }' "$0"
}
help_if_asked() {
  case "${1:-}" in -h|--help) show_usage; exit 0;; esac
}
usage_error() { show_usage >&2; exit 2; }
die() { echo "$SWARM_SCRIPT: $*" >&2; exit 2; }
fail() { echo "$SWARM_SCRIPT: $*" >&2; exit 1; }
warn() { echo "$SWARM_SCRIPT: warning: $*" >&2; }

# ctest_retried LOG: the tests that failed a first attempt in a ctest log of
# a `--repeat until-pass:2` run (one name a line; nothing if none did).
ctest_retried() {
  grep -E '^ *[0-9]+/[0-9]+ Test +#[0-9]+: .*\*\*\*(Failed|Timeout|Exception)' "$1" |
    sed -E 's/^.*Test +#[0-9]+: ([^ ]+).*$/\1/' | sort -u || true
}

need_value() {
  # A bare `shift 2` with one argument left shifts nothing, and the loop spins
  # forever on the same option: check first.
  if [ $# -lt 2 ] || [[ "$2" == --* ]]; then die "$1 needs a value (see --help)"; fi
}

require_exes() {
  local exe
  for exe in "$@"; do
    [ -x "$BUILD/$exe" ] || die "$BUILD/$exe not found: build first (cmake -S . -B build && cmake --build build -j2)"
  done
}

stop_pids() {
  local grace="$1" pid alive _
  shift
  [ $# -gt 0 ] || return 0
  for pid in "$@"; do kill -TERM "$pid" 2>/dev/null; done
  for _ in $(seq $((${grace%.*} * 10 + 1))); do
    alive=0
    for pid in "$@"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for pid in "$@"; do kill -KILL "$pid" 2>/dev/null; done
  return 0
}

exit_note() {
  local code="$1" log="$2" line=""
  if [ -f "$log" ]; then
    # The process's own one-line error (spdlog "[error]" or a plain message), else its last line.
    line="$(grep -a -m1 -E '\[(error|critical)\]|^[a-z_]+: ' "$log" 2>/dev/null || true)"
    [ -n "$line" ] || line="$(tail -n 1 "$log" 2>/dev/null)"
  fi
  echo "ended with exit code $code${line:+: $line}"
}

launcher_option() {
  OPT_SHIFT=2
  case "$1" in
    --clock) need_value "$@"; CLOCK="$2";;
    --duration) need_value "$@"; DURATION="$2";;
    --domain) need_value "$@"; DOMAIN="$2";;
    --out) need_value "$@"; OUT="$2";;
    --run-dir) need_value "$@"; RUN_DIR="$2";;
    --build-dir) need_value "$@"; BUILD="$2";;
    --quiet) QUIET="--quiet"; OPT_SHIFT=1;;
    *) OPT_SHIFT=0;;
  esac
}

check_launcher_options() {
  case "$CLOCK" in lockstep|realtime) ;; *) die "--clock must be lockstep or realtime";; esac
  [ -z "$DOMAIN" ] || { [[ "$DOMAIN" =~ ^[0-9]+$ ]] && [ "$DOMAIN" -le 232 ]; } || die "--domain must be 0..232"
  [ -z "$DURATION" ] || [[ "$DURATION" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--duration must be a number of seconds (got '$DURATION')"
}

check_scenario_file() {
  [ -e "$1" ] || die "scenario file '$1' not found"
  [ -f "$1" ] || die "scenario '$1' is not a file"
}

read_scenario_ids() {
  require_exes sim_world/sim_world
  local text
  text="$("$BUILD/sim_world/sim_world" --print-ids "$1")" || exit $?
  mapfile -t IDS <<< "$text"
}

read_scenario_duration() {
  require_exes sim_world/sim_world
  local duration
  duration="$("$BUILD/sim_world/sim_world" --print-duration "$1")" || exit $?  # checked even when DURATION is set
  [ -n "${DURATION:-}" ] || DURATION="$duration"
}
