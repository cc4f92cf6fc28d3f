"""Stable time step: min-reduction of the element time steps, all on the device, in two tiled
launches: ``dt_block_min`` (each block of DT_BLOCK threads reads DT_CHUNK elements with
coalesced strided loads and reduces them with a tile min in shared memory: one value per block),
then ``dt_finalize`` (one block reduces the block values the same way, and its lane 0 advances dt
and time). No single-address atomic and no long serial loop in the cycle: each thread reads at
most DT_CHUNK / DT_BLOCK values (on the CPU a block is one thread, which reads its whole chunk).
"""
import warp as wp

from .common import BIG_DT, CurveTable, curve_value

wp.set_module_options({"enable_backward": False})

DT_BLOCK = 256  # threads per block of both launches
DT_CHUNK = 4 * DT_BLOCK  # elements per block of the first launch


@wp.func
def block_strided_min(src: wp.array(dtype=float), start: int, end: int, lane: int):
    # min of src[start:end] over the block: each lane reads every block_dim-th value, then a tile min
    mn = float(BIG_DT)
    i = start + lane
    w = wp.block_dim()
    while i < end:
        mn = wp.min(mn, src[i])
        i += w
    return wp.tile_min(wp.tile(mn))[0]


@wp.kernel
def dt_block_min(src: wp.array(dtype=float), n: int, partial: wp.array(dtype=float)):
    """partial[b] = min(src[b DT_CHUNK : (b + 1) DT_CHUNK]) (launch_tiled, DT_BLOCK threads)."""
    b, lane = wp.tid()
    mn = block_strided_min(src, b * DT_CHUNK, wp.min((b + 1) * DT_CHUNK, n), lane)
    if lane == 0:
        partial[b] = mn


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
    """dt^{n+1/2} = min(TSSFAC * min_e dt_e, DTMAX or LCTM(t^n)); shift dt history, advance time and
    cycle (launch_tiled with one block of DT_BLOCK threads)."""
    _b, lane = wp.tid()
    mn = block_strided_min(partial, 0, partial.shape[0], lane)
    if lane != 0:
        return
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
