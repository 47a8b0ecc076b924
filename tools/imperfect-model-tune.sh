#!/usr/bin/env bash
# The model-error tuning of docs/results/imperfect.md ("Model error: why
# and what helps"): MCDS with --preset robot on gap terrain (horizon 3 s,
# budget 30 s), base seed 4242, into docs/figures/imperfect-tuning-model.csv
# (resumable: rerun to carry on). The axes are given explicitly, so the
# rows do not depend on what the preset stands for.
#   bash tools/imperfect-model-tune.sh [BUILD]
set -eu
b=${1:-build}
x=(nice -n 19 "$b/mcplan-experiment" --seed 4242 -j 1 --quiet --planner mcds --preset robot
   --out docs/figures/imperfect-tuning-model.csv --resume)
"${x[@]}" --trials 20 --model-error 0.1,0.2 --world-samples 0,4 --model-id 0,16
"${x[@]}" --trials 20 --model-error 0 --model-id 0,16
"${x[@]}" --trials 40 --model-error 0.1,0.2 --model-id 0,16
"${x[@]}" --trials 20 --model-error 0.1,0.2 --model-id 8,32
"${x[@]}" --trials 20 --model-error 0.1,0.2 --model-id 16 --budget 25.2
"${x[@]}" --trials 40 --model-error 0.1,0.2 --model-id 16 --model-id-sigma 0.001
"${x[@]}" --trials 20 --model-error 0 --model-id 16 --model-id-sigma 0.001
"${x[@]}" --trials 40 --model-error 0.1,0.2 --model-id 16 --model-id-sigma 0.0005
"$b/mcplan-experiment" --report docs/figures/imperfect-tuning-model.csv \
  --summary docs/figures/imperfect-tuning-model-summary.csv
# A check on seeds not tuned on (base seed 5151; not the held-out 9001):
# the preset as it stands, against the nominal model.
c=(nice -n 19 "$b/mcplan-experiment" --seed 5151 -j 1 --quiet --planner mcds --preset robot
   --out docs/figures/imperfect-check-model.csv --resume)
"${c[@]}" --trials 40 --model-error 0.1,0.2
"${c[@]}" --trials 40 --model-error 0.1,0.2 --model-id 0
"${c[@]}" --trials 20 --model-error 0 --model-id 0,16
"$b/mcplan-experiment" --report docs/figures/imperfect-check-model.csv \
  --summary docs/figures/imperfect-check-model-summary.csv
# With the velocity noise 0.015 (imperfect-check-model-noise.csv; the
# -before file was made before the identification allowed for the noise,
# with --model-error 0.1 --model-id 0,16 and --model-id-sigma 0.003,0.006).
n=(nice -n 19 "$b/mcplan-experiment" --seed 5151 -j 1 --quiet --planner mcds --preset robot
   --noise 0.015 --out docs/figures/imperfect-check-model-noise.csv --resume)
"${n[@]}" --trials 20 --model-error 0.1
"${n[@]}" --trials 40 --model-error 0 --model-id 0,16
"$b/mcplan-experiment" --report docs/figures/imperfect-check-model-noise.csv \
  --summary docs/figures/imperfect-check-model-noise-summary.csv
