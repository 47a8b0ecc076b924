#!/usr/bin/env bash
# Runs each CMocka test binary given, from the repository root, and ends with
# one line "N passed, N failed" over all test cases. A binary that crashes or
# exits non-zero without reporting a failed case counts as one failure.
set -u
passed=0 failed=0 failed_names=""
for t in "$@"; do
  log=$(mktemp)
  CMOCKA_MESSAGE_OUTPUT=stdout "$t" >"$log" 2>&1
  rc=$?
  p=$(grep -c '^\[       OK \]' "$log")
  # cmocka names a failed case twice (as it fails, and in the list).
  f=$(grep -E '^\[  FAILED  \] [A-Za-z_]' "$log" | sort -u | wc -l)
  if [ "$rc" != 0 ] && [ "$f" = 0 ]; then f=1; fi
  if [ "$f" != 0 ]; then
    cat "$log"
    failed_names="$failed_names $(basename "$t")"
  else
    printf '%-36s %3d passed\n' "$(basename "$t")" "$p"
  fi
  passed=$((passed + p)); failed=$((failed + f))
  rm -f "$log"
done
[ -n "$failed_names" ] && echo "failing:$failed_names"
echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
