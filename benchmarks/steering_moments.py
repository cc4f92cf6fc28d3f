"""What steers the truck's free front wheels? The road's forces on each front wheel's nodes,
averaged over a window, split into their moments about the wheel's kingpin (vertical, 180 mm
inboard of the wheel centre): lateral forces at their longitudinal arm (a trail) and longitudinal
forces (drag) at their lateral arm (the scrub radius). A diagnostic (docs/TRUCK.md, Session 18),
not a timing.

    python benchmarks/steering_moments.py [--device cuda] [--h 18] [--end 300] [--from 100] [--param CRGYPOS=-38]
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "scenarios"))
KINGPIN_INBOARD = 180.0  # [mm] vehicles.truck: the kingpin's offset from the wheel centre


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cuda")
    ap.add_argument("--h", type=float, default=18.0)
    ap.add_argument("--end", type=float, default=300.0, help="simulated time [ms]")
    ap.add_argument("--from", dest="t_from", type=float, default=100.0, help="start of the averaging window [ms]")
    ap.add_argument("--self-contact", action="store_true")
    ap.add_argument("--param", action="append", default=[], help="KEY=VALUE truck parameter")
    a = ap.parse_args()
    import warp as wp

    wp.config.quiet = True
    import idle

    from warpcrash.solver import ExplicitSolver
    from warpcrash.vehicles.truck import set_travel

    params = {k: float(v) for k, v in (s.split("=") for s in a.param)}
    T = idle.truck(dict(params, VELKMH=100.0), a.h, a.self_contact)
    set_travel(T)
    m = T.builder.finalize(a.device)
    idx = {int(n): i for i, n in enumerate(m.node_ids)}
    fronts = [w for w in T.wheels if w.get("front")]
    nodes = [np.array([idx[int(n)] for n in w["nodes"] if int(n) in idx]) for w in fronts]
    solver, s = ExplicitSolver(m), m.state()
    rows, t = [], 0.0
    while t < a.end:
        solver.advance(s, 50)
        t = float(s.time.numpy()[0])
        if t < a.t_from:
            continue
        x, F = s.x.numpy(), s.wall_force.numpy()[0]  # the road is the first wall
        row = []
        for w, ii in zip(fronts, nodes):
            kp = x[ii].mean(axis=0) + np.array([0.0, -w["side"] * KINGPIN_INBOARD, 0.0])
            r, f = x[ii] - kp, F[ii]
            row.append([*f.sum(axis=0), (r[:, 0] * f[:, 1]).sum(), -(r[:, 1] * f[:, 0]).sum()])
        rows.append(row)
    print(f"device {a.device}, h {a.h}, self contact {a.self_contact}, params {params}, mean over {a.t_from:g}-{t:.0f} ms "
          "(wall_force: the road's rows, as rwforc)")
    for w, r in zip(fronts, np.mean(rows, axis=0)):
        print(f"  {w['name']:12s} Fx {r[0]:7.3f} Fy {r[1]:7.3f} Fz {r[2]:8.2f} kN | Mz about the kingpin: "
              f"lateral forces {r[3]:8.2f}, longitudinal (scrub) {r[4]:8.2f} kN mm")


if __name__ == "__main__":
    main()
