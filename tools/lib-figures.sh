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

# fig_check NAME: gnuplot and $EXE are there, or a message and exit 2.
fig_check() {
  command -v gnuplot >/dev/null || { echo "$1: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 2; }
  [ -x "$EXE" ] || { echo "$1: $EXE not built (make)" >&2; exit 2; }
}
