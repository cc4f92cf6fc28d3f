"""Rigid bodies (*MAT_RIGID, merging, nodal rigid bodies, extra nodes) and penalty joints against
closed-form mechanics."""
import numpy as np
import pytest

import warpcrash as wc
from helpers import run_sampled
from warpcrash.io.results import energy_snapshot, read_csv
from warpcrash.mesh import add_hex_block

G = 9.81e-3


def rigid_box(b, pid, mid, n, size, origin, first_node=1, first_elem=1, ro=7.85e-6, **con):
    b.add_material_rigid(mid, ro, **con)
    b.add_section_solid(mid)
    b.add_part(pid, mid, mid)
    return add_hex_block(b, pid, *n, size, origin=origin, first_node=first_node, first_element=first_elem)


def euler_rk4(I, w, t_end, h):
    """Reference: torque-free Euler equations in the principal frame, RK4."""
    I1, I2, I3 = I

    def f(w):
        return np.array([(I2 - I3) * w[1] * w[2] / I1, (I3 - I1) * w[2] * w[0] / I2, (I1 - I2) * w[0] * w[1] / I3])

    out = [w.copy()]
    for _ in range(int(round(t_end / h))):
        k1 = f(w)
        k2 = f(w + 0.5 * h * k1)
        k3 = f(w + 0.5 * h * k2)
        k4 = f(w + h * k3)
        w = w + h * (k1 + 2 * k2 + 2 * k3 + k4) / 6
        out.append(w.copy())
    return np.asarray(out)


def body_frame(q, v):
    """v (world) in the frame of the orientation q = (x, y, z, w): R(q)^T v."""
    x, y, z, w = q
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    return R.T @ v


def test_box_mass_and_inertia_from_elements():
    """A 40 x 20 x 10 mm rigid box: mass rho V and inertia M/12 (b^2 + c^2) etc. (1e-9: the 2x2x2
    Gauss points integrate a box exactly); an extra node with a point mass joins the body's mass,
    centre and inertia (parallel axes)."""
    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (4, 2, 1), (40.0, 20.0, 10.0), (-20.0, -10.0, -5.0))
    b.add_node(500, 100.0, 0.0, 0.0)
    b.add_mass(500, 500, 0.01)
    b.add_extra_nodes(1, [500])
    b.controls.dt_max = 1e-3
    m = b.finalize("cpu")
    r = m.rigid
    M = 7.85e-6 * 8000.0
    assert r.count == 1 and abs(r.mass[0] / (M + 0.01) - 1.0) < 1e-9
    c = 0.01 * 100.0 / (M + 0.01)
    assert np.allclose(r.com[0], [c, 0.0, 0.0], atol=1e-9)
    I_box = M / 12.0 * np.array([20**2 + 10**2, 40**2 + 10**2, 40**2 + 20**2])
    I_exp = I_box + np.array([0.0, 1.0, 1.0]) * (M * c**2 + 0.01 * (100.0 - c) ** 2)
    assert np.allclose(np.diag(r.inertia[0]), I_exp, rtol=1e-9)


def test_spin_about_intermediate_axis_flips(device):
    """Dzhanibekov effect: a free rigid box spun about its intermediate axis (1 rad/ms, 1% about the minor axis)
    flips over and back; the flip times match the Euler equations integrated independently (1%),
    angular momentum stays within 0.1% and kinetic energy within 0.5% over 10 flip periods."""
    b = wc.ModelBuilder()
    nids, xyz, _ = rigid_box(b, 1, 1, (4, 2, 1), (40.0, 20.0, 10.0), (-20.0, -10.0, -5.0))
    w0 = np.array([0.01, 1.0, 0.0])
    b.set_initial_velocity(list(nids), (0.0, 0.0, 0.0), omega=tuple(w0), center=(0.0, 0.0, 0.0))
    b.controls.dt_max = 0.004
    m = b.finalize(device)
    M = 7.85e-6 * 8000.0
    I = M / 12.0 * np.array([20**2 + 10**2, 40**2 + 10**2, 40**2 + 20**2])
    ref = euler_rk4(I, w0, 1.0, 1e-3)  # one flip period first, to size the run
    flips = np.nonzero(np.diff(np.sign(ref[:, 1])))[0]
    assert len(flips) == 0  # the first flip comes later
    ref = euler_rk4(I, w0, 80.0, 2e-3)
    t_ref = np.arange(len(ref)) * 2e-3
    cross = t_ref[np.nonzero(np.diff(np.sign(ref[:, 1])))[0]]
    period = 2.0 * np.mean(np.diff(cross))
    t_end = 10.0 * period
    ref = euler_rk4(I, w0, t_end, 2e-3)
    t_ref = np.arange(len(ref)) * 2e-3
    cross = t_ref[np.nonzero(np.diff(np.sign(ref[:, 1])))[0]]
    hist = []
    s0 = m.state()
    L0 = s0.rb_L.numpy()[0].copy()
    E0 = 0.5 * float(L0 @ np.linalg.solve(np.diag(I), L0))
    run_sampled(m, t_end, every=25, sample=lambda s, t: hist.append((t, *body_frame(s.rb_quat.numpy()[0], s.rb_omega.numpy()[0]),
                                                                      *s.rb_L.numpy()[0], float(s.rb_ke.numpy()[0]))))
    h = np.asarray(hist)
    wy = h[:, 2]  # omega about the body's own y axis flips
    sim_cross = h[np.nonzero(np.diff(np.sign(wy)))[0], 0]
    ref_cross = cross[cross < t_end]
    n = min(len(sim_cross), len(ref_cross))
    assert n >= 19 and abs(len(sim_cross) - len(ref_cross)) <= 1
    assert np.all(np.abs(sim_cross[:n] - ref_cross[:n]) < 0.01 * period)
    L = h[:, 4:7]
    assert np.abs(L - L0).max() < 1e-3 * np.linalg.norm(L0)
    assert np.abs(h[:, 7] / E0 - 1.0).max() < 5e-3


def test_merged_rigid_parts_fly_as_one_body(device):
    """Two rigid parts merged with *CONSTRAINED_RIGID_BODIES and a nodal rigid body fly freely:
    distances between their nodes stay constant (1e-6 mm), the centre moves at the initial
    velocity (1e-9), total energy is constant (1e-6)."""
    b = wc.ModelBuilder()
    n1, x1, _ = rigid_box(b, 1, 1, (2, 1, 1), (20.0, 10.0, 10.0), (0.0, 0.0, 0.0))
    n2, x2, _ = rigid_box(b, 2, 2, (1, 1, 1), (10.0, 10.0, 10.0), (20.0, 0.0, 0.0), first_node=100, first_elem=100)
    # part 2 shares no node with part 1: the merge makes them one body
    b.merge_rigid_bodies(1, 2)
    b.add_node(900, 0.0, 50.0, 0.0)
    b.add_node(901, 10.0, 50.0, 0.0)
    b.add_mass(900, 900, 0.01)
    b.add_mass(901, 901, 0.02)
    b.add_nodal_rigid_body(7, [900, 901])
    allv = list(n1) + list(n2) + [900, 901]
    b.set_initial_velocity(allv, (1.0, 0.5, 0.0), omega=(0.0, 0.0, 0.3), center=(15.0, 5.0, 5.0))
    b.controls.dt_max = 0.005
    m = b.finalize(device)
    assert m.rigid.count == 2
    assert m.rigid.labels == ["part 1+2", "*CONSTRAINED_NODAL_RIGID_BODY 7"]
    idx = np.nonzero(np.isin(m.node_ids, list(n1) + list(n2)))[0]
    d0 = np.linalg.norm(m.x0.numpy()[idx[:, None]] - m.x0.numpy()[idx[None]], axis=2)
    solver, s = run_sampled(m, 10.0, every=200)
    x = s.x.numpy()
    d1 = np.linalg.norm(x[idx[:, None]] - x[idx[None]], axis=2)
    assert np.abs(d1 - d0).max() < 1e-6
    c0 = m.rigid.com[0]
    t = float(s.time.numpy()[0])
    assert np.allclose(s.rb_com.numpy()[0], c0 + t * m.rigid.v0[0], atol=1e-9 * 100)
    assert np.allclose(m.rigid.v0[0], [1.0 - 0.3 * (m.rigid.com[0][1] - 5.0), 0.5 + 0.3 * (m.rigid.com[0][0] - 15.0), 0.0])
    e0 = energy_snapshot(m, m.state()).total
    assert abs(energy_snapshot(m, s).total / e0 - 1.0) < 1e-6


def test_block_rebounds_from_fixed_rigid_plate(device, tmp_path):
    """A rigid shell plate held by *MAT_RIGID CON1 = CON2 = 7 (the LS-DYNA way to fix a barrier)
    stops and returns an elastic block through nodes-to-surface contact as the SPC-fixed plate
    does: rebound speed within 3% of the impact speed, energy ratio within 2%, plate unmoved."""
    from test_contact import plate

    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    b.add_section_solid(10)
    b.add_hourglass(1, 4, 0.05)
    b.add_part(1, 10, 1, hgid=1)
    nids, xyz, grid = add_hex_block(b, 1, 4, 4, 4, (10.0, 10.0, 10.0), origin=(5.0, 5.0, 1.0))
    b.add_material_rigid(2, 7.85e-6, cmo=1, con1=7, con2=7)
    b.materials.pop(1)  # plate() adds its part with material 1: re-add both
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    pids = plate(b, 2, 8, 20.0, 0.0, 1000, 5000)
    b.parts[2].mid = 2
    b.set_initial_velocity(list(nids), (0.0, 0.0, -1.0))
    b.add_contact(7, "nodes_to_surface", slave_nodes=list(nids), master_parts=[2])
    b.controls.bulk_q1 = b.controls.bulk_q2 = 0.0
    b.controls.end_time = 3.0
    model = b.finalize(device)
    blk = np.nonzero(np.isin(model.node_ids, nids))[0]
    res = wc.simulate(model, str(tmp_path))
    mm = model.node_mass_host[blk]
    vz = (res.state.v.numpy()[blk, 2] * mm).sum() / mm.sum()
    assert abs(vz - 1.0) < 0.03
    names, g = read_csv(str(tmp_path / "glstat.csv"))
    assert np.all(np.abs(g[:, names.index("energy_ratio")] - 1.0) < 0.02)
    pl = np.nonzero(np.isin(model.node_ids, pids.ravel()))[0]
    assert np.abs(res.state.x.numpy()[pl] - model.x0.numpy()[pl]).max() == 0.0


def test_rigid_part_input_errors():
    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (1, 1, 1), (1.0, 1.0, 1.0), (0.0, 0.0, 0.0))
    with pytest.raises(wc.InputError, match=r"without deformable elements needs a maximum time step"):
        b.finalize("cpu")
    b.controls.dt_max = 1e-3
    b.add_spc([1])
    with pytest.raises(wc.InputError, match=r"\*BOUNDARY_SPC: node 1 belongs to rigid body 'part 1'.*CON1/CON2"):
        b.finalize("cpu")
    with pytest.raises(wc.InputError, match=r"\*MAT_RIGID 3: CON1 = 9"):
        b.add_material_rigid(3, 1e-6, cmo=1, con1=9)


def pendulum(theta0_deg, d=100.0, joint="revolute"):
    """A rigid bar 10 x 10 x 20 hanging below a pivot at the origin (centre at depth d), on a
    revolute joint (axis y) to a fixed rigid block; extra nodes carry the joint nodes."""
    b = wc.ModelBuilder()
    th = np.radians(theta0_deg)
    n1, x1, _ = rigid_box(b, 1, 1, (1, 1, 2), (10.0, 10.0, 20.0), (-5.0, -5.0, -d - 10.0))
    n2, x2, _ = rigid_box(b, 2, 2, (1, 1, 1), (10.0, 10.0, 10.0), (-5.0, -5.0, 20.0), first_node=100, first_elem=100,
                         cmo=1, con1=7, con2=7)
    # joint nodes: 200/201 at the pivot, 202/203 10 mm along the axis
    for nid, y in ((200, 0.0), (201, 0.0), (202, 10.0), (203, 10.0)):
        b.add_node(nid, 0.0, y, 0.0)
    b.add_extra_nodes(1, [200, 202])
    b.add_extra_nodes(2, [201, 203])
    if joint == "revolute":
        b.add_joint(1, "revolute", [200, 201, 202, 203])
    else:
        b.add_joint(1, "spherical", [200, 201])
    # tilt the bar by theta0 about the y axis through the pivot
    X = b._node_xyz[0]
    c, s = np.cos(th), np.sin(th)
    b._node_xyz[0] = np.stack([c * X[:, 0] + s * X[:, 2], X[:, 1], -s * X[:, 0] + c * X[:, 2]], 1)
    b.set_gravity(0.0, 0.0, -G)
    b.controls.dt_max = 0.02  # the penalty joint's stretch goes with dt^2 (0.1 m* / dt^2 springs)
    return b


def test_pendulum_on_revolute_joint_period(device):
    """Compound pendulum, 5 deg: T = 2 pi sqrt(I_pivot / (M g d)) (1 + theta0^2 / 16) within 1%;
    the swing stays in the x-z plane (revolute axis y; the penalty joint lets it stray 1e-3 d); the
    joint force carries the weight."""
    d = 25.0
    b = pendulum(5.0, d)
    m = b.finalize(device)
    M = m.rigid.mass[0]
    I_c = m.rigid.inertia[0][1, 1]
    dc = np.linalg.norm(m.rigid.com[0])
    T = 2 * np.pi * np.sqrt((I_c + M * dc**2) / (M * G * dc)) * (1 + np.radians(5.0) ** 2 / 16)
    hist = []
    run_sampled(m, 2.2 * T, every=20, sample=lambda s, t: hist.append((t, *s.rb_com.numpy()[0],
                                                                      s.joint_force.numpy()[:, 2].sum())))
    h = np.asarray(hist)
    # the pivot carries the weight (damped penalty springs: a smooth force; 2%: centripetal and
    # cos terms at 5 deg are below 1%)
    assert abs(h[len(h) // 10:, 4].mean() / (M * G) - 1.0) < 0.02
    x = h[:, 1]
    up = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    tc = h[up, 0] - x[up] * (h[up + 1, 0] - h[up, 0]) / (x[up + 1] - x[up])
    assert len(tc) >= 2
    assert abs(np.diff(tc).mean() / T - 1.0) < 0.01
    assert np.abs(h[:, 2]).max() < 1e-3 * d


def test_rigid_and_constraint_keywords_round_trip(tmp_path, device):
    """*MAT_RIGID (CMO/CON1/CON2), *CONSTRAINED_RIGID_BODIES, _NODAL_RIGID_BODY, _EXTRA_NODES,
    _JOINT_REVOLUTE/_SPHERICAL, _SPOTWELD and *LOAD_SHELL_SET written as a deck read back to the
    same bodies, constraints and loads, and the same glstat over 40 ms."""
    from warpcrash.io.keyword import read, write

    b = pendulum(5.0, 25.0)
    rigid_box(b, 3, 3, (1, 1, 1), (5.0, 5.0, 5.0), (40.0, 0.0, 0.0), first_node=300, first_elem=300)
    b.merge_rigid_bodies(1, 3)
    b.add_node(400, 0.0, 80.0, 0.0)
    b.add_node(401, 5.0, 80.0, 0.0)
    b.add_mass(400, 400, 0.001)
    b.add_mass(401, 401, 0.001)
    b.add_nodal_rigid_body(9, [400, 401])
    b.add_node(402, 5.0, 80.0, 1.0)
    b.add_mass(402, 402, 0.001)
    b.add_spotweld(4, 401, 402, sn=1.0, ss=2.0)
    b.add_material_elastic(8, 7.85e-6, 210.0, 0.3)
    b.add_section_shell(8, 1.0, nip=3)
    b.add_part(8, 8, 8)
    b.add_nodes([600, 601, 602, 603], [[0, 200, 0], [10, 200, 0], [10, 210, 0], [0, 210, 0]])
    b.add_shells([600], 8, [[600, 601, 602, 603]])
    b.add_shell_pressure(parts=[8], scale=1e-6)
    b.controls.end_time = 40.0
    m1 = b.finalize(device)
    write(m1, str(tmp_path / "r.k"))
    m2 = read(str(tmp_path / "r.k")).finalize(device)
    assert m2.rigid.labels == m1.rigid.labels
    for name in ("mass", "com", "inertia", "con", "node_body"):
        assert np.allclose(getattr(m1.rigid, name), getattr(m2.rigid, name)), name
    for name in ("joint_pairs", "joint_scale", "weld_pairs", "weld_strength"):
        assert np.allclose(m1.constraints[name], m2.constraints[name]), name
    assert np.allclose(m1.pr_scale.numpy(), m2.pr_scale.numpy())
    wc.simulate(m1, str(tmp_path / "a"))
    wc.simulate(m2, str(tmp_path / "b"))
    _, g1 = read_csv(str(tmp_path / "a" / "glstat.csv"))
    _, g2 = read_csv(str(tmp_path / "b" / "glstat.csv"))
    assert np.allclose(g1, g2, rtol=1e-6, atol=1e-12)


def turning_body(k, k_stop=0.0, stop=0.0, w0=0.0):
    """A rigid plate (part 1) on a revolute joint (axis z through its centre) to a fixed rigid block
    (part 2), with a rotational spring k and a stop about that axis (the steering's FTSPRING, FSPTB)."""
    b = wc.ModelBuilder()
    n1, _, _ = rigid_box(b, 1, 1, (2, 2, 1), (40.0, 40.0, 5.0), (-20.0, -20.0, -2.5))
    rigid_box(b, 2, 2, (1, 1, 1), (10.0, 10.0, 10.0), (-5.0, -5.0, 20.0), first_node=100, first_elem=100,
              cmo=1, con1=7, con2=7)
    for nid, z in ((200, 0.0), (201, 0.0), (202, 10.0), (203, 10.0)):
        b.add_node(nid, 0.0, 0.0, z)
    b.add_extra_nodes(1, [200, 202])
    b.add_extra_nodes(2, [201, 203])
    b.add_joint(1, "revolute", [200, 201, 202, 203])
    b.add_joint_stiffness(1, 2, 1, (0.0, 0.0, 1.0), k=k, stop=stop, k_stop=k_stop)
    b.set_initial_velocity(list(n1) + [200, 202], (0.0, 0.0, 0.0), omega=(0.0, 0.0, w0), center=(0.0, 0.0, 0.0))
    b.controls.dt_max = 0.01
    return b


def test_joint_stiffness_spring_and_stop(device):
    """Rotational spring k on a revolute joint: the plate swings with T = 2 pi sqrt(I / k) (1%); with a
    stop at 0.02 rad of stiffness 10 k the largest angle theta_m solves 1/2 I w0^2 = 1/2 k theta_m^2 +
    1/2 k_s (theta_m - theta_s)^2 (1%)."""
    k = 50.0
    m = turning_body(k, w0=0.05).finalize(device)
    I = m.rigid.inertia[0][2, 2]
    T = 2 * np.pi * np.sqrt(I / k)
    hist = []
    run_sampled(m, 2.2 * T, every=2, sample=lambda s, t: hist.append((t, float(s.js_angle.numpy()[0]))))
    h = np.asarray(hist)
    up = np.nonzero((h[:-1, 1] < 0) & (h[1:, 1] >= 0))[0]
    tc = h[up, 0] - h[up, 1] * (h[up + 1, 0] - h[up, 0]) / (h[up + 1, 1] - h[up, 1])
    assert len(tc) >= 2 and abs(np.diff(tc).mean() / T - 1.0) < 0.01
    w0, ts, ks = 0.05, 0.02, 10.0 * k
    m = turning_body(k, k_stop=ks, stop=ts, w0=w0).finalize(device)
    hist = []
    run_sampled(m, 0.5 * T, every=2, sample=lambda s, t: hist.append(float(s.js_angle.numpy()[0])))
    E = 0.5 * I * w0**2
    # 1/2 (k + ks) th^2 - ks ts th + 1/2 ks ts^2 - E = 0
    a, bq, cq = 0.5 * (k + ks), -ks * ts, 0.5 * ks * ts**2 - E
    th_m = (-bq + np.sqrt(bq * bq - 4 * a * cq)) / (2 * a)
    assert np.sqrt(2 * E / k) > ts  # the stop is reached
    assert abs(max(hist) / th_m - 1.0) < 0.01


def test_wheel_on_revolute_axle_rolls_at_100_km_h(device):
    """A rigid wheel (R 300, 20 kg, 120 facets) on a revolute joint to a 200 kg axle body (guided in
    the x-z plane) rolls on a rigid ground part with friction 0.9 at 100 km/h under gravity:
    v = omega R within 1% at every sample over 0.5 s, and the speed stays within 1% (a development
    run with dt 0.01 ms gave 1.4e-4 and 1e-5; a rigid polygon rolls that smoothly because the
    penalty contact's vertical frequency, ~1 rad/ms with the axle's mass, filters the facet bumps)."""
    from warpcrash import barriers
    from warpcrash.mesh import cylinder_surface

    V, T, R, W = 27.7778, 500.0, 300.0, 200.0
    b = wc.ModelBuilder()
    xyz, q = cylinder_surface(R, W, 120, 4, base=(0.0, -W / 2, R + 1.0), axis=(0, 1, 0))
    b.add_material_rigid(1, 20.0 / (2 * np.pi * R * W * 2.0))
    b.add_section_shell(1, 2.0, nip=1)
    b.add_part(1, 1, 1)
    nw = np.arange(1, len(xyz) + 1)
    b.add_nodes(nw, xyz)
    b.add_shells(np.arange(1, len(q) + 1), 1, nw[q])
    b.add_material_rigid(2, 200.0 / 20.0**3, cmo=1, con1=2, con2=7)
    b.add_section_solid(2)
    b.add_part(2, 2, 2)
    na, _, _ = add_hex_block(b, 2, 1, 1, 1, (20.0, 20.0, 20.0), origin=(-10, -10, R + 1 - 10), first_node=5000,
                             first_element=5000)
    for nid, y in ((9000, 0.0), (9001, 0.0), (9002, 50.0), (9003, 50.0)):
        b.add_node(nid, 0.0, y, R + 1.0)
    b.add_extra_nodes(1, [9000, 9002])
    b.add_extra_nodes(2, [9001, 9003])
    b.add_joint(1, "revolute", [9000, 9001, 9002, 9003])
    barriers.ground_plane(b, 3, (-500.0, -200.0, -0.5), V * T + 1000.0, 400.0, 100.0)
    b.add_contact(1, "nodes_to_surface", slave_nodes=list(nw), master_parts=[3], friction=0.9)
    b.set_gravity(0.0, 0.0, -G)
    b.set_initial_velocity(list(nw) + [9000, 9002], (V, 0, 0), omega=(0, V / R, 0), center=(0.0, 0.0, R + 1.0))
    b.set_initial_velocity(list(na) + [9001, 9003], (V, 0, 0))
    b.controls.dt_max = 0.02
    m = b.finalize(device)
    h = []
    run_sampled(m, T, every=250, sample=lambda s, t: h.append((t, s.rb_vel.numpy()[0, 0], s.rb_omega.numpy()[0, 1],
                                                               s.rb_vel.numpy()[1, 0])))
    h = np.asarray(h)
    assert h[-1, 0] >= T
    assert np.abs(h[:, 2] * R / h[:, 1] - 1.0).max() < 0.01
    assert np.abs(h[:, 3] / V - 1.0).max() < 0.01


def test_rigid_part_target_mass_scales_density():
    """set_rigid_part_mass: the part's density is scaled to give exactly that mass (the seed's mass
    parameters), the inertia scales with it."""
    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (2, 1, 1), (20.0, 10.0, 10.0), (0.0, 0.0, 0.0))
    b.controls.dt_max = 1e-3
    m1 = b.finalize("cpu")
    b.set_rigid_part_mass(1, 750.0)
    m2 = b.finalize("cpu")
    assert abs(m2.rigid.mass[0] - 750.0) < 1e-9 * 750.0
    assert np.allclose(m2.rigid.inertia[0], m1.rigid.inertia[0] * 750.0 / m1.rigid.mass[0], rtol=1e-9)


def test_translational_joint_slides_along_its_axis(device):
    """A rigid block on a translational joint (axis inclined 30 deg in x-z) to a fixed block slides
    under gravity with a = g sin 30 along the axis (1%) and does not leave it (1e-3 mm) or turn
    (1e-4 rad)."""
    th = np.radians(30.0)
    ax = np.array([np.cos(th), 0.0, -np.sin(th)])
    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (1, 1, 1), (10.0, 10.0, 10.0), (-5.0, -5.0, -5.0))
    rigid_box(b, 2, 2, (1, 1, 1), (10.0, 10.0, 10.0), (-5.0, -5.0, 30.0), first_node=100, first_elem=100,
              cmo=1, con1=7, con2=7)
    pts = [(0.0, 0.0, 0.0), tuple(20.0 * ax), (0.0, 10.0, 0.0)]
    nid = 200
    for p in pts:
        b.add_node(nid, *p)
        b.add_node(nid + 1, *p)
        b.add_extra_nodes(1, [nid])
        b.add_extra_nodes(2, [nid + 1])
        nid += 2
    b.add_joint(1, "translational", [200, 201, 202, 203, 204, 205])
    b.set_gravity(0.0, 0.0, -G)
    b.controls.dt_max = 0.02
    m = b.finalize(device)
    T = 20.0
    solver, s = run_sampled(m, T, every=100)
    t = float(s.time.numpy()[0])
    u = s.rb_com.numpy()[0] - m.rigid.com[0]
    along = u @ ax
    assert abs(along / (0.5 * G * np.sin(th) * t * t) - 1.0) < 0.01
    assert np.linalg.norm(u - along * ax) < 1e-3
    assert 2.0 * np.linalg.norm(s.rb_quat.numpy()[0][:3]) < 1e-4  # rotation angle [rad]


def test_joint_stiffness_keyword_round_trip(tmp_path):
    """A joint stiffness written as *DEFINE_COORDINATE_SYSTEM + *CONSTRAINED_JOINT_STIFFNESS_GENERALIZED
    (linear moment and damping curves about psi, symmetric stop angles) reads back to the same axis,
    k, c, stop and stop stiffness."""
    from warpcrash.io.keyword import read, write

    b = turning_body(50.0, k_stop=500.0, stop=0.02, w0=0.05)
    b.joint_stiffness[0]["c"] = 3.0
    b.joint_stiffness[0]["axis"] = tuple(np.array([0.0, 0.6, 0.8]))
    write(b, str(tmp_path / "j.k"))
    b2 = read(str(tmp_path / "j.k"))
    j1, j2 = b.joint_stiffness[0], b2.joint_stiffness[0]
    assert np.allclose(j1["axis"], j2["axis"])
    for key in ("k", "c", "stop", "k_stop", "pida", "pidb"):
        assert np.isclose(j1[key], j2[key]), key


def test_prescribed_rigid_motion_drives_a_body(tmp_path, device):
    """*BOUNDARY_PRESCRIBED_MOTION_RIGID: a rigid block driven at vx = 2 mm/ms (DOF 1) and spun at
    0.1 rad/ms about z (DOF 7) moves so (to float32 curve precision); the reaction work equals the body's kinetic
    energy (energy ratio 1 within 1e-3); the deck round trip keeps it."""
    from warpcrash.io.keyword import read, write

    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (1, 1, 1), (10.0, 10.0, 10.0), (-5.0, -5.0, -5.0))
    lc1 = b.add_curve(1, [0.0, 1.0, 100.0], [0.0, 2.0, 2.0])
    lc2 = b.add_curve(2, [0.0, 1.0, 100.0], [0.0, 0.1, 0.1])
    b.add_prescribed_rigid_velocity(1, 1, lc1)
    b.add_prescribed_rigid_velocity(1, 7, lc2)
    b.controls.dt_max = 0.002
    b.controls.end_time = 3.0
    b.controls.glstat_dt = 0.1
    write(b, str(tmp_path / "p.k"))
    for m in (b.finalize(device), read(str(tmp_path / "p.k")).finalize(device)):
        res = wc.simulate(m, str(tmp_path / "out"))
        s = res.state
        t = float(s.time.numpy()[0])
        assert abs(s.rb_vel.numpy()[0, 0] - 2.0) < 1e-6 and abs(s.rb_omega.numpy()[0, 2] - 0.1) < 1e-7  # float32 curves
        assert abs(s.rb_com.numpy()[0, 0] - (2.0 * (t - 1.0) + 1.0)) < 2e-3  # ramp over the first ms
        names, g = read_csv(str(tmp_path / "out" / "glstat.csv"))
        assert np.all(np.abs(g[2:, names.index("energy_ratio")] - 1.0) < 1e-3)


def test_prescribed_rigid_displacement_moves_a_body_through_its_points(tmp_path):
    """*BOUNDARY_PRESCRIBED_MOTION_RIGID with VAD = 2: the rigid block's centre follows a
    piecewise-linear displacement curve in x (0, +5 mm at 1 ms, held to 2 ms, -3 mm at 3 ms, held)
    and its rotation about z one to 0.2 rad at 2 ms: at every sampled time the centre is at the
    curve's value within one step's travel (max |slope| x dt = 8 mm/ms x 0.002 ms), and so is the
    turn (0.1 rad/ms x dt); afterwards it stands still (velocity exactly 0). Through a deck (VAD 2
    written and read back)."""
    from warpcrash.io.keyword import read, write

    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (1, 1, 1), (10.0, 10.0, 10.0), (-5.0, -5.0, -5.0))
    tx, dx = [0.0, 1.0, 2.0, 3.0], [0.0, 5.0, 5.0, -3.0]
    tr, rz = [0.0, 2.0], [0.0, 0.2]
    b.add_curve(1, tx, dx)
    b.add_curve(2, tr, rz)
    b.add_prescribed_rigid_velocity(1, 1, 1, vad=2)
    b.add_prescribed_rigid_velocity(1, 7, 2, vad=2)
    b.controls.dt_max = 0.002
    write(b, str(tmp_path / "d.k"))
    assert "*BOUNDARY_PRESCRIBED_MOTION_RIGID" in open(tmp_path / "d.k").read()
    for m in (b.finalize("cpu"), read(str(tmp_path / "d.k")).finalize("cpu")):
        rec = []

        def sample(s, t):
            q = s.rb_quat.numpy()[0]  # (x, y, z, w)
            rec.append((t, s.rb_com.numpy()[0, 0], 2.0 * np.arctan2(q[2], q[3]), s.rb_vel.numpy()[0, 0]))

        run_sampled(m, 3.5, every=25, sample=sample)
        t, x, a, v = (np.array(c) for c in zip(*rec))
        assert np.max(np.abs(x - np.interp(t, tx, dx))) < 8.0 * 0.002 + 1e-6
        assert np.max(np.abs(a - np.interp(t, tr, rz))) < 0.1 * 0.002 + 1e-6
        assert np.all(v[t > 3.01] == 0.0) and abs(x[-1] + 3.0) < 0.02


def test_prescribed_rigid_acceleration_moves_a_body_as_the_kinematics_say(tmp_path):
    """*BOUNDARY_PRESCRIBED_MOTION_RIGID with VAD = 1: the rigid block accelerates in x by the
    curve 2 mm/ms^2 up to 1 ms and -1 mm/ms^2 from 1.5 ms (linear between), and spins up about z
    at 0.3 rad/ms^2: its velocity is the curve's integral (trapezoidal, exact for a piecewise-linear
    acceleration) within 0.003 mm/ms (the sampled v^{n+1/2} is half a step, dt/2 |a| = 0.002, off
    t^n), its centre the double integral within 1e-4 mm (the leapfrog integrates it exactly up to
    float32 curves: 2.4e-6 measured), its spin 0.3 t within 5e-4 rad/ms (the half step: 3e-4) and its
    turn 0.15 t^2 within 1e-5 rad (4e-8 measured). Through a deck (VAD 1 written and read back)."""
    from warpcrash.io.keyword import read, write

    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (1, 1, 1), (10.0, 10.0, 10.0), (-5.0, -5.0, -5.0))
    ta, ax = [0.0, 1.0, 1.5, 10.0], [2.0, 2.0, -1.0, -1.0]
    b.add_curve(1, ta, ax)
    b.add_curve(2, [0.0, 10.0], [0.3, 0.3])
    b.add_prescribed_rigid_velocity(1, 1, 1, vad=1)
    b.add_prescribed_rigid_velocity(1, 7, 2, vad=1)
    b.controls.dt_max = 0.002
    write(b, str(tmp_path / "d.k"))
    assert "*BOUNDARY_PRESCRIBED_MOTION_RIGID" in open(tmp_path / "d.k").read()
    tt = np.linspace(0.0, 2.5, 2501)
    vx = np.concatenate([[0.0], np.cumsum(0.5 * (np.interp(tt[1:], ta, ax) + np.interp(tt[:-1], ta, ax)) * np.diff(tt))])
    xx = np.concatenate([[0.0], np.cumsum(0.5 * (vx[1:] + vx[:-1]) * np.diff(tt))])
    for m in (b.finalize("cpu"), read(str(tmp_path / "d.k")).finalize("cpu")):
        rec = []

        def sample(s, t):
            q = s.rb_quat.numpy()[0]  # (x, y, z, w)
            rec.append((t, s.rb_com.numpy()[0, 0], s.rb_vel.numpy()[0, 0], 2.0 * np.arctan2(q[2], q[3]), s.rb_omega.numpy()[0, 2]))

        run_sampled(m, 2.5, every=25, sample=sample)
        t, x, v, a, w = (np.array(c) for c in zip(*rec))
        assert np.max(np.abs(v - np.interp(t, tt, vx))) < 3e-3
        assert np.max(np.abs(x - np.interp(t, tt, xx))) < 1e-4
        assert np.max(np.abs(w - 0.3 * t)) < 5e-4 and np.max(np.abs(a - 0.15 * t * t)) < 1e-5
        assert x[-1] > 3.8  # it moved: 3.875 mm by 2.5 ms


def test_part_inertia_of_one_part_in_a_merged_body(tmp_path):
    """*PART_INERTIA on one part of a merged body (*CONSTRAINED_RIGID_BODIES): the card gives that
    part's share, the other part its elements'. Box A (20 x 10 x 10 mm at the origin) carries a
    card (TM 0.5 kg, centre (3, 1, 0), principal inertias 40, 60, 80 kg mm^2); box B (10 mm cube,
    steel, centred at (30, 0, 0)) its own mass rho V and inertia m a^2 / 6. The body's mass,
    centre and tensor about its centre are those of the two by the parallel-axis theorem (1e-9
    relative). Through a deck."""
    from warpcrash.io.keyword import read, write

    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (2, 1, 1), (20.0, 10.0, 10.0), (-10.0, -5.0, -5.0))
    rigid_box(b, 2, 2, (1, 1, 1), (10.0, 10.0, 10.0), (25.0, -5.0, -5.0), first_node=100, first_elem=100)
    b.merge_rigid_bodies(1, 2)
    b.controls.dt_max = 0.01
    cA, TM, IA = np.array([3.0, 1.0, 0.0]), 0.5, np.diag([40.0, 60.0, 80.0])
    b.set_part_inertia(1, TM, cA, (40.0, 0.0, 0.0, 60.0, 0.0, 80.0))
    mB, cB = 7.85e-6 * 1000.0, np.array([30.0, 0.0, 0.0])
    IB = np.eye(3) * mB * 100.0 / 6.0

    def shifted(I, m, d):  # parallel-axis theorem
        return I + m * (d @ d * np.eye(3) - np.outer(d, d))

    M = TM + mB
    c = (TM * cA + mB * cB) / M
    I = shifted(IA, TM, cA - c) + shifted(IB, mB, cB - c)
    write(b, str(tmp_path / "m.k"))
    for m in (b.finalize("cpu"), read(str(tmp_path / "m.k")).finalize("cpu")):
        r = m.rigid
        assert r.count == 1
        assert abs(r.mass[0] / M - 1.0) < 1e-9 and np.abs(r.com[0] - c).max() < 1e-9 * 30.0
        assert np.abs(r.inertia[0] - I).max() < 1e-9 * np.abs(I).max(), (r.inertia[0], I)


def test_part_inertia_replaces_the_elements_mass_centre_and_inertia(tmp_path):
    """*PART_INERTIA (through a deck): the rigid box of the tests above (0.0628 kg, centred on the
    origin) given TM = 0.2 kg, a centre (5, 2, -1) mm off its own and principal inertias (100, 200,
    300) kg mm^2 along x, y, z, with VTX = 1 mm/ms and VRX, VRY = 0.01, 1 rad/ms: a spin about the
    card's intermediate axis. Checked: the body's mass, centre and tensor are the card's (exact);
    the centre flies straight at VT (1e-9 mm); the kinetic energy at t = 0 is 1/2 TM v^2 + 1/2
    w.I.w (1e-6); the spin flips over at the times the Euler equations with the card's inertias
    give (1% of the flip period, as the test above), i.e. the body turns about the card's centre
    with the card's tensor; the mass report lists the body at TM."""
    from warpcrash.io.keyword import read, write
    from warpcrash.io.mass_report import mass_report

    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (4, 2, 1), (40.0, 20.0, 10.0), (-20.0, -10.0, -5.0))
    I = np.array([100.0, 200.0, 300.0])
    c, v, w0 = np.array([5.0, 2.0, -1.0]), np.array([1.0, 0.0, 0.0]), np.array([0.01, 1.0, 0.0])
    b.set_part_inertia(1, 0.2, c, (I[0], 0.0, 0.0, I[1], 0.0, I[2]), velocity=v, omega=w0)
    b.controls.dt_max = 0.004
    ref = euler_rk4(I, w0, 60.0, 2e-3)
    t_ref = np.arange(len(ref)) * 2e-3
    cross = t_ref[np.nonzero(np.diff(np.sign(ref[:, 1])))[0]]
    period = 2.0 * np.mean(np.diff(cross[:3]))
    b.controls.end_time = cross[1] + 0.25 * period
    b.controls.glstat_dt = b.controls.end_time / 20.0
    write(b.finalize("cpu"), str(tmp_path / "pi.k"))
    assert "*PART_INERTIA" in (tmp_path / "pi.k").read_text()
    model = read(str(tmp_path / "pi.k")).finalize("cpu")
    r = model.rigid
    assert r.mass[0] == 0.2 and np.array_equal(r.com[0], c) and np.array_equal(r.inertia[0], np.diag(I))
    assert mass_report(model)["bodies"][0]["mass"] == 0.2
    hist = []
    solver, s = run_sampled(model, b.controls.end_time, every=25,
                            sample=lambda s, t: hist.append((t, body_frame(s.rb_quat.numpy()[0], s.rb_omega.numpy()[0])[1])))
    t_end = float(s.time.numpy()[0])
    assert np.abs(s.rb_com.numpy()[0] - (c + v * t_end)).max() < 1e-9
    ke0 = 0.5 * 0.2 * v @ v + 0.5 * w0 @ (I * w0)
    assert abs(energy_snapshot(model, model.state()).kinetic / ke0 - 1.0) < 1e-6
    h = np.asarray(hist)
    sim_cross = h[np.nonzero(np.diff(np.sign(h[:, 1])))[0], 0]
    assert len(sim_cross) == 2 and np.all(np.abs(sim_cross - cross[:2]) < 0.01 * period), (sim_cross, cross[:2])
    with pytest.raises(wc.InputError, match="PART_INERTIA 1: the inertia tensor"):
        b.set_part_inertia(1, 0.2, c, (1.0, 0.0, 0.0, 1.0, 0.0, 5.0))


@pytest.mark.parametrize("kind", ["cylindrical", "revolute"])
def test_cylindrical_joint_lets_a_bead_slide_down_its_tilted_axis(tmp_path, kind):
    """*CONSTRAINED_JOINT_CYLINDRICAL (through a deck): a rigid block whose centre lies on a
    frictionless axis tilted 30 deg from the vertical, held by a fixed block, under gravity and
    spinning about the axis at 0.05 rad/ms. It slides down the axis as a bead on a rod: s = g cos
    30 t^2 / 2 (0.2%, measured 2e-4), stays on it (1e-3 mm, measured 7e-5: the penalty pairs'
    stretch) and keeps its spin about it (1e-3: the pairs' forces pass through the axis). The revolute joint on the same nodes holds it
    (s below 1e-3 mm)."""
    from warpcrash.io.keyword import read, write

    th = np.radians(30.0)
    e = np.array([np.sin(th), 0.0, np.cos(th)])
    b = wc.ModelBuilder()
    nb, _, _ = rigid_box(b, 1, 1, (1, 1, 1), (10.0, 10.0, 10.0), (-5.0, -5.0, -5.0))
    rigid_box(b, 2, 2, (1, 1, 1), (10.0, 10.0, 10.0), (100.0, 0.0, 0.0), first_node=100, first_elem=100,
              cmo=1, con1=7, con2=7)
    for nid, s in ((200, -10.0), (201, -10.0), (202, 10.0), (203, 10.0)):
        b.add_node(nid, *(s * e))
    b.add_extra_nodes(2, [200, 202])
    b.add_extra_nodes(1, [201, 203])
    b.add_joint(1, kind, [200, 201, 202, 203])
    w = 0.05
    b.set_initial_velocity(list(nb) + [201, 203], (0.0, 0.0, 0.0), omega=tuple(w * e), center=(0.0, 0.0, 0.0))
    b.set_gravity(0.0, 0.0, -G)
    b.controls.dt_max = 0.02
    b.controls.end_time = 20.0
    write(b.finalize("cpu"), str(tmp_path / "j.k"))
    assert f"*CONSTRAINED_JOINT_{kind.upper()}_ID" in (tmp_path / "j.k").read_text()
    model = read(str(tmp_path / "j.k")).finalize("cpu")
    body = int(np.argmin(np.abs(model.rigid.com[:, 0])))  # the sliding block (centre at the origin)
    solver, s = run_sampled(model, 20.0, every=50)
    t = float(s.time.numpy()[0])
    u = s.rb_com.numpy()[body] - model.rigid.com[body]
    along = u @ e
    if kind == "revolute":
        assert abs(along) < 1e-3
        return
    assert abs(along / (-G * np.cos(th) * t**2 / 2.0) - 1.0) < 0.002, along
    assert np.linalg.norm(u - along * e) < 1e-3
    assert abs(s.rb_omega.numpy()[body] @ e / w - 1.0) < 1e-3


def test_load_rigid_body_force_and_moment(tmp_path):
    """*LOAD_RIGID_BODY (through a deck): a free rigid box (principal axes along x, y, z) under a
    force F = 0.02 kN along x (DOF 1) and a moment Mz = 0.5 kN mm (DOF 6) at its centre, both held
    constant by their curves: the centre moves F t^2 / (2 M) (1e-6 relative, measured 2.2e-8:
    central differences integrate a constant acceleration exactly, the load's scale and curve are
    float32) and the spin grows as Mz t / Izz (1e-6); the work of
    the load is the kinetic energy gained: the energy ratio's error stays under 1 / (2 n^2) + 1e-6
    after n cycles (the leapfrog kinetic energy 1/2 m v^{n-1/2}.v^{n+1/2} lags 1/2 m v_n^2 by
    1 / (4 n^2), as in the free-fall test; measured 1.5e-7 at the end)."""
    from warpcrash.io.keyword import read, write

    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (4, 2, 1), (40.0, 20.0, 10.0), (-20.0, -10.0, -5.0))
    b.add_curve(3, [0.0, 100.0], [1.0, 1.0])
    b.add_rigid_body_load(1, 1, 3, 0.02)
    b.add_rigid_body_load(1, 6, 3, 0.5)
    b.controls.dt_max = 0.002
    b.controls.end_time = 2.0
    write(b.finalize("cpu"), str(tmp_path / "l.k"))
    assert "*LOAD_RIGID_BODY" in (tmp_path / "l.k").read_text()
    model = read(str(tmp_path / "l.k")).finalize("cpu")
    M, Izz = model.rigid.mass[0], model.rigid.inertia[0][2, 2]
    res = wc.simulate(model, str(tmp_path / "out"))
    s = res.state
    t = float(s.time.numpy()[0])
    assert abs((s.rb_com.numpy()[0][0] - model.rigid.com[0][0]) / (0.02 * t**2 / (2 * M)) - 1.0) < 1e-6
    assert abs(s.rb_omega.numpy()[0][2] / (0.5 * (t - 0.5 * float(s.dt.numpy()[1])) / Izz) - 1.0) < 1e-6
    names, g = read_csv(str(tmp_path / "out" / "glstat.csv"))
    n = g[1:, -1]  # cycles
    assert np.all(np.abs(g[1:, names.index("energy_ratio")] - 1.0) < 1.0 / (2.0 * n**2) + 1e-6)
    with pytest.raises(wc.InputError, match="DOF 7"):
        b.add_rigid_body_load(1, 7, 3, 1.0)


@pytest.mark.parametrize("rwpnal", [0.0, 1.0])
def test_rigid_body_meets_a_rigid_wall_by_penalty_with_rwpnal(tmp_path, rwpnal):
    """*CONTROL_CONTACT RWPNAL: a rigid steel block (20 mm cube, 2 x 2 x 2 hexes) falls at 1 mm/ms
    onto a *RIGIDWALL_PLANAR (frictionless) 0.5 mm below it. RWPNAL = 0, LS-DYNA's default: the
    walls' constraint ignores rigid-body nodes and the block passes through at its speed. RWPNAL = 1:
    its bottom nodes are pushed out by a penalty spring, an elastic impact: it leaves upward at its
    impact speed (1%, measured 1.0016: central differences conserve a linear spring's energy up to
    O(dt^2); the impact lasts ~20 cycles), without spin (its nine bottom nodes hit together), the
    wall's impulse in rwforc is 2 m v0 (1%, measured 0.08%), and the energy ratio stays within 1%
    at every cycle (the penalty work is external work, as a wall's on other nodes: without it the
    ratio falls to 0 at the deepest point).
    Through a deck: RWPNAL read back; a negative one (every node by penalty) is refused."""
    from warpcrash.io.keyword import read, write

    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (2, 2, 2), (20.0, 20.0, 20.0), (0.0, 0.0, 0.5))
    b.add_rigid_wall(1, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0))
    b.set_initial_velocity("all", (0.0, 0.0, -1.0))
    b.controls.dt_max = 1e-3
    b.controls.rwpnal = rwpnal
    b.controls.end_time = 2.0
    b.controls.glstat_dt = 1e-4  # below the step: every cycle written (the impact lasts ~20 cycles)
    write(b.finalize("cpu"), str(tmp_path / "rw.k"))
    model = read(str(tmp_path / "rw.k")).finalize("cpu")
    assert model.controls.rwpnal == rwpnal
    res = wc.simulate(model, str(tmp_path / "out"))
    v = res.state.rb_vel.numpy()[0]
    mass = model.rigid.mass[0]
    if rwpnal == 0.0:
        assert v[2] == pytest.approx(-1.0, abs=1e-9) and res.state.rb_com.numpy()[0, 2] - 10.0 < -1.0  # its bottom
        return
    assert abs(v[2] - 1.0) < 0.01 and np.abs(v[:2]).max() < 1e-6, v
    assert np.abs(res.state.rb_omega.numpy()[0]).max() < 1e-6
    names, w = read_csv(str(tmp_path / "out" / "rwforc.csv"))
    impulse = (w[:, names.index("fz")] * np.gradient(w[:, 0])).sum()  # each row's share of the time axis
    assert abs(-impulse / (2.0 * mass * 1.0) - 1.0) < 0.01, (impulse, mass)
    names, g = read_csv(str(tmp_path / "out" / "glstat.csv"))
    assert np.all(np.abs(g[:, names.index("energy_ratio")] - 1.0) < 0.01)
    deck = tmp_path / "bad.k"
    deck.write_text("*KEYWORD\n*CONTROL_CONTACT\n       0.1      -1.0\n*END\n")
    with pytest.raises(wc.InputError, match=r"RWPNAL = -1.0 < 0"):
        read(str(deck))


@pytest.mark.parametrize("frame", ["vectors", "cid"])
def test_part_inertia_in_a_local_system(tmp_path, frame):
    """*PART_INERTIA IRCS = 1: the tensor given in a local system (card 6: the local x axis and a
    vector in its x-y plane, or a *DEFINE_COORDINATE_SYSTEM CID). The box of the test above with
    the local x along global y and the local y along -x: its card tensor diag(200, 100, 300) is
    the global diag(100, 200, 300) (1e-12: a 90 degree turn)."""
    from warpcrash.io.keyword import read, write

    b = wc.ModelBuilder()
    rigid_box(b, 1, 1, (4, 2, 1), (40.0, 20.0, 10.0), (-20.0, -10.0, -5.0))
    b.set_part_inertia(1, 0.2, (5.0, 2.0, -1.0), (100.0, 0.0, 0.0, 200.0, 0.0, 300.0))
    b.controls.dt_max = 0.004
    write(b.finalize("cpu"), str(tmp_path / "pi.k"))
    lines = (tmp_path / "pi.k").read_text().splitlines(keepends=True)
    k = lines.index("*PART_INERTIA\n")
    card3 = lines[k + 3].rstrip("\n").split(",")
    card3[4] = "1"
    lines[k + 3] = ",".join(card3) + "\n"
    lines[k + 4] = "200.0,0.0,0.0,100.0,0.0,300.0\n"
    if frame == "vectors":
        lines.insert(k + 6, "0.0,1.0,0.0,-1.0,0.0,0.0,0\n")
    else:
        lines.insert(k + 6, "0.0,0.0,0.0,0.0,0.0,0.0,9\n")
        lines.insert(k, "*DEFINE_COORDINATE_SYSTEM\n9,0.0,0.0,0.0,0.0,1.0,0.0\n-1.0,0.0,0.0\n")
    (tmp_path / "local.k").write_text("".join(lines))
    model = read(str(tmp_path / "local.k")).finalize("cpu")
    assert np.allclose(model.rigid.inertia[0], np.diag([100.0, 200.0, 300.0]), atol=1e-12, rtol=0.0), model.rigid.inertia[0]
