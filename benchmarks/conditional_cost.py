"""What the broad phase's conditional graph node costs per cycle, against the same cycles without it.

    python benchmarks/conditional_cost.py [--kinds truck,tube] [--cycles 2000] [--every 8,16]

Session 23 (H100) measured the adaptive broad phase (a trigger and a conditional node every cycle)
no faster than the fixed NSBCS cadence, although its rebuilds cost 37 us per cycle less: about
15-20 us per cycle were unaccounted for. This script times, on one model and State, graphs of 64
cycles that differ only in how the broad phase is asked for:

    every cycle   the solver's own (trigger + conditional node in each cycle)
    every K       trigger + conditional node in every K-th cycle only
    check only    the trigger in each cycle, no conditional node, no rebuild
    none          no trigger, no rebuild (the cycle's floor T0)
    fixed 10      the rebuild unconditionally every 10th cycle (the NSBCS cadence, no trigger)
    split K       a graph of the trigger + conditional node alone, then a graph of K cycles without
                  either, launched one after the other from the host

and prints us per cycle and the rebuilds each timed run made (the rebuild counts differ between
variants; a rebuild costs what bench_cycle's 'broad' column says).
"""
from __future__ import annotations

import argparse
import time

import warp as wp

import warpcrash as wc
from bench_cycle import build_truck, build_tube

BLOCK = 64  # cycles per graph, as ExplicitSolver.advance


def capture(solver, s, dev, ask) -> wp.Graph:
    # a graph of BLOCK cycles; ask(c) is step's rebuild_contact for cycle c (None: the trigger and its conditional node)
    with wp.ScopedCapture(device=dev) as cap:
        for c in range(BLOCK):
            solver.step(s, rebuild_contact=ask(c))
    return cap.graph


def capture_check(solver, s, dev) -> wp.Graph:
    # the trigger and its conditional node alone
    with wp.ScopedCapture(device=dev) as cap:
        solver.contact_rebuild_check(s)
        wp.capture_if(solver._rebuild_due, on_true=solver.rebuild_contact, s=s)
    return cap.graph


def timed(solver, s, dev, launch, cycles: int) -> tuple[float, int]:
    launch()  # (first replay outside the timing)
    wp.synchronize_device(dev)
    r0 = int(solver.contact_rebuilds.numpy()[0])
    t0 = time.perf_counter()
    n = 0
    while n < cycles:
        n += launch()
    wp.synchronize_device(dev)
    us = 1e6 * (time.perf_counter() - t0) / n
    return us, int(solver.contact_rebuilds.numpy()[0]) - r0


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--device", default="cuda")
    p.add_argument("--kinds", default="truck,tube")
    p.add_argument("--cycles", type=int, default=2000)
    p.add_argument("--every", default="8,16")
    p.add_argument("--precrush", type=float, default=0.3, help="tube: simulated time [ms] before timing")
    p.add_argument("--truck-n", type=int, default=166_783, help="truck elements (bench_cycle.build_truck)")
    p.add_argument("--tube-n", type=int, default=200_000, help="tube shells (bench_cycle.build_tube)")
    a = p.parse_args()
    dev = wp.get_device(a.device)
    ks = [int(k) for k in a.every.split(",") if k]
    for kind in a.kinds.split(","):
        model = {"truck": lambda: build_truck(a.truck_n, a.device), "tube": lambda: build_tube(a.tube_n, a.device)}[kind]()
        solver = wc.ExplicitSolver(model)
        s = model.state()
        solver.advance(s, BLOCK)
        if kind == "tube":
            while float(s.time.numpy()[0]) < a.precrush:
                solver.advance(s, 2000)
        graphs = {"every cycle": capture(solver, s, dev, lambda c: None)}
        for k in ks:
            graphs[f"every {k}"] = capture(solver, s, dev, lambda c, k=k: None if c % k == 0 else False)
        with wp.ScopedCapture(device=dev) as cap:
            for _ in range(BLOCK):
                solver.contact_rebuild_check(s)
                solver.step(s, rebuild_contact=False)
        graphs["check only"] = cap.graph
        graphs["none"] = capture(solver, s, dev, lambda c: False)
        graphs["fixed 10"] = capture(solver, s, dev, lambda c: c % 10 == 0)
        gc = capture_check(solver, s, dev)
        splits = {}
        for k in ks:
            with wp.ScopedCapture(device=dev) as cap:
                for _ in range(k):
                    solver.step(s, rebuild_contact=False)
            splits[k] = cap.graph
        print(f"{kind}: {model.element_count} elements, {dev.name}, {a.cycles} cycles per variant")
        print(f"  {'variant':>12} {'us/cycle':>9} {'rebuilds':>9}")
        for name, g in graphs.items():
            us, nr = timed(solver, s, dev, lambda g=g: (wp.capture_launch(g), BLOCK)[1], a.cycles)
            print(f"  {name:>12} {us:9.1f} {nr:9d}", flush=True)
        for k, g in splits.items():
            def launch(g=g, k=k):
                wp.capture_launch(gc)
                wp.capture_launch(g)
                return k
            us, nr = timed(solver, s, dev, launch, a.cycles)
            print(f"  {'split ' + str(k):>12} {us:9.1f} {nr:9d}", flush=True)


if __name__ == "__main__":
    main()
