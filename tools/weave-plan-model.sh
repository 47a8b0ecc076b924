#!/usr/bin/env bash
# Issue 23's cheaper planning models on the weave course: the world on the
# full model (models/cassie.xml), MCDS planning on it and on each model of
# WEAVE_MODELS (cassie-plan: models/cassie-plan.xml; cassie-plan-soft for
# models/cassie-plan-soft.xml), horizon 4.5 s, budget 30 s, the same
# held-out trials (base seed 2027), one results file per planning model,
# each paired by trial with the full model's (discordant pairs, exact
# McNemar p). Resumable. WEAVE_TRIALS (20) trials, WEAVE_JOBS (2) workers.
#   [WEAVE_MODELS="cassie-plan cassie-plan-soft"] bash tools/weave-plan-model.sh [BUILD]
set -eu
b=${1:-build}
n=${WEAVE_TRIALS:-20}
j=${WEAVE_JOBS:-2}
models=${WEAVE_MODELS:-cassie-plan}
for m in cassie $models; do
  [ -f "models/$m.xml" ] || { echo "weave-plan-model.sh: no models/$m.xml" >&2; exit 2; }
  csv=docs/figures/weave-plan-model-$m.csv
  resume=""
  [ -s "$csv" ] && resume=--resume
  nice -n 19 "$b/mcplan-experiment" --domain cassie --terrain weave --planner mcds \
    --horizon 4.5 --budget 30 --model models/$m.xml --world-model models/cassie.xml \
    --seed 2027 --trials "$n" -j "$j" --quiet $resume --out "$csv"
done
# Paired: trials each model walked and the other did not (the trials both
# files have), and the exact two-sided McNemar p on those discordant pairs.
for m in $models; do
  awk -F, -v m="$m" 'FNR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; f++; next }
     { s[f, $c["trial"]] = $c["success"]; has[f, $c["trial"]] = 1 }
     END { for (k in has) { split(k, kk, SUBSEP); t = kk[2]
             if (kk[1] != 2 || !has[1, t]) continue
             a = s[1, t]; b = s[2, t]; n++; A += a; B += b
             if (a && !b) ab++; if (b && !a) ba++ }
           printf "%s: trials %d: full %d, %s %d; full only %d, %s only %d; %d %d\n",
                  m, n, A, m, B, ab, m, ba, ab + 0, ba + 0 }' \
      docs/figures/weave-plan-model-cassie.csv "docs/figures/weave-plan-model-$m.csv" |
    python3 -c 'import sys; sys.path.insert(0, "tools"); from paired import mcnemar
for line in sys.stdin:
    text, bc = line.rsplit(";", 1)
    b, c = bc.split()
    print(text + ", exact McNemar p = %.2g" % mcnemar(int(b), int(c)))'
done
