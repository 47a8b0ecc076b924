#!/usr/bin/env bash
# Success against error size (docs/img/imperfect.svg and .png): the paper's
# MCDS and --preset robot (and UCT where measured) under a map re-measured
# each cycle (0, 2, 4 cm), a map measured once (0, 2 cm), state-estimate
# error (0, 1 cm with 0.05 m/s) and model error (0, 10, 20 %), from the
# held-out summaries tools/imperfect-sweep.sh writes (docs/figures/
# imperfect-*-summary.csv; Wilson 95 % intervals as bars), and below each
# the velocity error of the trials that walked (95 % t intervals).
# IMPERFECT_SEED: another held-out set's summaries (imperfect-sSEED-*).
#   bash tools/imperfect-figure.sh
set -eu
command -v gnuplot >/dev/null || { echo "imperfect-figure: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 2; }
fig=docs/figures
seed=${IMPERFECT_SEED:-8128}
tag=imperfect
[ "$seed" != 8128 ] && tag=imperfect-s$seed
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Rows of a summary by column name: PLANNER PRESET then the x column's
# value, rate, lo, hi (percent), then the velocity error's mean, lo, hi
# (m/s; NaN when nothing walked) for each row of FILE (none: no rows).
# One point per error size: where a summary holds several configurations
# of a preset at one size (the preset as it was when a row was first run,
# and as it is), the one with the most trials, which is the one the sweep
# carries on.
points() { # FILE PLANNER_PREFIX PRESET XCOL SCALE
  [ -s "$1" ] || return 0
  awk -F, -v pl="$2" -v pre="$3" -v xc="$4" -v sc="$5" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    index($c["planner"], pl) == 1 && $c["preset"] == pre {
      v = $c["n_vel"] > 0
      x = $c[xc] * sc
      if (x in n && n[x] >= $c["n"] + 0) next
      n[x] = $c["n"] + 0
      line[x] = sprintf("%g %g %g %g %s %s %s", x, 100 * $c["success_rate"],
             100 * $c["success_lo"], 100 * $c["success_hi"],
             v ? $c["vel_err_mean"] : "NaN", v ? $c["vel_err_lo"] : "NaN",
             v ? $c["vel_err_hi"] : "NaN") }
    END { for (x in line) print line[x] }' "$1"
}
for pre in paper robot; do
  for p in mcds uct; do
    points $fig/$tag-none-summary.csv $p $pre terrain_error 100 > "$tmp/zero-$p-$pre"
    { cat "$tmp/zero-$p-$pre"; points $fig/$tag-terrain-fresh-summary.csv $p $pre terrain_error 100
      [ -s $fig/$tag-terrain-fresh-uct-summary.csv ] && [ $p = uct ] &&
        points $fig/$tag-terrain-fresh-uct-summary.csv $p $pre terrain_error 100; } |
      sort -n > "$tmp/fresh-$p-$pre"
    { cat "$tmp/zero-$p-$pre"; points $fig/$tag-terrain-once-summary.csv $p $pre terrain_error 100; } |
      sort -n > "$tmp/once-$p-$pre"
    { cat "$tmp/zero-$p-$pre"; points $fig/$tag-state-summary.csv $p $pre state_error_pos 100; } |
      sort -n > "$tmp/state-$p-$pre"
    { cat "$tmp/zero-$p-$pre"; points $fig/$tag-model-summary.csv $p $pre model_error 100; } |
      sort -n > "$tmp/model-$p-$pre"
  done
done
plot() { # TERM EXT (a series not measured, e.g. UCT off the first panel, is left out)
  gnuplot <<GP
set terminal $1 size 1200,660 font ",10"
set output "docs/img/$tag.$2"
set multiplot layout 2,4 title "Planar biped, gap terrain, held-out base seed $seed: walks (%, Wilson 95 %) and velocity error of the walks (m/s, 95 % t)"
array T[4] = ["map re-measured every cycle", "map measured once", "state estimate (with 5 cm/s per cm)", "model error"]
array X[4] = ["terrain error, cm", "terrain error, cm", "position error, cm", "parameters off by up to, %"]
array F[4] = ["fresh", "once", "state", "model"]
array L[4] = [-0.5, -0.5, -0.2, -2]
array H[4] = [4.5, 2.5, 1.2, 22]
set key at graph 0.98, graph 0.62 right
do for [row = 1:2] {
  do for [k = 1:4] {
    set title T[k]
    set xlabel X[k]
    set xrange [L[k]:H[k]]
    if (row == 1) { set yrange [0:105]; set ylabel (k == 1 ? "success %" : "") }
    else { set yrange [0:*]; set ylabel (k == 1 ? "velocity error, m/s" : ""); unset key }
    c = row == 1 ? 2 : 5
    plot "$tmp/".F[k]."-mcds-paper" u 1:c:c+1:c+2 w yerrorlines t "paper's MCDS", \\
         "$tmp/".F[k]."-mcds-robot" u 1:c:c+1:c+2 w yerrorlines t "--preset robot", \\
         "$tmp/".F[k]."-uct-robot" u 1:c:c+1:c+2 w yerrorlines t "UCT, --preset robot"
  }
}
unset multiplot
GP
} 2> >(grep -v -e "no valid points" -e "^ *$" >&2)
plot svg svg
if gnuplot -e 'set terminal' 2>/dev/null | grep -q pngcairo; then plot pngcairo png; else plot png png; fi
echo "imperfect-figure: docs/img/$tag.svg, docs/img/$tag.png"
