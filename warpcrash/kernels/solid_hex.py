"""8-node hexahedron, one-point integration with Flanagan-Belytschko hourglass control.

Reference: Flanagan & Belytschko (1981), "A uniform strain hexahedron and quadrilateral with
orthogonal hourglass control", IJNME 17; LS-DYNA Theory Manual, solid ELFORM 1.
Node order as LS-DYNA: 1-4 bottom face, 5-8 top face. Degenerate hexes (wedge n4=n3, n8=n7;
tetrahedron n4=n3, n5=n6=n7=n8) use the same integration.
"""
import warp as wp

from .common import BIG_DT, CurveTable, mat34, mat83, vec6, vec8, voigt_double_dot
from .materials import (
    MaterialTable,
    LAW_CRUSHABLE_FOAM,
    LAW_RIGID,
    P_DAMP,
    P_E,
    P_NU,
    P_RHO,
    dilatational_wave_speed,
    lame_lambda,
    jaumann_rotation,
    material_stress_update,
    shear_modulus,
)

wp.set_module_options({"enable_backward": False})

XI = wp.constant(vec8(-1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0, -1.0))
ETA = wp.constant(vec8(-1.0, -1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0))
ZETA = wp.constant(vec8(-1.0, -1.0, -1.0, -1.0, 1.0, 1.0, 1.0, 1.0))
GAUSS = wp.constant(0.5773502691896258)

# hourglass types (LS-DYNA IHQ): 1-3 viscous, 4-5 stiffness
HG_VISCOUS_MAX = wp.constant(3)


@wp.func
def hourglass_base(a: int, alpha: int):
    # Flanagan-Belytschko base vectors Gamma: (eta zeta, xi zeta, xi eta, xi eta zeta) at node a
    if alpha == 0:
        return ETA[a] * ZETA[a]
    if alpha == 1:
        return XI[a] * ZETA[a]
    if alpha == 2:
        return XI[a] * ETA[a]
    return XI[a] * ETA[a] * ZETA[a]


@wp.func
def hex_mean_gradient(P: mat83):
    # B_a = (1/V) int dN_a/dx dV and V, exact by 2x2x2 Gauss (integrand is polynomial);
    # also returns the smallest Jacobian determinant (inversion check)
    B = mat83()
    V = float(0.0)
    det_min = float(1.0e30)
    for g in range(8):
        gx = XI[g] * GAUSS
        gy = ETA[g] * GAUSS
        gz = ZETA[g] * GAUSS
        c0 = wp.vec3()
        c1 = wp.vec3()
        c2 = wp.vec3()
        for a in range(8):
            dx = 0.125 * XI[a] * (1.0 + ETA[a] * gy) * (1.0 + ZETA[a] * gz)
            dy = 0.125 * ETA[a] * (1.0 + XI[a] * gx) * (1.0 + ZETA[a] * gz)
            dz = 0.125 * ZETA[a] * (1.0 + XI[a] * gx) * (1.0 + ETA[a] * gy)
            p = wp.vec3(P[a, 0], P[a, 1], P[a, 2])
            c0 += p * dx
            c1 += p * dy
            c2 += p * dz
        r0 = wp.cross(c1, c2)
        r1 = wp.cross(c2, c0)
        r2 = wp.cross(c0, c1)
        det = wp.dot(c0, r0)
        det_min = wp.min(det_min, det)
        V += det
        for a in range(8):
            dx = 0.125 * XI[a] * (1.0 + ETA[a] * gy) * (1.0 + ZETA[a] * gz)
            dy = 0.125 * ETA[a] * (1.0 + XI[a] * gx) * (1.0 + ZETA[a] * gz)
            dz = 0.125 * ZETA[a] * (1.0 + XI[a] * gx) * (1.0 + ETA[a] * gy)
            b = r0 * dx + r1 * dy + r2 * dz
            B[a, 0] += b[0]
            B[a, 1] += b[1]
            B[a, 2] += b[2]
    if V > 0.0:
        B = B * (1.0 / V)
    return B, V, det_min


@wp.func
def quad_area(P: mat83, i: int, j: int, k: int, l: int):
    d1 = wp.vec3(P[k, 0] - P[i, 0], P[k, 1] - P[i, 1], P[k, 2] - P[i, 2])
    d2 = wp.vec3(P[l, 0] - P[j, 0], P[l, 1] - P[j, 1], P[l, 2] - P[j, 2])
    return 0.5 * wp.length(wp.cross(d1, d2))


@wp.func
def hex_characteristic_length(P: mat83, V: float):
    # LS-DYNA solid ELFORM 1: L = V / A_max (largest face)
    a = quad_area(P, 0, 1, 2, 3)
    a = wp.max(a, quad_area(P, 4, 5, 6, 7))
    a = wp.max(a, quad_area(P, 0, 1, 5, 4))
    a = wp.max(a, quad_area(P, 1, 2, 6, 5))
    a = wp.max(a, quad_area(P, 2, 3, 7, 6))
    a = wp.max(a, quad_area(P, 3, 0, 4, 7))
    return V / wp.max(a, 1.0e-30)


@wp.func
def bulk_viscosity_pressure(rho: float, L: float, c: float, trD: float, q1: float, q2: float):
    # q = rho L (Q1 L trD^2 - Q2 c trD) in compression (LS-DYNA *CONTROL_BULK_VISCOSITY)
    if trD >= 0.0:
        return 0.0
    return rho * L * (q1 * L * trD * trD - q2 * c * trD)


@wp.func
def solid_stable_dt(L: float, c: float, trD: float, q1: float, q2: float):
    # dt = L / (Q + sqrt(Q^2 + c^2)), Q = Q2 c + Q1 L |trD| in compression (LS-DYNA theory manual),
    # Q = Q2 c otherwise (LS-DYNA: 0): the step continuous in trD. LS-DYNA's drops by 6% as an element
    # starts to compress; at rest the sign of a rate of float32 rounding then set the step, differently
    # in two runs whose atomic sums round differently (the truck's GPU runs parted by 2e-4 of their
    # energy; after a 1e-9 mm nudge of its nodes 4.5e-4 on the CPU, 3e-8 with this step)
    Q = q2 * c
    if trD < 0.0:
        Q = q2 * c + q1 * L * wp.abs(trD)
    return L / (Q + wp.sqrt(Q * Q + c * c))


@wp.kernel
def hex_setup(
    hex_nodes: wp.array2d(dtype=int),
    hex_part: wp.array(dtype=int),
    part_mat: wp.array(dtype=int),
    mats: MaterialTable,
    x: wp.array(dtype=wp.vec3d),
    bulk_q2: float,
    vol: wp.array(dtype=float),
    det_min: wp.array(dtype=float),
    dt_elem: wp.array(dtype=float),
):
    """Volume [mm^3], smallest Jacobian determinant and stable dt [ms] of each hex at rest (model
    setup: the step mass scaling aims at)."""
    e = wp.tid()
    x0 = x[hex_nodes[e, 0]]
    P = mat83()
    for a in range(8):
        p = wp.vec3(x[hex_nodes[e, a]] - x0)
        P[a, 0] = p[0]
        P[a, 1] = p[1]
        P[a, 2] = p[2]
    B, V, dm = hex_mean_gradient(P)
    vol[e] = V
    det_min[e] = dm
    m = part_mat[hex_part[e]]
    c = dilatational_wave_speed(mats.params[m, P_E], mats.params[m, P_NU], mats.params[m, P_RHO])
    dt_elem[e] = solid_stable_dt(hex_characteristic_length(P, V), c, 0.0, 0.0, bulk_q2)


@wp.kernel
def hex_internal_forces(
    hex_nodes: wp.array2d(dtype=int),
    hex_part: wp.array(dtype=int),
    hex_vol0: wp.array(dtype=float),
    hex_rho_scale: wp.array(dtype=float),
    part_mat: wp.array(dtype=int),
    part_hg_type: wp.array(dtype=int),
    part_hg_coef: wp.array(dtype=float),
    mats: MaterialTable,
    curves: CurveTable,
    bulk_q1: float,
    bulk_q2: float,
    x: wp.array(dtype=wp.vec3d),
    v: wp.array(dtype=wp.vec3d),
    dt: wp.array(dtype=float),
    dt_offset: int,
    # state (in/out)
    stress: wp.array(dtype=vec6),
    eps_p: wp.array(dtype=float),
    back: wp.array(dtype=vec6),  # MAT_003 back stress (one row unless the model has MAT_003 BETA < 1)
    hg_stress: wp.array(dtype=mat34),
    visc_stress: wp.array(dtype=vec6),
    ie: wp.array(dtype=wp.float64),
    hge: wp.array(dtype=wp.float64),
    failed: wp.array(dtype=int),
    # outputs
    f: wp.array(dtype=wp.vec3),
    elem_dt: wp.array(dtype=float),
    status: wp.array(dtype=int),
):
    """Stress update at x^{n-1/2} with v^{n-1/2} (Jaumann), internal + hourglass forces at x^n."""
    e = wp.tid()
    if failed[e] != 0:
        elem_dt[dt_offset + e] = BIG_DT
        return
    h = dt[1]  # step x^{n-1} -> x^n
    part = hex_part[e]
    m = part_mat[part]
    law = mats.law[m]
    if law == LAW_RIGID:  # rigid part: no element forces, no time step limit
        elem_dt[dt_offset + e] = BIG_DT
        return
    rho = mats.params[m, P_RHO] * hex_rho_scale[e]  # mass scaling raises the density
    E = mats.params[m, P_E]
    nu = mats.params[m, P_NU]

    # element-local float32 frame: positions relative to node 1, velocities relative to the
    # element's mean velocity (exact Galilean invariance in float32 for fast-moving structures)
    x0 = x[hex_nodes[e, 0]]
    vm = wp.vec3d()
    for a in range(8):
        vm += v[hex_nodes[e, a]]
    vm = vm * wp.float64(0.125)
    P = mat83()
    Pm = mat83()
    U = mat83()
    for a in range(8):
        n = hex_nodes[e, a]
        p = wp.vec3(x[n] - x0)
        u = wp.vec3(v[n] - vm)
        pm = p - (0.5 * h) * u  # a common translation does not change the gradient
        for i in range(3):
            P[a, i] = p[i]
            Pm[a, i] = pm[i]
            U[a, i] = u[i]

    # velocity gradient at the mid-step configuration
    Bm, Vm, dmm = hex_mean_gradient(Pm)
    Lg = wp.mat33()
    for a in range(8):
        for i in range(3):
            for j in range(3):
                Lg[i, j] = Lg[i, j] + U[a, i] * Bm[a, j]
    if h <= 0.0:
        # first cycle: no step x^{n-1} -> x^n yet, so no rate (v0 is not v^{-1/2})
        Lg = wp.mat33()
        U = mat83()
    D = 0.5 * (Lg + wp.transpose(Lg))
    W = 0.5 * (Lg - wp.transpose(Lg))
    de = vec6(D[0, 0] * h, D[1, 1] * h, D[2, 2] * h, D[0, 1] * h, D[1, 2] * h, D[2, 0] * h)

    s_old = stress[e]
    s_rot = jaumann_rotation(s_old, W, h)  # objective rotation of the old stress

    B, V, dmin = hex_mean_gradient(P)
    if dmin <= 0.0 or V <= 0.0:
        wp.atomic_max(status, 1, e + 1)  # negative volume: the run stops and names this element
    vol0 = hex_vol0[e]
    s_new, ep_new, fail_now = material_stress_update(
        law, m, mats, s_rot, de, eps_p[e], V / vol0, curves, h, W, back, e
    )

    c = dilatational_wave_speed(E, nu, rho)
    Lc = hex_characteristic_length(P, V)
    trD = D[0, 0] + D[1, 1] + D[2, 2]
    q = bulk_viscosity_pressure(rho, Lc, c, trD, bulk_q1, bulk_q2)
    s_force = vec6(s_new[0] - q, s_new[1] - q, s_new[2] - q, s_new[3], s_new[4], s_new[5])
    if law == LAW_CRUSHABLE_FOAM:
        # foam viscous damping: sigma_v = DAMP rho c L D
        cd = mats.params[m, P_DAMP] * rho * c * Lc
        s_force = s_force + cd * vec6(D[0, 0], D[1, 1], D[2, 2], D[0, 1], D[1, 2], D[2, 0])

    # internal energy increment, trapezoidal like the leapfrog kinetic energy:
    # V^{n-1/2} (sigma_old + sigma_new)/2 : de + V^{n-1/2} (visc_old + visc_new)/2 : de, on the
    # mid-step volume of de (V^n there overcounts a prestressed element by sigma:de dV/2 each cycle)
    dvisc = s_force - s_new
    dIE = Vm * 0.5 * (voigt_double_dot(s_old + s_new, de) + voigt_double_dot(visc_stress[e] + dvisc, de))
    visc_stress[e] = dvisc

    # hourglass: gamma_a = Gamma_a - (Gamma . x_i) B_ai; rates qd_i = sum_a v_ai gamma_a
    hg_type = part_hg_type[part]
    qm = part_hg_coef[part]
    lam = lame_lambda(E, nu)
    mu = shear_modulus(E, nu)
    bb = float(0.0)
    for a in range(8):
        bb += B[a, 0] * B[a, 0] + B[a, 1] * B[a, 1] + B[a, 2] * B[a, 2]
    c_visc = qm * rho * c * wp.pow(V, 2.0 / 3.0) / 4.0
    c_stiff = qm * (lam + 2.0 * mu) * V * bb / 12.0
    # projections Gamma^alpha . x_i of the current coordinates, (3 x 4)
    GX = mat34()
    for al in range(4):
        for a in range(8):
            ga = hourglass_base(a, al)
            for i in range(3):
                GX[i, al] = GX[i, al] + ga * P[a, i]
    Hs = hg_stress[e]
    Qt = mat34()
    dHG = float(0.0)
    for al in range(4):
        qd = wp.vec3()
        for a in range(8):
            gam = hourglass_base(a, al) - (GX[0, al] * B[a, 0] + GX[1, al] * B[a, 1] + GX[2, al] * B[a, 2])
            qd += wp.vec3(U[a, 0], U[a, 1], U[a, 2]) * gam
        for i in range(3):
            if hg_type > HG_VISCOUS_MAX:
                # stiffness form: Q += c_s qdot dt; work (Q_old + Q_new)/2 . qdot dt
                q_old = Hs[i, al]
                Hs[i, al] = q_old + c_stiff * qd[i] * h
                Qt[i, al] = Hs[i, al]
                dHG += 0.5 * (q_old + Hs[i, al]) * qd[i] * h
            else:
                # viscous form: Q = c_v qdot; Hs keeps last cycle's Q for the trapezoidal work
                Qt[i, al] = c_visc * qd[i]
                dHG += 0.5 * (Hs[i, al] + Qt[i, al]) * qd[i] * h
                Hs[i, al] = Qt[i, al]

    # nodal forces f_a = -V sigma . B_a - sum_alpha Q^alpha gamma_a^alpha
    for a in range(8):
        sx = -V * (s_force[0] * B[a, 0] + s_force[3] * B[a, 1] + s_force[5] * B[a, 2])
        sy = -V * (s_force[3] * B[a, 0] + s_force[1] * B[a, 1] + s_force[4] * B[a, 2])
        sz = -V * (s_force[5] * B[a, 0] + s_force[4] * B[a, 1] + s_force[2] * B[a, 2])
        fa = wp.vec3(sx, sy, sz)
        for al in range(4):
            gam = hourglass_base(a, al) - (GX[0, al] * B[a, 0] + GX[1, al] * B[a, 1] + GX[2, al] * B[a, 2])
            fa -= wp.vec3(Qt[0, al], Qt[1, al], Qt[2, al]) * gam
        wp.atomic_add(f, hex_nodes[e, a], fa)

    stress[e] = s_new
    eps_p[e] = ep_new
    hg_stress[e] = Hs
    ie[e] = ie[e] + wp.float64(dIE)
    hge[e] = hge[e] + wp.float64(dHG)
    if fail_now != 0:
        failed[e] = 1
    elem_dt[dt_offset + e] = solid_stable_dt(Lc, c, trD, bulk_q1, bulk_q2)
