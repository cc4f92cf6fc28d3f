"""Loads and conditions against closed-form motion: gravity, friction on a stonewall,
prescribed velocity, rotational initial velocity, mass scaling."""
import json

import numpy as np
import pytest

import warpcrash as wc
from warpcrash.io.results import read_csv
from warpcrash.mesh import add_hex_block

G = 9.81e-3  # mm/ms^2


def block(b, origin=(0.0, 0.0, 0.0), n=2, size=10.0, ro=7.85e-6, e=0.21, ihq=1):
    b.add_material_elastic(1, ro, e, 0.3)
    b.add_section_solid(1)
    b.add_hourglass(1, ihq, 0.1)
    b.add_part(1, 1, 1, hgid=1)
    return add_hex_block(b, 1, n, n, n, (size, size, size), origin=origin)


def test_free_fall_and_gravity_work(tmp_path, device):
    """z(t) = z0 - g t^2 / 2 (1e-6: exact for central difference with constant a); the gravity
    work equals the kinetic energy gained: energy ratio 1 within 1e-4 after 100 cycles (the
    leapfrog kinetic energy 1/2 m v^{n-1/2}.v^{n+1/2} is short of 1/2 m v_n^2 by 1/(4 n^2))."""
    b = wc.ModelBuilder()
    nids, xyz, grid = block(b)
    b.set_gravity(0.0, 0.0, -G)
    b.add_history_nodes([nids[0]])
    b.controls.end_time = 5.0
    b.controls.dt_max = 0.01
    model = b.finalize(device)
    res = wc.simulate(model, str(tmp_path))
    t = res.summary["simulated_time"]
    z = res.state.x.numpy()[0, 2]
    assert abs((xyz[0, 2] - z) / (0.5 * G * t * t) - 1.0) < 1e-6
    names, g = read_csv(str(tmp_path / "glstat.csv"))
    late = g[:, names.index("cycle")] >= 100
    assert late.sum() > 50
    assert np.all(np.abs(g[late, names.index("energy_ratio")] - 1.0) < 1e-4)
    ke = g[-1, names.index("kinetic")]
    assert abs(ke / (0.5 * model.total_mass * (G * g[-1, 0]) ** 2) - 1.0) < 1e-3
    names, nd = read_csv(str(tmp_path / "nodout.csv"))
    assert names[:5] == ["time", "node_id", "x", "y", "z"]
    assert np.allclose(nd[:, 4], xyz[0, 2] - 0.5 * G * nd[:, 0] ** 2, atol=1e-6)


@pytest.mark.parametrize("mu", [0.3, 0.7])
def test_block_on_inclined_stonewall(device, mu):
    """A block on a 30 deg plane (gravity tilted): slides with a = g (sin - mu cos) for mu = 0.3
    (2%), stays put for mu = 0.7 > tan 30."""
    b = wc.ModelBuilder()
    # stiffness hourglass control: with the viscous form the block's uneven base load (the uphill
    # edge unloads) lets an hourglass mode creep at constant rate while the downhill edge sticks
    nids, xyz, grid = block(b, origin=(0.0, 0.0, 0.0), n=2, e=2.1, ihq=4)
    th = np.radians(30.0)
    sticks = mu > np.tan(th)
    # plane z = 0, downhill +x; the sticking case ramps gravity in over 5 ms (no elastic bounce)
    b.add_curve(1, [0.0, 5.0 if sticks else 1e-9, 1e6], [0.0 if sticks else 1.0, 1.0, 1.0])
    b.set_gravity(G * np.sin(th), 0.0, -G * np.cos(th), lcid=1)
    b.add_rigid_wall(1, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), friction=mu)
    b.controls.end_time = 20.0
    b.controls.mass_damping = 0.0
    model = b.finalize(device)
    res = wc.simulate(model, "/tmp/warpcrash_incline_%d" % int(mu * 10))
    t = res.summary["simulated_time"]
    bottom = xyz[:, 2] == 0.0
    ux = (res.state.x.numpy()[bottom, 0] - xyz[bottom, 0]).mean()
    if not sticks:
        a = G * (np.sin(th) - mu * np.cos(th))
        assert abs(ux / (0.5 * a * t * t) - 1.0) < 0.02
    else:  # sticks: the contact nodes do not slide (1e-3 of the frictionless distance)
        assert abs(ux) < 1e-3 * 0.5 * G * np.sin(th) * t * t


def test_prescribed_velocity_and_its_work(tmp_path, device):
    """Nodes driven at v(t) from a curve move by its integral; the reaction's work is external work."""
    b = wc.ModelBuilder()
    nids, xyz, grid = block(b, n=1, e=210.0)
    b.add_curve(1, [0.0, 1.0, 2.0], [0.0, 2.0, 2.0])
    b.add_prescribed_velocity(nids, 1, 1, scale=0.5)  # v_x = 0.5 * curve
    b.controls.end_time = 2.0
    model = b.finalize(device)
    res = wc.simulate(model, str(tmp_path))
    t = res.summary["simulated_time"]
    disp = 0.5 * (1.0 + 2.0 * (t - 1.0))  # integral of 0.5 * curve
    assert np.allclose(res.state.x.numpy()[:, 0] - xyz[:, 0], disp, rtol=1e-3)
    names, g = read_csv(str(tmp_path / "glstat.csv"))
    assert abs(g[-1, names.index("external_work")] / (0.5 * model.total_mass * 1.0**2) - 1.0) < 2e-3


def test_initial_rotation_about_axis(device):
    """*INITIAL_VELOCITY_GENERATION: v = omega x (x - c)."""
    b = wc.ModelBuilder()
    nids, xyz, grid = block(b)
    c = xyz.mean(axis=0)
    b.set_initial_velocity("all", (1.0, 0.0, 0.0), omega=(0.0, 0.0, 0.2), center=c)
    model = b.finalize(device)
    v = model.v0.numpy()
    expected = np.array([1.0, 0.0, 0.0]) + np.cross([0.0, 0.0, 0.2], xyz - c)
    assert np.allclose(v, expected)


def test_mass_scaling_reaches_target_and_reports_added_mass(tmp_path, device):
    b = wc.ModelBuilder()
    nids, xyz, grid = block(b, n=2, e=210.0)
    b.controls.dt2ms = 5e-3
    b.controls.end_time = 0.05
    model = b.finalize(device)
    rho_v = 7.85e-6 * 1000.0
    # element dt at rest = L / (Q2 c + sqrt((Q2 c)^2 + c^2)) (the linear bulk viscosity, Q2 0.06)
    # raised to |DT2MS| (LS-DYNA DT2MS < 0): scale factor (dt2ms / dt)^2; the step is TSSFAC dt2ms
    c = np.sqrt(210.0 * 0.7 / (1.3 * 0.4) / 7.85e-6)
    factor = (5e-3 / (5.0 / (c * (0.06 + np.sqrt(1.0 + 0.06 ** 2))))) ** 2
    assert abs(model.total_mass / (rho_v * factor) - 1.0) < 1e-4
    assert abs(model.added_mass_per_part[0] - rho_v * (factor - 1.0)) < 1e-4 * rho_v * factor
    wc.simulate(model, str(tmp_path))
    names, g = read_csv(str(tmp_path / "glstat.csv"))
    assert np.allclose(g[2:, names.index("dt")], 0.9 * 5e-3, rtol=1e-4)
    assert abs(g[-1, names.index("added_mass")] - model.added_mass_per_part[0]) < 1e-9
    mnames, ms = read_csv(str(tmp_path / "matsum.csv"))  # per part, as LS-DYNA's matsum
    assert abs(ms[-1, mnames.index("added_mass")] / model.added_mass_per_part[0] - 1.0) < 1e-8
    from warpcrash.io.mass_report import format_mass_report, mass_report
    rep = mass_report(model)  # d3hsp: the added mass inside the part's mass, and its share
    assert rep["added_mass"] == pytest.approx(rho_v * (factor - 1.0), rel=1e-4)
    assert rep["parts"][1] == pytest.approx(rho_v * factor, rel=1e-4)
    assert f"{100.0 * (factor - 1.0) / factor:.2f}% of the part" in format_mass_report(rep)
    assert json.loads((tmp_path / "summary.json").read_text())["added_mass_per_part"]["1"] > 0.0


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_dt2ms_sign_adds_mass_below_or_brings_every_element_to_the_step(tmp_path, sign):
    """*CONTROL_TIMESTEP DT2MS through a deck: two free hex blocks, 5 mm and 10 mm elements (dt at
    rest L / (Q2 c + sqrt((Q2 c)^2 + c^2)) = 0.91 and 1.82 us, Q2 = 0.06), DT2MS = +-1.7 us.
    DT2MS < 0 (LS-DYNA: mass added only where the element's dt is below |DT2MS|): the small block
    gets the density factor (|DT2MS| / dt)^2 = 3.46, the large one none. DT2MS > 0 (LS-DYNA: every
    element at DT2MS, mass added below and taken away above): the large block's factor is 0.87
    and its added mass negative. Checked against those
    factors (1e-5: float32 element dt), the total mass, and the step taken, TSSFAC |DT2MS| (1e-4:
    the geometry moves a little); the deck written back keeps the sign."""
    from warpcrash.io.keyword import read, write

    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.0)
    b.add_section_solid(1)
    b.add_part(1, 1, 1)
    b.add_part(2, 1, 1)
    add_hex_block(b, 1, 2, 2, 2, (10.0, 10.0, 10.0))
    add_hex_block(b, 2, 2, 2, 2, (20.0, 20.0, 20.0), origin=(100.0, 0.0, 0.0), first_node=1001, first_element=1001)
    b.set_initial_velocity("all", (1.0, 0.0, 0.0))
    b.controls.end_time = 0.03
    write(b.finalize("cpu"), str(tmp_path / "a.k"))
    target = 1.7e-3
    deck = (tmp_path / "a.k").read_text().replace("*CONTROL_TIMESTEP\n", "*CONTROL_TIMESTEP\n$ changed\n", 1)
    lines = deck.splitlines(keepends=True)
    k = lines.index("$ changed\n")
    lines[k + 1] = f"0.0,0.9,0,0.0,{sign * target},0\n"
    (tmp_path / "b.k").write_text("".join(lines))
    model = read(str(tmp_path / "b.k")).finalize("cpu")
    c = np.sqrt(210.0 / 7.85e-6)  # nu = 0: the hex's dilatational wave speed is sqrt(E / rho)
    f = np.array([(target / (L / (c * (0.06 + np.sqrt(1.0 + 0.06 ** 2))))) ** 2 for L in (5.0, 10.0)])
    if sign < 0:
        f[1] = 1.0
    m0 = 7.85e-6 * np.array([1e3, 8e3])
    assert f[0] > 3.0 and (f[1] == 1.0 if sign < 0 else f[1] < 0.9)
    assert np.allclose(model.added_mass_per_part, m0 * (f - 1.0), rtol=1e-5, atol=1e-12)
    assert abs(model.total_mass / (m0 * f).sum() - 1.0) < 1e-5
    res = wc.simulate(model, str(tmp_path / "out"))
    names, g = read_csv(str(tmp_path / "out" / "glstat.csv"))
    assert np.allclose(g[2:, names.index("dt")], 0.9 * target, rtol=1e-4)
    write(model, str(tmp_path / "c.k"))
    again = read(str(tmp_path / "c.k")).controls
    assert again.dt2ms == pytest.approx(target) and again.dt2ms_uniform == (sign > 0)


def test_prescribed_displacement_and_acceleration_vad_2_and_1(tmp_path):
    """*BOUNDARY_PRESCRIBED_MOTION_SET VAD 2 (displacement) and VAD 1 (acceleration), through a
    deck, on free point masses. VAD 2, d(t) a zig-zag curve x 3: the node sits at x0 + 3 d(t) at
    every output time (1e-5 mm, measured 3.3e-6: x^{n+1} is put there exactly but the curve is
    read in float32 at a float32 time, 6e-8 ms off at 1 ms, x a slope of 120 mm/ms); VAD 1, a = 0.2 mm/ms^2 from t = 0 with v0 = 1 mm/ms along y: y = y0 +
    v0 t + a t^2 / 2 (1e-6 relative: central differences integrate a constant acceleration
    exactly); the third, unconstrained node keeps its initial velocity. The contact margin's bound
    takes the displacement curve's largest slope (3 x 40 mm/ms)."""
    from warpcrash.io.keyword import read, write
    from warpcrash.solver import prescribed_speed_bound

    b = wc.ModelBuilder()
    for nid in (1, 2, 3):
        b.add_node(nid, 10.0 * nid, 0.0, 0.0)
        b.add_mass(nid, nid, 0.5)
    b.set_initial_velocity([2], (0.0, 1.0, 0.0))
    b.set_initial_velocity([3], (0.0, 0.0, 2.0))
    b.add_curve(1, [0.0, 0.1, 0.3, 0.4, 1.0], [0.0, 4.0, -4.0, 0.0, 1.0])  # displacement [mm] of time [ms]
    b.add_curve(2, [0.0, 10.0], [0.2, 0.2])  # acceleration [mm/ms^2]
    b.add_prescribed_motion([1], 1, 2, 1, 3.0)
    b.add_prescribed_motion([2], 2, 1, 2, 1.0)
    b.controls.dt_max = 1e-3
    b.controls.end_time = 1.0
    b.controls.glstat_dt = 0.01
    b.add_history_nodes([1, 2, 3])
    write(b.finalize("cpu"), str(tmp_path / "pm.k"))
    model = read(str(tmp_path / "pm.k")).finalize("cpu")
    assert prescribed_speed_bound(model) == pytest.approx(120.0, rel=1e-6)
    wc.simulate(model, str(tmp_path / "out"))
    names, n = read_csv(str(tmp_path / "out" / "nodout.csv"))
    t, nid, x, y, z = n[:, 0], n[:, 1], n[:, 2], n[:, 3], n[:, 4]
    d = 3.0 * np.interp(t, [0.0, 0.1, 0.3, 0.4, 1.0], [0.0, 4.0, -4.0, 0.0, 1.0])
    one, two, three = nid == 1, nid == 2, nid == 3
    assert np.abs(x[one] - (10.0 + d[one])).max() < 1e-5
    assert np.allclose(y[two], t[two] + 0.1 * t[two] ** 2, rtol=1e-6, atol=1e-9)
    assert np.allclose(z[three], 2.0 * t[three], rtol=1e-6, atol=1e-9)
    with pytest.raises(wc.InputError, match="VAD 3"):
        b.add_prescribed_motion([1], 1, 3, 1)


def test_control_termination_endcyc_and_dtmin(tmp_path):
    """*CONTROL_TERMINATION ENDCYC and DTMIN through a deck. ENDCYC 37 stops a run of a free
    block at exactly cycle 37 (a normal termination, as LS-DYNA's), its last output frame there.
    DTMIN: a block of soft rubber whose step falls as it is crushed by a prescribed velocity stops
    once dt < DTMIN x the first step, with the message naming DTMIN; before, the same run's step
    falls below that fraction (measured 0.45 of the first step by 11 ms), and the stop comes within
    0.1 ms (the block of cycles between two checks) of the output row where it first does."""
    import json

    from warpcrash.io.keyword import read, write
    from warpcrash.run import SimulationError

    b = wc.ModelBuilder()
    block(b, n=2, e=0.21)
    b.set_initial_velocity("all", (1.0, 0.0, 0.0))
    b.controls.end_time = 10.0
    b.controls.end_cycles = 37
    write(b.finalize("cpu"), str(tmp_path / "c.k"))
    lines = (tmp_path / "c.k").read_text().splitlines()
    card = lines[lines.index("*CONTROL_TERMINATION") + 1]
    assert [float(v) for v in card.split(",")][:3] == [10.0, 37.0, 0.0]
    res = wc.simulate(read(str(tmp_path / "c.k")).finalize("cpu"), str(tmp_path / "o1"))
    assert res.summary["cycles"] == 37 and res.summary["termination"] == "end_cycles"
    names, g = read_csv(str(tmp_path / "o1" / "glstat.csv"))
    assert int(g[-1, -1]) == 37

    def crushed(dtmin):
        b = wc.ModelBuilder()
        nids, xyz, grid = block(b, n=2, e=0.01)
        b.add_spc([int(n) for n, p in zip(nids, xyz) if p[2] == 0.0], False, False, True)
        top = [int(n) for n, p in zip(nids, xyz) if p[2] == 10.0]
        b.add_prescribed_velocity(top, 3, b.add_curve(5, [0.0, 100.0], [-0.5, -0.5]), 1.0)
        b.controls.end_time = 11.0
        b.controls.glstat_dt = 0.05
        b.controls.dt_min_factor = dtmin
        return b.finalize("cpu")

    wc.simulate(crushed(0.0), str(tmp_path / "o2"))
    names, g = read_csv(str(tmp_path / "o2" / "glstat.csv"))
    dts = g[1:, names.index("dt")]
    assert dts.min() < 0.6 * dts[0]  # the crush shrinks the step below the DTMIN fraction
    with pytest.raises(SimulationError, match="DTMIN"):
        wc.simulate(crushed(0.6), str(tmp_path / "o3"))
    s3 = json.loads((tmp_path / "o3" / "summary.json").read_text())
    t_cross = g[1 + int(np.argmax(dts < 0.6 * dts[0])), 0]
    assert s3["termination"] == "dt_min" and s3["simulated_time"] < 11.0
    assert abs(s3["simulated_time"] - t_cross) < 0.1, (s3["simulated_time"], t_cross)


def test_spc_in_a_local_coordinate_system_is_an_incline(tmp_path):
    """*BOUNDARY_SPC_NODE with CID (*DEFINE_COORDINATE_SYSTEM local axes), through a deck: a point
    mass under gravity fixed along the local z axis of a frame tilted 30 deg about y (local z = the
    normal of a 30 deg incline) slides down the incline as on a frictionless plane: along it
    g sin 30 t^2 / 2 (1e-6 relative: a constant acceleration, integrated exactly), off it nothing
    (1e-9 mm), and spcforc's reaction is m g cos 30 along the normal (1e-6). A node constrained in
    two systems is refused, naming it."""
    from warpcrash.io.keyword import read, write

    th = np.radians(30.0)
    ex, ez = np.array([np.cos(th), 0.0, -np.sin(th)]), np.array([np.sin(th), 0.0, np.cos(th)])
    frame = np.stack([ex, np.cross(ez, ex), ez])
    m = 2.0
    b = wc.ModelBuilder()
    b.add_node(1, 0.0, 0.0, 0.0)
    b.add_mass(1, 1, m)
    b.add_spc([1], False, False, True, frame=frame)
    b.set_gravity(0.0, 0.0, -G)
    b.controls.dt_max = 0.01
    b.controls.end_time = 20.0
    b.add_history_nodes([1])
    write(b.finalize("cpu"), str(tmp_path / "s.k"))
    assert "*DEFINE_COORDINATE_SYSTEM" in (tmp_path / "s.k").read_text()
    model = read(str(tmp_path / "s.k")).finalize("cpu")
    res = wc.simulate(model, str(tmp_path / "out"))
    x, t = res.state.x.numpy()[0], float(res.state.time.numpy()[0])
    assert abs(x @ ex / (G * np.sin(th) * t**2 / 2.0) - 1.0) < 1e-6
    assert abs(x @ ez) < 1e-9 and abs(x[1]) < 1e-12
    names, r = read_csv(str(tmp_path / "out" / "spcforc.csv"))
    F = r[-1, 1:4]
    assert np.allclose(F, m * G * np.cos(th) * ez, rtol=1e-6, atol=1e-12), F
    b.add_spc([1], True, False, False)
    with pytest.raises(wc.InputError, match="node 1 is constrained in two different coordinate systems"):
        b.finalize("cpu")


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_dt2ms_brings_a_stiff_spring_to_the_target_step(tmp_path, sign):
    """*CONTROL_TIMESTEP DT2MS with a spring: two hex blocks joined by a 2000 kN/mm spring, whose
    own step 2 sqrt(m*/k) would be 0.4 us against DT2MS = 1.7 us. Both ends get the mass 2 m*_req,
    m*_req = k DT2MS^2 / 4, so the spring's step is DT2MS (either sign: DT2MS > 0 never takes a
    spring's mass away): its element dt is DT2MS at every sample (1e-4; the blocks', scaled to
    DT2MS at rest with the linear bulk viscosity, fall below it in compression), the added mass is the spring
    part's, and the energy stays bounded: within 1% (0.25% measured, level from the first
    0.03 ms: the leapfrog's kinetic energy measure departs from the energy it conserves by
    O((omega dt)^2) when a spring steps near its limit; an unstable step grows without bound)."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.0)
    b.add_section_solid(1)
    b.add_part(1, 1, 1)
    b.add_part(2, 1, 1)
    n1, x1, _ = add_hex_block(b, 1, 2, 2, 2, (10.0, 10.0, 10.0))
    n2, x2, _ = add_hex_block(b, 2, 2, 2, 2, (10.0, 10.0, 10.0), origin=(15.0, 0.0, 0.0), first_node=1001, first_element=1001)
    a, c = int(n1[np.argmax(x1[:, 0] + 0.1 * x1[:, 1])]), int(n2[np.argmin(x2[:, 0] - 0.1 * x2[:, 1])])
    b.add_material_spring_elastic(5, 2000.0)
    b.add_section_discrete(5)
    b.add_part(5, 5, 5)
    b.add_discrete(1, 5, a, c)
    b.set_initial_velocity(n1, (1.0, 0.0, 0.0))
    target = 1.7e-3
    b.controls.dt2ms, b.controls.dt2ms_uniform = target, sign > 0
    b.controls.end_time = 0.05
    model = b.finalize("cpu")
    ids = model.node_ids
    need = 2.0 * 2000.0 * target ** 2 / 4.0
    ends = np.isin(ids, [a, c])
    assert np.allclose(model.node_mass_host[ends], need, rtol=1e-9)
    pid = list(model.part_ids).index(5)
    assert model.added_mass_per_part[pid] > 0.0
    from warpcrash.io.mass_report import format_mass_report, mass_report
    rep = mass_report(model)  # d3hsp: the spring part's added mass, on its end nodes
    assert rep["total"] == pytest.approx(model.total_mass, rel=1e-9)
    assert rep["added_parts"][5] == pytest.approx(model.added_mass_per_part[pid]) and "added by mass scaling" in format_mass_report(rep)
    from helpers import run_sampled
    from warpcrash.io.results import energy_snapshot

    dts, bal = [], []

    def sample(s, t):
        dts.append(float(s.elem_dt.numpy()[model.dt_offsets["discrete"]]))
        e = energy_snapshot(model, s)
        bal.append(e.total - e.external_work)

    run_sampled(model, 0.05, every=5, sample=sample)
    assert np.allclose(dts, target, rtol=1e-4), (min(dts), max(dts))  # the spring's own step
    assert np.max(np.abs(np.array(bal) / bal[0] - 1.0)) < 1e-2  # energy ratio (no external work)


def test_spin_initial_velocity_turns_shell_nodes_too(tmp_path):
    """*INITIAL_VELOCITY_GENERATION with OMEGA sets the nodes' rotational velocities to OMEGA as
    well as v = omega x r (a rigid spin: LS-DYNA's rotational dofs of shell and beam nodes), and
    *INITIAL_VELOCITY_NODE VXR VYR VZR sets them per node. A free shell plate spun about an
    in-plane axis (about its normal the spin would be a drilling rotation, which BT shells
    ignore) then tumbles rigidly: its internal energy stays below 1e-6 of its kinetic energy over
    500 cycles (0.4 ms; 4e-8 measured), and the kinetic energy includes the nodes' rotational part (1/2 sum I
    omega^2; 1e-6: float32 rotational velocities). With the nodes' rotations left at 0, the same
    spin strains the plate (transverse shear from the mismatch): 1e-4 of the kinetic energy or
    more (6% measured). Through a deck (both keywords)."""
    from warpcrash.io.keyword import read, write
    from warpcrash.io.results import energy_snapshot
    from warpcrash.mesh import quad_grid
    from warpcrash.solver import ExplicitSolver

    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    b.add_section_shell(1, 2.0, nip=3)
    b.add_part(1, 1, 1)
    xyz, quads = quad_grid((-20.0, -20.0, 0.0), (40.0, 0.0, 0.0), (0.0, 40.0, 0.0), 8, 8)
    ids = np.arange(1, len(xyz) + 1)
    b.add_nodes(ids, xyz)
    b.add_shells(np.arange(1, len(quads) + 1), 1, ids[quads])
    om = np.array([0.05, 0.0, 0.0])  # [rad/ms], about an in-plane axis (a spin about the normal is a drilling rotation, which BT shells ignore)
    b.set_initial_velocity(ids[:40], (0.0, 0.0, 0.0), omega=om, center=(0.0, 0.0, 0.0))
    b.set_initial_velocity(ids[40:], np.cross(om, xyz[40:]), node_omega=om)  # the rest node by node
    write(b.finalize("cpu"), str(tmp_path / "spin.k"))
    text = (tmp_path / "spin.k").read_text()
    model = read(str(tmp_path / "spin.k")).finalize("cpu")
    assert np.allclose(model.omega0.numpy(), om, atol=1e-9) and "*INITIAL_VELOCITY_NODE" in text
    for spin_nodes in (True, False):
        s0 = model.state()
        if not spin_nodes:
            s0.omega.zero_()
        e0 = energy_snapshot(model, s0)
        v = model.v0.numpy()
        ke = 0.5 * (model.node_mass_host * (v ** 2).sum(1)).sum() + spin_nodes * 0.5 * (model.inertia_host * om[0] ** 2).sum()
        assert abs(e0.kinetic / ke - 1.0) < 1e-6  # rotational velocities are float32
        ies = []
        solver = ExplicitSolver(model)
        for _ in range(10):
            solver.advance(s0, 50)
            ies.append(energy_snapshot(model, s0).internal)
        if spin_nodes:
            assert max(ies) < 1e-6 * ke, (max(ies), ke)
        else:
            assert max(ies) > 1e-4 * ke, (max(ies), ke)
