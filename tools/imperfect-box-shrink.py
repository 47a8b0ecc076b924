#!/usr/bin/env python3
"""The held-out table of Cassie's boxes re-measured under a shrinking
margin (docs/results/imperfect.md, Cassie): each terrain's trials of
docs/figures/imperfect-s9001-cassie-box-shrink-T.csv paired by trial with
the exact and measured-once rows of docs/figures/imperfect-s9001-cassie-box.csv
(Wilson 95 % intervals, discordant pairs against exact boxes, exact McNemar p).

    python3 tools/imperfect-box-shrink.py
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paired import mcnemar, wilson  # noqa: E402

FIG = "docs/figures"


def load(path, keep=lambda r: True):
    return {int(r["trial"]): int(r["success"]) for r in csv.DictReader(open(path)) if keep(r)}


def fmt(k, n):
    lo, hi = wilson(k, n)
    return "%d/%d, %.1f %% (%.1f-%.1f)" % (k, n, 100 * k / n, 100 * lo, 100 * hi)


def main():
    base = os.path.join(FIG, "imperfect-s9001-cassie-box.csv")
    print("| terrain | trials | exact boxes | measured once, fixed margin | "
          "re-measured, fused, shrinking margin | exact only / shrinking only | points from exact |")
    print("|---|---|---|---|---|---|---|")
    for t in ("course", "field"):
        exact = load(base, lambda r: r["terrain"] == t and float(r["terrain_error"]) == 0)
        once = load(base, lambda r: r["terrain"] == t and float(r["terrain_error"]) == 0.05)
        shrink = load(os.path.join(FIG, "imperfect-s9001-cassie-box-shrink-%s.csv" % t))
        ks = sorted(set(exact) & set(once) & set(shrink))
        n = len(ks)
        if n == 0:
            continue
        a, o, b = (sum(d[k] for k in ks) for d in (exact, once, shrink))
        d1 = sum(exact[k] and not shrink[k] for k in ks)
        d2 = sum(shrink[k] and not exact[k] for k in ks)
        print("| %s | %d | %s | %s | **%s** | %d / %d (p = %.2g) | %+.0f |" % (
            t, n, fmt(a, n), fmt(o, n), fmt(b, n), d1, d2, mcnemar(d1, d2), 100 * (b - a) / n))


if __name__ == "__main__":
    main()
