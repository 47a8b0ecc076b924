#!/usr/bin/env python3
"""Does held-action survival predict where MCDS beats UCT on weave? (issue 23)

Reads the runs and cycles that tools/weave-held-survival.sh writes and, per
layout (trial) at each horizon where both planners ran, the share of cycles
where no held action survived the horizon: on the MCDS run, on the UCT run,
their mean, and the same over a window of the first W cycles (both runs
alive there on most layouts, so the share measures the layout rather than
how far the run got). Groups: MCDS-only wins, UCT-only wins, both succeed,
both fail. The test: the MCDS-only layouts against the concordant ones, a
two-sided permutation test of the difference in mean (rank-sum statistic,
200,000 relabellings, fixed seed), and the paired comparison of the two
planners' shares in a layout (sign test).

    python3 tools/weave-held-survival.py [RUNS.csv] [--window W]
"""
import argparse
import csv
import math
import random
import sys
from collections import defaultdict


def ranks(xs):
    """Mid-ranks (ties share their mean rank), 1-based."""
    order = sorted(range(len(xs)), key=lambda i: xs[i])
    r = [0.0] * len(xs)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and xs[order[j + 1]] == xs[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0 + 1
        i = j + 1
    return r


def rank_test(a, b, n_perm=200000, seed=23):
    """Two-sided permutation p of the rank sum of group a against b."""
    if not a or not b:
        return float("nan")
    xs = a + b
    r = ranks(xs)
    na = len(a)
    mean = na * (len(xs) + 1) / 2.0
    obs = abs(sum(r[:na]) - mean)
    rng = random.Random(seed)
    hit = 0
    idx = list(range(len(xs)))
    for _ in range(n_perm):
        rng.shuffle(idx)
        if abs(sum(r[i] for i in idx[:na]) - mean) >= obs - 1e-9:
            hit += 1
    return (hit + 1) / (n_perm + 1)


def sign_test(d):
    """Exact two-sided sign test on the nonzero differences."""
    pos = sum(1 for x in d if x > 0)
    neg = sum(1 for x in d if x < 0)
    n = pos + neg
    if n == 0:
        return pos, neg, 1.0
    k = min(pos, neg)
    p = min(1.0, 2.0 * sum(math.comb(n, i) for i in range(k + 1)) / 2.0 ** n)
    return pos, neg, p


def pre(s):
    """The share of no-survivor cycles before the run's final streak of them
    (the cycles that led to a terminal, if it ended in one, left out)."""
    n = len(s)
    while n and s[n - 1] == 0:
        n -= 1
    return sum(1 for v in s[:n] if v == 0) / n if n else float("nan")


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="?", default="docs/figures/weave-held-survival.csv")
    ap.add_argument("--window", type=int, default=30,
                    help="cycles from the start for the windowed share (30 = 9 s)")
    o = ap.parse_args()
    runs = list(csv.DictReader(open(o.runs)))
    bad = [r for r in runs if r["match"] != "1"]
    if bad:
        sys.exit(f"held-survival: {len(bad)} runs do not reproduce their results row")
    cyc_path = o.runs[:-4] + "-cycles.csv"
    window = defaultdict(lambda: [0, 0])  # (trial, planner, horizon) -> [none, cycles]
    streak = {}
    seq = defaultdict(list)
    xcyc = defaultdict(list)  # (trial, planner, horizon) -> [(survivors, x)] by cycle
    # cycles with a survivor, and of them those where the planner chose an
    # action whose hold survives (a plan that need not switch)
    kept = defaultdict(lambda: [0, 0])
    for c in csv.DictReader(open(cyc_path)):
        key = (c["trial"], c["planner"], c["horizon"])
        seq[key].append(int(c["survivors"]))
        xcyc[key].append((int(c["survivors"]), float(c["x"])))
        m, ch = int(c["mask"]), int(c["chosen"])
        if m and ch >= 0:
            kept[key][0] += 1
            kept[key][1] += (m >> ch) & 1
        if int(c["cycle"]) < o.window:
            window[key][0] += c["survivors"] == "0"
            window[key][1] += 1
    for key, s in seq.items():
        n = 0
        for v in reversed(s):
            if v:
                break
            n += 1
        streak[key] = n
    by = defaultdict(dict)
    for r in runs:
        by[(r["horizon"], r["trial"])][r["planner"]] = r
    for h in sorted({r["horizon"] for r in runs}, key=float):
        lay = []
        for (hh, t), d in by.items():
            if hh != h or "mcds" not in d or "uct" not in d:
                continue
            m, u = d["mcds"], d["uct"]
            km, ku = (t, "mcds", h), (t, "uct", h)
            wm = window[km][0] / window[km][1] if window[km][1] else float("nan")
            wu = window[ku][0] / window[ku][1] if window[ku][1] else float("nan")
            group = {("1", "0"): "mcds-only", ("0", "1"): "uct-only",
                     ("1", "1"): "both", ("0", "0"): "neither"}[(m["success"], u["success"])]
            lay.append(dict(trial=int(t), group=group, sm=float(m["share_none"]),
                            su=float(u["share_none"]), wm=wm, wu=wu,
                            cm=int(m["held_cycles"]), cu=int(u["held_cycles"]),
                            om=float(m["share_one"]), ou=float(u["share_one"]),
                            causem=m["cause"], causeu=u["cause"],
                            stm=streak.get(km, 0), stu=streak.get(ku, 0),
                            pm=pre(seq[km]), pu=pre(seq[ku])))
        lay.sort(key=lambda x: x["trial"])
        print(f"## horizon {h} s: {len(lay)} layouts with both planners\n")
        print("| trial | group | MCDS share none (cycles) | UCT share none (cycles) | mean "
              f"| first {o.window} cycles: MCDS / UCT | before the final streak: MCDS / UCT "
              "| final streak, cycles: MCDS / UCT |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for x in lay:
            print(f"| {x['trial']} | {x['group']} | {x['sm']:.3f} ({x['cm']}) | {x['su']:.3f} "
                  f"({x['cu']}) | {(x['sm'] + x['su']) / 2:.3f} | {x['wm']:.3f} / {x['wu']:.3f} "
                  f"| {x['pm']:.3f} / {x['pu']:.3f} | {x['stm']} / {x['stu']} |")
        print()
        groups = ["mcds-only", "uct-only", "both", "neither"]
        print("| group | layouts | MCDS run | UCT run | mean | first-window MCDS | "
              "first-window UCT | first-window mean | share one, MCDS / UCT |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for g in groups:
            xs = [x for x in lay if x["group"] == g]
            print(f"| {g} | {len(xs)} | {mean([x['sm'] for x in xs]):.3f} | "
                  f"{mean([x['su'] for x in xs]):.3f} | "
                  f"{mean([(x['sm'] + x['su']) / 2 for x in xs]):.3f} | "
                  f"{mean([x['wm'] for x in xs]):.3f} | {mean([x['wu'] for x in xs]):.3f} | "
                  f"{mean([(x['wm'] + x['wu']) / 2 for x in xs]):.3f} | "
                  f"{mean([x['om'] for x in xs]):.3f} / {mean([x['ou'] for x in xs]):.3f} |")
        print()
        disc = [x for x in lay if x["group"] == "mcds-only"]
        conc = [x for x in lay if x["group"] in ("both", "neither")]
        print(f"MCDS-only ({len(disc)}) against concordant ({len(conc)}) layouts, "
              "two-sided permutation rank test:")
        for name, f in (("MCDS run", lambda x: x["sm"]), ("UCT run", lambda x: x["su"]),
                        ("mean", lambda x: (x["sm"] + x["su"]) / 2),
                        (f"first {o.window}, MCDS", lambda x: x["wm"]),
                        (f"first {o.window}, UCT", lambda x: x["wu"]),
                        (f"first {o.window}, mean", lambda x: (x["wm"] + x["wu"]) / 2),
                        ("before final streak, MCDS", lambda x: x["pm"]),
                        ("before final streak, UCT", lambda x: x["pu"]),
                        ("before final streak, mean", lambda x: (x["pm"] + x["pu"]) / 2)):
            a, b = [f(x) for x in disc], [f(x) for x in conc]
            print(f"  {name:26s} {mean(a):.3f} vs {mean(b):.3f}  p = {rank_test(a, b):.3f}")
        # The other pairing: the layouts both solve against those only MCDS does.
        both = [x for x in lay if x["group"] == "both"]
        a, b = [(x["sm"] + x["su"]) / 2 for x in disc], [(x["sm"] + x["su"]) / 2 for x in both]
        print(f"  mean, MCDS-only vs both-succeed only: {mean(a):.3f} vs {mean(b):.3f}  "
              f"p = {rank_test(a, b):.3f}")
        pos, neg, p = sign_test([x["su"] - x["sm"] for x in lay])
        print(f"paired, UCT's share above MCDS's in {pos} layouts, below in {neg}: "
              f"sign test p = {p:.3f}")
        pos, neg, p = sign_test([x["wu"] - x["wm"] for x in lay])
        print(f"paired, first {o.window} cycles: UCT above in {pos}, below in {neg}: p = {p:.3f}")
        print()
        # The planner in a state where no hold survives: does it get out?
        # A streak is a maximal run of such cycles; it is escaped when a
        # cycle with a survivor follows, fatal when the run ends in it.
        print("| planner | runs | streaks of no-survivor cycles | escaped | fatal | cycles in "
              "escaped streaks, mean | in fatal ones, mean | fatal streak's start: x, m, mean |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- |")
        trials = {str(x["trial"]) for x in lay}
        for pl in ("mcds", "uct"):
            esc, fat, xs, nr = [], [], [], 0
            for t in sorted(trials, key=int):
                rows = xcyc.get((t, pl, h), [])
                nr += 1
                k = 0
                while k < len(rows):
                    if rows[k][0]:
                        k += 1
                        continue
                    j = k
                    while j < len(rows) and not rows[j][0]:
                        j += 1
                    if j < len(rows):
                        esc.append(j - k)
                    else:
                        fat.append(j - k)
                        xs.append(rows[k][1])
                    k = j
            print(f"| {pl} | {nr} | {len(esc) + len(fat)} | {len(esc)} | {len(fat)} | "
                  f"{mean(esc):.1f} | {mean(fat):.1f} | {mean(xs):.2f} |")
        print()
        print("The planner's choice in cycles with a surviving hold: the chosen action's "
              "hold survives (cycles, by the layout's group):")
        print()
        print("| planner | " + " | ".join(groups) + " | all |")
        print("| --- |" + " --- |" * (len(groups) + 1))
        for pl in ("mcds", "uct"):
            cells, tn, tk = [], 0, 0
            for g in groups:
                n = k = 0
                for x in lay:
                    if x["group"] == g:
                        n += kept[(str(x["trial"]), pl, h)][0]
                        k += kept[(str(x["trial"]), pl, h)][1]
                tn, tk = tn + n, tk + k
                cells.append(f"{k}/{n} ({k / n:.3f})" if n else "-")
            print(f"| {pl} | " + " | ".join(cells) + f" | {tk}/{tn} ({tk / tn:.3f}) |")
        print()


if __name__ == "__main__":
    main()
