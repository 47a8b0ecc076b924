#!/usr/bin/env python3
"""Paired comparison of two planners in an mcplan-experiment results file.

Trials of the same index share their seeds (the same layout and world), so
two configurations that differ only in the planner can be compared trial by
trial: the discordant pairs (A walked and B did not, and the reverse) and
the exact two-sided McNemar p (a binomial test on the discordant pairs), at
each value of the horizon and budget both have.

    python3 tools/paired.py RESULTS.csv A B [--preset-a P] [--preset-b P]

A and B are planner names as the file has them (blind, uct, mcds,
sampling); --preset-a/--preset-b pick the preset of each (paper, the
default, or robot). Prints one line per horizon and budget.
"""
import argparse
import csv
import math
import sys


def mcnemar(b, c):
    """Exact two-sided McNemar p for b and c discordant pairs."""
    n = b + c
    if n == 0:
        return 1.0
    k = min(b, c)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2.0 ** n
    return min(1.0, 2.0 * tail)


def wilson(k, n, z=1.959963984540054):
    """Wilson 95 % interval of k successes in n, as fractions in [0, 1]."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--preset-a", default="paper")
    ap.add_argument("--preset-b", default="paper")
    o = ap.parse_args()
    try:
        rows = list(csv.DictReader(open(o.results, newline="")))
    except OSError as e:
        sys.exit(f"paired: {o.results}: {e.strerror}")
    need = {"planner", "horizon", "budget", "trial", "success", "preset"}
    if not rows or not need <= set(rows[0]):
        sys.exit(f"paired: {o.results}: not a results file (needs the columns {sorted(need)})")
    # What the configurations share besides planner, horizon, budget and
    # preset must match for a pair: the terrain, noise and duration.
    same = ["domain", "terrain", "noise", "duration"]
    won = {}
    for r in rows:
        key = tuple(r[c] for c in same) + (r["horizon"], r["budget"])
        for side, name, preset in (("a", o.a, o.preset_a), ("b", o.b, o.preset_b)):
            if r["planner"] == name and r["preset"] == preset:
                won.setdefault(key, {}).setdefault(side, {})[int(r["trial"])] = r["success"] == "1"
    print(f"{'horizon':>8} {'budget':>7} {'pairs':>6} {o.a:>10} {o.b:>10} {'A only':>7} {'B only':>7} {'p':>7}")
    for key in sorted(won, key=lambda k: (float(k[-2]), float(k[-1]))):
        sides = won[key]
        if "a" not in sides or "b" not in sides:
            continue
        both = sorted(set(sides["a"]) & set(sides["b"]))
        if not both:
            continue
        wa = sum(sides["a"][t] for t in both)
        wb = sum(sides["b"][t] for t in both)
        only_a = sum(sides["a"][t] and not sides["b"][t] for t in both)
        only_b = sum(sides["b"][t] and not sides["a"][t] for t in both)
        print(f"{key[-2]:>8} {key[-1]:>7} {len(both):>6} {wa:>10} {wb:>10} {only_a:>7} {only_b:>7} "
              f"{mcnemar(only_a, only_b):>7.3f}")


if __name__ == "__main__":
    main()
