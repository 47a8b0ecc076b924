#!/usr/bin/env bash
# The cluster recipe of docs/experiments.md, on this machine: GNU parallel
# runs N shards of a small sweep, mcplan-experiment --merge combines them,
# and the merge must equal a single run (wall-time columns aside).
#   usage: tools/shards-parallel-test.sh WORKDIR   (BUILD=build by default)
set -euo pipefail
work=${1:?usage: $0 WORKDIR}
exe=${BUILD:-build}/mcplan-experiment
grid=(--planner blind,uct,mcds --horizon 0.6 --budget 3 --noise 0,0.1
      --duration 1.5 --trials 4 --seed 11 --quiet)
shards=3
rm -rf "$work" && mkdir -p "$work"

"$exe" "${grid[@]}" --out "$work/single.csv" >/dev/null
# One job per shard; on a cluster, add -S host1,host2 --workdir . (see docs).
parallel --halt now,fail=1 -j 2 \
  "$exe" "${grid[@]}" --shard {}/$shards --out "$work/shard{}.csv" '>/dev/null' \
  ::: $(seq 1 $shards)
"$exe" --merge "$work/merged.csv" "$work"/shard*.csv >/dev/null

strip() { cut -d, -f1-23 "$1"; }  # all but the two wall-time columns
if ! diff <(strip "$work/single.csv") <(strip "$work/merged.csv") >/dev/null; then
  echo "merged shards differ from a single run" >&2
  diff <(strip "$work/single.csv") <(strip "$work/merged.csv") | head >&2
  exit 1
fi
echo "ok: $shards shards via GNU parallel, merged == single run ($(($(wc -l <"$work/single.csv") - 1)) trials)"
