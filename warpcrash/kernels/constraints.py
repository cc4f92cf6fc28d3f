"""Penalty constraints between nodes: joints (LS-DYNA *CONSTRAINED_JOINT_SPHERICAL, _REVOLUTE,
_TRANSLATIONAL), spotwelds with force failure (*CONSTRAINED_SPOTWELD) and joint stiffness
torques between rigid bodies (*CONSTRAINED_JOINT_STIFFNESS_GENERALIZED, about one axis).

A joint is a set of node pairs held together by stiff springs k = s m* / dt^2 (m* the pair's
effective mass at the joint, s = 0.1 x RPS, LS-DYNA's penalty form): a spherical joint one
pair, a revolute joint two pairs along its axis, a translational joint three pairs free along
the axis. A spotweld is one pair with s = 0.1 on the change of the nodes' offset (turned with the
nodes' mean spin), that fails once (|f_n| / S_n)^N + (|f_s| / S_s)^M
>= 1 (or at time TF) and carries no force after.
"""
import warp as wp

from .common import corotational_axes

wp.set_module_options({"enable_backward": False})


@wp.func
def off_axis(u: wp.vec3, x: wp.array(dtype=wp.vec3d), axis_a: int, axis_b: int):
    # u less its component along the axis axis_a -> axis_b (translational joints), if one is given
    if axis_a >= 0:
        e = wp.vec3(x[axis_b] - x[axis_a])
        le = wp.length(e)
        if le > 0.0:
            e = e / le
            return u - wp.dot(u, e) * e
    return u


@wp.kernel
def joint_pair_forces(pairs: wp.array2d(dtype=int), axis: wp.array2d(dtype=int), scale: wp.array(dtype=float),
                      damp: wp.array(dtype=float), meff: wp.array(dtype=float), x: wp.array(dtype=wp.vec3d),
                      v: wp.array(dtype=wp.vec3d), dt: wp.array(dtype=float),
                      f: wp.array(dtype=wp.vec3), force: wp.array(dtype=wp.vec3)):
    """Penalty force k d + c d' on the first node of each joint pair (and minus that on the second);
    c = DAMP x the critical 2 sqrt(k m*) of the pair's spring: it damps only the joint's violation."""
    j = wp.tid()
    h = dt[1]
    force[j] = wp.vec3()
    if h <= 0.0:
        return
    n1 = pairs[j, 0]
    n2 = pairs[j, 1]
    d = off_axis(wp.vec3(x[n2] - x[n1]), x, axis[j, 0], axis[j, 1])
    dv = off_axis(wp.vec3(v[n2] - v[n1]), x, axis[j, 0], axis[j, 1])
    k = scale[j] * meff[j] / (h * h)
    F = k * d + (2.0 * damp[j] * wp.sqrt(k * meff[j])) * dv
    wp.atomic_add(f, n1, F)
    wp.atomic_sub(f, n2, F)
    force[j] = F


@wp.kernel
def spotweld_forces(pairs: wp.array2d(dtype=int), normal0: wp.array(dtype=wp.vec3), offset0: wp.array(dtype=wp.vec3),
                    meff: wp.array(dtype=float), strength: wp.array(dtype=wp.vec4), x: wp.array(dtype=wp.vec3d),
                    omega: wp.array(dtype=wp.vec3), dt: wp.array(dtype=float), time: wp.array(dtype=wp.float64),
                    f: wp.array(dtype=wp.vec3), rot: wp.array(dtype=wp.quat), failed: wp.array(dtype=int),
                    fail_time: wp.array(dtype=wp.float64), fn_out: wp.array(dtype=float), fs_out: wp.array(dtype=float)):
    """Intact welds: a penalty link on x2 - x1 - R d0 (d0 the initial offset, R the weld's rotation,
    integrated from its nodes' mean spin: shell nodes turn it, others leave it fixed); failure by
    (|f_n|/S_n)^N + (|f_s|/S_s)^M >= 1 or t >= TF (strength = S_n, S_s, N, M; TF in fail_time)."""
    j = wp.tid()
    if failed[j] != 0:  # fn_out / fs_out keep the forces at failure
        return
    h = dt[1]
    if h <= 0.0:
        return
    n1 = pairs[j, 0]
    n2 = pairs[j, 1]
    q = rot[j]
    if omega.shape[0] == x.shape[0]:
        w = 0.5 * (omega[n1] + omega[n2])
        ang = wp.length(w) * h
        if ang > 0.0:
            q = wp.normalize(wp.quat_from_axis_angle(w / wp.length(w), ang) * q)
            rot[j] = q
    d = wp.vec3(x[n2] - x[n1]) - wp.quat_rotate(q, offset0[j])
    F = (0.1 * meff[j] / (h * h)) * d
    nrm = wp.quat_rotate(q, normal0[j])  # weld axis
    s = strength[j]
    fn = wp.dot(F, nrm)
    fs = wp.length(F - fn * nrm)
    fn_out[j] = fn
    fs_out[j] = fs
    crit = float(0.0)
    if s[0] > 0.0:
        crit += wp.pow(wp.abs(fn) / s[0], s[2])
    if s[1] > 0.0:
        crit += wp.pow(fs / s[1], s[3])
    t = time[0]
    if crit >= 1.0 or t >= fail_time[j]:
        failed[j] = 1
        fail_time[j] = t
        return
    wp.atomic_add(f, n1, F)
    wp.atomic_sub(f, n2, F)


@wp.kernel
def joint_stiffness_torques(bodies: wp.array2d(dtype=int), axis: wp.array(dtype=wp.vec3d), coef: wp.array(dtype=wp.vec4),
                            quat: wp.array(dtype=wp.quatd), omega: wp.array(dtype=wp.vec3d),
                            extra_t: wp.array(dtype=wp.vec3d), angle: wp.array(dtype=float)):
    """Rotational spring, damper and stop about a joint axis (fixed in body A) between rigid
    bodies A and B: T = -(k theta + c theta') - k_stop (|theta| - theta_stop) sign(theta) beyond
    the stop (coef = k, c, theta_stop, k_stop); +T on B, -T on A."""
    j = wp.tid()
    a = bodies[j, 0]
    b = bodies[j, 1]
    qa = quat[a]
    ax = wp.quat_rotate(qa, axis[j])  # world axis
    # relative rotation of B with respect to A (both identity at t = 0), its angle about the axis
    qr = wp.quat_inverse(qa) * quat[b]
    vr = wp.vec3d(qr[0], qr[1], qr[2])
    th = wp.float64(2.0) * wp.atan2(wp.dot(vr, axis[j]), qr[3])
    rate = wp.dot(omega[b] - omega[a], ax)
    c = coef[j]
    T = -(wp.float64(c[0]) * th + wp.float64(c[1]) * rate)
    over = wp.abs(th) - wp.float64(c[2])
    if c[2] > 0.0 and over > wp.float64(0.0):
        sg = wp.float64(1.0)
        if th < wp.float64(0.0):
            sg = wp.float64(-1.0)
        T = T - wp.float64(c[3]) * over * sg
    wp.atomic_add(extra_t, b, ax * T)
    wp.atomic_sub(extra_t, a, ax * T)
    angle[j] = float(th)


@wp.func
def couple_nodal_forces(q1: wp.vec3, q2: wp.vec3, q3: wp.vec3, C: wp.vec3):
    # a moment C on a segment (nodes at 0, q1, q2, q3) as self-equilibrated nodal forces
    # f_k = w x r_k, J w = C (r_k from the centre, J = sum |r_k|^2 I - r_k r_k^T): sum f_k = 0,
    # sum r_k x f_k = C
    c = (q1 + q2 + q3) * 0.25
    r0 = -c
    r1 = q1 - c
    r2 = q2 - c
    r3 = q3 - c
    J = (wp.dot(r0, r0) + wp.dot(r1, r1) + wp.dot(r2, r2) + wp.dot(r3, r3)) * wp.identity(n=3, dtype=float) - (
        wp.outer(r0, r0) + wp.outer(r1, r1) + wp.outer(r2, r2) + wp.outer(r3, r3))
    om = wp.inverse(J) * C
    return wp.cross(om, r0), wp.cross(om, r1), wp.cross(om, r2), wp.cross(om, r3)


@wp.func
def add_segment_forces(f: wp.array(dtype=wp.vec3), seg: wp.array2d(dtype=int), j: int, h0: wp.vec3, h1: wp.vec3,
                       h2: wp.vec3, h3: wp.vec3):
    wp.atomic_add(f, seg[j, 0], h0)
    wp.atomic_add(f, seg[j, 1], h1)
    wp.atomic_add(f, seg[j, 2], h2)
    wp.atomic_add(f, seg[j, 3], h3)


@wp.func
def segment_diagonals(q1: wp.vec3, q2: wp.vec3, q3: wp.vec3):
    # a segment's diagonals a = q2 - q0, b = q3 - q1 (q0 = 0), its normal e3 = n / |n|, n = a x b
    a = q2
    b = q3 - q1
    n = wp.cross(a, b)
    ln = wp.length(n)
    return a, b, n / ln, ln


@wp.func
def normal_offset_forces(q1: wp.vec3, q2: wp.vec3, q3: wp.vec3, dn: float, F: wp.vec3):
    # the nodal forces (d o / d x_k)^T F of an offset o = dn e3 along the segment's normal, e3 =
    # n / |n|, n = a x b (a = q2 - q0, b = q3 - q1; q0 = 0): with u = dn (I - e3 e3^T) F / |n|,
    # d(o . F) = da . (b x u) + db . (u x a), so q2 takes b x u, q0 its opposite, q3 u x a, q1 its
    # opposite (the transpose of the offset's kinematics: the constraint stays conservative)
    a, b, e3, ln = segment_diagonals(q1, q2, q3)
    u = (dn / ln) * (F - wp.dot(F, e3) * e3)
    ga = wp.cross(b, u)
    gb = wp.cross(u, a)
    return -ga, -gb, ga, gb


@wp.func
def offset_reaction(q1: wp.vec3, q2: wp.vec3, q3: wp.vec3, d: wp.vec3, Ft: wp.vec3):
    # the segment's nodal forces, beyond their N_k shares, of a force Ft at the tip of its offset
    # arm o = R d: the normal part's (d o / d x_k)^T Ft (normal_offset_forces) and the in-plane
    # part's moment as a couple (couple_nodal_forces)
    g0, g1, g2, g3 = normal_offset_forces(q1, q2, q3, d[2], Ft)
    e1, e2, e3 = corotational_axes(wp.vec3(), q1, q2, q3)
    f0, f1, f2, f3 = couple_nodal_forces(q1, q2, q3, wp.cross(d[0] * e1 + d[1] * e2, Ft))
    return g0 + f0, g1 + f1, g2 + f2, g3 + f3


@wp.func
def segment_offset(x: wp.array(dtype=wp.vec3d), seg: wp.array2d(dtype=int), j: int, d: wp.vec3):
    # a tie's offset d (in its segment's corotational axes) in global axes, and the segment's
    # nodes relative to its first (float32)
    xr = x[seg[j, 0]]
    q1 = wp.vec3(x[seg[j, 1]] - xr)
    q2 = wp.vec3(x[seg[j, 2]] - xr)
    q3 = wp.vec3(x[seg[j, 3]] - xr)
    e1, e2, e3 = corotational_axes(wp.vec3(), q1, q2, q3)
    return d[0] * e1 + d[1] * e2 + d[2] * e3, q1, q2, q3


@wp.kernel
def tied_force_transfer(slave: wp.array(dtype=int), seg: wp.array2d(dtype=int), w: wp.array(dtype=wp.vec4),
                        rot: wp.array(dtype=int), d0: wp.array(dtype=wp.vec3), x: wp.array(dtype=wp.vec3d),
                        f: wp.array(dtype=wp.vec3), moment: wp.array(dtype=wp.vec3), f_press: wp.array(dtype=wp.vec3)):
    """*CONTACT_TIED_NODES_TO_SURFACE (constraint form): a tied slave node's force goes to its
    segment's nodes, f_k += N_k f_s (N_k the slave's shape function weights on the segment; its
    mass went to them at setup, m_k += N_k m_s), and f_s = 0; with its rotation tied
    (*CONTACT_TIED_SHELL_EDGE_TO_SURFACE) its moment too, M_k += N_k M_s (inertia likewise), and
    its share of segment pressure loads. _CONSTRAINED_OFFSET (d0 != 0): the slave sits at the
    offset o = R d0 from its point, so its force also reaches the segment's nodes through the
    offset's kinematics (offset_reaction: the transpose of x_s = sum N_k x_k + R d0 for the
    normal part; a least-norm couple for the in-plane part, which was not stable as a couple on
    the normal part: the lap cantilever fluttered)."""
    j = wp.tid()
    s = slave[j]
    F = f[s]
    f[s] = wp.vec3()
    P = wp.vec3()
    pressed = f_press.shape[0] == f.shape[0]  # segment pressure on the slave's elements (node_update adds it)
    if pressed:
        P = f_press[s]
        f_press[s] = wp.vec3()
    wj = w[j]
    r = rot[j]
    M = wp.vec3()
    if r != 0:
        M = moment[s]
        moment[s] = wp.vec3()
    for k in range(4):
        if wj[k] != 0.0:
            wp.atomic_add(f, seg[j, k], F * wj[k])
            if pressed:
                wp.atomic_add(f_press, seg[j, k], P * wj[k])
            if r != 0:
                wp.atomic_add(moment, seg[j, k], M * wj[k])
    d = d0[j]
    if d[0] != 0.0 or d[1] != 0.0 or d[2] != 0.0:
        o, q1, q2, q3 = segment_offset(x, seg, j, d)
        h0, h1, h2, h3 = offset_reaction(q1, q2, q3, d, F + P)
        add_segment_forces(f, seg, j, h0, h1, h2, h3)


@wp.kernel
def tied_slave_motion(slave: wp.array(dtype=int), seg: wp.array2d(dtype=int), w: wp.array(dtype=wp.vec4),
                      rot: wp.array(dtype=int), d0: wp.array(dtype=wp.vec3), x: wp.array(dtype=wp.vec3d),
                      v: wp.array(dtype=wp.vec3d), a: wp.array(dtype=wp.vec3), omega: wp.array(dtype=wp.vec3),
                      alpha: wp.array(dtype=wp.vec3)):
    """The tied slave node at its segment point: x_s = sum N_k x_k (relative to the segment's first
    node, so float32 weights keep float64 positions), v_s = sum N_k v_k, a_s = sum N_k a_k; a
    tied rotation omega_s = sum N_k omega_k (and alpha). _CONSTRAINED_OFFSET: x_s also adds the
    offset o = R d0 (R the segment's corotational axes) and v_s the rate of its normal part,
    dn (I - e3 e3^T) n' / |n|, from the segment's node velocities."""
    j = wp.tid()
    s = slave[j]
    wj = w[j]
    n0 = seg[j, 0]
    x0 = x[n0]
    dx = wp.vec3d()
    vs = wp.vec3d()
    acc = wp.vec3()
    om = wp.vec3()
    al = wp.vec3()
    r = rot[j]
    for k in range(4):
        nk = seg[j, k]
        wk = wp.float64(wj[k])
        dx = dx + wk * (x[nk] - x0)
        vs = vs + wk * v[nk]
        acc = acc + wj[k] * a[nk]
        if r != 0:
            om = om + wj[k] * omega[nk]
            al = al + wj[k] * alpha[nk]
    d = d0[j]
    if d[0] != 0.0 or d[1] != 0.0 or d[2] != 0.0:
        o, q1, q2, q3 = segment_offset(x, seg, j, d)
        dx = dx + wp.vec3d(o)
        a_, b_, e3, ln = segment_diagonals(q1, q2, q3)
        ndot = wp.cross(wp.vec3(v[seg[j, 2]] - v[n0]), b_) + wp.cross(a_, wp.vec3(v[seg[j, 3]] - v[seg[j, 1]]))
        vs = vs + wp.vec3d((d[2] / ln) * (ndot - wp.dot(ndot, e3) * e3))
    x[s] = x0 + dx
    v[s] = vs
    a[s] = acc
    if r != 0:
        omega[s] = om
        alpha[s] = al


@wp.kernel
def tied_offset_forces(slave: wp.array(dtype=int), seg: wp.array2d(dtype=int), w: wp.array(dtype=wp.vec4),
                       d0: wp.array(dtype=wp.vec3), scale: wp.array(dtype=float), meff: wp.array(dtype=float),
                       rot: wp.array(dtype=int), ieff: wp.array(dtype=float), x: wp.array(dtype=wp.vec3d),
                       omega: wp.array(dtype=wp.vec3), dt: wp.array(dtype=float), f: wp.array(dtype=wp.vec3),
                       fc: wp.array(dtype=wp.vec3), moment: wp.array(dtype=wp.vec3), theta: wp.array(dtype=wp.vec3),
                       rot_moment: wp.array(dtype=wp.vec3), rot_work: wp.array(dtype=wp.float64)):
    """*CONTACT_TIED_..._TO_SURFACE_OFFSET (penalty): the slave node is held at its initial offset
    from its segment point, g = x_s - (sum N_k x_k + R d0) (R the segment's corotational axes,
    d0 the offset in them at setup), by F = -k g, k = scale m* / dt^2 (as joints), on the slave and
    -N_k F on the segment's nodes; also added to fc, so that the node update books the spring's
    work with the contacts' (glstat sliding energy). _BEAM_OFFSET (rot 1): the arm's reaction -F
    goes to the segment through the offset's kinematics too (offset_reaction: the normal part's
    exact transpose, the in-plane part's couple), so that F and its reaction form no couple and
    the spring stays conservative; and the relative rotation theta += (omega_s - sum N_k omega_k)
    dt is held by M = -k_r theta, k_r = scale I* / dt^2, on the slave and -N_k M on the segment's
    nodes; their work on the nodes, W += (M^{n-1} + M^n) / 2 . (theta^n - theta^{n-1}) (trapezoidal
    as fc's), goes to rot_work (glstat's sliding energy with the contacts')."""
    j = wp.tid()
    h = dt[1]
    if h <= 0.0:
        return
    s = slave[j]
    wj = w[j]
    o, q1, q2, q3 = segment_offset(x, seg, j, d0[j])  # segment geometry relative to its first node
    point = wj[1] * q1 + wj[2] * q2 + wj[3] * q3
    xs = wp.vec3(x[s] - x[seg[j, 0]])
    g = xs - point - o
    F = -(scale[j] * meff[j] / (h * h)) * g
    wp.atomic_add(f, s, F)
    wp.atomic_add(fc, s, F)
    for k in range(4):
        if wj[k] != 0.0:
            wp.atomic_sub(f, seg[j, k], wj[k] * F)
            wp.atomic_sub(fc, seg[j, k], wj[k] * F)
    if rot[j] != 0:
        om = omega[s]
        for k in range(4):
            om = om - wj[k] * omega[seg[j, k]]
        dth = om * h
        th = theta[j] + dth
        theta[j] = th
        M = -(scale[j] * ieff[j] / (h * h)) * th
        rot_work[j] = rot_work[j] + wp.float64(0.5 * wp.dot(rot_moment[j] + M, dth))
        rot_moment[j] = M
        wp.atomic_add(moment, s, M)
        for k in range(4):
            if wj[k] != 0.0:
                wp.atomic_sub(moment, seg[j, k], wj[k] * M)
        h0, h1, h2, h3 = offset_reaction(q1, q2, q3, d0[j], -F)  # the arm's reaction on the segment
        add_segment_forces(f, seg, j, h0, h1, h2, h3)
        add_segment_forces(fc, seg, j, h0, h1, h2, h3)
