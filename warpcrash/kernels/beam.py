"""2-node corotational Timoshenko beam with cross-section integration (Hughes-Liu style).

One integration station at mid-length (reduced integration, no shear locking); the section is
integrated at points (y, z, w) built on the host per section shape (rectangle, box, solid circle,
tube). Axial stress and the transverse shear stresses at each point follow a J2 return with the
beam's E and G; torsion is elastic, T = G J theta'. The section frame (e1 along the axis, e2 from
the orientation vector or third node) is carried by the mean nodal rotation each cycle. Strain
rates are taken on the mid-step geometry x^{n-1/2} = x^n - dt/2 v, forces on the frame at x^n.
Reference: LS-DYNA Theory Manual, Hughes-Liu and Belytschko-Schwer beams.
"""
import warp as wp

from .common import BIG_DT, CurveTable
from .materials import (
    LAW_PIECEWISE_LINEAR_PLASTICITY,
    LAW_RIGID,
    P_E,
    P_ETAN,
    P_FAIL,
    P_NU,
    P_RHO,
    P_SIGY,
    MaterialTable,
    hardening_modulus,
    shear_modulus,
    yield_stress,
)

wp.set_module_options({"enable_backward": False})


@wp.func
def beam_point_return(
    s: wp.vec3,
    de: wp.vec3,
    eps_p: float,
    law: int,
    m: int,
    mats: MaterialTable,
    curves: CurveTable,
):
    # (sigma_xx, tau_xy, tau_xz) += (E, G, G) de; yield on q = sqrt(sigma^2 + 3 tau^2), radial return
    # with the stiffness seen along the stress direction, E_eff = (E sigma^2 + 9 G tau^2) / q^2
    E = mats.params[m, P_E]
    G = shear_modulus(E, mats.params[m, P_NU])
    tr = wp.vec3(s[0] + E * de[0], s[1] + G * de[1], s[2] + G * de[2])
    if law != LAW_PIECEWISE_LINEAR_PLASTICITY:
        return tr, eps_p
    t2 = tr[1] * tr[1] + tr[2] * tr[2]
    q = wp.sqrt(tr[0] * tr[0] + 3.0 * t2)
    sigy = mats.params[m, P_SIGY]
    etan = mats.params[m, P_ETAN]
    cv = mats.curve[m]
    sy = yield_stress(eps_p, sigy, E, etan, cv, curves)
    if q <= sy or q <= 0.0:
        return tr, eps_p
    eeff = (E * tr[0] * tr[0] + 9.0 * G * t2) / (q * q)
    dp = float(0.0)
    for _it in range(20):
        r = q - eeff * dp - yield_stress(eps_p + dp, sigy, E, etan, cv, curves)
        hm = hardening_modulus(eps_p + dp, E, etan, cv, curves)
        dp = wp.max(dp + r / (eeff + hm), 0.0)
        if wp.abs(r) <= 1.0e-6 * sy:
            break
    sc = wp.max(1.0 - eeff * dp / q, 0.0)
    return tr * sc, eps_p + dp


@wp.kernel
def beam_forces(
    bm_nodes: wp.array2d(dtype=int),
    bm_part: wp.array(dtype=int),
    bm_sp_offset: wp.array(dtype=int),
    part_mat: wp.array(dtype=int),
    part_sp_start: wp.array(dtype=int),
    part_sp_count: wp.array(dtype=int),
    part_torsion_j: wp.array(dtype=float),
    part_shear_factor: wp.array(dtype=float),
    sec_y: wp.array(dtype=float),
    sec_z: wp.array(dtype=float),
    sec_w: wp.array(dtype=float),
    mats: MaterialTable,
    curves: CurveTable,
    x: wp.array(dtype=wp.vec3d),
    v: wp.array(dtype=wp.vec3d),
    omega: wp.array(dtype=wp.vec3),
    dt: wp.array(dtype=float),
    dt_offset: int,
    # state
    bm_e2: wp.array(dtype=wp.vec3),
    bm_stress: wp.array(dtype=wp.vec3),
    bm_eps_p: wp.array(dtype=float),
    bm_torque: wp.array(dtype=float),
    bm_ie: wp.array(dtype=wp.float64),
    bm_failed: wp.array(dtype=int),
    # outputs
    f: wp.array(dtype=wp.vec3),
    moment: wp.array(dtype=wp.vec3),
    elem_dt: wp.array(dtype=float),
):
    """Section resultants N, V, M, T at x^n from v^{n-1/2}, omega^{n-1/2}; nodal forces and moments."""
    e = wp.tid()
    if bm_failed[e] != 0:
        elem_dt[dt_offset + e] = BIG_DT
        return
    h = dt[1]
    n1 = bm_nodes[e, 0]
    n2 = bm_nodes[e, 1]
    part = bm_part[e]
    m = part_mat[part]
    law = mats.law[m]
    if law == LAW_RIGID:  # rigid part: no element forces, no time step limit
        elem_dt[dt_offset + e] = BIG_DT
        return
    E = mats.params[m, P_E]
    G = shear_modulus(E, mats.params[m, P_NU])
    rho = mats.params[m, P_RHO]
    d = wp.vec3(x[n2] - x[n1])
    L = wp.length(d)
    e1 = d / L
    w1 = omega[n1]
    w2 = omega[n2]
    wbar = 0.5 * (w1 + w2)
    # carry the section axis with the mean rotation, then make it normal to the current axis
    e2o = bm_e2[e]
    e2r = e2o + h * wp.cross(wbar, e2o)
    e2 = wp.normalize(e2r - wp.dot(e2r, e1) * e1)
    e3 = wp.cross(e1, e2)
    bm_e2[e] = e2
    dv = wp.vec3(v[n2] - v[n1])
    dw = w2 - w1
    if h <= 0.0:
        dv = wp.vec3()
        dw = wp.vec3()
        wbar = wp.vec3()
    # generalized strain rates on the mid-step geometry x^{n-1/2} = x^n - dt/2 v (the increment's
    # own configuration, as the shells and solids)
    dm = d - (0.5 * h) * dv
    Lm = wp.length(dm)
    e1m = dm / Lm
    e2m = wp.normalize(e2r - wp.dot(e2r, e1m) * e1m)
    e3m = wp.cross(e1m, e2m)
    eps0 = wp.dot(dv, e1m) / Lm
    kap_y = wp.dot(dw, e2m) / Lm
    kap_z = wp.dot(dw, e3m) / Lm
    twist = wp.dot(dw, e1m) / Lm
    g_xy = wp.dot(dv, e2m) / Lm - wp.dot(wbar, e3m)
    g_xz = wp.dot(dv, e3m) / Lm + wp.dot(wbar, e2m)
    kappa = part_shear_factor[part]

    s0 = part_sp_start[part]
    ns = part_sp_count[part]
    off = bm_sp_offset[e]
    N = float(0.0)
    My = float(0.0)
    Mz = float(0.0)
    Vy = float(0.0)
    Vz = float(0.0)
    dE = float(0.0)
    fail = mats.params[m, P_FAIL]
    failed = int(0)
    for k in range(ns):
        y = sec_y[s0 + k]
        z = sec_z[s0 + k]
        wt = sec_w[s0 + k]
        de = wp.vec3((eps0 + z * kap_y - y * kap_z) * h, kappa * g_xy * h, kappa * g_xz * h)
        so = bm_stress[off + k]
        sn, ep = beam_point_return(so, de, bm_eps_p[off + k], law, m, mats, curves)
        bm_stress[off + k] = sn
        bm_eps_p[off + k] = ep
        if fail > 0.0 and ep >= fail:
            failed = 1
        N += wt * sn[0]
        My += wt * z * sn[0]
        Mz -= wt * y * sn[0]
        Vy += wt * sn[1]
        Vz += wt * sn[2]
        # work per unit length with the unscaled shear rates (forces below use V = int tau)
        dE += wt * 0.5 * ((so[0] + sn[0]) * de[0] + (so[1] + sn[1]) * g_xy * h + (so[2] + sn[2]) * g_xz * h)
    T_old = bm_torque[e]
    T = T_old + G * part_torsion_j[part] * twist * h
    bm_torque[e] = T
    dE += 0.5 * (T_old + T) * twist * h

    # internal forces from the power L (N eps0 + My kap_y + Mz kap_z + T twist + Vy g_xy + Vz g_xz)
    f2 = N * e1 + Vy * e2 + Vz * e3
    mb = My * e2 + Mz * e3 + T * e1
    ms = (0.5 * L) * (Vz * e2 - Vy * e3)
    wp.atomic_add(f, n1, f2)
    wp.atomic_sub(f, n2, f2)
    wp.atomic_add(moment, n1, mb - ms)
    wp.atomic_sub(moment, n2, mb + ms)
    bm_ie[e] = bm_ie[e] + wp.float64(Lm * dE)
    if failed != 0:
        bm_failed[e] = 1
    # axial wave: dt = L / sqrt(E / rho) (rotational inertia is scaled on the host not to govern)
    elem_dt[dt_offset + e] = L / wp.sqrt(E / rho)
