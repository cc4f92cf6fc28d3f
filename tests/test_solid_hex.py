"""Hexahedron kernel checks: geometry, energy conservation, objectivity, hourglass control."""
import numpy as np
import pytest

import warpcrash as wc
from helpers import run_sampled
from warpcrash.io.results import energy_snapshot
from warpcrash.mesh import add_hex_block

RHO, E = 7.85e-6, 210.0


def elastic_block(device, n=3, nu=0.3, size=10.0, ihq=1):
    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, nu)
    b.add_section_solid(1)
    b.add_hourglass(1, ihq, 0.05)
    b.add_part(1, 1, 1, hgid=1)
    nids, xyz, grid = add_hex_block(b, 1, n, n, n, (size, size, size))
    return b, nids, xyz, grid


def test_distorted_hex_volume_and_gradient(device):
    """Mean-gradient B of a distorted hex: sum_a x_a (x) B_a = I (exact for linear fields) and the
    volume equals that of the 12-tetrahedron split of the trilinear solid's hull... here against
    the divergence theorem: V = 1/3 sum over faces of int x.n dA (bilinear faces, 3x3 Gauss)."""
    rng = np.random.default_rng(1)
    base = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float)
    X = base * [3.0, 2.0, 1.5] + rng.uniform(-0.25, 0.25, (8, 3))
    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, 0.3)
    b.add_section_solid(1)
    b.add_part(1, 1, 1)
    b.add_nodes(np.arange(1, 9), X)
    b.add_solid(1, 1, np.arange(1, 9))
    model = b.finalize(device)
    faces = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]  # outward
    g, w = np.polynomial.legendre.leggauss(3)
    V = 0.0
    for f in faces:
        P = X[f]
        for i, s in enumerate(g):
            for j, t in enumerate(g):
                N = 0.25 * np.array([(1 - s) * (1 - t), (1 + s) * (1 - t), (1 + s) * (1 + t), (1 - s) * (1 + t)])
                dNs = 0.25 * np.array([-(1 - t), (1 - t), (1 + t), -(1 + t)])
                dNt = 0.25 * np.array([-(1 - s), -(1 + s), (1 + s), (1 - s)])
                x = N @ P
                nrm = np.cross(dNs @ P, dNt @ P)
                V += w[i] * w[j] * x @ nrm / 3.0
    vol0 = model.hex_vol0.numpy()[0]
    assert abs(vol0 / V - 1.0) < 1e-5  # float32 kernel
    assert abs(model.total_mass / (RHO * V) - 1.0) < 1e-5
    # a linear velocity field v = G x gives exactly D = sym(G): one cycle's stress is the Hooke response
    Gm = np.array([[1.0, 0.2, 0.0], [0.0, -0.5, 0.3], [0.1, 0.0, 0.4]]) * 1e-3
    s = model.state()
    s.v.assign((X @ Gm.T).astype(np.float64))
    s.dt.assign(np.array([1e-4, 1e-4], np.float32))
    solver = wc.ExplicitSolver(model)
    solver.element_forces(s)
    D = 0.5 * (Gm + Gm.T) * 1e-4
    lam, mu = E * 0.3 / (1.3 * 0.4), E / 2.6
    sig = lam * np.trace(D) * np.eye(3) + 2 * mu * D
    expected = np.array([sig[0, 0], sig[1, 1], sig[2, 2], sig[0, 1], sig[1, 2], sig[2, 0]])
    got = s.stress.numpy()[0]
    # Jaumann spin adds nothing (initial stress is zero)
    assert np.allclose(got, expected, rtol=1e-4, atol=1e-6 * np.abs(expected).max())


def test_degenerate_wedge_and_tet_volumes(device):
    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, 0.3)
    b.add_section_solid(1)
    b.add_part(1, 1, 1)
    b.add_nodes(range(1, 7), [[0, 0, 0], [2, 0, 0], [0, 3, 0], [0, 0, 4], [2, 0, 4], [0, 3, 4]])
    b.add_solid(1, 1, [1, 2, 3, 4, 5, 6])  # wedge: 1/2 * 2 * 3 * 4 = 12
    b.add_nodes(range(11, 15), [[10, 0, 0], [12, 0, 0], [10, 3, 0], [10, 0, 4]])
    b.add_solid(2, 1, [11, 12, 13, 14])  # tet: 2*3*4/6 = 4
    model = b.finalize(device)
    assert np.allclose(model.hex_vol0.numpy(), [12.0, 4.0], rtol=1e-5)


@pytest.mark.parametrize("bulk_viscosity, tol", [(False, 0.005), (True, 0.01)])
def test_elastic_block_energy_conserved_2000_cycles(device, bulk_viscosity, tol):
    """Free vibration of an elastic block (viscous hourglass control, its work kept as hourglass
    energy): total energy constant within 0.5% over 2000 cycles. With the default bulk viscosity
    its work is kept in internal energy, but dt then switches by ~6% whenever all elements pass
    from compression to expansion, and the variable-step leapfrog's kinetic-energy measure
    1/2 m v^{n-1/2}.v^{n+1/2} is exact only for constant dt: 1% there (measured 0.52%)."""
    b, nids, xyz, grid = elastic_block(device, n=6, ihq=1)
    v = np.zeros_like(xyz)
    v[:, 0] = 0.5 * np.cos(np.pi * xyz[:, 0] / 10.0)  # first free-free axial mode (no net momentum)
    v[:, 1] = 0.2 * np.cos(np.pi * xyz[:, 1] / 10.0)
    for i, nid in enumerate(nids):
        b.set_initial_velocity([nid], v[i])
    if not bulk_viscosity:
        b.controls.bulk_q1 = b.controls.bulk_q2 = 0.0
    model = b.finalize(device)
    snaps = []
    solver, s = run_sampled(model, 1e9, max_cycles=2000, sample=lambda st, t: snaps.append(energy_snapshot(model, st)), every=1)
    assert int(s.cycle.numpy()[0]) == 2000
    ke0 = 0.5 * float(np.sum(model.node_mass_host * np.einsum("ij,ij->i", v, v)))
    assert max(sn.internal for sn in snaps) > 0.5 * ke0  # kinetic energy really turns into strain energy
    err = max(abs(sn.total / ke0 - 1.0) for sn in snaps)
    assert err < tol


def test_rigid_translation_creates_no_stress(tmp_path, device):
    b, nids, xyz, grid = elastic_block(device)
    b.set_initial_velocity("all", (3.0, -2.0, 1.0))
    b.controls.end_time = 0.05
    model = b.finalize(device)
    res = wc.simulate(model, str(tmp_path))
    assert np.abs(res.state.stress.numpy()).max() < 1e-9
    assert abs(res.state.x.numpy()[0, 0] - xyz[0, 0] - 3.0 * res.summary["simulated_time"]) < 1e-9


def rotation_z(theta):
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def drive_rigid_rotation(model, s, X, total_angle, steps, dt):
    """Move the mesh as a rigid body (x^n = R_n X, v^{n-1/2} the chord velocity) and run the
    element stage each step, as the cycle does."""
    solver = wc.ExplicitSolver(model)
    s.dt.assign(np.array([dt, dt], np.float32))
    for n in range(1, steps + 1):
        R1, R0 = rotation_z(total_angle * n / steps), rotation_z(total_angle * (n - 1) / steps)
        s.x.assign(X @ R1.T)
        s.v.assign((X @ R1.T - X @ R0.T) / dt)
        solver.element_forces(s)


def test_rigid_rotation_objectivity(device):
    """A rigid rotation of 90 deg creates no stress; a pre-stressed body's stress turns with it
    (sigma_xx -> sigma_yy), as an objective (Jaumann) update must. 1% tolerance: the Jaumann rate
    integrated with 1000 first-order steps."""
    b, nids, xyz, grid = elastic_block(device, n=2)
    model = b.finalize(device)
    X = xyz - xyz.mean(axis=0)
    s = model.state()
    drive_rigid_rotation(model, s, X, np.pi / 2, 1000, 1e-4)
    assert np.abs(s.stress.numpy()).max() < 1e-7 * E
    assert np.abs(s.ie.numpy()).max() < 1e-12
    s2 = model.state()
    pre = np.zeros((model.hex_count, 6), np.float32)
    pre[:, 0] = 0.1
    s2.stress.assign(pre)
    drive_rigid_rotation(model, s2, X, np.pi / 2, 1000, 1e-4)
    sig = s2.stress.numpy()
    assert np.allclose(sig[:, 1], 0.1, rtol=0.01)
    assert np.abs(sig[:, [0, 2, 3, 4, 5]]).max() < 0.01 * 0.1


def test_cantilever_hourglass_energy_below_10_percent(device):
    """Coarse hex cantilever (20 x 2 x 4 elements, stiffness hourglass IHQ 4, QM 0.05) under its own
    weight, damped to rest: hourglass energy < 10% of internal energy, and the tip deflection within
    10% of Timoshenko beam theory (one-point hexes, 4 through the depth, are 5-10% stiff here)."""
    L, w, h = 200.0, 20.0, 20.0
    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, 0.0)
    b.add_section_solid(1)
    b.add_hourglass(1, 4, 0.05)
    b.add_part(1, 1, 1, hgid=1)
    nids, xyz, grid = add_hex_block(b, 1, 20, 2, 4, (L, w, h))
    b.add_spc(nids[grid[:, 0] == 0])
    g = 0.05
    b.add_curve(1, [0.0, 2.0, 1e6], [0.0, 1.0, 1.0])
    b.set_gravity(0.0, 0.0, -g, lcid=1)
    b.controls.mass_damping = 0.05
    model = b.finalize(device)
    solver, s = run_sampled(model, 30.0, every=200)
    snap = energy_snapshot(model, s)
    assert snap.kinetic < 0.01 * snap.internal  # at rest
    assert snap.hourglass < 0.10 * snap.internal
    tip = (s.x.numpy()[:, 2] - xyz[:, 2])[grid[:, 0] == 20].mean()
    q, I, G, A = RHO * w * h * g, w * h**3 / 12.0, E / 2.0, w * h
    w_timoshenko = q * L**4 / (8 * E * I) + q * L**2 / (2 * (5.0 / 6.0) * G * A)
    assert abs(-tip / w_timoshenko - 1.0) < 0.10


def test_tetrahedra_in_lsdyna_8_node_form_have_their_volume(tmp_path):
    """*ELEMENT_SOLID tetrahedra written as LS-DYNA documents them, N1 N2 N3 N4 N4 N4 N4 N4: a
    10 mm cube cut into 5 tets (four corner tets of 1/6 and the central one of 1/3 of the cube)
    has the cube's volume and mass, each tet its own V = |det(x2 - x1, x3 - x1, x4 - x1)| / 6
    (1e-6; read as a hex, that form gave half of each). Uniform stretching (every node
    prescribed along v = eps_dot x) gives every tet the same stress, the uniaxial-strain one:
    sigma_xx = (lambda + 2 mu) eps, sigma_yy = sigma_zz = lambda eps (1e-4; a linear field is
    exact in any element). Through a deck."""
    from warpcrash.io.keyword import read

    c = np.array([(x, y, z) for z in (0, 10) for y in (0, 10) for x in (0, 10)], float)  # ids 1..8
    # corners 1 (0,0,0) .. 8 (10,10,10): x fastest
    tets = [(1, 2, 3, 5), (2, 4, 3, 8), (2, 6, 8, 5), (3, 8, 7, 5), (2, 3, 5, 8)]
    lines = ["*KEYWORD", "*MAT_ELASTIC", "1,7.85e-6,210.0,0.3", "*SECTION_SOLID", "1,1", "*PART", "tets", "1,1,1",
             "*NODE"] + [f"{i + 1},{p[0]},{p[1]},{p[2]}" for i, p in enumerate(c)] + ["*ELEMENT_SOLID"]
    lines += [f"{k + 1},1,{a},{b},{cc},{d},{d},{d},{d},{d}" for k, (a, b, cc, d) in enumerate(tets)]
    (tmp_path / "tets.k").write_text("\n".join(lines + ["*END", ""]))
    model = read(str(tmp_path / "tets.k")).finalize("cpu")
    vol = model.hex_vol0.numpy()
    ref = [abs(np.linalg.det(np.stack([c[b - 1] - c[a - 1], c[cc - 1] - c[a - 1], c[d - 1] - c[a - 1]]))) / 6.0
           for a, b, cc, d in tets]
    assert np.allclose(vol, ref, rtol=1e-6) and abs(vol.sum() / 1000.0 - 1.0) < 1e-6
    assert abs(model.node_mass_host.sum() / (7.85e-6 * 1000.0) - 1.0) < 1e-6

    b = read(str(tmp_path / "tets.k"))
    rate = 1e-3  # 1/ms
    lc = b.add_curve(9, [0.0, 1e6], [1.0, 1.0])
    for i, p in enumerate(c):
        b.add_prescribed_velocity([i + 1], 1, lc, rate * p[0]) if p[0] > 0 else b.add_spc([i + 1], True, False, False)
        b.add_spc([i + 1], False, True, True)
    model = b.finalize("cpu")
    s = model.state()
    wc.ExplicitSolver(model).advance(s, 200)
    # the stresses are those of x^n, a step behind the state's positions x^(n+1)
    x_n = s.x.numpy()[1, 0] - float(s.dt.numpy()[1]) * s.v.numpy()[1, 0]
    eps = np.log(x_n / 10.0)
    lam, mu = 210.0 * 0.3 / (1.3 * 0.4), 210.0 / 2.6
    sig = s.stress.numpy()
    assert np.allclose(sig[:, 0], (lam + 2 * mu) * eps, rtol=1e-4)
    assert np.allclose(sig[:, 1:3], lam * eps, rtol=1e-4) and np.abs(sig[:, 3:]).max() < 1e-6 * mu * eps


def test_bulk_viscosity_step_is_continuous_and_not_decided_by_rounding(device):
    """The stable step with the default bulk viscosity (Q1 1.5, Q2 0.06) against the formula
    dt = L / (Q + sqrt(Q^2 + c^2)), Q = Q2 c + Q1 L |trD| in compression and Q2 c otherwise
    (L = V / largest face = the 5 mm cube's edge, c the dilatational wave speed; LS-DYNA takes
    Q = 0 outside compression, a 6% jump at trD = 0):
    - a block at rest whose velocities carry noise of float32 rounding at 22 mm/ms (1e-5 mm/ms,
      rates of either sign): every element steps at Q = Q2 c (1e-5: float32), whichever sign its
      rounding has (with the sign deciding, about half took the 6% longer step);
    - compressed and stretched at |trD| = 1e-3 c / L (uniform): Q2 c + Q1 L |trD|, and Q2 c (1e-5)."""
    from warpcrash.solver import ExplicitSolver
    import warp as wp

    b, nids, xyz, grid = elastic_block(device, n=4, size=20.0, ihq=1)
    model = b.finalize(device)
    nu = 0.3
    c = np.sqrt(E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu) * RHO))
    L = 5.0
    rate = 1e-3 * c / L
    rng = np.random.default_rng(5)
    cases = ((1e-5 * rng.standard_normal(xyz.shape), 0.0), (-(rate / 3.0) * (xyz - 10.0), -rate),
             ((rate / 3.0) * (xyz - 10.0), rate))
    for v, trD in cases:
        solver = ExplicitSolver(model)
        s = model.state()
        wp.copy(s.v, wp.array(v, dtype=wp.vec3d, device=device))
        wp.copy(s.dt, wp.array(np.array([1e-6, 1e-6], np.float32), dtype=float, device=device))  # (not the first cycle)
        solver.element_forces(s)
        Q = 0.06 * c + (1.5 * L * abs(trD) if trD < 0.0 else 0.0)
        assert np.allclose(s.elem_dt.numpy()[:model.hex_count], L / (Q + np.sqrt(Q * Q + c * c)), rtol=1e-5), trD
