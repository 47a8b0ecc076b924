#!/usr/bin/env bash
# Issue 23's cheaper planning model on the weave course: the world on the
# full model (models/cassie.xml), MCDS planning on it or on
# models/cassie-plan.xml, horizon 4.5 s, budget 30 s, the same held-out
# trials (base seed 2027), one results file per planning model, paired by
# trial. Resumable. WEAVE_TRIALS (20) trials, WEAVE_JOBS (2) workers.
#   bash tools/weave-plan-model.sh [BUILD]
set -eu
b=${1:-build}
n=${WEAVE_TRIALS:-20}
j=${WEAVE_JOBS:-2}
for m in cassie cassie-plan; do
  csv=docs/figures/weave-plan-model-$m.csv
  resume=""
  [ -s "$csv" ] && resume=--resume
  nice -n 19 "$b/mcplan-experiment" --domain cassie --terrain weave --planner mcds \
    --horizon 4.5 --budget 30 --model models/$m.xml --world-model models/cassie.xml \
    --seed 2027 --trials "$n" -j "$j" --quiet $resume --out "$csv"
done
# Paired: trials each model walked and the other did not.
awk -F, 'FNR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; f++; next }
         { s[f, $c["trial"]] = $c["success"]; t[$c["trial"]] = 1 }
         END { for (k in t) { a = s[1, k]; b = s[2, k]; n++; A += a; B += b;
                 if (a && !b) ab++; if (b && !a) ba++ }
               printf "trials %d: full %d, planning model %d; full only %d, planning model only %d\n",
                      n, A, B, ab, ba }' docs/figures/weave-plan-model-cassie.csv \
    docs/figures/weave-plan-model-cassie-plan.csv
