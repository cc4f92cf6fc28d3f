"""Penalty contact, nodes against segments (LS-DYNA *CONTACT_AUTOMATIC_NODES_TO_SURFACE and
*CONTACT_AUTOMATIC_SINGLE_SURFACE), SOFT = 0 or 1 stiffness, Coulomb friction with exponential
decay from static to dynamic, viscous normal damping (VDC).

Broad phase: a uniform hashed grid per segment size class over the segment centroids (SegmentGrid:
cell keys, a counting sort by cell that allocates nothing: kernels/scan.py); each query reaches (segment size / 2 + contact thickness +
margin), the margin 4 x NSBCS x dt x the largest nodal (or prescribed) speed at the rebuild (two
nodes closing, and a factor 2 for speeds and dt growing; solver.contact_rebuild_cycles, default
10), kept between 0.2 and 1 half diagonal of the segment (the grid's cells are sized for the
largest). It is rebuilt, inside the captured cycle as a conditional graph node, when the contact
nodes' displacements since the last rebuild d_i bound a relative motion |d_i - d_j| <=
min(|max d - min d| (per axis), 2 max |d - c|) that reaches the smallest segment's margin
(contact_motion_block_bounds -> contact_rebuild_due): a translation of the whole model costs no
rebuild. Our own grid,
not wp.HashGrid: Warp 1.19's device build (native/hashgrid.cpp) copies its descriptor from one
static host variable with cudaMemcpyAsync, which a CUDA graph replays from that variable, so in a
graph of several builds every grid would get the last one's descriptor (docs/ARCHITECTURE.md;
benchmarks/hashgrid_capture_check.py checks it on a GPU). Narrow phase per slave node:
the closest point on the nearest segment (two triangles), penetration h - |x - closest| for shells
(two sided, h = half the thicknesses; continuous from the face over its edges), -d_n for solid
faces (outward normal, node over the face). Force k p with
k = SOFSCL m* / dt^2 (m* = m_s m_m / (m_s + m_m)), shared by the segment's nodes with the
barycentric weights of the closest point; friction limited by mu F_n and by stopping the relative
tangential velocity in one step. The contact forces are also summed into their own nodal array,
whose trapezoidal work the node update keeps: the sliding interface energy.
"""
import warp as wp

wp.set_module_options({"enable_backward": False})

CONTACT_BLOCK = 128  # threads per block of contact_nodes_to_segments: at 90 registers per thread
# (sm_90) an SM holds 20 warps of them, 16 in blocks of 256
MARGIN_SAFETY = 4.0  # motion margin = MARGIN_SAFETY x cycles between rebuilds x dt x max nodal speed
MARGIN_FLOOR = 0.2  # smallest margin, in half diagonals of the segment (from rest, contact kicks)
SPEED_BLOCK = 256  # threads per block of node_speed_block_max
SPEED_CHUNK = 4 * SPEED_BLOCK  # nodes per block
MOTION_CHUNK = SPEED_BLOCK  # contact nodes per block of the rebuild trigger (one per thread: it runs every cycle, so its load latency counts)
TRIGGER_LOOKAHEAD = 4.0  # the trigger reads x^n and decides cycle n+1's broad phase: it adds the next cycle's relative
# motion, at most 2 dt max|v|, counted twice over (for that cycle's change of v and dt)


@wp.func
def closest_on_triangle(p: wp.vec3, a: wp.vec3, b: wp.vec3, c: wp.vec3):
    # closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5) and its
    # barycentric weights
    ab = b - a
    ac = c - a
    ap = p - a
    d1 = wp.dot(ab, ap)
    d2 = wp.dot(ac, ap)
    if d1 <= 0.0 and d2 <= 0.0:
        return a, wp.vec3(1.0, 0.0, 0.0)
    bp = p - b
    d3 = wp.dot(ab, bp)
    d4 = wp.dot(ac, bp)
    if d3 >= 0.0 and d4 <= d3:
        return b, wp.vec3(0.0, 1.0, 0.0)
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3)
        return a + v * ab, wp.vec3(1.0 - v, v, 0.0)
    cp = p - c
    d5 = wp.dot(ab, cp)
    d6 = wp.dot(ac, cp)
    if d6 >= 0.0 and d5 <= d6:
        return c, wp.vec3(0.0, 0.0, 1.0)
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6)
        return a + w * ac, wp.vec3(1.0 - w, 0.0, w)
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return b + w * (c - b), wp.vec3(0.0, 1.0 - w, w)
    den = 1.0 / (va + vb + vc)
    v = vb * den
    w = vc * den
    return a + ab * v + ac * w, wp.vec3(1.0 - v - w, v, w)


@wp.struct
class ContactSurface:
    """One contact interface as the kernels see it. Slave nodes: node index, shell offset [mm],
    SOFT = 0 stiffness [kN/mm] (0: the segment's). Segments (quads; triangles repeat a node): nodes,
    shell offset [mm] (0: solid face), two sided (1: shell), element (shell index, or -1 - hex
    index), SOFT = 0 stiffness [kN/mm], largest broad-phase reach and half diagonal [mm]. Surface to
    surface (sided = 1): each segment's and slave node's side, a node meeting only the other side's
    segments (length-1 arrays otherwise). The float32 broad-phase frame's
    origin [mm], the number of segment size classes, and the *CONTACT card values: SOFT, SOFSCL,
    static / dynamic friction, decay DC [ms/mm], VC [GPa], VDC [% of critical], IGNORE."""

    slave_nodes: wp.array(dtype=int)
    slave_half_thick: wp.array(dtype=float)
    slave_k: wp.array(dtype=float)
    seg_nodes: wp.array2d(dtype=int)
    seg_half_thick: wp.array(dtype=float)
    seg_two_sided: wp.array(dtype=int)
    seg_elem: wp.array(dtype=int)
    seg_k: wp.array(dtype=float)
    seg_reach: wp.array(dtype=float)
    seg_half_diag: wp.array(dtype=float)
    seg_side: wp.array(dtype=int)
    slave_side: wp.array(dtype=int)
    sided: int
    origin: wp.vec3d
    class_count: int
    soft: int
    sofscl: float
    fs: float
    fd: float
    dc: float
    vdc: float
    vc: float
    ignore: int


@wp.struct
class ContactFields:
    """What a cycle's contact kernels read and add to: element failure flags (hex, shell), nodal
    mass [kg] and BC mask, x [mm], v [mm/ms], dt [ms]; the nodal forces f and the contact forces fc
    [kN]; per slave node of the interface its force [kN] and tolerated initial penetration [mm]."""

    hex_failed: wp.array(dtype=int)
    sh_failed: wp.array(dtype=int)
    mass: wp.array(dtype=float)
    bc_mask: wp.array(dtype=int)
    x: wp.array(dtype=wp.vec3d)
    v: wp.array(dtype=wp.vec3d)
    dt: wp.array(dtype=float)
    f: wp.array(dtype=wp.vec3)
    fc: wp.array(dtype=wp.vec3)
    slave_force: wp.array(dtype=wp.vec3)
    init_pen: wp.array(dtype=float)


@wp.kernel
def segment_centroids(cs: ContactSurface, x: wp.array(dtype=wp.vec3d), centroid: wp.array(dtype=wp.vec3)):
    """Segment centres (float32, relative to the interface origin) for the broad phase."""
    s = wp.tid()
    sn = cs.seg_nodes
    c = (x[sn[s, 0]] + x[sn[s, 1]] + x[sn[s, 2]] + x[sn[s, 3]]) * wp.float64(0.25)
    centroid[s] = wp.vec3(c - cs.origin)


@wp.func
def segment_penetration(cs: ContactSurface, cf: ContactFields, s: int, xn: wp.vec3d, hs: float):
    # penetration of a node (half thickness hs) into segment s, the push direction and the
    # closest point's weights on the segment's nodes; pen <= 0: no contact (or an eroded segment)
    pen = float(-1.0)
    dirn = wp.vec3()
    wv = wp.vec4()
    # eroded elements leave the surface (seg_elem: shell index, or -1 - hex index)
    el = cs.seg_elem[s]
    eroded = int(0)
    if el >= 0:
        if cf.sh_failed[el] != 0:
            eroded = 1
    elif cf.hex_failed[-1 - el] != 0:
        eroded = 1
    if eroded != 0:
        return pen, dirn, wv
    # segment geometry relative to the slave node (float32 near the contact)
    q0 = wp.vec3(cf.x[cs.seg_nodes[s, 0]] - xn)
    q1 = wp.vec3(cf.x[cs.seg_nodes[s, 1]] - xn)
    q2 = wp.vec3(cf.x[cs.seg_nodes[s, 2]] - xn)
    q3 = wp.vec3(cf.x[cs.seg_nodes[s, 3]] - xn)
    nrm = wp.cross(q2 - q0, q3 - q1)
    ln = wp.length(nrm)
    if ln <= 0.0:
        return pen, dirn, wv
    nrm = nrm / ln
    o = wp.vec3()
    c1, b1 = closest_on_triangle(o, q0, q1, q2)
    c2, b2 = closest_on_triangle(o, q0, q2, q3)
    c = c1
    wv = wp.vec4(b1[0], b1[1], b1[2], 0.0)
    if wp.length_sq(c2) < wp.length_sq(c1):
        c = c2
        wv = wp.vec4(b2[0], 0.0, b2[1], b2[2])
    d = -c  # from the segment's closest point to the node
    dn = wp.dot(d, nrm)
    dist = wp.length(d)
    hc = cs.seg_half_thick[s] + hs
    dirn = nrm
    if cs.seg_two_sided[s] != 0:
        # shells: distance to the closest point (continuous from the face to its edges)
        pen = hc - dist
        if dist > 1.0e-6 * hc:
            dirn = d / dist
        elif dn < 0.0:
            dirn = -nrm
    elif wp.abs(dn) >= 0.999 * dist:
        # solid faces: behind the face and over it (closest point inside the face)
        pen = hc - dn
    return pen, dirn, wv


@wp.struct
class SegmentGrid:
    """Broad-phase grid of one interface, one hashed uniform grid per segment size class. Per
    class: cell width [mm] (the class's largest reach), the largest reach without margin (half
    diagonal + thickness offset) and half diagonal, the query radius of this rebuild (with its
    motion margin), cells per axis (the grid wraps around), first cell in the cell arrays. Per segment: its class and cell key;
    ids, the segments sorted by cell (a cell's in ascending index), and per sorted slot the
    segment's centroid and reach (x, y, z, reach), so that a cell's segments are read from
    consecutive memory. Per cell: the range [start, end) of its segments in ids."""

    class_width: wp.array(dtype=float)
    class_core: wp.array(dtype=float)
    class_half_diag: wp.array(dtype=float)
    class_query: wp.array(dtype=float)
    class_dim: wp.array(dtype=int)
    class_cell0: wp.array(dtype=int)
    seg_class: wp.array(dtype=int)
    keys: wp.array(dtype=int)
    ids: wp.array(dtype=int)
    pts: wp.array(dtype=wp.vec4)
    cell_start: wp.array(dtype=int)
    cell_end: wp.array(dtype=int)


@wp.func
def wrap_cell(i: int, d: int):
    # cell coordinate modulo the grid's cells per axis (the grid repeats in space)
    m = i % d
    if m < 0:
        m += d
    return m


@wp.func
def grid_cell_index(g: SegmentGrid, k: int, ix: int, iy: int, iz: int):
    # flat index of cell (ix, iy, iz) of class k's grid in the cell arrays
    d = g.class_dim[k]
    return g.class_cell0[k] + (wrap_cell(iz, d) * d + wrap_cell(iy, d)) * d + wrap_cell(ix, d)


@wp.func
def axis_cells(x: float, r: float, w_inv: float, d: int):
    # the cells lo..hi along one axis that [x - r, x + r] overlaps; all d of them where it spans
    # the whole period (so that no cell is visited twice)
    lo = int(wp.floor((x - r) * w_inv))
    hi = int(wp.floor((x + r) * w_inv))
    if hi - lo + 1 >= d:
        return 0, d - 1
    return lo, hi


@wp.func
def grid_query_bounds(g: SegmentGrid, k: int, p: wp.vec3, r: float):
    # the cells of class k's grid that the ball (p, r) overlaps: the first cell and the number of
    # cells per axis (visited row by row: query_row, x fastest)
    w_inv = 1.0 / g.class_width[k]
    d = g.class_dim[k]
    x0, x1 = axis_cells(p[0], r, w_inv, d)
    y0, y1 = axis_cells(p[1], r, w_inv, d)
    z0, z1 = axis_cells(p[2], r, w_inv, d)
    return wp.vec3i(x0, y0, z0), wp.vec3i(x1 - x0 + 1, y1 - y0 + 1, z1 - z0 + 1)


@wp.func
def query_row(g: SegmentGrid, k: int, lo: wp.vec3i, span: wp.vec3i, r: int):
    # the r-th of the query's span[1] x span[2] rows of cells along x (y faster, then z): the flat
    # index of the row's cell x = 0 and the row's first x (a row's cells are row + x, x wrapping
    # at the grid's cells per axis: next_cell_x), so that no cell costs a division
    d = g.class_dim[k]
    row = g.class_cell0[k] + (wrap_cell(lo[2] + r / span[1], d) * d + wrap_cell(lo[1] + r % span[1], d)) * d
    return row, wrap_cell(lo[0], d)


@wp.func
def next_cell_x(ix: int, d: int):
    # the next cell along x in a row of the wrapping grid
    if ix + 1 == d:
        return 0
    return ix + 1


@wp.kernel
def grid_cell_keys(g: SegmentGrid, centroid: wp.array(dtype=wp.vec3)):
    """Each segment's cell key in its class's grid (cell = floor(centroid / width) mod dim), counted
    per cell in cell_end (zeroed before; integer atomics: the counts do not depend on the order)."""
    s = wp.tid()
    k = g.seg_class[s]
    p = centroid[s]
    w_inv = 1.0 / g.class_width[k]
    c = grid_cell_index(g, k, int(wp.floor(p[0] * w_inv)), int(wp.floor(p[1] * w_inv)), int(wp.floor(p[2] * w_inv)))
    g.keys[s] = c
    wp.atomic_add(g.cell_end, c, 1)


@wp.kernel
def grid_cell_fill(g: SegmentGrid):
    """Counting sort, after the exclusive scan of the counts into cell_start and cell_end: each
    segment into a free slot of its cell's range (cell_end[c] counts up to the range's end)."""
    s = wp.tid()
    g.ids[wp.atomic_add(g.cell_end, g.keys[s], 1)] = s


@wp.kernel
def node_speed_block_max(v: wp.array(dtype=wp.vec3d), n: int, partial: wp.array(dtype=float)):
    """partial[b] = max |v| over nodes [b SPEED_CHUNK, (b + 1) SPEED_CHUNK) (launch_tiled, SPEED_BLOCK
    threads: strided coalesced reads, a tile max; no single-address atomic)."""
    b, lane = wp.tid()
    mx = float(0.0)
    i = b * SPEED_CHUNK + lane
    end = wp.min((b + 1) * SPEED_CHUNK, n)
    while i < end:
        mx = wp.max(mx, wp.length(wp.vec3(v[i])))
        i += wp.block_dim()
    mx = wp.tile_max(wp.tile(mx))[0]
    if lane == 0:
        partial[b] = mx


@wp.kernel
def contact_margin_finalize(partial: wp.array(dtype=float), v_prescribed: float, dt: wp.array(dtype=float),
                            cycles: int, margin: wp.array(dtype=float)):
    """margin = MARGIN_SAFETY cycles dt max(max|v|, the largest prescribed speed) [mm]: the relative
    motion the broad phase must cover until its next rebuild; -1 before the first step (no dt yet:
    the largest reach is used). One block."""
    _b, lane = wp.tid()
    mx = v_prescribed
    i = lane
    while i < partial.shape[0]:
        mx = wp.max(mx, partial[i])
        i += wp.block_dim()
    mx = wp.tile_max(wp.tile(mx))[0]
    if lane == 0:
        h = dt[1]
        margin[0] = wp.where(h > 0.0, MARGIN_SAFETY * float(cycles) * h * mx, -1.0)


@wp.func
def motion_margin(margin: float, hd: float):
    # this rebuild's motion margin for a half diagonal hd: between MARGIN_FLOOR and 1 half
    # diagonals (a negative margin, before the first step: the largest)
    mg = hd
    if margin >= 0.0:
        mg = wp.clamp(margin, MARGIN_FLOOR * hd, hd)
    return mg


motion_bounds = wp.types.vector(8, wp.float32)
"""The trigger's bounds (-lo, hi, far, speed), so that one component-wise maximum reduces all."""


@wp.func
def no_motion_bounds():
    # the identity of the component-wise maximum (lo = +inf, hi = -inf, far = speed = 0)
    return motion_bounds(-1.0e30, -1.0e30, -1.0e30, -1.0e30, -1.0e30, -1.0e30, 0.0, 0.0)


@wp.func
def block_motion_bounds(q: motion_bounds):
    # the component-wise maximum over the block's threads: one tile reduction of a vector (one
    # pass through shared memory, not eight)
    return wp.tile_reduce(wp.max, wp.tile(q, preserve_type=True))[0]


@wp.kernel
def contact_motion_block_bounds(x: wp.array(dtype=wp.vec3d), v: wp.array(dtype=wp.vec3d), x_ref: wp.array(dtype=wp.vec3d),
                                nodes: wp.array(dtype=int), centre: wp.array(dtype=wp.vec3), chunk: int,
                                bounds: wp.array(dtype=motion_bounds)):
    """Over the contact nodes [b chunk, (b + 1) chunk) (MOTION_CHUNK) and their displacements since the
    last rebuild d = x - x_ref [mm]: bounds[b] = (-lo, hi, far, speed), lo and hi the per-axis least
    and largest d, far the largest |d - c| from a common point c (the last check's centre), speed
    the largest |v| [mm/ms] (launch_tiled, SPEED_BLOCK threads: coalesced reads, one tile
    reduction; no single-address atomic)."""
    b, lane = wp.tid()
    c = centre[0]
    q = no_motion_bounds()
    i = b * chunk + lane
    end = wp.min((b + 1) * chunk, nodes.shape[0])
    while i < end:
        k = nodes[i]
        d = wp.vec3(x[k] - x_ref[i])
        q = wp.max(q, motion_bounds(-d[0], -d[1], -d[2], d[0], d[1], d[2], wp.length(d - c), wp.length(wp.vec3(v[k]))))
        i += wp.block_dim()
    q = block_motion_bounds(q)
    if lane == 0:
        bounds[b] = q


@wp.kernel
def contact_rebuild_due(bounds: wp.array(dtype=motion_bounds), margin: wp.array(dtype=float), hd_min: float,
                        v_prescribed: float, dt: wp.array(dtype=float), due: wp.array(dtype=int), centre: wp.array(dtype=wp.vec3)):
    """due[0] = 1 when the candidates may miss a pair by the next cycle: any two contact nodes'
    relative motion since the last rebuild is |d_i - d_j| <= min(|max d - min d| (per axis),
    2 max |d - c|) for any common c; the next cycle adds at most 2 dt max(max |v|, the largest
    prescribed speed), TRIGGER_LOOKAHEAD / 2 times over; and the candidates cover a relative motion
    up to the smallest segment's motion margin, motion_margin(margin, hd_min). Also due when that
    rebuild had no dt yet (margin < 0). The middle of the per-axis bounds becomes the next check's
    c (it follows a common translation). One block."""
    _b, lane = wp.tid()
    q = no_motion_bounds()
    i = lane
    while i < bounds.shape[0]:
        q = wp.max(q, bounds[i])
        i += wp.block_dim()
    q = block_motion_bounds(q)
    if lane == 0:
        l = wp.vec3(-q[0], -q[1], -q[2])
        h = wp.vec3(q[3], q[4], q[5])
        mg = margin[0]
        moved = wp.min(wp.length(h - l), 2.0 * q[6]) + TRIGGER_LOOKAHEAD * dt[1] * wp.max(q[7], v_prescribed)
        due[0] = wp.where(mg < 0.0 or moved >= motion_margin(mg, hd_min), 1, 0)
        centre[0] = 0.5 * (l + h)


@wp.kernel
def contact_motion_reference(x: wp.array(dtype=wp.vec3d), nodes: wp.array(dtype=int), x_ref: wp.array(dtype=wp.vec3d),
                             centre: wp.array(dtype=wp.vec3), rebuilds: wp.array(dtype=int)):
    """At a rebuild: the contact nodes' positions that the next displacements are measured from;
    the centre to 0 and the rebuilds counted (thread 0)."""
    i = wp.tid()
    x_ref[i] = x[nodes[i]]
    if i == 0:
        centre[0] = wp.vec3(0.0, 0.0, 0.0)
        rebuilds[0] = rebuilds[0] + 1


@wp.func
def segment_reach(cs: ContactSurface, s: int, margin: float):
    # half diagonal + thickness offset + the motion margin
    hd = cs.seg_half_diag[s]
    return cs.seg_reach[s] - hd + motion_margin(margin, hd)


@wp.kernel
def grid_query_radius(g: SegmentGrid, margin: wp.array(dtype=float)):
    """Per size class, the largest segment reach with this rebuild's margin (bounds segment_reach
    over the class: the clamp is monotone in its bounds)."""
    k = wp.tid()
    g.class_query[k] = wp.min(g.class_width[k], g.class_core[k] + motion_margin(margin[0], g.class_half_diag[k]))


@wp.kernel
def grid_cell_order(g: SegmentGrid, cs: ContactSurface, centroid: wp.array(dtype=wp.vec3),
                    margin: wp.array(dtype=float)):
    """Per cell, after grid_cell_fill: its segments in ascending index (an insertion sort of its
    range: the order the slots were taken in varies from run to run, this one does not; a stable
    sort by cell gives the same), then each slot's segment centroid and reach (with this rebuild's
    motion margin), so that a cell's segments are read from consecutive memory."""
    c = wp.tid()
    a = g.cell_start[c]
    b = g.cell_end[c]
    for i in range(a + 1, b):
        s = g.ids[i]
        j = i - 1
        while j >= a and g.ids[j] > s:
            g.ids[j + 1] = g.ids[j]
            j -= 1
        g.ids[j + 1] = s
    for i in range(a, b):
        s = g.ids[i]
        q = centroid[s]
        g.pts[i] = wp.vec4(q[0], q[1], q[2], segment_reach(cs, s, margin[0]))


@wp.func
def slave_side_of(cs: ContactSurface, i: int):
    # the side of slave node i in a surface-to-surface interface, -1 in a one-sided one
    if cs.sided != 0:
        return cs.slave_side[i]
    return -1


@wp.func
def candidate_at(cs: ContactSurface, g: SegmentGrid, n: int, side: int, j: int, p: wp.vec3, hs: float):
    # the segment in sorted slot j if it is a candidate of node n (else -1): its centroid within
    # the segment's reach (half its diagonal, its thickness offset, the motion margin) plus the
    # node's own thickness offset hs, not one of n's own segments, and (surface to surface, side
    # >= 0) on the other side
    q = g.pts[j]
    r = q[3] + hs
    d = wp.vec3(q[0], q[1], q[2]) - p
    if wp.dot(d, d) > r * r:
        return -1
    s = g.ids[j]
    if side >= 0:
        if cs.seg_side[s] == side:
            return -1
    sn = cs.seg_nodes
    if n == sn[s, 0] or n == sn[s, 1] or n == sn[s, 2] or n == sn[s, 3]:
        return -1
    return s


@wp.func
def overflow_node(overflow: wp.array(dtype=int), ovf_nodes: wp.array(dtype=int), ovf_count: wp.array(dtype=int), i: int):
    # slave node i's candidates did not fit: counted once in the run's total, and onto the list of
    # nodes the cycle walks the grid for (contact_overflow_nodes)
    wp.atomic_add(overflow, 0, 1)
    ovf_nodes[wp.atomic_add(ovf_count, 0, 1)] = i


@wp.kernel
def contact_candidates(cs: ContactSurface, g: SegmentGrid, x: wp.array(dtype=wp.vec3d),
                       cand: wp.array2d(dtype=int), cand_count: wp.array(dtype=int), kept: wp.array(dtype=int),
                       overflow: wp.array(dtype=int), ovf_nodes: wp.array(dtype=int), ovf_count: wp.array(dtype=int)):
    """Broad phase, once per rebuild: the segments of every size class within that class's reach
    of each slave node (the cells a ball of the reach overlaps), at most cand.shape[1], in cell
    order; a node with more gets the count -1, joins the overflow list ovf_nodes[:ovf_count] (the
    cycle walks the grid for those) and counts once in overflow (the run's total). kept (0 for
    it) is what the exclusive scan turns into each node's first pair."""
    i = wp.tid()
    n = cs.slave_nodes[i]
    p = wp.vec3(x[n] - cs.origin)
    hs = cs.slave_half_thick[i]
    side = slave_side_of(cs, i)
    c = int(0)
    cap = cand.shape[1]
    for k in range(cs.class_count):
        lo, span = grid_query_bounds(g, k, p, g.class_query[k] + hs)
        d = g.class_dim[k]
        for r in range(span[1] * span[2]):
            row, ix = query_row(g, k, lo, span, r)
            for _x in range(span[0]):
                for j in range(g.cell_start[row + ix], g.cell_end[row + ix]):
                    s = candidate_at(cs, g, n, side, j, p, hs)
                    if s >= 0:
                        if c < cap:
                            cand[i, c] = s
                        c += 1
                ix = next_cell_x(ix, d)
    if c > cap:
        overflow_node(overflow, ovf_nodes, ovf_count, i)
        c = -1
    cand_count[i] = c
    kept[i] = wp.max(c, 0)


@wp.kernel
def candidate_pairs(cand: wp.array2d(dtype=int), start: wp.array(dtype=int), cand_count: wp.array(dtype=int),
                    overflow: wp.array(dtype=int), ovf_nodes: wp.array(dtype=int), ovf_count: wp.array(dtype=int),
                    pair_seg: wp.array(dtype=int), pair_node: wp.array(dtype=int)):
    """Then each node's candidates as (segment, slave node) pairs from its first pair start[i] on
    (the pairs in node order, a node's in cell order), for the narrow phase's thread per pair. A
    node whose pairs would pass the arrays' end overflows as above."""
    i = wp.tid()
    c = cand_count[i]
    if c <= 0:
        return
    at = start[i]
    if at + c > pair_seg.shape[0]:
        cand_count[i] = -1
        overflow_node(overflow, ovf_nodes, ovf_count, i)
        return
    for j in range(c):
        pair_seg[at + j] = cand[i, j]
        pair_node[at + j] = i


@wp.kernel
def candidate_pair_penetrations(cs: ContactSurface, cf: ContactFields, start: wp.array(dtype=int),
                                kept: wp.array(dtype=int), pair_seg: wp.array(dtype=int),
                                pair_node: wp.array(dtype=int), threads: int, pair_pen: wp.array(dtype=float)):
    """Narrow phase, every cycle, part 1: the penetration of each candidate pair's node into its
    segment (``threads`` threads striding over the rebuild's pairs: a node's candidates are
    tested side by side, not one after another)."""
    t = wp.tid()
    last = start.shape[0] - 1
    total = wp.min(start[last] + kept[last], pair_seg.shape[0])
    for q in range(t, total, threads):
        i = pair_node[q]
        pen, _d, _w = segment_penetration(cs, cf, pair_seg[q], cf.x[cs.slave_nodes[i]], cs.slave_half_thick[i])
        pair_pen[q] = pen


@wp.func
def nearer_segment(cs: ContactSurface, cf: ContactFields, s: int, xn: wp.vec3d, hs: float,
                   best: int, best_pen: float, best_nrm: wp.vec3, best_w: wp.vec4):
    # the deeper of the best segment so far and segment s (the first of equals stays)
    pen, dirn, wv = segment_penetration(cs, cf, s, xn, hs)
    if pen > best_pen:
        return s, pen, dirn, wv
    return best, best_pen, best_nrm, best_w


@wp.func
def segment_area(x: wp.array(dtype=wp.vec3d), seg_nodes: wp.array2d(dtype=int), s: int):
    # area of quad segment s, half the cross product of its diagonals (a triangle, n3 = n4: its own)
    d1 = wp.vec3(x[seg_nodes[s, 2]] - x[seg_nodes[s, 0]])
    d2 = wp.vec3(x[seg_nodes[s, 3]] - x[seg_nodes[s, 1]])
    return 0.5 * wp.length(wp.cross(d1, d2))


@wp.func
def contact_response(cs: ContactSurface, cf: ContactFields, i: int, n: int, h: float, best: int, best_pen: float,
                     best_nrm: wp.vec3, best_w: wp.vec4):
    # penalty force of slave node n (slave index i) against its nearest penetrated segment best,
    # shared by the segment's nodes with the closest point's weights. IGNORE = 1: the penetration
    # a node starts with (init_pen < 0: not yet measured) is tolerated and shrinks as the node
    # backs out; only penetration beyond it is pushed back (LS-DYNA *CONTACT card C IGNORE).
    if cs.ignore != 0:
        if cf.init_pen[i] < 0.0:
            cf.init_pen[i] = best_pen
        elif best_pen < cf.init_pen[i]:
            cf.init_pen[i] = best_pen
        best_pen = best_pen - cf.init_pen[i]
        if best_pen <= 0.0:
            return
    if best < 0:
        return
    # penalty stiffness: SOFT = 1 from the masses and the time step, SOFT = 0 from the bulk modulus
    ms = cf.mass[n]
    mm = float(0.0)
    fixed = int(0)
    vm = wp.vec3d()
    for k in range(4):
        nk = cs.seg_nodes[best, k]
        mm += best_w[k] * cf.mass[nk]
        vm += cf.v[nk] * wp.float64(best_w[k])
        if best_w[k] > 0.0 and (cf.bc_mask[nk] & 7) == 7:
            fixed = 1
    meff = ms
    if mm > 0.0 and fixed == 0:  # a fixed segment acts as infinitely heavy
        meff = ms * mm / (ms + mm)
    kpen = cs.sofscl * meff / (h * h)
    if cs.soft == 0:
        kpen = cs.seg_k[best]
        if cs.slave_k[i] > 0.0:
            kpen = wp.min(kpen, cs.slave_k[i])
    vrel = wp.vec3(cf.v[n] - vm)
    vn_rel = wp.dot(vrel, best_nrm)
    # viscous damping of the normal relative velocity, VDC percent of critical 2 sqrt(k m*)
    fn = kpen * best_pen - 0.02 * cs.vdc * wp.sqrt(kpen * meff) * vn_rel
    F = fn * best_nrm
    vt = vrel - vn_rel * best_nrm
    lt = wp.length(vt)
    mu = cs.fd + (cs.fs - cs.fd) * wp.exp(-cs.dc * lt)
    if mu > 0.0 and lt > 0.0 and fn > 0.0:
        ft = wp.min(mu * fn, meff * lt / h)
        if cs.vc > 0.0:  # LS-DYNA VC: F_lim = VC x A_cont, the contacted segment's area
            ft = wp.min(ft, cs.vc * segment_area(cf.x, cs.seg_nodes, best))
        F = F - ft * vt / lt
    wp.atomic_add(cf.f, n, F)
    wp.atomic_add(cf.fc, n, F)
    for k in range(4):
        if best_w[k] != 0.0:
            wp.atomic_sub(cf.f, cs.seg_nodes[best, k], best_w[k] * F)
            wp.atomic_sub(cf.fc, cs.seg_nodes[best, k], best_w[k] * F)
    cf.slave_force[i] = F


@wp.func
def slave_start(cs: ContactSurface, cf: ContactFields, i: int):
    # a slave node's force is cleared each cycle; it takes part when the step and its mass are positive
    n = cs.slave_nodes[i]
    cf.slave_force[i] = wp.vec3()
    h = cf.dt[1]
    return n, h, h > 0.0 and cf.mass[n] > 0.0


@wp.kernel
def contact_nodes_to_segments(
    cs: ContactSurface,
    start: wp.array(dtype=int),
    cand_count: wp.array(dtype=int),
    pair_seg: wp.array(dtype=int),
    pair_pen: wp.array(dtype=float),
    cf: ContactFields,
):
    """Narrow phase, part 2: penalty force on each slave node from its nearest penetrated
    candidate segment, the deepest of its pairs' penetrations (the first of equals, in cell
    order), that segment's closest point recomputed (a node whose list overflowed is left to
    contact_overflow_nodes)."""
    i = wp.tid()
    nc = cand_count[i]
    if nc < 0:
        return
    n, h, active = slave_start(cs, cf, i)
    if not active:
        return
    at = start[i]
    best_q = int(-1)
    best_pen = float(0.0)
    for q in range(at, at + nc):
        if pair_pen[q] > best_pen:
            best_pen = pair_pen[q]
            best_q = q
    best = int(-1)
    best_nrm = wp.vec3()
    best_w = wp.vec4()
    if best_q >= 0:
        best = pair_seg[best_q]
        best_pen, best_nrm, best_w = segment_penetration(cs, cf, best, cf.x[n], cs.slave_half_thick[i])
    contact_response(cs, cf, i, n, h, best, best_pen, best_nrm, best_w)


@wp.func
def overflow_node_force(cs: ContactSurface, g: SegmentGrid, cf: ContactFields, i: int):
    # the force of slave node i from the nearest penetrated segment found by walking the grid
    n, h, active = slave_start(cs, cf, i)
    if not active:
        return
    xn = cf.x[n]
    best = int(-1)
    best_pen = float(0.0)
    best_nrm = wp.vec3()
    best_w = wp.vec4()
    hs = cs.slave_half_thick[i]
    side = slave_side_of(cs, i)
    p = wp.vec3(xn - cs.origin)
    for k in range(cs.class_count):
        lo, span = grid_query_bounds(g, k, p, g.class_query[k] + hs)
        d = g.class_dim[k]
        for r in range(span[1] * span[2]):
            row, ix = query_row(g, k, lo, span, r)
            for _x in range(span[0]):
                for j in range(g.cell_start[row + ix], g.cell_end[row + ix]):
                    s = candidate_at(cs, g, n, side, j, p, hs)
                    if s >= 0:
                        best, best_pen, best_nrm, best_w = nearer_segment(cs, cf, s, xn, hs, best, best_pen, best_nrm,
                                                                          best_w)
                ix = next_cell_x(ix, d)
    contact_response(cs, cf, i, n, h, best, best_pen, best_nrm, best_w)


@wp.kernel
def contact_overflow_nodes(
    cs: ContactSurface,
    g: SegmentGrid,
    ovf_nodes: wp.array(dtype=int),
    ovf_count: wp.array(dtype=int),
    lanes: int,
    cf: ContactFields,
):
    """The same force for the slave nodes whose candidate list overflowed at the last rebuild
    (the list ovf_nodes[:ovf_count]): their segments come from walking the grid every cycle.
    ``lanes`` threads stride over the list (none overflowed: one small launch whose threads all
    return). A kernel of its own, so that the common path keeps its registers."""
    t = wp.tid()
    for j in range(t, ovf_count[0], lanes):
        overflow_node_force(cs, g, cf, ovf_nodes[j])
