#!/usr/bin/env bash
# Held-action survival on the weave Figure 5 trials (issue 23; docs/cassie-weave.md
# section 8): each trial of the results file rerun with mcplan-run
# --held-survival, the same settings and seeds (a row's terrain_seed and seed
# are what mcplan-experiment derived from base seed 1001), and checked
# against the row (success and distance must match to the last digit, else
# the row says match 0 and the script stops).
#   docs/figures/weave-held-survival.csv         one row a run: the trial's
#       seeds, planner, horizon, success, terminal cause, the cycles measured,
#       those where no held action survived the horizon / exactly one did,
#       the shares, how many held actions survived each cycle (hist: 0..7),
#       each action's count of cycles it survived, and the results file's
#       success and distance (ref_*) with match
#   docs/figures/weave-held-survival-cycles.csv  one row a cycle of every run
#       (mcplan-run --held-trace): the root's time and x, y, the running and
#       chosen actions, the survivors' bitmask (bit a: action a, in
#       mcplan-run --list-actions order) and count
# Resumable: runs already in the output are skipped (a run's cycles are
# appended only after its row). One run at a time, at nice $HELD_NICE.
#   tools/weave-held-survival.sh [BUILD_DIR]
#   HELD_TRIALS=20 HELD_FIRST=0 HELD_HORIZONS="4.5" HELD_PLANNERS="mcds uct"
#   HELD_RESULTS=docs/figures/weave-fig5/cassie-results.csv HELD_NICE=10
set -eu
build=${1:-build}
trials=${HELD_TRIALS:-20}
first=${HELD_FIRST:-0}
horizons=${HELD_HORIZONS:-4.5}
planners=${HELD_PLANNERS:-mcds uct}
results=${HELD_RESULTS:-docs/figures/weave-fig5/cassie-results.csv}
out=${HELD_OUT:-docs/figures/weave-held-survival.csv}
cycles_out=${out%.csv}-cycles.csv
nice_level=${HELD_NICE:-10}
run="$build/mcplan-run"
[ -x "$run" ] || { echo "weave-held-survival: no $run (make first)" >&2; exit 2; }
[ -r "$results" ] || { echo "weave-held-survival: cannot read $results" >&2; exit 2; }

header="trial,terrain_seed,seed,planner,horizon,budget,success,cause,distance,cycles"
header+=",held_cycles,none,one,share_none,share_one,root_terminal,hist"
header+=",s_walk,s_faster,s_slower,s_side_left,s_side_right,s_turn_left,s_turn_right"
header+=",ref_success,ref_distance,match"
[ -s "$out" ] || echo "$header" > "$out"
[ "$(head -1 "$out")" = "$header" ] || { echo "weave-held-survival: $out: another header" >&2; exit 2; }
# The cycles of runs whose row is missing (a run stopped midway) are dropped.
python3 - "$out" "$cycles_out" <<'EOF'
import csv, os, sys
out, cyc = sys.argv[1:3]
done = {(r["trial"], r["planner"], r["horizon"]) for r in csv.DictReader(open(out))}
head = "trial,planner,horizon,cycle,t,x,y,yaw,running,chosen,mask,survivors\n"
if not os.path.exists(cyc) or os.path.getsize(cyc) == 0:
    open(cyc, "w").write(head)
    sys.exit(0)
lines = open(cyc).readlines()
keep = [l for l in lines[1:] if tuple(l.split(",")[:3]) in done]
if len(keep) != len(lines) - 1:
    open(cyc, "w").write(head + "".join(keep))
EOF

# The runs to make: "trial terrain_seed seed planner horizon budget success distance".
todo=$(python3 - "$results" "$out" "$first" "$trials" "$horizons" "$planners" <<'EOF'
import csv, sys
results, out, first, n, horizons, planners = sys.argv[1:7]
first, n = int(first), int(n)
hs = [float(h) for h in horizons.split()]
done = {(r["trial"], r["planner"], float(r["horizon"])) for r in csv.DictReader(open(out))}
rows = {}
for r in csv.DictReader(open(results)):
    if r["terrain"] != "weave" or r["preset"] != "paper" or r["noise"] != "0" or r["budget"] != "30":
        continue
    rows[(int(r["trial"]), r["planner"], float(r["horizon"]))] = r
for h in hs:
    for t in range(first, first + n):
        for p in planners.split():
            r = rows.get((t, p, h))
            if r is None or (str(t), p, h) in done:
                continue
            print(t, r["terrain_seed"], r["seed"], p, r["horizon"], r["budget"], r["success"], r["distance"])
EOF
)
[ -n "$todo" ] || { echo "weave-held-survival: nothing to run"; exit 0; }
echo "weave-held-survival: $(echo "$todo" | wc -l) runs to make" >&2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
while read -r trial ts seed planner horizon budget ref_ok ref_dist; do
  t0=$(date +%s)
  nice -n "$nice_level" "$run" --domain cassie --terrain weave --terrain-seed "$ts" --seed "$seed" \
    --planner "$planner" --horizon "$horizon" --budget "$budget" --duration 30 --json \
    --held-trace "$tmp/trace.csv" > "$tmp/run.json" < /dev/null
  python3 - "$tmp/run.json" "$tmp/trace.csv" "$out" "$cycles_out" "$trial" "$ts" "$seed" \
    "$planner" "$horizon" "$budget" "$ref_ok" "$ref_dist" <<'EOF'
import json, sys
js, trace, out, cyc, trial, ts, seed, planner, horizon, budget, ref_ok, ref_dist = sys.argv[1:13]
d = json.load(open(js))
names = ["walk", "faster", "slower", "side-left", "side-right", "turn-left", "turn-right"]
assert list(d["held_survived"]) == names, d["held_survived"]
ok = int(d["success"])
match = int(ok == int(ref_ok) and d["distance"] == float(ref_dist))
row = [trial, ts, seed, planner, horizon, budget, ok, d["terminal_cause"], repr(d["distance"]),
       d["cycles"], d["held_cycles"], d["held_none"], d["held_one"],
       "%.4f" % d["held_share_none"], "%.4f" % d["held_share_one"], d["held_root_terminal"],
       " ".join(str(k) for k in d["held_hist"])]
row += [d["held_survived"][a] for a in names] + [ref_ok, ref_dist, match]
with open(out, "a") as f:
    f.write(",".join(str(v) for v in row) + "\n")
lines = open(trace).readlines()[1:]
with open(cyc, "a") as f:
    for l in lines:
        c = l.rstrip("\n").split(",")
        # cycle,t,x,y,yaw,running,chosen,mask,survivors (the times alive left out)
        f.write(",".join([trial, planner, horizon] + c[:9]) + "\n")
print(f"trial {trial} {planner} h {horizon}: success {ok} ({d['terminal_cause']}), "
      f"none {d['held_none']}/{d['held_cycles']} one {d['held_one']}, match {match}")
sys.exit(0 if match else 3)
EOF
  echo "  ($(( $(date +%s) - t0 )) s)" >&2
done <<< "$todo"
