#!/usr/bin/env python3
"""The noise-tuning table (docs/results/noise-tuning.md): every setting's
success under --noise 0.015 on the tuning trials (base seed 4242) with its
Wilson 95 % interval, and a paired exact McNemar test against a reference
setting (the same trials: trial i has the same seeds everywhere).

    python3 tools/noise-tuning.py [--ref LABEL] EXPERIMENT.csv ... RUN.csv ...

Experiment files (mcplan-experiment results) are labelled
planner/K=noise_samples/tau=fall_tau/budget (and share= when not 0.1);
mcplan-run files (tools/noise-tuning-run.py) by their label column.
"""
import argparse
import csv
import math
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paired import mcnemar  # noqa: E402


def wilson(k, n, z=1.959963984540054):
    if n == 0:
        return (0.0, 0.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (c - h, c + h)


def load(paths):
    runs = {}  # label -> {trial: (success, rms, (terrain_seed, seed))}
    for path in paths:
        with open(path) as f:
            for r in csv.DictReader(f):
                if "label" in r:
                    lab = "run:" + r["label"]
                else:
                    lab = "%s/K=%s/tau=%s/budget=%s" % (r["planner"], r["noise_samples"],
                                                       r["fall_tau"], r["budget"])
                    if r.get("edge_margin") not in (None, "", "0"):
                        lab += "/margin=" + r["edge_margin"]
                    if r.get("noise_share") not in (None, "", "0.1"):
                        lab += "/share=" + r["noise_share"]
                runs.setdefault(lab, {})[int(r["trial"])] = (
                    int(r["success"]), float(r["rms_velocity_error"]),
                    (r["terrain_seed"], r["seed"]))
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ref", default="mcds/K=2/tau=0.25/budget=30")
    ap.add_argument("--per-trial", nargs="*", metavar="LABEL",
                    help="also: each trial's falls over these settings")
    ap.add_argument("--pool", action="append", default=[], metavar="NAME=L1,L2,..",
                    help="settings read as replicates of one (the planner's luck): "
                         "their pooled rate, and each trial's mean against the first pool's "
                         "(sign test on the trials where they differ)")
    ap.add_argument("files", nargs="+")
    o = ap.parse_args()
    runs = load(o.files)
    ref = runs.get(o.ref)
    print("| setting | walks | Wilson 95 %% | vs %s: b / c, McNemar p | vel. error (walked) |"
          % o.ref)
    print("|---|---|---|---|---|")
    for lab, t in runs.items():
        n = len(t)
        k = sum(v[0] for v in t.values())
        lo, hi = wilson(k, n)
        vel = [v[1] for v in t.values() if v[0]]
        pair = ""
        if ref is not None and lab != o.ref:
            common = [i for i in t if i in ref]
            if any(t[i][2] != ref[i][2] for i in common):
                sys.exit("%s: trial seeds differ from the reference's" % lab)
            b = sum(1 for i in common if t[i][0] and not ref[i][0])
            c = sum(1 for i in common if ref[i][0] and not t[i][0])
            pair = "%d / %d, p = %.3g (%d paired)" % (b, c, mcnemar(b, c), len(common))
        print("| %s | %d/%d = %.1f %% | %.1f-%.1f | %s | %s |" %
              (lab, k, n, 100.0 * k / n, 100 * lo, 100 * hi, pair,
               "%.3f" % (sum(vel) / len(vel)) if vel else "-"))
    pools = []
    for spec in o.pool:
        name, labs = spec.split("=", 1)
        labs = labs.split(",")
        trials = sorted(set.intersection(*(set(runs[lab]) for lab in labs)))
        mean = {i: sum(runs[lab][i][0] for lab in labs) / len(labs) for i in trials}
        pools.append((name, labs, mean))
    if pools:
        print("\n| pool (replicates) | walks, pooled | 95 %% over trials (bootstrap) "
              "| trial means: better / worse than %s, sign p |" % pools[0][0])
        print("|---|---|---|---|")
    for name, labs, mean in pools:
        k = sum(runs[lab][i][0] for lab in labs for i in mean)
        n = len(labs) * len(mean)
        cmp = ""
        if name != pools[0][0]:
            ref_mean = pools[0][2]
            common = [i for i in mean if i in ref_mean]
            b = sum(1 for i in common if mean[i] > ref_mean[i] + 1e-9)
            c = sum(1 for i in common if mean[i] < ref_mean[i] - 1e-9)
            cmp = "%d / %d, p = %.3g" % (b, c, mcnemar(b, c))
        # The trials, not the runs, are the sample: resample them (seeded).
        rng, ids, bs = random.Random(1), sorted(mean), []
        for _ in range(4000):
            pick = [rng.choice(ids) for _ in ids]
            bs.append(sum(mean[i] for i in pick) / len(pick))
        bs.sort()
        print("| %s (%d x %d trials) | %d/%d = %.1f %% | %.1f-%.1f | %s |" %
              (name, len(labs), len(mean), k, n, 100.0 * k / n, 100 * bs[99],
               100 * bs[3899], cmp))
    if o.per_trial:
        falls = {}
        for lab in o.per_trial:
            for i, v in runs[lab].items():
                falls[i] = falls.get(i, 0) + (not v[0])
        hit = sorted((i for i in falls if falls[i]), key=lambda i: (-falls[i], i))
        print("\nfalls of each trial over %d settings (%d trials fell at least once):"
              % (len(o.per_trial), len(hit)))
        print(", ".join("%d: %d" % (i, falls[i]) for i in hit))


if __name__ == "__main__":
    main()
