#!/usr/bin/env bash
# Measures the dashboard: a realtime swarm with ground_station serve, the page
# open in headless chromium (tests/browser/measure_page.cjs) for SECONDS; prints
# the page's update and frame rates and the server's CPU (its utime + stime
# over the same window, from /proc), with the load average.
#   deploy/measure_dashboard.sh SCENARIO.yaml [--seconds S] [--domain N] [--port P]
#                               [--agents-per-process N] [--screenshot FILE] [--browser-nice N]
# --browser-nice N: the browser at nice N (-10: above the swarm's processes,
# as a browser on its own machine would be; negative values need root).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
swarm_script measure_dashboard
[ $# -ge 1 ] || usage_error
help_if_asked "$@"
SCENARIO="$1"; shift
check_scenario_file "$SCENARIO"
SECONDS_=20; DOMAIN=106; PORT=18106; PER_PROC=1; SHOT=""; NICE=0
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) need_value "$@"; SECONDS_="$2"; shift 2;;
    --domain) need_value "$@"; DOMAIN="$2"; shift 2;;
    --port) need_value "$@"; PORT="$2"; shift 2;;
    --agents-per-process) need_value "$@"; PER_PROC="$2"; shift 2;;
    --screenshot) need_value "$@"; SHOT="$2"; shift 2;;
    --browser-nice) need_value "$@"; NICE="$2"; shift 2;;
    -h|--help) show_usage; exit 0;;
    *) die "unknown option '$1' (see --help)";;
  esac
done
[[ "$NICE" =~ ^-?[0-9]+$ ]] && [ "$NICE" -ge -20 ] && [ "$NICE" -le 19 ] || die "--browser-nice must be a whole number from -20 to 19"
OUT="$(mktemp -d /tmp/measure_dashboard.XXXXXX)"
"$ROOT/deploy/run_swarm.sh" "$SCENARIO" --clock realtime --duration $((SECONDS_ * 3 + 60)) --domain "$DOMAIN" \
  --agents-per-process "$PER_PROC" --dashboard "$PORT" --run-dir "$OUT/run" --quiet > "$OUT/run_swarm.log" 2>&1 &
RUN_PID=$!
# TERM, not INT: a background job of a script ignores SIGINT.
trap 'kill -TERM $RUN_PID 2>/dev/null; wait $RUN_PID 2>/dev/null' EXIT
for _ in $(seq 300); do grep -q "dashboard at" "$OUT/run_swarm.log" && break; sleep 0.2; done
SERVE_PID="$(pgrep -f "ground_station --domain $DOMAIN .*serve" | head -1)"
[ -n "$SERVE_PID" ] || die "the dashboard did not start: $(cat "$OUT/run_swarm.log")"
ticks() { awk '{print $14 + $15}' "/proc/$SERVE_PID/stat"; }
HZ="$(getconf CLK_TCK)"
nice -n "$NICE" node "$ROOT/tests/browser/measure_page.cjs" "http://127.0.0.1:$PORT/" "$SECONDS_" $SHOT > "$OUT/page.json" &
PAGE_PID=$!
sleep 5  # the page loaded and polling
t0="$(ticks)"; w0="$(date +%s.%N)"
sleep $((SECONDS_ - 6))
t1="$(ticks)"; w1="$(date +%s.%N)"
wait $PAGE_PID
cpu="$(awk -v a="$t0" -v b="$t1" -v w0="$w0" -v w1="$w1" -v hz="$HZ" 'BEGIN { printf "%.1f", 100 * (b - a) / hz / (w1 - w0) }')"
echo "measure_dashboard: $(basename "$SCENARIO" .yaml): page $(cat "$OUT/page.json"); server CPU ${cpu}% of one core; load average $(cut -d' ' -f1-3 /proc/loadavg)"
