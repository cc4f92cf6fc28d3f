"""Rigid bodies (LS-DYNA *MAT_RIGID parts, merged by *CONSTRAINED_RIGID_BODIES, and
*CONSTRAINED_NODAL_RIGID_BODY / *CONSTRAINED_EXTRA_NODES): 6-DOF motion of the centre of mass
and the orientation.

Per cycle, after the forces and the time step:
    rigid_body_gather : per chunk of up to 256 nodes of a body (one block of RB_BLOCK threads),
                        F = sum f_i, T = sum (x_i - c) x f_i + m_i, summed by a tile reduction
    rigid_body_update : per body (one block: its chunks' partials summed by a tile reduction,
                        then lane 0): v_c^{n+1/2} = v_c + dt_avg (F + M g) / M; angular momentum
                        L^{n+1/2} = L + dt_avg T (exactly conserved without torque); orientation
                        q^{n+1} = exp(dt omega) q^n with omega from L at the mid-step attitude
                        (implicit midpoint, fixed-point iterations: Simo & Wong 1991 style);
                        constraints CON1 / CON2 zero global velocity components,
                        prescribed motion sets them (reactions count as external work); c^{n+1} = c + dt v_c.
The node update then places every node of a body at c^{n+1} + R^{n+1} r_i (no drift) with
v_i = (x^{n+1} - x^n) / dt.
"""
import warp as wp

from .common import CurveTable, block_sum_vec3d, curve_value

wp.set_module_options({"enable_backward": False})

RB_BLOCK = 64  # threads per block of the gather and the update (launch_tiled)


@wp.struct
class RigidBodyTable:
    """Bodies b: mass [kg], body-frame inertia about the centre and its inverse [kg mm^2],
    constraint bits (0-2 translation x y z, 3-5 rotation x y z, global axes); prescribed velocity
    and *LOAD_RIGID_BODY curves and scales per dof; gather chunks
    k: body chunk_body[k], nodes chunk_nodes[chunk_start[k] : + chunk_count[k]]; body b's chunks
    body_chunk_start[b] : + body_chunk_count[b]."""

    mass: wp.array(dtype=wp.float64)
    inertia: wp.array(dtype=wp.mat33d)
    inertia_inv: wp.array(dtype=wp.mat33d)
    con: wp.array(dtype=int)
    pm_curve: wp.array2d(dtype=int)  # prescribed velocity curve per dof (x y z rx ry rz) or -1
    pm_scale: wp.array2d(dtype=float)
    pm_vad: wp.array2d(dtype=int)  # per dof: 0 the curve is the velocity (at t^{n+1/2}), 1 the acceleration (at t^n)
    load_curve: wp.array2d(dtype=int)  # *LOAD_RIGID_BODY curve per dof (fx fy fz mx my mz) or -1
    load_scale: wp.array2d(dtype=float)
    chunk_body: wp.array(dtype=int)
    chunk_start: wp.array(dtype=int)
    chunk_count: wp.array(dtype=int)
    chunk_nodes: wp.array(dtype=int)
    body_chunk_start: wp.array(dtype=int)
    body_chunk_count: wp.array(dtype=int)


@wp.func
def quat_exp(w: wp.vec3d, h: wp.float64):
    # rotation by the angle |w| h about w (exponential map), float64
    ang = wp.length(w) * h
    if ang < wp.float64(1.0e-14):
        return wp.quatd(wp.float64(0.0), wp.float64(0.0), wp.float64(0.0), wp.float64(1.0))
    axis = w / wp.length(w)
    sh = wp.sin(wp.float64(0.5) * ang)
    return wp.quatd(axis[0] * sh, axis[1] * sh, axis[2] * sh, wp.cos(wp.float64(0.5) * ang))


@wp.func
def body_omega(q: wp.quatd, inertia_inv: wp.mat33d, L: wp.vec3d):
    # omega = R I^-1 R^T L (world frame)
    return wp.quat_rotate(q, inertia_inv * wp.quat_rotate_inv(q, L))


@wp.kernel
def rigid_body_gather(rb: RigidBodyTable, f: wp.array(dtype=wp.vec3), moment: wp.array(dtype=wp.vec3),
                      x: wp.array(dtype=wp.vec3d), com: wp.array(dtype=wp.vec3d),
                      partial_f: wp.array(dtype=wp.vec3d), partial_t: wp.array(dtype=wp.vec3d)):
    """Force and torque about the centre from one chunk of a body's nodes (launch_tiled: a block
    per chunk, each lane every block_dim-th node)."""
    k, lane = wp.tid()
    b = rb.chunk_body[k]
    c = com[b]
    F = wp.vec3d()
    T = wp.vec3d()
    has_rot = moment.shape[0] == f.shape[0]
    j = lane
    while j < rb.chunk_count[k]:
        i = rb.chunk_nodes[rb.chunk_start[k] + j]
        fi = wp.vec3d(f[i])
        F += fi
        T += wp.cross(x[i] - c, fi)
        if has_rot:
            T += wp.vec3d(moment[i])
        j += wp.block_dim()
    F = block_sum_vec3d(F)
    T = block_sum_vec3d(T)
    if lane == 0:
        partial_f[k] = F
        partial_t[k] = T


@wp.func
def prescribed_body_rate(rb: RigidBodyTable, curves: CurveTable, b: int, k: int, old: wp.float64, t_n: float,
                         t_half: float, ha: wp.float64):
    # *BOUNDARY_PRESCRIBED_MOTION_RIGID dof k (x y z rx ry rz): VAD 0 the velocity at t^{n+1/2}, VAD 1
    # old + dt_avg a(t^n) (the acceleration; VAD 2 came as its slope curve, a velocity)
    if rb.pm_vad[b, k] == 1:
        return old + wp.float64(rb.pm_scale[b, k] * curve_value(curves, rb.pm_curve[b, k], t_n)) * ha
    return wp.float64(rb.pm_scale[b, k] * curve_value(curves, rb.pm_curve[b, k], t_half))


@wp.kernel
def rigid_body_update(rb: RigidBodyTable, partial_f: wp.array(dtype=wp.vec3d), partial_t: wp.array(dtype=wp.vec3d),
                      extra_t: wp.array(dtype=wp.vec3d), gravity: wp.vec3, gravity_curve: int, curves: CurveTable,
                      dt: wp.array(dtype=float), time: wp.array(dtype=wp.float64),
                      com: wp.array(dtype=wp.vec3d), vel: wp.array(dtype=wp.vec3d), quat: wp.array(dtype=wp.quatd),
                      ang_mom: wp.array(dtype=wp.vec3d), omega: wp.array(dtype=wp.vec3d),
                      ext_work: wp.array(dtype=wp.float64), ext_pending: wp.array(dtype=wp.float64),
                      ke: wp.array(dtype=wp.float64)):
    """One body: translation, angular momentum, orientation (see module docstring); launch_tiled, a
    block per body: its lanes sum the chunk partials, lane 0 integrates."""
    b, lane = wp.tid()
    F = wp.vec3d()
    T = wp.vec3d()
    j = lane
    while j < rb.body_chunk_count[b]:
        F += partial_f[rb.body_chunk_start[b] + j]
        T += partial_t[rb.body_chunk_start[b] + j]
        j += wp.block_dim()
    F = block_sum_vec3d(F)
    T = block_sum_vec3d(T)
    if lane != 0:
        return
    M = rb.mass[b]
    h0 = wp.float64(dt[0])
    h1 = wp.float64(dt[1])
    ha = wp.float64(0.5) * (h0 + h1)
    T += extra_t[b]
    g = gravity
    if gravity_curve >= 0:
        g = gravity * curve_value(curves, gravity_curve, float(time[0] - h1))
    fg = wp.vec3d(g) * M
    # *LOAD_RIGID_BODY at t^n: a force at the centre (into the external force with gravity) and a moment
    t_n = float(time[0] - h1)
    Tl = wp.vec3d()
    for a in range(3):
        cf = rb.load_curve[b, a]
        if cf >= 0:
            fg[a] = fg[a] + wp.float64(rb.load_scale[b, a] * curve_value(curves, cf, t_n))
        cm = rb.load_curve[b, 3 + a]
        if cm >= 0:
            Tl[a] = wp.float64(rb.load_scale[b, 3 + a] * curve_value(curves, cm, t_n))
    T += Tl
    con = rb.con[b]
    vo = vel[b]
    vn = vo + (F + fg) * (ha / M)
    v_free = vn
    t_half = float(time[0] - wp.float64(0.5) * h1)
    for a in range(3):
        if (con >> a) & 1 != 0:
            vn[a] = wp.float64(0.0)
        cv = rb.pm_curve[b, a]
        if cv >= 0:
            vn[a] = prescribed_body_rate(rb, curves, b, a, vo[a], t_n, t_half, ha)
    # rotation: L^{n+1/2}, omega at the mid-step attitude, q^{n+1}
    q = quat[b]
    wo = omega[b]
    Lo = ang_mom[b]
    L = Lo + T * ha
    Iinv = rb.inertia_inv[b]
    w = body_omega(q, Iinv, L)
    for it in range(4):
        qm = wp.normalize(quat_exp(w, wp.float64(0.5) * h1) * q)
        w = body_omega(qm, Iinv, L)
    prescribed = int(0)
    for a in range(3):
        if rb.pm_curve[b, 3 + a] >= 0:
            prescribed = 1
    if (con >> 3) & 7 != 0 or prescribed != 0:
        # rotation constraints / prescribed spin: set the global components; L follows (the
        # difference is the reaction torque)
        for a in range(3):
            if (con >> (3 + a)) & 1 != 0:
                w[a] = wp.float64(0.0)
            cv = rb.pm_curve[b, 3 + a]
            if cv >= 0:
                w[a] = prescribed_body_rate(rb, curves, b, 3 + a, wo[a], t_n, t_half, ha)
        qm = wp.normalize(quat_exp(w, wp.float64(0.5) * h1) * q)
        L = wp.quat_rotate(qm, rb.inertia[b] * wp.quat_rotate_inv(qm, w))
    # external work (trapezoidal): gravity and the body loads, the constraint / prescribed-motion
    # reactions (force and torque)
    fx = fg
    tr = Tl
    if ha > wp.float64(0.0):
        fx = fx + (vn - v_free) * (M / ha)
        tr = Tl + (L - (Lo + T * ha)) / ha
    ext_work[b] = ext_work[b] + ext_pending[b] + (wp.dot(fx, vo) + wp.dot(tr, wo)) * (wp.float64(0.5) * h0)
    ext_pending[b] = (wp.dot(fx, vn) + wp.dot(tr, w)) * (wp.float64(0.5) * h1)
    ke[b] = wp.float64(0.5) * (M * wp.dot(vo, vn) + wp.float64(0.5) * (wp.dot(wo, Lo) + wp.dot(w, L)))
    quat[b] = wp.normalize(quat_exp(w, h1) * q)
    ang_mom[b] = L
    omega[b] = w
    vel[b] = vn
    com[b] = com[b] + vn * h1
