#!/usr/bin/env bash
# Turns a run directory written by the ground station (ground_station/recorder.hpp)
# into PNG figures with gnuplot, the counterparts of the paper's Figs. 5-9:
#   trajectories.png     x-y paths, start (x), final position (filled), goal, obstacles (Figs. 5, 7)
#   pair_errors.png      every e_I_J column of errors.csv, L~ = L_d - L, over time (Figs. 6, 8)
#   leader_controls.png  the leader's tau_theta and tau_phi from status.csv (Fig. 9)
#   summary_metrics.png  max/rms pair error and goal error over time, log scale
# The time plots mark every mission change of mission.csv (goal, obstacles,
# formation or leader, after the first mission) with a dashed green line.
# Columns are found by their header names, so any number of vehicles and pairs
# works. Needs only bash, awk (POSIX; mawk is fine), sort and gnuplot.
# Exit codes: 0 figures written (skipped ones are warned about), 1 gnuplot failed
# or no figure could be drawn, 2 bad usage or missing input.
#
# usage: deploy/plot_run.sh RUN_DIR [options]
#
#   RUN_DIR           a run directory (states.csv, errors.csv, status.csv, mission.csv;
#                     summary.json and scenario.yaml are used when present)
#   --out DIR         where the PNG files go (default RUN_DIR/figures)
#   --size WxH        image size in pixels (default 900x650)
#   --zoom S          length of the zoomed first window of leader_controls.png, s (default 5)
#   --terminal T      pngcairo or png (default: pngcairo when gnuplot has it, else png)
#   --max-points N    at most N points per vehicle path and per time series (default 5000)
#   --title TEXT      name shown in the figure titles (default: the scenario name from summary.json)
#   --prefix P        prepend P to the file names (e.g. delta_ gives delta_trajectories.png)
#   -h, --help        this text
#
# Writes trajectories.png, pair_errors.png, leader_controls.png and summary_metrics.png.
# Example: deploy/plot_run.sh runs/paper_delta-20260101-120000-1234 --out docs/figures/delta
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # die, warn, need_value
swarm_script plot_run

RUN_DIR=""; OUT=""; SIZE="900x650"; ZOOM=5; TERM_CHOICE=""; TITLE=""; PREFIX=""; MAX_POINTS=5000
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) show_usage; exit 0;;
    --out) need_value "$@"; OUT="$2"; shift 2;;
    --size) need_value "$@"; SIZE="$2"; shift 2;;
    --zoom) need_value "$@"; ZOOM="$2"; shift 2;;
    --title) need_value "$@"; TITLE="$2"; shift 2;;
    --prefix) need_value "$@"; PREFIX="$2"; shift 2;;
    --terminal) need_value "$@"; TERM_CHOICE="$2"; shift 2;;
    --max-points) need_value "$@"; MAX_POINTS="$2"; shift 2;;
    -*) die "unknown option '$1' (see --help)";;
    *) [ -z "$RUN_DIR" ] || die "only one RUN_DIR, got '$RUN_DIR' and '$1'"; RUN_DIR="$1"; shift;;
  esac
done
[ -n "$RUN_DIR" ] || usage_error
[[ "$SIZE" =~ ^([1-9][0-9]{2,4})x([1-9][0-9]{2,4})$ ]] || die "--size must be WxH in pixels, e.g. 900x650 (got '$SIZE')"
WIDTH="${BASH_REMATCH[1]}"; HEIGHT="${BASH_REMATCH[2]}"
[[ "$ZOOM" =~ ^[0-9]+([.][0-9]+)?$ ]] && [ "$ZOOM" != 0 ] || die "--zoom must be a positive number of seconds (got '$ZOOM')"
[[ "$PREFIX" =~ ^[A-Za-z0-9._-]*$ ]] || die "--prefix may only contain letters, digits, '.', '_' and '-'"
[[ "$MAX_POINTS" =~ ^[1-9][0-9]*$ ]] && [ "$MAX_POINTS" -ge 2 ] || die "--max-points must be a whole number >= 2"

[ -e "$RUN_DIR" ] || die "run directory '$RUN_DIR' does not exist"
[ -d "$RUN_DIR" ] || die "'$RUN_DIR' is not a directory"
missing=()
for f in states.csv errors.csv status.csv mission.csv; do
  [ -f "$RUN_DIR/$f" ] || missing+=("$f")
done
[ ${#missing[@]} -eq 0 ] || die "'$RUN_DIR' is not a complete run directory: missing ${missing[*]} (see ground_station/recorder.hpp)"
command -v gnuplot >/dev/null 2>&1 || die "gnuplot not found: install it with deploy/setup.sh (package gnuplot-nox)"

[ -n "$OUT" ] || OUT="$RUN_DIR/figures"
mkdir -p "$OUT" || die "cannot create output directory '$OUT'"

TMP="$(mktemp -d "${TMPDIR:-/tmp}/plot_run.XXXXXX")" || die "cannot create a temporary directory"
trap 'rm -rf "$TMP"' EXIT

# pngcairo (antialiased, transparency) when this gnuplot has it, else libgd png.
case "$TERM_CHOICE" in
  "") if gnuplot -e "set terminal" 2>&1 | grep -qw pngcairo; then TERM_CHOICE=pngcairo; else TERM_CHOICE=png
        warn "gnuplot has no pngcairo terminal, using png (no transparency)"; fi;;
  pngcairo) gnuplot -e "set terminal" 2>&1 | grep -qw pngcairo || die "this gnuplot has no pngcairo terminal (try --terminal png)";;
  png) ;;
  *) die "--terminal must be pngcairo or png (got '$TERM_CHOICE')";;
esac
if [ "$TERM_CHOICE" = pngcairo ]; then
  TERMINAL="set terminal pngcairo size $WIDTH,$HEIGHT enhanced font 'sans,10' linewidth 1"
  TRANSPARENT=1
else
  TERMINAL="set terminal png size $WIDTH,$HEIGHT enhanced font 'sans,10'"
  TRANSPARENT=0
fi

# Rows after the header line (0 for a missing or header-only file).
data_rows() { awk 'NR > 1 && NF > 0 { n++ } END { print n + 0 }' "$1"; }

# --- what the run is --------------------------------------------------------
RUN_NAME="$(basename "$(cd "$RUN_DIR" && pwd)")"
SCENARIO_NAME=""
SETTLED_AT=""
if [ -f "$RUN_DIR/summary.json" ]; then
  SCENARIO_NAME="$(sed -n 's/^ *"scenario": *"\([^"]*\)".*/\1/p' "$RUN_DIR/summary.json" | head -1)"
  SETTLED_AT="$(sed -n 's/^ *"settled_at_s": *\([-0-9.eE+]*\).*/\1/p' "$RUN_DIR/summary.json" | head -1)"
fi
LABEL="${TITLE:-${SCENARIO_NAME:-$RUN_NAME}}"
# gnuplot's enhanced text treats _ ^ @ & { } as markup: escape them in free text.
gp_text() { printf '%s' "$1" | sed -e 's/[_^@&{}]/\\&/g' -e "s/'/''/g"; }
LABEL_GP="$(gp_text "$LABEL")"

# The outermost nested-saturation bound (= bound on |tau|) from the copied scenario.
TAU_BOUND=""; BOUNDS_ORDER=""
if [ -f "$RUN_DIR/scenario.yaml" ]; then
  read -r TAU_BOUND BOUNDS_ORDER < <(awk '
    /^[^ #]/ { in_ns = 0 }
    /nested_saturation:/ { in_ns = 1; next }
    in_ns && /^ *bounds:/ { s = $0; sub(/^[^[]*\[/, "", s); sub(/\].*/, "", s); n = split(s, b, /[ ,]+/);
                            k = 0; for (i = 1; i <= n; i++) if (b[i] != "") v[++k] = b[i] }
    in_ns && /^ *bounds_order:/ { o = $2 }
    END { if (k == 0) exit; if (o == "") o = "b1_innermost"; print (o == "b1_outermost" ? v[1] : v[k]), o }
  ' "$RUN_DIR/scenario.yaml")
fi

PALETTE="0x1f77b4, 0xd62728, 0x2ca02c, 0xff7f0e, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf, 0xbcbd22, 0x7f7f7f"
NCOLORS=10
PRODUCED=()

# Runs a gnuplot script from $TMP; the PNG is written in $TMP and moved to $OUT
# (so no user path has to be quoted inside gnuplot).
run_gnuplot() {  # name
  local name="$1"
  if ! (cd "$TMP" && gnuplot "$name.gp" > "$name.gplog" 2>&1); then
    echo "plot_run: gnuplot failed on $name.png:" >&2
    sed 's/^/  /' "$TMP/$name.gplog" >&2
    return 1
  fi
  [ -s "$TMP/$name.png" ] || { echo "plot_run: gnuplot wrote no $name.png" >&2; sed 's/^/  /' "$TMP/$name.gplog" >&2; return 1; }
  mv -f "$TMP/$name.png" "$OUT/$PREFIX$name.png" || { echo "plot_run: cannot write $OUT/$PREFIX$name.png" >&2; return 1; }
  PRODUCED+=("$OUT/$PREFIX$name.png")
}
FAILED=0

# --- mission: leader, goals, obstacles --------------------------------------
# goals.dat: revision x y of every goal row with a goal; goal_final.dat: x y of the last goal row
# if it sets a goal; goals_prev.dat: the goals before it (all of them if the goal was cleared).
# obst_final.dat / obst_prev.dat: x y radius of the last obstacle set / of earlier sets.
awk -F, -v dir="$TMP" '
  NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i
            if (!("item" in c) || !("revision" in c)) { print "plot_run: mission.csv has no item/revision columns" > "/dev/stderr"; bad = 1; exit 3 }
            next }
  NF == 0 { next }
  $c["item"] == "goal" { last_goal = ($c["goal_x"] != "") ? $c["goal_x"] " " $c["goal_y"] : ""
                         if (last_goal != "") { ng++; g[ng] = $c["revision"] " " last_goal } }
  $c["item"] == "obstacle" { r = $c["revision"] + 0; n++; rev[n] = r; o[n] = $c["obstacle_x"] " " $c["obstacle_y"] " " $c["obstacle_radius"]
                             if (r > maxrev) maxrev = r }
  $c["item"] == "obstacles" { r = $c["revision"] + 0; if (r > maxrev) maxrev = r }
  $c["item"] == "formation" { if (leader == "") leader = $c["leader"]
                              if ($c["leader"] != leader && change == "") change = $1
                              if ($c["leader"] != cur_leader) { nl++; lid[nl] = $c["leader"]; lt[nl] = $1; cur_leader = $c["leader"] } }
  END { if (bad) exit 3
        printf "" > (dir "/obst_final.dat"); printf "" > (dir "/obst_prev.dat")
        for (i = 1; i <= n; i++) print o[i] > (dir "/" (rev[i] == maxrev ? "obst_final.dat" : "obst_prev.dat"))
        printf "" > (dir "/goals.dat"); printf "" > (dir "/goals_prev.dat")
        for (i = 1; i <= ng; i++) {
          print g[i] > (dir "/goals.dat")
          if (i < ng || last_goal == "") print g[i] > (dir "/goals_prev.dat")
        }
        if (last_goal != "") print last_goal > (dir "/goal_final.dat")
        print leader > (dir "/leader"); print change > (dir "/leader_change")
        printf "" > (dir "/leaders")
        for (i = 1; i <= nl; i++) print lid[i], lt[i], (i < nl ? lt[i + 1] : "") > (dir "/leaders") }
' "$RUN_DIR/mission.csv" || die "cannot use $RUN_DIR/mission.csv"
LEADER="$(cat "$TMP/leader")"

# Mission changes (goal, obstacles, formation or leader) after the recorder's
# first mission rows: a dashed vertical line and a label on the time plots.
# marks.gp sets them (tags 100...), marks_off.gp removes them (zoomed panels).
awk -F, '
  NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  NF == 0 { next }
  { t = $1; item = $c["item"]; if (item == "obstacle") item = "obstacles"
    if (first == "") first = t
    if (t + 0 <= first + 0) next
    if (!(t in seen)) { n++; order[n] = t; seen[t] = "" }
    if (index("+" seen[t] "+", "+" item "+") == 0) seen[t] = seen[t] (seen[t] == "" ? "" : "+") item }
  END { for (i = 1; i <= n && i <= 40; i++) print order[i], seen[order[i]] }
' "$RUN_DIR/mission.csv" > "$TMP/mission_changes"
: > "$TMP/marks_off.gp"
awk -v off="$TMP/marks_off.gp" '{ tag = 100 + NR
       printf "set arrow %d from %s, graph 0 to %s, graph 1 nohead lc rgb \"#2ca02c\" dt 2 lw 1.2 front\n", tag, $1, $1
       printf "set label %d \"%s at %s s\" at %s, graph 0.03 rotate by 90 left offset -0.7,0 font \",8\" tc rgb \"#2ca02c\" front\n", tag, $2, $1, $1
       printf "unset arrow %d; unset label %d\n", tag, tag > off }' "$TMP/mission_changes" > "$TMP/marks.gp"
NMARKS=$(wc -l < "$TMP/mission_changes")
[ -z "$(cat "$TMP/leader_change")" ] || warn "the leader changes at t = $(cat "$TMP/leader_change") s; leader_controls.png shows the first leader, vehicle $LEADER"

# --- (a) trajectories --------------------------------------------------------
# traj.dat: one block per vehicle (sorted by id), "x y" rows, blocks split by two blank lines.
# ends.dat: order id x0 y0 xf yf.
# trajectory_data: states_sorted, traj.dat, ends.dat, traj_range; fails (warned) when there is nothing to draw.
trajectory_data() {
  if [ "$(data_rows "$RUN_DIR/states.csv")" -eq 0 ]; then
    warn "states.csv has no rows: skipping trajectories.png"; return 1
  fi
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i
                     if (!("t" in c) || !("id" in c) || !("x" in c) || !("y" in c)) { print "plot_run: states.csv lacks t/id/x/y columns" > "/dev/stderr"; exit 3 }
                     next }
           NF > 1 && $c["x"] ~ /^[-+]?[0-9.]+([eE][-+]?[0-9]+)?$/ && $c["y"] ~ /^[-+]?[0-9.]+([eE][-+]?[0-9]+)?$/ {
             print $c["id"], $c["t"], $c["x"], $c["y"] }' "$RUN_DIR/states.csv" \
    | sort -s -k1,1n -k2,2g > "$TMP/states_sorted" || die "cannot use $RUN_DIR/states.csv"
  [ -s "$TMP/states_sorted" ] || { warn "states.csv has no numeric x/y rows: skipping trajectories.png"; return 1; }
  awk -v maxp="$MAX_POINTS" -v traj="$TMP/traj.dat" -v ends="$TMP/ends.dat" -v range="$TMP/traj_range" '
    function finish() {
      if (kept != last) print last > traj
      print k - 1, cur, x0, y0, xl, yl > ends
      printf "\n\n" > traj
    }
    NR == FNR { cnt[$1]++; next }
    !started || $1 != cur {
      if (started) finish()
      cur = $1; started = 1; k++; i = 0; kept = ""
      step = int((cnt[cur] + maxp - 2) / (maxp - 1)); if (step < 1) step = 1
      x0 = $3; y0 = $4
    }
    {
      row = $3 " " $4
      if (i % step == 0) { print row > traj; kept = row }
      last = row; xl = $3; yl = $4; i++
      if (!init || $3 < xmin) xmin = $3; if (!init || $3 > xmax) xmax = $3
      if (!init || $4 < ymin) ymin = $4; if (!init || $4 > ymax) ymax = $4; init = 1
    }
    END { if (started) finish(); print xmin, xmax, ymin, ymax > range }
  ' "$TMP/states_sorted" "$TMP/states_sorted"
}

# Plot range (XMIN XMAX YMIN YMAX): paths, goals and obstacle discs, padded; equal scale via "size ratio -1".
trajectory_range() {
  read -r XMIN XMAX YMIN YMAX < "$TMP/traj_range"
  read -r XMIN XMAX YMIN YMAX < <(awk -v a="$XMIN" -v b="$XMAX" -v c="$YMIN" -v d="$YMAX" '
    FILENAME ~ /goals.dat$/ { x = $2; y = $3; if (x < a) a = x; if (x > b) b = x; if (y < c) c = y; if (y > d) d = y; next }
    { r = $3; if ($1 - r < a) a = $1 - r; if ($1 + r > b) b = $1 + r; if ($2 - r < c) c = $2 - r; if ($2 + r > d) d = $2 + r }
    END { s = (b - a > d - c) ? b - a : d - c; p = 0.06 * s; if (p < 0.3) p = 0.3
          printf "%.6g %.6g %.6g %.6g\n", a - p, b + p, c - p, d + p }
  ' "$TMP/goals.dat" "$TMP/obst_final.dat" "$TMP/obst_prev.dat")
}

# collisions.dat: x y of each collision event's vehicle at the event time (events.csv is optional); NCOLL of them.
# edges.dat: dotted lines between the final positions of the errors.csv pairs (small swarms only).
collisions_and_edges() {
  : > "$TMP/collisions.dat"
  if [ -f "$RUN_DIR/events.csv" ] && [ "$(data_rows "$RUN_DIR/events.csv")" -gt 0 ]; then
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
             ("kind" in c) && $c["kind"] ~ /^collision/ && n < 500 { n++; print $c["vehicle"], $c["t"] }' "$RUN_DIR/events.csv" > "$TMP/events"
    awk 'FILENAME ~ /events$/ { n++; et[n] = $2; best[n] = -1; of[$1] = of[$1] " " n; next }
         ($1 in of) { m = split(of[$1], list, " ")
           for (k = 1; k <= m; k++) { i = list[k]; d = $2 - et[i]; if (d < 0) d = -d
             if (best[i] < 0 || d < best[i]) { best[i] = d; bx[i] = $3; by[i] = $4 } } }
         END { for (i = 1; i <= n; i++) if (best[i] >= 0) print bx[i], by[i] }' "$TMP/events" "$TMP/states_sorted" > "$TMP/collisions.dat"
  fi
  NCOLL=$(wc -l < "$TMP/collisions.dat")
  head -1 "$RUN_DIR/errors.csv" | tr ',' '\n' | awk -F_ '/^e_[0-9]+_[0-9]+$/ { print $2, $3 }' > "$TMP/pairs"
  : > "$TMP/edges.dat"
  if [ "$(wc -l < "$TMP/pairs")" -le 15 ]; then
    awk 'NR == FNR { x[$2] = $5; y[$2] = $6; next } ($1 in x) && ($2 in x) { print x[$1], y[$1]; print x[$2], y[$2]; print "" }' \
      "$TMP/ends.dat" "$TMP/pairs" > "$TMP/edges.dat"
  fi
}

# trajectories.gp from the data files above.
trajectories_script() {
  {
    echo "$TERMINAL"
    echo "set output 'trajectories.png'"
    echo "array C[$NCOLORS] = [$PALETTE]"
    echo "set title 'Trajectories in the x-y plane: $LABEL_GP' font ',12'"
    echo "set xlabel 'x (m)'; set ylabel 'y (m)'"
    echo "set size ratio -1"
    echo "set xrange [$XMIN:$XMAX]; set yrange [$YMIN:$YMAX]"
    echo "set grid lc rgb '#dddddd'"
    echo "set key outside right top samplen 2 spacing 1.1 font ',9'"
    if [ "$TRANSPARENT" -eq 1 ]; then
      echo "set style fill transparent solid 0.30 border"
      PREV_FILL="fc rgb '#b0b0b0' fs transparent solid 0.15 border lc rgb '#909090'"
    else
      echo "set style fill solid 0.5 border"
      PREV_FILL="fs empty border lc rgb '#b0b0b0'"
    fi
    # Drawing order = layering (obstacles under paths, final markers on top); the key
    # lists the vehicles first, then the markers, then the obstacles.
    printf "plot "
    [ -s "$TMP/obst_prev.dat" ] && printf "'obst_prev.dat' using 1:2:3 with circles %s dt 2 notitle, \\\\\n  " "$PREV_FILL"
    [ -s "$TMP/obst_final.dat" ] && printf "'obst_final.dat' using 1:2:3 with circles lc rgb '#606060' notitle, \\\\\n  "
    [ -s "$TMP/edges.dat" ] && printf "'edges.dat' using 1:2 with lines lc rgb '#888888' dt 3 lw 1 notitle, \\\\\n  "
    awk -v nc="$NCOLORS" '
      FILENAME ~ /leaders$/ { n++; s = (n == 1 && $3 == "") ? "leader" : ($3 == "" ? "leader from " $2 " s" : "leader " $2 "-" $3 " s")
                  note[$1] = (note[$1] == "" ? s : note[$1] ", " s); next }
      {
      t = "vehicle " $2 (($2 in note) ? " (" note[$2] ")" : "")
      dt = 1 + int($1 / nc)
      printf "'"'"'traj.dat'"'"' index %d using 1:2 with lines lw 1.6 dt %d lc rgb C[%d] title '"'"'%s'"'"', \\\n  ", $1, dt, ($1 % nc) + 1, t }' "$TMP/leaders" "$TMP/ends.dat"
    [ -s "$TMP/goals_prev.dat" ] && echo "'goals_prev.dat' using 2:3 with points pt 3 ps 2.2 lw 1.5 lc rgb '#c8a000' title 'goal (earlier)', \\"
    [ -s "$TMP/goal_final.dat" ] && echo "'goal_final.dat' using 1:2 with points pt 3 ps 3.4 lw 2.5 lc rgb 'black' title 'goal', \\"
    echo "'ends.dat' using 3:4:(C[int(\$1) % $NCOLORS + 1]) with points pt 2 ps 1.6 lw 2 lc rgb variable notitle, \\"
    echo "  'ends.dat' using 5:6:(C[int(\$1) % $NCOLORS + 1]) with points pt 7 ps 1.9 lc rgb variable notitle, \\"
    echo "  'ends.dat' using 5:6 with points pt 6 ps 1.9 lw 1 lc rgb 'black' notitle, \\"
    [ "$NCOLL" -gt 0 ] && echo "  'collisions.dat' using 1:2 with points pt 6 ps 2.6 lw 2 lc rgb '#e00000' title 'collision event ($NCOLL)', \\"
    echo "  keyentry with points pt 2 ps 1.6 lw 2 lc rgb 'black' title 'start', \\"
    printf "  keyentry with points pt 7 ps 1.9 lc rgb 'black' title 'final position'"
    [ -s "$TMP/edges.dat" ] && printf ", \\\\\n  keyentry with lines lc rgb '#888888' dt 3 lw 1 title 'final formation'"
    [ -s "$TMP/obst_final.dat" ] && printf ", \\\\\n  keyentry with boxes lc rgb '#606060' title 'obstacle (true radius)'"
    [ -s "$TMP/obst_prev.dat" ] && printf ", \\\\\n  keyentry with boxes %s dt 2 title 'obstacle (earlier)'" "$PREV_FILL"
    echo
  } > "$TMP/trajectories.gp"
}

plot_trajectories() {
  trajectory_data || return 0
  trajectory_range
  collisions_and_edges
  trajectories_script
  run_gnuplot trajectories || FAILED=1
}
plot_trajectories

# --- (b) pair errors ---------------------------------------------------------
ERROR_ROWS=$(data_rows "$RUN_DIR/errors.csv")
if [ "$ERROR_ROWS" -eq 0 ]; then
  warn "errors.csv has no rows: skipping pair_errors.png and summary_metrics.png"
else
  # "column i j" for every e_I_J column, in header order.
  head -1 "$RUN_DIR/errors.csv" | tr -d '\r' | tr ',' '\n' | awk -F_ '/^e_[0-9]+_[0-9]+$/ { print NR, $2, $3 }' > "$TMP/pair_cols"
  NPAIRS=$(wc -l < "$TMP/pair_cols")
  EVERY=$(( (ERROR_ROWS + MAX_POINTS - 1) / MAX_POINTS )); [ "$EVERY" -ge 1 ] || EVERY=1
  TCOL=$(head -1 "$RUN_DIR/errors.csv" | tr -d '\r' | tr ',' '\n' | awk '$0 == "t" { print NR; exit }')
  [ -n "$TCOL" ] || die "errors.csv has no t column"
  ln -s "$(cd "$RUN_DIR" && pwd)/errors.csv" "$TMP/errors.csv"
  # Time range of the data (explicit, so the axis starts and ends at the first and last sample).
  read -r ET0 ET1 < <(awk -F, -v c="$TCOL" 'NR > 1 && $c != "" { if (!n++) a = $c; b = $c } END { if (b == a) b = a + 1; print a, b }' "$RUN_DIR/errors.csv")
  if [ "$NPAIRS" -eq 0 ]; then
    warn "errors.csv has no e_I_J columns: skipping pair_errors.png"
  else
    {
      echo "$TERMINAL"
      echo "set output 'pair_errors.png'"
      echo "array C[$NCOLORS] = [$PALETTE]"
      echo "set datafile separator ','"
      echo "set title 'Distance errors L̃_{ij} = L_{ij,d} − L_{ij}: $LABEL_GP' font ',12'"
      echo "set xlabel 't (s)'; set ylabel 'L̃_{ij} (m)'"
      echo "set grid lc rgb '#dddddd'"
      echo "set key outside right top font ',9'"
      echo "set xrange [$ET0:$ET1]"
      echo "load 'marks.gp'"
      if [ -n "$SETTLED_AT" ] && [ "$SETTLED_AT" != "null" ]; then
        echo "set arrow from $SETTLED_AT, graph 0 to $SETTLED_AT, graph 1 nohead lc rgb '#999999' dt 4"
        echo "set label 'settled at $SETTLED_AT s' at $SETTLED_AT, graph 0.97 left offset 0.5,0 font ',9' tc rgb '#666666'"
      fi
      printf "plot "
      if [ "$NPAIRS" -le 12 ]; then
        awk -v t="$TCOL" -v nc="$NCOLORS" -v ev="$EVERY" '{ k = NR - 1
          printf "'"'"'errors.csv'"'"' using %d:%d every %d with lines lw 1.5 dt %d lc rgb C[%d] title '"'"'L̃_{%s,%s}'"'"', \\\n  ", t, $1, ev, 1 + int(k / nc), (k % nc) + 1, $2, $3 }' "$TMP/pair_cols"
      else
        awk -v t="$TCOL" -v nc="$NCOLORS" -v ev="$EVERY" '{ k = NR - 1
          printf "'"'"'errors.csv'"'"' using %d:%d every %d with lines lw 0.8 lc rgb C[%d] notitle, \\\n  ", t, $1, ev, (k % nc) + 1 }' "$TMP/pair_cols"
        echo "keyentry with lines lw 0.8 lc rgb C[1] title '$NPAIRS pairs (one line each)', \\"
        printf "  "
      fi
      echo "0 with lines lc rgb 'black' lw 1 dt 2 title 'zero'"
    } > "$TMP/pair_errors.gp"
    run_gnuplot pair_errors || FAILED=1
  fi

  # --- (d) summary metrics (log scale) ---------------------------------------
  read -r MAXC RMSC GOALC < <(head -1 "$RUN_DIR/errors.csv" | tr -d '\r' | tr ',' '\n' | awk '
    $0 == "max_error" { m = NR } $0 == "rms_error" { r = NR } $0 == "goal_error" { g = NR }
    END { print (m ? m : 0), (r ? r : 0), (g ? g : 0) }')
  if [ "$MAXC" -eq 0 ] && [ "$GOALC" -eq 0 ]; then
    warn "errors.csv has no max_error/goal_error columns: skipping summary_metrics.png"
  else
    {
      echo "$TERMINAL"
      echo "set output 'summary_metrics.png'"
      echo "set datafile separator ','"
      echo "set title 'Formation and goal error: $LABEL_GP' font ',12'"
      echo "set xlabel 't (s)'; set ylabel 'error (m), log scale'"
      echo "set logscale y; set format y '10^{%T}'"
      echo "set grid lc rgb '#dddddd'; set grid mytics"
      echo "set key outside right top font ',9'"
      echo "set xrange [$ET0:$ET1]"
      echo "load 'marks.gp'"
      echo "pos(v) = (v > 0 ? v : NaN)"
      if [ -n "$SETTLED_AT" ] && [ "$SETTLED_AT" != "null" ]; then
        echo "set arrow from $SETTLED_AT, graph 0 to $SETTLED_AT, graph 1 nohead lc rgb '#999999' dt 4"
        echo "set label 'settled at $SETTLED_AT s' at $SETTLED_AT, graph 0.97 left offset 0.5,0 font ',9' tc rgb '#666666'"
      fi
      printf "plot "
      [ "$MAXC" -gt 0 ] && printf "'errors.csv' using %d:(pos(\$%d)) every $EVERY with lines lw 1.6 lc rgb '#d62728' title 'max pair error |L̃|', \\\\\n  " "$TCOL" "$MAXC"
      [ "$RMSC" -gt 0 ] && printf "'errors.csv' using %d:(pos(\$%d)) every $EVERY with lines lw 1.2 lc rgb '#ff9896' title 'rms pair error', \\\\\n  " "$TCOL" "$RMSC"
      [ "$GOALC" -gt 0 ] && printf "'errors.csv' using %d:(pos(\$%d)) every $EVERY with lines lw 1.6 lc rgb '#1f77b4' title 'goal error (leader)', \\\\\n  " "$TCOL" "$GOALC"
      echo "0.1 with lines lc rgb '#555555' dt 2 title '0.1 m', 0.05 with lines lc rgb '#555555' dt 3 title '0.05 m'"
    } > "$TMP/summary_metrics.gp"
    run_gnuplot summary_metrics || FAILED=1
  fi
fi

# --- (c) leader controls -----------------------------------------------------
if [ "$(data_rows "$RUN_DIR/status.csv")" -eq 0 ]; then
  warn "status.csv has no rows: skipping leader_controls.png"
elif [ -z "$LEADER" ]; then
  warn "mission.csv has no formation row with a leader: skipping leader_controls.png"
else
  awk -F, -v id="$LEADER" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i
                                     if (!("tau_theta" in c) || !("tau_phi" in c) || !("id" in c) || !("t" in c)) { print "plot_run: status.csv lacks t/id/tau_theta/tau_phi columns" > "/dev/stderr"; exit 3 }
                                     next }
                           $c["id"] == id { print $c["t"], $c["tau_theta"], $c["tau_phi"] }' "$RUN_DIR/status.csv" \
    | sort -s -k1,1g > "$TMP/leader.dat" || die "cannot use $RUN_DIR/status.csv"
  if [ ! -s "$TMP/leader.dat" ]; then
    warn "status.csv has no rows for the leader, vehicle $LEADER: skipping leader_controls.png"
  else
    read -r T0 T1 LROWS < <(awk 'NR == 1 { a = $1 } { b = $1 } END { print a, b, NR }' "$TMP/leader.dat")
    LEVERY=$(( (LROWS + MAX_POINTS - 1) / MAX_POINTS )); [ "$LEVERY" -ge 1 ] || LEVERY=1
    ZEND=$(awk -v a="$T0" -v z="$ZOOM" -v b="$T1" 'BEGIN { e = a + z; if (e > b) e = b; if (e <= a) e = a + 1; print e }')
    {
      echo "$TERMINAL"
      echo "set output 'leader_controls.png'"
      echo "set multiplot layout 2,2 rowsfirst margins 0.08,0.98,0.1,0.9 spacing 0.08,0.13 title 'Control inputs of the leader (vehicle $LEADER): $LABEL_GP' font ',12'"
      echo "set grid lc rgb '#dddddd'"
      echo "set key top right font ',9' opaque"
      echo "set xlabel 't (s)'"
      if [ -n "$TAU_BOUND" ]; then
        BOUND_PLOT=", $TAU_BOUND with lines lc rgb '#888888' dt 2 title '±$TAU_BOUND bound', -$TAU_BOUND with lines lc rgb '#888888' dt 2 notitle"
        echo "set label 1 'dashed: ±$TAU_BOUND rad/s², the outermost saturation bound ($(gp_text "$BOUNDS_ORDER")), which bounds |τ|' at screen 0.5, screen 0.015 center font ',9' tc rgb '#555555'"
      else
        BOUND_PLOT=""
      fi
      echo "set offsets 0, 0, graph 0.3, graph 0.06"
      for axis in theta phi; do
        col=2; color="#1f77b4"; sym="τ_θ"; name="pitch input τ_θ (eq. 49)"
        [ $axis = phi ] && { col=3; color="#d62728"; sym="τ_φ"; name="roll input τ_φ (eq. 57)"; }
        echo "set ylabel '$sym (rad/s²)'"
        echo "set title '$name, whole run' font ',10'"
        echo "set xrange [$T0:$T1]"
        echo "load 'marks.gp'"
        echo "plot 'leader.dat' using 1:$col every $LEVERY with lines lw 1.3 lc rgb '$color' title '$sym'$BOUND_PLOT"
        echo "set title '$name, first $(awk -v a="$T0" -v b="$ZEND" 'BEGIN { printf "%g", b - a }') s' font ',10'"
        echo "set xrange [$T0:$ZEND]"
        echo "load 'marks_off.gp'"
        echo "plot 'leader.dat' using 1:$col with lines lw 1.5 lc rgb '$color' title '$sym'$BOUND_PLOT"
      done
      echo "unset multiplot"
    } > "$TMP/leader_controls.gp"
    run_gnuplot leader_controls || FAILED=1
  fi
fi

for f in "${PRODUCED[@]}"; do echo "plot_run: wrote $f"; done
[ "$NMARKS" -eq 0 ] || echo "plot_run: $NMARKS mission change(s) marked on the time plots"
[ ${#PRODUCED[@]} -gt 0 ] || { echo "plot_run: no figure could be drawn from '$RUN_DIR'" >&2; exit 1; }
exit $FAILED
