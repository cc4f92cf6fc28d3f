"""Central-difference update of the nodes (LS-DYNA order): a^n = F^n / M, v^{n+1/2}, x^{n+1}.

Boundary conditions (SPC, prescribed velocity), gravity, global mass damping and analytic rigid
walls (kernels.rigid_wall) act here, each as a force so that its work enters the energy balance.
"""
import warp as wp

from .common import CurveTable, curve_value
from .rigid_wall import WallTable, wall_constrained_velocity

wp.set_module_options({"enable_backward": False})


@wp.kernel
def cycle_start(clear_fc: int, copy_flags: int, f: wp.array(dtype=wp.vec3), moment: wp.array(dtype=wp.vec3),
                fc: wp.array(dtype=wp.vec3), hex_failed: wp.array(dtype=int), sh_failed: wp.array(dtype=int),
                hex_failed_at_start: wp.array(dtype=int), sh_failed_at_start: wp.array(dtype=int)):
    """One launch before a cycle's force sources: f, moment (and with clear_fc the contact force
    fc) to zero, and (copy_flags) the solids' and shells' failure flags copied as the cycle starts."""
    i = wp.tid()
    if i < f.shape[0]:
        f[i] = wp.vec3()
    if i < moment.shape[0]:
        moment[i] = wp.vec3()
    if clear_fc != 0 and i < fc.shape[0]:
        fc[i] = wp.vec3()
    if copy_flags != 0:
        if i < hex_failed.shape[0]:
            hex_failed_at_start[i] = hex_failed[i]
        if i < sh_failed.shape[0]:
            sh_failed_at_start[i] = sh_failed[i]


@wp.func
def accumulate_contact_work(f_contact: wp.array(dtype=wp.vec3), contact_work: wp.array(dtype=wp.float64),
                            contact_pending: wp.array(dtype=wp.float64), i: int, dx_back: wp.vec3d, dx_ahead: wp.vec3d):
    # trapezoidal work of node i's contact force (internal pairs: the sliding interface energy)
    fcd = wp.vec3d(f_contact[i])
    contact_work[i] = contact_work[i] + contact_pending[i] + wp.dot(fcd, dx_back)
    contact_pending[i] = wp.dot(fcd, dx_ahead)


@wp.func
def spc_in_frame(R: wp.mat33d, u: wp.vec3d, bits: int):
    # u with the components along the frame's axes (rows of R) whose bits are set removed (float64)
    ul = R * u
    for k in range(3):
        if (bits >> k) & 1 != 0:
            ul[k] = wp.float64(0.0)
    return wp.transpose(R) * ul


@wp.func
def prescribed_dof_velocity(vad: int, scale: float, curves: CurveTable, cv: int, vo: wp.float64, x0: wp.float64,
                            xn: wp.float64, t_n: float, t_half: float, t_new: float, ha: float, h1: float):
    # *BOUNDARY_PRESCRIBED_MOTION: v^{n+1/2} of one dof from its curve: VAD 0 the velocity at
    # t^{n+1/2}; 1 the acceleration at t^n (v + dt_avg a); 2 the displacement at t^{n+1} from x0
    if vad == 1:
        return vo + wp.float64(scale * curve_value(curves, cv, t_n) * ha)
    if vad == 2:
        if h1 > 0.0:
            return (x0 + wp.float64(scale * curve_value(curves, cv, t_new)) - xn) / wp.float64(h1)
        return vo
    return wp.float64(scale * curve_value(curves, cv, t_half))


@wp.func
def rotational_update(
    i: int,
    inr: float,
    me: wp.vec3,
    bc: int,
    fr: int,
    h0: float,
    h1: float,
    ha: float,
    mass_damping: float,
    spc_frames: wp.array(dtype=wp.mat33d),
    moment: wp.array(dtype=wp.vec3),
    omega: wp.array(dtype=wp.vec3),
    alpha: wp.array(dtype=wp.vec3),
    ext_work: wp.array(dtype=wp.float64),
    ext_pending: wp.array(dtype=wp.float64),
    damp_work: wp.array(dtype=wp.float64),
    damp_pending: wp.array(dtype=wp.float64),
    spc_moment: wp.array(dtype=wp.vec3),
    nn: int,
):
    # rotational degrees of freedom (shell and beam nodes): omega^{n+1/2} = omega^{n-1/2} + dt_avg M / I,
    # rotational SPCs (bits 3-5, in frame fr if >= 0), the work of nodal moments me and reactions
    wo = omega[i]
    mdm = -(mass_damping * inr) * wo
    wn = wo + (moment[i] + me + mdm) * (ha / inr)
    w_free = wn
    if fr >= 0:
        wn = wp.vec3(spc_in_frame(spc_frames[fr], wp.vec3d(wn), bc >> 3))
    else:
        for k in range(3):
            if (bc >> (k + 3)) & 1 != 0:
                wn[k] = 0.0
    dw_back = wo * (0.5 * h0)
    dw_ahead = wn * (0.5 * h1)
    mc = wp.vec3()
    al = wp.vec3()
    if ha > 0.0:
        mc = (wn - w_free) * (inr / ha)
        al = (wn - wo) * (1.0 / ha)
        if (bc & 56) != 0 and spc_moment.shape[0] == nn:
            spc_moment[i] = mc  # rotational SPC reaction (no prescribed rotations)
    ext_work[i] = ext_work[i] + wp.float64(wp.dot(me + mc, dw_back))
    ext_pending[i] = ext_pending[i] + wp.float64(wp.dot(me + mc, dw_ahead))
    if mass_damping != 0.0:
        damp_work[i] = damp_work[i] - wp.float64(wp.dot(mdm, dw_back))
        damp_pending[i] = damp_pending[i] - wp.float64(wp.dot(mdm, dw_ahead))
    omega[i] = wn
    alpha[i] = al


@wp.kernel
def node_update(
    mass: wp.array(dtype=float),
    bc_mask: wp.array(dtype=int),
    spc_frame: wp.array(dtype=int),
    spc_frames: wp.array(dtype=wp.mat33d),
    pm_index: wp.array(dtype=int),
    pm_curve: wp.array2d(dtype=int),
    pm_scale: wp.array2d(dtype=float),
    pm_vad: wp.array2d(dtype=int),
    x0: wp.array(dtype=wp.vec3d),
    gravity: wp.vec3,
    gravity_curve: int,
    mass_damping: float,
    wall_mask: wp.array(dtype=int),
    rw_penalty: int,
    walls: WallTable,
    wall_disp: wp.array(dtype=wp.vec3d),
    wall_vel: wp.array(dtype=wp.vec3d),
    load_index: wp.array(dtype=int),
    load_curve: wp.array2d(dtype=int),
    load_scale: wp.array2d(dtype=float),
    f_press: wp.array(dtype=wp.vec3),
    inertia: wp.array(dtype=float),
    rb_node_body: wp.array(dtype=int),
    rb_offset: wp.array(dtype=wp.vec3d),
    rb_com: wp.array(dtype=wp.vec3d),
    rb_quat: wp.array(dtype=wp.quatd),
    rb_omega: wp.array(dtype=wp.vec3d),
    curves: CurveTable,
    dt: wp.array(dtype=float),
    time: wp.array(dtype=wp.float64),
    f: wp.array(dtype=wp.vec3),
    moment: wp.array(dtype=wp.vec3),
    x: wp.array(dtype=wp.vec3d),
    v: wp.array(dtype=wp.vec3d),
    a: wp.array(dtype=wp.vec3),
    omega: wp.array(dtype=wp.vec3),
    alpha: wp.array(dtype=wp.vec3),
    f_contact: wp.array(dtype=wp.vec3),
    contact_work: wp.array(dtype=wp.float64),
    contact_pending: wp.array(dtype=wp.float64),
    ext_work: wp.array(dtype=wp.float64),
    ext_pending: wp.array(dtype=wp.float64),
    damp_work: wp.array(dtype=wp.float64),
    damp_pending: wp.array(dtype=wp.float64),
    wall_force: wp.array2d(dtype=wp.vec3),
    spc_force: wp.array(dtype=wp.vec3),
    spc_moment: wp.array(dtype=wp.vec3),
    status: wp.array(dtype=int),
):
    """v^{n+1/2} = v^{n-1/2} + (dt^{n-1/2} + dt^{n+1/2})/2 a^n, x^{n+1} = x^n + dt^{n+1/2} v^{n+1/2}."""
    i = wp.tid()
    m = mass[i]
    nw = wall_force.shape[0]
    h0 = dt[0]
    h1 = dt[1]
    ha = 0.5 * (h0 + h1)
    if rb_node_body.shape[0] == mass.shape[0]:
        bi = rb_node_body[i]
        if bi >= 0:
            # rigid-body node: placed by its body at t^{n+1} (kernels.rigid_body)
            xo = x[i]
            vo_r = v[i]
            x_new = rb_com[bi] + wp.quat_rotate(rb_quat[bi], rb_offset[i])
            vr = vo_r
            if h1 > 0.0:
                vr = (x_new - xo) / wp.float64(h1)
            if f_contact.shape[0] == mass.shape[0]:
                accumulate_contact_work(f_contact, contact_work, contact_pending, i, vo_r * wp.float64(0.5 * h0),
                                        vr * wp.float64(0.5 * h1))
            if rw_penalty != 0 and wall_mask[i] != 0:
                # RWPNAL > 0 (rw_penalty 1): the walls' penalty force on the node (kernels.rigid_wall,
                # this cycle's) is external work, as a wall's constraint force on any other node
                fw = wp.vec3()
                for w in range(nw):
                    fw = fw - wall_force[w, i]
                fwd = wp.vec3d(fw)
                ext_work[i] = ext_work[i] + ext_pending[i] + wp.dot(fwd, vo_r * wp.float64(0.5 * h0))
                ext_pending[i] = wp.dot(fwd, vr * wp.float64(0.5 * h1))
            if inertia.shape[0] == mass.shape[0]:
                omega[i] = wp.vec3(rb_omega[bi])
            if ha > 0.0:
                a[i] = wp.vec3(vr - vo_r) * (1.0 / ha)
            v[i] = vr
            x[i] = x_new
            return
    for w in range(nw):
        wall_force[w, i] = wp.vec3()
    if m <= 0.0:
        # a massless node: a tied slave node (its mass is its segment's, the tie places it:
        # kernels.constraints.tied_slave_motion) keeps only its own rotation
        if inertia.shape[0] == mass.shape[0]:
            if inertia[i] > 0.0:
                ext_work[i] = ext_work[i] + ext_pending[i]  # close the pending halves: only the rotation's follow
                ext_pending[i] = wp.float64(0.0)
                if mass_damping != 0.0:
                    damp_work[i] = damp_work[i] + damp_pending[i]
                    damp_pending[i] = wp.float64(0.0)
                rotational_update(i, inertia[i], wp.vec3(), bc_mask[i], int(-1), h0, h1, ha, mass_damping, spc_frames, moment,
                                  omega, alpha, ext_work, ext_pending, damp_work, damp_pending, spc_moment, mass.shape[0])
        return
    t_new = time[0]
    t_n = float(t_new) - h1
    t_half = float(t_new) - 0.5 * h1

    g = gravity
    if gravity_curve >= 0:
        g = gravity * curve_value(curves, gravity_curve, t_n)
    vo = v[i]
    fe = m * g
    me = wp.vec3()
    li = load_index[i]
    if li >= 0:
        # *LOAD_NODE: dof 0-2 forces, 3-5 moments, curves at t^n
        for k in range(6):
            cv = load_curve[li, k]
            if cv >= 0:
                val = load_scale[li, k] * curve_value(curves, cv, t_n)
                if k < 3:
                    fe[k] = fe[k] + val
                else:
                    me[k - 3] = me[k - 3] + val
    if f_press.shape[0] == mass.shape[0]:
        fe = fe + f_press[i]  # pressure loads (kernels/pressure.py)
    fd = -(mass_damping * m) * wp.vec3(vo)
    ft = f[i] + fe + fd
    vn = vo + wp.vec3d(ft * (ha / m))
    v_free = vn

    bc = bc_mask[i]
    fr = int(-1)
    if bc != 0 and spc_frame.shape[0] == mass.shape[0]:
        fr = spc_frame[i]
    if fr >= 0:  # *BOUNDARY_SPC with CID: the bits are local axes
        vn = spc_in_frame(spc_frames[fr], vn, bc)
    else:
        for k in range(3):
            if (bc >> k) & 1 != 0:
                vn[k] = wp.float64(0.0)
    if (bc & 7) != 0 and spc_force.shape[0] == mass.shape[0] and ha > 0.0:
        spc_force[i] = wp.vec3(vn - v_free) * (m / ha)  # SPC reaction: m (v_spc - v_free) / dt_avg
    p = pm_index[i]
    if p >= 0:
        for k in range(3):
            cv = pm_curve[p, k]
            if cv >= 0:
                vn[k] = prescribed_dof_velocity(pm_vad[p, k], pm_scale[p, k], curves, cv, vo[k], x0[i][k], x[i][k],
                                                t_n, t_half, float(t_new), ha, h1)
    xn = x[i]
    wm = wall_mask[i]
    for w in range(nw):
        if (wm >> w) & 1 != 0:
            # the wall at t^{n+1} (moving walls: displacement u^n + dt v^{n-1/2})
            vwall = wall_vel[w]
            origin = walls.point[w] + wall_disp[w] + vwall * wp.float64(h1)
            vw = wall_constrained_velocity(walls, w, origin, vwall, xn, vn, h1)
            if ha > 0.0:
                wall_force[w, i] = -wp.vec3(vw - vn) * (m / ha)  # force on the wall
            vn = vw

    acc = wp.vec3()
    fc = wp.vec3()
    if ha > 0.0:
        acc = wp.vec3(vn - vo) * (1.0 / ha)
        fc = wp.vec3(vn - v_free) * (m / ha)  # constraint (SPC, prescribed, wall) force
    # trapezoidal work up to t^n: W^n = W^{n-1} + (f^{n-1} + f^n)/2 . (x^n - x^{n-1}), with
    # f^{n-1}/2 . (x^n - x^{n-1}) kept from the last cycle (the pending half)
    dx_back = vo * wp.float64(0.5 * h0)
    dx_ahead = vn * wp.float64(0.5 * h1)
    fx = wp.vec3d(fe + fc)
    fdd = wp.vec3d(fd)
    if f_contact.shape[0] == mass.shape[0]:
        accumulate_contact_work(f_contact, contact_work, contact_pending, i, dx_back, dx_ahead)
    ext_work[i] = ext_work[i] + ext_pending[i] + wp.dot(fx, dx_back)
    ext_pending[i] = wp.dot(fx, dx_ahead)
    if mass_damping != 0.0:  # without damping both stay 0: their 32 bytes per node are not moved
        damp_work[i] = damp_work[i] + damp_pending[i] - wp.dot(fdd, dx_back)
        damp_pending[i] = -wp.dot(fdd, dx_ahead)
    inr = float(0.0)
    if inertia.shape[0] == mass.shape[0]:
        inr = inertia[i]
    if inr > 0.0:
        rotational_update(i, inr, me, bc, fr, h0, h1, ha, mass_damping, spc_frames, moment, omega, alpha, ext_work, ext_pending,
                          damp_work, damp_pending, spc_moment, mass.shape[0])
    a[i] = acc
    v[i] = vn
    x[i] = xn + vn * wp.float64(h1)
    if not (wp.isfinite(vn[0]) and wp.isfinite(vn[1]) and wp.isfinite(vn[2])):
        wp.atomic_max(status, 0, i + 1)
