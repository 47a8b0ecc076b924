#!/usr/bin/env bash
# Faults a robot network has, with real processes (mcplan-sim and one or two
# mcplan-planner) in a private network namespace (docs/faults.md).
#   tools/lcm-faults-test.sh SCENARIO [BUILD]   (BUILD: $BUILD or build)
# Scenarios:
#   two-lockstep   two planners answer one lockstep world: it follows the
#                  one named (--follow-planner), or the first to answer,
#                  and its trace is that planner's mcplan-run trace, byte
#                  for byte; the other's answers are ignored and counted,
#                  each side warns once
#   two-realtime   the same in real time: every cycle's action from one
#                  planner
#   failover       the followed planner dies (kill -9 in real time; exits
#                  after 10 cycles in lockstep): the world lets it go after
#                  --planner-switch-cycles silent cycles and follows the
#                  other; with --follow-planner it never switches
#   faults         both sides drop, delay, duplicate and reorder what they
#                  receive: the world walks, holds the last action when
#                  none comes, the planner plans each state at most once
#   stall          the planner stopped for 2 s (SIGSTOP, SIGCONT): the world
#                  walks on; the planner plans the newest state, not the
#                  backlog, and the world gets actions again within 2 cycles
#   world-restart  the world killed mid-run and started again (a new run
#                  id): the planner follows the new run from its cycle 0
#                  and misses none of its cycles
#   all            every scenario above
# Each prints what it measured; exit 1 when a check fails, 77 when no
# network namespace can be made.
set -u
here=$(cd "$(dirname "$0")" && pwd)
scenario=${1:-all}
B=${2:-${BUILD:-build}}
lcm_args=("$scenario" "$B")
lcm_name=lcm-faults-test
lcm_tmp=/tmp/mcplan-lcm-faults
. "$here/lib-lcm.sh"

WORLD="--domain biped2d --terrain flat --seed 7"
# cycle_ids FILE: the planner id each verbose cycle line took its action
# from (0: a miss), one per line.
cycle_ids() { sed -n 's/^cycle [0-9]*:.*, planner \([0-9]*\)$/\1/p' "$1"; }
# runs FILE: the distinct non-zero ids in the order they first took over,
# e.g. "11 22".
runs() { cycle_ids "$1" | awk '$1 != 0 && $1 != last { printf "%s%s", n++ ? " " : "", $1; last = $1 } END { print "" }'; }
# planned_cycles LOG: the cycles a planner planned (its --verbose lines).
planned_cycles() { sed -n 's/^cycle \([0-9]*\): .* rollouts.*/\1/p' "$1"; }
strictly_increasing() { awk 'NR > 1 && $1 <= last { bad = 1 } { last = $1 } END { exit bad }'; }

two_lockstep() {
  echo "two-lockstep: planners 11 (mcds) and 22 (uct) answer one lockstep world"
  local pa="--planner mcds --budget 10 --seed 7" pb="--planner uct --budget 10 --seed 8"
  local run="$WORLD --duration 6"
  "$B/mcplan-run" $run $pa --json --trace "$tmp/a.csv" >"$tmp/a.json" || fail=1
  "$B/mcplan-run" $run $pb --json --trace "$tmp/b.csv" >"$tmp/b.json" || fail=1
  check "the two planners choose differently here (the test can tell them apart)" \
    bash -c "! cmp -s '$tmp/a.csv' '$tmp/b.csv'"
  start_planner "$tmp/pa.log" $WORLD $pa --no-deadline --planner-id 11
  local p1=$planner
  start_planner "$tmp/pb.log" $WORLD $pb --no-deadline --planner-id 22
  local p2=$planner
  local k follow
  for follow in 22 first; do
    local flag=""
    [ "$follow" = first ] || flag="--follow-planner $follow"
    "$B/mcplan-sim" $run $pa --lockstep $flag --json --trace "$tmp/sim-$follow.csv" \
      >"$tmp/sim-$follow.json" 2>"$tmp/sim-$follow.err" || fail=1
    local f=$tmp/sim-$follow.json who
    who=$(json "$f" followed_planner)
    echo "  $follow: followed $who, seen $(json "$f" planner_ids), ignored" \
         "$(json "$f" actions_ignored_other_planner) actions and" \
         "$(json "$f" statuses_ignored_other_planner) statuses, $(json "$f" action_misses) misses"
    [ "$follow" = first ] || check "$follow: followed the named planner" [ "$who" = "$follow" ]
    check "$follow: followed 11 or 22" [ "$who" = 11 -o "$who" = 22 ]
    local want=$tmp/a.csv
    [ "$who" = 22 ] && want=$tmp/b.csv
    check "$follow: the trace is planner $who's own mcplan-run trace, byte for byte" \
      cmp -s "$want" "$tmp/sim-$follow.csv"
    check "$follow: two planners seen" [ "$(json "$f" planners_seen)" = 2 ]
    # The other planner's answers are ignored and counted. How many it
    # sends depends on which planner is faster on this machine at the time
    # (one that is slower plans only the newest of the states that came
    # while it searched), so the count is only required to be positive: a
    # bound from timing would make the test flaky on a loaded machine.
    check "$follow: the other's answers ignored" \
      [ "$(json "$f" actions_ignored_other_planner)" -ge 1 ]
    check "$follow: no misses" [ "$(json "$f" action_misses)" = 0 ]
    check "$follow: the world warned once" [ "$(grep -c WARNING "$tmp/sim-$follow.err")" = 1 ]
    sed -n '/WARNING/s/^/  /p' "$tmp/sim-$follow.err"
  done
  stop_planner "$p1"
  stop_planner "$p2"
  for k in a b; do
    check "planner $k warned once about the other" [ "$(grep -c 'WARNING: another planner' "$tmp/p$k.log")" = 1 ]
  done
  sed -n '/WARNING/s/^/  /p' "$tmp/pa.log"
}

two_realtime() {
  echo "two-realtime: planners 11 and 22 in real time, one world"
  start_planner "$tmp/pa.log" $WORLD --planner mcds --budget 5 --planner-id 11
  local p1=$planner
  start_planner "$tmp/pb.log" $WORLD --planner mcds --budget 5 --planner-id 22
  local p2=$planner
  "$B/mcplan-sim" $WORLD --duration 6 --json --verbose >"$tmp/sim.json" 2>"$tmp/sim.err" || fail=1
  stop_planner "$p1"
  stop_planner "$p2"
  local f=$tmp/sim.json
  echo "  followed $(json "$f" followed_planner), seen $(json "$f" planner_ids)," \
       "ignored $(json "$f" actions_ignored_other_planner) actions," \
       "$(json "$f" action_misses) misses of $(json "$f" cycles) cycles; takers: $(runs "$tmp/sim.err")"
  check "two planners seen" [ "$(json "$f" planners_seen)" = 2 ]
  check "one planner took every cycle" [ "$(runs "$tmp/sim.err" | wc -w)" = 1 ]
  check "that is the planner followed" [ "$(runs "$tmp/sim.err")" = "$(json "$f" followed_planner)" ]
  check "the other's answers ignored (>= half the cycles)" \
    [ $(($(json "$f" actions_ignored_other_planner) * 2)) -ge "$(json "$f" cycles)" ]
  check "at most 2 misses" [ "$(json "$f" action_misses)" -le 2 ]
  check "the world warned once" [ "$(grep -c WARNING "$tmp/sim.err")" = 1 ]
  check "each planner warned about the other" \
    bash -c "grep -q 'WARNING: another planner (id 22)' '$tmp/pa.log' && grep -q 'WARNING: another planner (id 11)' '$tmp/pb.log'"
}

failover() {
  echo "failover (real time): planner 11 killed at 3 s; 22 runs throughout"
  start_planner "$tmp/pa.log" $WORLD --planner mcds --budget 5 --planner-id 11
  local p1=$planner
  sleep 0.3 # 11 is up first, so it answers first
  "$B/mcplan-sim" $WORLD --duration 9 --json --verbose --planner-switch-cycles 3 \
    >"$tmp/sim.json" 2>"$tmp/sim.err" &
  local sim=$!
  pids+=("$sim")
  sleep 1
  start_planner "$tmp/pb.log" $WORLD --planner mcds --budget 5 --planner-id 22
  local p2=$planner
  sleep 2
  kill -9 "$p1"; wait "$p1" 2>/dev/null
  wait "$sim" || fail=1
  local f=$tmp/sim.json
  echo "  takers: $(runs "$tmp/sim.err"); $(json "$f" action_misses) misses," \
       "$(json "$f" planner_switches) switch"
  grep -E "has not answered|following planner" "$tmp/sim.err" | sed 's/^/  /'
  check "planner 11, then 22, never both in one cycle and never back" [ "$(runs "$tmp/sim.err")" = "11 22" ]
  check "one switch, to 22" [ "$(json "$f" planner_switches)" = 1 -a "$(json "$f" followed_planner)" = 22 ]
  check "the world said when it let 11 go" grep -q "planner 11 has not answered for 3 cycles" "$tmp/sim.err"
  # 3 silent cycles, then the first answer of 22 in the next: 3 or 4
  # (a loaded machine may make a cycle or two of 22's late: up to 6).
  check "misses: the 3 silent cycles and at most three more" \
    [ "$(json "$f" action_misses)" -ge 3 -a "$(json "$f" action_misses)" -le 6 ]
  stop_planner "$p2"

  echo "failover (lockstep): planner 11 exits after 10 cycles"
  start_planner "$tmp/pc.log" $WORLD --planner mcds --budget 5 --no-deadline --planner-id 11 --exit-after 10
  p1=$planner
  # 22 searches longer, so 11 answers first while it runs.
  start_planner "$tmp/pd.log" $WORLD --planner mcds --budget 40 --no-deadline --planner-id 22
  p2=$planner
  "$B/mcplan-sim" $WORLD --duration 6 --lockstep --lockstep-timeout 0.5 --follow-planner 11 \
    --json --verbose >"$tmp/named.json" 2>"$tmp/named.err" || fail=1
  wait "$p1" 2>/dev/null
  start_planner "$tmp/pe.log" $WORLD --planner mcds --budget 5 --no-deadline --planner-id 11 --exit-after 10
  p1=$planner
  "$B/mcplan-sim" $WORLD --duration 6 --lockstep --lockstep-timeout 0.5 \
    --json --verbose >"$tmp/ls.json" 2>"$tmp/ls.err" || fail=1
  wait "$p1" 2>/dev/null
  stop_planner "$p2"
  echo "  named 11: takers $(runs "$tmp/named.err"), $(json "$tmp/named.json" action_misses) misses;" \
       "first: takers $(runs "$tmp/ls.err"), $(json "$tmp/ls.json" action_misses) misses"
  check "--follow-planner 11: never switched; every cycle after its exit missed (10 answers of 20)" \
    [ "$(runs "$tmp/named.err")" = 11 -a "$(json "$tmp/named.json" action_misses)" = 10 ]
  check "first heard: 11 for 10 cycles, 22 after exactly 3 missed" \
    [ "$(runs "$tmp/ls.err")" = "11 22" -a "$(json "$tmp/ls.json" action_misses)" = 3 ]
}

faults() {
  echo "faults: 10 % drop, 10 % duplicated, 10 % reordered, 20 ms late, both sides, real time"
  local F="--fault-drop 0.1 --fault-dup 0.1 --fault-reorder 0.1 --fault-delay-ms 20"
  start_planner "$tmp/p.log" $WORLD --planner mcds --budget 5 --verbose --json $F --fault-seed 2
  "$B/mcplan-sim" $WORLD --duration 9 --json --verbose $F --fault-seed 3 \
    >"$tmp/sim.json" 2>"$tmp/sim.err" || fail=1
  stop_planner "$planner"
  local f=$tmp/sim.json
  local cycles misses actions
  cycles=$(json "$f" cycles); misses=$(json "$f" action_misses); actions=$(json "$f" actions_received)
  echo "  world: $cycles cycles, $actions actions, $misses misses, success $(json "$f" success);" \
       "injected: dropped $(json "$f" fault_dropped), duplicated $(json "$f" fault_duplicated)," \
       "reordered $(json "$f" fault_reordered), delayed $(json "$f" fault_delayed)"
  echo "  planner: $(cat "$tmp/p.log.out")"
  check "the world walked the whole run" [ "$(json "$f" success)" = true ]
  check "every cycle an action or a miss" [ $((actions + misses)) = "$cycles" ]
  check "misses roughly the losses explain (1 to 40 % of cycles)" \
    [ "$misses" -ge 1 -a $((misses * 10)) -le $((cycles * 4)) ]
  check "faults injected and counted on the world's side" \
    [ "$(json "$f" fault_dropped)" -gt 0 -a "$(json "$f" fault_duplicated)" -gt 0 -a "$(json "$f" fault_reordered)" -gt 0 ]
  check "and on the planner's (its JSON and its status)" \
    [ "$(json "$tmp/p.log.out" fault_dropped)" -gt 0 -a "$(json "$f" planner_fault_dropped)" -gt 0 ]
  local planned; planned=$(planned_cycles "$tmp/p.log")
  check "the planner planned each state at most once, in order ($(echo "$planned" | wc -l) plans)" \
    bash -c "echo '$planned' | awk 'NR > 1 && \$1 <= last { bad = 1 } { last = \$1 } END { exit bad }'"
  check "no more plans than cycles" [ "$(echo "$planned" | wc -l)" -le "$cycles" ]
}

stall() {
  echo "stall: the planner stopped for 2 s at 3 s (SIGSTOP), then continued"
  start_planner "$tmp/p.log" $WORLD --planner mcds --budget 5 --verbose --json
  "$B/mcplan-sim" $WORLD --duration 10 --json --verbose >"$tmp/sim.json" 2>"$tmp/sim.err" &
  local sim=$!
  pids+=("$sim")
  sleep 3
  kill -STOP "$planner"
  sleep 2
  kill -CONT "$planner"
  wait "$sim" || fail=1
  stop_planner "$planner"
  local f=$tmp/sim.json cycles misses
  cycles=$(json "$f" cycles); misses=$(json "$f" action_misses)
  local planned; planned=$(planned_cycles "$tmp/p.log")
  # The jump in the planned cycles: the backlog skipped.
  local jump; jump=$(echo "$planned" | awk 'NR > 1 && $1 - last > max { max = $1 - last } { last = $1 } END { print max + 0 }')
  # Misses in one block: no miss more than 2 cycles after the block's end.
  local block; block=$(cycle_ids "$tmp/sim.err" | awk '{ c = NR - 1 } $1 == 0 && c > 0 { if (!first) first = c; last = c; n++ } END { print first + 0, last + 0, n + 0 }')
  echo "  world: $cycles cycles, $misses misses (cycles first, last, count: $block), success $(json "$f" success)"
  echo "  planner: planned $(echo "$planned" | wc -l) cycles, largest jump $jump cycles; $(cat "$tmp/p.log.out")"
  check "the world walked on: all $cycles cycles, upright" [ "$(json "$f" success)" = true ]
  check "misses: the 2 s stop (6-7 cycles) and at most 2 more" [ "$misses" -ge 6 -a "$misses" -le 9 ]
  check "the misses are one block (no miss after it)" \
    bash -c "set -- $block; [ \$((\$2 - \$1 + 1)) = \$3 ]"
  # The stop holds back 6-7 states; a replay would plan each (jumps of 1).
  # A planner caught in mid-cycle finishes that state first and a state
  # sent at the moment it wakes may not be in yet, so the newest it takes
  # is 4 or more on (seen: 5, a CI run on 2026-12-18).
  check "the planner skipped the backlog (a jump of >= 4 cycles, not a replay)" [ "$jump" -ge 4 ]
  check "and planned in order, each state once" bash -c "echo '$planned' | awk 'NR > 1 && \$1 <= last { bad = 1 } { last = \$1 } END { exit bad }'"
  check "it planned fewer cycles than the world ran by the stop" \
    [ "$(echo "$planned" | wc -l)" -le $((cycles - 5)) ]
}

world_restart() {
  echo "world-restart: the world killed at 3 s, a new one 0.5 s later"
  start_planner "$tmp/p.log" $WORLD --planner mcds --budget 5 --json
  "$B/mcplan-sim" $WORLD --duration 9 --json >"$tmp/sim1.json" 2>"$tmp/sim1.err" &
  local s1=$!
  pids+=("$s1")
  sleep 3
  kill -9 "$s1"; wait "$s1" 2>/dev/null
  sleep 0.5
  "$B/mcplan-sim" $WORLD --duration 6 --json --verbose >"$tmp/sim2.json" 2>"$tmp/sim2.err" || fail=1
  stop_planner "$planner"
  local run2 misses
  run2=$(json "$tmp/sim2.json" run_id); misses=$(json "$tmp/sim2.json" action_misses)
  grep "following run" "$tmp/p.log" | sed 's/^/  planner: /'
  echo "  new world: run $run2, $(json "$tmp/sim2.json" cycles) cycles, $misses misses"
  check "the planner followed two runs" [ "$(grep -c 'following run' "$tmp/p.log")" = 2 ]
  check "the new run from its cycle 0" grep -q "following run $run2 from cycle 0" "$tmp/p.log"
  check "the new world missed no cycle (planned within its first)" [ "$misses" = 0 ]
  check "its statuses are the new run's" [ "$(json "$tmp/sim2.json" statuses)" -ge 19 ]
}

case "$scenario" in
  two-lockstep) two_lockstep ;;
  two-realtime) two_realtime ;;
  failover) failover ;;
  faults) faults ;;
  stall) stall ;;
  world-restart) world_restart ;;
  all) two_lockstep; two_realtime; failover; faults; stall; world_restart ;;
  *) echo "unknown scenario '$scenario'" >&2; exit 2 ;;
esac
exit $fail
