#!/usr/bin/env bash
# Plots where the formation breaks: for each sweep directory written by
# deploy/robustness_sweep.sh, its boundary.dat (per drop rate, the largest
# delay at which every run was ok and the first delay at which one failed)
# as a band in the delay x drop plane, several sweeps on one figure.
#
# usage: deploy/plot_boundary.sh OUT.png SWEEP_DIR [SWEEP_DIR...]
#
# Each SWEEP_DIR is an output directory of deploy/robustness_sweep.sh (it has a
# boundary.dat). The figure shows, per drop probability, the last delay at which
# all runs of the cell were ok (filled marker) and the first at which one failed
# (open marker); the formation breaks between them.
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"  # die, show_usage
swarm_script plot_boundary
help_if_asked "$@"
[ $# -ge 2 ] || usage_error
OUT="$1"; shift
command -v gnuplot >/dev/null || die "gnuplot not found (deploy/setup.sh installs gnuplot-nox)"
PLOTS=""; i=0
for dir in "$@"; do
  [ -f "$dir/boundary.dat" ] || die "$dir/boundary.dat not found (run deploy/robustness_sweep.sh first)"
  title="$(head -1 "$dir/boundary.dat" | sed 's/^# //; s/:.*//')"
  i=$((i + 1))
  PLOTS+="${PLOTS:+, }\"$dir/boundary.dat\" using 2:1 with linespoints lw 2 pt 7 ps 1.4 lc $i title \"$title: last delay all ok\", "
  PLOTS+="\"$dir/boundary.dat\" using 3:1 with linespoints lw 1 dt 2 pt 6 ps 1.4 lc $i title \"$title: first delay with a failure\""
done
gnuplot <<GP || die "gnuplot failed"
set terminal pngcairo size 900,600 font "sans,11" noenhanced
set output "$OUT"
set title "Where the formation breaks: one-way delay (states and commands) x drop probability"
set xlabel "one-way delay (ms), states and commands"
set ylabel "drop probability, states and commands"
set key outside bottom center horizontal maxrows 2
set grid
set datafile missing "NaN"
plot $PLOTS
GP
echo "plot_boundary: wrote $OUT"
