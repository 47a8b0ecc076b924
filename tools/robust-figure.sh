#!/usr/bin/env bash
# Figure 3's two panels (success and velocity error against the planning
# horizon, budget 30) with the planners beyond the paper beside the paper's:
#  - stochastic (noise 0.015): predictive sampling, MCDS with 2 noise
#    samples (re-checks, the defaults), and MCDS and UCT's best-plan rule
#    with their falls discounted (--fall-tau ROBUST_TAU, 0.5 s),
#    FIG_TRIALS (20) trials a point,
#    robust-fig3.{png,svg}, rows in robust-fig3.csv;
#  - deterministic: predictive sampling, ROBUST_DET_TRIALS (100) trials a
#    point, robust-fig3-det.{png,svg}, rows in robust-fig3-det.csv.
# The paper's UCT and MCDS come from the committed Figure 3 results
# (docs/figures/results.csv, base seed 1), cut to the same first trials,
# so every curve walks the same terrains with the same noise (paired).
#   make robust-figure [FIG_OUT=docs/figures FIG_TRIALS=20 ROBUST_DET_TRIALS=100
#                       ROBUST_TAU=0.5 FIG_JOBS=1]
set -euo pipefail
OUT=${FIG_OUT:-docs/figures}
TRIALS=${FIG_TRIALS:-20}
DET_TRIALS=${ROBUST_DET_TRIALS:-100}
JOBS=${FIG_JOBS:-1}
TAU=${ROBUST_TAU:-0.5}
EXE=${BUILD:-build}/mcplan-experiment
HERE=$(cd "$(dirname "$0")" && pwd)
HORIZONS=0.6,1.2,1.8,2.4,3,3.6,4.5
command -v gnuplot >/dev/null || { echo "robust-figure: gnuplot not found" >&2; exit 2; }
[ -x "$EXE" ] || { echo "robust-figure: $EXE not built (make)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if gnuplot -e 'set terminal' 2>/dev/null | grep -q pngcairo; then png=pngcairo; else png=png; fi
# x, rate, lo, hi, vel, vel lo, vel hi per curve (summary columns).
curve() { # summary planner K [TAU] -> stdout (summary column 21: fall_tau)
  awk -F, -v p="$2" -v k="$3" -v t="${4:-0}" 'function v(s) { return s == "" ? "NaN" : s }
    NR > 1 && $3 == p && $20 + 0 == k + 0 && $21 + 0 == t + 0 {
      print $4, v($11), v($12), v($13), v($15), v($16), v($17) }' "$1" | sort -g
}

# panel NAME NOISE TRIALS: runs what is missing of the new planners, then draws.
panel() {
  local name=$1 noise=$2 n=$3 d="$tmp/$1"
  mkdir -p "$d"
  local new=$OUT/$name.csv
  local common=(--domain biped2d --terrain gaps --duration 30 --trials "$n" --seed 1
                -j "$JOBS" --resume --quiet --horizon "$HORIZONS" --budget 30 --noise "$noise")
  if [ "$noise" != 0 ]; then
    "$EXE" "${common[@]}" --planner mcds --noise-samples 2 --out "$new" >/dev/null
    "$EXE" "${common[@]}" --planner mcds,uct-best --fall-tau "$TAU" --out "$new" >/dev/null
  fi
  "$EXE" "${common[@]}" --planner sampling --out "$new" >/dev/null
  # The paper's planners: the same trials of the committed Figure 3 sweep.
  awk -F, -v n="$n" -v z="$noise" 'NR == 1 || ($9 < n && $6 + 0 == z + 0 &&
       $5 + 0 == 30 && ($3 == "uct" || $3 == "mcds"))' "$OUT/results.csv" >"$d/old.csv"
  "$EXE" --report "$d/old.csv" --summary "$d/old-summary.csv" >/dev/null
  # Only this panel's trials of the new rows (a file may hold more).
  awk -F, -v n="$n" 'NR == 1 || $9 < n' "$new" >"$d/new.csv"
  "$EXE" --report "$d/new.csv" --summary "$d/new-summary.csv" >/dev/null
  curve "$d/old-summary.csv" uct 0 >"$d/uct.dat"
  curve "$d/old-summary.csv" mcds 0 >"$d/mcds.dat"
  curve "$d/new-summary.csv" sampling 0 >"$d/sampling.dat"
  curve "$d/new-summary.csv" mcds 2 >"$d/mcds2.dat"
  curve "$d/new-summary.csv" mcds 0 "$TAU" >"$d/mcdst.dat"
  curve "$d/new-summary.csv" uct-best 0 "$TAU" >"$d/ucttau.dat"
  local world="Stochastic world (noise $noise)"
  [ "$noise" = 0 ] && world="Deterministic world"
  for term in $png svg; do
    ext=${term/pngcairo/png}
    gnuplot -e "dir='$d'; out='$OUT/$name'; term='$term'; ext='$ext'; world='$world'; trials='$n'; tau='$TAU'" \
      "$HERE/robust-figure.gp"
  done
  echo "robust-figure: $OUT/$name.png $OUT/$name.svg" >&2
}
panel robust-fig3 0.015 "$TRIALS"
panel robust-fig3-det 0 "$DET_TRIALS"
