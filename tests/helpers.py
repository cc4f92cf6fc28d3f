"""Small drivers shared by the tests: run a model and sample it every few cycles."""
import numpy as np

from warpcrash import ExplicitSolver


def run_sampled(model, end_time, every=1, sample=None, max_cycles=2_000_000):
    """Advance from t=0 to end_time; call sample(state, t) every ``every`` cycles. Returns (solver, state)."""
    solver = ExplicitSolver(model)
    s = model.state()
    t = 0.0
    n = 0
    while t < end_time and n < max_cycles:
        solver.advance(s, every)
        n += every
        t = float(s.time.numpy()[0])
        if sample is not None:
            sample(s, t)
    return solver, s


def zero_crossings(t, y):
    """Times where y changes sign upward, linearly interpolated."""
    t = np.asarray(t)
    y = np.asarray(y)
    idx = np.nonzero((y[:-1] < 0.0) & (y[1:] >= 0.0))[0]
    return t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])


def surface_crossings(x, quads):
    """Pairs (edge, triangle) of a shell mesh where a mesh edge passes through a triangle of an
    element it does not share a node with: a geometric check that no wall passed through another
    (mid-surfaces; quads split into two triangles). Returns the number of such pairs."""
    x = np.asarray(x, np.float64)
    q = np.asarray(quads)
    tri = np.concatenate([q[:, [0, 1, 2]], q[:, [0, 2, 3]]])
    e = np.sort(np.concatenate([q[:, [0, 1]], q[:, [1, 2]], q[:, [2, 3]], q[:, [3, 0]]]), axis=1)
    e = np.unique(e[e[:, 0] != e[:, 1]], axis=0)
    p0, p1 = x[e[:, 0]], x[e[:, 1]]
    size = np.linalg.norm(p1 - p0, axis=1).max()
    mid = 0.5 * (p0 + p1)
    cell = np.floor(mid / size).astype(np.int64)
    bins = {}
    for k, c in enumerate(map(tuple, cell)):
        bins.setdefault(c, []).append(k)
    count = 0
    for t in tri:
        a, b, c = x[t[0]], x[t[1]], x[t[2]]
        lo = np.floor((np.minimum(np.minimum(a, b), c) - size) / size).astype(int)
        hi = np.floor((np.maximum(np.maximum(a, b), c) + size) / size).astype(int)
        cand = [k for i in range(lo[0], hi[0] + 1) for j in range(lo[1], hi[1] + 1) for l in range(lo[2], hi[2] + 1)
                for k in bins.get((i, j, l), ())]
        if not cand:
            continue
        cand = np.asarray(cand)
        ce = e[cand]
        own = np.isin(ce, t).any(axis=1)
        ce = ce[~own]
        if not len(ce):
            continue
        # Moller-Trumbore, segment p0 + s (p1 - p0), s in [0, 1]
        o, d = x[ce[:, 0]], x[ce[:, 1]] - x[ce[:, 0]]
        e1, e2 = b - a, c - a
        pv = np.cross(d, e2)
        det = pv @ e1
        ok = np.abs(det) > 1e-12
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        tv = o - a
        u = np.einsum("ij,ij->i", tv, pv) * inv
        qv = np.cross(tv, e1)
        v = np.einsum("ij,ij->i", d, qv) * inv
        s = (qv @ e2) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (s >= 0) & (s <= 1)
        count += int(hit.sum())
    return count
