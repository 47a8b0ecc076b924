# Shared by the LCM scripts (the tests tools/lcm-*test.sh and spy-shot.sh,
# the measurements faults-measure.sh, imperfect-lcm.sh and soak.sh);
# sourced, not run. The caller sets, before sourcing: here (the tools
# folder), lcm_args (its own arguments), lcm_name (its name in messages)
# and lcm_tmp (the prefix of its temporary folder); B (the build folder)
# for start_planner; lcm_signal (TERM) the signal its processes are
# stopped with at the end. Sourcing then re-runs the calling script (with
# lcm_args) in a private network namespace (lcm-netns.sh; exit 77 when
# none can be made), makes $tmp, and on exit stops every process in $pids
# and the one in $planner and removes $tmp (KEEP=1 keeps it). After it:
# check, the JSON readers and start_planner / stop_planner; $fail is 1
# once a check failed.

if [ "${MCPLAN_LCM_TEST_NS:-}" != 1 ]; then
  if ! bash "$here/lcm-netns.sh" true 2>/dev/null; then
    echo "$lcm_name: cannot create a network namespace; skipped" >&2
    exit 77
  fi
  MCPLAN_LCM_TEST_NS=1 exec bash "$here/lcm-netns.sh" bash "$0" "${lcm_args[@]}"
fi

tmp=$(mktemp -d "$lcm_tmp.XXXXXX")
pids=()
cleanup() {
  for p in "${pids[@]}" ${planner:+"$planner"}; do kill -"${lcm_signal:-TERM}" "$p" 2>/dev/null; done
  wait 2>/dev/null
  [ -n "${KEEP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"
}
trap cleanup EXIT
fail=0
check() { # check DESCRIPTION CONDITION...
  local what=$1; shift
  if "$@"; then echo "  ok: $what"; else echo "  FAILED: $what"; fail=1; fi
}
# The programs print one flat JSON object on one line; these read it with
# sed and awk only. members FILE: one "key": value per line.
members() { sed -e 's/^{//' -e 's/}$//' -e 's/, "/\n"/g' "$1"; }
# json FILE KEY: one member's value (strings without their quotes).
json() { members "$1" | sed -n "s/^\"$2\": \"\{0,1\}\([^\"]*\)\"\{0,1\}\$/\1/p"; }
wait_ready() { # the planner prints "listening" once subscribed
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
