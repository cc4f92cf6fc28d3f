"""How often the contact broad phase runs: per case the cycles timed, the broad phases the
motion asked for (solver.update_contact_candidates: the contact nodes' relative motion since the
last rebuild against the smallest segment's motion margin), the cycles per rebuild, and what a
fixed cadence of NSBCS cycles would have run. A device-independent count (the same on a CPU and a
GPU up to rounding), so it can be measured without a GPU; a cycle's cost then follows from the
GPU's time per rebuild (bench_cycle.py's broad column, RESULTS.md).

    python benchmarks/rebuild_rate.py [--device cpu] [--cases tube,idle,track] [--cycles 2000]

tube: scenarios/tube_crush.py at about 20k shells, crushed for --precrush ms first (folds in
contact); idle and track: scenarios/idle.py and linear_track.py, the truck at --truck-h (mm),
from t = 0 (track: rolling at the seed's speed, its wheels turning).
"""
from __future__ import annotations

import argparse
import os
import sys

import warp as wp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "scenarios"))
import warpcrash as wc  # noqa: E402


def build(case: str, device: str, truck_h: float):
    if case == "tube":
        import tube_crush

        h = (4.0 * tube_crush.B * tube_crush.L / 20_000) ** 0.5
        return tube_crush.build(h=h).finalize(device)
    import idle
    import linear_track

    return {"idle": idle, "track": linear_track}[case].build(h=truck_h).finalize(device)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--device", default="cpu")
    p.add_argument("--cases", default="tube,idle,track")
    p.add_argument("--cycles", type=int, default=2000)
    p.add_argument("--precrush", type=float, default=0.3, help="tube: simulated time [ms] before counting")
    p.add_argument("--truck-h", type=float, default=150.0, help="the truck's element size [mm] (FINE_H = 18: the GPU's)")
    a = p.parse_args()
    print(f"{'case':>6} {'elements':>9} {'dt us':>7} {'t0 ms':>7} {'cycles':>7} {'rebuilds':>8} {'cyc/rebuild':>11} "
          f"{'NSBCS':>5} {'fixed':>6} {'margin mm':>9} {'hd_min mm':>9}")
    for case in a.cases.split(","):
        model = build(case, a.device, a.truck_h)
        solver = wc.ExplicitSolver(model)
        s = model.state()
        solver.advance(s, 2)
        if case == "tube":
            while float(s.time.numpy()[0]) < a.precrush:
                solver.advance(s, 500)
        t0 = float(s.time.numpy()[0])
        r0 = int(solver.contact_rebuilds.numpy()[0])
        solver.advance(s, a.cycles)
        n = int(solver.contact_rebuilds.numpy()[0]) - r0
        nsbcs = solver.contact_rebuild_cycles
        print(f"{case:>6} {model.element_count:9d} {1e3 * float(s.dt.numpy()[1]):7.3f} {t0:7.3f} {a.cycles:7d} {n:8d} "
              f"{a.cycles / max(n, 1):11.1f} {nsbcs:5d} {a.cycles // nsbcs:6d} {float(solver.contact_margin.numpy()[0]):9.3f} "
              f"{solver._hd_min:9.3f}", flush=True)


if __name__ == "__main__":
    wp.config.quiet = True
    main()
