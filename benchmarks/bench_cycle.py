"""Cycle benchmark: scalable hex-block problems, captured-graph timing, stage shares, bandwidth floor.

    python benchmarks/bench_cycle.py [--device cuda] [--sizes 10000,100000,1000000] [--cycles 200]

Prints one table: elements, nodes, us/cycle (captured graph on CUDA), element-cycles/s, device
time of each stage (each captured alone and timed by events around its replay), GPU memory of model+state,
bandwidth floor (bytes the cycle must move / measured device copy bandwidth) and ratio to it.
Also checks that a captured and an uncaptured run give the same energies (glstat, 1e-6).
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np
import warp as wp

import warpcrash as wc
from warpcrash.io.results import energy_snapshot
from warpcrash.mesh import add_hex_block

# bytes the cycle must move, counting each array once (read and/or write) - see docs/ARCHITECTURE.md
BYTES_PER_HEX = (
    32 + 4 + 4 + 4  # connectivity, part, vol0, rho scale (read)
    + 2 * (24 + 4 + 48 + 24 + 8 + 8)  # stress, eps_p, hg_stress, visc_stress, ie, hge (read + write)
    + 4 + 4 + 4  # failed (read), element dt (write, read by the reduction)
)
BYTES_PER_NODE = (
    2 * 24 + 2 * 24  # x, v (read + write)
    + 12 + 12 + 12  # f cleared, f read, a written
    + 4 * 4  # mass, bc mask, prescribed index, wall mask
    + 4 * 2 * 8  # external / damping work and pending halves (read + write)
    + 12  # wall force per wall (1 wall)
)


BYTES_PER_SHELL = (
    16 + 4 + 4  # connectivity, part, ip offset (read)
    + 2 * 4 + 5 * 2 * (24 + 4)  # thickness, 5 points x (stress, eps_p) (read + write)
    + 2 * 20 + 2 * 2 * 8 + 4 + 4 + 4  # hourglass, energies, failed, element dt (write + read)
)
BYTES_PER_ROT_NODE = 2 * 12 + 12 + 12 + 12 + 12 + 4  # omega (r+w), moment (clear, read), alpha, inertia


def build_plate(n_target: int, device: str):
    """Square steel plate of 5 mm Belytschko-Tsay shells (t = 1 mm, NIP 5, MAT_024), moving onto a
    stonewall edge-first: membrane compression and buckling with plasticity."""
    import numpy as np

    n = max(int(round(n_target ** 0.5)), 1)
    h = 5.0
    b = wc.ModelBuilder()
    b.add_material_piecewise_linear_plasticity(1, 7.85e-6, 210.0, 0.3, sigy=0.3, etan=1.0)
    b.add_section_shell(1, 1.0, nip=5)
    b.add_hourglass(1, 4, 0.05)
    b.add_part(1, 1, 1, hgid=1)
    xs = np.arange(n + 1) * h
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    nid = np.arange(1, (n + 1) ** 2 + 1).reshape(n + 1, n + 1)
    b.add_nodes(nid.ravel(), np.stack([X.ravel(), Y.ravel(), 0.5 + 0.0 * X.ravel()], 1))
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    i, j = i.ravel(), j.ravel()
    conn = np.stack([nid[i, j], nid[i + 1, j], nid[i + 1, j + 1], nid[i, j + 1]], 1)
    b.add_shells(np.arange(1, len(conn) + 1), 1, conn)
    b.set_initial_velocity("all", (-10.0, 0.0, 0.0))
    b.add_rigid_wall(1, (-0.1, 0.0, 0.0), (1.0, 0.0, 0.0))
    return b.finalize(device)


def build_tube(n_target: int, device: str):
    """scenarios/tube_crush.py (50 x 50 x 1.5 mm steel tube, 200 mm, moving rigid wall, single
    surface contact) meshed finely enough for about ``n_target`` shells."""
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios"))
    import tube_crush

    h = (4.0 * tube_crush.B * tube_crush.L / n_target) ** 0.5
    return tube_crush.build(h=h).finalize(device)


def build_truck(n_target: int, device: str):
    """scenarios/idle.py: the default truck standing on the road under gravity, self contact on,
    its element size chosen for about ``n_target`` elements (FINE_H = 18 mm: 166,783)."""
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios"))
    import idle

    from warpcrash.vehicles.truck import FINE_H

    h = min(150.0, FINE_H * (166_783 / n_target) ** 0.5)
    return idle.build(h=h).finalize(device)


def build_block(n_target: int, device: str, plastic: bool = True):
    n = max(int(round(n_target ** (1.0 / 3.0))), 1)
    nx, ny, nz = n, n, max(int(round(n_target / (n * n))), 1)
    b = wc.ModelBuilder()
    if plastic:
        b.add_material_piecewise_linear_plasticity(1, 7.85e-6, 210.0, 0.3, sigy=0.3, etan=1.0)
    else:
        b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    b.add_section_solid(1)
    b.add_hourglass(1, 4, 0.05)
    b.add_part(1, 1, 1, hgid=1)
    h = 5.0
    add_hex_block(b, 1, nx, ny, nz, (nx * h, ny * h, nz * h), origin=(0.0, 0.0, 0.5))
    b.set_initial_velocity("all", (0.0, 0.0, -10.0))
    b.add_rigid_wall(1, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0))
    return b.finalize(device)


def copy_bandwidth(device: str) -> float:
    """Device-to-device copy bandwidth [B/s], counting bytes read plus written."""
    n = 256 * 1024 * 1024 // 4
    a = wp.zeros(n, dtype=float, device=device)
    b = wp.zeros(n, dtype=float, device=device)
    wp.copy(b, a)
    wp.synchronize_device(device)
    reps = 20
    t0 = time.perf_counter()
    for _ in range(reps):
        wp.copy(b, a)
    wp.synchronize_device(device)
    return 2 * n * 4 * reps / (time.perf_counter() - t0)


def time_stages(solver, s, device: str, cycles: int, rebuild_rate: float = 0.0) -> dict:
    """Per-stage device time [us/cycle]. CUDA: each stage captured alone as a graph of ``cycles``
    repetitions and timed by device events around its replay (so launch overhead counts as in the
    captured cycle, not as uncaptured gaps). CPU: wall clock of plain calls. The broad phase
    (rebuild_contact) is scaled by ``rebuild_rate``, the rebuilds per cycle measured in the run;
    its check (contact_rebuild_check) runs every cycle."""
    stages = {"elements": solver.element_forces, "contact": solver.contact_forces, "time_step": solver.time_step,
              "nodes": solver.node_update}
    scale = {}
    if solver.model.contacts:
        stages["broad"] = solver.rebuild_contact
        stages["check"] = solver.contact_rebuild_check
        scale = {"broad": rebuild_rate}
    if solver.model.rigid_count or solver.model.joint_pair_count or solver.model.weld_count:
        stages["constraints"] = lambda st: (solver.constraint_forces(st), solver.rigid_bodies(st))
    dev = wp.get_device(device)
    return {name: time_graph(lambda fn=fn: fn(s), cycles, dev) * scale.get(name, 1.0) for name, fn in stages.items()}


def time_graph(fn, reps: int, dev) -> float:
    """Device us per call of ``fn``: ``reps`` calls captured as one CUDA graph, replayed once to
    warm up and once between device events (CPU: wall clock of plain calls)."""
    if not dev.is_cuda:
        fn()
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        return 1e6 * (time.perf_counter() - t0) / reps
    with wp.ScopedCapture(device=dev) as cap:
        for _ in range(reps):
            fn()
    wp.capture_launch(cap.graph)
    e0 = wp.Event(dev, enable_timing=True)
    e1 = wp.Event(dev, enable_timing=True)
    wp.record_event(e0)
    wp.capture_launch(cap.graph)
    wp.record_event(e1)
    wp.synchronize_event(e1)
    return 1e3 * wp.get_event_elapsed_time(e0, e1) / reps


def kernel_profile(solver, s, cycles: int) -> list:
    """Device us per cycle of every kernel, from Warp's CUDA activity timing over ``cycles``
    uncaptured cycles (the broad phase at the first and when due, as in the run); sorted,
    largest first. Kernel times only: the gaps between uncaptured launches are not in them."""
    import re


    wp.synchronize()
    wp.timing_begin(cuda_filter=wp.TIMING_KERNEL | wp.TIMING_MEMSET)
    for c in range(cycles):
        solver.step(s, rebuild_contact=True if c == 0 else None)
    res = wp.timing_end()
    tot = {}
    for r in res:
        name = re.sub(r"^forward kernel |_[0-9a-f]{6,}$", "", r.name)
        t, k = tot.get(name, (0.0, 0))
        tot[name] = (t + 1e3 * r.elapsed / cycles, k + 1)
    return sorted(((n, t, k / cycles) for n, (t, k) in tot.items()), key=lambda e: -e[1])


def branch_times(solver, s, reps: int = 20) -> list:
    """CUDA, concurrent solver: when the force sources fork and when each one's branch ends [us
    after the cycle starts], and the whole cycle, from timing events captured with one cycle
    (mean of ``reps`` replays; the broad phase not included); for the sources in the solver's
    order, reversed, and the latency-bound small ones first. Returns (order, [(name, us)])."""
    dev = wp.get_device(solver.model.device)
    if not (dev.is_cuda and solver.concurrent):
        return []
    tasks = list(solver._force_tasks)
    big = [solver._shell_forces, solver._contact_interfaces]
    orders = {"as built": tasks, "reversed": tasks[::-1],
              "small first": [t for t in tasks if t not in big] + [t for t in big if t in tasks]}
    plain = solver._events
    out = []
    for label, order in orders.items():
        solver._force_tasks = order
        solver._events = [wp.Event(dev, enable_timing=True) for _ in order]
        solver._fork_event = wp.Event(dev, enable_timing=True)
        t0, t1 = wp.Event(dev, enable_timing=True), wp.Event(dev, enable_timing=True)
        with wp.ScopedCapture(device=dev) as cap:
            wp.record_event(t0)
            solver.step(s)
            wp.record_event(t1)
        names = ["fork"] + [fn.__name__.strip("_") for fn in order] + ["cycle"]
        tot = np.zeros(len(names))
        for _ in range(reps):
            wp.capture_launch(cap.graph)
            wp.synchronize_device(dev)
            tot += [wp.get_event_elapsed_time(t0, e) for e in [solver._fork_event] + solver._events + [t1]]
        out.append((label, list(zip(names, 1e3 * tot / reps))))
    solver._force_tasks, solver._events, solver._fork_event = tasks, plain, None
    return out


class ModuleLoads:
    """Counts the module loads (a build, or a binary read from the kernel cache) inside a with
    block: every launch asks its module for its executable, and anything but the loaded one coming
    back means a (re)compilation or a reload. Uses Warp's Module.load (warp._src, 1.19)."""

    def __enter__(self):
        from warp._src.context import Module

        self.count, self._orig = 0, Module.load
        orig, outer = self._orig, self

        def load(module, device, block_dim=None, *args, **kwargs):
            dev = wp.get_device(device)
            key = (dev.context, block_dim if block_dim is not None else module.options["block_dim"])
            before = module.execs.get(key)
            ex = orig(module, device, block_dim, *args, **kwargs)
            outer.count += ex is not before
            return ex

        Module.load = load
        return self

    def __exit__(self, *exc):
        from warp._src.context import Module

        Module.load = self._orig
        return False


def state_bytes(model, s) -> int:
    tot = 0
    for obj in (model, s):
        for v in vars(obj).values():
            if isinstance(v, wp.array):
                tot += v.capacity
    return tot


def bench(n_target: int, device: str, cycles: int, bw: float, kind: str = "hex", precrush: float = 0.0,
          kernels: bool = False, shell_split: bool = False, concurrent: bool = True, nsbcs: int = 0) -> dict:
    build = {"shell": build_plate, "tube": build_tube, "hex": build_block, "truck": build_truck}[kind]
    model = build(n_target, device)
    solver = wc.ExplicitSolver(model, shell_split=shell_split, concurrent=concurrent)
    if nsbcs > 0:  # the broad phase's rebuild interval (its motion margin scales with it)
        solver.contact_rebuild_cycles = nsbcs
    cuda = wp.get_device(device).is_cuda
    s = model.state()
    solver.advance(s, 64)  # warm-up (compile, capture; CPU: recorded launches)
    solver.advance(s, cycles)  # the graphs of the timed block sizes
    if precrush > 0.0:  # let folds (and their contacts) form before timing
        while float(s.time.numpy()[0]) < precrush:
            solver.advance(s, 2000)
    wp.synchronize_device(device)
    with ModuleLoads() as loads:  # after the warm-up nothing may compile or load again
        r0 = int(solver.contact_rebuilds.numpy()[0])
        t0 = time.perf_counter()
        solver.advance(s, cycles)
        wp.synchronize_device(device)
        us = 1e6 * (time.perf_counter() - t0) / cycles
        rate = (int(solver.contact_rebuilds.numpy()[0]) - r0) / cycles  # broad phases per cycle in the timed run
        st = time_stages(solver, s, device, max(cycles // 10, 5), rate)
        prof = kernel_profile(solver, s, max(cycles // 10, 5)) if kernels and cuda else []
        branches = branch_times(solver, s) if kernels else []
    floor_bytes = BYTES_PER_HEX * model.hex_count + BYTES_PER_NODE * model.node_count
    floor_bytes += BYTES_PER_SHELL * model.shell_count + (BYTES_PER_ROT_NODE * model.node_count if model.has_rotations else 0)
    floor_us = 1e6 * floor_bytes / bw if bw > 0 else float("nan")
    return dict(
        elements=model.element_count, nodes=model.node_count, us=us, ecps=model.element_count / (us * 1e-6),
        stages=st, mem=state_bytes(model, s), floor=floor_us, dt=float(s.dt.numpy()[1]),
        pairs=sum(int(cp.kept.numpy().sum()) for cp in solver._cands),  # candidate pairs at the end of the timed run
        overflow=int(solver.contact_overflow.numpy().sum()), nsbcs=solver.contact_rebuild_cycles, rebuilds=rate * cycles, kernels=prof, branches=branches, loads=loads.count,
    )


def captured_equals_uncaptured(device: str, n_target: int = 20000, cycles: int = 300, build=None,
                               concurrent: tuple = (True, False)) -> float:
    """Max relative difference of glstat energies between a captured run (its force sources
    concurrent on a GPU) and an uncaptured one with the sources one after another (a hex block,
    or ``build``: the tube checks the contact rebuild captured with its cycles, the truck every
    source; ``concurrent``: the two runs' settings)."""
    res = []
    for graph, conc in zip((True, False), concurrent):
        model = (build or build_block)(n_target, device)
        solver = wc.ExplicitSolver(model, concurrent=conc)
        s = model.state()
        solver.advance(s, cycles, use_graph=graph)
        e = energy_snapshot(model, s)
        res.append(np.array([e.kinetic, e.internal, e.hourglass, e.external_work, e.total]))
    return float(np.max(np.abs(res[0] - res[1]) / np.maximum(np.abs(res[1]).max(), 1e-30)))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--device", default="cuda" if wp.is_cuda_available() else "cpu")
    p.add_argument("--sizes", default=None)
    p.add_argument("--cycles", type=int, default=200)
    p.add_argument("--kinds", default="hex,shell", help="problem families: hex (solid block), shell (plate), tube (crush with contact), truck (idle)")
    p.add_argument("--precrush", type=float, default=1.5, help="tube: simulated time [ms] before timing, so folds are in contact")
    p.add_argument("--kernels", action="store_true", help="CUDA: also print every kernel's device us per cycle (uncaptured)")
    p.add_argument("--shells", default="fused", choices=["fused", "split", "both"],
                   help="shell stages: one thread per shell (fused), three launches (split; kind printed with /s), or both")
    p.add_argument("--concurrent", default="on", choices=["on", "off", "both"],
                   help="GPU: the force sources on streams of their own (on), one after another (off; kind printed with /1), or both")
    p.add_argument("--nsbcs", default="0", help="contact models: NSBCS values to time (cycles of motion the broad phase's margin covers), e.g. 10,40 (0: the model's)")
    a = p.parse_args()
    dev = a.device
    cuda = wp.get_device(dev).is_cuda
    sizes = [int(x) for x in a.sizes.split(",")] if a.sizes else ([10_000, 100_000, 1_000_000, 2_000_000] if cuda else [1_000, 10_000])
    bw = copy_bandwidth(dev) if cuda else 0.0
    print(f"device {wp.get_device(dev).name}  copy bandwidth {bw / 1e12:.2f} TB/s  warp {wp.__version__}")
    if cuda:
        print(f"captured vs uncaptured glstat max rel diff: {captured_equals_uncaptured(dev):.2e}")
        if "tube" in a.kinds:
            print(f"  with contact (tube 5k): {captured_equals_uncaptured(dev, 5000, 300, build_tube):.2e}")
        if "truck" in a.kinds:
            print(f"  the truck (20k elements): {captured_equals_uncaptured(dev, 20000, 300, build_truck):.2e}; "
                  f"both serial {captured_equals_uncaptured(dev, 20000, 300, build_truck, (False, False)):.2e}; "
                  f"both concurrent {captured_equals_uncaptured(dev, 20000, 300, build_truck, (True, True)):.2e}")
    print("stage columns: device us per cycle of each stage captured alone (broad = a rebuild x the rebuilds per cycle of the timed run; chk = its trigger, every cycle, a branch beside the force sources since session 23)")
    print(f"{'kind':>7} {'elements':>9} {'nodes':>9} {'us/cycle':>9} {'elem-cyc/s':>11} {'elem':>6} {'cont':>6} {'broad':>6} {'chk':>5} {'dt':>5} {'node':>6} {'cons':>5} {'mem MB':>7} {'floor us':>8} {'x floor':>7}")
    paths = {"fused": [False], "split": [True], "both": [False, True]}[a.shells]
    modes = {"on": [True], "off": [False], "both": [True, False]}[a.concurrent]
    for kind in a.kinds.split(","):
        for n, split, conc, nsb in ((n, split, c, b) for n in sizes for split in (paths if kind != "hex" else [False])
                                    for c in modes for b in [int(v) for v in a.nsbcs.split(",")]):
            r = bench(n, dev, a.cycles if cuda else max(a.cycles // 10, 10), bw, kind, a.precrush if kind == "tube" else 0.0,
                      a.kernels, split, conc, nsb)
            st = r["stages"]
            ratio = r["us"] / r["floor"] if math.isfinite(r["floor"]) else float("nan")
            print(f"{kind + ('/s' if split else '') + ('' if conc else '/1'):>7} {r['elements']:9d} {r['nodes']:9d} {r['us']:9.1f} {r['ecps']:11.3e} {st['elements']:6.1f} "
                  f"{st.get('contact', 0.0):6.1f} {st.get('broad', 0.0):6.1f} {st.get('check', 0.0):5.1f} {st['time_step']:5.1f} {st['nodes']:6.1f} "
                  f"{st.get('constraints', 0.0):5.1f} {r['mem'] / 1e6:7.1f} {r['floor']:8.1f} {ratio:7.2f}"
                  f"   (dt {1e3 * r['dt']:.3g} us, NSBCS {r['nsbcs']}, broad phases in the timed run {r['rebuilds']:.0f}, candidate pairs {r['pairs']}, contact overflow {r['overflow']}, module loads after warm-up {r['loads']})", flush=True)
            for label, ends in r["branches"]:
                print(f"      branches ({label}) end at, us into the captured cycle: "
                      + ", ".join(f"{name} {t:.1f}" for name, t in ends))
            for name, t, k in r["kernels"]:
                print(f"      {name:<34} {t:8.2f} us/cycle  {k:5.2f} launches/cycle")


if __name__ == "__main__":
    wp.config.quiet = True
    main()
