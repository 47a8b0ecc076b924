#!/usr/bin/env bash
# LCM integration tests: mcplan-sim and mcplan-planner as two processes.
#   tools/lcm-test.sh SCENARIO [BUILD]      (BUILD defaults to $BUILD or build)
# Scenarios:
#   lockstep  a lockstep run over LCM gives exactly mcplan-run's trace and
#             result (same seeds), twice in a row against one planner (the
#             second run is a restarted world: new run id, cycle 0)
#   cassie    the same lockstep equality for Cassie on the barrier course
#   fuzz      random and mutated messages on every channel while both run
#   restart   kill -9 of the planner mid-run, then a new planner
#   load      the planner pinned to one core with a CPU-bound process on the
#             same core (and again with --rt); reports deadlines met
#   log       lcm-logger records a run; mcplan-log-svg draws the same picture
#             as mcplan-run --svg
#   spy       lcm-spy starts under xvfb with the types jar and finds our types
#   all       lockstep, cassie, fuzz, restart, log, spy
# Each scenario runs in its own private network namespace (lcm-netns.sh),
# prints what it measured and exits non-zero if a check fails; 77 means the
# namespace could not be made (skipped).
set -u
here=$(cd "$(dirname "$0")" && pwd)
scenario=${1:-all}
B=${2:-${BUILD:-build}}

# Namespace, $tmp, cleanup, check, json, start_planner (tools/lib-lcm.sh).
lcm_args=("$scenario" "$B")
lcm_name=lcm-test
lcm_tmp=/tmp/mcplan-lcm-test
. "$here/lib-lcm.sh"
# The members mcplan-run prints, without wall-clock figures.
json_core() { members "$1" | grep -v wall | sed '/^"end_exhausted"/q'; }
# sum_rejected FILE: the sum of the "rejected_*" members.
sum_rejected() { members "$1" | awk -F': ' '/^"rejected_/ { s += $2 } END { print s + 0 }'; }

WORLD="--domain biped2d --terrain gaps --terrain-seed 7 --seed 7"

# lockstep_equal WORLD PLAN DURATION MIN_CYCLES
lockstep_equal() {
  local world=$1 plan=$2 run="$1 $2 --duration $3" min=$4
  "$B/mcplan-run" $run --json --trace "$tmp/run.csv" >"$tmp/run.json" || fail=1
  start_planner "$tmp/planner.log" $world $plan --no-deadline
  for k in 1 2; do
    "$B/mcplan-sim" $run --lockstep --json --trace "$tmp/sim$k.csv" >"$tmp/sim$k.json" \
      2>"$tmp/sim$k.err" || fail=1
    local cycles; cycles=$(json "$tmp/sim$k.json" cycles)
    echo "  run $k: $cycles cycles, run id $(json "$tmp/sim$k.json" run_id)," \
         "$(json "$tmp/sim$k.json" action_misses) misses"
    check "run $k: $(json "$tmp/run.json" cycles) cycles as in process, and at least $min" \
      test "$cycles" = "$(json "$tmp/run.json" cycles)" -a "$cycles" -ge "$min"
    check "run $k: the same trace as mcplan-run (actions, states, search statistics)" \
      cmp -s "$tmp/run.csv" "$tmp/sim$k.csv"
    check "run $k: the same result JSON (both written)" \
      test -s "$tmp/run.json" -a -s "$tmp/sim$k.json" -a \
      "$(json_core "$tmp/run.json")" = "$(json_core "$tmp/sim$k.json")"
    check "run $k: no misses" [ "$(json "$tmp/sim$k.json" action_misses)" = 0 ]
  done
  stop_planner "$planner"
  cmp -s "$tmp/run.csv" "$tmp/sim1.csv" || diff "$tmp/run.csv" "$tmp/sim1.csv" | head -5
  cat "$tmp/planner.log.out"
}

lockstep() {
  echo "lockstep: mcplan-run against mcplan-sim --lockstep + mcplan-planner (biped2d)"
  # The first of these worlds where the in-process run lasts 20 cycles (the
  # walking controller is still being tuned; a fall would end the run
  # early). The world's noise too comes from --seed: the same in both runs.
  local plan="--planner mcds --budget 10 --horizon 3 --noise 0.05" world
  for world in "gaps --terrain-seed 3" "gaps --terrain-seed 7" \
               "steps --terrain-seed 3" "flat --terrain-seed 1"; do
    world="--domain biped2d --seed 7 --terrain $world"
    [ "$(json <("$B/mcplan-run" $world $plan --duration 9 --json) cycles)" -ge 20 ] && break
  done
  echo "  world: $world"
  lockstep_equal "$world" "$plan" 9 20
}

cassie() {
  echo "cassie: the same for Cassie on the barrier course"
  lockstep_equal "--domain cassie --terrain course --terrain-seed 3 --seed 3" \
    "--planner mcds --budget 1.5 --horizon 1.5" 3 10
}

fuzz() {
  echo "fuzz: random and mutated messages and the fuzz corpus on every channel, 100 a second"
  # Flat ground, so a fall (the controller's, not the transport's) cannot
  # end the run before the fuzzer has done its work.
  local WORLD="--domain biped2d --terrain flat --seed 7"
  start_planner "$tmp/planner.log" $WORLD --planner mcds --budget 10 --json
  "$B/lcm-fuzz" --seconds 12 --rate 100 --seed 3 --corpus "$here/../tests/fuzz/corpus" \
    >"$tmp/fuzz.out" &
  local fz=$!
  pids+=("$fz")
  sleep 0.5
  "$B/mcplan-sim" $WORLD --duration 9 --json >"$tmp/sim.json" 2>"$tmp/sim.err"
  local rc=$?
  kill -TERM "$fz" 2>/dev/null; wait "$fz"
  kill -TERM "$planner"; wait "$planner"
  local prc=$?
  cat "$tmp/fuzz.out"
  local cycles actions world_rej planner_rej
  cycles=$(json "$tmp/sim.json" cycles)
  actions=$(json "$tmp/sim.json" actions_received)
  world_rej=$(sum_rejected "$tmp/sim.json")
  planner_rej=$(sum_rejected "$tmp/planner.log.out")
  echo "  world: $cycles cycles, $actions actions, $(json "$tmp/sim.json" action_misses) misses, $world_rej rejected; success $(json "$tmp/sim.json" success)"
  echo "  planner: $(cat "$tmp/planner.log.out")"
  check "world exited normally" [ "$rc" = 0 ]
  check "planner exited normally" [ "$prc" = 0 ]
  # 9 s are 30 cycles of 0.3 s; a fall (the controller's, not the
  # transport's) ends the run in the cycle it happens in, and nothing else
  # may end it early.
  local fell expect
  fell=$(json "$tmp/sim.json" fell_at)
  if [ "$(json "$tmp/sim.json" success)" = true ]; then expect=30
  else expect=$(awk -v f="$fell" 'BEGIN { c = f / 0.3; n = int(c); if (n < c - 1e-9) n++; print n }'); fi
  check "world ran all 30 cycles, or fell and stopped in the cycle of its fall ($cycles cycles, fell at $fell)" \
    [ "$cycles" = "$expect" ]
  check "at least 90 % of cycles got the planner's action" [ $((actions * 10)) -ge $((cycles * 9)) ]
  check "world rejected messages" [ "$world_rej" -gt 50 ]
  check "planner rejected messages" [ "$planner_rej" -gt 50 ]
}

restart() {
  echo "restart: kill -9 of the planner mid-run, a new one a second later"
  # Flat ground: the blind walk the world falls back on must survive.
  local WORLD="--domain biped2d --terrain flat --seed 7"
  start_planner "$tmp/p1.log" $WORLD --planner mcds --budget 10
  local p1=$planner
  "$B/mcplan-sim" $WORLD --duration 9 --json --verbose >"$tmp/sim.json" 2>"$tmp/sim.err" &
  local sim=$!
  pids+=("$sim")
  sleep 3
  kill -9 "$p1"; wait "$p1" 2>/dev/null
  sleep 1
  start_planner "$tmp/p2.log" $WORLD --planner mcds --budget 10 --json
  wait "$sim"
  local rc=$?
  kill -TERM "$planner"; wait "$planner"
  local from cycles misses actions
  from=$(sed -n 's/.*from cycle \([0-9]*\).*/\1/p' "$tmp/p2.log" | head -1)
  cycles=$(json "$tmp/sim.json" cycles)
  misses=$(json "$tmp/sim.json" action_misses)
  actions=$(json "$tmp/sim.json" actions_received)
  local planned2; planned2=$(json "$tmp/p2.log.out" planned)
  echo "  world: $cycles cycles, $actions actions, $misses misses (walked on the last action)"
  echo "  new planner: followed from cycle ${from:-?}, planned $planned2 cycles"
  grep MISS "$tmp/sim.err" | sed 's/^/  /'
  check "world exited normally" [ "$rc" = 0 ]
  check "the world missed actions while no planner ran" [ "$misses" -ge 1 ]
  check "no more misses than the downtime explains (<= 6 cycles)" [ "$misses" -le 6 ]
  check "the new planner answered every cycle from its first state on" \
    [ "$planned2" -ge $((cycles - ${from:-999})) ]
  # Its first answer came within the cycle it joined: every cycle after the
  # one it joined in got an action.
  check "resynchronized within one cycle" \
    [ "$(awk -v f="${from:-0}" '/^cycle/ { c = $2 + 0; if (c > f && /MISS/) bad = 1 } END { print bad + 0 }' "$tmp/sim.err")" = 0 ]
}

log() {
  echo "log: lcm-logger records a lockstep run; mcplan-log-svg draws mcplan-run's picture"
  local plan="--planner mcds --budget 10"
  "$B/mcplan-run" $WORLD $plan --duration 9 --svg "$tmp/run.svg" \
    --trace-plan "$tmp/run-plan.csv" >/dev/null || fail=1
  lcm-logger -q -f "$tmp/run.lcmlog" 2>/dev/null &
  local logger=$!
  pids+=("$logger")
  start_planner "$tmp/planner.log" $WORLD $plan --no-deadline --trace-plan "$tmp/daemon-plan.csv"
  sleep 0.3
  "$B/mcplan-sim" $WORLD $plan --duration 9 --lockstep >/dev/null 2>&1 || fail=1
  sleep 0.3
  kill -INT "$logger"; wait "$logger"
  stop_planner "$planner"
  "$B/mcplan-log-svg" "$tmp/run.lcmlog" "$tmp/log.svg" --trace-plan "$tmp/log-plan.csv" \
    --cycles-csv "$tmp/log-cycles.csv" | sed 's/^/  /'
  check "mcplan-log-svg wrote a picture" [ -s "$tmp/log.svg" ]
  # --cycles-csv: one row per planned cycle (9 s = 30 cycles), numbered from
  # 0, each within the budget of 10 simulated s, with a wall time and an
  # action of the domain's.
  check "--cycles-csv: a row for each of the 30 cycles, in order, budget kept" \
    awk -F, 'NR == 1 { next } { if ($1 != NR - 2 || !($2 > 0) || $5 > 10 || $5 <= 0 || $8 == "") bad = 1 }
      END { exit bad || NR - 1 != 30 }' "$tmp/log-cycles.csv"
  check "the picture from the log is mcplan-run's, byte for byte" cmp -s "$tmp/run.svg" "$tmp/log.svg"
  # The planner daemon's plan messages carry the predicted paths mcplan-run
  # computes in process (the picture above draws them too).
  check "the predicted paths in the log are mcplan-run's (--trace-plan, $(($(wc -l <"$tmp/run-plan.csv") - 1)) points), byte for byte" \
    cmp -s "$tmp/run-plan.csv" "$tmp/log-plan.csv"
  check "and there are some" [ "$(wc -l <"$tmp/run-plan.csv")" -gt 30 ]
  check "mcplan-planner --trace-plan writes the same, byte for byte" \
    cmp -s "$tmp/run-plan.csv" "$tmp/daemon-plan.csv"
}

spy() {
  echo "spy: lcm-spy under xvfb with the types jar, while a run publishes"
  local jar="$B/gen/mcplan_lcmtypes.jar"
  local cp=/usr/share/java/lcm.jar
  [ -f /usr/share/java/jchart2d.jar ] && cp=$cp:/usr/share/java/jchart2d.jar
  # Every lcm_types/*.lcm (six: the five channels' and robot_state_v2_t,
  # an older sender's states, which lcm-spy decodes too).
  local ntypes; ntypes=$(ls "$here"/../lcm_types/*.lcm | wc -l)
  check "the types jar exists" [ -s "$jar" ]
  check "the jar holds the $ntypes mcplan types" \
    [ "$(jar tf "$jar" | grep -c '^mcplan/.*_t\.class$')" = "$ntypes" ]
  start_planner "$tmp/planner.log" $WORLD --planner blind
  timeout 8 xvfb-run -a java -Djava.net.preferIPv4Stack=true -Xmx128m \
    -cp "$cp:$jar:$B/gen/mcplan-spy.jar" lcm.spy.Spy >"$tmp/spy.out" 2>&1 &
  local spy=$!
  sleep 3
  "$B/mcplan-sim" $WORLD --duration 3 >/dev/null 2>&1
  wait "$spy"
  local rc=$?
  stop_planner "$planner"
  # Without our jar it finds none: the types found are ours.
  timeout 5 xvfb-run -a java -Djava.net.preferIPv4Stack=true -Xmx128m \
    -cp "$cp" lcm.spy.Spy >"$tmp/spy0.out" 2>&1
  sed 's/^/  spy: /' "$tmp/spy.out"
  check "lcm-spy ran until stopped (timeout, status 124)" [ "$rc" = 124 ]
  check "lcm-spy found our $ntypes types" grep -q "Found $ntypes LCM types" "$tmp/spy.out"
  check "and our plan view plugin" grep -q "mcplan.spy.PlanPlugin" "$tmp/spy.out"
  check "without the jar it finds none" grep -q "Found 0 LCM types" "$tmp/spy0.out"
  check "no Java exception" bash -c "! grep -q Exception '$tmp/spy.out'"
}

load() {
  echo "load: planner on CPU 0 next to a CPU-bound process on CPU 0, 30 s"
  local cpus; cpus=$(nproc)
  local hog_cpu=0 sim_cpu=$((cpus > 1 ? 1 : 0))
  for mode in normal rt; do
    local extra=""
    [ "$mode" = rt ] && extra="--rt"
    taskset -c "$hog_cpu" bash -c 'while :; do :; done' &
    local hog=$!
    pids+=("$hog")
    start_planner "$tmp/pl-$mode.log" $WORLD --planner mcds --json $extra
    taskset -p -c "$hog_cpu" "$planner" >/dev/null
    taskset -c "$sim_cpu" "$B/mcplan-sim" $WORLD --planner mcds --duration 30 --json \
      >"$tmp/sim-$mode.json" 2>/dev/null
    kill -TERM "$planner"; wait "$planner"
    kill "$hog"; wait "$hog" 2>/dev/null
    grep -- '--rt' "$tmp/pl-$mode.log" | sed 's/^/  /'
    local met; met=$(json "$tmp/pl-$mode.log.out" deadlines_met_pct)
    echo "  $mode: planner $(cat "$tmp/pl-$mode.log.out")"
    echo "  $mode: world $(json "$tmp/sim-$mode.json" cycles) cycles," \
         "$(json "$tmp/sim-$mode.json" action_misses) misses, success $(json "$tmp/sim-$mode.json" success)," \
         "$(json "$tmp/sim-$mode.json" sim_seconds_per_cycle_mean) simulated s per cycle"
    check "$mode: at least 99 % of deadlines met" awk -v m="$met" 'BEGIN { exit !(m >= 99) }'
  done
}

case "$scenario" in
  lockstep|cassie|fuzz|restart|load|log|spy) "$scenario" ;;
  all) lockstep; cassie; fuzz; restart; log; spy ;;
  *) echo "unknown scenario '$scenario'" >&2; exit 2 ;;
esac
exit $fail
