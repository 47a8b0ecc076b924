#!/usr/bin/env bash
# A third held-out set (base seed 7777, never run before): the rows the
# ninth session's change of the preset (no identification unless a model
# error is said) touches. Resumable (rerun to carry on).
#   bash tools/imperfect-s7777.sh [BUILD]
set -eu
b=${1:-build}
X=(nice -n "${IMPERFECT_NICE:-19}" "$b/mcplan-experiment" --seed 7777 -j 2 --quiet --resume --planner mcds)
"${X[@]}" --trials 200 --preset paper,robot --noise 0.015 --out docs/figures/imperfect-s7777-noise.csv --summary docs/figures/imperfect-s7777-noise-summary.csv
"${X[@]}" --trials 100 --preset robot --terrain-error 0.02 --terrain-error-fresh --out docs/figures/imperfect-s7777-terrain-fresh.csv --summary docs/figures/imperfect-s7777-terrain-fresh-summary.csv
"${X[@]}" --trials 100 --preset robot --out docs/figures/imperfect-s7777-none.csv --summary docs/figures/imperfect-s7777-none-summary.csv
# The rule's paired check: the same noise trials with the identification
# the preset used to turn on (--model-id 16 --model-id-sigma 0.001).
"${X[@]}" --trials 200 --preset robot --noise 0.015 --model-id 16 --model-id-sigma 0.001 --out docs/figures/imperfect-s7777-noise.csv --summary docs/figures/imperfect-s7777-noise-summary.csv
