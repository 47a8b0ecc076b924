#!/usr/bin/env bash
# The imperfect-model sweeps (docs/results/imperfect.md): the paper's MCDS
# and --preset robot (and UCT) under terrain, state and model error on the
# planar biped's gap terrain, horizon 3 s, budget 30 s, on held-out trial
# seeds (base seed 8128; the options were chosen on base seed 4242, see
# docs/figures/imperfect-tuning-*.csv). Resumable: each sweep carries on its
# CSV (--resume); rerun to extend. IMPERFECT_TRIALS (100) sets the trials
# per point, IMPERFECT_JOBS (2) the workers, IMPERFECT_ONLY one sweep (or a
# space-separated list). IMPERFECT_SEED (8128) the base seed: another value
# is a second held-out set, written to imperfect-sSEED-NAME.csv (9001: the
# evaluation of the seventh session's options, chosen on 4242 first).
# IMPERFECT_NICE (19) the priority the trials run at.
#   bash tools/imperfect-sweep.sh [BUILD]
set -eu
b=${1:-build}
n=${IMPERFECT_TRIALS:-100}
[ -n "$n" ] || n=100
j=${IMPERFECT_JOBS:-2}
[ -n "$j" ] || j=2
only=${IMPERFECT_ONLY:-}
seed=${IMPERFECT_SEED:-8128}
out=docs/figures
tag=imperfect
[ "$seed" != 8128 ] && tag=imperfect-s$seed
run() { # NAME FLAGS...
  local name=$1; shift
  [ -n "$only" ] && [[ " $only " != *" $name "* ]] && return 0
  local csv=$out/$tag-$name.csv
  local resume=""
  [ -s "$csv" ] && resume=--resume
  echo "imperfect-sweep: $name: $n trials a point, base seed $seed -> $csv" >&2
  nice -n "${IMPERFECT_NICE:-19}" "$b/mcplan-experiment" --seed "$seed" --trials "$n" -j "$j" --quiet $resume \
    --out "$csv" --summary "$out/$tag-$name-summary.csv" "$@"
}
# A map re-measured every cycle (fresh error), 2 and 4 cm.
run terrain-fresh --planner mcds --preset paper,robot --terrain-error 0.02,0.04 \
  --terrain-error-fresh
# A map measured once a trial: the case the robust options do not fix.
run terrain-once --planner mcds --preset paper,robot --terrain-error 0.02
# State estimate error 1 cm / 0.05 m/s; model error 10 and 20 %.
run state --planner mcds --preset paper,robot --state-error-pos 0.01 --state-error-vel 0.05
run model --planner mcds --preset paper,robot --model-error 0.1,0.2
# Every error at once (2 cm re-measured map, 1 cm / 0.05 m/s estimate, 10 %
# model) plus the action noise 0.015 m/s; and the action noise alone.
run all --planner mcds --preset paper,robot --terrain-error 0.02 --terrain-error-fresh \
  --state-error-pos 0.01 --state-error-vel 0.05 --model-error 0.1 --noise 0.015
run noise --planner mcds --preset paper,robot --noise 0.015
# No error: the preset must not cost the paper's MCDS anything; and at a
# 10 s budget.
run none --planner mcds --preset paper,robot
run none-10s --planner mcds --preset paper,robot --budget 10
# Cassie: the boxes off by 5 cm (measured once), on the course and the
# field, horizon 4.5 s (about 20 CPU s a trial); the preset adds the 10 cm
# margin on the boxes.
run cassie-box --domain cassie --planner mcds --preset paper,robot --terrain course,field \
  --horizon 4.5 --terrain-error 0,0.05
# ... and with the planner's boxes 10 cm larger on each side.
run cassie-box-margin --domain cassie --planner mcds --terrain course --horizon 4.5 \
  --terrain-error 0.05 --edge-margin 0.1
# UCT on the re-measured map.
run terrain-fresh-uct --planner uct --preset paper,robot --terrain-error 0.02 \
  --terrain-error-fresh
