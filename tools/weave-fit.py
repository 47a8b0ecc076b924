#!/usr/bin/env python3
"""Fit the weave model's velocity lags (src/cassie/weave.c: VEL_STAGES
first-order lags of VEL_TAU after the controller's command filter) to the
measured switch rows of docs/figures/cassie-primitives.csv: the sum of
squared per-segment errors (dx, dy in the heading frame at the segment's
start) over all 49 switches x 8 segments, on a grid; prints the best."""
import csv, math, sys

ACT = {"walk": (0.6, 0, 0), "faster": (0.9, 0, 0), "slower": (0.3, 0, 0),
       "side-left": (0.4, 0.3, 0), "side-right": (0.4, -0.3, 0),
       "turn-left": (0.5, 0, 0.4), "turn-right": (0.5, 0, -0.4)}
DT, CMD_TAU, VY_TURN = 0.004, 0.25, 0.12


def segments(a, b, stages, tau, k=8):
    c = list(ACT[a])
    v = [[c[0], c[1] + VY_TURN * c[2]] for _ in range(stages)]
    al, bl = DT / (CMD_TAU + DT), 1 - math.exp(-DT / tau)
    out = []
    for _ in range(k):
        x = y = psi = 0.0
        for _ in range(75):
            c = [c[j] + al * (ACT[b][j] - c[j]) for j in range(3)]
            psi += c[2] * DT
            u = [c[0], c[1] + VY_TURN * c[2]]
            for s in range(stages):
                v[s] = [v[s][j] + bl * (u[j] - v[s][j]) for j in range(2)]
                u = v[s]
            x += DT * (math.cos(psi) * u[0] - math.sin(psi) * u[1])
            y += DT * (math.sin(psi) * u[0] + math.cos(psi) * u[1])
        out.append((x, y))
    return out


def main(path):
    meas = {}
    for r in csv.DictReader(open(path)):
        if r["from"] in ACT and int(r["segment"]) >= 0:
            meas[r["from"], r["to"], int(r["segment"])] = (float(r["dx"]), float(r["dy"]))
    best = None
    for stages in (1, 2, 3, 4):
        for tau in (0.3, 0.45, 0.6, 0.7, 0.8):
            e = n = 0
            for a in ACT:
                for b in ACT:
                    for k, (x, y) in enumerate(segments(a, b, stages, tau)):
                        mx, my = meas[a, b, k]
                        e += (x - mx) ** 2 + (y - my) ** 2
                        n += 2
            rms = math.sqrt(e / n)
            print(f"stages {stages} tau {tau:.2f}: rms {rms:.4f} m per segment coordinate")
            if best is None or rms < best[0]:
                best = (rms, stages, tau)
    print(f"best: VEL_STAGES {best[1]} VEL_TAU {best[2]} (rms {best[0]:.4f} m)")


main(sys.argv[1] if len(sys.argv) > 1 else "docs/figures/cassie-primitives.csv")
