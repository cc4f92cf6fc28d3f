"""A bench_cycle.py model stepped without graphs, for Nsight Compute to profile its kernels.

    ncu --clock-control none --profile-from-start off --kernel-name regex:shell_bt_forces \
        --launch-skip 2 --launch-count 1 --set full python3 benchmarks/ncu_profile.py --kind shell --size 1000000

Builds the model as bench_cycle.py does (plate, tube, truck, hex block), runs ``--warm`` cycles
(compiles; the tube ``--precrush`` ms first, so its folds are in contact), then ``--cycles`` plain
cycles between cuProfilerStart and cuProfilerStop (every kernel launched on its own, the
the broad phase at the first cycle, then when due), for ncu's --launch-skip / --launch-count to pick from. Prints the cycle count and simulated time.
"""
from __future__ import annotations

import argparse
import ctypes
import os
import sys

import warp as wp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_cycle  # noqa: E402

import warpcrash as wc  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--kind", default="shell", choices=["shell", "tube", "truck", "hex"])
    p.add_argument("--size", type=int, default=1_000_000)
    p.add_argument("--precrush", type=float, default=0.0, help="simulated time [ms] before the profiled cycles")
    p.add_argument("--warm", type=int, default=8)
    p.add_argument("--cycles", type=int, default=12)
    p.add_argument("--device", default="cuda")
    p.add_argument("--split", action="store_true", help="shells in three launches")
    a = p.parse_args()
    build = {"shell": bench_cycle.build_plate, "tube": bench_cycle.build_tube, "truck": bench_cycle.build_truck,
             "hex": bench_cycle.build_block}[a.kind]
    model = build(a.size, a.device)
    solver = wc.ExplicitSolver(model, shell_split=a.split)
    s = model.state()
    if a.precrush > 0.0:
        while float(s.time.numpy()[0]) < a.precrush:
            solver.advance(s, 2000)
    solver.advance(s, a.warm, use_graph=False)
    wp.synchronize()
    prof = ctypes.CDLL("libcuda.so.1") if wp.get_device(a.device).is_cuda else None
    if prof:  # ncu --profile-from-start off: only the cycles below are profiled
        prof.cuProfilerStart()
    print(f"profiling {a.cycles} plain cycles of {model.element_count} elements from t = {float(s.time.numpy()[0]):.4f} ms",
          flush=True)
    for c in range(a.cycles):
        solver.step(s, rebuild_contact=True if c == 0 else None)  # the broad phase at the first, then when due
    wp.synchronize()
    if prof:
        prof.cuProfilerStop()
    print("done", flush=True)


if __name__ == "__main__":
    main()
