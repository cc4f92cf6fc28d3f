"""The allocation-free prefix sums (kernels/scan.py) and the broad phase's counting sort."""
import numpy as np
import pytest
import warp as wp

from warpcrash.kernels.scan import SCAN_BLOCK, SCAN_CHUNK, IntScan


@pytest.mark.parametrize("n", [1, 7, SCAN_BLOCK, SCAN_CHUNK - 1, SCAN_CHUNK, SCAN_CHUNK + 1,
                               SCAN_BLOCK * SCAN_CHUNK + 3])
def test_int_scan_equals_the_exclusive_cumulative_sum(n, device):
    """Exact (integers) against numpy's cumulative sum, at the block and chunk boundaries and past
    one block of totals (SCAN_BLOCK x SCAN_CHUNK + 3: the totals' scan carries over its tiles);
    written in place into its input too."""
    a = np.random.default_rng(n).integers(0, 9, n).astype(np.int32)
    src = wp.array(a, dtype=int, device=device)
    out = wp.zeros(n, dtype=int, device=device)
    IntScan(n, device)(src, out, src)
    ref = np.concatenate([[0], np.cumsum(a)[:-1]])
    assert np.array_equal(out.numpy(), ref)
    assert np.array_equal(src.numpy(), ref)


def test_broad_phase_grid_is_sorted_by_cell_then_by_segment(device):
    """The counting sort's slots (taken in any order by atomics) end in the order a stable sort of
    the cell keys gives, each cell's range holds exactly its segments, and each slot carries its
    segment's centroid: a crushed tube's grid against numpy."""
    import os
    import sys

    import warpcrash as wc

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scenarios"))
    import tube_crush

    m = tube_crush.build(h=5.0).finalize(device)
    solver, s = wc.ExplicitSolver(m), m.state()
    solver.advance(s, 200)
    solver.rebuild_contact(s)
    g, cen = solver._grids[0], solver._centroids[0].numpy()
    ns = len(cen)
    keys, ids = g.keys.numpy()[:ns], g.ids.numpy()[:ns]
    assert np.array_equal(ids, np.argsort(keys, kind="stable"))
    start, end = g.cell_start.numpy(), g.cell_end.numpy()
    counts = np.bincount(keys, minlength=len(start))
    assert np.array_equal(end - start, counts)
    assert np.array_equal(start, np.concatenate([[0], np.cumsum(counts)[:-1]]))
    assert np.array_equal(g.pts.numpy()[:ns, :3], cen[ids])
