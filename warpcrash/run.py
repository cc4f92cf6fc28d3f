"""Run driver: advance a model to its termination time, writing result frames.

The host only looks at the device between blocks of cycles (time, dt, status: 4 numbers), sized
so that a block ends at the next output time; the cycles themselves never synchronise.
"""
from __future__ import annotations

import math
import sys
import warnings
import time as _time
from dataclasses import dataclass

import numpy as np
import warp as wp

from .errors import SimulationError
from .io.results import ResultWriter, energy_snapshot, wall_force_totals
from .io.surface import frame_fields
from .model import Model, State
from .solver import ExplicitSolver

MAX_BLOCK = 1024


@dataclass
class RunResult:
    model: Model
    state: State
    out_dir: str
    summary: dict


def simulate(model: Model, out_dir: str, end_time: float | None = None, progress: bool = False,
             use_graph: bool | None = None, raise_on_error: bool = True, sinks=(), frame_dt: float | None = None) -> RunResult:
    """Run ``model`` to ``end_time`` [ms] (default: its controls), writing results to ``out_dir``.

    ``sinks`` (:class:`warpcrash.io.sinks.FrameSink`: rerun, USD) get a frame every ``frame_dt``
    [ms] (default end_time / 50); frames read the state back only at those times."""
    c = model.controls
    t_end = float(c.end_time if end_time is None else end_time)
    dt_out = c.glstat_dt if c.glstat_dt > 0.0 else t_end / 100.0
    solver = ExplicitSolver(model)
    state = model.state()
    writer = ResultWriter(model, out_dir)
    writer.write(state)
    sinks = list(sinks)
    frame_dt = float(frame_dt) if frame_dt else t_end / 50.0
    next_frame = frame_dt if sinks else float("inf")

    def log_frame(written: bool = False):
        # one read-back per frame for every sink; the glstat snapshot is reused when this cycle
        # was just written
        if written:
            snap, ratio = writer.last, writer.last_ratio
        else:
            snap = energy_snapshot(model, state)
            ratio = writer.energy_ratio(snap)
        forces = wall_force_totals(model, state)
        fields = frame_fields(model, state)
        for sk in sinks:
            sk.log_frame(model, state, snap, ratio, forces, fields)

    for sk in sinks:
        sk.begin(model)
    if sinks:
        log_frame(written=True)
    wall0 = _time.perf_counter()
    last_print = wall0
    t, dt_est, cycles = 0.0, 0.0, 0
    dt_first = None  # the first step, for DTMIN
    next_out = dt_out
    reason, message = "normal", "normal termination"
    while t < t_end:
        target = min(next_out, next_frame, t_end)
        k = 1 if dt_est <= 0.0 else int(min(max(math.ceil((target - t) / dt_est), 1), MAX_BLOCK))
        if c.end_cycles > 0:  # ENDCYC: the block stops at that cycle
            k = max(min(k, c.end_cycles - cycles), 1)
        solver.advance(state, k, use_graph=use_graph)
        t = float(state.time.numpy()[0])
        dt_est = float(state.dt.numpy()[1])
        cycles = int(state.cycle.numpy()[0])
        status = state.status.numpy()
        if status[0] > 0:
            nid = int(model.node_ids[status[0] - 1])
            reason, message = "unstable", f"non-finite velocity at node {nid} at t = {t:.6g} {model.units.time}; run stopped"
            break
        if status[1] > 0:
            eid = int(model.hex_ids[status[1] - 1])
            reason, message = "negative_volume", f"negative volume in *ELEMENT_SOLID {eid} at t = {t:.6g} {model.units.time}; run stopped"
            break
        if dt_first is None and dt_est > 0.0:
            dt_first = dt_est
        if c.end_cycles > 0 and cycles >= c.end_cycles:
            reason, message = "end_cycles", f"ENDCYC: {cycles} cycles reached at t = {t:.6g} {model.units.time}"
        elif c.dt_min_factor > 0.0 and dt_first is not None and dt_est < c.dt_min_factor * dt_first:
            reason = "dt_min"
            message = (f"DTMIN: the step {dt_est:.4g} {model.units.time} fell below {c.dt_min_factor:g} x the first step "
                       f"{dt_first:.4g} at t = {t:.6g} {model.units.time}; run stopped")
        stop = reason != "normal"
        written = False
        if t >= next_out * (1.0 - 1e-12) or t >= t_end or stop:
            writer.write(state)
            written = True
            while next_out <= t * (1.0 + 1e-12):
                next_out += dt_out
            ratio = writer.last_ratio
            if not np.isfinite(ratio) or ratio > c.energy_ratio_limit:
                reason = "unstable"
                message = f"energy ratio {ratio:.4g} exceeds {c.energy_ratio_limit} at t = {t:.6g} {model.units.time}; run stopped"
                break
            writer.flush()
        if sinks and (t >= next_frame * (1.0 - 1e-12) or t >= t_end or stop):
            log_frame(written)
            while next_frame <= t * (1.0 + 1e-12):
                next_frame += frame_dt
        if stop:
            break
        now = _time.perf_counter()
        if progress and now - last_print > 2.0:
            rate = cycles / (now - wall0)
            eta = (t_end - t) / max(dt_est, 1e-30) / max(rate, 1e-30)
            print(f"t = {t:10.5g} {model.units.time}  cycles = {cycles:9d}  {rate:9.1f} cycles/s  ETA {eta:8.1f} s",
                  file=sys.stderr, flush=True)
            last_print = now
    for sk in sinks:
        sk.end()
    wall = _time.perf_counter() - wall0
    summary = {
        "nodes": model.node_count,
        "solids": model.hex_count,
        "discrete": model.discrete_count,
        "shells": model.shell_count,
        "beams": model.beam_count,
        "parts": len(model.part_ids),
        "total_mass": model.total_mass,
        "added_mass": float(model.added_mass_per_part.sum()),
        "added_mass_per_part": {int(p): float(m) for p, m in zip(model.part_ids, model.added_mass_per_part)},
        "cycles": cycles,
        "simulated_time": t,
        "wall_time_s": wall,
        "device": str(wp.get_device(model.device)),
        "termination": reason,
        "message": message,
        "units": vars(model.units),
    }
    if model.contacts:
        summary["contact_rebuilds"] = int(solver.contact_rebuilds.numpy()[0])  # broad phases run (when the motion asked)
    overflow = solver.contact_overflow.numpy()[: len(model.contacts)]
    if overflow.any():  # a slave node had more candidate segments than the broad phase keeps
        summary["contact_candidate_overflow"] = {int(c.cid): int(n) for c, n in zip(model.contacts, overflow)}
        cap = solver.contact_candidate_limit
        from .solver import CONTACT_PAIRS_PER_NODE  # (read at the call: tests change it)

        warnings.warn(f"contact: more candidate segments than CONTACT_CANDIDATES = {cap} per slave node, or than "
                      f"CONTACT_PAIRS_PER_NODE = {CONTACT_PAIRS_PER_NODE:g} per slave node in all "
                      f"(node-rebuilds by *CONTACT id: {summary['contact_candidate_overflow']}); those nodes walked "
                      f"the hash grid every cycle (slower, not less exact): a few coarse segments set a long reach")
    writer.close(summary)
    if progress:
        print(f"{message}: {cycles} cycles, t = {t:.6g} {model.units.time}, {wall:.2f} s wall", file=sys.stderr)
    if reason not in ("normal", "end_cycles") and raise_on_error:  # ENDCYC ends a run normally, as LS-DYNA
        raise SimulationError(message)
    return RunResult(model, state, out_dir, summary)
