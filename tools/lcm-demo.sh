#!/usr/bin/env bash
# make lcm-demo: mcplan-sim (the world, in real time) and mcplan-planner (the
# planner daemon) as two processes in a private network namespace, for one
# 30 s run; lcm-logger records it and mcplan-log-svg draws it. Both summaries
# are printed.
#   tools/lcm-demo.sh BUILD [shared flags: --domain ... --duration S]
# The files go to $LCM_DEMO_OUT (default BUILD): lcm-demo.lcmlog, lcm-demo.svg
# (drawn from the recording), lcm-demo-sim.svg, lcm-demo-planner.{txt,err}.
# $LCM_DEMO_PLANNER_ARGS: flags for the planner only (e.g. "--model
# models/cassie-plan.xml": the planner on its planning model, the world on
# the full one).
set -u
here=$(cd "$(dirname "$0")" && pwd)
B=${1:-build}
shift || true
if [ "${MCPLAN_LCM_DEMO_NS:-}" != 1 ]; then
  MCPLAN_LCM_DEMO_NS=1 exec bash "$here/lcm-netns.sh" bash "$0" "$B" "$@"
fi
args=("$@")
O=${LCM_DEMO_OUT:-$B}
mkdir -p "$O"
log="$O/lcm-demo.lcmlog"
svg="$O/lcm-demo.svg"
lcm-logger -q -f "$log" 2>/dev/null &
logger=$!
# shellcheck disable=SC2086 # word-split on purpose: a list of flags
"$B/mcplan-planner" "${args[@]}" ${LCM_DEMO_PLANNER_ARGS:-} >"$O/lcm-demo-planner.txt" 2>"$O/lcm-demo-planner.err" &
planner=$!
trap 'kill -TERM $planner $logger 2>/dev/null' EXIT
for _ in $(seq 100); do grep -q listening "$O/lcm-demo-planner.err" && break; sleep 0.05; done
echo "== mcplan-sim (the world, real time) =="
"$B/mcplan-sim" "${args[@]}" --svg "$O/lcm-demo-sim.svg"
rc=$?
sleep 0.2
kill -TERM "$planner"; wait "$planner"
kill -INT "$logger"; wait "$logger" 2>/dev/null
echo "== mcplan-planner (the daemon) =="
cat "$O/lcm-demo-planner.txt"
echo "== recording =="
echo "  $log ($(du -h "$log" | cut -f1))"
"$B/mcplan-log-svg" "$log" "$svg" ${LCM_DEMO_CYCLES:+--cycles-csv "$LCM_DEMO_CYCLES"} | sed 's/^/  /'
exit $rc
