#!/usr/bin/env bash
# The paper's planar figures, reproduced: runs the sweeps with
# mcplan-experiment (resumable: rerun to carry on) and draws them with gnuplot.
#   Figure 3: success rate and velocity error against the planning horizon at a
#             fixed budget, UCT and MCDS, deterministic and stochastic world.
#   Figure 4: the same against the simulated planning time per cycle
#             (deterministic world).
# The blind walker's success rate is the baseline in every panel; error bars
# and bands are 95 % intervals (Wilson for rates, t for velocity errors).
#
# Settings (environment):
#   FIG_OUT       output directory          (build/figures)
#   FIG_TRIALS    trials per point          (200)
#   FIG_HORIZONS  Figure 3 horizons, s      (0.6,1.2,1.8,2.4,3,3.6,4.5)
#   FIG_BUDGET    Figure 3 budget, sim. s   (30)
#   FIG_BUDGETS   Figure 4 budgets, sim. s  (3,6,10,15,30,60)
#   FIG_HORIZON   Figure 4 horizon, s       (3)
#   FIG_NOISE     stochastic world sigma    (0.015 m/s and rad/s per cycle)
#   FIG_DURATION  seconds per trial         (30)
#   FIG_TERRAIN   terrain                   (gaps)
#   FIG_SEED      base seed                 (1)
#   FIG_JOBS      worker processes          (number of cores)
#   BUILD         build directory           (build)
set -euo pipefail

HERE=$(cd "$(dirname "$0")" && pwd)
# TRIALS ... SEED, JOBS, EXE, OUT and the fig_* steps (tools/lib-figures.sh).
. "$HERE/lib-figures.sh"
fig_start figures
results=$OUT/results.csv
common=(--domain biped2d --terrain "$TERRAIN" --duration "$DURATION"
        --trials "$TRIALS" --seed "$SEED" -j "$JOBS" --resume --out "$results")

start=$(date +%s)
# Both sweeps share one results file: the point they have in common (and
# any finished trial of an interrupted run) is run once.
echo "figures: Figure 3 sweep (horizons $HORIZONS, budget $BUDGET, noise 0 and $NOISE), $TRIALS trials a point" >&2
"$EXE" "${common[@]}" --planner blind,uct,mcds --horizon "$HORIZONS" \
  --budget "$BUDGET" --noise "0,$NOISE" >/dev/null
echo "figures: Figure 4 sweep (budgets $BUDGETS, horizon $HORIZON, noise 0)" >&2
"$EXE" "${common[@]}" --planner uct,mcds --horizon "$HORIZON" \
  --budget "$BUDGETS" --noise 0 >/dev/null
secs=$(( $(date +%s) - start ))

fig_summarize "$results" "$OUT/summary"

# Panel data, one file per curve (fig_panel), and the blind baselines.
S=$OUT/summary.csv
panel() { fig_panel "$S" "$@" "$DURATION" "$TERRAIN"; } # planner noise xcol fixedcol fixedval
baseline() { fig_baseline "$S" "$1" "$DURATION" "$TERRAIN"; } # noise
for p in uct mcds; do
  panel $p 0 4 5 "$BUDGET" >"$OUT/fig3_${p}_det.dat"
  panel $p "$NOISE" 4 5 "$BUDGET" >"$OUT/fig3_${p}_sto.dat"
  panel $p 0 5 4 "$HORIZON" >"$OUT/fig4_${p}.dat"
done
read -r b0 b0lo b0hi b0n < <(baseline 0 || true) || true
read -r b1 b1lo b1hi b1n < <(baseline "$NOISE" || true) || true

# Shared axes, so panels compare at a glance.
range() { # column files... -> the largest finite value, or 1
  awk -v c="$1" 'FNR >= 1 && $c != "NaN" && $c + 0 > m { m = $c + 0 } END { print (m > 0 ? m : 1) }' "${@:2}"
}
x3max=$(awk -v m="$(range 1 "$OUT"/fig3_*.dat)" 'BEGIN { print m * 1.08 }')
v3max=$(awk -v m="$(range 7 "$OUT"/fig3_*.dat)" 'BEGIN { print m * 1.3 }')
x4max=$(awk -v m="$(range 1 "$OUT"/fig4_*.dat)" 'BEGIN { print m * 1.4 }')
x4min=$(awk 'BEGIN { m = 1e300 } $1 + 0 > 0 && $1 + 0 < m { m = $1 + 0 } END { print (m < 1e300 ? m / 1.4 : 1) }' "$OUT"/fig4_*.dat)
v4max=$(awk -v m="$(range 7 "$OUT"/fig4_*.dat)" 'BEGIN { print m * 1.3 }')

png=$(fig_png)
for term in $png svg; do
  ext=${term/pngcairo/png}
  gnuplot -e "dir='$OUT'; term='$term'; ext='$ext'; noise='$NOISE'; budget='$BUDGET'; horizon='$HORIZON'; trials='$TRIALS';
              b0=${b0:-NaN}; b0lo=${b0lo:-NaN}; b0hi=${b0hi:-NaN}; b1=${b1:-NaN}; b1lo=${b1lo:-NaN}; b1hi=${b1hi:-NaN};
              x3max=$x3max; v3max=$v3max; x4min=$x4min; x4max=$x4max; v4max=$v4max" \
    "$HERE/figures.gp"
done

# What the README takes: the pictures, the table, and what it cost.
{
  echo "### Figures ($TRIALS trials per point, $TERRAIN terrain, $DURATION s trials)"
  echo
  echo "![Figure 3 analogue](fig3.png)"
  echo
  echo "![Figure 4 analogue](fig4.png)"
  echo
  echo "Stochastic world: velocity noise sigma $NOISE (m/s, rad/s) before each decision cycle." \
       "Blind walker success: $(fig_pct "${b0:-}" "${b0lo:-}" "${b0hi:-}") deterministic," \
       "$(fig_pct "${b1:-}" "${b1lo:-}" "${b1hi:-}") stochastic."
  echo "The sweeps took ${secs} s here with $JOBS worker(s) (only trials not already in"\
       "\`results.csv\` were run)."
  echo
  cat "$OUT/summary.md"
} >"$OUT/figures.md"
echo "figures: $OUT/fig3.png $OUT/fig3.svg $OUT/fig4.png $OUT/fig4.svg $OUT/figures.md (${secs} s)" >&2
