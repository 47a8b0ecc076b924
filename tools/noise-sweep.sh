#!/usr/bin/env bash
# Success counts of planners on the biped2d gap terrain (blind on flat too)
# over a range of world-noise levels, one episode per terrain seed.
#   tools/noise-sweep.sh [-n SEEDS] [-s FIRST_SEED] [-p PLANNERS] [-t TERRAIN] SIGMA...
# e.g. tools/noise-sweep.sh -n 20 -p blind,mcds 0 0.03 0.05
# Prints one row per planner and noise level: successes / episodes and the
# mean RMS velocity error of the successful ones. Runs one episode at a
# time (the machine is shared). BUILD selects the build dir (build).
set -euo pipefail
n=20 first=1 planners=blind,uct,mcds terrain=gaps
while getopts "n:s:p:t:" opt; do
  case $opt in
    n) n=$OPTARG ;; s) first=$OPTARG ;; p) planners=$OPTARG ;; t) terrain=$OPTARG ;;
    *) echo "usage: $0 [-n SEEDS] [-s FIRST] [-p PLANNERS] [-t TERRAIN] SIGMA..." >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || { echo "$0: give at least one noise sigma" >&2; exit 2; }
run=${BUILD:-build}/mcplan-run
[ -x "$run" ] || { echo "$0: $run not built (make)" >&2; exit 2; }
printf '%-6s %-6s %7s %9s %s\n' planner sigma success rms_verr failed_seeds
for p in ${planners//,/ }; do
  for sigma in "$@"; do
    ok=0 tot=0 verr=0 failed=""
    for ((s = first; s < first + n; s++)); do
      out=$("$run" --planner "$p" --terrain "$terrain" --terrain-seed "$s" \
                   --seed "$s" --noise "$sigma" --json)
      tot=$((tot + 1))
      if [[ $out == *'"success": true'* ]]; then
        ok=$((ok + 1))
        v=$(sed -n 's/.*"rms_velocity_error": \([0-9.e+-]*\).*/\1/p' <<<"$out")
        verr=$(awk -v a="$verr" -v b="$v" 'BEGIN { print a + b }')
      else
        failed="$failed $s"
      fi
    done
    mean=$(awk -v a="$verr" -v k="$ok" 'BEGIN { if (k) printf "%.3f", a / k; else print "-" }')
    printf '%-6s %-6s %3d/%-3d %9s%s\n' "$p" "$sigma" "$ok" "$tot" "$mean" "${failed:+ }${failed# }"
  done
done
