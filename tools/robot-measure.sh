#!/usr/bin/env bash
# The measurements of the robot-facing side (the planner daemon for a robot), written to
# docs/figures/robot-*.csv and summarized with 95 % Wilson intervals.
#   tools/robot-measure.sh [BUILD] [PART...]     (make robot-measure)
# Parts (default: all three):
#   agree   over 100 cycles, how often the action planned from the portable
#           state differs from the one planned from the exact snapshot
#           (build/mcplan-robot-agree: biped2d on gaps and on the quarry file with
#           noise, Cassie flat with noise and on its course)
#   ways    50 MCDS runs on gap terrains (terrain seed = seed = trial 1..50)
#           over LCM each way: states with the snapshot (mcplan-sim) and
#           portable states only (mcplan-sim --robot)
#   error   MCDS over LCM on the same gap terrains from portable states,
#           with --terrain-error 0, 0.01, 0.02, 0.04 m, 40 trials each
# Every LCM run is lockstep against mcplan-planner --no-deadline (a
# deterministic, repeatable loop: the budget is simulated time), in one
# private network namespace. TRIALS_WAYS, TRIALS_ERROR, BUDGET override
# the counts and the budget (30 s).
set -u
here=$(cd "$(dirname "$0")" && pwd)
B=${1:-build}
shift || true
parts=${*:-agree ways error}
if [ "${MCPLAN_LCM_TEST_NS:-}" != 1 ]; then
  MCPLAN_LCM_TEST_NS=1 exec bash "$here/lcm-netns.sh" bash "$0" "$B" $parts
fi
out=docs/figures
mkdir -p "$out"
budget=${BUDGET:-30}
tmp=$(mktemp -d /tmp/mcplan-robot-measure.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
members() { sed -e 's/^{//' -e 's/}$//' -e 's/, "/\n"/g' "$1"; }
json() { members "$1" | sed -n "s/^\"$2\": \"\{0,1\}\([^\"]*\)\"\{0,1\}\$/\1/p"; }
# wilson K N: "p% [lo, hi]"
wilson() {
  awk -v k="$1" -v n="$2" 'BEGIN { z = 1.959963984540054; if (n == 0) { print "-"; exit }
    p = k / n; z2 = z * z / n; c = (p + z2 / 2) / (1 + z2);
    h = z * sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z2);
    lo = c - h; if (lo < 0) lo = 0; hi = c + h; if (hi > 1) hi = 1;
    printf "%.1f %% [%.1f, %.1f]", 100 * p, 100 * lo, 100 * hi }'
}

agree() {
  local f=$out/robot-agree.csv
  echo "domain,terrain,terrain_seed,planner,budget,horizon,noise,seed,cycles,differ,ci95_lo,ci95_hi,max_position_gap_after_cycle_m,command" >"$f"
  local cfg
  for cfg in "--domain biped2d --terrain gaps --terrain-seed 7 --seed 7 --budget $budget" \
             "--domain biped2d --terrain-file models/worlds/quarry.terrain --seed 1 --budget $budget --noise 0.05" \
             "--domain cassie --terrain flat --seed 3 --budget 3 --horizon 1.5 --noise 0.05" \
             "--domain cassie --terrain course --terrain-seed 3 --seed 3 --budget 10 --horizon 1.5"; do
    "$B/mcplan-robot-agree" $cfg --cycles 100 >"$tmp/a.json" || { echo "mcplan-robot-agree failed: $cfg"; return 1; }
    local j=$tmp/a.json lo hi
    lo=$(members "$j" | sed -n 's/^"ci95": \[\([^,]*\),.*/\1/p')
    hi=$(members "$j" | sed -n 's/^"ci95": \[[^,]*, \([^]]*\)\]/\1/p')
    # the terrain seed as given (flat has none)
    local ts; ts=$(echo "$cfg" | sed -n 's/.*--terrain-seed \([0-9]*\).*/\1/p')
    echo "$(json $j domain),$(json $j terrain),${ts:-},$(json $j planner),$(json $j budget),$(json $j horizon),$(json $j noise),$(json $j seed),$(json $j cycles),$(json $j differ),$lo,$hi,$(json $j max_position_gap_after_cycle_m),build/mcplan-robot-agree $cfg --cycles 100" >>"$f"
    echo "agree: $(json $j domain) $(json $j terrain): $(json $j differ) of $(json $j cycles) cycles differ ($(wilson "$(json $j differ)" "$(json $j cycles)")), largest gap after a cycle $(json $j max_position_gap_after_cycle_m) m"
  done
}

wait_ready() {
  for _ in $(seq 200); do grep -q listening "$1" 2>/dev/null && return 0; sleep 0.05; done
  return 1
}

# lcm_trial CSV EXPERIMENT WAY TRIAL ERROR SIM_FLAGS...: one lockstep run
lcm_trial() {
  local csv=$1 exp=$2 way=$3 k=$4 err=$5; shift 5
  local w="--domain biped2d --terrain gaps --terrain-seed $k --seed $k --planner mcds --budget $budget"
  "$B/mcplan-planner" --domain biped2d --planner mcds --budget "$budget" --seed "$k" \
    --no-deadline --json >"$tmp/p.json" 2>"$tmp/p.log" &
  local p=$!
  wait_ready "$tmp/p.log"
  "$B/mcplan-sim" $w --lockstep --json "$@" >"$tmp/s.json" 2>"$tmp/s.err"
  kill -TERM "$p" 2>/dev/null; wait "$p"
  echo "$exp,$way,$k,$k,$err,$(json "$tmp/s.json" success),$(json "$tmp/s.json" fell_at),$(json "$tmp/s.json" cycles),$(json "$tmp/s.json" action_misses),$(json "$tmp/p.json" planned),$(json "$tmp/p.json" from_portable),mcplan-sim $w --lockstep $* / mcplan-planner --domain biped2d --planner mcds --budget $budget --seed $k --no-deadline" >>"$csv"
}

summary() { # summary CSV EXP WAY ERR
  awk -F, -v e="$2" -v w="$3" -v r="$4" '$1 == e && $2 == w && $5 == r { n++; if ($6 == "true") k++ }
    END { print k + 0, n + 0 }' "$1"
}

header="experiment,way,terrain_seed,seed,terrain_error_m,success,fell_at,cycles,action_misses,planned,from_portable,command"

ways() {
  local f=$out/robot-ways.csv n=${TRIALS_WAYS:-50} k
  echo "$header" >"$f"
  for k in $(seq 1 "$n"); do
    lcm_trial "$f" ways snapshot "$k" 0
    lcm_trial "$f" ways portable "$k" 0 --robot
  done
  local way
  for way in snapshot portable; do
    read -r s t < <(summary "$f" ways "$way" 0)
    echo "ways: $way: MCDS success $s of $t, $(wilson "$s" "$t")"
  done
}

error() {
  local f=$out/robot-error.csv n=${TRIALS_ERROR:-40} k e
  echo "$header" >"$f"
  for e in 0 0.01 0.02 0.04; do
    for k in $(seq 1 "$n"); do
      lcm_trial "$f" error portable "$k" "$e" --robot --terrain-error "$e"
    done
    read -r s t < <(summary "$f" error portable "$e")
    echo "error: terrain error $e m: MCDS success $s of $t, $(wilson "$s" "$t")"
  done
}

for p in $parts; do "$p"; done
