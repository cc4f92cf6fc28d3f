"""Penalty contact (nodes to surface, single surface) against closed-form behaviour."""
import numpy as np
import pytest

import warpcrash as wc
from helpers import run_sampled
from warpcrash.io.results import read_csv
from warpcrash.mesh import add_hex_block

G = 9.81e-3


def plate(b, pid, n, size, z, first_node, first_elem, t=1.0, secid=None):
    secid = secid or pid
    b.add_section_shell(secid, t, nip=3)
    b.add_part(pid, secid, 1)
    xs = np.linspace(0, size, n + 1)
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    ids = first_node + np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    b.add_nodes(ids.ravel(), np.stack([X.ravel(), Y.ravel(), z + 0 * X.ravel()], 1))
    conn = [[ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]] for i in range(n) for j in range(n)]
    b.add_shells(first_elem + np.arange(len(conn)), pid, conn)
    return ids


def block_on_plate(mu=0.0, v0=1.0, e=210.0, gravity=None, gravity_ramp=0.0):
    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, e, 0.3)
    b.add_section_solid(10)
    b.add_hourglass(1, 4, 0.05)
    b.add_part(1, 10, 1, hgid=1)
    nids, xyz, grid = add_hex_block(b, 1, 4, 4, 4, (10.0, 10.0, 10.0), origin=(5.0, 5.0, 1.0))
    pids = plate(b, 2, 8, 20.0, 0.0, 1000, 5000)
    b.add_spc(pids.ravel(), True, True, True, True, True, True)
    b.set_initial_velocity(list(nids), (0.0, 0.0, -v0))
    b.add_contact(7, "nodes_to_surface", slave_nodes=list(nids), master_parts=[2], friction=mu)
    if gravity is not None:
        lc = None
        if gravity_ramp > 0.0:
            lc = b.add_curve(99, [0.0, gravity_ramp, 1e6], [0.0, 1.0, 1.0])
        b.set_gravity(*gravity, lcid=lc)
    return b, nids, grid


def test_elastic_block_rebounds_from_plate(tmp_path, device):
    """Frictionless elastic impact on a fixed shell plate (contact at half its thickness): the block
    leaves with its impact speed (3%), penetration below 5% of the element size, total energy
    (with the contact's stored energy) within 2%, rcforc written."""
    b, nids, grid = block_on_plate()
    b.controls.bulk_q1 = b.controls.bulk_q2 = 0.0
    b.controls.end_time = 3.0
    b.controls.glstat_dt = 0.0005  # the impact lasts about 2 L / c = 3.3 us
    model = b.finalize(device)
    blk = np.nonzero(np.isin(model.node_ids, nids))[0]
    bot = np.nonzero(np.isin(model.node_ids, nids[grid[:, 2] == 0]))[0]
    zmin = []
    run_sampled(model, 3.0, every=20, sample=lambda s, t: zmin.append(s.x.numpy()[bot, 2].min()))
    res = wc.simulate(model, str(tmp_path))
    m = model.node_mass_host[blk]
    vz = (res.state.v.numpy()[blk, 2] * m).sum() / m.sum()
    assert abs(vz / 1.0 - 1.0) < 0.03
    assert 0.5 - min(zmin) < 0.05 * 2.5
    names, g = read_csv(str(tmp_path / "glstat.csv"))
    assert np.all(np.abs(g[:, names.index("energy_ratio")] - 1.0) < 0.02)
    assert g[:, names.index("sliding")].max() > 0.1 * g[0, names.index("kinetic")]  # contact really worked
    rn, rc = read_csv(str(tmp_path / "rcforc.csv"))
    assert set(rc[:, 1].astype(int)) == {7} and np.abs(rc[:, 4]).max() > 0.0


@pytest.mark.parametrize("mu", [0.3, 0.7])
def test_block_on_inclined_plate_friction(device, mu):
    """Gravity tilted by 30 deg: the block slides with a = g (sin - mu cos) (2%) for mu = 0.3 and
    stays for mu = 0.7 > tan 30 (contact friction, static = dynamic; gravity ramped in over 5 ms
    there, so the block does not bounce)."""
    th = np.radians(30.0)
    sticks = mu > np.tan(th)
    b, nids, grid = block_on_plate(mu=mu, v0=0.0, e=2.1, gravity=(G * np.sin(th), 0.0, -G * np.cos(th)),
                                   gravity_ramp=5.0 if sticks else 0.0)
    # start resting on the contact surface (plate z = 0, half thickness 0.5)
    b._node_xyz[0][:, 2] -= 0.5
    model = b.finalize(device)
    blk = np.nonzero(np.isin(model.node_ids, nids))[0]
    solver, s = run_sampled(model, 20.0, every=100)
    t = float(s.time.numpy()[0])
    ux = (s.x.numpy()[blk, 0] - model.x0.numpy()[blk, 0]).mean()
    if not sticks:
        a = G * (np.sin(th) - mu * np.cos(th))
        assert abs(ux / (0.5 * a * t * t) - 1.0) < 0.02
    else:
        # penalty friction stops the relative tangential velocity one step late, so a sticking
        # block creeps slightly (measured 0.56% of the frictionless slide): 1%
        assert abs(ux) < 1e-2 * 0.5 * G * np.sin(th) * t * t


def test_shell_plates_meeting_at_50_m_s_do_not_pass(device):
    """Two plates (t = 1 mm, 4 mm apart) closing at 50 m/s under single surface contact stay apart
    by the contact thickness (no node of one passes the other's mid-plane)."""
    b = wc.ModelBuilder()
    b.add_material_piecewise_linear_plasticity(1, 7.85e-6, 210.0, 0.3, sigy=0.3, etan=1.0)
    a = plate(b, 1, 8, 40.0, 0.0, 1, 1)
    c = plate(b, 2, 7, 40.0, 4.0, 1000, 1000)  # different mesh: nodes fall inside the other's segments
    b.set_initial_velocity(list(a.ravel()), (0.0, 0.0, 25.0))
    b.set_initial_velocity(list(c.ravel()), (0.0, 0.0, -25.0))
    b.add_contact(1, "single_surface", parts=[1, 2])
    model = b.finalize(device)
    ia = np.nonzero(np.isin(model.node_ids, a.ravel()))[0]
    ic = np.nonzero(np.isin(model.node_ids, c.ravel()))[0]
    gaps = []
    run_sampled(model, 0.4, every=5, sample=lambda s, t: gaps.append(s.x.numpy()[ic, 2].min() - s.x.numpy()[ia, 2].max()))
    assert min(gaps) > 0.0
    assert gaps[-1] > 0.5  # they bounced apart (elastic range at this speed is exceeded only locally)


def test_single_surface_thickness_capped_at_40_percent_of_the_shortest_edge(tmp_path, device):
    """A plate finer than it is thick (1 mm quads, t = 2 mm) drifting at 1 m/s in its own plane is
    a rigid translation: no contact force may arise. With the full thickness (SSTHK = 1) every node
    lies within t of its neighbours' segments and is pushed (nonzero rcforc); with LS-DYNA's default
    cap (SSTHK = 0: 0.4 x 1 mm = 0.4 mm) the contact force is exactly zero and the plate keeps its
    speed (with the full thickness the neighbours' pushes disrupt it: measured, it blows up). The
    deck carries SSTHK (*CONTROL_CONTACT card 2) through a round trip."""
    from warpcrash.io.keyword import read, write

    def drifting(ssthk):
        b = wc.ModelBuilder()
        b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
        ids = plate(b, 1, 6, 6.0, 0.0, 1, 1, t=2.0)
        b.set_initial_velocity(list(ids.ravel()), (1.0, 0.0, 0.0))
        b.add_contact(1, "single_surface", parts=[1], ssthk=ssthk)
        return b.finalize(device)

    kept = {}
    for ssthk in (0, 1):
        model = drifting(ssthk)
        assert model.contacts[0].seg_half_thick.numpy() == pytest.approx(0.2 if ssthk == 0 else 1.0)
        _, s = run_sampled(model, 0.05, every=10)
        v = s.v.numpy()
        kept[ssthk] = bool(np.allclose(v[:, 0], 1.0, atol=1e-9) and np.allclose(v[:, 1:], 0.0, atol=1e-9))
        if ssthk == 0:
            assert np.abs(s.fc.numpy()).max() == 0.0
    assert kept == {0: True, 1: False}
    write(drifting(1), str(tmp_path / "t.k"))
    assert read(str(tmp_path / "t.k")).finalize(device).contacts[0].seg_half_thick.numpy() == pytest.approx(1.0)


def test_contact_input_errors():
    b = wc.ModelBuilder()
    with pytest.raises(wc.InputError, match=r"\*CONTACT 3: kind 'tied'"):
        b.add_contact(3, "tied", parts=[1])
    with pytest.raises(wc.InputError, match=r"\*CONTACT_AUTOMATIC_SINGLE_SURFACE 4: needs parts"):
        b.add_contact(4, "single_surface")


def test_contact_deck_round_trip(tmp_path, device):
    """The contact model written as a deck (*CONTACT_AUTOMATIC_NODES_TO_SURFACE_ID, part and node
    sets) reads back to the same interface and the same glstat."""
    from warpcrash.io.keyword import read, write

    b, nids, grid = block_on_plate(mu=0.2)
    b.controls.end_time = 0.5
    m1 = b.finalize(device)
    write(m1, str(tmp_path / "c.k"))
    m2 = read(str(tmp_path / "c.k")).finalize(device)
    c1, c2 = m1.contacts[0], m2.contacts[0]
    assert (c2.cid, c2.kind, c2.friction, c2.sofscl) == (7, "nodes_to_surface", 0.2, 0.1)
    assert np.array_equal(np.sort(c1.slave_nodes.numpy()), np.sort(c2.slave_nodes.numpy()))
    assert c1.seg_nodes.shape == c2.seg_nodes.shape
    wc.simulate(m1, str(tmp_path / "a"))
    wc.simulate(m2, str(tmp_path / "b"))
    _, g1 = read_csv(str(tmp_path / "a" / "glstat.csv"))
    _, g2 = read_csv(str(tmp_path / "b" / "glstat.csv"))
    assert np.allclose(g1, g2, rtol=1e-5, atol=1e-12)


def test_eroded_elements_leave_the_contact_surface(device):
    """With the plate's shells eroded the block falls through: no contact force anywhere."""
    b, nids, grid = block_on_plate(v0=10.0)
    model = b.finalize(device)
    solver = wc.ExplicitSolver(model)
    s = model.state()
    s.sh_failed.fill_(1)
    blk = np.nonzero(np.isin(model.node_ids, nids))[0]
    solver.advance(s, 400)
    assert np.abs(s.contact_force[0].numpy()).max() == 0.0
    assert s.x.numpy()[blk, 2].min() < 0.0  # passed the plate's plane


def node_over_plate(soft=1, vdc=0.0, sofscl=0.1, sfm=1.0, v0=0.0, m=1.0, damping=0.0, gravity=False, z=1.5, ignore=0):
    """One point mass (no element) at height z over the centre of a segment of a fixed 2 x 2 plate
    of 10 mm shells (t = 1 mm: contact surface at z = 0.5)."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    pids = plate(b, 2, 2, 20.0, 0.0, 1000, 5000)
    b.add_spc(pids.ravel(), True, True, True, True, True, True)
    b.add_node(1, 5.0, 5.0, z)
    b.add_mass(1, 1, m)
    b.set_initial_velocity([1], (0.0, 0.0, -v0))
    b.add_contact(1, "nodes_to_surface", slave_nodes=[1], master_parts=[2], soft=soft, vdc=vdc, sofscl=sofscl, sfm=sfm,
                  ignore=ignore)
    if gravity:
        b.set_gravity(0.0, 0.0, -G, lcid=b.add_curve(9, [0.0, 2.0, 1e6], [0.0, 1.0, 1.0]))
    b.controls.mass_damping = damping
    return b


def test_soft0_penalty_stiffness_from_bulk_modulus(device):
    """SOFT = 0: a resting 1 kg node sinks into a shell segment by m g / k with k = SLSFAC SFM K A /
    max diagonal, K = E / (3 (1 - 2 nu)) (1%); gravity ramped in, mass damping settles it."""
    b = node_over_plate(soft=0, sfm=0.01, damping=1.0, gravity=True, z=0.5)
    model = b.finalize(device)
    solver, s = run_sampled(model, 15.0, every=500)
    K = 210.0 / (3.0 * (1.0 - 2.0 * 0.3))
    k = 0.1 * 0.01 * K * 100.0 / np.sqrt(200.0)
    pen = 0.5 - s.x.numpy()[0, 2]
    assert abs(pen / (1.0 * G / k) - 1.0) < 0.01


def test_ignore_tolerates_initial_penetration_and_pushes_back_beyond_it(tmp_path, device):
    """IGNORE = 1: a node that starts 0.3 mm inside the contact surface (z = 0.2, surface at 0.5)
    stays where it is (no kick: IGNORE = 0 throws it out past 0.5), and under gravity sinks by
    m g / k from its initial position (the SOFT = 0 stiffness of the test above, 1%). The deck's
    card C carries IGNORE through a round trip."""
    from warpcrash.io.keyword import read, write

    still = node_over_plate(z=0.2, ignore=1).finalize(device)
    _, s = run_sampled(still, 2.0, every=100)
    assert s.x.numpy()[0, 2] == pytest.approx(0.2, abs=1e-9)
    kicked = node_over_plate(z=0.2, ignore=0).finalize(device)
    _, s = run_sampled(kicked, 2.0, every=100)
    assert s.x.numpy()[0, 2] > 0.5
    b = node_over_plate(soft=0, sfm=0.01, damping=1.0, gravity=True, z=0.2, ignore=1)
    model = b.finalize(device)
    _, s = run_sampled(model, 15.0, every=500)
    K = 210.0 / (3.0 * (1.0 - 2.0 * 0.3))
    k = 0.1 * 0.01 * K * 100.0 / np.sqrt(200.0)
    assert abs((0.2 - s.x.numpy()[0, 2]) / (1.0 * G / k) - 1.0) < 0.01
    write(model, str(tmp_path / "i.k"))
    assert read(str(tmp_path / "i.k")).finalize(device).contacts[0].ignore == 1


def test_soft0_solid_face_stiffness():
    """SOFT = 0 on solid faces: k = SLSFAC K A^2 / V per exterior face (a 2 x 1 x 1 brick of unit
    cubes: A = 1, V = 1), checked against the formula for every segment."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 2.1, 0.25)
    b.add_section_solid(1)
    b.add_part(1, 1, 1)
    add_hex_block(b, 1, 2, 1, 1, (2.0, 1.0, 1.0))
    b.add_contact(1, "single_surface", parts=[1], soft=0, slsfac=0.2)
    m = b.finalize("cpu")
    c = m.contacts[0]
    assert c.seg_nodes.shape[0] == 10  # the shared face is not a segment
    assert np.allclose(c.seg_k.numpy(), 0.2 * 2.1 / (3.0 * 0.5), rtol=1e-6)


def test_viscous_contact_damping_restitution(device):
    """VDC = 20% of critical on a node bouncing off a fixed plate (a linear spring-dashpot contact):
    restitution exp(-zeta pi / sqrt(1 - zeta^2)) = 0.527 (2%: about 31 steps per contact with
    SOFSCL 0.01; without damping the same run gives 1 within 1%)."""
    for vdc, e_exact in ((0.0, 1.0), (20.0, np.exp(-0.2 * np.pi / np.sqrt(1.0 - 0.04)))):
        b = node_over_plate(vdc=vdc, sofscl=0.01, v0=1.0, m=0.01)
        model = b.finalize(device)
        solver, s = run_sampled(model, 2.5, every=50)
        vz = s.v.numpy()[0, 2]
        tol = 0.01 if vdc == 0.0 else 0.02
        assert abs(vz / e_exact - 1.0) < tol, (vdc, vz, e_exact)


def test_friction_decays_from_static_to_dynamic(device):
    """FS 0.7, FD 0.3, DC 1 ms/mm on the 30 deg incline: a block at rest stays (mu = FS > tan 30),
    the same block launched at 1 mm/ms slides with mu(v) = FD + (FS - FD) exp(-DC v): its travel
    after 15 ms matches the integral of dv/dt = g (sin - mu(v) cos) (2%)."""
    th = np.radians(30.0)
    fs, fd, dc = 0.7, 0.3, 1.0
    out = []
    for v0 in (0.0, 1.0):
        b, nids, grid = block_on_plate(mu=fs, v0=0.0, e=2.1, gravity=(G * np.sin(th), 0.0, -G * np.cos(th)),
                                       gravity_ramp=5.0 if v0 == 0.0 else 0.0)
        b.contacts[0].update(fd=fd, dc=dc)
        b._node_xyz[0][:, 2] -= 0.5
        if v0:
            b.set_initial_velocity(list(nids), (v0, 0.0, 0.0))
        model = b.finalize(device)
        blk = np.nonzero(np.isin(model.node_ids, nids))[0]
        solver, s = run_sampled(model, 15.0, every=100)
        t = float(s.time.numpy()[0])
        out.append(((s.x.numpy()[blk, 0] - model.x0.numpy()[blk, 0]).mean(), t))
    (u_rest, t_rest), (u_slide, t) = out
    assert abs(u_rest) < 1e-2 * 0.5 * G * np.sin(th) * t_rest**2
    # reference: RK4 of the one-dimensional sliding law
    x, v, h = 0.0, 1.0, 1e-3
    acc = lambda v: G * (np.sin(th) - (fd + (fs - fd) * np.exp(-dc * v)) * np.cos(th))  # noqa: E731
    for _ in range(int(round(t / h))):
        k1v, k1x = acc(v), v
        k2v, k2x = acc(v + 0.5 * h * k1v), v + 0.5 * h * k1v
        k3v, k3x = acc(v + 0.5 * h * k2v), v + 0.5 * h * k2v
        k4v, k4x = acc(v + h * k3v), v + h * k3v
        x += h * (k1x + 2 * k2x + 2 * k3x + k4x) / 6
        v += h * (k1v + 2 * k2v + 2 * k3v + k4v) / 6
    assert abs(u_slide / x - 1.0) < 0.02


def test_two_runs_give_identical_glstat_and_rcforc(tmp_path):
    """CPU: the same contact model run twice writes byte-identical glstat and rcforc (the GPU's
    run-to-run spread, from the order of atomic force sums, is measured in benchmarks/gpu_checks.py)."""
    out = []
    for k in range(2):
        b, nids, grid = block_on_plate(mu=0.3, v0=2.0)
        b.controls.end_time = 0.3
        wc.simulate(b.finalize("cpu"), str(tmp_path / str(k)))
        out.append([(tmp_path / str(k) / f).read_bytes() for f in ("glstat.csv", "rcforc.csv")])
    assert out[0] == out[1]
    _, rc = read_csv(str(tmp_path / "0" / "rcforc.csv"))
    assert np.allclose(rc[rc[:, 5] == 1, 2:5], -rc[rc[:, 5] == 2, 2:5])  # both sides reported


def test_beam_nodes_are_single_surface_slaves(device):
    """A beam (tube, d = 10 mm) falling flat onto a shell plate in the same single surface contact
    stops with its axis at the plate's contact surface + its radius (0.5 + 5 mm, within 5% of the
    radius) instead of passing through."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    pids = plate(b, 2, 8, 40.0, 0.0, 1000, 5000)
    b.add_spc(pids.ravel(), True, True, True, True, True, True)
    b.add_section_beam(3, "tube", (10.0, 1.0))
    b.add_part(3, 3, 1)
    nb = 8
    ids = 1 + np.arange(nb + 1)
    b.add_nodes(ids, np.stack([np.linspace(5.0, 35.0, nb + 1), np.full(nb + 1, 20.0), np.full(nb + 1, 8.0)], 1))
    b.add_beams(np.arange(1, nb + 1), 3, np.stack([ids[:-1], ids[1:]], 1), orientation=[(0.0, 0.0, 1.0)] * nb)
    b.set_initial_velocity(list(ids), (0.0, 0.0, -2.0))
    b.add_contact(1, "single_surface", parts=[2, 3])
    model = b.finalize(device)
    bi = np.nonzero(np.isin(model.node_ids, ids))[0]
    zmin = []
    run_sampled(model, 3.0, every=20, sample=lambda s, t: zmin.append(s.x.numpy()[bi, 2].min()))
    assert min(zmin) > 5.5 - 0.05 * 5.0


def test_stiffener_outside_the_interface_gives_its_shell_nodes_no_offset(device):
    """A 60 x 80 mm box beam welded along a row of a 5 mm shell plate's nodes (a cab floor's frame,
    found in session 18: its nodes took the beam's 40 mm half size and penetrated their own
    plate's neighbouring segments; on the fine truck that contact made 10 kJ in 30 ms). The beam's
    part is not in the single surface, so the plate's nodes keep half the shell thickness (exact),
    and the plate, vibrating freely in bending, never touches itself: no contact force at any
    sampled cycle and a sliding energy of exactly 0. With the beam's part listed, its nodes take
    its 40 mm (beam contact, as before)."""
    def model(parts):
        b = wc.ModelBuilder()
        b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
        ids = plate(b, 1, 8, 40.0, 0.0, 1, 1, t=1.0)
        b.add_section_beam(3, "box", (60.0, 80.0, 3.0))
        b.add_part(3, 3, 1)
        row = ids[:, 4]
        b.add_beams(1000 + np.arange(8), 3, np.stack([row[:-1], row[1:]], 1), orientation=[(0.0, 0.0, 1.0)] * 8)
        xy = np.linspace(0.0, 40.0, 9)
        for i in range(9):  # first bending mode's shape: v_z = 1 mm/ms sin(pi x / L)
            b.set_initial_velocity(list(ids[i]), (0.0, 0.0, float(np.sin(np.pi * xy[i] / 40.0))))
        b.add_contact(1, "single_surface", parts=parts)
        return b.finalize(device), ids, row

    m, ids, row = model([1])
    c = m.contacts[0]
    half = dict(zip(c.slave_nodes.numpy().tolist(), c.slave_half_thick.numpy().tolist()))
    rows = np.nonzero(np.isin(m.node_ids, row))[0]
    assert all(half[int(k)] == 0.5 for k in rows)
    fc = []
    _, s = run_sampled(m, 0.2, every=10, sample=lambda s, t: fc.append(float(np.abs(s.fc.numpy()).max())))
    assert max(fc) == 0.0 and float(s.contact_work.numpy().sum()) == 0.0
    assert float(np.abs(s.v.numpy()[:, 2]).max()) > 0.1  # it did vibrate
    m2, _, _ = model([1, 3])
    c2 = m2.contacts[0]
    half2 = dict(zip(c2.slave_nodes.numpy().tolist(), c2.slave_half_thick.numpy().tolist()))
    assert all(half2[int(k)] == 40.0 for k in rows)


def test_candidate_overflow_is_reported(tmp_path, device, monkeypatch):
    """The broad phase keeps CONTACT_CANDIDATES segments per slave node; a node with more walks
    the hash grid in the cycle instead, and the run says so (summary and a warning). With a limit
    of 2 the 50 m/s plates above overflow, and end where they end with the default 96 (no contact
    missed: the same positions to 1e-9 of the plate size). So do the nodes whose pairs find the
    pair arrays (CONTACT_PAIRS_PER_NODE x slave nodes) full."""
    import warpcrash.solver as solver_mod

    def plates():
        b = wc.ModelBuilder()
        b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
        a = plate(b, 1, 8, 40.0, 0.0, 1, 1)
        c = plate(b, 2, 7, 40.0, 4.0, 1000, 1000)
        b.set_initial_velocity(list(a.ravel()), (0.0, 0.0, 25.0))
        b.set_initial_velocity(list(c.ravel()), (0.0, 0.0, -25.0))
        b.add_contact(1, "single_surface", parts=[1, 2])
        b.controls.end_time = 0.05
        return b.finalize(device)

    r = wc.simulate(plates(), str(tmp_path / "a"))
    assert "contact_candidate_overflow" not in r.summary
    monkeypatch.setattr(solver_mod, "CONTACT_CANDIDATES", 2)
    with pytest.warns(UserWarning, match="CONTACT_CANDIDATES = 2"):
        r2 = wc.simulate(plates(), str(tmp_path / "b"))
    assert r2.summary["contact_candidate_overflow"][1] > 0
    assert np.abs(r2.state.x.numpy() - r.state.x.numpy()).max() < 1e-9 * 40.0
    # the pair arrays full (room for 0.05 pairs per slave node): the nodes past their end overflow too
    monkeypatch.setattr(solver_mod, "CONTACT_CANDIDATES", 96)
    monkeypatch.setattr(solver_mod, "CONTACT_PAIRS_PER_NODE", 0.05)
    with pytest.warns(UserWarning, match="CONTACT_PAIRS_PER_NODE"):
        r3 = wc.simulate(plates(), str(tmp_path / "c"))
    assert r3.summary["contact_candidate_overflow"][1] > 0
    assert np.abs(r3.state.x.numpy() - r.state.x.numpy()).max() < 1e-9 * 40.0


def test_size_classes_keep_the_reach_of_fine_segments_short(device):
    """One single surface over a fine plate (2 mm quads) and one coarse segment (40 mm): the
    segments fall into two size classes, the fine class keeps a reach of its own size (under
    5 mm; a single reach set by the coarse segment would be ~57 mm), and the fine plate closing at
    10 m/s on the coarse one still stays above it (no node through its mid-plane)."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    fine = plate(b, 1, 10, 20.0, 2.0, 1, 1)
    coarse = plate(b, 2, 1, 40.0, 0.0, 1000, 1000)
    b.add_spc(list(coarse.ravel()), True, True, True, True, True, True)
    ids = fine.ravel()
    b.set_initial_velocity(list(ids), (0.0, 0.0, -10.0))
    b.add_contact(1, "single_surface", parts=[1, 2])
    model = b.finalize(device)
    c = model.contacts[0]
    assert len(c.class_count) == 2 and c.class_count[-1] == 1
    assert c.class_radius[0] < 5.0 < 50.0 < c.class_radius[-1]
    ifine = np.nonzero(np.isin(model.node_ids, ids))[0]
    zmin = []
    run_sampled(model, 0.6, every=5, sample=lambda s, t: zmin.append(s.x.numpy()[ifine, 2].min()))
    assert min(zmin) > 0.0


def test_broad_phase_finds_every_segment_within_reach_plain_and_replayed(device):
    """The broad-phase grid against brute force: four plates of three segment sizes (2, 5 and
    40 mm: three size classes, so three grids), one of them 1.5 m away so that the coarse class's
    grid (8 cells a side) wraps around. Every slave node's candidates must be exactly the segments
    whose centroid lies within that segment's reach plus the node's offset (float32 borderline
    cases within 1e-4 of the reach excused), once each, not its own. Then the rebuild is captured
    as a graph, the nodes are moved (one plate 7 mm sideways, out of the first bounding box, all jittered 0.5 mm) and the graph
    replayed: the lists must be those of the moved nodes. (A graph of several wp.HashGrid builds
    gave every grid the last one's descriptor on CUDA: this test, run on a GPU, catches that.)
    Both times the pairs must be stored node after node (each node's first pair the exclusive
    scan of the counts), each node's as the broad phase found them.
    The first build has no dt yet: every segment has its largest reach (half diagonal hd +
    thickness offset + hd of motion margin). For the replay one node moves at 50 mm/ms and
    dt = 1e-3 ms, so the margin is 4 x 10 cycles x dt x 50 = 2 mm: the 2 mm segments keep their
    largest margin (hd 1.41), the 5 mm ones get 2 mm (hd 3.54), the 40 mm ones the floor 0.2 hd."""
    from warpcrash.solver import ExplicitSolver
    import warp as wp

    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    plate(b, 1, 10, 20.0, 2.0, 1, 1)
    plate(b, 2, 4, 20.0, 4.0, 1000, 1000)
    plate(b, 3, 1, 40.0, 0.0, 2000, 2000)
    far = plate(b, 4, 10, 20.0, 1.0, 3000, 3000)
    b.add_contact(1, "single_surface", parts=[1, 2, 3, 4])
    model = b.finalize(device)
    c = model.contacts[0]
    assert len(c.class_count) == 3
    iff = np.nonzero(np.isin(model.node_ids, far.ravel()))[0]
    solver = ExplicitSolver(model)
    state = model.state()
    x0 = state.x.numpy().copy()
    x0[iff, 0] += 1500.0
    wp.copy(state.x, wp.array(x0, dtype=wp.vec3d, device=device))
    seg = c.seg_nodes.numpy()
    slave = c.slave_nodes.numpy()
    hs = c.slave_half_thick.numpy()
    reach = c.seg_reach.numpy()
    hd = c.seg_half_diag.numpy()
    origin = np.asarray(c.origin)
    def check(x, reach):
        cen = (x[seg].mean(axis=1) - origin).astype(np.float32)
        p = (x[slave] - origin).astype(np.float32)
        d2 = ((cen[None, :, :] - p[:, None, :]) ** 2).sum(axis=2)
        r2 = (reach[None, :] + hs[:, None]) ** 2
        own = (seg[None, :, :] == slave[:, None, None]).any(axis=2)
        must = (d2 <= r2 * (1.0 - 1e-4)) & ~own
        allowed = (d2 <= r2 * (1.0 + 1e-4)) & ~own
        cp = solver._cands[0]
        lists, cn = cp.lists(), cp.count.numpy()
        assert (cn >= 0).all() and must.sum(axis=1).max() > 4
        assert np.array_equal(cp.start.numpy(), np.concatenate([[0], np.cumsum(cn)[:-1]]))
        assert np.array_equal(cp.node.numpy()[:cn.sum()], np.repeat(np.arange(len(slave)), cn))
        for i in range(len(slave)):
            got = lists[i]
            assert len(set(got)) == len(got)
            assert set(np.nonzero(must[i])[0]) <= set(got) <= set(np.nonzero(allowed[i])[0]), f"slave {i}"
        rows = cp.rows.numpy()
        assert all(np.array_equal(lists[i], rows[i, :cn[i]]) for i in range(len(slave)))

    solver.rebuild_contact(state)
    check(x0, reach)
    with wp.ScopedCapture(device=device) as cap:
        solver.rebuild_contact(state)
    rng = np.random.default_rng(3)
    x1 = x0 + rng.uniform(-0.5, 0.5, x0.shape)
    x1[np.isin(model.node_ids, np.arange(1000, 1100)), 1] -= 7.0
    wp.copy(state.x, wp.array(x1, dtype=wp.vec3d, device=device))
    v1 = np.zeros_like(x1)
    v1[17] = (30.0, 0.0, 40.0)  # 50 mm/ms
    wp.copy(state.v, wp.array(v1, dtype=wp.vec3d, device=device))
    wp.copy(state.dt, wp.array(np.array([1e-3, 1e-3], np.float32), dtype=float, device=device))
    wp.capture_launch(cap.graph)
    margin = 4.0 * 10 * 1e-3 * 50.0
    assert abs(solver.contact_margin.numpy()[0] - margin) < 1e-5
    check(x1, reach - hd + np.clip(margin, 0.2 * hd, hd))
    hds = np.unique(hd.round(2))  # the case covers the clamp's three branches: largest, margin, floor
    assert np.allclose(np.clip(margin, 0.2 * hds, hds), [1.41, 2.0, 5.657], atol=0.01)


def test_broad_phase_margin_covers_prescribed_motion_that_has_not_started():
    """A node at rest whose prescribed velocity will jump to 50 mm/ms (curve 0 -> 1 at t = 5 ms,
    scale 50; components 30 and 40) must widen the margin before it moves: the margin is
    4 x 10 cycles x dt x max(max |v|, the largest prescribed speed) = 2 mm at dt = 1e-3 ms."""
    from warpcrash.solver import ExplicitSolver
    import warp as wp

    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    ids = plate(b, 1, 4, 20.0, 0.0, 1, 1)
    b.add_contact(1, "single_surface", parts=[1])
    b.add_curve(7, [0.0, 5.0, 5.001, 100.0], [0.0, 0.0, 1.0, 1.0])
    b.add_prescribed_velocity([int(ids[2, 2])], 1, 7, 30.0)
    b.add_prescribed_velocity([int(ids[2, 2])], 3, 7, -40.0)
    model = b.finalize("cpu")
    solver = ExplicitSolver(model)
    state = model.state()
    wp.copy(state.dt, wp.array(np.array([1e-3, 1e-3], np.float32), dtype=float, device="cpu"))
    solver.rebuild_contact(state)
    assert np.abs(state.v.numpy()).max() == 0.0
    assert abs(solver.contact_margin.numpy()[0] - 4.0 * 10 * 1e-3 * 50.0) < 1e-5


@pytest.mark.parametrize("layout, speed, clamp", [("closing", 200.0, "one half diagonal"), ("closing", 3.7, "floor"),
                                                  ("spreading", 3.3, "floor")])
def test_broad_phase_rebuilds_when_the_relative_motion_uses_up_the_margin(layout, speed, clamp):
    """Elastic plates in rigid motion (no strain, so dt stays constant), never in contact. The
    contact nodes' displacements since the last rebuild d bound any two nodes' relative motion by
    min(|max d - min d| per axis, 2 max |d - c|) for any common c (the solver's: the middle of
    the last check's per-axis bounds), and the candidates cover a relative motion up to m =
    clamp(4 NSBCS dt v_max, 0.2 hd, hd) (hd: the segments' half diagonal). So after the start-up
    rebuilds (the first one has no dt yet) the broad phase runs every
    ceil((m - TRIGGER_LOOKAHEAD dt v_max) / (g dt)) + 1 cycles, g the growth of that bound: the
    trigger of cycle k reads x^k and decides cycle k + 1's rebuild, so it adds the next cycle's
    relative motion at most (2 dt v_max, twice over). closing: two plates 30 mm apart, both translating at 10 mm/ms
    along x (a common motion the candidates do not care about), the upper one closing at `speed`:
    g = speed, with m clamped at one half diagonal at 200 mm/ms and at the floor at 3.7. spreading:
    four plates side by side in a plane moving apart along +-x and +-y at `speed`: g = 2 speed
    (2 max |d - c|, c = 0), where the per-axis bounds alone would give 2 sqrt(2) speed. Exact
    integers (the ratio is kept away from an integer)."""
    from warpcrash.kernels.contact import TRIGGER_LOOKAHEAD
    from warpcrash.solver import ExplicitSolver

    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    if layout == "closing":
        a = plate(b, 1, 4, 20.0, 0.0, 1, 1)
        c = plate(b, 2, 4, 20.0, 30.0, 1000, 1000)
        b.set_initial_velocity(list(a.ravel()), (10.0, 0.0, 0.0))
        b.set_initial_velocity(list(c.ravel()), (10.0, 0.0, -speed))
        parts, v_max, growth = [1, 2], float(np.hypot(10.0, speed)), speed
    else:
        b.add_section_shell(1, 1.0, nip=3)
        xs = np.linspace(-10.0, 10.0, 5)
        X, Y = (g.ravel() for g in np.meshgrid(xs, xs, indexing="ij"))
        for k, (ox, oy) in enumerate([(40.0, 0.0), (-40.0, 0.0), (0.0, 40.0), (0.0, -40.0)]):
            b.add_part(k + 1, 1, 1)
            ids = 1000 * k + 1 + np.arange(25).reshape(5, 5)
            b.add_nodes(ids.ravel(), np.stack([X + ox, Y + oy, 0.0 * X], 1))
            b.add_shells(1000 * k + 1 + np.arange(16), k + 1,
                         [[ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]] for i in range(4) for j in range(4)])
            b.set_initial_velocity(list(ids.ravel()), (speed * np.sign(ox), speed * np.sign(oy), 0.0))
        parts, v_max, growth = [1, 2, 3, 4], speed, 2.0 * speed
    b.add_contact(1, "single_surface", parts=parts)
    model = b.finalize("cpu")
    solver = ExplicitSolver(model)
    s = model.state()
    solver.advance(s, 3)
    assert int(solver.contact_rebuilds.numpy()[0]) == 3  # the warm-up and cycles 1, 2 (no dt before)
    dt = float(s.dt.numpy()[1])
    hd = float(model.contacts[0].seg_half_diag.numpy().min())
    assert np.allclose(model.contacts[0].seg_half_diag.numpy(), hd)
    m = float(np.clip(4.0 * 10 * dt * v_max, 0.2 * hd, hd))
    assert m == {"one half diagonal": hd, "floor": 0.2 * hd}[clamp]
    # the trigger at cycle k (x^k) decides cycle k + 1's broad phase: due when the bound plus the
    # next cycle's motion at most, TRIGGER_LOOKAHEAD dt v_max, reaches m
    ratio = (m - TRIGGER_LOOKAHEAD * dt * v_max) / (growth * dt)
    assert abs(ratio - round(ratio)) > 0.05
    every = int(np.ceil(ratio)) + 1
    counts = []
    for _ in range(4 * every):
        solver.step(s)
        counts.append(int(solver.contact_rebuilds.numpy()[0]))
    assert float(s.dt.numpy()[1]) == dt
    # the rebuild at cycle 2 measured from its positions, the next ones every `every` cycles from
    # it (the loop's first cycle is cycle 4: counts[j] is after cycle j + 4)
    rebuilt = np.nonzero(np.diff([3] + counts))[0] + 2  # the rebuilds' cycles counted from cycle 2
    assert np.array_equal(rebuilt, every * np.arange(1, len(rebuilt) + 1)) and len(rebuilt) == 4


def test_rebuild_interval_nsbcs_changes_the_candidates_not_the_result(tmp_path):
    """*CONTROL_CONTACT NSBCS (the motion margin covers NSBCS cycles at the largest speed; the
    broad phase runs when the measured relative motion uses it up): two plates closing at 50 m/s
    under single surface contact (contact force on: sliding energy > 0) give the same state, to
    float32 rounding, with a rebuild forced every cycle and with NSBCS = N, rebuilt when due. N
    is chosen so that the margin matters: the plates close by 6 mm per N cycles, more than a
    segment's reach without its margin (half diagonal + thickness offsets), so the margin asked
    for is clamped at one half diagonal and a rebuild comes only every half diagonal of closing.
    NSBCS travels through a deck round trip; a negative one is refused naming the keyword."""
    from warpcrash.io.keyword import read, write
    from warpcrash.io.results import energy_snapshot

    def plates(nsbcs, gap):
        b = wc.ModelBuilder()
        b.add_material_piecewise_linear_plasticity(1, 7.85e-6, 210.0, 0.3, sigy=0.3, etan=1.0)
        a = plate(b, 1, 8, 40.0, 0.0, 1, 1)
        c = plate(b, 2, 7, 40.0, gap, 1000, 1000)
        b.set_initial_velocity(list(a.ravel()), (0.0, 0.0, 25.0))
        b.set_initial_velocity(list(c.ravel()), (0.0, 0.0, -25.0))
        b.add_contact(1, "single_surface", parts=[1, 2])
        b.controls.contact_rebuild_cycles = nsbcs
        return b.finalize("cpu")

    probe = plates(1, 20.0)
    s = probe.state()
    wc.ExplicitSolver(probe).advance(s, 2)
    dt = float(s.dt.numpy()[1])
    closing = 6.0  # mm per rebuild interval, at 50 mm/ms relative
    n = int(round(closing / (50.0 * dt)))
    closing = 50.0 * n * dt
    g1 = 6.5  # gap at the last rebuild before contact
    hd = probe.contacts[0].seg_half_diag.numpy()
    offset = 1.0  # both plates' half thicknesses
    assert g1 > offset + 1.2 * hd.max() and g1 < offset + 2.0 * hd.min()  # needs more than the floor
    assert 4.0 * n * dt * 25.0 > hd.max()  # the margin asked for is clamped at one half diagonal
    assert g1 - closing < offset and closing > hd.max() + offset  # next rebuild: after contact
    gap = g1 + closing
    assert gap > offset + 2.0 * hd.max()  # the first rebuild (largest margin) finds nothing

    states = []
    for nsbcs in (1, n):
        model = plates(nsbcs, gap)
        solver = wc.ExplicitSolver(model)
        assert solver.contact_rebuild_cycles == nsbcs
        s = model.state()
        if nsbcs == 1:
            for _ in range(1000):
                solver.step(s, rebuild_contact=True)
        else:
            solver.advance(s, 1000)
            assert 3 < int(solver.contact_rebuilds.numpy()[0]) < 50  # (14: a rebuild per half diagonal of relative motion)
        states.append((s.x.numpy().copy(), s.v.numpy().copy(), energy_snapshot(model, s).sliding))
    assert abs(states[0][2]) > 0.0
    # another candidate list may sum a node's contact forces in another order: float32 rounding
    # only (a node missing its segment for part of an interval would change its speed by the
    # penalty force's impulse, orders more: without the motion margin the plates meet 0.5 mm too
    # deep)
    assert np.abs(states[0][0] - states[1][0]).max() < 1e-5
    assert np.abs(states[0][1] - states[1][1]).max() < 1e-5 * np.abs(states[0][1]).max()
    write(plates(25, 4.0), str(tmp_path / "n.k"))
    assert wc.ExplicitSolver(read(str(tmp_path / "n.k")).finalize("cpu")).contact_rebuild_cycles == 25
    deck = tmp_path / "bad.k"
    deck.write_text("*KEYWORD\n*CONTROL_CONTACT\n       0.1\n         0         0        -5\n*END\n")
    with pytest.raises(wc.InputError, match=r"\*CONTROL_CONTACT: NSBCS = -5"):
        read(str(deck))


@pytest.mark.parametrize("vc", [0.0, 4.905e-5])
def test_viscous_friction_limit_vc_caps_the_friction_at_vc_times_the_segment_area(tmp_path, vc):
    """*CONTACT card 2 VC: the friction force is at most VC x A_cont, A_cont the contacted segment's
    area (LS-DYNA). A 1 kg point mass resting on a fixed plate (10 mm segments: 100 mm^2) under
    gravity, launched along it at 0.2 mm/ms, FS = FD = 1: without VC it stops after v0^2 / (2 mu g)
    = 2.04 mm; with VC = 4.905e-5 GPa the force is capped at 4.905e-3 kN, half of mu m g, and it
    stops after v0^2 m / (2 VC A) = 4.08 mm (0.2%, measured 1e-6 and 1.2e-4: the penalty contact
    settles in its first steps, damped by VDC, with the normal force off m g). VC travels through
    the deck."""
    from warpcrash.io.keyword import read, write

    b = node_over_plate(vdc=40.0, z=0.5)
    b.contacts[0].update(friction=1.0, fd=1.0, vc=vc)
    v0 = 0.2
    b.set_initial_velocity([1], (v0, 0.0, 0.0))
    b.set_gravity(0.0, 0.0, -G)
    write(b.finalize("cpu"), str(tmp_path / "vc.k"))
    model = read(str(tmp_path / "vc.k")).finalize("cpu")
    assert model.contacts[0].vc == pytest.approx(vc)
    node = int(np.nonzero(model.node_ids == 1)[0][0])
    solver, s = run_sampled(model, 50.0, every=500)
    travel = s.x.numpy()[node, 0] - 5.0
    expected = v0**2 / (2.0 * G) if vc == 0.0 else v0**2 * 1.0 / (2.0 * vc * 100.0)
    assert abs(s.v.numpy()[node, 0]) < 1e-6
    assert abs(travel / expected - 1.0) < 0.002, (travel, expected)


def test_surface_to_surface_meets_only_the_other_side_and_balances_momentum(tmp_path):
    """*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE (through a deck, SSTYP / MSTYP 2 part sets, and again
    with both sides as *SET_SEGMENT, SSTYP / MSTYP 0, naming the same shells): the
    slave side is plate A and plate C lying 0.3 mm above it, inside each other's contact thickness
    (1 mm shells); the master side plate B, 4 mm above, closes on them at 50 m/s. LS-DYNA's
    symmetric treatment: A's and C's nodes against B's segments and B's nodes against theirs, never
    A against C. Checked: B stays above C (C, pushed down, passes through A: one side); A, never touched
    by B, keeps its nodes exactly at rest (single surface over the same parts pushes it away from
    C at once); the impulse rcforc reports on the slave side (side 1) is the slave plates' change
    of momentum, and the master side's (side 2) its negative (1e-6, measured 1.4e-8: every cycle is
    written, and the rows' central time differences are the (dt^{n-1/2} + dt^{n+1/2}) / 2 with which
    the force at t^n changes the momentum); total momentum is conserved (1e-6 of the initial |p|: float32 forces, measured 3.4e-8)."""
    from warpcrash.io.keyword import read, write

    def quads(ids):  # a plate's shells by their nodes
        n = ids.shape[0] - 1
        return [[ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]] for i in range(n) for j in range(n)]

    def build(kind, segments=False):
        b = wc.ModelBuilder()
        b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
        a = plate(b, 1, 8, 40.0, 0.0, 1, 1)
        c = plate(b, 3, 8, 40.0, 0.3, 3000, 3000)
        m = plate(b, 2, 7, 40.0, 4.3, 1000, 1000)
        b.set_initial_velocity(list(m.ravel()), (0.0, 0.0, -50.0))
        if kind == "single_surface":
            b.add_contact(1, kind, parts=[1, 2, 3])
        elif segments:  # the same sides as segment sets (SSTYP / MSTYP 0)
            b.add_contact(1, kind, slave_segments=quads(a) + quads(c), master_segments=quads(m))
        else:
            b.add_contact(1, kind, parts=[1, 3], master_parts=[2])
        b.controls.end_time = 0.2
        b.controls.glstat_dt = 1e-4  # below the step: every cycle written (rcforc is the impulse's integrand)
        return b, a, c, m

    b, a, c, m = build("single_surface")
    model = b.finalize("cpu")
    ia = np.nonzero(np.isin(model.node_ids, a.ravel()))[0]
    solver, s = run_sampled(model, 0.02, every=5)
    assert np.abs(s.v.numpy()[ia]).max() > 1.0  # single surface: A and C push each other apart

    for segments in (False, True):
        b, a, c, m = build("surface_to_surface", segments)
        write(b.finalize("cpu"), str(tmp_path / "s2s.k"))
        text = (tmp_path / "s2s.k").read_text()
        assert "*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE_ID" in text and ("*SET_SEGMENT" in text) == segments
        model = read(str(tmp_path / "s2s.k")).finalize("cpu")
        idx = {k: np.nonzero(np.isin(model.node_ids, g.ravel()))[0] for k, g in (("a", a), ("c", c), ("m", m))}
        mass = model.node_mass_host
        res = wc.simulate(model, str(tmp_path / f"out{int(segments)}"))
        s = res.state
        x, v = s.x.numpy(), s.v.numpy()
        assert np.all(v[idx["a"]] == 0.0) and np.all(x[idx["a"]] == model.x0.numpy()[idx["a"]])
        p0 = 50.0 * mass[idx["m"]].sum()
        pz = {k: (mass[i] * v[i, 2]).sum() for k, i in idx.items()}
        assert abs(pz["c"]) > 0.5 * p0  # the contact happened: B gave C most of its momentum
        assert abs(sum(pz.values()) + p0) < 1e-6 * p0  # float32 forces (measured 3.4e-8)
        names, rc = read_csv(str(tmp_path / f"out{int(segments)}" / "rcforc.csv"))
        t = rc[rc[:, -1] == 1, 0]
        w = np.gradient(t)  # each row's share of the time axis
        imp1 = (rc[rc[:, -1] == 1, 4] * w).sum()
        imp2 = (rc[rc[:, -1] == 2, 4] * w).sum()
        assert abs(imp1 / (pz["a"] + pz["c"]) - 1.0) < 1e-6, (imp1, pz)
        assert imp2 == pytest.approx(-imp1)
        assert x[idx["m"], 2].min() > x[idx["c"], 2].max()  # B did not pass C (C, hit, passes through A)


def test_nodes_to_surface_slave_side_given_as_a_part(tmp_path):
    """*CONTACT_AUTOMATIC_NODES_TO_SURFACE with SSTYP 3 / 2 (the slave side as a part or part set:
    its elements' nodes) is the contact of the explicit node set: the block's nodes exactly, and
    the same state after the block's impact on the plate (1.5 ms), bit for bit; through a deck."""
    from warpcrash.io.keyword import read, write

    states = []
    for by_part in (False, True):
        b, nids, grid = block_on_plate()
        if by_part:
            b.contacts[0].update(slave=None, parts=[1])
            write(b.finalize("cpu"), str(tmp_path / "p.k"))
            deck = (tmp_path / "p.k").read_text()
            assert "*CONTACT_AUTOMATIC_NODES_TO_SURFACE_ID" in deck
            b = read(str(tmp_path / "p.k"))
        model = b.finalize("cpu")
        assert sorted(model.node_ids[model.contacts[0].slave_nodes.numpy()]) == sorted(nids)
        solver, s = run_sampled(model, 1.5, every=50)
        states.append((s.x.numpy().copy(), s.v.numpy().copy()))
    assert np.abs(states[0][1]).max() > 0.5
    assert np.array_equal(states[0][0], states[1][0]) and np.array_equal(states[0][1], states[1][1])


def test_segment_set_master_surface_is_only_its_segments(tmp_path):
    """*SET_SEGMENT as the master side (MSTYP 0) of a nodes-to-surface contact: of a fixed 2 x 2
    plate of 10 mm shells, the set names one segment (its nodes in another order than the
    shell's). Two 1 kg point masses fall at 1 mm/ms, one over that segment, one over its
    neighbour: the first bounces back at its impact speed (frictionless penalty contact, elastic:
    energy conserved, within 1%), the second falls through untouched (its speed exactly 1 mm/ms).
    The same through a deck (*SET_SEGMENT written and read back); a segment that is no element's
    face is refused naming it, and so is an interior face of a solid block."""
    from warpcrash.io.keyword import read, write

    def build(segs):
        b = wc.ModelBuilder()
        b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
        ids = plate(b, 2, 2, 20.0, 0.0, 1000, 5000)
        b.add_spc(ids.ravel(), True, True, True, True, True, True)
        b.add_node(1, 5.0, 5.0, 1.5)
        b.add_node(2, 15.0, 5.0, 1.5)
        for n in (1, 2):
            b.add_mass(n, n, 1.0)
        b.set_initial_velocity([1, 2], (0.0, 0.0, -1.0))
        b.add_segment_set(7, segs(ids))
        b.add_contact(1, "nodes_to_surface", slave_nodes=[1, 2], master_segments={"set": 7})
        return b

    one = lambda ids: [[ids[1, 0], ids[1, 1], ids[0, 1], ids[0, 0]]]  # segment (0, 0), turned by one node
    b = build(one)
    write(b.finalize("cpu"), str(tmp_path / "seg.k"))
    assert "*SET_SEGMENT" in (tmp_path / "seg.k").read_text()
    for model in (b.finalize("cpu"), read(str(tmp_path / "seg.k")).finalize("cpu")):
        assert model.contacts[0].seg_nodes.shape[0] == 1
        _, s = run_sampled(model, 3.0, every=200)
        row = {int(n): i for i, n in enumerate(model.node_ids)}
        v, x = s.v.numpy(), s.x.numpy()
        assert v[row[1], 2] == pytest.approx(1.0, rel=0.01) and x[row[1], 2] > 0.5
        assert v[row[2], 2] == -1.0 and x[row[2], 2] < -1.0

    with pytest.raises(wc.InputError, match=r"\*CONTACT 1: master segment \(1000, 1001, 1004, 1008\)"):
        build(lambda ids: [[1000, 1001, 1004, 1008]]).finalize("cpu")
    # a solid block of 2 x 1 x 1 hexes: its top faces are segments, the face the two share is not
    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    b.add_section_solid(1)
    b.add_part(1, 1, 1)
    nids, xyz, grid = add_hex_block(b, 1, 2, 1, 1, (20.0, 10.0, 10.0))
    b.add_node(100, 5.0, 5.0, 12.0)
    g = np.zeros((3, 2, 2), np.int64)  # node ids on the (i, j, k) lattice
    g[tuple(grid.T)] = nids
    top = [g[0, 0, 1], g[1, 0, 1], g[1, 1, 1], g[0, 1, 1]]
    shared = [g[1, 0, 0], g[1, 1, 0], g[1, 1, 1], g[1, 0, 1]]
    b.add_contact(1, "nodes_to_surface", slave_nodes=[100], master_segments=[top])
    assert b.finalize("cpu").contacts[0].seg_nodes.shape[0] == 1
    b.contacts[0]["master_segs"] = np.array([shared])
    with pytest.raises(wc.InputError, match="is not the face of a shell or the exterior face of a solid"):
        b.finalize("cpu")
    deck = tmp_path / "bad.k"
    deck.write_text("*KEYWORD\n*CONTACT_AUTOMATIC_NODES_TO_SURFACE\n         1         9         4         0\n       0.0\n*END\n")
    with pytest.raises(wc.InputError, match=r"MSID segment set 9 is not defined \(\*SET_SEGMENT\)"):
        read(str(deck))
