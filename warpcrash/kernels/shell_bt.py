"""4-node Belytschko-Tsay shell (one in-plane point, NIP points through the thickness).

References: Belytschko, Lin & Tsay (1984) CMAME 42; LS-DYNA Theory Manual, shell ELFORM 2.
Corotational frame from the current geometry (e3 from the diagonals, e1 along side 1-2), stresses
kept in that frame (objective). Warping correction: nodal velocities are projected from the
nodes to the element's mean plane (offsets z_a along e3) with the element's own tilt rate
(omega_x = dvz/dy, omega_y = -dvz/dx from the one-point gradients), which keeps rigid rotations
of warped elements strain-free; its transpose returns the in-plane forces' offsets as z forces,
so the correction is power-consistent and does not touch the rotational DOFs (carried by the
nodal rotations it coupled a tensioned plate's w mode to them: tests/test_prestress_energy.py).
Triangles are degenerate quads (n3 = n4) without hourglass control.

Three stages, shared as funcs: shell_kinematics (rates, hourglass, dt) -> shell_point_stress (per
integration point) -> shell_element_update (resultants, nodal forces). shell_bt_forces runs them in
one thread per shell; shell_section_kinematics -> shell_point_stresses -> shell_resultant_forces run
them as three launches (ExplicitSolver(shell_split=True)), with the same arithmetic in the same
order, so both give the same state bit for bit.
"""
import warp as wp

from .common import BIG_DT, CurveTable, column_vec6, corotational_axes, set_column_vec6, vec6, voigt_double_dot
from .materials import (
    LAW_PIECEWISE_LINEAR_PLASTICITY,
    LAW_PLASTIC_KINEMATIC,
    LAW_NULL,
    LAW_RIGID,
    P_E,
    P_FAIL,
    P_NU,
    P_RHO,
    MaterialTable,
    flow_stress,
    plane_stress_radial_return,
    shear_modulus,
)

wp.set_module_options({"enable_backward": False})

SHELL_BLOCK = 128  # threads per block of shell_bt_forces (sessions 5-8: 128 beat 256 by 7% at 163
# registers per thread; session 19: 128 and 64 the same, 256 40% slower at 142 registers)
SHELL_MAX_REGISTERS = 128  # shell_bt_forces' register cap: 4 blocks of 128 per SM instead of 3 (142
# registers uncapped); session 19, H100, 1M shells: 347 against 402 us, with the coalesced point rows
# (before them the same cap spilled and lost 4%)
SHELL_CPU_POINTS = 64  # integration points per thread of shell_point_stresses on the CPU (1 on a GPU)
vec4 = wp.vec4
vec5 = wp.types.vector(5, wp.float32)
"""Shell hourglass generalized forces: membrane x, membrane y, w, bending x, bending y."""


@wp.func
def column_vec5(a: wp.array2d(dtype=float), e: int):
    # column e of a component-major (5, shells) array (the hourglass forces), as common.column_vec6
    return vec5(a[0, e], a[1, e], a[2, e], a[3, e], a[4, e])


@wp.func
def elastic_plane_stress(de: vec6, E: float, nu: float):
    # plane-stress elastic stress of a strain (tensor shear components, zz left out)
    eb = E / (1.0 - nu * nu)
    g2 = 2.0 * shear_modulus(E, nu)
    return vec6(eb * (de[0] + nu * de[1]), eb * (de[1] + nu * de[0]), 0.0, g2 * de[3], g2 * de[4], g2 * de[5])


@wp.func
def plane_stress_update(
    law: int,
    m: int,
    mats: MaterialTable,
    s_old: vec6,
    de: vec6,
    eps_p: float,
    curves: CurveTable,
    h: float,
    back: wp.array2d(dtype=float),
    p: int,
):
    # sigma_zz = 0 update of one stress point: plane-stress elastic trial, then the plane-stress
    # J2 return (MAT_024, MAT_003 about its back stress back[p]; the strain-rate factor from the
    # in-plane rate, de_zz = -(de_xx + de_yy) as in plastic flow); returns (sigma, eps_p, failed,
    # de_zz) with the thickness strain increment de_zz = -nu/E d(sxx + syy) (elastic) - lam (eta_xx
    # + eta_yy) / 3 (plastic, lam eta = d eps_p, eta = sigma - back stress)
    E = mats.params[m, P_E]
    nu = mats.params[m, P_NU]
    sig = s_old + elastic_plane_stress(de, E, nu)
    lam = float(0.0)
    ep = eps_p
    fl = int(0)
    tr_eta = float(0.0)
    if law == LAW_PIECEWISE_LINEAR_PLASTICITY or law == LAW_PLASTIC_KINEMATIC:
        fs = flow_stress(mats, curves, m, vec6(de[0], de[1], -(de[0] + de[1]), de[3], de[4], de[5]), h)
        kinematic = law == LAW_PLASTIC_KINEMATIC
        b = vec6()
        if kinematic:
            b = column_vec6(back, p)
            sig = sig - b
        sig, ep, lam = plane_stress_radial_return(sig, eps_p, E, nu, fs, curves)
        tr_eta = sig[0] + sig[1]
        if kinematic:
            b = b + sig * (2.0 / 3.0 * fs.kin * lam)  # d b = 2/3 H_kin lam eta
            set_column_vec6(back, p, b)
            sig = sig + b
        fail = mats.params[m, P_FAIL]
        if fail > 0.0 and ep >= fail:
            fl = 1
    dz = -nu / E * (sig[0] + sig[1] - s_old[0] - s_old[1]) - lam * tr_eta / 3.0
    return sig, ep, fl, dz


@wp.func
def shell_frame(p0: wp.vec3, p1: wp.vec3, p2: wp.vec3, p3: wp.vec3):
    # corotational frame (e3 from the diagonals, e1 along side 1-2), local node coordinates X, Y,
    # warp offsets Z, area A and the one-point gradients B1 = dN/dx, B2 = dN/dy
    e1, e2, e3 = corotational_axes(p0, p1, p2, p3)
    pc = (p0 + p1 + p2 + p3) * 0.25
    X = vec4(wp.dot(p0 - pc, e1), wp.dot(p1 - pc, e1), wp.dot(p2 - pc, e1), wp.dot(p3 - pc, e1))
    Y = vec4(wp.dot(p0 - pc, e2), wp.dot(p1 - pc, e2), wp.dot(p2 - pc, e2), wp.dot(p3 - pc, e2))
    Z = vec4(wp.dot(p0 - pc, e3), wp.dot(p1 - pc, e3), wp.dot(p2 - pc, e3), wp.dot(p3 - pc, e3))
    A = 0.5 * ((X[2] - X[0]) * (Y[3] - Y[1]) + (X[1] - X[3]) * (Y[2] - Y[0]))
    inv2A = 0.0
    if A > 0.0:
        inv2A = 1.0 / (2.0 * A)
    B1 = vec4(Y[1] - Y[3], Y[2] - Y[0], Y[3] - Y[1], Y[0] - Y[2]) * inv2A
    B2 = vec4(X[3] - X[1], X[0] - X[2], X[1] - X[3], X[2] - X[0]) * inv2A
    return e1, e2, e3, X, Y, Z, A, B1, B2


@wp.func
def local_components(e: wp.vec3, a0: wp.vec3, a1: wp.vec3, a2: wp.vec3, a3: wp.vec3):
    return vec4(wp.dot(a0, e), wp.dot(a1, e), wp.dot(a2, e), wp.dot(a3, e))


shell_rates = wp.types.vector(9, wp.float32)
"""A shell's generalized strain rates on its mid-step geometry and that geometry's area:
(d_xx, d_yy, g_xy, k_xx, k_yy, k_xy, g_xz, g_yz, A^{n-1/2})."""


@wp.struct
class ShellSections:
    """The shell kernels' view of a Model's shells and their parts' sections (one row per shell, per
    part, per through-thickness integration point)."""

    nodes: wp.array2d(dtype=int)  # (shells, 4); triangles n3 = n4
    part: wp.array(dtype=int)
    ip_offset: wp.array(dtype=int)  # row of each shell's first integration point
    ip_stride: wp.array(dtype=int)  # rows between a shell's points (point k at ip_offset + k ip_stride)
    ip_shell: wp.array(dtype=int)  # the shell of each integration-point row
    rho_scale: wp.array(dtype=float)  # density factor from mass scaling (1 = none)
    part_mat: wp.array(dtype=int)
    part_hg_type: wp.array(dtype=int)
    part_hg_coef: wp.array(dtype=float)
    part_ip_start: wp.array(dtype=int)  # first row of the part's rule in quad_z / quad_w
    part_nip: wp.array(dtype=int)
    part_shear_factor: wp.array(dtype=float)
    part_stiffness_damping: wp.array(dtype=float)
    part_thick_update: wp.array(dtype=int)
    quad_z: wp.array(dtype=float)
    quad_w: wp.array(dtype=float)


@wp.func
def shell_is_active(sh: ShellSections, mats: MaterialTable, sh_failed: wp.array(dtype=int), e: int):
    # failed (or, this cycle, collapsed) shells, rigid and null parts carry no element forces
    law = mats.law[sh.part_mat[sh.part[e]]]
    return sh_failed[e] == 0 and law != LAW_RIGID and law != LAW_NULL


@wp.func
def shell_corner(sh: ShellSections, x: wp.array(dtype=wp.vec3d), e: int, a: int):
    # element-local float32 position of corner a relative to corner 0
    return wp.vec3(x[sh.nodes[e, a]] - x[sh.nodes[e, 0]])


@wp.func
def hourglass_gamma(X: vec4, Y: vec4, B1: vec4, B2: vec4):
    # Belytschko-Tsay hourglass vector gamma = h - (h.x) B1 - (h.y) B2, h = (1, -1, 1, -1)
    hv = vec4(1.0, -1.0, 1.0, -1.0)
    return hv - wp.dot(hv, X) * B1 - wp.dot(hv, Y) * B2


@wp.func
def shell_kinematics(
    sh: ShellSections,
    mats: MaterialTable,
    x: wp.array(dtype=wp.vec3d),
    v: wp.array(dtype=wp.vec3d),
    omega: wp.array(dtype=wp.vec3),
    h: float,
    e: int,
    sh_thick: wp.array(dtype=float),
    sh_hg: wp.array2d(dtype=float),  # (5, shells): component-major
    sh_hge: wp.array(dtype=wp.float64),
    sh_failed: wp.array(dtype=int),
    elem_dt: wp.array(dtype=float),
    dt_row: int,
):
    # strain rates on the mid-step geometry x^{n-1/2} = x^n - dt/2 v (rigid rotations stay
    # strain-free), the hourglass forces (into sh_hg) and the time step on the frame at x^n; returns
    # (rates, 1), or (0, 0) for a collapsed / inverted element (then sh_failed = 2)
    part = sh.part[e]
    m = sh.part_mat[part]
    rho = mats.params[m, P_RHO] * sh.rho_scale[e]  # mass scaling raises the density
    E = mats.params[m, P_E]
    nu = mats.params[m, P_NU]
    G = shear_modulus(E, nu)
    t = sh_thick[e]
    n0 = sh.nodes[e, 0]
    n1 = sh.nodes[e, 1]
    n2 = sh.nodes[e, 2]
    n3 = sh.nodes[e, 3]
    tri = n2 == n3
    p0 = wp.vec3(0.0)
    p1 = shell_corner(sh, x, e, 1)
    p2 = shell_corner(sh, x, e, 2)
    p3 = shell_corner(sh, x, e, 3)
    # velocities relative to the mean
    vm = (v[n0] + v[n1] + v[n2] + v[n3]) * wp.float64(0.25)
    u0 = wp.vec3(v[n0] - vm)
    u1 = wp.vec3(v[n1] - vm)
    u2 = wp.vec3(v[n2] - vm)
    u3 = wp.vec3(v[n3] - vm)
    w0 = omega[n0]
    w1 = omega[n1]
    w2 = omega[n2]
    w3 = omega[n3]
    hh = 0.5 * h
    em1, em2, em3, Xm, Ym, Zm, Am, B1m, B2m = shell_frame(p0 - hh * u0, p1 - hh * u1, p2 - hh * u2, p3 - hh * u3)
    e1, e2, e3, X, Y, Z, A, B1, B2 = shell_frame(p0, p1, p2, p3)
    if A <= 0.0 or Am <= 0.0:
        sh_failed[e] = 2  # collapsed / inverted element
        elem_dt[dt_row] = BIG_DT
        return shell_rates(), 0
    # nodal shape-function values at the centre (a degenerate quad's merged node gets 1/2)
    Nc = vec4(0.25, 0.25, 0.25, 0.25)

    # local velocities; warping: nodal velocities moved to the mean plane
    VX = local_components(em1, u0, u1, u2, u3)
    VY = local_components(em2, u0, u1, u2, u3)
    VZ = local_components(em3, u0, u1, u2, u3)
    WX = local_components(em1, w0, w1, w2, w3)
    WY = local_components(em2, w0, w1, w2, w3)
    # warping: the element's own tilt rates (omega_x = dvz/dy, omega_y = -dvz/dx) carry the nodes'
    # offsets, not the nodal rotations (those coupled the membrane force to the rotational DOFs)
    wxe = wp.dot(B2m, VZ)
    wye = -wp.dot(B1m, VZ)
    for a in range(4):
        VX[a] = VX[a] - Zm[a] * wye
        VY[a] = VY[a] + Zm[a] * wxe
    if h <= 0.0:
        VX = vec4()
        VY = vec4()
        VZ = vec4()
        WX = vec4()
        WY = vec4()

    # membrane, bending and transverse shear rates (v_x = v0_x + z theta_y, v_y = v0_y - z theta_x)
    r = shell_rates(
        wp.dot(B1m, VX),
        wp.dot(B2m, VY),
        wp.dot(B2m, VX) + wp.dot(B1m, VY),
        wp.dot(B1m, WY),
        -wp.dot(B2m, WX),
        wp.dot(B2m, WY) - wp.dot(B1m, WX),
        wp.dot(B1m, VZ) + wp.dot(Nc, WY),
        wp.dot(B2m, VZ) - wp.dot(Nc, WX),
        Am,
    )

    kappa = sh.part_shear_factor[part]
    qm = sh.part_hg_coef[part]
    if tri:
        qm = 0.0
    c = wp.sqrt(E / (rho * (1.0 - nu * nu)))
    lmax = wp.max(wp.max(wp.length(p1 - p0), wp.length(p2 - p1)), wp.max(wp.length(p3 - p2), wp.length(p0 - p3)))
    Ls = A / lmax
    if tri:
        Ls = 2.0 * A / lmax  # LS-DYNA: L_s = (1 + beta) A / longest side, beta = 1 for triangles
    if qm > 0.0:  # (triangles and parts without hourglass control keep sh_hg = 0)
        # hourglass: gamma = h - (h.x) B1 - (h.y) B2, h = (1, -1, 1, -1)
        gam = hourglass_gamma(X, Y, B1, B2)
        bb = wp.dot(B1, B1) + wp.dot(B2, B2)
        km = qm * E * t * A * bb / 8.0
        kw = qm * kappa * G * t * t * t * bb / 12.0
        kb = qm * E * t * t * t * A * bb / 192.0
        qd = vec5(wp.dot(gam, VX), wp.dot(gam, VY), wp.dot(gam, VZ), wp.dot(gam, WX), wp.dot(gam, WY))
        kk = vec5(km, km, kw, kb, kb)
        Hq = column_vec5(sh_hg, e)
        dHG = float(0.0)
        stiff = sh.part_hg_type[part] > 3
        tau = Ls / c
        for j in range(5):
            if stiff:
                q_old = Hq[j]
                Hq[j] = q_old + kk[j] * qd[j] * h
                dHG += 0.5 * (q_old + Hq[j]) * qd[j] * h
            else:
                qv = kk[j] * tau * qd[j]
                dHG += 0.5 * (Hq[j] + qv) * qd[j] * h
                Hq[j] = qv
            sh_hg[j, e] = Hq[j]  # the hourglass forces of this cycle (shell_element_update reads them)
        sh_hge[e] = sh_hge[e] + wp.float64(dHG)

    beta = sh.part_stiffness_damping[part]
    # LS-DYNA shell dt: L_s / c, L_s = A / longest side (2 A for triangles: the smallest altitude),
    # c = sqrt(E / (rho (1 - nu^2))); with
    # stiffness damping (damping ratio z = beta c / L_s of the highest mode) times sqrt(1 + z^2) - z
    zd = beta * c / Ls
    elem_dt[dt_row] = Ls / c * (wp.sqrt(1.0 + zd * zd) - zd)
    return r, 1


@wp.func
def shell_strain_increment(r: shell_rates, z: float, h: float, kappa: float):
    # strain increment at height z (tensor shear = engineering / 2) and the material's, whose
    # transverse shear is scaled by kappa
    de = vec6((r[0] + z * r[3]) * h, (r[1] + z * r[4]) * h, 0.0, 0.5 * (r[2] + z * r[5]) * h, 0.5 * r[7] * h, 0.5 * r[6] * h)
    dem = vec6(de[0], de[1], 0.0, de[3], kappa * de[4], kappa * de[5])
    return de, dem


@wp.func
def shell_point_stress(
    law: int,
    m: int,
    mats: MaterialTable,
    curves: CurveTable,
    r: shell_rates,
    zeta: float,
    wt: float,
    t: float,
    h: float,
    kappa: float,
    beta: float,
    s_old: vec6,
    eps_p: float,
    back: wp.array2d(dtype=float),
    p: int,
):
    # one integration point's (row p) plane-stress update; returns (sigma, eps_p, work, sf) with work =
    # (damping work, stress work, de_zz, failed): W_d = wt beta C:D : de, W_s = wt (s_old + s_new) : de / 2,
    # and sf = sigma + beta C : D, the stress the resultants integrate (the damping part not stored)
    z = 0.5 * t * zeta
    de, dem = shell_strain_increment(r, z, h, kappa)
    s_new, ep, fl, dz = plane_stress_update(law, m, mats, s_old, dem, eps_p, curves, h, back, p)
    wd = float(0.0)
    sf = s_new
    if beta > 0.0 and h > 0.0:
        sd = shell_damping_stress(m, mats, dem, h, beta)
        wd = wt * voigt_double_dot(sd, de)
        sf = s_new + sd
    return s_new, ep, vec4(wd, wt * 0.5 * voigt_double_dot(s_old + s_new, de), dz, float(fl)), sf


@wp.func
def shell_damping_stress(m: int, mats: MaterialTable, dem: vec6, h: float, beta: float):
    # Rayleigh stiffness damping stress beta C : D, D = de / h (*DAMPING_PART_STIFFNESS)
    return elastic_plane_stress(dem, mats.params[m, P_E], mats.params[m, P_NU]) * (beta / h)


@wp.func
def shell_force_stress(m: int, mats: MaterialTable, r: shell_rates, zeta: float, t: float, h: float, kappa: float,
                       beta: float, s_new: vec6):
    # the stress the resultants integrate, from a stored sigma (split path): sigma + beta C : D
    if beta > 0.0 and h > 0.0:
        de, dem = shell_strain_increment(r, 0.5 * t * zeta, h, kappa)
        return s_new + shell_damping_stress(m, mats, dem, h, beta)
    return s_new


@wp.func
def shell_section_data(sh: ShellSections, mats: MaterialTable, sh_thick: wp.array(dtype=float), e: int):
    # what the through-thickness loop needs: material row and law, thickness, shear factor,
    # stiffness damping, first row of the part's rule, the shell's first point row, the rows
    # between its points, point count
    part = sh.part[e]
    m = sh.part_mat[part]
    return (m, mats.law[m], sh_thick[e], sh.part_shear_factor[part], sh.part_stiffness_damping[part],
            sh.part_ip_start[part], sh.ip_offset[e], sh.ip_stride[e], sh.part_nip[part])


@wp.func
def shell_add_point(NM: vec6, Q: wp.vec2, acc: wp.vec3, zeta: float, qw: float, t: float, sf: vec6, w: vec4):
    # one point's share: N += wt sf, M += wt z sf, (Q_x, Q_y) += wt (sf_zx, sf_yz) (sf: the stress
    # with stiffness damping), acc = (work, thickness strain, failed) += (W_d + W_s, qw de_zz / 2, failed)
    wt = qw * 0.5 * t
    z = 0.5 * t * zeta
    return (NM + vec6(wt * sf[0], wt * sf[1], wt * sf[3], wt * z * sf[0], wt * z * sf[1], wt * z * sf[3]),
            Q + wp.vec2(wt * sf[5], wt * sf[4]),
            wp.vec3(acc[0] + w[0] + w[1], acc[1] + 0.5 * qw * w[2], wp.max(acc[2], w[3])))


@wp.func
def shell_element_update(
    sh: ShellSections,
    x: wp.array(dtype=wp.vec3d),
    e: int,
    NM: vec6,
    Q: wp.vec2,
    Am: float,
    acc: wp.vec3,
    sh_thick: wp.array(dtype=float),
    sh_hg: wp.array2d(dtype=float),  # (5, shells): component-major
    sh_ie: wp.array(dtype=wp.float64),
    sh_failed: wp.array(dtype=int),
    f: wp.array(dtype=wp.vec3),
    moment: wp.array(dtype=wp.vec3),
):
    # nodal forces / moments from the power A (N:d + M:kappa + Q:gamma) on the frame at x^n (computed
    # again: nothing of it is held through the through-thickness loop), internal energy, thickness
    e1, e2, e3, X, Y, Z, A, B1, B2 = shell_frame(wp.vec3(0.0), shell_corner(sh, x, e, 1), shell_corner(sh, x, e, 2),
                                                 shell_corner(sh, x, e, 3))
    gam = hourglass_gamma(X, Y, B1, B2)
    Qh = column_vec5(sh_hg, e)
    Nc = vec4(0.25, 0.25, 0.25, 0.25)
    FX = vec4()
    FY = vec4()
    for a in range(4):
        FX[a] = A * (B1[a] * NM[0] + B2[a] * NM[2]) + Qh[0] * gam[a]
        FY[a] = A * (B2[a] * NM[1] + B1[a] * NM[2]) + Qh[1] * gam[a]
    # the warping projection's transpose: z forces B1 sum(Z fx) + B2 sum(Z fy)
    szx = wp.dot(Z, FX)
    szy = wp.dot(Z, FY)
    for a in range(4):
        fx = FX[a]
        fy = FY[a]
        fz = A * (B1[a] * Q[0] + B2[a] * Q[1]) + Qh[2] * gam[a] + B1[a] * szx + B2[a] * szy
        mx = A * (-B2[a] * NM[4] - B1[a] * NM[5] - Nc[a] * Q[1]) + Qh[3] * gam[a]
        my = A * (B1[a] * NM[3] + B2[a] * NM[5] + Nc[a] * Q[0]) + Qh[4] * gam[a]
        fg = -(fx * e1 + fy * e2 + fz * e3)
        mg = -(mx * e1 + my * e2)
        n = sh.nodes[e, a]
        wp.atomic_add(f, n, fg)
        wp.atomic_add(moment, n, mg)
    # on the mid-step area of de (A^n overcounts a prestressed membrane by sigma:de dA/2 each cycle)
    sh_ie[e] = sh_ie[e] + wp.float64(Am * acc[0])
    if sh.part_thick_update[sh.part[e]] != 0:
        sh_thick[e] = sh_thick[e] * (1.0 + acc[1])
    if acc[2] != 0.0:
        sh_failed[e] = 1


@wp.kernel(cuda_max_registers=SHELL_MAX_REGISTERS)
def shell_bt_forces(
    sh: ShellSections,
    mats: MaterialTable,
    curves: CurveTable,
    x: wp.array(dtype=wp.vec3d),
    v: wp.array(dtype=wp.vec3d),
    omega: wp.array(dtype=wp.vec3),
    dt: wp.array(dtype=float),
    dt_offset: int,
    # state
    sh_thick: wp.array(dtype=float),
    sh_stress: wp.array2d(dtype=float),  # (6, point rows): component-major
    sh_eps_p: wp.array(dtype=float),
    sh_back: wp.array2d(dtype=float),  # MAT_003 back stress per point (one row unless the model has MAT_003 BETA < 1)
    sh_hg: wp.array2d(dtype=float),  # (5, shells): component-major
    sh_ie: wp.array(dtype=wp.float64),
    sh_hge: wp.array(dtype=wp.float64),
    sh_failed: wp.array(dtype=int),
    # outputs
    f: wp.array(dtype=wp.vec3),
    moment: wp.array(dtype=wp.vec3),
    elem_dt: wp.array(dtype=float),
):
    """Belytschko-Tsay resultants N, M, Q at x^n from v^{n-1/2}, omega^{n-1/2}; nodal forces and
    moments: one thread per shell through all its stages (kinematics, points, resultants)."""
    e = wp.tid()
    if not shell_is_active(sh, mats, sh_failed, e):
        elem_dt[dt_offset + e] = BIG_DT
        return
    h = dt[1]
    r, ok = shell_kinematics(sh, mats, x, v, omega, h, e, sh_thick, sh_hg, sh_hge, sh_failed, elem_dt, dt_offset + e)
    if ok == 0:
        return
    m, law, t, kappa, beta, ip0, off, stride, nip = shell_section_data(sh, mats, sh_thick, e)
    NM = vec6()
    Q = wp.vec2()
    acc = wp.vec3()
    for k in range(nip):
        p = off + k * stride
        s_new, ep, w, sf = shell_point_stress(law, m, mats, curves, r, sh.quad_z[ip0 + k], sh.quad_w[ip0 + k] * 0.5 * t, t,
                                              h, kappa, beta, column_vec6(sh_stress, p), sh_eps_p[p], sh_back, p)
        set_column_vec6(sh_stress, p, s_new)
        sh_eps_p[p] = ep
        NM, Q, acc = shell_add_point(NM, Q, acc, sh.quad_z[ip0 + k], sh.quad_w[ip0 + k], t, sf, w)
    shell_element_update(sh, x, e, NM, Q, r[8], acc, sh_thick, sh_hg, sh_ie, sh_failed, f, moment)


@wp.kernel
def shell_section_kinematics(
    sh: ShellSections,
    mats: MaterialTable,
    x: wp.array(dtype=wp.vec3d),
    v: wp.array(dtype=wp.vec3d),
    omega: wp.array(dtype=wp.vec3),
    dt: wp.array(dtype=float),
    dt_offset: int,
    sh_thick: wp.array(dtype=float),
    # state
    sh_hg: wp.array2d(dtype=float),  # (5, shells): component-major
    sh_hge: wp.array(dtype=wp.float64),
    sh_failed: wp.array(dtype=int),
    # outputs
    rates: wp.array(dtype=shell_rates),
    elem_dt: wp.array(dtype=float),
):
    """Split path, stage 1 (per shell): the strain rates, hourglass forces and time step."""
    e = wp.tid()
    if not shell_is_active(sh, mats, sh_failed, e):
        elem_dt[dt_offset + e] = BIG_DT
        return
    r, ok = shell_kinematics(sh, mats, x, v, omega, dt[1], e, sh_thick, sh_hg, sh_hge, sh_failed, elem_dt, dt_offset + e)
    rates[e] = r


@wp.kernel
def shell_point_stresses(
    sh: ShellSections,
    mats: MaterialTable,
    curves: CurveTable,
    dt: wp.array(dtype=float),
    sh_thick: wp.array(dtype=float),
    sh_failed: wp.array(dtype=int),
    rates: wp.array(dtype=shell_rates),
    points_per_thread: int,
    # state
    sh_stress: wp.array2d(dtype=float),
    sh_eps_p: wp.array(dtype=float),
    sh_back: wp.array2d(dtype=float),
    # output
    point_work: wp.array(dtype=vec4),
):
    """Split path, stage 2 (per integration point): the plane-stress updates and works,
    points_per_thread consecutive rows per thread (1 on a GPU; on the CPU a shell's data is read
    again only where the row's shell changes)."""
    tid = wp.tid()
    h = dt[1]
    n = sh_eps_p.shape[0]
    e_cur = int(-1)
    active = bool(False)
    r = shell_rates()
    m = int(0)
    law = int(0)
    t = float(0.0)
    kappa = float(0.0)
    beta = float(0.0)
    ip0 = int(0)
    off = int(0)
    stride = int(1)
    for q in range(points_per_thread):
        p = tid * points_per_thread + q
        if p < n:
            e = sh.ip_shell[p]
            if e != e_cur:
                e_cur = e
                active = shell_is_active(sh, mats, sh_failed, e)
                r = rates[e]
                m, law, t, kappa, beta, ip0, off, stride, nip = shell_section_data(sh, mats, sh_thick, e)
            if active:
                k = ip0 + (p - off) // stride  # the point's row of the part's rule
                wt = sh.quad_w[k] * 0.5 * t
                s_new, ep, w, sf = shell_point_stress(law, m, mats, curves, r, sh.quad_z[k], wt, t, h, kappa, beta,
                                                      column_vec6(sh_stress, p), sh_eps_p[p], sh_back, p)
                set_column_vec6(sh_stress, p, s_new)
                sh_eps_p[p] = ep
                point_work[p] = w


@wp.kernel
def shell_resultant_forces(
    sh: ShellSections,
    mats: MaterialTable,
    x: wp.array(dtype=wp.vec3d),
    dt: wp.array(dtype=float),
    rates: wp.array(dtype=shell_rates),
    sh_stress: wp.array2d(dtype=float),
    point_work: wp.array(dtype=vec4),
    # state
    sh_thick: wp.array(dtype=float),
    sh_hg: wp.array2d(dtype=float),  # (5, shells): component-major
    sh_ie: wp.array(dtype=wp.float64),
    sh_failed: wp.array(dtype=int),
    # outputs
    f: wp.array(dtype=wp.vec3),
    moment: wp.array(dtype=wp.vec3),
):
    """Split path, stage 3 (per shell): N, M, Q over its points in order, nodal forces and moments."""
    e = wp.tid()
    if not shell_is_active(sh, mats, sh_failed, e):
        return
    h = dt[1]
    r = rates[e]
    m, law, t, kappa, beta, ip0, off, stride, nip = shell_section_data(sh, mats, sh_thick, e)
    NM = vec6()
    Q = wp.vec2()
    acc = wp.vec3()
    for k in range(nip):
        p = off + k * stride
        zeta = sh.quad_z[ip0 + k]
        sf = shell_force_stress(m, mats, r, zeta, t, h, kappa, beta, column_vec6(sh_stress, p))
        NM, Q, acc = shell_add_point(NM, Q, acc, zeta, sh.quad_w[ip0 + k], t, sf, point_work[p])
    shell_element_update(sh, x, e, NM, Q, r[8], acc, sh_thick, sh_hg, sh_ie, sh_failed, f, moment)
