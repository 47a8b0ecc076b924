#!/usr/bin/env bash
# How hard the weave course is, and that it can be done (make weave-held):
#   docs/figures/weave-held.csv    each action held from the start for 30 s
#                                  on terrain seeds 1..N (touched, fell, success)
#   docs/figures/weave-blind.csv   the blind walker (mcplan-run --planner blind)
#                                  on the same seeds: success, terminal cause
#   docs/figures/weave-routes.csv  the generator's route of each seed replayed
#                                  in MuJoCo: cleared every box, passed the end
#   tools/weave-held.sh [BUILD_DIR] [SEEDS]     (WEAVE_SEEDS, default 100)
set -eu
build=${1:-build}; seeds=${2:-${WEAVE_SEEDS:-100}}
tmp=$(mktemp)
CAS_SEEDS=$seeds "$build/mcplan-cassie-walk" weave-held 30 > "$tmp"
sed -n 's/^csv://p' "$tmp" > docs/figures/weave-held.csv
grep -v '^csv:' "$tmp"
echo "terrain_seed,success,terminal_cause,fell_at,distance" > docs/figures/weave-blind.csv
for s in $(seq 1 "$seeds"); do
  "$build/mcplan-run" --domain cassie --planner blind --terrain weave --terrain-seed "$s" \
    --json | tr -d '{}' | tr ',' '\n' | awk -v s="$s" -F': ' '
      { gsub(/[" ]/, "", $1); gsub(/"/, "", $2); v[$1] = $2 }
      END { print s "," (v["success"] == "true") "," v["terminal_cause"] "," v["fell_at"] "," v["distance"] }'
done >> docs/figures/weave-blind.csv
awk -F, 'NR > 1 { n++; ok += $2; c[$3]++ }
  END { printf "blind walker: %d/%d succeeded;", ok, n; for (k in c) printf " %s %d", k, c[k]; print "" }' \
  docs/figures/weave-blind.csv
CAS_SEEDS=$seeds "$build/mcplan-cassie-walk" weave 30 > "$tmp"
sed -n 's/^csv://p' "$tmp" > docs/figures/weave-routes.csv
grep -v '^csv:' "$tmp"
rm -f "$tmp"
