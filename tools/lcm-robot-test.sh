#!/usr/bin/env bash
# LCM tests of the robot-facing side: a Python client, the daemon
# planning from portable states and terrain lists only.
#   tools/lcm-robot-test.sh SCENARIO [BUILD]   (BUILD defaults to $BUILD or build)
# Scenarios:
#   python    python/mcplan_watch.py (PyPI lcm in $BUILD/pyenv, lcm-gen's
#             Python types) watches a lockstep run and decodes every cycle
#   file      a hand-made terrain file (models/worlds/quarry.terrain) that no
#             generator makes, known to the planner only through the terrain
#             message, with portable states only (mcplan-sim --robot): MCDS
#             walks the whole 30 s, blind falls
#   yard      the same for Cassie: models/worlds/yard.terrain's boxes, the
#             planner started on another course; MCDS walks 12 s
#             past the first wall, no box touched, where blind runs into it
#   portable  lockstep with portable states only equals the in-process run:
#             biped2d (gaps, noise) byte for byte; Cassie on its course within
#             a stated tolerance of the trace
#   errors    the world side's errors (mcplan-sim --robot --terrain-error
#             --terrain-error-fresh --state-error-pos --state-error-vel
#             --model-error) in lockstep equal mcplan-run's in-process view
#             with the same flags: biped2d and Cassie, trace byte for byte
#   estimator the robot-side estimation in the daemon (mcplan-planner with
#             the estimator's flags, told the world's errors as its noise
#             model) in lockstep equals mcplan-run with the same flags,
#             trace byte for byte: biped2d with a state error, --contact-base
#             and --state-kalman; biped2d with a model error and --model-id;
#             --ground-fix with a state error and a re-measured map (the
#             robot's contact flags in the state message); every error
#             with every row of --preset robot
#   all       every scenario above
# Each runs in its own private network namespace (lcm-netns.sh), prints what
# it measured and exits non-zero when a check fails; 77: no namespace.
set -u
here=$(cd "$(dirname "$0")" && pwd)
scenario=${1:-all}
B=${2:-${BUILD:-build}}

# Namespace, $tmp, cleanup, check, json, start_planner (tools/lib-lcm.sh).
# Every planned state came from its portable part, and there was one
# (0 = 0 would pass with the import broken).
all_portable() { local n; n=$(json "$1" from_portable); [ "${n:-0}" -gt 0 ] && [ "$n" = "$(json "$1" planned)" ]; }
lcm_args=("$scenario" "$B")
lcm_name=lcm-robot-test
lcm_tmp=/tmp/mcplan-lcm-robot
. "$here/lib-lcm.sh"

python() {
  echo "python: python/mcplan_watch.py watches a lockstep run (biped2d, flat, 20 cycles)"
  local py="$B/pyenv/bin/python"
  if [ ! -x "$py" ] || ! "$py" -c 'import lcm' 2>/dev/null; then
    echo "  FAILED: no venv with PyPI's lcm at $B/pyenv (make python-venv BUILD=$B)"
    fail=1
    return
  fi
  check "lcm-gen's Python types are built" [ -f "$B/gen/python/mcplan/robot_state_t.py" ]
  local WORLD="--domain biped2d --terrain flat --seed 7"
  start_planner "$tmp/planner.log" $WORLD --planner mcds --budget 6 --no-deadline
  "$py" python/mcplan_watch.py --types "$B/gen/python" --idle 3 >"$tmp/watch.out" 2>&1 &
  local watch=$!
  pids+=("$watch")
  sleep 1.5 # the interpreter and lcm import
  "$B/mcplan-sim" $WORLD --planner mcds --duration 6 --lockstep --json >"$tmp/sim.json" \
    2>"$tmp/sim.err" || fail=1
  wait "$watch"
  local wrc=$?
  stop_planner "$planner"
  sed 's/^/  /' "$tmp/watch.out" | tail -4
  local cycles lines
  cycles=$(json "$tmp/sim.json" cycles)
  lines=$(grep -c '^cycle ' "$tmp/watch.out")
  echo "  world: $cycles cycles; watcher: $lines cycle lines"
  check "the watcher exited 0 (no cycle missing)" [ "$wrc" = 0 ]
  check "one line for each cycle the planner answered ($cycles - 1 or more)" \
    [ "$lines" -ge $((cycles - 1)) ]
  check "a summary" grep -q '^summary: biped2d' "$tmp/watch.out"
  check "the watcher's x agrees with the world's distance" \
    [ "$(awk '/^cycle/ { x = $4 } END { print (x > 3 ? 1 : 0) }' "$tmp/watch.out")" = 1 ]
}

# robot_run LABEL PLANNER_ARGS -- SIM_ARGS: a lockstep run of mcplan-sim
# --robot against a planner started with PLANNER_ARGS; $tmp/LABEL.json and
# $tmp/LABEL.planner.json.
robot_run() {
  local label=$1; shift
  local pargs=()
  while [ "$1" != "--" ]; do pargs+=("$1"); shift; done
  shift
  start_planner "$tmp/$label.planner.log" "${pargs[@]}" --no-deadline --json
  "$B/mcplan-sim" --robot --lockstep --json "$@" >"$tmp/$label.json" 2>"$tmp/$label.err" || fail=1
  stop_planner "$planner"
  cp "$tmp/$label.planner.log.out" "$tmp/$label.planner.json"
}

file() {
  echo "file: models/worlds/quarry.terrain through messages only (mcplan-sim --robot)"
  local f=models/worlds/quarry.terrain p
  for p in mcds blind; do
    # The planner's flags name another terrain (gaps, seed 1): it must take
    # the ground from the terrain message.
    robot_run "$p" --domain biped2d --planner "$p" --seed 5 --       --domain biped2d --terrain-file "$f" --planner "$p" --seed 5 --duration 30
    echo "  $p: success $(json "$tmp/$p.json" success), fell at $(json "$tmp/$p.json" fell_at),"          "$(json "$tmp/$p.json" cycles) cycles, distance $(json "$tmp/$p.json" distance) m;"          "planner: $(json "$tmp/$p.planner.json" planned) planned, $(json "$tmp/$p.planner.json" from_portable) from portable states"
  done
  grep -h "rebuilding" "$tmp/mcds.planner.log" | sed 's/^/  /'
  check "the planner took the message's lists into its model"     grep -q "rebuilding the model on it\|taken into the model in place" "$tmp/mcds.planner.log"
  check "MCDS walked the whole 30 s" [ "$(json "$tmp/mcds.json" success)" = true ]
  check "MCDS: 100 cycles" [ "$(json "$tmp/mcds.json" cycles)" = 100 ]
  check "MCDS: every cycle answered" [ "$(json "$tmp/mcds.json" action_misses)" = 0 ]
  check "MCDS: every state planned from its portable part"     all_portable "$tmp/mcds.planner.json"
  check "blind fell" [ "$(json "$tmp/blind.json" success)" = false ]
}

# trace_diff A.csv B.csv: the largest |difference| of x, z and vx over the
# cycles both have, and whether the action columns agree.
trace_diff() {
  awk -F, 'NR == FNR { if (FNR > 1) { x[$1] = $4; z[$1] = $6; v[$1] = $8; a[$1] = $3 }; next }
           FNR > 1 && ($1 in x) { n++; d = $4 - x[$1]; if (d < 0) d = -d; if (d > m) m = d;
             d = $6 - z[$1]; if (d < 0) d = -d; if (d > m) m = d;
             d = $8 - v[$1]; if (d < 0) d = -d; if (d > m) m = d;
             if ($3 != a[$1]) bad++ }
           END { printf "%d %.3g %d\n", n, m, bad + 0 }' "$1" "$2"
}

portable() {
  echo "portable: lockstep with portable states only against the in-process run"
  local w="--domain biped2d --terrain gaps --terrain-seed 7 --seed 7"
  local plan="--planner mcds --budget 10 --horizon 3 --noise 0.05"
  "$B/mcplan-run" $w $plan --duration 9 --trace "$tmp/run.csv" --json >"$tmp/run.json" || fail=1
  robot_run b2d --domain biped2d --planner mcds --budget 10 --horizon 3 --seed 7 --     $w $plan --duration 9 --trace "$tmp/b2d.csv"
  echo "  biped2d: $(json "$tmp/b2d.json" cycles) cycles, $(json "$tmp/b2d.planner.json" from_portable) from portable states"
  check "biped2d: the same trace as mcplan-run, byte for byte" cmp -s "$tmp/run.csv" "$tmp/b2d.csv"
  check "biped2d: every state from its portable part"     all_portable "$tmp/b2d.planner.json"
  # Cassie: the warm start is recomputed; the planner is started on another
  # course (seed 1) and takes the boxes from the terrain message.
  local cw="--domain cassie --terrain course --terrain-seed 3 --seed 3"
  local cplan="--planner mcds --budget 1.5 --horizon 1.5"
  "$B/mcplan-run" $cw $cplan --duration 3 --trace "$tmp/crun.csv" --json >"$tmp/crun.json" || fail=1
  robot_run cas --domain cassie --seed 3 $cplan -- $cw $cplan --duration 3 --trace "$tmp/cas.csv"
  local d; d=$(trace_diff "$tmp/crun.csv" "$tmp/cas.csv")
  echo "  cassie: $(json "$tmp/cas.json" cycles) cycles, $(json "$tmp/cas.planner.json" from_portable) from portable states;"        "cycles compared, largest x/z/vx difference, actions differing: $d"
  check "cassie: every state from its portable part"     all_portable "$tmp/cas.planner.json"
  check "cassie: 10 cycles compared" [ "$(echo "$d" | cut -d' ' -f1)" -ge 10 ]
  check "cassie: the same actions" [ "$(echo "$d" | cut -d' ' -f3)" = 0 ]
  check "cassie: trace within 1e-6 (m, m/s) of mcplan-run's"     awk -v m="$(echo "$d" | cut -d' ' -f2)" 'BEGIN { exit !(m <= 1e-6) }'
}

differ() { ! cmp -s "$1" "$2"; }
# errors_case LABEL "WORLD" "PLAN" "ERRORS" DURATION PLANNER_ARGS: one
# domain of the errors scenario.
errors_case() {
  local label=$1 w=$2 plan=$3 e=$4 dur=$5 pargs=$6
  "$B/mcplan-run" $w $plan $e --duration "$dur" --trace "$tmp/$label-run.csv" --json \
    >"$tmp/$label-run.json" || fail=1
  "$B/mcplan-run" $w $plan --duration "$dur" --trace "$tmp/$label-exact.csv" --json \
    >"$tmp/$label-exact.json" || fail=1
  robot_run "$label" $pargs -- $w $plan $e --duration "$dur" --trace "$tmp/$label.csv"
  local c; c=$(json "$tmp/$label.json" cycles)
  echo "  $label: $c cycles, success $(json "$tmp/$label.json" success) (in process" \
       "$(json "$tmp/$label-run.json" success); without errors $(json "$tmp/$label-exact.json" success));" \
       "$(json "$tmp/$label.json" terrain_maps) maps, $(json "$tmp/$label.json" state_estimates) estimates published," \
       "$(json "$tmp/$label.planner.json" planned) planned"
  check "$label: the same trace as mcplan-run with the same errors, byte for byte" \
    cmp -s "$tmp/$label-run.csv" "$tmp/$label.csv"
  check "$label: the errors changed the run (trace differs from the exact one)" \
    differ "$tmp/$label-exact.csv" "$tmp/$label.csv"
  check "$label: a map before every state, and the first" [ "$(json "$tmp/$label.json" terrain_maps)" = $((c + 1)) ]
  check "$label: an estimate every state, none refused" \
    [ "$(json "$tmp/$label.json" state_estimates)/$(json "$tmp/$label.json" estimates_refused)" = "$c/0" ]
  check "$label: the maps taken in place" grep -q "taken into the model in place" "$tmp/$label.planner.log"
  check "$label: nothing rejected by the planner" \
    [ "$(json "$tmp/$label.planner.json" rejected_value)/$(json "$tmp/$label.planner.json" rejected_domain)" = 0/0 ]
  check "$label: every state planned from its portable part" all_portable "$tmp/$label.planner.json"
}

errors() {
  echo "errors: the world side's errors over LCM against mcplan-run's in-process view"
  errors_case b2d "--domain biped2d --terrain gaps --terrain-seed 7 --seed 7" \
    "--planner mcds --budget 10 --horizon 3 --noise 0.05" \
    "--terrain-error 0.02 --terrain-error-fresh --state-error-pos 0.01 --state-error-vel 0.05 --model-error 0.1" \
    9 "--domain biped2d --planner mcds --budget 10 --horizon 3 --seed 7"
  # Cassie: the boxes 5 cm off (its floor exact), the planner on another
  # course until the first map.
  errors_case cas "--domain cassie --terrain course --terrain-seed 3 --seed 3" \
    "--planner mcds --budget 1.5 --horizon 1.5" \
    "--terrain-error 0.05 --terrain-error-fresh --state-error-pos 0.01 --state-error-vel 0.05 --model-error 0.1" \
    3 "--domain cassie --seed 3 --planner mcds --budget 1.5 --horizon 1.5"
}

# estimator_case LABEL "WORLD" "PLAN" "ERRORS" "ESTIMATOR" DURATION: the
# world with ERRORS, the planner told ERRORS and running ESTIMATOR, against
# mcplan-run with both (and, for the check that the estimator acted, the
# lockstep run without ESTIMATOR).
estimator_case() {
  local label=$1 w=$2 plan=$3 e=$4 est=$5 dur=$6
  "$B/mcplan-run" $w $plan $e $est --duration "$dur" --trace "$tmp/$label-run.csv" --json \
    >"$tmp/$label-run.json" || fail=1
  robot_run "$label" $w $plan $e $est -- $w $plan $e --duration "$dur" --trace "$tmp/$label.csv"
  robot_run "$label-raw" $w $plan -- $w $plan $e --duration "$dur" --trace "$tmp/$label-raw.csv"
  local c; c=$(json "$tmp/$label.json" cycles)
  echo "  $label: $c cycles, success $(json "$tmp/$label.json" success) (in process" \
       "$(json "$tmp/$label-run.json" success); the daemon without its estimator" \
       "$(json "$tmp/$label-raw.json" success)); estimator: $(json "$tmp/$label.planner.json" est_cycles) cycles," \
       "$(json "$tmp/$label.planner.json" est_base_fixes) base and $(json "$tmp/$label.planner.json" est_velocity_fixes) velocity fixes," \
       "$(json "$tmp/$label.planner.json" est_kalman_updates) Kalman updates, $(json "$tmp/$label.planner.json" est_id_updates) identification updates;" \
       "in process: $(json "$tmp/$label-run.json" base_fixes) base fixes, $(json "$tmp/$label-run.json" kalman_updates) Kalman updates," \
       "$(json "$tmp/$label-run.json" id_updates) identification updates"
  check "$label: the same trace as mcplan-run with the same flags, byte for byte" \
    cmp -s "$tmp/$label-run.csv" "$tmp/$label.csv"
  check "$label: the daemon's estimator ran every planned cycle" \
    [ "$(json "$tmp/$label.planner.json" estimator)/$(json "$tmp/$label.planner.json" est_cycles)" = "1/$(json "$tmp/$label.planner.json" planned)" ]
  check "$label: the estimator changed the plan (trace differs without it)" \
    differ "$tmp/$label-raw.csv" "$tmp/$label.csv"
  check "$label: every state planned from its portable part" all_portable "$tmp/$label.planner.json"
}

estimator() {
  echo "estimator: the daemon's robot-side estimation against mcplan-run's in process"
  local w="--domain biped2d --terrain gaps --terrain-seed 7 --seed 7"
  # Action noise too: the identification allows for the planner's noise
  # model in both.
  local plan="--planner mcds --budget 10 --horizon 3 --noise 0.02"
  estimator_case kalman "$w" "$plan" "--state-error-pos 0.01 --state-error-vel 0.05" \
    "--contact-base --state-kalman 0.3" 9
  check "kalman: walked the whole 9 s" [ "$(json "$tmp/kalman.json" success)" = true ]
  check "kalman: the Kalman filter updated and the feet moved the base" \
    [ "$(json "$tmp/kalman.planner.json" est_kalman_updates)" -gt 0 ] && \
    [ "$(json "$tmp/kalman.planner.json" est_base_fixes)" -gt 0 ]
  estimator_case model-id "$w" "$plan" "--model-error 0.1" "--model-id 16 --model-id-sigma 0.001" 9
  check "model-id: walked the whole 9 s" [ "$(json "$tmp/model-id.json" success)" = true ]
  check "model-id: the identification updated" [ "$(json "$tmp/model-id.planner.json" est_id_updates)" -gt 0 ]
  # --ground-fix with a state error: the feet it corrects the map under
  # are the ones the robot feels, in process the world's contacts, over
  # LCM the contact flags of the state message (version 3; before them
  # the daemon took the feet its legs load on the noisy state, and this
  # case left mcplan-run's trace).
  estimator_case ground-fix "$w" "$plan" \
    "--terrain-error 0.02 --terrain-error-fresh --state-error-pos 0.01 --state-error-vel 0.05" \
    "--ground-fix" 9
  check "ground-fix: the world sent its contact flags, the estimator took them every cycle" \
    [ "$(json "$tmp/ground-fix.planner.json" est_contact_states)" = "$(json "$tmp/ground-fix.planner.json" planned)" ]
  check "ground-fix: the feet corrected the map" [ "$(json "$tmp/ground-fix.planner.json" est_map_fixes)" -gt 0 ]
  # The same world without the flags (mcplan-sim --no-contact-flags, as a
  # robot with no contact sensing or an older sender): the daemon takes
  # the feet the legs load and leaves mcplan-run's trace, so the flags
  # are what makes the case equal.
  local gw="--terrain-error 0.02 --terrain-error-fresh --state-error-pos 0.01 --state-error-vel 0.05"
  robot_run ground-fix-noflags $w $plan $gw --ground-fix -- $w $plan $gw --no-contact-flags \
    --duration 9 --trace "$tmp/ground-fix-noflags.csv"
  echo "  ground-fix: $(json "$tmp/ground-fix.planner.json" est_map_fixes) map fixes on" \
       "$(json "$tmp/ground-fix.planner.json" est_contact_states) states with contact flags; without the" \
       "flags: success $(json "$tmp/ground-fix-noflags.json" success), $(json "$tmp/ground-fix-noflags.planner.json" est_map_fixes) map fixes," \
       "the trace leaves mcplan-run's at cycle $(($(cmp "$tmp/ground-fix-run.csv" "$tmp/ground-fix-noflags.csv" | sed 's/.* line //') - 2))"
  check "ground-fix without contact flags: the estimator had none" \
    [ "$(json "$tmp/ground-fix-noflags.planner.json" est_contact_states)" = 0 ]
  check "ground-fix without contact flags: the trace leaves mcplan-run's" \
    differ "$tmp/ground-fix-run.csv" "$tmp/ground-fix-noflags.csv"
  # Every error, and every row --preset robot expands to for biped2d.
  estimator_case all "$w" "$plan" \
    "--terrain-error 0.02 --terrain-error-fresh --state-error-pos 0.01 --state-error-vel 0.05 --model-error 0.1" \
    "--dgen learned --reuse --fall-tau 0.25 --noise-samples 2 --map-fusion --ground-fix --contact-base --state-kalman 0.3" 9
  check "all: walked the whole 9 s" [ "$(json "$tmp/all.json" success)" = true ]
}

yard() {
  echo "yard: models/worlds/yard.terrain (Cassie boxes) through messages only"
  local f=models/worlds/yard.terrain
  local mcds="--planner mcds --horizon 4.5 --budget 30 --threads 2 --seed 1"
  robot_run ymcds --domain cassie $mcds -- --domain cassie --terrain-file "$f" $mcds --duration 12
  robot_run yblind --domain cassie --planner blind -- --domain cassie --terrain-file "$f" --planner blind --duration 12
  local p
  for p in ymcds yblind; do
    echo "  $p: success $(json "$tmp/$p.json" success), fell at $(json "$tmp/$p.json" fell_at)," \
         "$(json "$tmp/$p.json" cycles) cycles, distance $(json "$tmp/$p.json" distance) m;" \
         "planner: $(json "$tmp/$p.planner.json" planned) planned, $(json "$tmp/$p.planner.json" from_portable) from portable states"
  done
  check "the planner took the message's boxes into its model" \
    grep -q "0 platforms and 14 boxes\|1 platforms and 14 boxes" "$tmp/ymcds.planner.log"
  check "MCDS: 12 s without touching a box (past the first wall)" [ "$(json "$tmp/ymcds.json" success)" = true ]
  check "MCDS: every state planned from its portable part" \
    all_portable "$tmp/ymcds.planner.json"
  check "blind ran into a box" [ "$(json "$tmp/yblind.json" success)" = false ]
}

case "$scenario" in
  all) for s in python file yard portable errors estimator; do "$s"; done ;;
  python|file|yard|portable|errors|estimator) "$scenario" ;;
  *) echo "unknown scenario '$scenario'" >&2; exit 2 ;;
esac
[ "$fail" = 0 ] && echo "ok" || echo "FAILED"
exit "$fail"
