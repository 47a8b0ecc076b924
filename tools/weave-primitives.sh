#!/usr/bin/env bash
# Measure Cassie's action primitives on the real model and write them where
# the weave course's kinematic model reads them:
#   docs/figures/cassie-primitives.csv   (every row, with the spread)
#   src/cassie/weave.c                   (the start's walk, between BEGIN/END primitives)
#   tools/weave-primitives.sh [BUILD_DIR]     (make weave-primitives)
# The C block is made from the CSV, so the two always agree; the extent
# line goes to stdout (compare CAS_WEAVE_FOOT_* in src/cassie/course.h).
set -eu
build=${1:-build}
out=$(mktemp)
"$build/mcplan-cassie-walk" primitives >"$out"
sed -n 's/^csv://p' "$out" > docs/figures/cassie-primitives.csv
grep '^extent' "$out"
block=$(mktemp)
awk -F, -v NS=40 '
  $1 == "start" { st[$3] = sprintf("{%sf, %sf}", $4, $5) }
  END {
    print "/* measured by `mcplan-cassie-walk primitives` on models/cassie.xml:"
    print " * the pelvis x, y after each cycle of walking from the start */"
    print "static const float START[CAS_WEAVE_NSTART][2] = {"
    for (c = 0; c < NS; c++) printf "    %s,\n", st[c]
    print "};"
  }' docs/figures/cassie-primitives.csv > "$block"
awk -v blk="$block" '
  /BEGIN primitives/ { print; while ((getline l < blk) > 0) print l; skip = 1; next }
  /END primitives/ { skip = 0 }
  !skip { print }' src/cassie/weave.c > "$out.c"
mv "$out.c" src/cassie/weave.c
rm -f "$out" "$block"
echo "(the model's velocity lags are fitted to MuJoCo replays: tools/weave-fit.py)"
echo "wrote docs/figures/cassie-primitives.csv and the table in src/cassie/weave.c"
