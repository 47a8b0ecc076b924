#!/usr/bin/env python3
"""Fit the weave model's velocity lags (src/cassie/weave.c: X_TAU,
X_STAGES forward; Y_TAU, Y_STAGES, Y_GAIN sideways) to MuJoCo replays of
routes: the pelvis position after every cycle, against the model's
prediction from the same actions, least squares on a grid; the first half
of the routes fits, the second half is held out.
  CAS_EVERY=1 CAS_SEEDS=30 build/mcplan-cassie-walk weave > trace.txt
  tools/weave-fit.py trace.txt [docs/figures/cassie-primitives.csv]
(The routes come from the model being fitted, so refit after a change of
the model and check again: make weave-held replays 100 routes.)"""
import csv, math, re, sys

ACT = [(0.6, 0, 0), (0.9, 0, 0), (0.3, 0, 0), (0.4, 0.3, 0), (0.4, -0.3, 0),
       (0.5, 0, 0.4), (0.5, 0, -0.4)]
DT, CMD_TAU, SUB = 0.004, 0.25, 15


def load(trace, prims):
    start = [None] * 40
    for r in csv.DictReader(open(prims)):
        if r["from"] == "start":
            start[int(r["segment"])] = (float(r["dx"]), float(r["dy"]))
    seqs, cur = [], None
    for line in open(trace):
        m = re.match(r"c (\d+) a (\d+) model \S+ \S+ \S+ real (\S+) (\S+) (\S+)", line)
        if m:
            if int(m.group(1)) == 0:
                cur = []
                seqs.append(cur)
            cur.append((int(m.group(2)), float(m.group(3)), float(m.group(4))))
    return start, seqs


def predict(acts, start, tx, nx, ty, ny, gy):
    """The model of src/cassie/weave.c for routes that keep their heading."""
    al = DT / (CMD_TAU + DT)
    per = 75 // SUB
    h, rn = per * DT, (1 - al) ** per
    bx, by = 1 - math.exp(-h / tx), 1 - math.exp(-h / ty)

    def step(st, a):
        cmd, vx, vy, px, py = st
        for _ in range(SUB):
            cmd = [ACT[a][i] + (cmd[i] - ACT[a][i]) * rn for i in range(3)]
            u = cmd[0]
            for s in range(nx):
                vx[s] += bx * (u - vx[s])
                u = vx[s]
            px += h * u
            u = gy * cmd[1]
            for s in range(ny):
                vy[s] += by * (u - vy[s])
                u = vy[s]
            py += h * u
        return (cmd, vx, vy, px, py)

    fresh = lambda: ([0.0] * 3, [0.0] * nx, [0.0] * ny, 0.0, 0.0)
    st, rest = fresh(), []
    for _ in range(40):
        st = step(st, 0)
        rest.append((st[3], st[4]))
    st, out = fresh(), []
    for c, a in enumerate(acts):
        st = step(st, a)
        i = min(c, 39)
        out.append((st[3] + start[i][0] - rest[i][0], st[4] + start[i][1] - rest[i][1]))
    return out


def errors(seqs, start, p):
    ex = ey = mx = my = 0.0
    n = 0
    for sq in seqs:
        for (a, x, y), (px, py) in zip(sq, predict([a for a, _, _ in sq], start, *p)):
            ex += (x - px) ** 2
            ey += (y - py) ** 2
            mx, my, n = max(mx, abs(x - px)), max(my, abs(y - py)), n + 1
    return math.sqrt(ex / n), mx, math.sqrt(ey / n), my


def main():
    start, seqs = load(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else
                       "docs/figures/cassie-primitives.csv")
    fit, held = seqs[: len(seqs) // 2], seqs[len(seqs) // 2:]
    # the axes are independent for routes that keep their heading
    bx = min(((errors(fit, start, (tx, nx, 0.6, 2, 1.2))[0], tx, nx)
              for tx in (0.5, 0.7, 0.9, 1.1) for nx in (2, 3, 4)))
    by = min(((errors(fit, start, (bx[1], bx[2], ty, ny, g))[2], ty, ny, g)
              for ty in (0.4, 0.6, 0.8, 1.0) for ny in (1, 2, 3) for g in (1.0, 1.1, 1.2, 1.3)))
    p = (bx[1], bx[2], by[1], by[2], by[3])
    print(f"{len(seqs)} routes: X_TAU {p[0]} X_STAGES {p[1]} Y_TAU {p[2]} Y_STAGES {p[3]} Y_GAIN {p[4]}")
    for name, s in (("fitted", fit), ("held out", held)):
        e = errors(s, start, p)
        print(f"  {name}: forward rms {e[0]:.3f} max {e[1]:.3f} m, sideways rms {e[2]:.3f} max {e[3]:.3f} m")


main()
