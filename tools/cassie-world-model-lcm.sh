#!/usr/bin/env bash
# MCDS over LCM with the world on Menagerie's model and the planner on ours
# (docs/cassie-world-model.md): mcplan-sim --robot --lockstep
# --world-model models/menagerie/cassie.xml against mcplan-planner
# --no-deadline (lockstep: deterministic, the budget is simulated time), in
# a private network namespace, on course seeds FIRST..LAST (terrain seed =
# seed). One CSV row a trial; --resume-like: seeds already in the CSV are
# skipped.
#   tools/cassie-world-model-lcm.sh FIRST LAST [CSV] [BUILD] [WORLD_MODEL]
# WORLD_MODEL (models/menagerie/cassie.xml): "ours" runs the control, the
# world on models/cassie.xml (no --world-model).
set -u
here=$(cd "$(dirname "$0")" && pwd)
first=${1:?first seed}; last=${2:?last seed}
csv=${3:-docs/data/cassie-world-model/lcm-course-mcds.csv}
B=${4:-build}
wm=${5:-models/menagerie/cassie.xml}
if [ "${MCPLAN_LCM_TEST_NS:-}" != 1 ]; then
  MCPLAN_LCM_TEST_NS=1 exec bash "$here/lcm-netns.sh" bash "$0" "$first" "$last" "$csv" "$B" "$wm"
fi
if [ "$wm" = ours ]; then wflag=; wname=models/cassie.xml; else wflag="--world-model $wm"; wname=$wm; fi
cd "$here/.."
mkdir -p "$(dirname "$csv")"
tmp=$(mktemp -d /tmp/mcplan-cwm.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
members() { sed -e 's/^{//' -e 's/}$//' -e 's/, "/\n"/g' "$1"; }
json() { members "$1" | sed -n "s/^\"$2\": \"\{0,1\}\([^\"]*\)\"\{0,1\}\$/\1/p"; }
[ -s "$csv" ] || echo "seed,terrain_seed,world_model,planner_model,success,fell_at,distance,cycles,action_misses,from_portable,command" >"$csv"
W="--domain cassie --terrain course --planner mcds --budget 30 --horizon 4.5 --duration 30"
for k in $(seq "$first" "$last"); do
  grep -q "^$k,$k," "$csv" && continue
  "$B/mcplan-planner" --domain cassie --planner mcds --budget 30 --horizon 4.5 --seed "$k" \
    --no-deadline --json >"$tmp/p.json" 2>"$tmp/p.log" &
  p=$!
  for _ in $(seq 200); do grep -q listening "$tmp/p.log" 2>/dev/null && break; sleep 0.05; done
  "$B/mcplan-sim" $W --terrain-seed "$k" --seed "$k" --lockstep --robot $wflag \
    --json >"$tmp/s.json" 2>"$tmp/s.err"
  kill -TERM "$p" 2>/dev/null; wait "$p"
  echo "$k,$k,$wname,models/cassie.xml,$(json "$tmp/s.json" success),$(json "$tmp/s.json" fell_at),$(json "$tmp/s.json" distance),$(json "$tmp/s.json" cycles),$(json "$tmp/s.json" action_misses),$(json "$tmp/p.json" from_portable),mcplan-sim $W --terrain-seed $k --seed $k --lockstep --robot $wflag / mcplan-planner --domain cassie --planner mcds --budget 30 --horizon 4.5 --seed $k --no-deadline" >>"$csv"
  tail -1 "$csv" | cut -d, -f1-9
done
