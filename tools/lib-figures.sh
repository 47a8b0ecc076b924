# The figures' settings and their defaults, once: sourced (not run) by
# tools/figures.sh (Figures 3 and 4), tools/figure5.sh (Figure 5) and
# tools/slurm-figures.sh (both as Slurm arrays), so that the cluster runs
# exactly the grid the local scripts then find done. figures.sh and
# figure5.sh list the FIG_* and FIG5_* variables.

# Figures 3 and 4 (planar biped).
TRIALS=${FIG_TRIALS:-200}
HORIZONS=${FIG_HORIZONS:-0.6,1.2,1.8,2.4,3,3.6,4.5}
BUDGET=${FIG_BUDGET:-30}
BUDGETS=${FIG_BUDGETS:-3,6,10,15,30,60}
HORIZON=${FIG_HORIZON:-3}
NOISE=${FIG_NOISE:-0.015}
DURATION=${FIG_DURATION:-30}
TERRAIN=${FIG_TERRAIN:-gaps}
SEED=${FIG_SEED:-1}
# Figure 5 (Cassie).
T5=${FIG5_TRIALS:-50}
H5=${FIG5_HORIZONS:-1.5,3,4.5,6,7.5}
B5=${FIG5_BUDGET:-30}
D5=${FIG5_DURATION:-30}
TR5=${FIG5_TERRAIN:-course}
P5=${FIG5_PLANNERS:-blind,uct,mcds}
# Running them here.
JOBS=${FIG_JOBS:-$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)}
EXE=${BUILD:-build}/mcplan-experiment

# fig_start NAME: a figure script's start: OUT (FIG_OUT, build/figures)
# made, and fig_check.
fig_start() {
  OUT=${FIG_OUT:-build/figures}
  fig_check "$1"
  mkdir -p "$OUT"
}
# fig_check NAME: gnuplot and $EXE are there, or a message and exit 2.
fig_check() {
  command -v gnuplot >/dev/null || { echo "$1: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 2; }
  [ -x "$EXE" ] || { echo "$1: $EXE not built (make)" >&2; exit 2; }
}

# fig_summarize RESULTS PREFIX: the summary of a results file as
# PREFIX.csv, PREFIX.md and PREFIX.txt.
fig_summarize() {
  "$EXE" --report "$1" --summary "$2.csv" --summary-md "$2.md" >"$2.txt"
}
# fig_panel SUMMARY PLANNER NOISE XCOL FIXEDCOL FIXEDVAL DURATION TERRAIN [PRESET]:
# one curve of a panel on stdout, sorted by x: x, rate, lo, hi, vel, vel
# lo, vel hi, trials (NaN where a value is undefined, which gnuplot skips);
# with PRESET only the rows of that preset (paper, robot).
fig_panel() {
  awk -F, -v p="$2" -v z="$3" -v xc="$4" -v fc="$5" -v fv="$6" -v d="$7" -v t="$8" -v pr="${9:-}" '
    function v(s) { return s == "" ? "NaN" : s }
    NR == 1 { for (k = 1; k <= NF; k++) if ($k == "preset") pc = k }
    NR > 1 && $3 == p && $2 == t && $6 + 0 == z + 0 && $8 + 0 == d + 0 && $fc + 0 == fv + 0 &&
      (pr == "" || !pc || $pc == pr) {
      print $xc, v($11), v($12), v($13), v($15), v($16), v($17), $9 }' "$1" | sort -g
}
# fig_baseline SUMMARY NOISE DURATION TERRAIN: "rate lo hi n" of the blind
# walker.
fig_baseline() {
  awk -F, -v z="$2" -v d="$3" -v t="$4" '
    NR > 1 && $3 == "blind" && $2 == t && $6 + 0 == z + 0 && $8 + 0 == d + 0 {
      print $11, $12, $13, $9 }' "$1"
}
# fig_pct RATE LO HI: "54.0 % (95 % CI 47.1-60.8)", or "?" without a rate.
fig_pct() {
  awk -v r="$1" -v l="$2" -v h="$3" 'BEGIN { if (r == "") print "?"; else printf "%.1f %% (95 %% CI %.1f-%.1f)", 100 * r, 100 * l, 100 * h }'
}
# fig_png: gnuplot's PNG terminal, cairo's when it has it.
fig_png() {
  if gnuplot -e 'set terminal' 2>/dev/null | grep -q pngcairo; then echo pngcairo; else echo png; fi
}
