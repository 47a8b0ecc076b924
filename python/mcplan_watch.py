#!/usr/bin/env python3
"""Watch an mcplan run over LCM from Python: one line per decision cycle
(cycle, x, speed, the action chosen, the planner's rollouts) and a summary.

An example of a client in another language: it uses only PyPI's `lcm`
package and the types lcm-gen makes from lcm_types/*.lcm during the build
(build/gen/python). Run it beside a world and a planner, e.g.

    make python-venv
    build/pyenv/bin/python python/mcplan_watch.py --types build/gen/python

It ends after --cycles cycles, or when nothing has arrived for --idle
seconds once the run has started, and exits 0 when every cycle from the
first it saw to the last was decoded (state and planner status both).
"""
import argparse
import sys
import time

ACTIONS = {
    "biped2d": ["walk", "short", "long", "jump", "high", "slow"],
    "cassie": ["walk", "faster", "slower", "side-left", "side-right",
               "turn-left", "turn-right"],
}


def name(raw):
    """A fixed 16-byte name field as text (zeros dropped)."""
    if isinstance(raw, str):
        raw = raw.encode("latin-1")
    return bytes(raw).split(b"\0", 1)[0].decode("ascii", "replace")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--types", default="build/gen/python",
                    help="folder holding lcm-gen's Python package mcplan")
    ap.add_argument("--lcm-url", default=None, help="LCM URL (default: LCM's)")
    ap.add_argument("--ch-state", default="MCPLAN_STATE")
    ap.add_argument("--ch-status", default="MCPLAN_STATUS")
    ap.add_argument("--ch-terrain", default="MCPLAN_TERRAIN")
    ap.add_argument("--cycles", type=int, default=0,
                    help="stop after this many cycles (0: until idle)")
    ap.add_argument("--idle", type=float, default=3.0,
                    help="s without messages that end the watch")
    ap.add_argument("--wait", type=float, default=30.0,
                    help="s to wait for the first message")
    args = ap.parse_args()

    sys.path.insert(0, args.types)
    import lcm  # PyPI's lcm
    from mcplan import planner_status_t, robot_state_t, terrain_t

    lc = lcm.LCM(args.lcm_url) if args.lcm_url else lcm.LCM()
    states, statuses = {}, {}
    printed = set()
    seen = {"terrain": None, "bad": 0, "run": None, "last": time.monotonic()}

    def emit(c):
        s, p = states.get(c), statuses.get(c)
        if s is None or p is None or c in printed:
            return
        printed.add(c)
        dom = name(s.domain)
        acts = ACTIONS.get(dom, [])
        a = acts[p.action] if 0 <= p.action < len(acts) else str(p.action)
        print(f"cycle {c:4d}  x {s.x:8.3f} m  speed {s.vx:6.3f} m/s  "
              f"action {a:<10s} rollouts {p.rollouts:6d}", flush=True)

    def decoded(msg_type, data):
        """The message, or None (counted) for another type or a corrupt one."""
        try:
            return msg_type.decode(data)
        except Exception:
            seen["bad"] += 1
            return None

    def keep(table, m):
        seen["last"] = time.monotonic()
        table.setdefault(m.cycle, m)
        emit(m.cycle)

    def on_state(ch, data):
        m = decoded(robot_state_t, data)
        if m is None:
            return
        if seen["run"] is None:
            seen["run"] = m.run_id
        if m.run_id == seen["run"]:
            keep(states, m)

    def on_status(ch, data):
        m = decoded(planner_status_t, data)
        if m is not None and seen["run"] in (None, m.run_id):
            keep(statuses, m)

    def on_terrain(ch, data):
        m = decoded(terrain_t, data)
        if m is not None:
            seen["terrain"] = m

    lc.subscribe(args.ch_state, on_state)
    lc.subscribe(args.ch_status, on_status)
    lc.subscribe(args.ch_terrain, on_terrain)

    start = time.monotonic()
    while True:
        lc.handle_timeout(100)
        now = time.monotonic()
        if args.cycles and len(printed) >= args.cycles:
            break
        if not states and now - start > args.wait:
            break
        if states and now - seen["last"] > args.idle:
            break

    if not states:
        print("summary: no state heard", flush=True)
        return 1
    first, last = min(states), max(states)
    # the last state's status may never come (the run ended): not required
    want = range(first, last + 1)
    missing_state = [c for c in want if c not in states]
    missing_status = [c for c in want if c not in statuses and c != last]
    decoded = sum(1 for c in want if c in printed)
    roll = [statuses[c].rollouts for c in printed]
    s0, s1 = states[first], states[last]
    t = seen["terrain"]
    where = "no terrain message"
    if t is not None:
        where = (f"terrain {name(t.kind) or '?'} ({t.n_platforms} platforms, "
                 f"{t.n_boxes} boxes)")
    print(f"summary: {name(s1.domain)}, {where}; cycles {first}-{last}, "
          f"decoded {decoded} of {len(want)} with status; "
          f"x {s0.x:.3f} -> {s1.x:.3f} m over {s1.t - s0.t:.1f} s; "
          f"rollouts mean {sum(roll) / max(1, len(roll)):.0f}; "
          f"undecodable {seen['bad']}", flush=True)
    if missing_state or missing_status:
        print(f"missing states {missing_state[:10]} statuses {missing_status[:10]}",
              flush=True)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
