#!/usr/bin/env python3
"""mcplan-run over an experiment's trials: flags mcplan-experiment has not.

Each row of an mcplan-experiment results file names its trial's
terrain_seed and seed; `mcplan-run --terrain-seed T --seed S` with the same
flags reproduces that trial exactly. This runs one variant (a label and
extra mcplan-run flags) over the trials of one configuration of such a
file and appends a row per trial to OUT (resumable: trials of that label
already in OUT are skipped), with the re-check counters of --json.

    python3 tools/noise-tuning-run.py --trials-from RESULTS.csv \\
        --where noise_samples=2 --where fall_tau=0.25 --out OUT.csv \\
        --label w0 -- --preset robot --noise 0.015 --noise-samples 2 \\
        --fall-tau 0.25 --noise-window 0

--run BIN is the mcplan-run binary (build/mcplan-run); --first N keeps the
first N trials.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

COLS = ["label", "flags", "trial", "terrain_seed", "seed", "success", "fell_at",
        "rms_velocity_error", "distance", "cycles", "sim_s_mean", "check_cycles",
        "candidates", "candidates_fell", "switched", "switched_first"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials-from", required=True)
    ap.add_argument("--where", action="append", default=[])
    ap.add_argument("--out", required=True)
    ap.add_argument("--label", required=True)
    ap.add_argument("--run", default="build/mcplan-run")
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("flags", nargs=argparse.REMAINDER)
    o = ap.parse_args()
    flags = [f for f in o.flags if f != "--"]
    want = dict(w.split("=", 1) for w in o.where)
    trials = {}
    with open(o.trials_from) as f:
        for r in csv.DictReader(f):
            if all(r.get(k) == v for k, v in want.items()):
                trials.setdefault(int(r["trial"]), (r["terrain_seed"], r["seed"]))
    order = sorted(trials)
    if o.first:
        order = order[:o.first]
    done = set()
    if os.path.exists(o.out):
        with open(o.out) as f:
            for r in csv.DictReader(f):
                if r["label"] == o.label:
                    done.add(int(r["trial"]))
    new = not os.path.exists(o.out) or os.path.getsize(o.out) == 0
    with open(o.out, "a", newline="") as f:
        w = csv.writer(f)
        if new:
            w.writerow(COLS)
        for t in order:
            if t in done:
                continue
            ts, s = trials[t]
            cmd = [o.run, "--domain", "biped2d", "--terrain", "gaps", "--planner", "mcds",
                   *flags, "--terrain-seed", ts, "--seed", s, "--json"]
            p = subprocess.run(cmd, capture_output=True, text=True)
            if p.returncode not in (0, 1):
                sys.exit(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
            d = json.loads(p.stdout)
            c = d.get("checks", {})
            w.writerow([o.label, " ".join(flags), t, ts, s, int(d["success"]),
                        "" if d["fell_at"] is None else d["fell_at"],
                        d["rms_velocity_error"], d["distance"], d["cycles"],
                        d["sim_seconds_per_cycle_mean"], c.get("cycles", 0),
                        c.get("candidates", 0), c.get("candidates_fell", 0),
                        c.get("switched", 0), c.get("switched_first", 0)])
            f.flush()


if __name__ == "__main__":
    main()
