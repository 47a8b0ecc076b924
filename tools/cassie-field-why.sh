#!/usr/bin/env bash
# make cassie-field-why: why UCT and MCDS come out level on the field at
# the paper's 30 s budget. Two measurements on the terrains of the field
# Figure 5 (same base seed, so trial i is the same layout in both):
#  1. a budget sweep at the 4.5 s horizon (WHY_BUDGETS, default 5,10,15;
#     the 30 s point is Figure 5's), UCT, MCDS and predictive sampling,
#     WHY_TRIALS trials a point (20), and sampling and MCDS with the hazard
#     generator and/or --reuse at 30 s as well: if the
#     planners differ in how well they spend a budget, it shows where the
#     budget is short;
#  2. how the planners act at 4.5 s / 30 s, from per-cycle traces of the
#     first WHY_TRACES trials (10): rollouts a cycle, how often the chosen
#     action changes from one cycle to the next, how many actions a run uses.
# Rows in $WHY_OUT (docs/figures): cassie-field-why.csv (the sweep, as
# mcplan-experiment writes it), cassie-field-why-summary.md,
# cassie-field-switches.csv (one row per traced run).
#   WHY_OUT, WHY_TRIALS, WHY_BUDGETS, WHY_TRACES, FIG_SEED (2026), FIG_JOBS, BUILD
set -euo pipefail
B=${BUILD:-build}
OUT=${WHY_OUT:-docs/figures}
T=${WHY_TRIALS:-20}
BUD=${WHY_BUDGETS:-5,10,15}
NTR=${WHY_TRACES:-10}
SEED=${FIG_SEED:-2026}
JOBS=${FIG_JOBS:-$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)}
EXE=$B/mcplan-experiment
[ -x "$EXE" ] || { echo "cassie-field-why: $EXE not built (make)" >&2; exit 2; }
mkdir -p "$OUT"
csv=$OUT/cassie-field-why.csv
"$EXE" --domain cassie --terrain field --duration 30 --trials "$T" --seed "$SEED" -j "$JOBS" \
  --resume --quiet --out "$csv" --planner uct,mcds,sampling --horizon 4.5 --budget "$BUD" \
  --noise 0 >/dev/null
# Predictive sampling at Figure 5's own point (4.5 s, 30 s), where UCT and
# MCDS come from the Figure 5 sweep.
"$EXE" --domain cassie --terrain field --duration 30 --trials "$T" --seed "$SEED" -j "$JOBS" \
  --resume --quiet --out "$csv" --planner sampling --horizon 4.5 --budget 30 --noise 0 >/dev/null
# MCDS with the additions beyond the paper at the same point: the hazard generator
# (discrepancies just before the best plan's trouble) and --reuse (last
# cycle's plan states kept, so the budget goes to new discrepancies).
"$EXE" --domain cassie --terrain field --duration 30 --trials "$T" --seed "$SEED" -j "$JOBS" \
  --resume --quiet --out "$csv" --planner mcds --dgen hazard --reuse 0,1 --horizon 4.5 \
  --budget 30 --noise 0 >/dev/null
"$EXE" --domain cassie --terrain field --duration 30 --trials "$T" --seed "$SEED" -j "$JOBS" \
  --resume --quiet --out "$csv" --planner mcds --reuse 1 --horizon 4.5 --budget 30 \
  --noise 0 >/dev/null
"$EXE" --report "$csv" --summary-md "$OUT/cassie-field-why-summary.md" >/dev/null

# 2. Traces: the trial seeds come from the sweep's rows (trial i's
# terrain_seed and seed, columns 10 and 11), run at Figure 5's 4.5 s / 30 s.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sw=$OUT/cassie-field-switches.csv
echo "planner,trial,terrain_seed,seed,success,cycles,rollouts_mean,switch_rate,distinct_actions" >"$sw"
awk -F, -v n="$NTR" 'NR > 1 && $9 < n && $3 == "mcds" && $5 + 0 == 5 { print $9, $10, $11 }' "$csv" |
  sort -n -u >"$tmp/seeds"
run_one() { # planner trial terrain_seed seed
  local tr="$tmp/$1-$2.csv"
  "$B/mcplan-run" --domain cassie --terrain field --planner "$1" --horizon 4.5 --budget 30 \
    --terrain-seed "$3" --seed "$4" --duration 30 --trace "$tr" --json >"$tmp/$1-$2.json"
  local ok; ok=$(grep -o '"success": [a-z]*' "$tmp/$1-$2.json" | awk '{ print $2 == "true" }')
  awk -F, -v p="$1" -v t="$2" -v ts="$3" -v s="$4" -v ok="$ok" '
    NR == 1 { next }
    { n++; r += $12; if (n > 1 && $3 != prev) sw++; prev = $3; seen[$3] = 1 }
    END { d = 0; for (a in seen) d++
          printf "%s,%s,%s,%s,%s,%d,%.2f,%.4f,%d\n", p, t, ts, s, ok, n, r / n,
                 (n > 1 ? sw / (n - 1) : 0), d }' "$tr" >>"$sw"
}
while read -r trial ts s; do
  for p in uct mcds; do run_one "$p" "$trial" "$ts" "$s"; done
done <"$tmp/seeds"
awk -F, 'NR > 1 { n[$1]++; ok[$1] += $5; r[$1] += $7; sw[$1] += $8; d[$1] += $9 }
  END { for (p in n) printf "%s: %d runs, %d succeeded, %.1f rollouts a cycle, action changed on %.1f %% of cycles, %.1f distinct actions a run\n",
          p, n[p], ok[p], r[p] / n[p], 100 * sw[p] / n[p], d[p] / n[p] }' "$sw" | sort
echo "cassie-field-why: $csv $OUT/cassie-field-why-summary.md $sw" >&2
