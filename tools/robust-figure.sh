#!/usr/bin/env bash
# Figure 3's stochastic panel (success and velocity error against the
# planning horizon, budget 30, noise 0.015) with the planners of issue 13
# beside the paper's: predictive sampling and MCDS with 2 noise samples
# (re-checks, the defaults). The paper's UCT and MCDS
# come from the committed Figure 3 results (docs/figures/results.csv, base
# seed 1), cut to the same first FIG_TRIALS trials, so every curve walks the
# same terrains with the same noise (paired).
#   FIG_OUT (docs/figures), FIG_TRIALS (20), FIG_JOBS (1), BUILD (build)
set -euo pipefail
OUT=${FIG_OUT:-docs/figures}
TRIALS=${FIG_TRIALS:-20}
JOBS=${FIG_JOBS:-1}
EXE=${BUILD:-build}/mcplan-experiment
HERE=$(cd "$(dirname "$0")" && pwd)
NOISE=0.015
HORIZONS=0.6,1.2,1.8,2.4,3,3.6,4.5
command -v gnuplot >/dev/null || { echo "robust-figure: gnuplot not found" >&2; exit 2; }
[ -x "$EXE" ] || { echo "robust-figure: $EXE not built (make)" >&2; exit 2; }
new=$OUT/robust-fig3.csv
common=(--domain biped2d --terrain gaps --duration 30 --trials "$TRIALS" --seed 1
        -j "$JOBS" --resume --quiet --horizon "$HORIZONS" --budget 30 --noise "$NOISE")
"$EXE" "${common[@]}" --planner mcds --noise-samples 2 --out "$new" >/dev/null
"$EXE" "${common[@]}" --planner sampling --out "$new" >/dev/null

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The paper's planners: the same trials of the committed Figure 3 sweep.
awk -F, -v n="$TRIALS" -v z="$NOISE" 'NR == 1 || ($9 < n && $6 + 0 == z + 0 &&
     $5 + 0 == 30 && ($3 == "uct" || $3 == "mcds"))' "$OUT/results.csv" >"$tmp/old.csv"
"$EXE" --report "$tmp/old.csv" --summary "$tmp/old-summary.csv" >/dev/null
"$EXE" --report "$new" --summary "$tmp/new-summary.csv" >/dev/null
# x, rate, lo, hi, vel, vel lo, vel hi per curve (summary columns).
curve() { # summary planner K -> stdout
  awk -F, -v p="$2" -v k="$3" 'function v(s) { return s == "" ? "NaN" : s }
    NR > 1 && $3 == p && $20 + 0 == k + 0 {
      print $4, v($11), v($12), v($13), v($15), v($16), v($17) }' "$1" | sort -g
}
curve "$tmp/old-summary.csv" uct 0 >"$tmp/uct.dat"
curve "$tmp/old-summary.csv" mcds 0 >"$tmp/mcds.dat"
curve "$tmp/new-summary.csv" sampling 0 >"$tmp/sampling.dat"
curve "$tmp/new-summary.csv" mcds 2 >"$tmp/mcds2.dat"
if gnuplot -e 'set terminal' 2>/dev/null | grep -q pngcairo; then png=pngcairo; else png=png; fi
for term in $png svg; do
  ext=${term/pngcairo/png}
  gnuplot -e "dir='$tmp'; out='$OUT'; term='$term'; ext='$ext'; noise='$NOISE'; trials='$TRIALS'" \
    "$HERE/robust-figure.gp"
done
echo "robust-figure: $OUT/robust-fig3.png $OUT/robust-fig3.svg" >&2
