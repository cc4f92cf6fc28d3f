"""2-node corotational Timoshenko beam with cross-section integration (Hughes-Liu style).

One integration station at mid-length (reduced integration, no shear locking); the section is
integrated at points (y, z, w) built on the host per section shape (rectangle, box, solid circle,
tube). Axial stress and the transverse shear stresses at each point follow a J2 return with the
beam's E and G; torsion is elastic, T = G J theta'. The section frame (e1 along the axis, e2 from
the orientation vector or third node) is carried by the mean nodal rotation each cycle. Strain
rates are taken on the mid-step geometry x^{n-1/2} = x^n - dt/2 v, forces on the frame at x^n.
Reference: LS-DYNA Theory Manual, Hughes-Liu and Belytschko-Schwer beams.

Three launches, so that the section points run in parallel (a thread per beam looping over its
48-72 points left a truck's 12k beams at one block per SM, bound by latency):
beam_section_kinematics (per beam: frame, generalized strain rates, dt) -> beam_section_stress
(per section point: the J2 return) -> beam_resultant_forces (per beam: N, V, M, T over its points in
a fixed order, nodal forces and moments).
"""
import warp as wp

from .common import BIG_DT, CurveTable, vec6, vec8
from .materials import (
    LAW_PIECEWISE_LINEAR_PLASTICITY,
    LAW_PLASTIC_KINEMATIC,
    LAW_RIGID,
    P_E,
    P_FAIL,
    P_NU,
    P_RHO,
    MaterialTable,
    flow_stress,
    hardening_modulus,
    shear_modulus,
    yield_stress,
)

wp.set_module_options({"enable_backward": False})

BEAM_BLOCK = 32  # lanes of beam_resultant_forces' block per beam (48-72 section points: 2-3 each)

BEAM_CPU_POINTS = 64  # section points per thread of beam_section_stress on the CPU (1 on a GPU)


@wp.func
def beam_point_return(
    s: wp.vec3,
    de: wp.vec3,
    eps_p: float,
    law: int,
    m: int,
    mats: MaterialTable,
    curves: CurveTable,
    h: float,
    back: wp.array(dtype=wp.vec3),
    p: int,
):
    # (sigma_xx, tau_xy, tau_xz) += (E, G, G) de; yield on q = sqrt(xi^2 + 3 xi_tau^2) of the stress
    # relative to the back stress (MAT_003: back[p], 0 for MAT_024), radial return with the
    # stiffness seen along xi, E_eff = (E xi^2 + 9 G xi_tau^2) / q^2, the back stress moving by
    # H_kin dp xi / q; the strain-rate factor of the axial strain with its incompressible lateral
    # contraction and the shears (equivalent rate sqrt(de_xx^2 + (g_xy^2 + g_xz^2) / 3) / dt)
    E = mats.params[m, P_E]
    G = shear_modulus(E, mats.params[m, P_NU])
    tr = wp.vec3(s[0] + E * de[0], s[1] + G * de[1], s[2] + G * de[2])
    kinematic = law == LAW_PLASTIC_KINEMATIC
    if law != LAW_PIECEWISE_LINEAR_PLASTICITY and not kinematic:
        return tr, eps_p
    xi = tr
    if kinematic:
        xi = tr - back[p]
    t2 = xi[1] * xi[1] + xi[2] * xi[2]
    q = wp.sqrt(xi[0] * xi[0] + 3.0 * t2)
    fs = flow_stress(mats, curves, m, vec6(de[0], -0.5 * de[0], -0.5 * de[0], 0.5 * de[1], 0.0, 0.5 * de[2]), h)
    sy = yield_stress(fs, curves, eps_p)
    if q <= sy or q <= 0.0:
        return tr, eps_p
    eeff = (E * xi[0] * xi[0] + 9.0 * G * t2) / (q * q)
    dp = float(0.0)
    for _it in range(20):
        r = q - (eeff + fs.kin) * dp - yield_stress(fs, curves, eps_p + dp)
        hm = hardening_modulus(fs, curves, eps_p + dp)
        dp = wp.max(dp + r / (eeff + fs.kin + hm), 0.0)
        if wp.abs(r) <= 1.0e-6 * sy:
            break
    if kinematic:
        back[p] = back[p] + xi * (fs.kin * dp / q)
    return tr - xi * wp.min(eeff * dp / q, 1.0), eps_p + dp


@wp.struct
class BeamSections:
    """The beam kernels' view of a Model's beams and their parts' sections (one row per beam, per
    part, per section point)."""

    nodes: wp.array2d(dtype=int)  # (beams, 2)
    part: wp.array(dtype=int)
    sp_offset: wp.array(dtype=int)  # first section-point row of each beam
    sp_beam: wp.array(dtype=int)  # the beam of each section-point row
    rho_scale: wp.array(dtype=float)  # density factor from mass scaling (1 = none)
    part_mat: wp.array(dtype=int)
    part_sp_start: wp.array(dtype=int)  # first row of the part's points in sec_y / sec_z / sec_w
    part_sp_count: wp.array(dtype=int)
    part_torsion_j: wp.array(dtype=float)
    part_shear_factor: wp.array(dtype=float)
    sec_y: wp.array(dtype=float)
    sec_z: wp.array(dtype=float)
    sec_w: wp.array(dtype=float)


@wp.func
def beam_is_active(b: BeamSections, mats: MaterialTable, bm_failed: wp.array(dtype=int), e: int):
    # failed beams and rigid parts carry no element forces
    return bm_failed[e] == 0 and mats.law[b.part_mat[b.part[e]]] != LAW_RIGID


@wp.func
def beam_axis(b: BeamSections, x: wp.array(dtype=wp.vec3d), e: int):
    # current axis n1 -> n2 in float32 (relative positions)
    return wp.vec3(x[b.nodes[e, 1]] - x[b.nodes[e, 0]])


@wp.kernel
def beam_section_kinematics(
    b: BeamSections,
    mats: MaterialTable,
    x: wp.array(dtype=wp.vec3d),
    v: wp.array(dtype=wp.vec3d),
    omega: wp.array(dtype=wp.vec3),
    dt: wp.array(dtype=float),
    dt_offset: int,
    bm_failed: wp.array(dtype=int),
    # outputs
    bm_e2: wp.array(dtype=wp.vec3),
    rates: wp.array(dtype=vec6),
    mid_length: wp.array(dtype=float),
    elem_dt: wp.array(dtype=float),
):
    """Section frame at x^n (e2 carried by the mean nodal rotation), the generalized strain rates
    (eps0, kappa_y, kappa_z, gamma_xy, gamma_xz, twist) and the length on the mid-step geometry;
    dt = L / sqrt(E / rho)."""
    e = wp.tid()
    if not beam_is_active(b, mats, bm_failed, e):
        elem_dt[dt_offset + e] = BIG_DT
        return
    h = dt[1]
    n1 = b.nodes[e, 0]
    n2 = b.nodes[e, 1]
    m = b.part_mat[b.part[e]]
    d = beam_axis(b, x, e)
    L = wp.length(d)
    e1 = d / L
    w1 = omega[n1]
    w2 = omega[n2]
    wbar = 0.5 * (w1 + w2)
    # carry the section axis with the mean rotation, then make it normal to the current axis
    e2o = bm_e2[e]
    e2r = e2o + h * wp.cross(wbar, e2o)
    bm_e2[e] = wp.normalize(e2r - wp.dot(e2r, e1) * e1)
    dv = wp.vec3(v[n2] - v[n1])
    dw = w2 - w1
    if h <= 0.0:
        dv = wp.vec3()
        dw = wp.vec3()
        wbar = wp.vec3()
    # the mid-step geometry x^{n-1/2} = x^n - dt/2 v^{n-1/2} (the strain increment's own
    # configuration, as the shells and solids)
    dm = d - (0.5 * h) * dv
    Lm = wp.length(dm)
    mid_length[e] = Lm
    e1m = dm / Lm
    e2m = wp.normalize(e2r - wp.dot(e2r, e1m) * e1m)
    e3m = wp.cross(e1m, e2m)
    rates[e] = vec6(
        wp.dot(dv, e1m) / Lm,
        wp.dot(dw, e2m) / Lm,
        wp.dot(dw, e3m) / Lm,
        wp.dot(dv, e2m) / Lm - wp.dot(wbar, e3m),
        wp.dot(dv, e3m) / Lm + wp.dot(wbar, e2m),
        wp.dot(dw, e1m) / Lm,
    )
    # axial wave: dt = L / sqrt(E / rho) (rotational inertia is scaled on the host not to govern)
    elem_dt[dt_offset + e] = L / wp.sqrt(mats.params[m, P_E] / (mats.params[m, P_RHO] * b.rho_scale[e]))


@wp.func
def beam_point_stress(
    b: BeamSections,
    mats: MaterialTable,
    curves: CurveTable,
    h: float,
    r: vec6,
    kappa: float,
    m: int,
    row: int,
    p: int,
    bm_stress: wp.array(dtype=wp.vec3),
    bm_eps_p: wp.array(dtype=float),
    bm_back: wp.array(dtype=wp.vec3),
    point_work: wp.array(dtype=float),
):
    # section point p (row of the part's section): de = (eps0 + z kappa_y - y kappa_z, k gamma_xy,
    # k gamma_xz) dt, J2 return; its work per unit length with the unscaled shear rates (the
    # resultants use V = int tau)
    y = b.sec_y[row]
    z = b.sec_z[row]
    wt = b.sec_w[row]
    de = wp.vec3((r[0] + z * r[1] - y * r[2]) * h, kappa * r[3] * h, kappa * r[4] * h)
    so = bm_stress[p]
    sn, ep = beam_point_return(so, de, bm_eps_p[p], mats.law[m], m, mats, curves, h, bm_back, p)
    bm_stress[p] = sn
    bm_eps_p[p] = ep
    point_work[p] = wt * 0.5 * ((so[0] + sn[0]) * de[0] + (so[1] + sn[1]) * r[3] * h + (so[2] + sn[2]) * r[4] * h)


@wp.kernel
def beam_section_stress(
    b: BeamSections,
    mats: MaterialTable,
    curves: CurveTable,
    dt: wp.array(dtype=float),
    bm_failed: wp.array(dtype=int),
    rates: wp.array(dtype=vec6),
    points_per_thread: int,
    # state
    bm_stress: wp.array(dtype=wp.vec3),
    bm_eps_p: wp.array(dtype=float),
    bm_back: wp.array(dtype=wp.vec3),  # MAT_003 back stress (one row unless the model has MAT_003 BETA < 1)
    # output
    point_work: wp.array(dtype=float),
):
    """The section points' J2 returns and works, points_per_thread consecutive rows per thread (1 on
    a GPU; on the CPU a beam's data is then read once for its run of points)."""
    t = wp.tid()
    h = dt[1]
    n = bm_stress.shape[0]
    e_cur = int(-1)
    active = bool(False)
    r = vec6()
    kappa = float(0.0)
    m = int(0)
    row0 = int(0)
    for q in range(points_per_thread):
        p = t * points_per_thread + q
        if p < n:
            e = b.sp_beam[p]
            if e != e_cur:
                e_cur = e
                active = beam_is_active(b, mats, bm_failed, e)
                part = b.part[e]
                m = b.part_mat[part]
                r = rates[e]
                kappa = b.part_shear_factor[part]
                row0 = b.part_sp_start[part] - b.sp_offset[e]
            if active:
                beam_point_stress(b, mats, curves, h, r, kappa, m, row0 + p, p, bm_stress, bm_eps_p, bm_back, point_work)


@wp.func
def beam_point_resultants(b: BeamSections, row: int, sn: wp.vec3, eps_p: float, work: float, fail: float):
    # one section point's share (section row `row`): (N, My, Mz, Vy, Vz) += w (sigma, z sigma,
    # -y sigma, tau_xy, tau_xz), its work, and 1 if it reached the failure strain
    y = b.sec_y[row]
    z = b.sec_z[row]
    wt = b.sec_w[row]
    failed = float(0.0)
    if fail > 0.0 and eps_p >= fail:
        failed = 1.0
    return vec8(wt * sn[0], wt * z * sn[0], -wt * y * sn[0], wt * sn[1], wt * sn[2], work, failed, 0.0)


@wp.kernel
def beam_resultant_forces(
    b: BeamSections,
    mats: MaterialTable,
    x: wp.array(dtype=wp.vec3d),
    dt: wp.array(dtype=float),
    rates: wp.array(dtype=vec6),
    mid_length: wp.array(dtype=float),
    bm_e2: wp.array(dtype=wp.vec3),
    bm_stress: wp.array(dtype=wp.vec3),
    bm_eps_p: wp.array(dtype=float),
    point_work: wp.array(dtype=float),
    # state
    bm_torque: wp.array(dtype=float),
    bm_ie: wp.array(dtype=wp.float64),
    bm_failed: wp.array(dtype=int),
    # outputs
    f: wp.array(dtype=wp.vec3),
    moment: wp.array(dtype=wp.vec3),
):
    """Section resultants N, V, M over the points, T = T + G J twist dt; nodal forces and moments
    from the power L (N eps0 + My kappa_y + Mz kappa_z + T twist + Vy gamma_xy + Vz gamma_xz).
    launch_tiled, a block per beam: lane j sums points j, j + block_dim, ... and a tile sum adds
    the lanes (a fixed order per block size; block_dim 1 on the CPU: the points in row order)."""
    e, lane = wp.tid()
    if not beam_is_active(b, mats, bm_failed, e):
        return
    h = dt[1]
    part = b.part[e]
    m = b.part_mat[part]
    s0 = b.part_sp_start[part]
    off = b.sp_offset[e]
    fail = mats.params[m, P_FAIL]
    acc = vec8()  # N, My, Mz, Vy, Vz, work, failed
    k = lane
    while k < b.part_sp_count[part]:
        acc += beam_point_resultants(b, s0 + k, bm_stress[off + k], bm_eps_p[off + k], point_work[off + k], fail)
        k += wp.block_dim()
    acc = wp.tile_sum(wp.tile(acc, preserve_type=True))[0]
    if lane != 0:
        return
    N = acc[0]
    My = acc[1]
    Mz = acc[2]
    Vy = acc[3]
    Vz = acc[4]
    dE = acc[5]
    failed = int(acc[6] > 0.0)
    twist = rates[e][5]
    G = shear_modulus(mats.params[m, P_E], mats.params[m, P_NU])
    T_old = bm_torque[e]
    T = T_old + G * b.part_torsion_j[part] * twist * h
    bm_torque[e] = T
    dE += 0.5 * (T_old + T) * twist * h

    d = beam_axis(b, x, e)
    L = wp.length(d)
    e1 = d / L
    e2 = bm_e2[e]
    e3 = wp.cross(e1, e2)
    f2 = N * e1 + Vy * e2 + Vz * e3
    mb = My * e2 + Mz * e3 + T * e1
    ms = (0.5 * L) * (Vz * e2 - Vy * e3)
    n1 = b.nodes[e, 0]
    n2 = b.nodes[e, 1]
    wp.atomic_add(f, n1, f2)
    wp.atomic_sub(f, n2, f2)
    wp.atomic_add(moment, n1, mb - ms)
    wp.atomic_sub(moment, n2, mb + ms)
    # on the mid-step length, as the strain rates
    bm_ie[e] = bm_ie[e] + wp.float64(mid_length[e] * dE)
    if failed != 0:
        bm_failed[e] = 1
