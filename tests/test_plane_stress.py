"""The shells' stress-point update (kernels/shell_bt.plane_stress_update: plane-stress elastic
trial and the Simo-Taylor plane-stress J2 return) against an independent reference written here
in numpy: the 3D J2 radial return wrapped in a bisection on the thickness strain increment until
sigma_zz = 0. Both solve the same backward-Euler problem, so they agree to the solvers'
tolerances (Newton |r| <= 1e-6 sigma_y in float32; bisection to 1e-12), tested at 1e-4 of the
stress scale and 1e-3 of the plastic strain increment (float32 rounding of ~1e-7 relative through
the ~1e3 ratio of E to the stresses)."""
import numpy as np
import pytest
import warp as wp

from warpcrash.kernels.common import CurveTable, vec6
from warpcrash.kernels.materials import N_MAT_PARAMS, P_BETA, MaterialTable
from warpcrash.kernels.shell_bt import plane_stress_update

E, NU = 210.0, 0.3


@wp.kernel
def _update(law: int, mats: MaterialTable, curves: CurveTable, s_old: wp.array(dtype=vec6), de: wp.array(dtype=vec6),
            ep: wp.array(dtype=float), back: wp.array2d(dtype=float), s_new: wp.array(dtype=vec6), ep_new: wp.array(dtype=float),
            dz: wp.array(dtype=float)):
    i = wp.tid()
    s, e, fl, z = plane_stress_update(law, 0, mats, s_old[i], de[i], ep[i], curves, 1.0, back, i)
    s_new[i] = s
    ep_new[i] = e
    dz[i] = z


def _yield(ep, sigy, etan, curve):
    if curve is not None:
        return np.interp(ep, curve[0], curve[1], right=curve[1][-1] + (ep - curve[0][-1]) * (curve[1][-1] - curve[1][-2]) / (curve[0][-1] - curve[0][-2]))
    return sigy + E * etan / (E - etan) * ep


def _dev(t):
    d = np.array(t, dtype=float)
    d[:3] -= d[:3].mean()
    return d


def _ref_3d(s_old, de, ep, sigy, etan, curve, alpha=None, beta=1.0):
    # 3D hypoelastic trial + radial return by bisection on dp (tensor shear components); with a
    # back stress alpha (deviatoric) combined hardening: xi = dev t - alpha, isotropic modulus
    # beta E_p, the back stress moving by (1 - beta) E_p dp xi / q; returns (sigma, eps_p, alpha)
    alpha = np.zeros(6) if alpha is None else alpha
    hk = (1.0 - beta) * E * etan / (E - etan)
    G = E / (2 * (1 + NU))
    lam = E * NU / ((1 + NU) * (1 - 2 * NU))
    tr = de[:3].sum()
    t = s_old.copy()
    t[:3] += lam * tr + 2 * G * de[:3]
    t[3:] += 2 * G * de[3:]
    s = _dev(t) - alpha
    q = np.sqrt(1.5 * (s[:3] @ s[:3] + 2 * s[3:] @ s[3:]))

    def sy(e):
        return _yield(e, sigy, etan, curve) if beta == 1.0 else sigy + beta * E * etan / (E - etan) * e

    if q <= sy(ep):
        return t, ep, alpha
    lo, hi = 0.0, q / (3 * G)
    for _ in range(200):
        dp = 0.5 * (lo + hi)
        if q - (3 * G + hk) * dp - sy(ep + dp) > 0:
            lo = dp
        else:
            hi = dp
    dp = 0.5 * (lo + hi)
    return t - s * (3 * G * dp / q), ep + dp, alpha + s * (hk * dp / q)


def _ref_plane(s_old, de, ep, sigy, etan, curve, alpha=None, beta=1.0):
    # bisection on de_zz for sigma_zz = 0 around the 3D update; returns (sigma, eps_p, de_zz, alpha)
    def szz(z):
        d = de.copy()
        d[2] = z
        return _ref_3d(s_old, d, ep, sigy, etan, curve, alpha, beta)[0][2]

    lo, hi = -1.0, 1.0
    for _ in range(200):
        z = 0.5 * (lo + hi)
        if szz(z) > 0:
            hi = z
        else:
            lo = z
    d = de.copy()
    d[2] = 0.5 * (lo + hi)
    s, e, a = _ref_3d(s_old, d, ep, sigy, etan, curve, alpha, beta)
    return s, e, d[2], a


def _tables(law, sigy, etan, curve, beta=1.0):
    p = np.zeros((1, N_MAT_PARAMS), np.float32)  # C = 0: rate independent
    p[0, :6] = [7.85e-6, E, NU, sigy, etan, 0.0]
    p[0, P_BETA] = beta
    mats = MaterialTable()
    mats.law = wp.array([law], dtype=int, device="cpu")
    mats.params = wp.array(p, dtype=float, device="cpu")
    mats.curve = wp.array([0 if curve is not None else -1], dtype=int, device="cpu")
    mats.rate_curve = wp.array([-1], dtype=int, device="cpu")
    mats.table = wp.array([-1], dtype=int, device="cpu")
    cx, cy = (curve if curve is not None else ([0.0, 1.0], [0.0, 0.0]))
    c = CurveTable()
    c.start = wp.array([0], dtype=int, device="cpu")
    c.count = wp.array([len(cx)], dtype=int, device="cpu")
    c.x = wp.array(np.asarray(cx, np.float32), dtype=float, device="cpu")
    c.y = wp.array(np.asarray(cy, np.float32), dtype=float, device="cpu")
    return mats, c


def _run(law, sigy, etan, curve, s_old, de, ep, back=None, beta=1.0):
    """The kernel's update of each case: (sigma, eps_p, de_zz, back stress after) per row."""
    mats, c = _tables(law, sigy, etan, curve, beta)
    n = len(de)
    a = [wp.array(np.asarray(v, np.float32), dtype=vec6, device="cpu") for v in (s_old, de)]
    e = wp.array(np.asarray(ep, np.float32), dtype=float, device="cpu")
    # the back stresses component-major (6, rows), as the shells keep them
    b = wp.array(np.ascontiguousarray((np.zeros((n, 6)) if back is None else np.asarray(back)).T, np.float32), dtype=float, device="cpu")
    out = [wp.zeros(n, dtype=vec6, device="cpu"), wp.zeros(n, dtype=float, device="cpu"), wp.zeros(n, dtype=float, device="cpu")]
    wp.launch(_update, n, inputs=[law, mats, c, a[0], a[1], e, b], outputs=out, device="cpu")
    return [o.numpy() for o in out] + [b.numpy().T]


def _cases(rng, n, sigy):
    # stresses on or inside the yield surface, strain increments of up to 3x the yield strain
    s_old = np.zeros((n, 6))
    s_old[:, [0, 1, 3, 4, 5]] = rng.uniform(-1, 1, (n, 5)) * sigy * np.array([0.6, 0.6, 0.3, 0.1, 0.1])
    de = np.zeros((n, 6))
    de[:, [0, 1, 3, 4, 5]] = rng.uniform(-1, 1, (n, 5)) * 3 * sigy / E * np.array([1, 1, 0.5, 0.2, 0.2])
    return s_old.astype(np.float32).astype(float), de.astype(np.float32).astype(float)  # the kernel's inputs


def test_plane_stress_j2_return_matches_a_3d_return_with_zero_sigma_zz():
    rng = np.random.default_rng(7)
    curve = ([0.0, 0.05, 0.2, 1.0], [0.3, 0.38, 0.45, 0.5])
    for law, sigy, etan, crv in [(24, 0.3, 1.0, None), (24, 0.25, 0.0, None), (24, 0.3, 0.0, curve), (1, 0.3, 0.0, None)]:
        n = 64
        s_old, de = _cases(rng, n, sigy)
        ep = (rng.uniform(0, 0.1, n) * (law == 24)).astype(np.float32).astype(float)
        s, e, dz, _ = _run(law, sigy, etan, crv, s_old, de, ep)
        plastic = 0
        for i in range(n):
            if law == 24:
                rs, re, rz, _ = _ref_plane(s_old[i], de[i], ep[i], sigy, etan, crv)
            else:
                rs, re, rz, _ = _ref_plane(s_old[i], de[i], ep[i], 1e9, 0.0, None)
            plastic += re > ep[i]
            assert abs(rs[2]) < 1e-9 and s[i][2] == 0.0
            assert np.abs(s[i] - rs).max() < 1e-4 * sigy, (law, i, s[i], rs)
            assert abs(e[i] - re) <= 1e-3 * max(re - ep[i], 1e-4 * sigy / E) + 1e-7 * ep[i], (law, i, e[i], re)
            assert abs(dz[i] - rz) <= 1e-3 * abs(rz) + 1e-4 * sigy / E, (law, i, dz[i], rz)
        if law == 24:
            assert plastic > n // 4  # the cases reach the yield surface


@pytest.mark.parametrize("beta", [0.0, 0.4])
def test_plane_stress_kinematic_return_matches_a_3d_return_with_zero_sigma_zz(beta):
    """*MAT_PLASTIC_KINEMATIC (BETA < 1) in shells: the plane-stress return about the back stress
    (its plane-stress form b, dev b = alpha, moving by 2/3 H_kin lam eta) against a 3D combined-
    hardening return (Simo-Hughes box 3.2, bisection) with sigma_zz = 0 found by bisection on
    de_zz: stress, eps_p, de_zz and the back stress alpha within 1e-4 of SIGY (float32), from
    random back stresses up to 0.3 SIGY and strain increments to 3x the yield strain."""
    rng = np.random.default_rng(11)
    sigy, etan, n = 0.3, 2.0, 64
    s_old, de = _cases(rng, n, sigy)
    back = np.zeros((n, 6))
    back[:, [0, 1, 3]] = rng.uniform(-1, 1, (n, 3)) * 0.3 * sigy * np.array([1.0, 1.0, 0.5])
    back = back.astype(np.float32).astype(float)
    s_old[:, [0, 1, 3]] += back[:, [0, 1, 3]]  # the old stresses about the back stress's centre
    ep = rng.uniform(0, 0.1, n).astype(np.float32).astype(float)
    s, e, dz, b = _run(3, sigy, etan, None, s_old, de, ep, back, beta)
    plastic = 0
    for i in range(n):
        rs, re, rz, ra = _ref_plane(s_old[i], de[i], ep[i], sigy, etan, None, _dev(back[i]), beta)
        plastic += re > ep[i]
        assert np.abs(s[i] - rs).max() < 1e-4 * sigy, (i, s[i], rs)
        assert np.abs(_dev(b[i]) - ra).max() < 1e-4 * sigy and b[i][2] == 0.0, (i, _dev(b[i]), ra)
        assert abs(e[i] - re) <= 1e-3 * max(re - ep[i], 1e-4 * sigy / E) + 1e-7 * ep[i], (i, e[i], re)
        assert abs(dz[i] - rz) <= 1e-3 * abs(rz) + 1e-4 * sigy / E, (i, dz[i], rz)
    assert plastic > n // 4
