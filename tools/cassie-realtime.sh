#!/usr/bin/env bash
# make cassie-realtime: Cassie on the field in real time over LCM at the
# paper's budget. mcplan-sim (the world, keeping real time, not lockstep)
# and mcplan-planner (MCDS, 30 simulated s a cycle, all threads) run as two
# processes in a private network namespace (tools/lcm-demo.sh) for RT_DURATION
# s; lcm-logger records it, mcplan-log-svg draws the path from the
# recording and writes each cycle's status (wall time, deadline, budget
# spent), and gnuplot draws the cycle times against the deadline.
#   RT_SEED (1) field and planner seed, RT_DURATION (60) s, RT_HORIZON (4.5),
#   RT_BUDGET (30), RT_THREADS (cores), RT_OUT (build/realtime), RT_TERRAIN
#   (field; weave: the paper's course), RT_MODEL (the planner's MJCF, e.g.
#   models/cassie-plan.xml; the world stays on the full model)
# Wall time is the machine's: the load average at the start is printed and
# written with the figures, because on a shared machine it decides them.
set -u
B=${BUILD:-build}
here=$(cd "$(dirname "$0")" && pwd)
seed=${RT_SEED:-1}; dur=${RT_DURATION:-60}; hor=${RT_HORIZON:-4.5}; bud=${RT_BUDGET:-30}
terrain=${RT_TERRAIN:-field}; pmodel=${RT_MODEL:-}
thr=${RT_THREADS:-$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)}
out=${RT_OUT:-$B/realtime}
mkdir -p "$out"
load=$(cut -d' ' -f1-3 /proc/loadavg)
started=$(date -u +%Y-%m-%dT%H:%MZ)
args=(--domain cassie --planner mcds --terrain "$terrain" --terrain-seed "$seed" --seed "$seed"
      --horizon "$hor" --budget "$bud" --threads "$thr" --duration "$dur")
echo "cassie-realtime: ${args[*]}${pmodel:+ (planner: --model $pmodel)} (load average $load, $thr threads)"
LCM_DEMO_PLANNER_ARGS=${pmodel:+--model $pmodel} LCM_DEMO_OUT=$out LCM_DEMO_CYCLES=$out/cycles.csv bash "$here/lcm-demo.sh" "$B" "${args[@]}" \
  >"$out/run.txt" 2>&1
rc=$?
cat "$out/run.txt"
[ -s "$out/cycles.csv" ] || { echo "cassie-realtime: no cycle record (exit $rc)" >&2; exit 1; }

# The figures: every cycle's wall time from the state's arrival to the
# action's publication, against the deadline the planner holds itself to.
# The rows sorted by wall time, so the p99 is the nearest-rank row, as
# mcplan-run reports it.
tail -n +2 "$out/cycles.csv" | sort -t, -k2,2g |
awk -F, -v load="$load" -v when="$started" -v thr="$thr" -v seed="$seed" -v dur="$dur" \
    -v terrain="$terrain" -v pmodel="${pmodel:-same as the world}" '
  { n++; w[n] = $2; s += $2; if ($2 > mx) mx = $2; dl = $3; miss += !$4; sim += $5
    if ($7 == 1) cut++ }
  END {
    k = int(0.99 * n + 0.999999); if (k < 1) k = 1
    printf "started,%s\nload_average,%s\nthreads,%s\nterrain,%s\nplanner_model,%s\nfield_seed,%s\nduration_s,%s\ncycles,%d\n", when, load, thr, terrain, pmodel, seed, dur, n
    printf "deadline_ms,%.0f\nmisses,%d\nwall_ms_mean,%.1f\nwall_ms_p99,%.1f\nwall_ms_max,%.1f\n", dl, miss, s / n, w[k], mx
    printf "sim_s_mean,%.2f\ncycles_ended_by_deadline,%d\n", sim / n, cut
  }' >"$out/summary.csv"
sed 's/,/: /' "$out/summary.csv" | sed 's/^/  /'
if command -v gnuplot >/dev/null; then
  dl=$(awk -F, '$1 == "deadline_ms" { print $2 }' "$out/summary.csv")
  if gnuplot -e 'set terminal' 2>/dev/null | grep -q pngcairo; then png=pngcairo; else png=png; fi
  gnuplot -e "f='$out/cycles.csv'; o='$out/cycles.png'; term='$png'; dl=$dl; load='$load'" \
    "$here/cassie-realtime.gp" && echo "  picture: $out/cycles.png"
fi
misses=$(awk -F, '$1 == "misses" { print $2 }' "$out/summary.csv")
[ "$misses" = 0 ] || echo "cassie-realtime: $misses deadline misses" >&2
exit $rc
