#!/usr/bin/env bash
# The README's figures on a Slurm cluster (`make figures SLURM=1`): the
# sweeps of tools/figures.sh (Figures 3 and 4) and tools/figure5.sh
# (Figure 5) as job arrays through tools/slurm-sweep.sh; each merge job
# merges the shards into the results file the local script uses and runs
# that script, which finds every trial done and only draws.
#   tools/slurm-figures.sh [planar] [cassie]     (both by default)
# Settings (environment): the FIG_* and FIG5_* of figures.sh and figure5.sh,
# and
#   FIG_SHARDS, FIG5_SHARDS  array tasks per sweep            (32, 32)
#   SWEEP_PARTITION          sbatch --partition
#   SWEEP_ACCOUNT            sbatch --account
#   SWEEP_TIME               time limit per shard task        (01:00:00)
#   SWEEP_CPUS               CPUs per task (-j)               (1)
#   SWEEP_SETUP              shell command each job runs first (module load ...)
#   SWEEP_SBATCH             more sbatch arguments, space-separated
#   SWEEP_WAIT=1             wait for the merge jobs
# Run it again after a failure: only unfinished shards are resubmitted.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-build}
case $build in /*) ;; *) build=$root/$build ;; esac

OUT=${FIG_OUT:-build/figures}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
# The settings of figures.sh and figure5.sh, their defaults (the same file).
. "$root/tools/lib-figures.sh"

parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(planar cassie)
for p in "${parts[@]}"; do
  case $p in planar|cassie) ;; *) echo "slurm-figures: unknown part '$p' (planar, cassie)" >&2; exit 2 ;; esac
done

opts=(--time "${SWEEP_TIME:-01:00:00}" --cpus "${SWEEP_CPUS:-1}")
[ -n "${SWEEP_PARTITION:-}" ] && opts+=(--partition "$SWEEP_PARTITION")
[ -n "${SWEEP_ACCOUNT:-}" ] && opts+=(--account "$SWEEP_ACCOUNT")
[ -n "${SWEEP_SETUP:-}" ] && opts+=(--setup "$SWEEP_SETUP")
[ "${SWEEP_WAIT:-0}" = 1 ] && opts+=(--wait)
for a in ${SWEEP_SBATCH:-}; do opts+=(--sbatch "$a"); done

# The local script's settings, for the merge job that draws.
envs=("FIG_OUT=$OUT" "BUILD=$build" FIG_JOBS=1)
for v in $(compgen -e | grep -E '^FIG5?_' | grep -vE '^FIG_(OUT|JOBS|SHARDS)$|^FIG5_SHARDS$' || true); do
  envs+=("$v=${!v}")
done
then_env=$(printf '%q ' "${envs[@]}")

for p in "${parts[@]}"; do
  if [ "$p" = planar ]; then
    # Figure 4's sweep without the point Figure 3 also runs (horizon
    # $HORIZON at budget $BUDGET): two shards must never hold one trial.
    b4=$BUDGETS
    if tr , '\n' <<<"$HORIZONS" | awk -v h="$HORIZON" '$1 + 0 == h + 0 { f = 1 } END { exit !f }'; then
      b4=$(tr , '\n' <<<"$BUDGETS" | awk -v b="$BUDGET" '$1 + 0 != b + 0' | paste -sd, -)
    fi
    common="--domain biped2d --terrain $TERRAIN --duration $DURATION --trials $TRIALS --seed $SEED"
    grids=(--grid "$common --planner blind,uct,mcds --horizon $HORIZONS --budget $BUDGET --noise 0,$NOISE")
    [ -n "$b4" ] && grids+=(--grid "$common --planner uct,mcds --horizon $HORIZON --budget $b4 --noise 0")
    BUILD=$build bash "$root/tools/slurm-sweep.sh" -d "$OUT/slurm-planar" --name fig34 \
      -n "${FIG_SHARDS:-32}" --out "$OUT/results.csv" --summary "$OUT/summary" "${opts[@]}" "${grids[@]}" \
      --then "$then_env bash tools/figures.sh && { echo; echo \"\$SWEEP_COST\"; } >>$(printf %q "$OUT/figures.md")"
  else
    BUILD=$build bash "$root/tools/slurm-sweep.sh" -d "$OUT/slurm-cassie" --name fig5 \
      -n "${FIG5_SHARDS:-32}" --out "$OUT/cassie-results.csv" --summary "$OUT/cassie-summary" "${opts[@]}" \
      --grid "--domain cassie --terrain $TR5 --planner blind,uct,mcds --horizon $H5 --budget $B5 --noise 0 --duration $D5 --trials $T5 --seed $SEED" \
      --then "$then_env bash tools/figure5.sh && { echo; echo \"\$SWEEP_COST\"; } >>$(printf %q "$OUT/figure5.md")"
  fi
done
