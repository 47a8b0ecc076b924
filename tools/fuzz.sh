#!/usr/bin/env bash
# Runs the libFuzzer builds of tests/fuzz (mk/fuzz.mk), from the repository
# root.
#   tools/fuzz.sh run SECONDS TARGET...    each target SECONDS s, starting
#       from the committed corpus; new inputs go to build/fuzz/corpus/T/,
#       a finding to build/fuzz/T-crash-* (and the run fails). Prints per
#       target the executions and the coverage reached (libFuzzer's cov:
#       edges and ft: features).
#   tools/fuzz.sh merge 0 TARGET...        adds what build/fuzz/corpus/T/
#       found to tests/fuzz/corpus/T/, keeping only inputs that add coverage
set -u
mode=$1 secs=$2; shift 2
F=build/fuzz
status=0
for t in "$@"; do
  bin=$F/fuzz_$t seeds=tests/fuzz/corpus/$t work=$F/corpus/$t
  mkdir -p "$work"
  log=$F/$t.log
  case "$mode" in
    run)
      # -rss_limit_mb: MuJoCo's model is ~100 MB under ASan.
      "$bin" -max_total_time="$secs" -print_final_stats=1 -rss_limit_mb=4096 \
        -timeout=10 -artifact_prefix="$F/$t-" "$work" "$seeds" >"$log" 2>&1
      rc=$?
      last=$(grep -E '^#[0-9]+' "$log" | tail -1)
      execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
      cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
      ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
      printf 'fuzz %-8s %4ss: %10s execs, cov %5s, ft %5s, corpus %s%s\n' "$t" "$secs" \
        "${execs:-?}" "${cov:-?}" "${ft:-?}" "$(ls "$work" | wc -l)" \
        "$([ "$rc" != 0 ] && echo ", FAILED (status $rc, see $log)")"
      [ "$rc" != 0 ] && { grep -E 'ERROR|FUZZ_CHECK|runtime error|SUMMARY' "$log" | head -5; status=1; }
      ;;
    merge)
      "$bin" -merge=1 -rss_limit_mb=4096 "$seeds" "$work" >"$log" 2>&1 || status=1
      echo "fuzz $t: corpus $(ls "$seeds" | wc -l) files"
      ;;
  esac
done
exit $status
