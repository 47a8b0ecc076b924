#!/usr/bin/env bash
# Deterministic timing: instructions per planning cycle, counted by
# valgrind's callgrind inside mcp_planner_plan only. The same binary and
# inputs give the same count on a busy or an idle machine, so a regression
# check can hold it to a bound where wall time would flake.
#   tools/callgrind.sh BUILD_DIR [CYCLES] [DOMAIN] [MAX_PER_SIM_SECOND]
# With MAX_PER_SIM_SECOND, exits 1 when a planner needs more instructions
# per simulated second than that (a regression bound for CI or bisecting).
#   tools/callgrind.sh BUILD_DIR SECONDS cassie-walk [MAX]
# counts Cassie walking instead (build/mcplan-cassie-walk walk SECONDS, collecting
# inside cas_advance only): the simulator and controller of every rollout.
set -eu
build=${1:-build}; cycles=${2:-5}; domain=${3:-biped2d}; bound=${4:-}
status=0
if [ "$domain" = cassie-walk ]; then
  out=$(mktemp)
  valgrind --tool=callgrind --toggle-collect=cas_advance --callgrind-out-file=/dev/null \
    "$build/mcplan-cassie-walk" walk "$cycles" >"$out.stdout" 2>"$out"
  ir=$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$out" | tail -n 1)
  if grep -q "terminal 1" "$out.stdout"; then echo "cassie fell while walking" >&2; exit 1; fi
  rm -f "$out" "$out.stdout"
  awk -v ir="$ir" -v s="$cycles" 'BEGIN {
    printf "cassie walk %g simulated s: %.4g instructions per simulated second\n", s, ir / s }'
  if [ -n "$bound" ] && awk -v ir="$ir" -v s="$cycles" -v b="$bound" 'BEGIN { exit !(ir / s > b) }'; then
    echo "cassie: over the bound of $bound instructions per simulated second" >&2
    exit 1
  fi
  exit 0
fi
for p in uct mcds; do
  out=$(mktemp)
  valgrind --tool=callgrind --toggle-collect=mcp_planner_plan \
    --callgrind-out-file=/dev/null "$build/mcplan-bench" --domain "$domain" \
    --callgrind "$p" "$cycles" >"$out.stdout" 2>"$out"
  ir=$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$out" | tail -n 1)
  sim=$(awk '{print $NF}' "$out.stdout")
  awk -v p="$p" -v ir="$ir" -v c="$cycles" -v s="$sim" -v d="$domain" 'BEGIN {
    printf "%s %-4s %d cycles: %.4g instructions per cycle, %.4g per simulated second (%.2f simulated s per cycle)\n",
      d, p, c, ir / c, ir / s, s / c }'
  rm -f "$out" "$out.stdout"
  if [ -n "$bound" ] && awk -v ir="$ir" -v s="$sim" -v b="$bound" 'BEGIN { exit !(ir / s > b) }'; then
    echo "$p: over the bound of $bound instructions per simulated second" >&2
    status=1
  fi
done
exit $status
