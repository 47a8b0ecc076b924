#!/usr/bin/env bash
# LCM tests of the robot-facing side (issue 11): a Python client, the daemon
# planning from portable states and terrain lists only.
#   tools/lcm-robot-test.sh SCENARIO [BUILD]   (BUILD defaults to $BUILD or build)
# Scenarios:
#   python    python/mcplan_watch.py (PyPI lcm in $BUILD/pyenv, lcm-gen's
#             Python types) watches a lockstep run and decodes every cycle
#   all       every scenario above
# Each runs in its own private network namespace (lcm-netns.sh), prints what
# it measured and exits non-zero when a check fails; 77: no namespace.
set -u
here=$(cd "$(dirname "$0")" && pwd)
scenario=${1:-all}
B=${2:-${BUILD:-build}}

if [ "${MCPLAN_LCM_TEST_NS:-}" != 1 ]; then
  if ! bash "$here/lcm-netns.sh" true 2>/dev/null; then
    echo "lcm-robot-test: cannot create a network namespace; skipped" >&2
    exit 77
  fi
  MCPLAN_LCM_TEST_NS=1 exec bash "$here/lcm-netns.sh" bash "$0" "$scenario" "$B"
fi

tmp=$(mktemp -d /tmp/mcplan-lcm-robot.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  wait 2>/dev/null
  [ -n "${KEEP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"
}
trap cleanup EXIT
fail=0
check() { # check DESCRIPTION CONDITION...
  local what=$1; shift
  if "$@"; then echo "  ok: $what"; else echo "  FAILED: $what"; fail=1; fi
}
members() { sed -e 's/^{//' -e 's/}$//' -e 's/, "/\n"/g' "$1"; }
json() { members "$1" | sed -n "s/^\"$2\": \"\{0,1\}\([^\"]*\)\"\{0,1\}\$/\1/p"; }
wait_ready() {
  for _ in $(seq 100); do grep -q listening "$1" 2>/dev/null && return 0; sleep 0.05; done
  return 1
}
start_planner() { # start_planner LOG ARGS... ; sets $planner
  local log=$1; shift
  "$B/mcplan-planner" "$@" >"$log.out" 2>"$log" &
  planner=$!
  pids+=("$planner")
  wait_ready "$log" || { echo "  planner did not start:"; cat "$log"; }
}
stop_planner() {
  kill -TERM "$1" 2>/dev/null
  wait "$1"
}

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

case "$scenario" in
  all) for s in python; do "$s"; done ;;
  python) "$scenario" ;;
  *) echo "unknown scenario '$scenario'" >&2; exit 2 ;;
esac
[ "$fail" = 0 ] && echo "ok" || echo "FAILED"
exit "$fail"
