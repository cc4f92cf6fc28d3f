"""The cycle as a captured graph (Warp records and replays it on the CPU too): a captured run and
an uncaptured run of the same model give the same energies (issue 8: 1e-6), for every stage that
now exists: contact with its broad-phase rebuilds between graph blocks, rigid bodies, penalty
joints, joint stiffness, moving walls, pressure, spotwelds."""
import numpy as np
import pytest

import warpcrash as wc
from test_barriers import point_mass
from test_contact import block_on_plate
from test_rigid import pendulum, turning_body
from warpcrash.io.results import energy_snapshot


def wall_weld_pressure():
    b = wc.ModelBuilder()
    b.add_node(1, 0.0, 0.0, 0.0)
    b.add_node(2, 0.0, 0.0, 1.0)
    b.add_spc([1])
    b.add_mass(2, 2, 0.01)
    b.add_spotweld(1, 1, 2, sn=0.5)
    point_mass(b, 3, (0.0, 20.0, 5.0), (0.0, 0.0, 0.0))
    b.add_rigid_wall(1, (0.0, 0.0, 20.0), (0.0, 0.0, -1.0), nodes=[3], mass=1.0, velocity=5.0)
    b.add_material_elastic(4, 7.85e-6, 210.0, 0.3)
    b.add_section_shell(4, 1.0, nip=3)
    b.add_part(4, 4, 4)
    b.add_nodes([10, 11, 12, 13], [[0, 50, 0], [10, 50, 0], [10, 60, 0], [0, 60, 0]])
    b.add_shells([1], 4, [[10, 11, 12, 13]])
    b.add_spc([10, 11])
    b.add_shell_pressure(parts=[4], lcid=b.add_curve(1, [0.0, 1.0], [0.0, 1e-4]))
    lc = b.add_curve(2, [0.0, 10.0], [0.0, 10.0])
    b.add_nodal_load([2], 3, lc)
    return b


BUILDS = {"contact": lambda: block_on_plate(mu=0.3, v0=2.0)[0], "rigid_joint": lambda: pendulum(5.0, 25.0),
          "joint_stiffness": lambda: turning_body(50.0, k_stop=500.0, stop=0.02, w0=0.05),
          "wall_weld_pressure": wall_weld_pressure}


def fresh(name, device):
    """A new model of BUILDS[name] with its solver and initial state."""
    m = BUILDS[name]().finalize(device)
    return m, wc.ExplicitSolver(m), m.state()


@pytest.mark.parametrize("name", list(BUILDS))
def test_captured_run_equals_uncaptured(name, device):
    out = []
    for graph in (False, True):
        m, solver, s = fresh(name, device)
        solver.advance(s, 3000, use_graph=graph)
        e = energy_snapshot(m, s)
        out.append(np.array([e.kinetic, e.internal, e.sliding, e.total, e.external_work]))
        if name == "wall_weld_pressure":
            assert int(s.weld_failed.numpy()[0]) == 1  # the weld broke within the run
    assert np.abs(out[0]).max() > 0.0
    assert np.abs(out[0] - out[1]).max() <= 1e-6 * np.abs(out[0]).max()


@pytest.mark.parametrize("name", list(BUILDS))
def test_cycle_equals_its_stages_one_after_another(name, device):
    """ExplicitSolver.step (the force sources as tasks: concurrent graph branches on a GPU; contact
    and pressure reading the failure flags copied as the cycle starts; the broad phase, when due,
    before the fork; the joint-stiffness torques before dt) against the public stages
    called one after another (update_contact_candidates, element_forces, contact_forces,
    constraint_forces, time_step, rigid_bodies, node_update): the same state, bit for bit on the
    CPU (the same launches in the same order), to 1e-6 of the energies on a GPU (the order of
    atomic sums), through a weld failure and pressure, contact with friction, joints and bodies."""
    runs = []
    for staged in (False, True):
        m, solver, s = fresh(name, device)
        for c in range(1500):
            if not staged:
                solver.step(s)
                continue
            if m.contacts:
                solver.update_contact_candidates(s)
            for stage in (solver.element_forces, solver.contact_forces, solver.constraint_forces, solver.time_step,
                          solver.rigid_bodies, solver.node_update):
                stage(s)
        e = energy_snapshot(m, s)
        runs.append((np.array([e.kinetic, e.internal, e.sliding, e.total, e.external_work]), s.x.numpy(), s.v.numpy()))
    (e0, x0, v0), (e1, x1, v1) = runs
    assert np.abs(e0).max() > 0.0
    if device == "cpu":
        assert np.array_equal(x0, x1) and np.array_equal(v0, v1) and np.array_equal(e0, e1)
    else:
        assert np.abs(e0 - e1).max() <= 1e-6 * np.abs(e0).max()


def test_broad_phase_falls_back_to_the_nsbcs_cadence_when_its_conditional_node_fails(monkeypatch):
    """Where a graph cannot hold the broad phase as a conditional node (a driver before CUDA 12.4,
    or a capture the driver refuses), the solver warns, captures again with the broad phase every
    NSBCS cycles from each block's first, and gives the same motion as the conditional run to float32
    rounding (the candidates change, not the contacts they hold): block on plate with friction."""
    import warp as wp

    runs = []
    for fail in (False, True):
        m, solver, s = fresh("contact", "cpu")
        if fail:
            def refuse(*args, **kwargs):
                raise RuntimeError("conditional graph nodes refused (test)")
            monkeypatch.setattr(wp, "capture_if", refuse)
            with pytest.warns(RuntimeWarning, match="conditional graph node failed"):
                solver.advance(s, 200)
            assert not solver.conditional_rebuild
            # 200 = 3 x 64 + 8 cycles: a broad phase at cycles 0, 10, ..., 60 of each 64, 0 of the 8; the warm-up
            assert int(solver.contact_rebuilds.numpy()[0]) == 1 + 7 + 7 + 7 + 1
        else:
            solver.advance(s, 200)
            assert solver.conditional_rebuild
        runs.append((s.x.numpy().copy(), s.v.numpy().copy()))
    (x0, v0), (x1, v1) = runs
    assert np.abs(v0).max() > 0.0
    assert np.abs(x0 - x1).max() < 1e-5 and np.abs(v0 - v1).max() < 1e-5 * np.abs(v0).max()


def test_broad_phase_is_held_by_the_graphs_as_a_conditional_node(device):
    """The broad phase captured as a conditional node, no fallback: a CUDA conditional body admits
    no memory node (Warp's radix_sort_pairs and array_scan allocated theirs at each call, and on an
    H200 every capture fell back to the NSBCS cadence). Counted against the run's own checks: with
    the block sliding at 2 mm/ms the broad phase runs far less often than every NSBCS cycles."""
    import warnings

    m, solver, s = fresh("contact", device)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # the fallback's warning fails the test
        solver.advance(s, 640)
    assert solver.conditional_rebuild
    rebuilds = int(solver.contact_rebuilds.numpy()[0])
    assert 1 <= rebuilds < 640 // solver.contact_rebuild_cycles


def test_another_state_rebuilds_the_broad_phase_at_its_first_cycle(device):
    """The broad phase's trigger of cycle n decides cycle n+1's rebuild, and its flag belongs to
    the solver: a second State run by the same solver (another run, a restart) must not use the
    first State's flag and candidates. Its first cycle rebuilds, and its run equals a fresh
    solver's (bit for bit on the CPU: the same launches; 1e-6 of the energies on a GPU)."""
    m, solver, a = fresh("contact", device)
    solver.advance(a, 300)
    r0 = int(solver.contact_rebuilds.numpy()[0])
    solver.advance(a, 1)
    assert int(solver.contact_rebuilds.numpy()[0]) == r0  # (the sliding block does not ask every cycle)
    b = m.state()
    solver.advance(b, 1)
    assert int(solver.contact_rebuilds.numpy()[0]) == r0 + 1
    solver.advance(b, 1499)
    _, solver2, c = fresh("contact", device)
    solver2.advance(c, 1500)
    eb, ec = (np.array([e.kinetic, e.internal, e.sliding, e.total]) for e in (energy_snapshot(m, b), energy_snapshot(m, c)))
    assert abs(eb[2]) > 1e-3 * abs(eb[3])  # the block has met the plate
    if device == "cpu":
        assert np.array_equal(b.x.numpy(), c.x.numpy()) and np.array_equal(eb, ec)
    else:
        assert np.abs(eb - ec).max() <= 1e-6 * np.abs(ec).max()
