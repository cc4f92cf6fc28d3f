"""What the broad phase's conditional graph node and its trigger cost per cycle.

    python benchmarks/conditional_cost.py [--kinds truck,tube] [--cycles 2000] [--every 8,16]

Session 23 (H100) measured the adaptive broad phase (the trigger, then a conditional node, both
before the force sources' fork) no faster than the fixed NSBCS cadence, although its rebuilds cost
37 us per cycle less. This script's first version showed why: the trigger on the critical path
cost 10.7 us (truck) and 11.7 us (tube) per cycle, the conditional node itself next to nothing.
Since then the trigger is a force source (a concurrent branch that decides the next cycle's
rebuild). Graphs of 64 cycles on one model and State, differing only in how the broad phase is
asked for:

    every cycle     the solver's own (a conditional node each cycle; the trigger a branch)
    every K         the conditional node in every K-th cycle only
    no conditional  no conditional node, no rebuild (the trigger branch still runs)
    serial trigger  as 'no conditional', plus the trigger once more before the fork (where
                    session 22's code had it)
    fixed 10        the rebuild unconditionally every 10th cycle (the NSBCS cadence)

and prints us per cycle and the rebuilds each timed run made (the counts differ between variants;
a rebuild costs what bench_cycle's 'broad' column says).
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
        graphs["no conditional"] = capture(solver, s, dev, lambda c: False)
        with wp.ScopedCapture(device=dev) as cap:
            for _ in range(BLOCK):
                solver.contact_rebuild_check(s)
                solver.step(s, rebuild_contact=False)
        graphs["serial trigger"] = cap.graph
        graphs["fixed 10"] = capture(solver, s, dev, lambda c: c % 10 == 0)
        print(f"{kind}: {model.element_count} elements, {dev.name}, {a.cycles} cycles per variant")
        # two passes, the second in reverse order: the State moves on between the timed runs (the
        # tube's folds grow), so a variant's time also depends on when it ran
        res = {name: [] for name in graphs}
        for names in (list(graphs), list(graphs)[::-1]):
            for name in names:
                res[name].append(timed(solver, s, dev, lambda g=graphs[name]: (wp.capture_launch(g), BLOCK)[1], a.cycles))
        print(f"  {'variant':>14} {'us/cycle':>9} {'rebuilds':>9} {'us/cycle':>9} {'rebuilds':>9}   (first pass, reversed pass)")
        for name, ((u0, n0), (u1, n1)) in res.items():
            print(f"  {name:>14} {u0:9.1f} {n0:9d} {u1:9.1f} {n1:9d}", flush=True)


if __name__ == "__main__":
    main()
