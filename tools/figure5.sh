#!/usr/bin/env bash
# The paper's Figure 5, reproduced for our Cassie: success rate and velocity
# error against the planning horizon at a fixed budget (deterministic
# world), UCT and MCDS through the barrier course, with the blind walker's
# rate as the baseline and 95 % intervals (Wilson for rates, t for velocity
# errors). Runs the sweep with mcplan-experiment (resumable: rerun to carry
# on) and draws it with gnuplot.
#
# Settings (environment):
#   FIG_OUT        output directory           (build/figures)
#   FIG5_TRIALS    trials per point           (50)
#   FIG5_HORIZONS  horizons, s                (1.5,3,4.5,6,7.5)
#   FIG5_BUDGET    budget, simulated s/cycle  (30)
#   FIG5_DURATION  seconds per trial          (30)
#   FIG5_TERRAIN   terrain                    (course)
#   FIG5_PLANNERS  planners, a panel each but blind's baseline
#                  (blind,uct,mcds; e.g. blind,uct,mcds,sampling; `robot`
#                  is MCDS with --preset robot, run after the others into
#                  the same results file)
#   FIG_SEED       base seed                  (1)
#   FIG_JOBS       worker processes           (number of cores)
#   BUILD          build directory            (build)
set -euo pipefail

HERE=$(cd "$(dirname "$0")" && pwd)
# T5, H5, B5, D5, TR5, P5 (FIG5_*), SEED, JOBS, EXE, OUT and the fig_*
# steps (tools/lib-figures.sh).
. "$HERE/lib-figures.sh"
fig_start figure5
# Its own results file: the planar sweeps and this one never share a row.
results=$OUT/cassie-results.csv

start=$(date +%s)
echo "figure5: Cassie sweep (horizons $H5, budget $B5, $TR5), $T5 trials a point" >&2
# The paper's planners (the paper's settings), then `robot`: MCDS with the
# settings we recommend next to a robot (its rows differ by the preset
# column, so both share one results file and one resume).
paper=$(echo "$P5" | tr ',' '\n' | grep -vx robot | paste -sd, -)
if [ -n "$paper" ]; then
  "$EXE" --domain cassie --terrain "$TR5" --duration "$D5" \
    --trials "$T5" --seed "$SEED" -j "$JOBS" --resume --out "$results" \
    --planner "$paper" --horizon "$H5" --budget "$B5" --noise 0 >/dev/null
fi
if echo "$P5" | tr ',' '\n' | grep -qx robot; then
  "$EXE" --domain cassie --terrain "$TR5" --duration "$D5" \
    --trials "$T5" --seed "$SEED" -j "$JOBS" --resume --out "$results" \
    --planner mcds --preset robot --horizon "$H5" --budget "$B5" --noise 0 >/dev/null
fi
secs=$(( $(date +%s) - start ))

fig_summarize "$results" "$OUT/cassie-summary"

# Panel files as tools/figures.sh writes them (fig_panel).
S=$OUT/cassie-summary.csv
# One panel per planner but the blind walker (drawn in each as the baseline).
panels=$(echo "$P5" | tr ',' '\n' | grep -vx blind | tr '\n' ' ' | sed 's/ $//')
[ -n "$panels" ] || { echo "figure5: FIG5_PLANNERS names no planner to draw" >&2; exit 2; }
rm -f "$OUT"/fig5_*.dat
for p in $panels; do
  if [ "$p" = robot ]; then
    # The summary names MCDS with reuse (the preset turns it on) mcds+reuse.
    fig_panel "$S" mcds+reuse 0 4 5 "$B5" "$D5" "$TR5" robot >"$OUT/fig5_${p}.dat"
  else
    fig_panel "$S" "$p" 0 4 5 "$B5" "$D5" "$TR5" paper >"$OUT/fig5_${p}.dat"
  fi
done
read -r b0 b0lo b0hi b0n < <(fig_baseline "$S" 0 "$D5" "$TR5" || true) || true
xmax=$(awk 'BEGIN { m = 1 } $1 + 0 > m { m = $1 + 0 } END { print m * 1.08 }' "$OUT"/fig5_*.dat)
vmax=$(awk 'BEGIN { m = 0 } $7 != "NaN" && $7 + 0 > m { m = $7 + 0 } END { print (m > 0 ? m * 1.3 : 1) }' "$OUT"/fig5_*.dat)
# The trials behind the title: the smallest count over the points drawn.
nmin=$(awk 'BEGIN { m = -1 } m < 0 || $8 + 0 < m { m = $8 + 0 } END { print (m < 0 ? 0 : m) }' "$OUT"/fig5_*.dat)
nmax=$(awk 'BEGIN { m = 0 } $8 + 0 > m { m = $8 + 0 } END { print m }' "$OUT"/fig5_*.dat)
ntr=$nmin; [ "$nmax" = "$nmin" ] || ntr="$nmin-$nmax"

png=$(fig_png)
case $TR5 in course) place="barrier course" ;; field) place="obstacle field" ;; *) place="$TR5 terrain" ;; esac
for term in $png svg; do
  ext=${term/pngcairo/png}
  gnuplot -e "dir='$OUT'; term='$term'; ext='$ext'; place='$place'; budget='$B5'; trials='$nmin'; panels='$panels';
              b0=${b0:-NaN}; b0lo=${b0lo:-NaN}; b0hi=${b0hi:-NaN}; xmax=$xmax; vmax=$vmax" \
    "$HERE/figure5.gp"
done

{
  echo "### Cassie: Figure 5 analogue ($ntr trials per point, $TR5, $D5 s trials)"
  echo
  echo "![Figure 5 analogue](fig5.png)"
  echo
  echo "Deterministic world. Blind walker success: $(fig_pct "${b0:-}" "${b0lo:-}" "${b0hi:-}")" \
       "over ${b0n:-0} trials. The sweep took ${secs} s here with $JOBS worker(s) (only trials"\
       "not already in \`cassie-results.csv\` were run)."
  echo
  cat "$OUT/cassie-summary.md"
} >"$OUT/figure5.md"
echo "figure5: $OUT/fig5.png $OUT/fig5.svg $OUT/figure5.md (${secs} s)" >&2
