"""Shared Warp types and building blocks (curves, tensors) used by every physics kernel.

Units follow the model's consistent system (default mm, ms, kg, kN, GPa).
"""
import warp as wp

wp.set_module_options({"enable_backward": False})

vec6 = wp.types.vector(6, wp.float32)
"""Symmetric tensor in Voigt order (xx, yy, zz, xy, yz, zx)."""
vec8 = wp.types.vector(8, wp.float32)
mat83 = wp.types.matrix(shape=(8, 3), dtype=wp.float32)
"""Per-node 3-vectors of an 8-node element (row a = node a)."""
mat34 = wp.types.matrix(shape=(3, 4), dtype=wp.float32)
"""Hourglass generalized forces: 3 directions x 4 hourglass modes."""

BIG_DT = wp.constant(1.0e30)


@wp.func
def block_sum_vec3d(a: wp.vec3d):
    # sum over the block's lanes (launch_tiled; a tile reduction in shared memory, in a fixed order
    # for a block size, so the result repeats bit for bit)
    return wp.tile_sum(wp.tile(a, preserve_type=True))[0]


@wp.func
def corotational_axes(p0: wp.vec3, p1: wp.vec3, p2: wp.vec3, p3: wp.vec3):
    # a quad's (triangle: p3 = p2) corotational axes: e3 along the diagonals' cross product, e1
    # along side 1-2 in the plane normal to e3, e2 = e3 x e1 (Belytschko-Lin-Tsay)
    e3 = wp.normalize(wp.cross(p2 - p0, p3 - p1))
    r21 = p1 - p0
    e1 = wp.normalize(r21 - wp.dot(r21, e3) * e3)
    return e1, wp.cross(e3, e1), e3


@wp.func
def column_vec6(a: wp.array2d(dtype=float), p: int):
    # row p of a component-major (6, rows) array: each component's rows are contiguous, so the
    # threads of a warp reading consecutive rows make one coalesced access per component
    return vec6(a[0, p], a[1, p], a[2, p], a[3, p], a[4, p], a[5, p])


@wp.func
def set_column_vec6(a: wp.array2d(dtype=float), p: int, v: vec6):
    # the store of column_vec6
    for c in range(6):
        a[c, p] = v[c]


@wp.func
def voigt_to_mat(s: vec6):
    return wp.mat33(s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2])


@wp.func
def mat_to_voigt(m: wp.mat33):
    return vec6(m[0, 0], m[1, 1], m[2, 2], 0.5 * (m[0, 1] + m[1, 0]), 0.5 * (m[1, 2] + m[2, 1]), 0.5 * (m[2, 0] + m[0, 2]))


@wp.func
def voigt_double_dot(a: vec6, b: vec6):
    # a:b for symmetric tensors stored in Voigt order
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5])


@wp.func
def voigt_trace(a: vec6):
    return a[0] + a[1] + a[2]


@wp.func
def voigt_deviator(a: vec6):
    p = (a[0] + a[1] + a[2]) / 3.0
    return vec6(a[0] - p, a[1] - p, a[2] - p, a[3], a[4], a[5])


@wp.func
def von_mises(s: vec6):
    # sigma_eq = sqrt(3/2 s_dev : s_dev)
    d = voigt_deviator(s)
    return wp.sqrt(wp.max(1.5 * voigt_double_dot(d, d), 0.0))


@wp.struct
class CurveTable:
    """All load curves of a model in one flat table (LS-DYNA *DEFINE_CURVE, scale and offsets
    applied): curve k has points x[start[k] : start[k] + count[k]], y[...]."""

    start: wp.array(dtype=int)
    count: wp.array(dtype=int)
    x: wp.array(dtype=float)
    y: wp.array(dtype=float)


@wp.func
def curve_segment(c: CurveTable, k: int, x: float):
    # first point of the segment holding x (end segments extend)
    i = c.start[k]
    last = i + c.count[k] - 2
    while i < last and x > c.x[i + 1]:
        i += 1
    return i


@wp.func
def curve_value(c: CurveTable, k: int, x: float):
    # piecewise-linear y(x) with linear extrapolation beyond both ends (LS-DYNA *DEFINE_CURVE)
    n = c.count[k]
    if n <= 0:
        return 0.0
    if n == 1:
        return c.y[c.start[k]]
    i = curve_segment(c, k, x)
    dx = c.x[i + 1] - c.x[i]
    if dx <= 0.0:
        return c.y[i + 1]
    return c.y[i] + (c.y[i + 1] - c.y[i]) * (x - c.x[i]) / dx


@wp.func
def curve_gradient(c: CurveTable, k: int, x: float):
    # slope dy/dx of the segment holding x
    if c.count[k] <= 1:
        return 0.0
    i = curve_segment(c, k, x)
    dx = c.x[i + 1] - c.x[i]
    if dx <= 0.0:
        return 0.0
    return (c.y[i + 1] - c.y[i]) / dx
