#!/usr/bin/env bash
# Runs each test binary given, from the repository root, and ends with one
# line "N passed, N failed, N skipped" over all test cases.
#
# A test can pass by accident in three ways, and each is caught here:
# - it skips (a tool or a network namespace is missing): counted and named;
#   under CI=true (or MCPLAN_NO_SKIP=1) a skip fails the run, so a CI
#   machine that lacks something cannot go green without running it;
# - it hangs: every binary runs under a timeout (TEST_TIMEOUT seconds,
#   300 by default); a hang is a failure with the binary's name;
# - it exits 0 before all its cases ran (an exit() inside a case, a crash
#   that a handler swallowed): cmocka announces "Running N test(s)" for each
#   group and "N test(s) run." at its end; every registered case must be
#   reported as passed, failed or skipped, else the binary counts as failed.
# A binary that crashes or exits non-zero without a failed case counts as
# one failure. Skip reasons are the lines a test prints starting "SKIP:"
# (tests/support/skip.h).
set -u
timeout_s=${TEST_TIMEOUT:-300}
no_skip=0
case "${CI:-}" in true|1|yes) no_skip=1 ;; esac
[ "${MCPLAN_NO_SKIP:-}" = 1 ] && no_skip=1
passed=0 failed=0 skipped=0 failed_names="" skipped_names="" reasons=""
# Sum of the numbers in lines matching a pattern (cmocka's group lines).
sum_of() { sed -n "$1" "$2" | awk '{ s += $1 } END { print s + 0 }'; }
for t in "$@"; do
  name=$(basename "$t")
  log=$(mktemp)
  CMOCKA_MESSAGE_OUTPUT=stdout timeout -k 10 "$timeout_s" "$t" >"$log" 2>&1
  rc=$?
  p=$(grep -c '^\[       OK \]' "$log")
  # cmocka names a failed or skipped case twice (as it happens, and in the
  # list at the end): count names, not lines.
  f=$(grep -E '^\[  FAILED  \] [A-Za-z_]' "$log" | sort -u | wc -l)
  s=$(grep -E '^\[  SKIPPED \] [A-Za-z_]' "$log" | sort -u | wc -l)
  registered=$(sum_of 's/^\[==========\] Running \([0-9]*\) test(s)\.$/\1/p' "$log")
  ran=$(sum_of 's/^\[==========\] \([0-9]*\) test(s) run\.$/\1/p' "$log")
  why=""
  if [ "$rc" = 124 ] || [ "$rc" = 137 ]; then
    why="timed out after ${timeout_s} s (TEST_TIMEOUT)"
  elif [ "$registered" = 0 ]; then
    why="ran no cmocka group (exit status $rc)"
  elif [ "$ran" != "$registered" ] || [ $((p + f + s)) -lt "$registered" ]; then
    why="registered $registered cases, finished $ran, reported $((p + f + s)) (exit status $rc)"
  elif [ "$rc" != 0 ] && [ "$f" = 0 ]; then
    why="exit status $rc without a failed case"
  fi
  [ -n "$why" ] && [ "$f" = 0 ] && f=1
  if [ "$f" != 0 ]; then
    cat "$log"
    echo "$name: FAILED${why:+: $why}"
    failed_names="$failed_names $name"
  else
    printf '%-36s %3d passed%s\n' "$name" "$p" \
      "$([ "$s" != 0 ] && printf ', %d SKIPPED' "$s")"
  fi
  if [ "$s" != 0 ]; then
    for c in $(grep -E '^\[  SKIPPED \] [A-Za-z_]' "$log" | sort -u | cut -c14-); do
      skipped_names="$skipped_names $name/$c"
    done
    reasons="$reasons$(grep -h '^SKIP:' "$log" | sort -u | sed "s|^|  $name: |")
"
  fi
  passed=$((passed + p)); failed=$((failed + f)); skipped=$((skipped + s))
  rm -f "$log"
done
[ -n "$failed_names" ] && echo "failing:$failed_names"
if [ "$skipped" != 0 ]; then
  echo "skipped:$skipped_names"
  printf '%s' "$reasons" | grep -v '^$'
  if [ "$no_skip" = 1 ]; then
    echo "CI=true: a skipped test fails the run (install what it needs)"
  fi
fi
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" = 0 ] && { [ "$no_skip" = 0 ] || [ "$skipped" = 0 ]; }
