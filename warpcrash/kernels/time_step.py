"""Stable time step: hierarchical min-reduction of element time steps, all on the device.

Level k: each thread of ``dt_partial_min`` reduces a strided slice (coalesced reads) of the level
below to one value; the last level has one thread, which also advances dt and time. No
single-address atomic is hot in the cycle.
"""
import warp as wp

from .common import BIG_DT, CurveTable, curve_value

wp.set_module_options({"enable_backward": False})


@wp.kernel
def dt_partial_min(src: wp.array(dtype=float), n: int, partial: wp.array(dtype=float)):
    """partial[k] = min(src[k::nthreads][:n])."""
    k = wp.tid()
    stride = partial.shape[0]
    mn = float(BIG_DT)
    i = k
    while i < n:
        mn = wp.min(mn, src[i])
        i += stride
    partial[k] = mn


@wp.kernel
def dt_finalize(
    partial: wp.array(dtype=float),
    scale: float,
    dt_max: float,
    dt_max_curve: int,
    curves: CurveTable,
    dt: wp.array(dtype=float),
    time: wp.array(dtype=wp.float64),
    cycle: wp.array(dtype=int),
):
    """dt^{n+1/2} = min(TSSFAC * min_e dt_e, DTMAX or LCTM(t^n)); shift dt history, advance time and cycle."""
    mn = float(BIG_DT)
    for k in range(partial.shape[0]):
        mn = wp.min(mn, partial[k])
    h = scale * mn
    if mn >= 0.5 * BIG_DT and dt[1] > 0.0:
        h = dt[1]  # no element limits the step any more (all eroded): keep the last one
    cap = dt_max
    if dt_max_curve >= 0:
        cap = curve_value(curves, dt_max_curve, float(time[0]))
    if cap > 0.0:
        h = wp.min(h, cap)
    dt[0] = dt[1]
    dt[1] = h
    time[0] = time[0] + wp.float64(h)
    cycle[0] = cycle[0] + 1
