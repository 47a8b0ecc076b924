#!/usr/bin/env python3
"""The hand-over test's tables (docs/cassie-weave.md section 9) from
docs/figures/weave-hand-over.csv (tools/weave-hand-over.sh): per offset
(hand-over at C - offset, C the first cycle of UCT's final no-survivor
streak), how many of the failed UCT runs MCDS rescues and how many a fresh
UCT does (Wilson 95 % intervals), paired by layout (exact two-sided
McNemar test on the discordant layouts), and every run.

    python3 tools/weave-hand-over.py [CSV]
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paired import mcnemar, wilson  # noqa: E402


def pct(k, n):
    lo, hi = wilson(k, n)
    return f"{k}/{n} ({100 * lo:.0f}-{100 * hi:.0f} %)"


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "docs/figures/weave-hand-over.csv"
    rows = list(csv.DictReader(open(path)))
    reruns = [r for r in rows if r["offset"] == "-"]
    hand = [r for r in rows if r["offset"] != "-"]
    # The offsets pooled below (HAND_POOL="0 3 6 10": the planned four;
    # default every offset in the file); the per-offset table has all.
    pool = os.environ.get("HAND_POOL")
    if pool:
        keep = set(pool.split())
    else:
        keep = {r["offset"] for r in hand}
    print(f"UCT reruns: {len(reruns)}, matching their row: "
          f"{sum(r['match'] == '1' for r in reruns)}")
    print()
    by = {}
    for r in hand:
        by.setdefault(int(r["offset"]), {}).setdefault(r["layout"], {})[r["to_planner"]] = r
    print("| hand-over at | layouts | MCDS rescues | fresh UCT rescues | MCDS only / UCT only | exact McNemar p |")
    print("| --- | --- | --- | --- | --- | --- |")
    for off in sorted(by, reverse=True):
        if not by[off]:
            continue
        pairs = [v for v in by[off].values() if "mcds" in v and "uct" in v]
        n = len(pairs)
        m = sum(v["mcds"]["success"] == "1" for v in pairs)
        u = sum(v["uct"]["success"] == "1" for v in pairs)
        b = sum(v["mcds"]["success"] == "1" and v["uct"]["success"] == "0" for v in pairs)
        c = sum(v["mcds"]["success"] == "0" and v["uct"]["success"] == "1" for v in pairs)
        name = "C" if off == 0 else f"C-{off}"
        print(f"| {name} | {n} | {pct(m, n)} | {pct(u, n)} | {b} / {c} | {mcnemar(b, c):.3g} |")
    print()
    # Pooled over the offsets: a layout rescued at some offset.
    print(f"Pooled over offsets {' '.join(sorted(keep, key=int))}:")
    lay = {}
    for r in hand:
        if r["offset"] not in keep:
            continue
        lay.setdefault(r["layout"], {}).setdefault(r["to_planner"], []).append(
            (int(r["offset"]), r["success"] == "1"))
    offs = sorted(by, reverse=True)
    names = " / ".join("C" if o == 0 else f"C-{o}" for o in offs)
    print(f"| layout | C | MCDS at {names} | fresh UCT at {names} |")
    print("| --- | --- | --- | --- |")
    cs = {r["layout"]: r["C"] for r in rows}
    for L in sorted(lay, key=int):
        def cells(to):
            d = dict(lay[L].get(to, []))
            return " / ".join("-" if o not in d else ("walks" if d[o] else "fails")
                              for o in offs)
        print(f"| {L} | {cs[L]} | {cells('mcds')} | {cells('uct')} |")
    print()
    # By layout: rescued at some offset, MCDS against the fresh UCT (the
    # offsets of a layout are not independent draws, so one pair a layout).
    b = sum(any(ok for _, ok in v.get("mcds", [])) and not any(ok for _, ok in v.get("uct", []))
            for v in lay.values())
    c = sum(not any(ok for _, ok in v.get("mcds", [])) and any(ok for _, ok in v.get("uct", []))
            for v in lay.values())
    print(f"Layouts rescued at some offset: by MCDS only {b}, by the fresh UCT only {c} "
          f"(exact McNemar p = {mcnemar(b, c):.3g}); of {len(lay)} layouts.")
    # Every (layout, offset) as a pair: MCDS and the fresh UCT from the same
    # state (states of one layout are not independent draws: a rough pool).
    pairs = [v for o in by if str(o) in keep for v in by[o].values() if "mcds" in v and "uct" in v]
    b = sum(v["mcds"]["success"] == "1" and v["uct"]["success"] == "0" for v in pairs)
    c = sum(v["mcds"]["success"] == "0" and v["uct"]["success"] == "1" for v in pairs)
    print(f"Every state a pair ({len(pairs)}): MCDS only {b}, fresh UCT only {c} "
          f"(exact McNemar p = {mcnemar(b, c):.3g}).")
    # Pooled over offsets, runs as units (not independent: the same layouts).
    ph = [r for r in hand if r["offset"] in keep]
    pm = sum(r["success"] == "1" for r in ph if r["to_planner"] == "mcds")
    nm = sum(r["to_planner"] == "mcds" for r in ph)
    pu = sum(r["success"] == "1" for r in ph if r["to_planner"] == "uct")
    nu = sum(r["to_planner"] == "uct" for r in ph)
    print(f"All hand-overs: MCDS {pct(pm, nm)}, fresh UCT {pct(pu, nu)}.")
    # The failures after a hand-over: where they end against UCT's own run.
    ref = {r["layout"]: int(r["cycles"]) for r in reruns}
    for to in ("mcds", "uct"):
        d = [int(r["cycles"]) - ref[r["layout"]] for r in hand
             if r["to_planner"] == to and r["success"] == "0" and r["layout"] in ref]
        if d:
            print(f"Failed hand-overs to {to}: {len(d)}, ending {min(d):+d} to {max(d):+d} cycles "
                  f"from UCT's own end (mean {sum(d) / len(d):+.1f}); causes: "
                  + ", ".join(sorted({r['cause'] for r in hand if r['to_planner'] == to and r['success'] == '0'})))
    print()
    print("Every run (distance m, cause, cycles):")
    for r in rows:
        print(f"  layout {r['layout']:>2} C {r['C']:>2} offset {r['offset']:>2} to {r['to_planner']:>4}: "
              f"success {r['success']} {float(r['distance']):6.2f} m {r['cause']:8} {r['cycles']}"
              + (f" match {r['match']}" if r["offset"] == "-" else ""))


if __name__ == "__main__":
    main()
