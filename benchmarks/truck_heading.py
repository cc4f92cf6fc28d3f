"""The linear track's heading on any device: body yaw (from the frame rails), each front wheel's
steering angle relative to the body (from its knuckle), and the lateral drift of the axles, every
10 ms, to find what turns the truck (docs/TRUCK.md). A diagnostic, not a timing.

    python benchmarks/truck_heading.py [--device cuda] [--h 18] [--end 700] [--no-self-contact] [--param FTSPRING=1e5]
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "scenarios"))


def nearest(ids, xyz, sel, p):
    k = np.nonzero(sel)[0]
    return int(ids[k[np.argmin(np.linalg.norm(xyz[k] - p, axis=1))]])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cuda")
    ap.add_argument("--h", type=float, default=18.0)
    ap.add_argument("--end", type=float, default=700.0)
    ap.add_argument("--no-self-contact", action="store_true")
    ap.add_argument("--param", action="append", default=[], help="KEY=VALUE truck parameter")
    a = ap.parse_args()
    import warp as wp

    wp.config.quiet = True
    import idle

    import warpcrash as wc
    from warpcrash.io.results import read_csv
    from warpcrash.vehicles.truck import set_travel

    params = {k: float(v) for k, v in (s.split("=") for s in a.param)}
    T = idle.truck(dict(params, VELKMH=100.0), a.h, not a.no_self_contact)
    set_travel(T)
    b = T.builder
    b.controls.end_time = a.end
    b.controls.glstat_dt = 10.0
    ids = np.concatenate([np.asarray(i, np.int64).reshape(-1) for i in b._node_ids])
    xyz = np.concatenate([np.asarray(x, np.float64).reshape(-1, 3) for x in b._node_xyz])
    # knuckle: two nodes of its box's top edge, 160 mm apart in x; body: two frame points
    pick = {}
    for w in T.wheels:
        if w.get("front"):
            kp = np.asarray(w["kp"])
            box = np.isin(ids, np.unique(np.concatenate([c.reshape(-1) for c, p in zip(b._sh_conn, b._sh_part)
                                                        if np.any(np.asarray(p) == w["knuckle"])])))
            pick[w["name"]] = (nearest(ids, xyz, box, kp + (-80.0, 0.0, 80.0)), nearest(ids, xyz, box, kp + (80.0, 0.0, 80.0)))
    body = (T.points["frame front left"], T.points["flatbed rear end"])
    hist = [n for pair in pick.values() for n in pair] + list(body) + [T.points["front axle"], T.points["rear axle"]]
    b.add_history_nodes([i for i in dict.fromkeys(hist) if i not in b.history_nodes])
    m = b.finalize(a.device)
    out = tempfile.mkdtemp()
    r = wc.simulate(m, out)
    print(f"device {a.device}, h {a.h}, self contact {not a.no_self_contact}, params {params}: {r.summary['termination']}")
    _, n = read_csv(os.path.join(out, "nodout.csv"))

    def rows(i):
        r = n[n[:, 1] == i]
        return r[np.unique(r[:, 0], return_index=True)[1]]

    def yaw(i, j):  # heading angle of the line j -> i (the vehicle travels along -x) [mrad]
        p, q = rows(i), rows(j)
        d = p[:, 2:4] - q[:, 2:4]
        return 1000.0 * np.arctan2(d[:, 1], d[:, 0]), p[:, 0]

    by, t = yaw(*body)
    print(f"{'t ms':>6} {'body yaw':>9} " + " ".join(f"{'steer ' + k:>18}" for k in pick) + f" {'front y':>8} {'rear y':>8}")
    st = {k: yaw(i1, i0)[0] - by for k, (i0, i1) in pick.items()}
    fy, ry = rows(T.points["front axle"])[:, 3], rows(T.points["rear axle"])[:, 3]
    for k in range(0, len(t), 5):
        print(f"{t[k]:6.0f} {by[k] - by[0]:9.3f} " + " ".join(f"{st[s][k] - st[s][0]:18.3f}" for s in pick)
              + f" {fy[k] - fy[0]:8.1f} {ry[k] - ry[0]:8.1f}")


if __name__ == "__main__":
    main()
