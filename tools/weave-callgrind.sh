#!/usr/bin/env bash
# Instructions per simulated second of Cassie walking on a given model
# (valgrind callgrind, collecting inside cas_advance only, as
# tools/callgrind.sh counts the full model): make callgrind-cassie runs it
# on the planning model, models/cassie-plan.xml.
#   tools/weave-callgrind.sh BUILD_DIR SECONDS MODEL [MAX_PER_SIM_SECOND]
set -eu
build=${1:-build}; secs=${2:-6}; model=${3:-models/cassie-plan.xml}; bound=${4:-}
out=$(mktemp)
valgrind --tool=callgrind --toggle-collect=cas_advance --callgrind-out-file=/dev/null \
  "$build/mcplan-cassie-walk" walk "$secs" "$model" >"$out.stdout" 2>"$out"
ir=$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$out" | tail -n 1)
if grep -q "terminal 1" "$out.stdout"; then echo "cassie fell while walking on $model" >&2; exit 1; fi
rm -f "$out" "$out.stdout"
awk -v ir="$ir" -v s="$secs" -v m="$model" 'BEGIN {
  printf "cassie walk on %s, %g simulated s: %.4g instructions per simulated second\n", m, s, ir / s }'
if [ -n "$bound" ] && awk -v ir="$ir" -v s="$secs" -v b="$bound" 'BEGIN { exit !(ir / s > b) }'; then
  echo "cassie ($model): over the bound of $bound instructions per simulated second" >&2
  exit 1
fi
