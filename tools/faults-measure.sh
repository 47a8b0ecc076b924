#!/usr/bin/env bash
# Success and action misses over LCM in real time under injected faults
# (docs/faults.md): mcplan-sim and mcplan-planner as two processes in a
# private network namespace, both dropping what they receive with
# probability 0, 0.1 or 0.2, and the states reaching the planner 0, 150 or
# 400 ms late (a slow link from the robot's sensors), plus two rows with
# the delay on both sides (the actions late too). With `on_miss` plan the
# world runs the planner's last plan when an action is lost
# (mcplan-sim --on-miss plan) instead of holding the last action.
#   tools/faults-measure.sh [BUILD] [PART...]     (make faults-measure)
# Parts: biped (planar biped, gaps, 10 runs of 20 s a point; default),
# biped-plan (the drop points again with --on-miss plan) and cassie
# (Cassie, course, MCDS at a 4.5 s horizon, 5 runs of 30 s a point). RUNS_BIPED, RUNS_CASSIE,
# DURATION_BIPED, DURATION_CASSIE override the sizes.
# One row per run goes to docs/figures/faults-runs.csv; a run already
# there (same domain, drop, delay, side, on_miss, seed) is not run again, so an
# interrupted measurement resumes. The summary (one row per point, Wilson
# 95 % intervals) is rewritten from the runs each time:
# docs/figures/faults-summary.csv (and as a table, faults-summary.md).
set -u
here=$(cd "$(dirname "$0")" && pwd)
B=${1:-build}
shift || true
parts=${*:-biped}
# Namespace, $tmp, cleanup of $planner, json (tools/lib-lcm.sh).
lcm_args=("$B" $parts)
lcm_name=faults-measure
lcm_tmp=/tmp/mcplan-faults-measure
planner=
. "$here/lib-lcm.sh"
out=${FAULTS_OUT:-docs/figures}
mkdir -p "$out"
runs_csv=$out/faults-runs.csv
sum_csv=$out/faults-summary.csv
header="domain,terrain,drop,delay_ms,delay_side,on_miss,seed,duration,success,cycles,actions,misses,distance,planner_planned,planner_deadline_misses,world_dropped,planner_dropped,world_plan_steps,command"
[ -s "$runs_csv" ] || echo "$header" >"$runs_csv"

# run DOMAIN TERRAIN DROP DELAY_MS SIDE ON_MISS SEED DURATION PLAN...
run() {
  local dom=$1 ter=$2 drop=$3 delay=$4 side=$5 miss=$6 seed=$7 dur=$8
  shift 8
  local key="$dom,$ter,$drop,$delay,$side,$miss,$seed,"
  grep -q "^$key" "$runs_csv" && return 0
  local world="--domain $dom --terrain $ter --terrain-seed $seed --seed $seed"
  local pf="--fault-drop $drop --fault-seed $((seed * 2 + 1))"
  local wf="--fault-drop $drop --fault-seed $((seed * 2)) --on-miss $miss"
  [ "$delay" != 0 ] && pf="$pf --fault-delay-ms $delay"
  [ "$delay" != 0 ] && [ "$side" = both ] && wf="$wf --fault-delay-ms $delay"
  "$B/mcplan-planner" $world "$@" $pf --json >"$tmp/p.json" 2>"$tmp/p.err" &
  planner=$!
  for _ in $(seq 100); do grep -q listening "$tmp/p.err" 2>/dev/null && break; sleep 0.05; done
  "$B/mcplan-sim" $world "$@" $wf --duration "$dur" --json >"$tmp/s.json" 2>"$tmp/s.err"
  local rc=$?
  kill -TERM "$planner"; wait "$planner"
  planner=
  if [ "$rc" != 0 ] || [ ! -s "$tmp/s.json" ]; then
    echo "run failed ($rc): $world $*" >&2
    cat "$tmp/s.err" >&2
    return 1
  fi
  local s=$tmp/s.json
  echo "$key$dur,$(json $s success),$(json $s cycles),$(json $s actions_received),$(json $s action_misses),$(json $s distance),$(json $s planner_planned),$(json $s planner_deadline_misses),$(json $s fault_dropped),$(json $s planner_fault_dropped),$(json $s misses_plan_steps),mcplan-planner $world $* $pf / mcplan-sim $world $* $wf --duration $dur" >>"$runs_csv"
  echo "  $dom drop $drop delay $delay ($side) on miss $miss seed $seed: success $(json $s success), $(json $s action_misses)/$(json $s cycles) misses"
}

# The points: drop x delay (planner side), then delay on both sides.
grid() {
  local dom=$1 ter=$2 n=$3 dur=$4
  shift 4
  local drop delay seed
  for delay in 0 150 400; do
    for drop in 0 0.1 0.2; do
      for seed in $(seq 1 "$n"); do run "$dom" "$ter" "$drop" "$delay" planner hold "$seed" "$dur" "$@" || return 1; done
    done
  done
  for delay in 150 400; do
    for seed in $(seq 1 "$n"); do run "$dom" "$ter" 0 "$delay" both hold "$seed" "$dur" "$@" || return 1; done
  done
}

# The drop points with the plan's next step on a miss.
plan_grid() {
  local dom=$1 ter=$2 n=$3 dur=$4
  shift 4
  local drop seed
  for drop in 0.1 0.2; do
    for seed in $(seq 1 "$n"); do run "$dom" "$ter" "$drop" 0 planner plan "$seed" "$dur" "$@" || return 1; done
  done
}

summary() {
  awk -F, 'NR == 1 { next }
    { k = $1 "," $2 "," $3 "," $4 "," $5 "," $6; if (!(k in n)) order[++m] = k
      n[k]++; s[k] += ($9 == "true"); c[k] += $10; mi[k] += $12; d[k] += $13; dur[k] = $8
      dm[k] += $15 }
    END { z = 1.959963984540054
      print "domain,terrain,drop,delay_ms,delay_side,on_miss,duration,runs,successes,success_rate,ci95_lo,ci95_hi,cycles,action_misses,miss_rate,mean_distance,planner_deadline_misses"
      for (i = 1; i <= m; i++) { k = order[i]; N = n[k]; p = s[k] / N; z2 = z * z / N
        ce = (p + z2 / 2) / (1 + z2); h = z * sqrt(p * (1 - p) / N + z * z / (4 * N * N)) / (1 + z2)
        lo = ce - h; if (lo < 0) lo = 0; hi = ce + h; if (hi > 1) hi = 1
        printf "%s,%s,%d,%d,%.3f,%.3f,%.3f,%d,%d,%.4f,%.2f,%d\n", k, dur[k], N, s[k], p, lo, hi,
          c[k], mi[k], c[k] ? mi[k] / c[k] : 0, d[k] / N, dm[k] }
    }' "$runs_csv" >"$sum_csv"
  # The same as a Markdown table (docs/faults.md quotes it).
  awk -F, 'NR == 1 { next }
    $1 != dom { if (dom != "") print ""; dom = $1
      printf "**%s on %s** (%d runs of %d s a point):\n\n", ($1 == "biped2d" ? "Planar biped" : "Cassie"), $2, $8, $7
      print "| drop (each side) | delay | on a miss | success | 95 % interval | action misses | mean distance (m) | planner deadline misses |"
      print "| --- | --- | --- | --- | --- | --- | --- | --- |" }
    { side = $5 == "both" ? " both ways" : " to the planner"
      printf "| %d %% | %d ms%s | %s | %d / %d | %.0f-%.0f %% | %.1f %% (%d of %d) | %.2f | %d |\n", 100 * $3, $4,
        ($4 == 0 ? "" : side), $6, $9, $8, 100 * $11, 100 * $12, 100 * $15, $14, $13, $16, $17 }' \
    "$sum_csv" >"${sum_csv%.csv}.md"
}

for part in $parts; do
  case "$part" in
    biped)
      echo "biped: planar biped on gaps, MCDS, ${RUNS_BIPED:-10} runs of ${DURATION_BIPED:-20} s a point"
      grid biped2d gaps "${RUNS_BIPED:-10}" "${DURATION_BIPED:-20}" --planner mcds || exit 1 ;;
    biped-plan)
      echo "biped-plan: the drop points with --on-miss plan"
      plan_grid biped2d gaps "${RUNS_BIPED:-10}" "${DURATION_BIPED:-20}" --planner mcds || exit 1 ;;
    cassie)
      echo "cassie: Cassie on the course, MCDS (4.5 s horizon), ${RUNS_CASSIE:-5} runs of ${DURATION_CASSIE:-30} s a point"
      grid cassie course "${RUNS_CASSIE:-5}" "${DURATION_CASSIE:-30}" --planner mcds --horizon 4.5 || exit 1 ;;
    *) echo "unknown part '$part'" >&2; exit 2 ;;
  esac
  summary
done
summary
column -s, -t "$sum_csv"
