"""Checks that need a GPU and are reported in the issue notes, not asserted in the CPU tests:

1. the full tube crush (scenarios/tube_crush.py, 2.5 mm mesh, 14 ms): mean force against the
   formulas, force peaks, energy ratio, geometric wall pass-through count, us per cycle;
2. run-to-run agreement on the GPU (atomics make the order of force sums vary): two identical
   tube runs, relative difference of total energy and of internal energy.

    python benchmarks/gpu_checks.py [--device cuda] [--end 14] [--h 2.5]
"""
from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np
import warp as wp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "scenarios"))
sys.path.insert(0, os.path.join(HERE, "..", "tests"))

import tube_crush  # noqa: E402
from helpers import surface_crossings  # noqa: E402

from warpcrash.io.results import energy_snapshot  # noqa: E402


def crush(device: str, h: float, end: float):
    m = tube_crush.build(h=h, end_time=end).finalize(device)
    t0 = time.perf_counter()
    d, F, solver, s = tube_crush.crush_history(m, end, every=50)
    wall = time.perf_counter() - t0
    return m, d, F, s, wall


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--device", default="cuda")
    p.add_argument("--end", type=float, default=14.0)
    p.add_argument("--h", type=float, default=tube_crush.H)
    p.add_argument("--repeat-end", type=float, default=3.0, help="simulated time of the two determinism runs [ms]")
    a = p.parse_args()
    wa, aj = tube_crush.formulas()
    m, d, F, s, wall = crush(a.device, a.h, a.end)
    cyc = int(s.cycle.numpy()[0])
    pm = tube_crush.mean_force(d, F)
    e = energy_snapshot(m, s)
    e0 = 0.5 * tube_crush.MASS * tube_crush.SPEED**2
    print(f"tube crush h {a.h} mm: {m.shell_count} shells, {cyc} cycles, {wall:.1f} s ({1e6 * wall / cyc:.1f} us/cycle incl. sampling)")
    print(f"  stroke {d[-1]:.1f} mm, mean force {pm:.2f} kN: {pm / aj:.3f} x AJ ({aj:.2f}), {pm / wa:.3f} x WA ({wa:.2f}); "
          f"band [{0.9 * wa:.2f}, {1.1 * aj:.2f}]; peaks {tube_crush.force_peaks(d, F)}")
    print(f"  energy ratio {e.total / (e0 + e.external_work):.5f}; dt at end {float(s.dt.numpy()[1]) * 1e3:.3f} us")
    print(f"  wall pass-through (edge-triangle crossings of non-neighbours): {surface_crossings(s.x.numpy(), m.sh_nodes.numpy())}")
    grid = np.arange(5.0, d[-1], 5.0)
    print("  force every 5 mm [kN]:", np.round(np.interp(grid, d, F), 1).tolist())
    tot = []
    for _ in range(2):
        mm = tube_crush.build(h=a.h, end_time=a.repeat_end).finalize(a.device)
        _, _, _, ss = tube_crush.crush_history(mm, a.repeat_end, every=50)
        ee = energy_snapshot(mm, ss)
        tot.append((ee.total, ee.internal))
    dtot = abs(tot[0][0] - tot[1][0]) / abs(tot[0][0])
    die = abs(tot[0][1] - tot[1][1]) / max(abs(tot[0][1]), 1e-30)
    print(f"run-to-run ({a.repeat_end} ms): total energy rel diff {dtot:.2e}, internal {die:.2e}")


if __name__ == "__main__":
    wp.config.quiet = True
    main()
