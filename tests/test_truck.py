"""The generic N2A/N3D truck (warpcrash.vehicles.truck): masses, presets and how the parameters
change the model, on the coarse mesh (150 mm)."""
import numpy as np
import pytest

import warpcrash as wc
from warpcrash.errors import InputError
from warpcrash.io.mass_report import mass_report
from warpcrash.vehicles import checks
from warpcrash.vehicles.n2a_n3d import TruckParameters
from warpcrash.vehicles.truck import FINE_H, GRAVITY, build_truck, preset, total_mass

H = 150.0
# The coarse idle and linear-track runs are mass-scaled (*CONTROL_TIMESTEP DT2MS = -16 us): the frame
# rails' 71 mm flanges (13.2 us) and the engine mounts (13.7 us) set the coarse step, every other part
# starts at 16.1 us or more; scaling those two to 16 us adds ~53 kg (0.55% of the truck, on the rails)
# and takes the step from 11.86 to 14.4 us (18% fewer cycles: the suite's time). The springs' preload
# is then that of the scaled model (idle.truck(dt2ms=...)): preloaded for the unscaled mass, the added
# weight sank the soft rear springs (RSPRING 0.03 kN/mm) by 5.5 mm, the lever rule's 5.1 (docs/TRUCK.md,
# session 13); with it the flatbed's sinks are the unscaled run's within 0.3 mm. The fine truck (the
# issue's runs, on the GPU) is not mass-scaled: the seed's 3 us step.
COARSE_DT2MS = -0.016
COARSE_ADDED_MASS = 0.006  # the bound on the added mass, a fraction of the total (measured 0.55%)


def _mass_scaled(b):
    model = b.finalize("cpu")
    rep = mass_report(model)
    assert 0.0 < rep["added_mass"] < COARSE_ADDED_MASS * rep["total"], rep["added_mass"]
    return model


def _built(params=None):
    T = build_truck(params, h=H, self_contact=False)
    return T, T.builder.finalize("cpu")


def test_default_truck_is_the_seeds_9600_kg_test_vehicle():
    # seed tab. 1: test vehicle 9600 kg; tolerance 1% (issue 9). The structure masses the report
    # does not give are fixed component values (truck.COMPONENT_MASS, GUIDE_MASS), not fitted.
    T, m = _built()
    rep = mass_report(m, T.axle_x)
    assert abs(rep["total"] - 9600.0) / 9600.0 < 0.01, rep["total"]
    assert m.shell_count + m.hex_count + len(m.bm_part_host) < 15000  # coarse mesh for the CPU
    # the mass does not depend on the mesh size beyond 1% (densities, target masses and the pitch of
    # the flatbed's posts and cross-bearers are fixed), down to the GPU's fine mesh: measured 9611.3
    # (h 150), 9644.7 (100), 9612.6 kg (18); one post per node station made it 10,723 kg at h = 18.
    # Nor is the GPU's fine mesh's mass placed differently: its centre of gravity within 10 mm (0.2%
    # of the 5090 mm wheelbase; measured 2.8 mm). At h = 100 it is 14.7 mm: the posts' 150 mm pitch
    # rounds to one 100 mm station there (+33 kg of posts), a quantisation of the coarse meshes only.
    for h in (100.0, FINE_H):
        rep2 = mass_report(build_truck(h=h, self_contact=False).builder.finalize("cpu"))
        assert abs(rep2["total"] - rep["total"]) / rep["total"] < 0.01, h
        if h == FINE_H:
            assert np.abs(np.asarray(rep2["cg"]) - np.asarray(rep["cg"])).max() < 10.0, (rep2["cg"], rep["cg"])


def test_fine_truck_steps_at_the_seeds_3_us_without_mass_scaling():
    # seed (its computational-effectiveness paragraph): the default model achieves a 3 us time step without
    # mass scaling. The fine mesh (h = FINE_H = 18 mm, the GPU's; the parts that set the step at
    # STEP_PART_H = 20 mm) must step within 5% of it: the seed gives one digit; slivers in one part
    # (the session-10 flatbed: 2.03 us) fail it. Measured 2.96 us, with 166,783 elements (the issue:
    # ~150k-200k). Every measurement point is a node that moves: it carries mass or belongs to a
    # rigid body (session 18: the fine cab's point was a node of the windshield opening, in no
    # element, and stood still).
    T = build_truck(h=FINE_H, self_contact=False)
    m = T.builder.finalize("cpu")
    assert 150_000 <= m.element_count <= 200_000, m.element_count
    moves = (m.node_mass_host > 0.0) | (m.rb_node_body.numpy() >= 0)
    idx = dict(zip(m.node_ids.tolist(), range(m.node_count)))
    assert all(moves[idx[n]] for n in T.points.values()), {k: bool(moves[idx[n]]) for k, n in T.points.items()}
    assert m.added_mass_per_part.sum() == 0.0
    solver = wc.ExplicitSolver(m)
    s = m.state()
    solver.advance(s, 3, use_graph=False)
    assert abs(float(s.dt.numpy()[1]) / 3.0e-3 - 1.0) < 0.05, s.dt.numpy()


def test_cargo_mass_enters_the_total_and_the_axle_loads_by_the_lever_rule():
    # +500 kg of cargo: total +500 kg (1e-9: bookkeeping), rear axle load + 500 g (xc - xf) / (xr - xf)
    T0, m0 = _built()
    T1, m1 = _built(dict(CARGMASS=4790.0 + 500.0))
    r0, r1 = mass_report(m0, T0.axle_x), mass_report(m1, T1.axle_x)
    assert r1["total"] - r0["total"] == pytest.approx(500.0, rel=1e-9)
    xf, xr = T0.axle_x
    xc = xf + (r1["cg"][0] * r1["total"] - r0["cg"][0] * r0["total"]) / 500.0 - xf
    assert xc == pytest.approx(T0.flatbed_x0 + 2000.0, abs=1.0)  # cargo centre: flatbed start + CRGXPOS
    d_rear = r1["axle_loads"]["rear"] - r0["axle_loads"]["rear"]
    assert d_rear == pytest.approx(500.0 * GRAVITY * (xc - xf) / (xr - xf), rel=1e-6)


def test_n2a_bollard_preset_weighs_7500_kg():
    p = preset("n2a_bollard", h=H)
    assert abs(total_mass(p, H) - 7500.0) / 7500.0 < 0.01
    assert p["WHBASE"] == 3900.0 and 0.0 < p["CARGMASS"] < 4790.0
    with pytest.raises(InputError, match="preset 'x' unknown"):
        preset("x")


def test_longer_wheelbase_moves_the_rear_axle_and_boxes_3_to_5():
    # seed 3.11: boxes 1-2 stay 1 m behind the front axle, boxes 3-5 and the rear axle move
    T0 = build_truck(h=H, self_contact=False)
    T1 = build_truck(dict(WHBASE=5090.0 + 600.0), h=H, self_contact=False)
    assert T1.axle_x[1] - T0.axle_x[1] == pytest.approx(600.0)
    assert T1.axle_x[0] == T0.axle_x[0]
    d = np.array(T1.box_x) - np.array(T0.box_x)
    assert np.allclose(d[:2], 0.0) and np.all(d[2:] > 50.0)


def test_frame_fitness_zero_gives_56_percent_stiffness_and_55_percent_yield():
    # seed (crash-related stiffness, after [7]): FRAMFIT 0 -> E x 0.5625, yield x 0.55
    T0 = build_truck(h=H, self_contact=False)
    T1 = build_truck(dict(FRAMFIT=0.0), h=H, self_contact=False)
    pid = T0.parts["frame rails"]
    m0 = T0.builder.materials[T0.builder.parts[pid].mid].params
    m1 = T1.builder.materials[T1.builder.parts[pid].mid].params
    assert m1["e"] / m0["e"] == pytest.approx(0.5625)
    assert m1["sigy"] / m0["sigy"] == pytest.approx(0.55)


def test_suspension_and_crash_parameters_reach_their_elements():
    # each suspension parameter sets its discrete element; spotweld limits their welds
    T = build_truck(dict(FSPRING=0.2, RDAMP=5.0, FSPUPB=60.0, FRCMSN=123.0, FRBMPSS=33.0), h=H, self_contact=False)
    b = T.builder
    mats = {pid: b.materials[b.parts[pid].mid] for pid in b.parts}
    fr = T.suspensions["front left"]
    pid_a = b._d_part[b._d_ids.index(fr["A"])]
    assert mats[pid_a].params["k"] == 0.2
    rr = T.suspensions["rear left"]
    assert mats[b._d_part[b._d_ids.index(rr["B"])]].params["dc"] == 5.0
    sn = {w["sn"] for w in b.spotwelds}
    ss = {w["ss"] for w in b.spotwelds}
    assert 123.0 in sn and 33.0 in ss


def test_velocity_and_turning_parameters_set_the_motion_and_the_steering():
    # seed 3.9: VELKMH gives every node the translation -V x (V = VELKMH / 3.6 mm/ms) and the
    # wheels also the spin omega_y = -V / R (R = WHODIA / 2: rolling without slip); the turning
    # group sets both kingpins' spring, damper and bound (exact: the values are copied)
    from warpcrash.vehicles.truck import set_travel

    T = build_truck(dict(VELKMH=48.0, FTSPRING=2000.0, FTDAMP=1.0e5, FSPTB=0.3), h=H, self_contact=False)
    set_travel(T)
    m = T.builder.finalize("cpu")
    s = m.state()
    v, x = s.v.numpy(), s.x.numpy()
    V, R = 48.0 / 3.6, 0.5 * T.params["WHODIA"]
    idx = {int(n): i for i, n in enumerate(m.node_ids)}
    fr = idx[T.points["frame front left"]]
    assert v[fr] == pytest.approx([-V, 0.0, 0.0], abs=1e-9)
    w = T.wheels[0]
    nodes = np.array([idx[int(n)] for n in w["nodes"]])
    expect = np.array([-V, 0.0, 0.0]) + np.cross([0.0, -V / R, 0.0], x[nodes] - np.asarray(w["centre"]))
    assert np.abs(v[nodes] - expect).max() < 1e-6 * V
    js = T.builder.joint_stiffness
    assert len(js) == 2 and all((j["k"], j["c"], j["stop"]) == (2000.0, 1.0e5, 0.3) for j in js)


def test_absurd_truck_is_refused_naming_the_parameters():
    with pytest.raises(InputError, match="CRGXSIZ"):
        build_truck(dict(CRGXSIZ=8000.0), h=H)
    with pytest.raises(InputError, match="mesh size"):
        build_truck(h=1.0)


def test_loaded_tyre_on_the_road_keeps_its_energy(tmp_path):
    """One truck wheel (scenarios/tyre_on_road.py: the truck's triangle tyre at 850 kPa, a 1500 kg
    rim free to move vertically, gravity, the stonewall road) for 1.5 s without the tyre's rubber
    damping: total - external work stays within 0.1 J of 2.3 kJ stored (measured 0.002 J) while
    the wheel bounces (kinetic energy 10-400 J). Sessions 4-5 saw it grow to 12 J (a tyre
    "gaining energy"): the shell's internal energy was integrated on the end-of-step area instead of
    the mid-step one its strain increment belongs to (tests/test_prestress_energy.py)."""
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "scenarios"))
    import tyre_on_road

    from warpcrash.io.results import read_csv

    model = tyre_on_road.build(damping=0.0).finalize("cpu")
    wc.simulate(model, str(tmp_path))
    _, g = read_csv(str(tmp_path / "glstat.csv"))
    assert g[-1, 0] > 1499.0
    assert g[:, 2].max() > 100.0 and g[-1, 7] > 2000.0
    assert np.abs(g[:, 9] - g[:, 7]).max() < 0.1


@pytest.mark.xdist_group("long_b")
def test_idle_truck_settles_with_balanced_energy(tmp_path):
    """Seed test 4.1 on the coarse mesh (h = 150, no self contact: 19 ms per cycle with it on one
    CPU thread, mass-scaled: COARSE_DT2MS), gravity only for the seed's 1.5 s: the energy ratio
    stays within 0.98-1.02 (the issue) and total - external work within 1% of the external
    (pressure + gravity) work; the flatbed's measurement points (seed fig. 39: lead edge, above the
    rear axle) sink on average over 0.5-1.5 s (about one period of the sprung mass's ~1 Hz pitch)
    between 10 and 40 mm (seed: 20-30 mm; the issue accepts 10-40 on the coarse mesh). Measured
    (session 15, the cab at 150 mm): 30.0 and 23.6 mm (session 13: 30.0, 23.5), energy ratio 0.992-1.000, total - external 0.33% of the external
    work; unscaled 29.8 and 23.4 mm (0.5-1.0 s: 28.9 / 28.2 scaled, 28.8 / 27.9 unscaled; sessions 5-12
    ran 1.0 s unscaled: 28.8-28.9 and 27.7-27.8). The seed's dampers give the pitch 5-9% of critical,
    so 'at rest' is checked as a kinetic energy over 0.5-1.5 s below 10% of the potential energy the
    settling released (m g times the mean sink of the flatbed points; measured 66 J of 2.5 kJ)."""
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "scenarios"))
    import idle

    from warpcrash.io.results import read_csv

    model = _mass_scaled(idle.build(end_time=1500.0, self_contact=False, dt2ms=COARSE_DT2MS))
    wc.simulate(model, str(tmp_path))
    _, g = read_csv(str(tmp_path / "glstat.csv"))
    assert g[-1, 0] > 1499.0
    lo, hi = checks.energy_ratio_range(g)
    assert lo > 0.98 and hi < 1.02, (lo, hi)
    assert abs(g[-1, 9] - g[-1, 7]) < 0.01 * g[-1, 7]
    _, n = read_csv(str(tmp_path / "nodout.csv"))
    T = idle.truck(self_contact=False)
    window = (g[:, 0] >= 500.0)
    sinks = checks.flatbed_sink(n, T.points, 500.0)
    for name, sink in sinks.items():
        assert 10.0 < sink < 40.0, (name, sink)
    released = mass_report(model)["total"] * GRAVITY * np.mean(list(sinks.values()))
    assert g[window, 2].mean() < 0.1 * released


@pytest.mark.xdist_group("long_a")
def test_linear_track_keeps_straight_speed_and_stoppers(tmp_path):
    """Seed test 4.2 (CEN/TR 16303) on the coarse mesh (no self contact, as the idle test): the
    default truck at 100 km/h for 1.5 s on the rigid road with friction 0.3. Issue 9: 41.7 m
    travelled within 2% (the history points' x displacement), lateral drift under 100 mm (every
    frame, cab and axle measurement point's y displacement), speed loss under 3% (the points' mean
    x velocity over the last 50 ms against 100 km/h; the front bumper's point too: it was a sideways
    mechanism once), and the suspension between its stoppers (the stopper elements C and D carry no
    force: exactly 0 inside their gaps). Mass-scaled to a 14.4 us step (COARSE_DT2MS, +0.55% mass,
    preloaded for it). Measured (session 15, the cab at 150 mm): 41.54 m, drift 18 (rear end) to
    34 mm (cab), speed loss 0.36-0.47%, energy ratio 0.99997-1 (session 13: drift 14-30 mm, speed
    loss 0.27-0.48%; session 12, preloaded for the unscaled mass: drift 15-31 mm, 0.26-0.48%);
    without mass scaling (session 12) 41.54 m,
    24-43 mm, 0.35-0.49% (session 6: 41.55 m, 16-41 mm, 0.35-0.45%). Takes ~6 min on one CPU
    thread (the suite spreads over the cores with pytest-xdist)."""
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "scenarios"))
    import linear_track

    from warpcrash.io.results import read_csv

    model = _mass_scaled(linear_track.build(self_contact=False, dt2ms=COARSE_DT2MS))
    wc.simulate(model, str(tmp_path))
    _, g = read_csv(str(tmp_path / "glstat.csv"))
    assert g[-1, 0] > 1499.0
    lo, hi = checks.energy_ratio_range(g)
    assert lo > 0.98 and hi < 1.02, (lo, hi)
    _, n = read_csv(str(tmp_path / "nodout.csv"))
    T = linear_track.idle.truck(dict(VELKMH=100.0), self_contact=False)
    v0 = 100.0 / 3.6  # mm/ms
    for name, fig in checks.track_figures(n, T.points, 1450.0).items():
        assert abs(fig["travel"] - v0 * 1500.0) < 0.02 * v0 * 1500.0, (name, fig)
        assert fig["drift"] < 100.0, (name, fig)
        assert fig["speed"] > 0.97 * v0, (name, fig)
    _, d = read_csv(str(tmp_path / "deforc.csv"))
    stoppers = [e for sus in T.suspensions.values() for k, e in sus.items() if k in "CD"]
    assert len(stoppers) == 8 and np.isin(d[:, 1], stoppers).any()
    assert checks.stopper_force_max(d, T.suspensions) == 0.0


@pytest.mark.parametrize("scenario", ["bollard", "rigid_wall"])
def test_barrier_impact_balances_momentum(tmp_path, scenario):
    """Seed tests 4.5 and 4.4's setups (scenarios/bollard.py, scenarios/rigid_wall.py: the N2A
    preset, 7500 kg, at 48 km/h into a rigid 300 mm bollard / a flat rigid wall, 100 mm ahead of
    the bumper), the first 30 ms on the coarse mesh. Momentum: the
    vehicle's change of momentum in x (nodes and rigid bodies, from the state) equals the impulse
    of the barrier's contact force (rcforc, slave side) plus the road's (-rwforc), within 1% of the
    barrier impulse (independent sums: nodal momenta against the contact kernel's force record;
    measured 0.1% bollard, 0.06% wall, the trapezoid over 0.05 ms outputs; the wall peaks at 3.3 MN). The barrier force starts once the gap
    closes to the contact thickness of the bumper's 100 mm arms (3.7-7.5 ms at 13.3 mm/ms) and
    peaks above 50 kN; energy ratio within 0.98-1.02; the barrier stays put."""
    import importlib
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "scenarios"))
    barrier = importlib.import_module(scenario)

    from warpcrash.io.results import read_csv

    b = barrier.build(end_time=30.0)
    b.controls.glstat_dt = 0.05
    model = b.finalize("cpu")
    rig = model.rigid
    fixed = rig.con == 63
    moving_node = (rig.node_body < 0)

    def momentum_x(st):
        v = st.v.numpy()[:, 0]
        return float((model.mass.numpy()[moving_node] * v[moving_node]).sum() + (rig.mass[~fixed] * st.rb_vel.numpy()[~fixed, 0]).sum())

    p0 = momentum_x(model.state())
    assert p0 == pytest.approx(-7509.0 * 48.0 / 3.6, rel=2e-3)
    res = wc.simulate(model, str(tmp_path))
    dp = momentum_x(res.state) - p0
    _, c = read_csv(str(tmp_path / "rcforc.csv"))
    cid = model.contacts[-1].cid
    side1 = c[(c[:, 1] == cid) & (c[:, 5] == 1)]
    _, w = read_csv(str(tmp_path / "rwforc.csv"))
    imp_barrier = np.trapezoid(side1[:, 2], side1[:, 0])
    imp_road = -np.trapezoid(w[:, 2], w[:, 0])
    assert imp_barrier > 500.0  # kN ms: the crash has begun
    assert abs(dp - (imp_barrier + imp_road)) < 0.01 * imp_barrier, (dp, imp_barrier, imp_road)
    t_first = side1[np.abs(side1[:, 2]) > 0.0, 0].min()
    assert 3.0 < t_first < 8.0 and side1[:, 2].max() > 50.0
    _, g = read_csv(str(tmp_path / "glstat.csv"))
    lo, hi = checks.energy_ratio_range(g)
    assert lo > 0.98 and hi < 1.02, (lo, hi)
    assert np.abs(res.state.rb_vel.numpy()[fixed]).max() == 0.0


def test_curb_front_axle_rises_by_the_bump_height(tmp_path):
    """Seed test 4.3's setup (scenarios/curb.py: the default truck at 16 km/h over a rigid speed
    bump, 100 mm high with 300 mm ramps and a 600 mm top), front wheels, the first 260 ms on the
    coarse mesh. While the front tyres roll on the flat top (their contact patches, ~150 mm each
    side of the axle, wholly on it), they carry the same load as on the road, so the front axle
    (M4) stands the bump's height above where it stood on the road before the tyres met the ramp
    (58 ms: the first bump contact force, the ramp's toe 50 mm clear of the tyre at the start):
    100 mm within 10 mm (measured 106 mm: the body heaves over the bump and unloads the front
    tyres, whose ~25 mm deflection under the wheel load changes with it; the axle hops +-5 mm).
    A contact too soft or missed would sink the tyres into the bump, one too stiff would throw the
    axle up. Energy ratio within 0.98-1.02 (measured 0.9991-1.0000); the rear axle stays on the
    road (within 15 mm of its mean)."""
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "scenarios"))
    import curb

    from warpcrash.io.results import read_csv

    T = curb.truck_at_bump(h=H, self_contact=False, wheels="front", dt2ms=COARSE_DT2MS)
    b = T.builder
    b.controls.end_time = 260.0
    b.controls.glstat_dt = 1.0
    toe = curb.bump_toe(T, "front")
    model = _mass_scaled(b)
    wc.simulate(model, str(tmp_path))
    _, g = read_csv(str(tmp_path / "glstat.csv"))
    lo, hi = checks.energy_ratio_range(g)
    assert lo > 0.98 and hi < 1.02, (lo, hi)
    _, c = read_csv(str(tmp_path / "rcforc.csv"))
    bump = c[(c[:, 1] == model.contacts[-1].cid) & (c[:, 5] == 1)]
    t_contact = bump[np.abs(bump[:, 2:5]).sum(1) > 0.0, 0].min()
    assert 40.0 < t_contact < 80.0, t_contact  # the first contact, geometrically after 261 mm (59 ms)
    _, n = read_csv(str(tmp_path / "nodout.csv"))
    front, rear = (n[n[:, 1] == T.points[k]] for k in ("M4", "M5"))
    t, x, z = front[:, 0], front[:, 2], front[:, 4]
    before = (t >= 15.0) & (t <= t_contact - 3.0)
    top_start, top_end = toe - curb.BUMP_RAMP, toe - curb.BUMP_RAMP - curb.BUMP_TOP
    on_top = (x <= top_start - 150.0) & (x >= top_end + 100.0)
    assert before.sum() > 30 and on_top.sum() > 60
    rise = z[on_top].mean() - z[before].mean()
    assert abs(rise - curb.BUMP_HEIGHT) < 10.0, rise
    assert np.abs(rear[:, 4] - rear[t >= 15.0, 4].mean())[t >= 15.0].max() < 15.0


def test_truck_deck_round_trip(tmp_path):
    """The idle truck written as an LS-DYNA deck in the seed's file structure (Main.k including
    Vehicle_Main.k and Road_Main.k, Vehicle_Main.k including Parameters.k, the section files and
    the shared files; box beams as *INTEGRATION_BEAM ICST 5, target masses as per-part *MAT_RIGID
    densities, tyre damping, self contact) reads back from Main.k to the same model: every part's
    and body's mass within 1e-6, the same element, joint, weld and contact counts. Known difference (not asserted): the nodal masses of rigid-body nodes, which only
    SOFT = 1 contact stiffness at those nodes uses, come from the nominal density in the builder
    and from the scaled density in the deck; kinetic energy after 300 cycles differs by 5e-4."""
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "scenarios"))
    import idle

    from warpcrash.io.keyword import read
    from warpcrash.io.keyword_writer import write_files

    m1 = idle.build(self_contact=True).finalize("cpu")
    names = write_files(m1, str(tmp_path / "deck"))
    seed = {"Main.k", "Vehicle_Main.k", "Road_Main.k", "Parameters.k", "Frame.k", "Wheels.k", "Drivetrain.k", "Cab.k",
            "Flatbed.k", "Others.k", "Material.k", "Section.k", "Set.k", "Contact.k", "Curves.k"}
    assert set(names) == seed
    assert "R WHBASE,5090.0" in (tmp_path / "deck" / "Parameters.k").read_text()
    wheels = (tmp_path / "deck" / "Wheels.k").read_text()
    assert "*ELEMENT_SHELL" in wheels and "tyre front left" in wheels and "frame rails" not in wheels
    m2 = read(str(tmp_path / "deck" / "Main.k")).finalize("cpu")
    r1, r2 = mass_report(m1), mass_report(m2)
    assert r2["total"] == pytest.approx(r1["total"], rel=1e-6)
    for pid, mp in r1["parts"].items():
        assert r2["parts"][pid] == pytest.approx(mp, rel=1e-6, abs=1e-9), pid
    assert [b["mass"] for b in r2["bodies"]] == pytest.approx([b["mass"] for b in r1["bodies"]], rel=1e-6)
    for attr in ("shell_count", "beam_count", "hex_count", "discrete_count", "joint_pair_count", "weld_count"):
        assert getattr(m1, attr) == getattr(m2, attr), attr
    assert len(m2.contacts) == 1 and m2.contacts[0].ignore == 1
    assert m2.part_stiffness_damping.numpy().max() == pytest.approx(m1.part_stiffness_damping.numpy().max())


def test_seed_figures_from_result_files(tmp_path, capsys):
    """warpcrash.vehicles.checks (the figures the GPU runs are reported by) on hand-made result
    files: the track points moving at 27 mm/ms with a 30 mm sway, the flatbed points sinking 20 and
    25 mm, one stopper touched (1.5 kN; a spring's 0.25 kN does not count); travel, drift,
    speed loss, sink and stopper force as computed by hand."""
    T = build_truck(dict(VELKMH=100.0), h=H, self_contact=False)
    t = np.linspace(0.0, 100.0, 21)
    rows = []
    for name in checks.TRACK_POINTS:
        nid = T.points[name]
        sink = {"flatbed lead edge": 20.0, "flatbed above rear axle": 25.0}.get(name, 0.0)
        for tk in t:
            z = 1000.0 - sink * min(tk / 50.0, 1.0)
            rows.append([tk, nid, 5000.0 - 27.0 * tk, 30.0 * np.sin(np.pi * tk / 100.0), z, -27.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    rows.sort(key=lambda r: r[0])
    head = "time,node,x,y,z,vx,vy,vz,ax,ay,az\n"
    (tmp_path / "nodout.csv").write_text(head + "".join(",".join(f"{c:.9g}" for c in r) + "\n" for r in rows))
    g = "\n".join(f"{tk},1e-3,0,{10.0 * tk},0,0,{-0.5 * tk},0,0,0,{1.0 - 1e-4 * tk / 100.0},0,0" for tk in t)
    (tmp_path / "glstat.csv").write_text("time,dt,kinetic,internal,hourglass,damping,sliding,external_work,eroded,total,"
                                         "energy_ratio,added_mass,cycle\n" + g + "\n")
    from warpcrash.io.results import read_csv
    _, n = read_csv(str(tmp_path / "nodout.csv"))
    fig = checks.track_figures(n, T.points, 90.0)["cab"]
    assert fig["travel"] == pytest.approx(2700.0) and fig["drift"] == pytest.approx(30.0) and fig["speed"] == pytest.approx(27.0)
    sinks = checks.flatbed_sink(n, T.points, 50.0)
    assert sinks == pytest.approx({"flatbed lead edge": 20.0, "flatbed above rear axle": 25.0})
    stop = T.suspensions[next(iter(T.suspensions))]["C"]
    (tmp_path / "deforc.csv").write_text("time,element_id,force\n0,%d,0\n50,%d,-1.5\n100,%d,0.25\n"
                                         % (stop, stop, T.suspensions[next(iter(T.suspensions))]["A"]))
    checks._main(["linear_track", str(tmp_path)])
    out = capsys.readouterr().out
    assert "largest suspension stopper force 1.5 kN" in out
    assert "sliding energy -50.0 .. 0.0 J (-5.0% of the peak internal energy)" in out
    assert "energy ratio 0.99990 .. 0.99999" in out and "cab: travel 2.700 m" in out and "speed loss 2.80%" in out
