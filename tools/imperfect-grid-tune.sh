#!/usr/bin/env bash
# The tuning of docs/results/imperfect.md ("A noisy report with a wrong
# model: the gate and the grid"): MCDS with --preset robot on gap terrain
# (horizon 3 s, budget 30 s), base seed 4242, 40 trials a point, into
# docs/figures/imperfect-tuning-grid.csv (resumable: rerun to carry on).
# The estimator's axes are given explicitly, so the rows do not depend on
# what the preset stands for. S: the state report 1 cm / 0.05 m/s off;
# M: the model 10 % off; all: with the map re-measured 2 cm off and the
# action noise 0.015 too.
#   bash tools/imperfect-grid-tune.sh [BUILD]
set -eu
b=${1:-build}
S="--state-error-pos 0.01 --state-error-vel 0.05"
x=(nice -n "${TUNE_NICE:-19}" "$b/mcplan-experiment" --seed 4242 -j "${TUNE_JOBS:-2}" --quiet
   --planner mcds --preset robot --trials 40 --out docs/figures/imperfect-tuning-grid.csv --resume)
# S alone: the gate off and on (no identification: no model error said).
"${x[@]}" $S --state-kalman-gate 0,22.5 --model-id 0 --model-id-grid 0
# S + M: no identification, the ensemble (--model-id 16), the grid; gate off and on.
"${x[@]}" $S --model-error 0.1 --state-kalman-gate 0,22.5 --model-id 0,16 --model-id-grid 0
"${x[@]}" $S --model-error 0.1 --state-kalman-gate 0,22.5 --model-id 0 --model-id-grid 5
# Every error: the same three identifications with the gate.
A="--terrain-error 0.02 --terrain-error-fresh --model-error 0.1 --noise 0.015"
"${x[@]}" $S $A --state-kalman-gate 22.5 --model-id 0,16 --model-id-grid 0
"${x[@]}" $S $A --state-kalman-gate 22.5 --model-id 0 --model-id-grid 5
# Every error with the preset as it stands, and each error left out in turn
# (a row of the leave-one-out table; what the preset expands to depends on
# the errors given).
l=(nice -n "${TUNE_NICE:-19}" "$b/mcplan-experiment" --seed 4242 -j "${TUNE_JOBS:-2}" --quiet
   --planner mcds --preset robot --trials 40 --out docs/figures/imperfect-tuning-grid-loo.csv
   --resume)
T="--terrain-error 0.02 --terrain-error-fresh"
"${l[@]}" $T $S --model-error 0.1 --noise 0.015
"${l[@]}" $S --model-error 0.1 --noise 0.015
"${l[@]}" $T --model-error 0.1 --noise 0.015
"${l[@]}" $T $S --noise 0.015
"${l[@]}" $T $S --model-error 0.1
"$b/mcplan-experiment" --report docs/figures/imperfect-tuning-grid-loo.csv \
  --summary docs/figures/imperfect-tuning-grid-loo-summary.csv
"$b/mcplan-experiment" --report docs/figures/imperfect-tuning-grid.csv \
  --summary docs/figures/imperfect-tuning-grid-summary.csv
