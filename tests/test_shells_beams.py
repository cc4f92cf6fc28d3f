"""Shells and beams against beam theory, plastic collapse, patch test, objectivity, energy."""
import numpy as np
import pytest

import warpcrash as wc
from helpers import run_sampled, zero_crossings
from shell_models import E, RHO, beam_cantilever, shell_strip
from warpcrash.io.results import energy_snapshot

L_S, B_S, T_S = 100.0, 20.0, 2.0  # shell strip
I_S, A_S = B_S * T_S**3 / 12.0, B_S * T_S
L_B, B_B, H_B = 200.0, 10.0, 20.0  # beam (bending about y: h along z)
I_B, A_B = B_B * H_B**3 / 12.0, B_B * H_B


def first_bending_omega(I, A, L):
    return 1.875104**2 * np.sqrt(E * I / (RHO * A * L**4))


def measured_omega(model, tip_rows, t_end, on_state=lambda s: None):
    ts, zs = [], []
    run_sampled(model, t_end, every=5,
                sample=lambda s, t: (ts.append(t), zs.append(s.x.numpy()[tip_rows, 2].mean()), on_state(s)))
    up = zero_crossings(np.array(ts), -np.array(zs))
    assert len(up) >= 2
    return 2 * np.pi / np.diff(up).mean()


def test_shell_cantilever_first_bending_frequency(device):
    """Euler-Bernoulli omega_1 = 1.875^2 sqrt(EI / (rho A L^4)), nu = 0 (uniaxial strip): 3%."""
    B, nid, X = shell_strip(20, 4)
    for (i, j), n in np.ndenumerate(nid):
        B.set_initial_velocity([n], (0.0, 0.0, 0.01 * (X[i, j] / L_S) ** 2))  # close to the first mode
    model = B.finalize(device)
    w1 = first_bending_omega(I_S, A_S, L_S)
    tip = np.nonzero(np.isin(model.node_ids, nid[-1, :]))[0]
    w = measured_omega(model, tip, 2.5 * 2 * np.pi / w1)
    assert abs(w / w1 - 1.0) < 0.03


def test_shell_cantilever_static_tip_load_and_hourglass(device):
    """Tip load P ramped in, dynamic relaxation by mass damping: delta = P L^3 / (3 E I) within 3%;
    hourglass energy below 10% of internal energy."""
    B, nid, X = shell_strip(20, 4)
    P = 0.01
    B.add_curve(1, [0.0, 20.0, 1e6], [0.0, 1.0, 1.0])
    B.add_nodal_load(list(nid[-1, :]), 3, 1, P / nid.shape[1])
    w1 = first_bending_omega(I_S, A_S, L_S)
    B.controls.mass_damping = 1.4 * w1
    model = B.finalize(device)
    tip = np.nonzero(np.isin(model.node_ids, nid[-1, :]))[0]
    solver, s = run_sampled(model, 60.0, every=200)
    d = s.x.numpy()[tip, 2].mean()
    assert abs(d / (P * L_S**3 / (3 * E * I_S)) - 1.0) < 0.03
    snap = energy_snapshot(model, s)
    assert snap.kinetic < 1e-3 * snap.internal
    assert snap.hourglass < 0.10 * snap.internal


def test_clamp_reaction_spcforc_balances_the_tip_load(tmp_path):
    """spcforc (the *BOUNDARY_SPC reactions, summed over the clamped nodes): the strip cantilever of
    the test above, clamped in all six dofs along x = 0 and relaxed under a tip load P (+z) at
    x = L, from its written deck. At rest the reactions balance the load: force (0, 0, -P) and,
    the clamp's nodes lying on the y axis (their forces have no moment about y), a nodal moment
    my = +P L (P L about the origin is (0, -P L, 0)); 0.2% (measured 4e-6 and 8.5e-5): the relaxed
    strip keeps a kinetic energy below 1e-3 of its internal energy, and the deflected tip's arm is
    L within (d / L)^2."""
    from warpcrash.io.keyword import read, write
    from warpcrash.io.results import read_csv

    B, nid, X = shell_strip(20, 4)
    P = 0.01
    B.add_curve(1, [0.0, 20.0, 1e6], [0.0, 1.0, 1.0])
    B.add_nodal_load(list(nid[-1, :]), 3, 1, P / nid.shape[1])
    B.controls.mass_damping = 1.4 * first_bending_omega(I_S, A_S, L_S)
    B.controls.end_time = 60.0
    write(B.finalize("cpu"), str(tmp_path / "c.k"))
    res = wc.simulate(read(str(tmp_path / "c.k")).finalize("cpu"), str(tmp_path / "out"))
    names, r = read_csv(str(tmp_path / "out" / "spcforc.csv"))
    last = dict(zip(names, r[-1]))
    assert r[-1, 0] > 59.0
    assert abs(last["fz"] / -P - 1.0) < 0.002 and abs(last["fx"]) < 1e-3 * P and abs(last["fy"]) < 1e-3 * P
    assert abs(last["my"] / (P * L_S) - 1.0) < 0.002, last
    snap = energy_snapshot(res.model, res.state)
    assert snap.kinetic < 1e-3 * snap.internal


def test_beam_cantilever_frequency_and_static_deflection(device):
    """Beam theory: omega_1 within 2%, tip deflection P L^3/(3EI) + P L/(kappa G A) within 2%."""
    B, xs = beam_cantilever(20)
    for i, x in enumerate(xs):
        B.set_initial_velocity([i + 1], (0.0, 0.0, 0.01 * (x / L_B) ** 2))
    model = B.finalize(device)
    w1 = first_bending_omega(I_B, A_B, L_B)
    w = measured_omega(model, [len(xs) - 1], 2.5 * 2 * np.pi / w1)
    assert abs(w / w1 - 1.0) < 0.02
    B, xs = beam_cantilever(20)
    P = 0.01
    B.add_curve(1, [0.0, 5 * 2 * np.pi / w1, 1e6], [0.0, 1.0, 1.0])
    B.add_nodal_load([len(xs)], 3, 1, P)
    B.controls.mass_damping = 1.4 * w1
    model = B.finalize(device)
    solver, s = run_sampled(model, 25 * 2 * np.pi / w1, every=200)
    G = E / 2.6
    expected = P * L_B**3 / (3 * E * I_B) + P * L_B / (5.0 / 6.0 * G * A_B)
    assert abs(s.x.numpy()[-1, 2] / expected - 1.0) < 0.02


def collapse_load(model, tip_rows, speed, t_end):
    """Tip pushed down at a slowly ramped speed (displacement control); the tip's reaction is the
    internal force there. Returns the mean reaction over the last quarter of the stroke (the
    plateau of an elastic-perfectly plastic cantilever, P = M_p / L_station) and its spread."""
    out = []
    run_sampled(model, t_end, every=50, sample=lambda s, t: out.append(s.f.numpy()[tip_rows, 2].sum()))
    tail = np.array(out[3 * len(out) // 4:])
    return float(tail.mean()), float(tail.std())


def test_shell_and_beam_plastic_collapse_at_plastic_moment(device):
    """Elastic-perfectly plastic cantilevers pushed slowly at the tip to 10 x the first-yield
    deflection (small rotation since sigma_y / E = 1.2e-4): the reaction levels at P = M_p / L.
    Shell: M_p = sigma_y b t^2 / 4 for a narrow strip (b = 2 t, so the section bends freely
    across: uniaxial stress; a wide plate strip bends cylindrically and levels at 2/sqrt(3) of
    that), 9 Gauss points through the thickness (their fully plastic moment is 1.8% low), 20
    elements along (root station L_e/2 from the wall: +2.6%). Beam: sigma_y b h^2 / 4, 8 x 8 Gauss section points (+1.2%), 20 elements (the root
    element's one station sits L_e/2 from the wall: +2.6%). Tolerance 5%."""
    sy = 0.025

    def epp(B):
        B.add_material_piecewise_linear_plasticity(1, RHO, E, 0.3, sigy=sy, etan=0.0)

    # shell strip, b = 4, t = 2
    b = 4.0
    # stiffness hourglass control with a small QM: the hinge elements' hourglass stiffness carries
    # moment too (QM 0.03 levels 6% higher); the viscous form lets the hinge turn into an
    # hourglass mechanism (see the issue notes)
    B, nid, X = shell_strip(20, 1, b=b, nu=0.3, nip=9, material=epp, ihq=4, qm=0.005)
    I = b * T_S**3 / 12.0
    Pc = sy * b * T_S**2 / 4 / L_S
    delta_y = (2 / 3) * Pc * L_S**3 / (3 * E * I)
    t_end = 20 * 2 * np.pi / first_bending_omega(I, b * T_S, L_S)
    speed = 10 * delta_y / t_end
    B.add_curve(1, [0.0, 0.1 * t_end, 1e6], [0.0, 1.0, 1.0])
    B.add_prescribed_velocity(list(nid[-1, :]), 3, 1, -speed * 1.05)
    model = B.finalize(device)
    tip = np.nonzero(np.isin(model.node_ids, nid[-1, :]))[0]
    P, spread = collapse_load(model, tip, speed, t_end)
    assert spread < 0.02 * Pc  # a plateau
    assert abs(P / Pc - 1.0) < 0.05
    # beam, 20 elements
    Bb, xs = beam_cantilever(20, L=200.0, material=epp, nsp=8)
    Pc = sy * B_B * H_B**2 / 4 / 200.0
    delta_y = (2 / 3) * Pc * 200.0**3 / (3 * E * I_B)
    t_end = 20 * 2 * np.pi / first_bending_omega(I_B, A_B, 200.0)
    speed = 10 * delta_y / t_end
    Bb.add_curve(1, [0.0, 0.1 * t_end, 1e6], [0.0, 1.0, 1.0])
    Bb.add_prescribed_velocity([len(xs)], 3, 1, -speed * 1.05)
    model = Bb.finalize(device)
    P, spread = collapse_load(model, [len(xs) - 1], speed, t_end)
    assert spread < 0.02 * Pc
    assert abs(P / Pc - 1.0) < 0.05


def irregular_patch(device, warp=0.0, nu=0.3):
    """Square 2 x 2 patch of quads with a moved interior node (and optional out-of-plane warp)."""
    B = wc.ModelBuilder()
    B.add_material_elastic(1, RHO, E, nu)
    B.add_section_shell(1, 1.0, nip=3)
    B.add_part(1, 1, 1)
    xy = np.array([[0, 0], [5, 0], [10, 0], [0, 5], [6.2, 4.1], [10, 5], [0, 10], [5, 10], [10, 10]], float)
    z = np.zeros(9)
    z[4] = warp
    B.add_nodes(range(1, 10), np.column_stack([xy, z]))
    B.add_shells([1, 2, 3, 4], 1, [[1, 2, 5, 4], [2, 3, 6, 5], [4, 5, 8, 7], [5, 6, 9, 8]])
    return B.finalize(device), np.column_stack([xy, z])


def test_membrane_patch_test(device):
    """A uniform in-plane strain rate (linear velocity field) on an irregular mesh gives the same
    plane-stress state in every element and no residual force at the interior node (1e-4)."""
    model, X = irregular_patch(device)
    Gm = np.array([[1.0, 0.3, 0.0], [-0.1, -0.4, 0.0], [0.0, 0.0, 0.0]]) * 1e-3
    s = model.state()
    h = 1e-3
    s.v.assign(X @ Gm.T)
    s.dt.assign(np.array([h, h], np.float32))
    wc.ExplicitSolver(model).element_forces(s)
    D = 0.5 * (Gm + Gm.T) * h
    nu = 0.3
    c = E / (1 - nu**2)
    sxx, syy, sxy = c * (D[0, 0] + nu * D[1, 1]), c * (D[1, 1] + nu * D[0, 0]), E / (1 + nu) * D[0, 1]
    st = s.sh_stress.numpy().T[model.shell_point_rows()[:, 1]]  # mid-surface point, element frame (e1 along side 1-2)
    S = np.array([[sxx, sxy], [sxy, syy]])
    ref = np.abs(S).max()
    conn = np.array([[1, 2, 5, 4], [2, 3, 6, 5], [4, 5, 8, 7], [5, 6, 9, 8]]) - 1
    for e, c in enumerate(conn):
        d = X[c[1], :2] - X[c[0], :2]
        e1 = d / np.linalg.norm(d)
        R = np.array([e1, [-e1[1], e1[0]]])
        Sl = R @ S @ R.T
        assert np.abs(st[e, [0, 1, 3]] - [Sl[0, 0], Sl[1, 1], Sl[0, 1]]).max() < 1e-4 * ref
    f = s.f.numpy()
    assert np.linalg.norm(f[4]) < 1e-4 * np.abs(f).max()


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


@pytest.mark.parametrize("warp", [0.0, 1.5])
def test_spinning_shell_stays_unstrained(device, warp):
    """A shell patch (flat, and warped by 15% of its element size) spun rigidly by 90 degrees about a
    skew axis - nodes moved as x = R(t) X with chord velocities and the exact spin - stays
    stress-free: max stress below 1e-6 E."""
    model, X = irregular_patch(device, warp=warp)
    solver = wc.ExplicitSolver(model)
    s = model.state()
    axis, total, steps, h = np.array([1.0, 2.0, 0.5]), np.pi / 2, 1000, 1e-3
    wvec = axis / np.linalg.norm(axis) * total / (steps * h)
    s.dt.assign(np.array([h, h], np.float32))
    Xc = X - X.mean(axis=0)
    for n in range(1, steps + 1):
        R1, R0 = rotation(axis, total * n / steps), rotation(axis, total * (n - 1) / steps)
        s.x.assign(Xc @ R1.T)
        s.v.assign((Xc @ R1.T - Xc @ R0.T) / h)
        s.omega.assign(np.tile(wvec, (len(X), 1)).astype(np.float32))
        solver.element_forces(s)
    assert np.abs(s.sh_stress.numpy()).max() < 1e-6 * E


def test_warped_element_energy_balance(device):
    """Free vibration of warped shells (interior node 15% out of plane), stiffness hourglass:
    total energy constant within 1% over 3000 cycles."""
    B = wc.ModelBuilder()
    B.add_material_elastic(1, RHO, E, 0.3)
    B.add_section_shell(1, 1.0, nip=3)
    B.add_hourglass(1, 4, 0.05)
    B.add_part(1, 1, 1, hgid=1)
    xy = np.array([[0, 0], [5, 0], [10, 0], [0, 5], [6.2, 4.1], [10, 5], [0, 10], [5, 10], [10, 10]], float)
    z = np.zeros(9)
    z[4] = 1.5
    X = np.column_stack([xy, z])
    B.add_nodes(range(1, 10), X)
    B.add_shells([1, 2, 3, 4], 1, [[1, 2, 5, 4], [2, 3, 6, 5], [4, 5, 8, 7], [5, 6, 9, 8]])
    rng = np.random.default_rng(3)
    v = rng.normal(0.0, 0.05, (9, 3))
    v -= v.mean(axis=0)
    for i in range(9):
        B.set_initial_velocity([i + 1], v[i])
    B.controls.bulk_q1 = B.controls.bulk_q2 = 0.0
    model = B.finalize(device)
    snaps = []
    run_sampled(model, 1e9, every=10, max_cycles=3000, sample=lambda st, t: snaps.append(energy_snapshot(model, st)))
    e0 = 0.5 * float(np.sum(model.node_mass_host * np.einsum("ij,ij->i", v, v)))
    assert max(sn.internal for sn in snaps) > 0.2 * e0
    assert max(abs(sn.total / e0 - 1.0) for sn in snaps) < 0.01


def test_shell_erosion_keeps_energy(tmp_path, device):
    """A strip pulled to failure: shells erode at FAIL, their internal energy moves to the eroded
    column and the energy ratio stays within 2%."""
    def mat(B):
        B.add_material_piecewise_linear_plasticity(1, RHO, E, 0.3, sigy=0.3, etan=1.0, fail=0.05)

    B, nid, X = shell_strip(5, 1, L=50.0, b=10.0, t=1.0, material=mat, clamp=False)
    B.add_spc(nid[0, :], True, True, True, True, True, True)
    B.add_curve(1, [0.0, 0.05, 1e6], [0.0, 1.0, 1.0])
    B.add_prescribed_velocity(list(nid[-1, :]), 1, 1, 2.0)
    B.controls.end_time = 2.0
    model = B.finalize(device)
    res = wc.simulate(model, str(tmp_path))
    assert res.state.sh_failed.numpy().max() == 1
    from warpcrash.io.results import read_csv

    names, g = read_csv(str(tmp_path / "glstat.csv"))
    assert g[-1, names.index("eroded")] > 0.0
    assert np.all(np.abs(g[5:, names.index("energy_ratio")] - 1.0) < 0.02)


def test_bad_shell_and_beam_input():
    B = wc.ModelBuilder()
    with pytest.raises(wc.InputError, match=r"\*SECTION_SHELL 3: thickness T1 = 0"):
        B.add_section_shell(3, 0.0)
    with pytest.raises(wc.InputError, match=r"\*SECTION_SHELL 4: NIP = 12 out of range"):
        B.add_section_shell(4, 1.0, nip=12)
    with pytest.raises(wc.InputError, match=r"\*SECTION_BEAM 5 tube: dimensions"):
        B.add_section_beam(5, "tube", (10.0, 6.0))
    B.add_material_elastic(1, RHO, E, 0.3)
    B.add_section_shell(1, 1.0)
    B.add_part(1, 1, 1)
    B.add_nodes(range(1, 5), [[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]])
    B.add_shells([77], 1, [[1, 2, 3, 4]])  # all nodes on a line
    with pytest.raises(wc.InputError, match=r"\*ELEMENT_SHELL 77 \(part 1\): collapsed"):
        B.finalize("cpu")


def test_triangle_patch_and_element_results(device):
    """Degenerate-quad triangles (n3 = n4) under a uniform strain rate: the same stress in every
    triangle (1e-4), no residual at the interior node; element results report von Mises,
    plastic strain and thickness per shell."""
    from warpcrash.io.results import element_results

    B = wc.ModelBuilder()
    B.add_material_elastic(1, RHO, E, 0.0)
    B.add_section_shell(1, 1.5, nip=3)
    B.add_part(1, 1, 1)
    X = np.array([[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0], [4.0, 6.0, 0]], float)
    B.add_nodes(range(1, 6), X)
    B.add_shells([1, 2, 3, 4], 1, [[1, 2, 5], [2, 3, 5], [3, 4, 5], [4, 1, 5]])
    model = B.finalize(device)
    s = model.state()
    h = 1e-3
    s.v.assign(X * np.array([1e-3, 0.0, 0.0]))  # d_xx = 1e-3 /ms, nu = 0: sigma_xx = E d_xx h
    s.dt.assign(np.array([h, h], np.float32))
    wc.ExplicitSolver(model).element_forces(s)
    res = element_results(model, s)["shell"]
    assert np.allclose(res["von_mises"], E * 1e-6, rtol=1e-4)
    assert np.allclose(res["thickness"], 1.5) and np.all(res["eps_p"] == 0.0)
    f = s.f.numpy()
    assert np.linalg.norm(f[4]) < 1e-4 * np.abs(f).max()


@pytest.mark.parametrize("shape, dims, area, inertia", [
    ("rectangle", (10.0, 20.0), 200.0, 10.0 * 20.0**3 / 12),
    ("box", (50.0, 50.0, 2.0), 50.0**2 - 46.0**2, (50.0**4 - 46.0**4) / 12),
    ("circle", (10.0,), np.pi * 25.0, np.pi * 10.0**4 / 64),
    ("tube", (100.0, 3.0), np.pi * (50.0**2 - 47.0**2), np.pi * (100.0**4 - 94.0**4) / 64),
])
def test_beam_section_properties(shape, dims, area, inertia):
    """Section integration points reproduce the area and second moment of each shape (1e-9)."""
    from warpcrash.sections import beam_section_points

    y, z, w, A, Iy, Iz, J = beam_section_points(shape, dims)
    assert abs(A / area - 1.0) < 1e-9 and abs(Iy / inertia - 1.0) < 1e-9


def test_shell_thickness_update_follows_plastic_flow(device):
    """ISTUPD: a shell strip stretched plastically thins as t = t0 exp(eps_zz) with the plastic
    thickness strain -eps_p / 2 (incompressible flow, uniaxial stress) plus the elastic part: 1%."""
    def mat(B):
        B.add_material_piecewise_linear_plasticity(1, RHO, E, 0.3, sigy=0.2, etan=0.0)

    B = wc.ModelBuilder()
    mat(B)
    B.add_section_shell(1, 1.0, nip=3, thickness_update=True)
    B.add_part(1, 1, 1)
    B.add_nodes([1, 2, 3, 4], [[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0]])
    B.add_shells([1], 1, [[1, 2, 3, 4]])
    B.add_spc([1, 4], True, False, True, True, True, True)
    B.add_spc([1], False, True)
    B.add_spc([2, 3], False, False, True, True, True, True)
    B.add_curve(1, [0.0, 0.5, 1e6], [0.0, 1.0, 1.0])
    B.add_prescribed_velocity([2, 3], 1, 1, 0.2)
    B.controls.dt2ms = 0.0
    B.controls.mass_damping = 0.0
    model = B.finalize(device)
    solver, s = run_sampled(model, 8.0, every=200)
    ep = s.sh_eps_p.numpy().mean()
    assert ep > 0.1
    t = s.sh_thick.numpy()[0]
    eps_zz = -0.5 * ep - 0.3 * 0.2 / E  # plastic + elastic (sigma = sigma_y)
    assert abs(t / np.exp(eps_zz) - 1.0) < 0.01


def test_beam_fails_at_plastic_strain_and_keeps_energy(tmp_path, device):
    """A beam pulled axially fails once its plastic strain reaches FAIL; its internal energy moves
    to the eroded column and the energy ratio stays within 2%."""
    from warpcrash.io.results import read_csv

    def mat(B):
        B.add_material_piecewise_linear_plasticity(1, RHO, E, 0.3, sigy=0.25, etan=1.0, fail=0.05)

    B, xs = beam_cantilever(4, L=100.0, material=mat)
    B.add_curve(1, [0.0, 0.05, 1e6], [0.0, 1.0, 1.0])
    B.add_prescribed_velocity([len(xs)], 1, 1, 2.0)
    B.controls.end_time = 4.0
    model = B.finalize(device)
    res = wc.simulate(model, str(tmp_path))
    failed = res.state.bm_failed.numpy()
    assert failed.max() == 1
    eps = res.state.bm_eps_p.numpy()
    assert eps.max() >= 0.05
    names, g = read_csv(str(tmp_path / "glstat.csv"))
    assert g[-1, names.index("eroded")] > 0.0
    assert np.all(np.abs(g[5:, names.index("energy_ratio")] - 1.0) < 0.02)


def test_beam_mount_fails_at_its_plastic_strain(tmp_path, device):
    """An engine-mount beam (MAT_024, SIGY 0.3, ETAN 0.5 GPa, FAIL 0.1) pulled at 1 m/s breaks when a
    section point reaches eps_p = FAIL: at log strain ln(L/L0) = FAIL + sigma(FAIL)/E (3%: one time
    step of stretch), and the energy balance keeps its eroded energy (ratio within 1% after the first
    millisecond). Once every element has failed the step no longer has an element limit: it stays
    at its last value (this test found dt jumping to 1e30 there)."""
    import warpcrash as wc
    from warpcrash.io.results import read_csv

    b = wc.ModelBuilder()
    b.add_material_piecewise_linear_plasticity(1, 7.85e-6, 210.0, 0.3, sigy=0.3, etan=0.5, fail=0.1)
    b.add_section_beam(1, "circle", (10.0,))
    b.add_part(1, 1, 1)
    b.add_node(1, 0.0, 0.0, 0.0)
    b.add_node(2, 100.0, 0.0, 0.0)
    b.add_beams([1], 1, [[1, 2]], orientation=[(0.0, 0.0, 1.0)])
    b.add_spc([1], True, True, True, True, True, True)
    lc = b.add_curve(1, [0.0, 1e6], [1.0, 1.0])
    b.add_prescribed_velocity([2], 1, lc, 1.0)
    b.add_spc([2], False, True, True, True, True, True)
    b.controls.end_time = 15.0
    b.controls.glstat_dt = 0.05
    model = b.finalize(device)
    hist = []
    solver, s = run_sampled(model, 15.0, every=20, sample=lambda s, t: hist.append((t, int(s.bm_failed.numpy()[0]),
                                                                                   float(s.x.numpy()[1, 0]))))
    h = np.asarray(hist)
    k = np.argmax(h[:, 1] == 1)
    assert h[k, 1] == 1
    E, sy, et = 210.0, 0.3, 0.5
    hp = E * et / (E - et)
    strain = np.log(h[k, 2] / 100.0)
    assert abs(strain / (0.1 + (sy + hp * 0.1) / E) - 1.0) < 0.03
    res = wc.simulate(model, str(tmp_path))
    names, g = read_csv(str(tmp_path / "glstat.csv"))
    assert g[-1, names.index("eroded")] > 0.0
    late = g[:, 0] > 1.0  # the first 1 ms: the start of the prescribed motion dominates a tiny total
    assert np.all(np.abs(g[late, names.index("energy_ratio")] - 1.0) < 0.01)


def test_beam_section_points_give_the_same_state_however_they_are_split_over_threads(monkeypatch):
    """beam_section_stress runs one section point per thread on a GPU and runs of consecutive points
    on the CPU (solver.BEAM_CPU_POINTS); a run may cross from one beam to the next. Two cantilevers
    (box: 48 points, circle: 72) bent and pulled into plasticity and failure must give the same
    state bit for bit with 1, 7 (runs crossing beams) and 64 points per thread: each point's
    arithmetic and the resultants' summation order do not depend on the split."""
    import warpcrash.solver as solver_mod

    def mat(B):
        B.add_material_piecewise_linear_plasticity(1, RHO, E, 0.3, sigy=0.25, etan=1.0, fail=0.05)

    def model():
        B, xs = beam_cantilever(5, L=100.0, shape="box", dims=(10.0, 20.0, 2.0), material=mat)
        B.add_section_beam(2, "circle", (12.0,))
        B.add_part(2, 2, 1)
        ids = np.arange(101, 107)
        B.add_nodes(ids, np.stack([xs, 0 * xs + 50.0, 0 * xs], 1))
        B.add_beams(np.arange(101, 106), 2, np.stack([ids[:-1], ids[1:]], 1), np.array([0.0, 1.0, 0.0]))
        B.add_spc([101], True, True, True, True, True, True)
        B.add_curve(1, [0.0, 0.05, 1e6], [0.0, 1.0, 1.0])
        B.add_prescribed_velocity([len(xs)], 3, 1, 5.0)  # box tip: bending
        B.add_prescribed_velocity([106], 1, 1, 2.0)  # circle tip: pulled to failure
        return B.finalize("cpu")

    states = []
    for per in (1, 7, 64):
        monkeypatch.setattr(solver_mod, "BEAM_CPU_POINTS", per)
        m = model()
        sv = solver_mod.ExplicitSolver(m)
        s = m.state()
        sv.advance(s, 3000)
        states.append({k: getattr(s, k).numpy().copy() for k in ("x", "omega", "bm_stress", "bm_eps_p", "bm_ie", "bm_torque", "bm_failed")})
    assert states[0]["bm_eps_p"].max() > 0.05 and states[0]["bm_failed"].max() == 1  # the case is plastic and fails
    for other in states[1:]:
        for k, a in states[0].items():
            assert np.array_equal(a, other[k]), k


def test_shell_point_rows_interleave_each_warp_of_shells_and_use_every_row():
    """builder.shell_point_rows: every (shell, point) gets its own row and every row is used; in
    each aligned window of 32 shells (a warp) with one point count, point k of those shells fills
    consecutive rows (one coalesced access per point), for point counts changing mid-window."""
    from warpcrash.builder import SHELL_POINT_GROUP as G, shell_point_rows

    nips = np.array([5] * 40 + [3] * 7 + [1] * 3 + [5] * 70 + [2] * 5)
    off, stride, shell = shell_point_rows(nips)
    rows = np.concatenate([off[e] + np.arange(nips[e]) * stride[e] for e in range(len(nips))])
    assert np.array_equal(np.sort(rows), np.arange(nips.sum()))  # a bijection onto 0 .. total - 1
    assert np.array_equal(shell[rows], np.repeat(np.arange(len(nips)), nips))  # the inverse map
    for w0 in range(0, len(nips), G):
        e = np.arange(w0, min(w0 + G, len(nips)))
        for n in np.unique(nips[e]):
            run = e[nips[e] == n]
            if np.all(np.diff(run) == 1):
                for k in range(n):  # point k of the run's shells: consecutive rows
                    assert np.array_equal(np.diff(off[run] + k * stride[run]), np.ones(len(run) - 1))


def test_shell_stages_split_over_launches_give_the_same_state(monkeypatch):
    """Shells run one thread per shell through kinematics, integration points and resultants
    (shell_bt_forces), or in three launches (ExplicitSolver(shell_split=True): per shell, per point in
    runs of solver.SHELL_CPU_POINTS, per shell). Two strips (5 points, thickness update and stiffness
    damping; 3 points with triangles) bent and pulled into plasticity and failure must give the same
    state bit for bit both ways, with 1, 7 (runs crossing shells and parts) and 64 points per thread:
    the stages share their funcs, and the resultants sum the points in the same order."""
    import warpcrash.solver as solver_mod

    def mat(B):
        B.add_material_piecewise_linear_plasticity(1, RHO, E, 0.3, sigy=0.25, etan=1.0, fail=0.08)

    def model():
        B, nid, X = shell_strip(6, 2, L=60.0, b=20.0, t=1.0, material=mat, nip=5, ihq=4)
        B.add_section_shell(2, 1.5, nip=3, thickness_update=True)
        B.add_part(2, 2, 1, hgid=1)
        B.add_damping_part_stiffness(1, 2e-5)
        ids = 1000 + nid
        B.add_nodes(ids.ravel(), np.stack([X.ravel(), np.tile([0.0, 10.0, 20.0], 7) + 40.0, 0 * X.ravel()], 1))
        tris = [[ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i + 1, j + 1]] for i in range(6) for j in range(2)]
        tris += [[ids[i, j], ids[i + 1, j + 1], ids[i, j + 1], ids[i, j + 1]] for i in range(6) for j in range(2)]
        B.add_shells(np.arange(101, 101 + len(tris)), 2, tris)
        B.add_spc(ids[0, :], True, True, True, True, True, True)
        B.add_curve(1, [0.0, 0.05, 1e6], [0.0, 1.0, 1.0])
        B.add_prescribed_velocity(list(nid[-1, :]), 3, 1, 5.0)  # strip 1: bending
        B.add_prescribed_velocity(list(ids[-1, :]), 1, 1, 3.0)  # strip 2: pulled to failure
        return B.finalize("cpu")

    keys = ("x", "omega", "sh_stress", "sh_eps_p", "sh_ie", "sh_hge", "sh_hg", "sh_thick", "sh_failed")
    states = []
    for split, per in ((False, 64), (True, 1), (True, 7), (True, 64)):
        monkeypatch.setattr(solver_mod, "SHELL_CPU_POINTS", per)
        m = model()
        sv = solver_mod.ExplicitSolver(m, shell_split=split)
        s = m.state()
        sv.advance(s, 2500)
        states.append({k: getattr(s, k).numpy().copy() for k in keys})
    st = states[0]
    assert st["sh_eps_p"].max() > 0.08 and st["sh_failed"].max() == 1 and st["sh_failed"].min() == 0  # plastic, some fail
    assert np.abs(st["sh_thick"][12:] - 1.5).max() > 1e-3  # the thickness follows
    for other in states[1:]:
        for k, a in st.items():
            assert np.array_equal(a, other[k]), k


@pytest.mark.parametrize("uniform", [False, True])
@pytest.mark.parametrize("kind", ["shell", "beam"])
def test_mass_scaled_shells_and_beams_reach_the_target_step_and_vibrate_slower(kind, uniform, device):
    """*CONTROL_TIMESTEP DT2MS on shells and beams (LS-DYNA's DT2MS < 0): every element's dt (shell
    L_s / c, beam L / c) is below |DT2MS|, so each gets the density factor f = (|DT2MS| / dt)^2.
    Checked: the added mass (f - 1) m (1e-5: float32 factor), the step the solver then takes,
    TSSFAC |DT2MS| (1e-4: the geometry moves a little), and the first bending frequency of the
    scaled cantilever, Euler-Bernoulli omega_1 / sqrt(f) (3% shells, 2% beams: the unscaled tests'
    tolerances). With stiffness damping (shells) the element dt is sqrt(tau^2 + beta^2) - beta and
    the step still TSSFAC |DT2MS| (1e-4). ``uniform`` (LS-DYNA's DT2MS > 0): |DT2MS| = 0.6 dt, so
    every element loses mass (f = 0.36, the added mass negative) and vibrates faster."""
    if kind == "shell":
        B, nid, X = shell_strip(20, 4)
        dt0, mass0 = (L_S / 20) / np.sqrt(E / RHO), RHO * L_S * A_S  # L_s = A / longest side = 5 mm
        tip_ids, x_of = nid[-1, :], dict(zip(nid.ravel(), X.ravel()))
        I, A, L, target = I_S, A_S, L_S, 2e-3
    else:
        B, xs = beam_cantilever(20)
        dt0, mass0 = (L_B / 20) / np.sqrt(E / RHO), RHO * L_B * A_B
        tip_ids, x_of = [len(xs)], dict(zip(range(1, len(xs) + 1), xs))
        I, A, L, target = I_B, A_B, L_B, 4e-3
    for n, x in x_of.items():
        B.set_initial_velocity([n], (0.0, 0.0, 0.01 * (x / L) ** 2))
    if uniform:
        target = 0.6 * dt0
    B.controls.dt2ms, B.controls.dt2ms_uniform = target, uniform
    model = B.finalize(device)
    f = (target / dt0) ** 2
    step = B.controls.tssfac * target
    assert f < 0.4 if uniform else f > 2.0
    assert abs(model.added_mass_per_part[0] / ((f - 1.0) * mass0) - 1.0) < 1e-5
    assert abs(model.total_mass / (f * mass0) - 1.0) < 1e-5
    tip = np.nonzero(np.isin(model.node_ids, tip_ids))[0]
    w1 = first_bending_omega(I, A, L) / np.sqrt(f)
    steps = []
    w = measured_omega(model, tip, 2.5 * 2 * np.pi / w1, on_state=lambda s: steps.append(float(s.dt.numpy()[1])))
    assert np.allclose(steps[1:], step, rtol=1e-4)
    assert abs(w / w1 - 1.0) < (0.03 if kind == "shell" else 0.02)
    if kind == "shell":
        B.add_damping_part_stiffness(1, 0.3 * dt0)
        solver, s = run_sampled(B.finalize(device), 10 * target, every=5)
        assert abs(float(s.dt.numpy()[1]) / step - 1.0) < 1e-4


def cst_membrane_step_bound(P, E_, nu, rho, t):
    """2 / omega_max of one constant-strain triangle (plane stress, lumped mass rho t A / 3 per
    node): the element eigenvalue bound, below every mesh's stable step (Irons' theorem)."""
    x, y = P[:, 0], P[:, 1]
    A = 0.5 * ((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]))
    b, c = np.array([y[1] - y[2], y[2] - y[0], y[0] - y[1]]), np.array([x[2] - x[1], x[0] - x[2], x[1] - x[0]])
    Bm = np.zeros((3, 6))
    Bm[0, 0::2], Bm[1, 1::2], Bm[2, 0::2], Bm[2, 1::2] = b, c, c, b
    Bm /= 2.0 * A
    D = E_ / (1.0 - nu * nu) * np.array([[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, 0.5 * (1.0 - nu)]])
    K = t * A * Bm.T @ D @ Bm
    return 2.0 / np.sqrt(np.linalg.eigvalsh(K / (rho * t * A / 3.0)).max())


@pytest.mark.parametrize("shape", ["right", "equilateral"])
def test_triangle_step_is_the_smallest_altitude_and_stable(shape, device):
    """LS-DYNA's shell step L_s / c with L_s = (1 + beta) A / longest side, beta = 1 for triangles
    (twice the quads' A / longest side: the triangle's smallest altitude). Independent check: each
    triangle's step against its own element eigenvalue bound 2 / omega_max (numpy, CST membrane):
    between 1.0 and 1.25 times it (the formula gives 1.08 for right and 1.21 for equilateral
    triangles; the quads' A / longest side gives 1.14 for a square; A / longest side for triangles
    was 0.54-0.60 of it, half the step). The bound is conservative for a mesh, so the run decides:
    a free triangulated plate with random velocities at TSSFAC 0.9 keeps its total energy within
    1% over 3000 cycles (an unstable step grows without bound). Both halves fail without the
    triangles' mass in thirds: with a quarter per corner (the merged node n3 = n4 taking half) the
    step 2 A / longest side ran away within 3000 cycles (checked)."""
    nu, t = 0.3, 1.0
    B = wc.ModelBuilder()
    B.add_material_elastic(1, RHO, E, nu)
    B.add_section_shell(1, t, nip=3)
    B.add_part(1, 1, 1)
    n, h = 6, 10.0
    if shape == "right":
        xy = np.array([[i * h, j * h] for j in range(n + 1) for i in range(n + 1)])
    else:  # rows offset by half a side: equilateral triangles
        xy = np.array([[(i + 0.5 * (j % 2)) * h, j * h * np.sqrt(3.0) / 2.0] for j in range(n + 1) for i in range(n + 1)])
    gid = np.arange(len(xy)).reshape(n + 1, n + 1)
    tris = []
    for j in range(n):
        for i in range(n):
            a, b, c, d = gid[j, i], gid[j, i + 1], gid[j + 1, i + 1], gid[j + 1, i]
            if shape == "equilateral" and j % 2 == 0:
                tris += [[a, b, d], [b, c, d]]
            else:
                tris += [[a, b, c], [a, c, d]]
    tris = np.array(tris)
    B.add_nodes(np.arange(1, len(xy) + 1), np.column_stack([xy, np.zeros(len(xy))]))
    B.add_shells(np.arange(1, len(tris) + 1), 1, np.column_stack([tris, tris[:, 2]]) + 1)
    rng = np.random.default_rng(5)
    v = rng.normal(0.0, 0.05, (len(xy), 3))
    v -= v.mean(axis=0)
    for i in range(len(xy)):
        B.set_initial_velocity([i + 1], v[i])
    B.controls.bulk_q1 = B.controls.bulk_q2 = 0.0
    model = B.finalize(device)
    bound = np.array([cst_membrane_step_bound(xy[tr], E, nu, RHO, t) for tr in tris])
    m_third = np.zeros(len(xy))  # a third of each triangle's mass at each of its nodes
    np.add.at(m_third, tris.ravel(), np.repeat(RHO * t * 0.5 * np.abs(np.cross(xy[tris[:, 1]] - xy[tris[:, 0]], xy[tris[:, 2]] - xy[tris[:, 0]])) / 3.0, 3))
    assert np.allclose(model.node_mass_host, m_third, rtol=1e-6)
    snaps = []
    solver, s = run_sampled(model, 1e9, every=1, max_cycles=1)
    ratio = s.elem_dt.numpy()[: len(tris)] / bound
    assert ratio.min() >= 1.0 and ratio.max() <= 1.25, (ratio.min(), ratio.max())
    for _ in range(300):
        solver.advance(s, 10)
        snaps.append(energy_snapshot(model, s))
    e0 = 0.5 * float(np.sum(model.node_mass_host * np.einsum("ij,ij->i", v, v)))
    assert max(sn.internal for sn in snaps) > 0.2 * e0
    assert max(abs(sn.total / e0 - 1.0) for sn in snaps) < 0.01


def _mixed_distorted_model(device, dt2ms: float = 0.0, beta: float = 0.0):
    """Every element type of the builder's mass scaling, distorted: a hex block, quads and
    triangles (one part with stiffness damping beta), beams of uneven lengths; nodes moved at
    random by up to 20% of the element size. Separate parts, at rest, no gravity."""
    rng = np.random.default_rng(11)
    B = wc.ModelBuilder()
    B.add_material_elastic(1, RHO, E, 0.3)
    B.add_material_elastic(2, 2.7e-6, 70.0, 0.33)
    B.add_section_solid(1)
    B.add_section_shell(2, 1.5, nip=3)
    B.add_section_beam(3, "box", (20.0, 30.0, 2.0))
    B.add_part(1, 1, 1)
    B.add_part(2, 2, 2)
    B.add_part(3, 3, 1)
    h, nid = 10.0, 1
    g = np.array([[i, j, k] for k in range(3) for j in range(4) for i in range(4)], float) * h
    g += rng.uniform(-0.2, 0.2, g.shape) * h
    B.add_nodes(np.arange(nid, nid + len(g)), g)
    gid = np.arange(nid, nid + len(g)).reshape(3, 4, 4)
    nid += len(g)
    hexes = [[gid[k, j, i], gid[k, j, i + 1], gid[k, j + 1, i + 1], gid[k, j + 1, i],
              gid[k + 1, j, i], gid[k + 1, j, i + 1], gid[k + 1, j + 1, i + 1], gid[k + 1, j + 1, i]]
             for k in range(2) for j in range(3) for i in range(3)]
    B.add_solids(np.arange(1, len(hexes) + 1), 1, np.array(hexes))
    p = np.array([[i * h, j * h, 100.0] for j in range(5) for i in range(5)], float)
    p[:, :2] += rng.uniform(-0.2, 0.2, (len(p), 2)) * h
    B.add_nodes(np.arange(nid, nid + len(p)), p)
    pid = np.arange(nid, nid + len(p)).reshape(5, 5)
    nid += len(p)
    quads = [[pid[j, i], pid[j, i + 1], pid[j + 1, i + 1], pid[j + 1, i]] for j in range(2) for i in range(4)]
    tris = [[pid[j, i], pid[j, i + 1], pid[j + 1, i + 1], pid[j + 1, i + 1]] for j in range(2, 4) for i in range(4)]
    tris += [[pid[j, i], pid[j + 1, i + 1], pid[j + 1, i], pid[j + 1, i]] for j in range(2, 4) for i in range(4)]
    B.add_shells(np.arange(1, len(quads) + len(tris) + 1), 2, np.array(quads + tris))
    xb = np.concatenate([[0.0], np.cumsum(rng.uniform(5.0, 25.0, 6))])
    B.add_nodes(np.arange(nid, nid + len(xb)), np.column_stack([xb, np.full(len(xb), -50.0), np.zeros(len(xb))]))
    B.add_beams(np.arange(1, len(xb)), 3, np.column_stack([np.arange(nid, nid + len(xb) - 1), np.arange(nid + 1, nid + len(xb))]),
                orientation=np.tile([0.0, 0.0, 1.0], (len(xb) - 1, 1)))
    if beta > 0.0:
        B.add_damping_part_stiffness(2, beta)
    B.controls.dt2ms = dt2ms
    return B.finalize(device)


def test_mass_scaling_matches_every_kernel_step_on_a_distorted_mixed_mesh(device):
    """The builder's numpy element steps (for DT2MS's density factors) repeat the kernels'
    (hex volume / largest face, shell L_s = A / longest side, 2 A / longest side for triangles,
    with stiffness damping, beam L / c). Independent check of the two against each other on every
    element type at once, distorted: with DT2MS at 1.5 x the largest element step every element is
    scaled, so every element's own step (the kernels', after two cycles at rest; a hex's with the
    linear bulk viscosity, as in every cycle) must come out at |DT2MS| (2e-4: float32 steps and factors; a formula
    that differs between builder and kernel misses by the ratio of the two, e.g. 2x for triangles)."""
    m0 = _mixed_distorted_model(device)
    solver, s = run_sampled(m0, 1e9, every=3, max_cycles=3)
    n = m0.hex_count + m0.shell_count + len(m0.bm_part_host)
    dt0 = s.elem_dt.numpy()[:n]
    assert dt0.max() / dt0.min() > 3.0  # the mesh's steps differ: each element gets its own factor
    target = 1.5 * float(dt0.max())
    m1 = _mixed_distorted_model(device, dt2ms=-target, beta=0.2 * float(dt0.min()))
    assert m1.added_mass_per_part.min() > 0.0
    solver, s = run_sampled(m1, 1e9, every=3, max_cycles=3)
    dt1 = s.elem_dt.numpy()[:n]
    assert np.allclose(dt1, target, rtol=2e-4), (dt1.min() / target, dt1.max() / target)
    assert float(s.dt.numpy()[1]) == pytest.approx(m1.controls.tssfac * target, rel=2e-4)


def test_null_shells_carry_mass_and_contact_but_no_stress(tmp_path):
    """*MAT_NULL shells (LS-DYNA's contact skins): a 0.1 mm null-shell plate (ro 7.85e-6, YM 70 GPa,
    PR 0.3) beside a 1 mm steel plate. Read from a deck (written and read back):
    - its mass is rho t A (1e-6) and it adds nothing to the time step: the model's dt is the
      steel plate's alone, bit for bit (its 5 mm shells step at 0.83 us; the null plate's 2.5 mm
      shells would at 0.72 us if they had YM's stiffness);
    - it carries no stress: launched with a bending velocity field v_z = 0.01 x, every node moves
      on at its velocity, x = x0 + v0 t (1e-9 mm), no internal energy;
    - its YM, PR set its SOFT = 0 contact stiffness: a 1 kg point mass resting on it (the plate
      held by SPCs) under gravity sinks by m g / k, k = SLSFAC K A / max diagonal with K the bulk
      modulus of YM, PR (1%).
    A solid part of *MAT_NULL is refused naming the part."""
    from test_contact import G, plate

    from helpers import run_sampled

    from warpcrash.io.keyword import read, write

    def build(resting):
        b = wc.ModelBuilder()
        b.add_material_null(2, 7.85e-6, 70.0, 0.3)
        b.add_section_shell(2, 0.1, nip=1)
        b.add_part(2, 2, 2)
        xs = np.linspace(0.0, 20.0, 9)  # 2.5 mm shells: as YM, RO they would step at 0.72 us, the steel's 0.83
        X, Y = np.meshgrid(xs, xs, indexing="ij")
        ids = 1000 + np.arange(81).reshape(9, 9)
        b.add_nodes(ids.ravel(), np.stack([X.ravel(), Y.ravel(), 0 * X.ravel()], 1))
        b.add_shells(5000 + np.arange(64), 2, [[ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]]
                                              for i in range(8) for j in range(8)])
        if resting:
            b.add_spc(ids.ravel(), True, True, True, True, True, True)
            b.add_node(1, 6.25, 6.25, 0.05)  # over a segment's centre
            b.add_mass(1, 1, 1.0)
            b.add_contact(1, "nodes_to_surface", slave_nodes=[1], master_parts=[2], soft=0, sfm=0.1)
            b.set_gravity(0.0, 0.0, -G, lcid=b.add_curve(9, [0.0, 2.0, 1e6], [0.0, 1.0, 1.0]))
            b.controls.mass_damping = 1.0
            b.controls.dt_max = 0.01  # null shells set no step: nothing else does here
        else:
            b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
            plate(b, 1, 4, 20.0, 50.0, 1, 1)
            for n, xx in zip(ids.ravel(), X.ravel()):
                b.set_initial_velocity([int(n)], (0.0, 0.0, 0.01 * xx))
        return b, ids

    b, ids = build(False)
    write(b.finalize("cpu"), str(tmp_path / "null.k"))
    assert "*MAT_NULL" in (tmp_path / "null.k").read_text()
    model = read(str(tmp_path / "null.k")).finalize("cpu")
    rows = np.nonzero(np.isin(model.node_ids, ids.ravel()))[0]
    assert abs(model.node_mass_host[rows].sum() / (7.85e-6 * 0.1 * 400.0) - 1.0) < 1e-6
    bs = wc.ModelBuilder()
    bs.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    plate(bs, 1, 4, 20.0, 50.0, 1, 1)
    alone = bs.finalize("cpu")
    s_alone, s = alone.state(), model.state()
    sol_alone, sol = wc.ExplicitSolver(alone), wc.ExplicitSolver(model)
    sol_alone.advance(s_alone, 3)
    sol.advance(s, 3)
    assert s.dt.numpy()[1] == s_alone.dt.numpy()[1]
    sol.advance(s, 200)
    t = float(s.time.numpy()[0])
    x, x0, v0 = s.x.numpy()[rows], model.x0.numpy()[rows], model.v0.numpy()[rows]
    assert np.abs(x - (x0 + v0 * t)).max() < 1e-9 and np.abs(v0[:, 2]).max() == pytest.approx(0.2)
    null_shells = np.isin(model.shell_ids, 5000 + np.arange(64))
    assert null_shells.sum() == 64 and np.all(s.sh_ie.numpy()[null_shells] == 0.0)

    b, ids = build(True)
    model = b.finalize("cpu")
    _, s = run_sampled(model, 15.0, every=500)
    K = 70.0 / (3.0 * (1.0 - 2.0 * 0.3))
    k = 0.1 * 0.1 * K * 6.25 / np.sqrt(12.5)  # SLSFAC SFM K A / diagonal: m g / k = 0.0095 mm, within 0.05
    node = int(np.nonzero(model.node_ids == 1)[0][0])
    pen = 0.05 - s.x.numpy()[node, 2]  # the contact surface at half the thickness
    assert abs(pen / (1.0 * G / k) - 1.0) < 0.01, (pen, G / k)

    bad = wc.ModelBuilder()
    bad.add_material_null(1, 1e-6)
    bad.add_section_solid(1)
    bad.add_part(7, 1, 1)
    from warpcrash.mesh import add_hex_block
    add_hex_block(bad, 7, 1, 1, 1, (1.0, 1.0, 1.0))
    with pytest.raises(wc.InputError, match=r"\*PART 7: \*MAT_NULL 1 cannot be used by solid elements"):
        bad.finalize("cpu")
