"""Where does a truck run's contact create or absorb energy? Runs a truck scenario (idle or
linear_track) on a device and, at checkpoints, reads each node's accumulated contact work
(State.contact_work, the sliding energy's nodal terms) and contact force; prints, per part, the
contact work of its nodes and the nodes with the largest |work|, and saves them to an npz.
A diagnostic (docs/TRUCK.md), not a timing.

    python benchmarks/contact_work_map.py [--scenario idle] [--h 18] [--device cuda] [--times 5,10,20,30]
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "scenarios"))


def node_parts(m) -> np.ndarray:
    """The part id of the first element (shell, solid, beam) using each node, or 0."""
    part = np.zeros(m.node_count, np.int64)
    pid = np.asarray(m.part_ids)
    for nodes, parts in ((m.bm_nodes, m.bm_part), (m.hex_nodes, m.hex_part), (m.sh_nodes, m.sh_part)):
        if nodes is None or nodes.shape[0] == 0 or parts.shape[0] != nodes.shape[0]:
            continue
        n, p = nodes.numpy(), parts.numpy()
        for k in range(min(n.shape[1], 8)):
            part[n[:, k]] = pid[p]
    return part


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="idle", choices=("idle", "linear_track"))
    ap.add_argument("--h", type=float, default=18.0)
    ap.add_argument("--device", default="cuda")
    ap.add_argument("--times", default="5,10,20,30", help="checkpoints [ms]")
    ap.add_argument("--no-self-contact", action="store_true")
    ap.add_argument("--out", default=os.environ.get("OUT", "."))
    a = ap.parse_args()
    import importlib

    import warp as wp

    wp.config.quiet = True
    from warpcrash.io.results import energy_snapshot
    from warpcrash.solver import ExplicitSolver

    sc = importlib.import_module(a.scenario)
    times = [float(t) for t in a.times.split(",")]
    b = sc.build(h=a.h, end_time=times[-1], self_contact=not a.no_self_contact)
    m = b.finalize(a.device)
    part = node_parts(m)
    solver = ExplicitSolver(m)
    s = m.state()
    t, saved = 0.0, {}
    for T in times:
        while t < T:
            solver.advance(s, 200)
            t = float(s.time.numpy()[0])
        w = s.contact_work.numpy()
        fc = np.linalg.norm(s.fc.numpy(), axis=1)
        saved[f"w_{T:g}"], saved[f"fc_{T:g}"] = w, fc
        e = energy_snapshot(m, s)
        big = np.argsort(-np.abs(e.part_internal))[:6]
        print(f"t {t:.2f} ms: internal {e.internal:.1f} J, sliding {e.sliding:.1f} J, kinetic {e.kinetic:.1f} J; parts (id, internal J):",
              [(int(m.part_ids[k]), round(float(e.part_internal[k]), 1)) for k in big])
        print(f"  contact work sum {w.sum():.1f} J on the nodes (= -sliding; positive: the contact created energy), |fc| sum {fc.sum():.1f} kN")
        pids, inv = np.unique(part, return_inverse=True)
        per = np.bincount(inv, weights=w)
        order = np.argsort(-per)
        print("  parts, most work first (part, J, nodes in contact):",
              [(int(pids[k]), round(float(per[k]), 1), int(((fc > 0) & (inv == k)).sum())) for k in order[:8]])
        top = np.argsort(-w)[:12]
        print("  nodes (id, part, J, |fc| kN, x):", [(int(m.node_ids[k]), int(part[k]), round(float(w[k]), 2),
              round(float(fc[k]), 2), np.round(s.x.numpy()[k], 0).tolist()) for k in top])
    for k, c in enumerate(m.contacts):
        saved[f"init_pen_{k}"] = s.contact_init_pen[k].numpy()
        saved[f"slave_{k}"] = c.slave_nodes.numpy() if hasattr(c.slave_nodes, "numpy") else np.asarray(c.slave_nodes)
    np.savez_compressed(os.path.join(a.out, f"contact_work_{a.scenario}.npz"), node_ids=m.node_ids, part=part, **saved)


if __name__ == "__main__":
    main()
