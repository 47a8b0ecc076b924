#!/usr/bin/env bash
# make uct-noise-why: where the rest of UCT's gap to MCDS under noise lies
# (beyond the paper: UCT under noise). On the first WHY_TRIALS (40) trials of the committed
# 200-trial noise runs (docs/figures/robust-noise.csv: gap terrain, horizon
# 3 s, budget 30, noise 0.015, held-out base seed 130013), each planner is
# run again with per-cycle traces (mcplan-run --trace, --trace-plan; the
# same seeds give the same rows, which the script checks), and measured:
#   switch_rate    how often the action run changes from one cycle to the next
#   plan_switches  action changes inside the chosen plan, a cycle on average
#   plan_depth_1st how far into the chosen plan (segments) its first change is
# and UCT's exploration constant is swept under the best-plan rule
# (uct-best, cp WHY_CPS, default 0.25,4 beside the committed cp 1);
# then UCT with --uct-seed (last cycle's plan as its first rollout, MCDS's
# plan memory) on all 200 trials, both rules, paired with the committed rows.
# Rows: $WHY_OUT/uct-noise-why.csv (one per run), uct-noise-cp.csv, uct-seed.csv.
#   WHY_OUT (docs/figures), WHY_TRIALS (40), WHY_CPS, WHY_SEED_TRIALS (200),
#   FIG_JOBS, BUILD
set -euo pipefail
B=${BUILD:-build}
OUT=${WHY_OUT:-docs/figures}
N=${WHY_TRIALS:-40}
CPS=${WHY_CPS:-0.25,4}
JOBS=${FIG_JOBS:-$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)}
SRC=docs/figures/robust-noise.csv
[ -x "$B/mcplan-run" ] || { echo "uct-noise-why: $B/mcplan-run not built (make)" >&2; exit 2; }
mkdir -p "$OUT"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
common=(--domain biped2d --terrain gaps --horizon 3 --budget 30 --noise 0.015 --duration 30)
out=$OUT/uct-noise-why.csv
echo "planner,trial,success,fell_at,cycles,switch_rate,plan_switches,plan_depth_1st,matches_committed" >"$out"
# planner label, its flags, the label of its rows in $SRC
for spec in "uct||uct" "uct-best|--uct-choice best|uct-best" "mcds-noseed|--no-seed|" "mcds||mcds"; do
  IFS='|' read -r label flags ref <<<"$spec"
  p=${label%%-*}
  awk -F, -v n="$N" 'NR > 1 && $3 == "uct" && $9 < n && $20 == "uniform" && $22 == 0 && $23 == 0 { print $9, $10, $11 }' "$SRC" |
    sort -n -u | while read -r trial ts s; do
    # shellcheck disable=SC2086
    "$B/mcplan-run" "${common[@]}" --planner "$p" $flags --terrain-seed "$ts" --seed "$s" \
      --json --trace "$tmp/t.csv" --trace-plan "$tmp/p.csv" >"$tmp/r.json"
    ok=$(grep -o '"success": [a-z]*' "$tmp/r.json" | awk '{ print ($2 == "true") }')
    fell=$(grep -o '"fell_at": [0-9.e+-]*' "$tmp/r.json" | awk '{ print $2 }')
    same=-
    if [ -n "$ref" ]; then
      committed=$(awk -F, -v p="$ref" -v t="$trial" '$3 == p && $9 == t && $20 == "uniform" && $22 == 0 && $23 == 0 { print $12 }' "$SRC")
      same=$([ "$committed" = "$ok" ] && echo 1 || echo 0)
    fi
    # plan rows: cycle,point,t,action,...; a change between consecutive
    # points of one cycle's plan is a switch inside that plan.
    read -r psw pdep < <(awk -F, 'NR == 1 { next }
      { if ($1 != c) { if (NR > 2) { tot += sw; if (first >= 0) { dsum += first; nd++ } }
                       c = $1; prev = $4; sw = 0; first = -1; ncyc++; next }
        if ($4 != prev) { sw++; if (first < 0) first = $2 - 1 } prev = $4 }
      END { tot += sw; if (first >= 0) { dsum += first; nd++ }
            printf "%.3f %.2f\n", (ncyc ? tot / ncyc : 0), (nd ? dsum / nd : -1) }' "$tmp/p.csv")
    awk -F, -v lab="$label" -v tr="$trial" -v ok="$ok" -v fell="${fell:-}" -v psw="$psw" \
        -v pdep="$pdep" -v same="$same" 'NR == 1 { next }
      { n++; a[n] = $3; if (n > 1 && $3 != a[n - 1]) sw++ }
      END { printf "%s,%s,%s,%s,%d,%.4f,%s,%s,%s\n", lab, tr, ok, fell, n,
                   (n > 1 ? sw / (n - 1) : 0), psw, pdep, same }' "$tmp/t.csv" >>"$out"
  done
done
awk -F, 'NR > 1 { n[$1]++; ok[$1] += $3; sw[$1] += $6; ps[$1] += $7; if ($8 >= 0) { pd[$1] += $8; npd[$1]++ }
           if ($9 == "0") bad[$1]++ }
  END { for (p in n) printf "%-12s %d runs, %d succeeded; action changed on %.1f %% of cycles; %.2f changes inside a chosen plan, the first after %.2f segments; %d rows differ from the committed ones\n",
          p, n[p], ok[p], 100 * sw[p] / n[p], ps[p] / n[p], (npd[p] ? pd[p] / npd[p] : -1), bad[p] + 0 }' "$out" | sort

# UCT's exploration constant under the best-plan rule.
"$B/mcplan-experiment" "${common[@]}" --trials "$N" --seed 130013 -j "$JOBS" --resume --quiet \
  --planner uct-best --cp "$CPS" --out "$OUT/uct-noise-cp.csv" | tail -n +1
# UCT with last cycle's plan as its first rollout (--uct-seed), under both
# choice rules, on all WHY_SEED_TRIALS (200) committed trials, paired with
# the committed rows of the same rule without it.
NS=${WHY_SEED_TRIALS:-200}
seeded=$OUT/uct-seed.csv
echo "planner,trial,success,fell_at,rms_velocity_error,committed_success" >"$seeded"
for spec in "uct-seed||uct" "uct-best-seed|--uct-choice best|uct-best"; do
  IFS='|' read -r label flags ref <<<"$spec"
  awk -F, -v n="$NS" 'NR > 1 && $3 == "uct" && $9 < n && $20 == "uniform" && $22 == 0 && $23 == 0 { print $9, $10, $11 }' "$SRC" |
    sort -n -u | while read -r trial ts s; do
    # shellcheck disable=SC2086
    "$B/mcplan-run" "${common[@]}" --planner uct --uct-seed $flags --terrain-seed "$ts" \
      --seed "$s" --json >"$tmp/r.json"
    ok=$(grep -o '"success": [a-z]*' "$tmp/r.json" | awk '{ print ($2 == "true") }')
    fell=$(grep -o '"fell_at": [0-9.e+-]*' "$tmp/r.json" | awk '{ print $2 }')
    rms=$(grep -o '"rms_velocity_error": [0-9.e+-]*' "$tmp/r.json" | awk '{ print $2 }')
    committed=$(awk -F, -v p="$ref" -v t="$trial" '$3 == p && $9 == t && $20 == "uniform" && $22 == 0 && $23 == 0 { print $12 }' "$SRC")
    echo "$label,$trial,$ok,${fell:-},$rms,$committed" >>"$seeded"
  done
done
# Success with a Wilson 95 % interval; against the same rule without the
# seed on the same trials: trials won / lost and the exact two-sided
# McNemar p on them; velocity error of the successes with a normal interval.
awk -F, 'NR > 1 { n[$1]++; k[$1] += $3; if ($3) { v[$1] += $5; v2[$1] += $5 * $5; nv[$1]++ }
                  if ($3 && !$6) won[$1]++; if (!$3 && $6) lost[$1]++ }
  function binp(w, l,   m, i, c, t) { m = w + l; if (m == 0) return 1; t = 0; c = 1
    for (i = 0; i <= (w < l ? w : l); i++) { t += c; c = c * (m - i) / (i + 1) }
    t = 2 * t / 2 ^ m; return t > 1 ? 1 : t }
  END { z = 1.959964
    for (p in n) { q = k[p] / n[p]; d = 1 + z * z / n[p]; c = (q + z * z / (2 * n[p])) / d
      h = z * sqrt(q * (1 - q) / n[p] + z * z / (4 * n[p] * n[p])) / d
      m = nv[p] ? v[p] / nv[p] : 0; sd = nv[p] > 1 ? sqrt((v2[p] - nv[p] * m * m) / (nv[p] - 1)) : 0
      printf "%-14s %d trials: success %.1f %% (%.1f-%.1f), velocity error %.3f (%.3f-%.3f) m/s; against the rule without the seed: %d won, %d lost (p = %.3g)\n",
        p, n[p], 100 * q, 100 * (c - h), 100 * (c + h), m, m - z * sd / sqrt(nv[p] ? nv[p] : 1),
        m + z * sd / sqrt(nv[p] ? nv[p] : 1), won[p], lost[p], binp(won[p], lost[p]) } }' "$seeded" | sort
echo "uct-noise-why: $out $OUT/uct-noise-cp.csv $seeded" >&2
