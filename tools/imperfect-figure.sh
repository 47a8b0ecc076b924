#!/usr/bin/env bash
# Success against error size (docs/img/imperfect.svg and .png): the paper's
# MCDS and --preset robot (and UCT where measured) under a map re-measured
# each cycle (0, 2, 4 cm), a map measured once (0, 2 cm), state-estimate
# error (0, 1 cm with 0.05 m/s) and model error (0, 10, 20 %), from the
# held-out summaries tools/imperfect-sweep.sh writes (docs/figures/
# imperfect-*-summary.csv; Wilson 95 % intervals as bars).
#   bash tools/imperfect-figure.sh
set -eu
command -v gnuplot >/dev/null || { echo "imperfect-figure: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 2; }
fig=docs/figures
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Rows of a summary by column name: PLANNER PRESET then the x column's
# value, rate, lo, hi (percent) for each row of FILE.
points() { # FILE PLANNER_PREFIX PRESET XCOL SCALE
  awk -F, -v pl="$2" -v pre="$3" -v xc="$4" -v sc="$5" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    index($c["planner"], pl) == 1 && $c["preset"] == pre {
      printf "%g %g %g %g\n", $c[xc] * sc, 100 * $c["success_rate"],
             100 * $c["success_lo"], 100 * $c["success_hi"] }' "$1"
}
for pre in paper robot; do
  for p in mcds uct; do
    points $fig/imperfect-none-summary.csv $p $pre terrain_error 100 > "$tmp/zero-$p-$pre"
    { cat "$tmp/zero-$p-$pre"; points $fig/imperfect-terrain-fresh-summary.csv $p $pre terrain_error 100
      [ -s $fig/imperfect-terrain-fresh-uct-summary.csv ] && [ $p = uct ] &&
        points $fig/imperfect-terrain-fresh-uct-summary.csv $p $pre terrain_error 100; } |
      sort -n > "$tmp/fresh-$p-$pre"
    { cat "$tmp/zero-$p-$pre"; points $fig/imperfect-terrain-once-summary.csv $p $pre terrain_error 100; } |
      sort -n > "$tmp/once-$p-$pre"
    { cat "$tmp/zero-$p-$pre"; points $fig/imperfect-state-summary.csv $p $pre state_error_pos 100; } |
      sort -n > "$tmp/state-$p-$pre"
    { cat "$tmp/zero-$p-$pre"; points $fig/imperfect-model-summary.csv $p $pre model_error 100; } |
      sort -n > "$tmp/model-$p-$pre"
  done
done
plot() { # TERM EXT
  gnuplot <<GP
set terminal $1 size 1200,360 font ",10"
set output "docs/img/imperfect.$2"
set multiplot layout 1,4 title "Planar biped, gap terrain, held-out seeds: walks (%), 95 % intervals"
set yrange [0:105]
set key at graph 0.98, graph 0.62 right
set ylabel "success %"
set title "map re-measured every cycle"
set xlabel "terrain error, cm"
set xrange [-0.5:4.5]
plot "$tmp/fresh-mcds-paper" u 1:2:3:4 w yerrorlines t "paper's MCDS", \
     "$tmp/fresh-mcds-robot" u 1:2:3:4 w yerrorlines t "--preset robot", \
     "$tmp/fresh-uct-robot" u 1:2:3:4 w yerrorlines t "UCT, --preset robot"
unset ylabel
set title "map measured once"
set xrange [-0.5:2.5]
plot "$tmp/once-mcds-paper" u 1:2:3:4 w yerrorlines t "paper's MCDS", \
     "$tmp/once-mcds-robot" u 1:2:3:4 w yerrorlines t "--preset robot"
set title "state estimate (with 5 cm/s per cm)"
set xlabel "position error, cm"
set xrange [-0.2:1.2]
plot "$tmp/state-mcds-paper" u 1:2:3:4 w yerrorlines t "paper's MCDS", \
     "$tmp/state-mcds-robot" u 1:2:3:4 w yerrorlines t "--preset robot"
set title "model error"
set xlabel "parameters off by up to, %"
set xrange [-2:22]
plot "$tmp/model-mcds-paper" u 1:2:3:4 w yerrorlines t "paper's MCDS", \
     "$tmp/model-mcds-robot" u 1:2:3:4 w yerrorlines t "--preset robot"
unset multiplot
GP
}
plot svg svg
if gnuplot -e 'set terminal' 2>/dev/null | grep -q pngcairo; then plot pngcairo png; else plot png png; fi
echo "imperfect-figure: docs/img/imperfect.svg, docs/img/imperfect.png"
