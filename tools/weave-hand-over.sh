#!/usr/bin/env bash
# The hand-over test (issue 23; docs/cassie-weave.md section 9): on every
# layout UCT failed at horizon 4.5 s among the Figure 5 trials of
# section 8 (docs/figures/weave-held-survival.csv, base seed 1001: each
# row's terrain seed and seed), UCT's run is handed over at decision cycle
# C + offset to MCDS, and, the control, to a fresh UCT (a new tree, the
# same state): mcplan-run --hand-over CYCLE:KIND. C is the first cycle of
# the run's final streak of cycles where no held action survives the
# horizon (docs/figures/weave-held-survival-cycles.csv, mask 0).
# Before a layout's hand-overs its UCT run is rerun as it was (the flags of
# tools/weave-held-survival.sh without the diagnosis, which changes
# nothing) and checked against the held-survival row: success and distance
# to the last digit (a row with to_planner "-", match 1; else match 0 and
# the script stops).
#   docs/figures/weave-hand-over.csv   one row a run: layout (the trial),
#       terrain_seed, seed, C, offset (hand-over at C - offset; "-" for the
#       rerun), hand_cycle, to_planner, success, distance, cause, fell_at,
#       (s; blank: it did not fall), cycles, match (the rerun's; blank for
#       hand-overs)
# Resumable: runs already in the output are skipped. One run at a time, at
# nice $HAND_NICE. The offsets in $HAND_OFFSETS order, every layout at an
# offset before the next offset (so a stopped run has whole offsets).
#   tools/weave-hand-over.sh [BUILD_DIR]
#   HAND_OFFSETS="0 6 3 10" HAND_TO="mcds uct" HAND_NICE=10
#   HAND_LAYOUTS="2 3 ..." (default: every failed UCT row at 4.5 s)
set -eu
build=${1:-build}
offsets=${HAND_OFFSETS:-0 6 3 10}
tos=${HAND_TO:-mcds uct}
nice_level=${HAND_NICE:-10}
held=${HAND_HELD:-docs/figures/weave-held-survival.csv}
cycles=${held%.csv}-cycles.csv
out=${HAND_OUT:-docs/figures/weave-hand-over.csv}
layouts=${HAND_LAYOUTS:-}
run="$build/mcplan-run"
[ -x "$run" ] || { echo "weave-hand-over: no $run (make first)" >&2; exit 2; }
header="layout,terrain_seed,seed,C,offset,hand_cycle,to_planner,success,distance,cause,fell_at,cycles,match"
[ -s "$out" ] || echo "$header" > "$out"
[ "$(head -1 "$out")" = "$header" ] || { echo "weave-hand-over: $out: another header" >&2; exit 2; }

# The runs to make, "layout ts seed C offset to ref_success ref_distance",
# the rerun ("-" offset and planner) before a layout's first hand-over.
todo=$(python3 - "$held" "$cycles" "$out" "$offsets" "$tos" "$layouts" <<'EOF'
import csv, sys
held, cycles, out, offsets, tos, layouts = sys.argv[1:7]
want = set(layouts.split())
done = {(r["layout"], r["offset"], r["to_planner"]) for r in csv.DictReader(open(out))}
fails = [r for r in csv.DictReader(open(held))
         if r["planner"] == "uct" and float(r["horizon"]) == 4.5 and r["success"] == "0"
         and (not want or r["trial"] in want)]
masks = {}
for r in csv.DictReader(open(cycles)):
    if r["planner"] == "uct" and float(r["horizon"]) == 4.5:
        masks.setdefault(r["trial"], []).append((int(r["cycle"]), int(r["mask"])))
runs = []
for r in fails:
    m = [k for _, k in sorted(masks[r["trial"]])]
    assert m and m[-1] == 0, r["trial"]
    c = len(m) - 1
    while c > 0 and m[c - 1] == 0:
        c -= 1
    r["C"] = c
for off in offsets.split():
    for r in fails:
        base = [r["trial"], r["terrain_seed"], r["seed"], str(r["C"])]
        ref = [r["success"], r["distance"]]
        if (r["trial"], "-", "-") not in done:
            runs.append(base + ["-", "-"] + ref)
            done.add((r["trial"], "-", "-"))
        for to in tos.split():
            if (r["trial"], off, to) not in done and r["C"] - int(off) >= 0:
                runs.append(base + [off, to] + ref)
for x in runs:
    print(" ".join(x))
EOF
)
[ -n "$todo" ] || { echo "weave-hand-over: nothing to run"; exit 0; }
echo "weave-hand-over: $(echo "$todo" | wc -l) runs to make" >&2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
while read -r layout ts seed C off to ref_ok ref_dist; do
  t0=$(date +%s)
  hand=()
  hc=-
  if [ "$off" != "-" ]; then
    hc=$((C - off))
    hand=(--hand-over "$hc:$to")
  fi
  nice -n "$nice_level" "$run" --domain cassie --terrain weave --terrain-seed "$ts" --seed "$seed" \
    --planner uct --horizon 4.5 --budget 30 --duration 30 --json "${hand[@]}" \
    > "$tmp/run.json" < /dev/null
  python3 - "$tmp/run.json" "$out" "$layout" "$ts" "$seed" "$C" "$off" "$hc" "$to" \
    "$ref_ok" "$ref_dist" <<'EOF'
import json, sys
js, out, layout, ts, seed, C, off, hc, to, ref_ok, ref_dist = sys.argv[1:12]
d = json.load(open(js))
ok = int(d["success"])
match = ""
if off == "-":
    assert "hand_over" not in d
    match = int(ok == int(ref_ok) and d["distance"] == float(ref_dist))
else:
    h = d["hand_over"]
    assert h["cycle"] == int(hc) and h["from"] == "uct" and h["to"] == to and h["reached"] == 1, h
fell = "" if d["fell_at"] is None else repr(d["fell_at"])  # blank: did not fall
row = [layout, ts, seed, C, off, hc, to, ok, repr(d["distance"]), d["terminal_cause"],
       fell, d["cycles"], match]
with open(out, "a") as f:
    f.write(",".join(str(v) for v in row) + "\n")
print(f"layout {layout} C {C} offset {off} to {to}: success {ok} ({d['terminal_cause']}), "
      f"distance {d['distance']:.3f}, {d['cycles']} cycles" + (f", match {match}" if off == "-" else ""))
sys.exit(3 if match == 0 else 0)
EOF
  echo "  ($(( $(date +%s) - t0 )) s)" >&2
done <<< "$todo"
