#!/usr/bin/env bash
# The measurements of docs/cassie-world-model.md: the blind walker on
# Menagerie's model and ours, and the next-cycle prediction error of a
# planner on ours for a world on Menagerie's. Builds tools/cassie-world-model.c
# against build/'s libraries (run `make` first).
#   tools/cassie-world-model.sh [OUTDIR]   (docs/data/cassie-world-model)
set -eu
cd "$(dirname "$0")/.."
out=${1:-docs/data/cassie-world-model}
mkdir -p "$out" build
bin=build/cassie-world-model
cc -std=c11 -O2 -Wall -Wextra -Werror -Iinclude -Isrc tools/cassie-world-model.c \
  build/libmcplan-cassie.a build/libmcplan-core.a -lmujoco -lpthread -lm -o "$bin"
M=models/menagerie/cassie.xml
O=models/cassie.xml
{
  "$bin" walk $M 60
  "$bin" walk $O 60
  "$bin" walk $O 60 0.0005
  "$bin" walk $M 60 0.001
  "$bin" walk $M 60 0.002
  "$bin" walk $M 60 0.004 || true
} 2>/dev/null | tee "$out/walk.txt"
: >"$out/predict.txt"
short() { case "$1" in "$M") echo menagerie ;; "$O") echo ours ;; *) basename "$1" .xml ;; esac; }
# WORLD PLANNER [PLANNER_DT (0: its own) [MODEL_ERROR of the world]]
for seed in 1 2 3; do
  for pair in "$M $O" "$M $O 0.0005" "$O $O" "$M $M" "$O $O 0 0.1" "$O $O 0 0.2" "$M $O 0 0.1"; do
    set -- $pair
    tag=world-$(short "$1")${4:+-error$4}_planner-$(short "$2")
    [ "${3:-0}" != 0 ] && tag=$tag-dt$3
    "$bin" predict "$1" "$2" 200 "$seed" ${3:-} ${4:-} 2>>"$out/predict.txt" |
      sed -n 's/^csv://p;/^[0-9]/p' > "$out/predict-$tag-seed$seed.csv"
  done
done 2> >(grep -v '^cassie:' >&2)
grep -v '^cassie:' "$out/predict.txt" > "$out/predict.tmp" && mv "$out/predict.tmp" "$out/predict.txt"
cat "$out/predict.txt"
