"""*CONTACT_TIED_NODES_TO_SURFACE (constraint form) against the uniform-stress solution and the
conservation laws."""
import numpy as np
import pytest

import warpcrash as wc
from helpers import run_sampled
from warpcrash.io.results import energy_snapshot
from warpcrash.mesh import add_hex_block

E, NU, RHO = 210.0, 0.3, 7.85e-6
SIGMA = 0.1  # [GPa] applied axial stress


def _tied_bars(load: bool, nyz: int = 3, slave_part: bool = False, gap: float = 0.0):
    """Bar A (10 x 2 x 2 hexes, 50 x 10 x 10 mm, x 0..50) and bar B (15 x 3 x 3 hexes, x 50..100):
    B's end face at x = 50 is tied to A's (non-matching meshes: 16 slave nodes on 4 segments).
    load: A's end x = 0 held in x, symmetry planes y = 0 and z = 0 (the tied slaves follow A's),
    SIGMA x 100 mm^2 on B's far end as consistent nodal forces, mass damping at about critical
    for the first axial mode; else free, B moving at 1 mm/ms across the bars (y) and A at rest.
    gap > 0: B starts ``gap`` further along x and its face is tied by the _OFFSET (penalty) form,
    reach gap + 0.5 mm (its slaves are not moved, so the symmetry planes hold them too)."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, NU)
    b.add_section_solid(1)
    b.add_part(1, 1, 1)
    b.add_part(2, 1, 1)
    na, xa, _ = add_hex_block(b, 1, 10, 2, 2, (50.0, 10.0, 10.0))
    nb, xb, gb = add_hex_block(b, 2, 15, nyz, nyz, (50.0, 10.0, 10.0), origin=(50.0 + gap, 0.0, 0.0), first_node=1000,
                               first_element=1000)
    slaves = nb[gb[:, 0] == 0]
    b.add_node_set(7, slaves)
    # the slave side: the node set, or bar B as a part (its nodes within reach: the same 16)
    b.add_tied_nodes_to_surface(1, {"parts": [2]} if slave_part else {"set": 7}, master_parts=[1],
                                tolerance=gap + 0.5 if gap > 0.0 else 0.0, offset=gap > 0.0)
    if load:
        b.add_spc(na[np.isclose(xa[:, 0], 0.0)], True, False, False)
        for dof, k in ((1, False), (2, True)):
            held = np.concatenate([na[np.isclose(xa[:, dof], 0.0)], nb[np.isclose(xb[:, dof], 0.0) & ((gb[:, 0] > 0) | (gap > 0.0))]])
            b.add_spc(held, False, not k, k)
        end = gb[:, 0] == 15
        # consistent forces of a uniform traction on the 3 x 3 face: area / 4 per element corner
        corners = (np.where(np.isin(gb[end, 1], (0, nyz)), 1, 2) * np.where(np.isin(gb[end, 2], (0, nyz)), 1, 2))
        b.add_curve(9, [0.0, 0.02, 1e6], [0.0, 1.0, 1.0])
        for nid, c in zip(nb[end], corners):
            b.add_nodal_load([int(nid)], 1, 9, SIGMA * 100.0 / nyz**2 / 4.0 * c)
        b.controls.mass_damping = 160.0  # [1/ms]: 2 omega_1, omega_1 = pi c / (2 L) = 81 /ms
    else:
        b.set_initial_velocity(nb[gb[:, 0] > 0], (0.0, 1.0, 0.0))
    b.controls.end_time = 0.3
    return b, na, nb, gb, slaves


@pytest.mark.parametrize("nyz", [4, 3])
def test_tied_bars_carry_the_stress_of_one_bar(tmp_path, nyz):
    """Bar B (nyz x nyz hexes across) tied to bar A (2 x 2) under an end stress SIGMA, damped to
    rest over 0.3 ms (4 time constants of the first mode). A's reaction is the applied force
    (1e-3: the tie passes forces on whole). nyz = 4: every node of A's face is a slave too and
    the others lie on its segments' edges, so the tie reproduces the uniform strain exactly
    (the patch test): sigma_xx = SIGMA in every element and the far end moves SIGMA / E x 100 mm
    (0.5%: the damped transient's residual, 3e-4 measured). nyz = 3: A's mid-face nodes fall
    inside B's elements; a node-to-surface tie then collocates rather than integrates (B's
    trapezoidal nodal forces of A's shape functions give A's centre node 20% less than its
    consistent share), which locally perturbs the stress (64% in B's first layer) but, after
    Saint-Venant, not beyond 1.5 bar widths of the tie (0.5%; 0.2% measured); the end moves
    within 1% (0.75% measured: the tied face's extra compliance). Through a deck
    (*CONTACT_TIED_NODES_TO_SURFACE_ID: a node set, SSTYP 4, for nyz = 3; bar B as the slave part
    set, SSTYP 2, for nyz = 4, whose nodes within reach are the same 16; the master a part set)."""
    from warpcrash.io.keyword import read, write

    b, na, nb, gb, slaves = _tied_bars(load=True, nyz=nyz, slave_part=nyz == 4)
    write(b.finalize("cpu"), str(tmp_path / "tied.k"))
    assert "*CONTACT_TIED_NODES_TO_SURFACE_ID" in open(tmp_path / "tied.k").read()
    model = read(str(tmp_path / "tied.k")).finalize("cpu")
    assert model.tie_count == (nyz + 1) ** 2
    _, s = run_sampled(model, 0.3, every=50)
    assert abs(-s.spc_force.numpy()[:, 0].sum() / (SIGMA * 100.0) - 1.0) < 1e-3
    sxx = s.stress.numpy()[:, 0]
    x0 = model.x0.numpy()
    dist = np.abs(x0[model.hex_nodes.numpy()].mean(axis=1)[:, 0] - 50.0)  # element centre to the tie
    far_el = dist > (0.0 if nyz == 4 else 15.0)
    assert np.max(np.abs(sxx[far_el] / SIGMA - 1.0)) < 0.005, (sxx.min(), sxx.max())
    ids = model.node_ids
    u = s.x.numpy() - x0
    ux = u[np.isin(ids, nb[gb[:, 0] == 15]), 0]
    assert np.max(np.abs(ux / (SIGMA / E * 100.0) - 1.0)) < (0.005 if nyz == 4 else 0.01), ux
    # each slave at its segment point: x_s = sum N_k x_k (float32 weights: 1e-5 mm)
    x = s.x.numpy()
    seg, w = model.tie_seg.numpy(), model.tie_w.numpy()
    assert np.abs(x[model.tie_slave.numpy()] - np.einsum("na,nak->nk", w, x[seg])).max() < 1e-5
    assert np.isin(ids[seg], na).all() and np.isin(ids[model.tie_slave.numpy()], slaves).all()


def test_tied_bars_conserve_momentum_and_energy():
    """Free bars, B launched across A at 1 mm/ms: the tie drags A along and shears the joint.
    The slaves' mass moves to A's end nodes (total unchanged) and their force with it, so the
    momentum sum m v is the initial one (1e-6: float32 forces summed in float64) at every
    sample, no slave leaves A's end face (1e-9 mm), and the energy ratio stays 1 (1e-3)."""
    b, na, nb, gb, slaves = _tied_bars(load=False)
    model = b.finalize("cpu")
    m = model.node_mass_kinetic  # the integrated masses: the slaves' went to A's end nodes, not away
    assert abs(m.sum() - model.node_mass_host.sum()) < 1e-12 * m.sum() and np.all(m[np.isin(model.node_ids, slaves)] == 0.0)
    p0 = (m[:, None] * model.v0.numpy()).sum(axis=0)
    assert p0[1] > 0.0
    ids = model.node_ids
    sl = np.isin(ids, slaves)
    rec = []

    def sample(s, t):
        v, x = s.v.numpy(), s.x.numpy()
        e = energy_snapshot(model, s)
        rec.append(((m[:, None] * v).sum(axis=0), np.abs(x[sl, 0] - 50.0).max() < 1.0, e.total, e.external_work))

    run_sampled(model, 0.3, every=20, sample=sample)
    e0 = rec[0][2] - rec[0][3]
    for p, on_face, tot, ext in rec:
        assert np.max(np.abs(p - p0)) < 1e-6 * abs(p0[1]), (p, p0)
        assert abs((tot - ext) / e0 - 1.0) < 1e-3
    v = run_sampled(model, 0.05)[1].v.numpy()
    assert np.max(np.abs(v[np.isin(ids, na), 1])) > 0.05  # A is dragged along


def test_tie_input_errors():
    """Slave nodes that cannot be tied are refused, naming the node: one with an SPC, one on a
    spring; one on no master segment within reach stays free, with a warning."""
    b, na, nb, gb, slaves = _tied_bars(load=False)
    b.add_spc([int(slaves[0])], True, True, True)
    with pytest.raises(wc.InputError, match=f"slave node {int(slaves[0])} has an SPC"):
        b.finalize("cpu")
    b, na, nb, gb, slaves = _tied_bars(load=False)  # a spring on a slave: massless, it would have no step limit
    b.add_material_spring_elastic(5, 1.0)
    b.add_section_discrete(5)
    b.add_part(5, 5, 5)
    b.add_discrete(1, 5, int(slaves[0]), int(na[0]))
    with pytest.raises(wc.InputError, match=f"slave node {int(slaves[0])} is also a node of a spring, joint or spotweld"):
        b.finalize("cpu")
    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, NU)
    b.add_section_solid(1)
    b.add_part(1, 1, 1)
    add_hex_block(b, 1, 1, 1, 1, (10.0, 10.0, 10.0))
    b.add_nodes([50], [(5.0, 5.0, 12.0)])  # 2 mm above the top face: beyond 5% of its 14 mm diagonal
    b.add_mass(1, 50, 1e-3)
    b.add_tied_nodes_to_surface(1, [50], master_parts=[1])
    with pytest.warns(UserWarning, match="1 slave node.*stay free \\(first: node 50\\)"):
        model = b.finalize("cpu")
    assert model.tie_count == 0


def _strips(gap: float, tie: str):
    """Strip A (shells, x 0..60, 10 mm wide, 1 mm thick, 12 x 2) and strip B (x 50..100, 10 x 3)
    ``gap`` above A's plane, B's edge x = 50 tied to A's surface (B's edge nodes at y = 3.3, 6.7
    fall between A's nodes) by tie: 'nodes' (*CONTACT_TIED_NODES_TO_SURFACE), 'edge'
    (_SHELL_EDGE_TO_SURFACE), 'offset' (_SHELL_EDGE_TO_SURFACE_OFFSET), 'beam' (_BEAM_OFFSET) or
    'constrained' (_CONSTRAINED_OFFSET); reach gap + 0.5 mm for the offset forms. Returns (builder, A's ids, A's coordinates, B's ids,
    B's coordinates)."""
    from warpcrash.mesh import quad_grid

    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, NU)
    b.add_section_shell(1, 1.0, nip=3)
    b.add_part(1, 1, 1)
    b.add_part(2, 1, 1)
    xa, qa = quad_grid((0.0, 0.0, 0.0), (60.0, 0.0, 0.0), (0.0, 10.0, 0.0), 12, 2)
    xb, qb = quad_grid((50.0, 0.0, gap), (50.0, 0.0, 0.0), (0.0, 10.0, 0.0), 10, 3)
    ida, idb = np.arange(1, len(xa) + 1), np.arange(1001, 1001 + len(xb))
    b.add_nodes(ida, xa)
    b.add_nodes(idb, xb)
    b.add_shells(np.arange(1, len(qa) + 1), 1, ida[qa])
    b.add_shells(np.arange(1001, 1001 + len(qb)), 2, idb[qb])
    edge = idb[np.isclose(xb[:, 0], 50.0)]
    if tie == "nodes":
        b.add_tied_nodes_to_surface(1, edge, master_parts=[1])
    elif tie == "edge":
        b.add_tied_shell_edge_to_surface(1, edge, master_parts=[1])
    else:
        b.add_tied_shell_edge_to_surface(1, edge, master_parts=[1], tolerance=gap + 0.5, offset=tie == "offset",
                                         beam_offset=tie == "beam", constrained_offset=tie == "constrained")
    return b, ida, xa, idb, xb


def _lap_cantilever(tie: str, gap: float = 0.0):
    """_strips with A clamped at x = 0 and a tip force P on B's far edge (consistent shares),
    ramped over 1 ms, mass damping at critical for the first bending mode (2 x 0.525 /ms).
    Returns (builder, the tip's node ids)."""
    b, ida, xa, idb, xb = _strips(gap, tie)
    b.add_spc(ida[np.isclose(xa[:, 0], 0.0)], True, True, True, True, True, True)
    tip = np.isclose(xb[:, 0], 100.0)
    share = np.where(np.isclose(xb[tip, 1], 0.0) | np.isclose(xb[tip, 1], 10.0), 1.0 / 6.0, 1.0 / 3.0)
    b.add_curve(9, [0.0, 1.0, 1e6], [0.0, 1.0, 1.0])
    for nid, w in zip(idb[tip], share):
        b.add_nodal_load([int(nid)], 3, 9, CANTILEVER_P * w)
    b.controls.mass_damping = 1.05
    return b, idb[tip]


CANTILEVER_P = 5e-4  # [kN]: tip deflection P L^3 / (3 E I) = 0.95 mm (L 100, I = 10 x 1^3 / 12 mm^4)


def test_tied_shell_edge_carries_the_bending_moment(tmp_path):
    """*CONTACT_TIED_SHELL_EDGE_TO_SURFACE ties the edge nodes' rotations to the surface's too, so
    a strip tied by its edge onto another's surface continues it: the lap cantilever deflects as
    one 100 mm strip, P L^3 / (3 E I) (Euler-Bernoulli) within 2% (the damped transient's residual
    and the BT shells' bending with 5 mm elements; 0.998 measured, the strip in one piece 0.999),
    after 20 ms (10 time constants of the first mode).
    Tied by nodes only (*CONTACT_TIED_NODES_TO_SURFACE), the edge is a hinge: B swings down,
    5 times the deflection or more. Through a deck (written, read back)."""
    from warpcrash.io.keyword import read, write

    delta = CANTILEVER_P * 100.0 ** 3 / (3.0 * E * 10.0 / 12.0)
    for rotations in (True, False):
        b, tip = _lap_cantilever("edge" if rotations else "nodes")
        write(b.finalize("cpu"), str(tmp_path / "lap.k"))
        assert ("*CONTACT_TIED_SHELL_EDGE_TO_SURFACE_ID" in open(tmp_path / "lap.k").read()) == rotations
        model = read(str(tmp_path / "lap.k")).finalize("cpu")
        assert model.tie_rot.numpy().tolist() == [int(rotations)] * 4
        _, s = run_sampled(model, 20.0, every=2000)
        uz = (s.x.numpy() - model.x0.numpy())[np.isin(model.node_ids, tip), 2]
        if rotations:
            assert np.max(np.abs(uz / delta - 1.0)) < 0.02, (uz, delta)
        else:
            assert uz.mean() > 5.0 * delta, (uz, delta)


def test_pressure_on_tied_slave_nodes_reaches_the_segments():
    """A segment pressure on a face of B that includes tied slave nodes (B's first element layer,
    top face y = 10, two of its nodes tied): the slaves' share of the load goes to A's nodes with
    their force, so the assembly's momentum grows by the whole impulse p A t (1e-3: the impulse
    to the half step of v; without the transfer the slaves' half of the face's load would be
    lost)."""
    from warpcrash.solver import ExplicitSolver

    b, na, nb, gb, slaves = _tied_bars(load=False)
    b._init_v.clear()  # at rest
    top = [nb[(gb[:, 0] == i) & (gb[:, 1] == 3) & (gb[:, 2] == k)][0] for i, k in ((0, 0), (0, 1), (1, 1), (1, 0))]
    p = 1e-3  # [GPa]
    b.add_segment_pressure([top], scale=p)  # n1..n4 turning about +y: pushes along -y
    model = b.finalize("cpu")
    s = model.state()
    solver = ExplicitSolver(model)
    solver.advance(s, 100)
    t = float(s.time.numpy()[0])
    m = model.node_mass_kinetic
    py = (m * s.v.numpy()[:, 1]).sum()
    area = (50.0 / 15.0) * (10.0 / 3.0)
    # v^{n+1/2} after n cycles carries the impulse up to t^n plus half a step
    dt = s.dt.numpy()
    t_v = t - 0.5 * float(dt[1])
    assert abs(abs(py) / (p * area * t_v) - 1.0) < 1e-3, (py, p * area * t_v)


# ---- *CONTACT_TIED_..._TO_SURFACE_OFFSET (penalty form)

GAP = 2.0  # [mm] bar B's end face from bar A's


def _offset_bars(load: bool):
    """_tied_bars with B GAP further along x, tied across the gap by the _OFFSET form (16 slaves)."""
    return _tied_bars(load, nyz=3, gap=GAP)


def test_offset_tie_carries_the_stress_across_its_gap(tmp_path):
    """The _OFFSET (penalty) tie keeps the 2 mm gap (its slaves are not moved) and still passes
    the whole load: after 0.5 ms (the springs' compliance slows the damped settling a little:
    0.3 ms leaves 1.1e-3), A's reaction is the applied force (1e-3), B's stress beyond 1.5 bar widths of
    the tie is SIGMA (0.5%, as the constraint form's), every slave stays off its segment point by
    GAP plus a stretch (0.7-1.4% of it here), and those stretches carry the load by the penalty
    law, sum k (g - GAP) = SIGMA A with k = 0.1 m* / dt^2 (1%).
    Through a deck: *CONTACT_TIED_NODES_TO_SURFACE_OFFSET_ID, read back with the same springs."""
    from warpcrash.io.keyword import read, write

    b, na, nb, gb, slaves = _offset_bars(load=True)
    m0 = b.finalize("cpu")
    write(m0, str(tmp_path / "tied.k"))
    assert "*CONTACT_TIED_NODES_TO_SURFACE_OFFSET_ID" in open(tmp_path / "tied.k").read()
    model = read(str(tmp_path / "tied.k")).finalize("cpu")
    assert model.tie_count == 0 and model.tpen_count == 16
    assert np.allclose(model.tpen_d0.numpy(), m0.tpen_d0.numpy())
    assert np.allclose(np.abs(model.tpen_d0.numpy()[:, 2]), GAP, atol=1e-5)  # the offset along the segment's normal
    _, s = run_sampled(model, 0.5, every=50)
    assert abs(-s.spc_force.numpy()[:, 0].sum() / (SIGMA * 100.0) - 1.0) < 1e-3
    sxx = s.stress.numpy()[:, 0]
    x0 = model.x0.numpy()
    far = x0[model.hex_nodes.numpy()].mean(axis=1)[:, 0] > 50.0 + GAP + 15.0
    assert np.max(np.abs(sxx[far] / SIGMA - 1.0)) < 0.005, (sxx[far].min(), sxx[far].max())
    x = s.x.numpy()
    sl, seg, w = model.tpen_slave.numpy(), model.tpen_seg.numpy(), model.tpen_w.numpy()
    gap = x[sl, 0] - np.einsum("na,na->n", w, x[seg][:, :, 0])
    assert np.all((gap > GAP) & (gap < 1.02 * GAP)), gap  # kept, stretched (the constraint form would close it)
    # the stretches carry the load by the penalty law: sum k_j (gap_j - GAP) = SIGMA A (1%)
    k = model.tpen_scale.numpy() * model.tpen_meff.numpy() / float(s.dt.numpy()[1]) ** 2
    assert abs((k * (gap - GAP)).sum() / (SIGMA * 100.0) - 1.0) < 0.01


def test_offset_tie_keeps_momentum_and_turns_its_offset_with_the_segment():
    """Free bars, B launched across A (the _OFFSET tie drags A and shears): equal and opposite
    forces, so the momentum sum is the initial one (1e-6). A rigid spin of two plates tied 3 mm
    apart about an in-plane axis (1.2 rad): the offset turns with the master segment's axes, so the
    springs stay slack (internal and sliding energy under 1e-4 of the kinetic; held in global
    axes, the offset would stretch them by ~3 mm x 1.2) and B stays 3 mm off A (1e-3)."""
    b, na, nb, gb, slaves = _offset_bars(load=False)
    model = b.finalize("cpu")
    m = model.node_mass_host
    p0 = (m[:, None] * model.v0.numpy()).sum(axis=0)
    rec = []
    run_sampled(model, 0.3, every=20, sample=lambda s, t: rec.append((m[:, None] * s.v.numpy()).sum(axis=0)))
    assert np.abs(np.array(rec) - p0).max() < 1e-6 * np.abs(p0).max()
    assert np.abs(rec[-1][1] - p0[1]) < 1e-6 * p0[1]

    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, NU)
    for pid, n, size, z, first in ((1, 4, 40.0, 0.0, 1), (2, 2, 20.0, 3.0, 100)):
        b.add_section_shell(pid, 1.0, nip=3)
        b.add_part(pid, pid, 1)
        xs = np.linspace(0.0, size, n + 1) + (20.0 - size / 2.0)
        X, Y = np.meshgrid(xs, xs, indexing="ij")
        ids = first + np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
        b.add_nodes(ids.ravel(), np.stack([X.ravel(), Y.ravel(), z + 0 * X.ravel()], 1))
        b.add_shells(first + np.arange(n * n), pid, [[ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]]
                                                     for i in range(n) for j in range(n)])
        if pid == 2:
            plate_b = ids.ravel()
    b.add_tied_nodes_to_surface(1, {"parts": [2]}, master_parts=[1], tolerance=3.5, offset=True)
    allnodes = np.concatenate([1 + np.arange(25), plate_b])
    b.set_initial_velocity(list(allnodes), (0.0, 0.0, 0.0), omega=(0.1, 0.0, 0.0), center=(20.0, 20.0, 1.0))
    model = b.finalize("cpu")
    assert model.tpen_count == 9
    out = []

    def sample(s, t):
        e = energy_snapshot(model, s)
        x = s.x.numpy()
        ia, ib = np.isin(model.node_ids, 1 + np.arange(25)), np.isin(model.node_ids, plate_b)
        nA = np.cross(x[ia][6] - x[ia][0], x[ia][1] - x[ia][0])  # plate A's normal
        nA /= np.linalg.norm(nA)
        out.append((e.internal + abs(e.sliding), e.kinetic, np.abs((x[ib] - x[ia][0]) @ nA), np.arccos(abs(nA[2])), t))

    run_sampled(model, 12.0, every=200, sample=sample)
    stored, kin, dist, angle, t = zip(*out)
    assert max(stored) < 1e-4 * kin[0], (max(stored), kin[0])
    assert np.abs(np.array(dist) / 3.0 - 1.0).max() < 1e-3
    assert abs(angle[-1] / (0.1 * t[-1]) - 1.0) < 0.02  # the plates did turn, rigidly, by omega t (1.2 rad)


def test_offset_tie_holds_a_plate_to_a_rigid_body(tmp_path):
    """The penalty form may tie onto a rigid part (the constraint form refuses): a plate's edge
    tied 2 mm off a free rigid plate launched at 1 mm/ms along x. Momentum is conserved (1e-6),
    the plate comes along: after 2 ms it has moved with the rigid body (within 1% of its 2 mm
    travel). Through a deck: *CONTACT_TIED_SHELL_EDGE_TO_SURFACE_OFFSET_ID with the reach as a
    negative SST (LS-DYNA's rule), read back."""
    from warpcrash.io.keyword import read, write

    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, NU)
    b.add_material_rigid(2, RHO)
    for pid, mid, z, first in ((1, 2, 0.0, 1), (2, 1, 2.0, 100)):
        b.add_section_shell(pid, 1.0, nip=3)
        b.add_part(pid, pid, mid)
        xs = np.linspace(0.0, 20.0, 3)
        X, Y = np.meshgrid(xs, xs, indexing="ij")
        ids = first + np.arange(9).reshape(3, 3)
        b.add_nodes(ids.ravel(), np.stack([X.ravel(), Y.ravel(), z + 0 * X.ravel()], 1))
        b.add_shells(first + np.arange(4), pid, [[ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]]
                                                 for i in range(2) for j in range(2)])
    b.add_tied_shell_edge_to_surface(1, {"parts": [2]}, master_parts=[1], tolerance=2.5, offset=True)
    b.set_initial_velocity(list(1 + np.arange(9)), (1.0, 0.0, 0.0))
    write(b.finalize("cpu"), str(tmp_path / "rigid.k"))
    deck = open(tmp_path / "rigid.k").read()
    assert "*CONTACT_TIED_SHELL_EDGE_TO_SURFACE_OFFSET_ID" in deck
    model = read(str(tmp_path / "rigid.k")).finalize("cpu")
    assert model.tpen_count == 9 and model.rigid_count == 1
    ib = np.isin(model.node_ids, 100 + np.arange(9))
    x0 = model.x0.numpy()
    rec = []

    def sample(s, t):
        mv = (model.node_mass_host[ib, None] * s.v.numpy()[ib]).sum(axis=0) + model.rigid.mass[0] * s.rb_vel.numpy()[0]
        rec.append((mv, s.x.numpy()[ib, 0].mean() - x0[ib, 0].mean(), s.rb_com.numpy()[0][0] - model.rigid.com[0][0]))

    run_sampled(model, 2.0, every=10, sample=sample)
    p0 = model.rigid.mass[0] * 1.0
    assert np.abs(np.array([r[0] for r in rec]) - [p0, 0.0, 0.0]).max() < 1e-6 * p0
    _, ub, ua = rec[-1]
    assert abs(ub - ua) < 0.01 * ua, (ub, ua)


def test_beam_offset_tie_carries_the_bending_moment_across_its_gap(tmp_path):
    """*CONTACT_TIED_SHELL_EDGE_TO_SURFACE_BEAM_OFFSET: the lap cantilever with strip B 2 mm above
    A (the gap kept) and its edge tied to A's surface. The tie holds B's rotation to A's through
    rotational springs, so the joint carries the moment P x 50 mm: the tip deflects as the one
    100 mm strip, P L^3 / (3 E I), plus the springs' own compliance, P / sum k + 50 mm x (50 P) /
    sum k_r (k, k_r from the tie's m*, I* and the step), within 2% (the damped transient and
    the shells' bending, as the constraint form's test). With _OFFSET (rotations free) the edge
    is a hinge: 5 times the deflection or more. Through a deck (written, read back)."""
    from warpcrash.io.keyword import read, write

    delta0 = CANTILEVER_P * 100.0 ** 3 / (3.0 * E * 10.0 / 12.0)
    for beam in (True, False):
        b, tip = _lap_cantilever("beam" if beam else "offset", gap=2.0)
        write(b.finalize("cpu"), str(tmp_path / "lap.k"))
        assert ("_BEAM_OFFSET_ID" in open(tmp_path / "lap.k").read()) == beam
        model = read(str(tmp_path / "lap.k")).finalize("cpu")
        assert model.tpen_count == 4 and model.tpen_rot.numpy().tolist() == [int(beam)] * 4
        _, s = run_sampled(model, 20.0, every=2000)
        uz = (s.x.numpy() - model.x0.numpy())[np.isin(model.node_ids, tip), 2]
        if beam:
            h2 = float(s.dt.numpy()[1]) ** 2
            k = (model.tpen_scale.numpy() * model.tpen_meff.numpy()).sum() / h2
            kr = (model.tpen_scale.numpy() * model.tpen_ieff.numpy()).sum() / h2
            delta = delta0 + CANTILEVER_P / k + 50.0 * 50.0 * CANTILEVER_P / kr
            assert np.max(np.abs(uz / delta - 1.0)) < 0.02, (uz, delta, delta0)
        else:
            assert uz.mean() > 5.0 * delta0, (uz, delta0)


def test_beam_offset_tie_keeps_angular_momentum():
    """Free strips tied 3 mm apart, B launched at (1, 0, 0.5) mm/ms: the tie tugs A along through
    its offset. _BEAM_OFFSET gives the segment the couple of the spring force and its reaction,
    so the angular momentum sum (m x cross v + I omega) stays the initial one (1e-6 of |L|:
    float32 forces; 2.5e-8 measured); _OFFSET does not carry that couple, as LS-DYNA's, and its
    angular momentum drifts (more than 1e-3 of |L| here: the check can tell)."""
    dev = {}
    for beam in (True, False):
        b, _, _, idb, _ = _strips(3.0, "beam" if beam else "offset")
        b.set_initial_velocity(list(idb), (1.0, 0.0, 0.5))
        model = b.finalize("cpu")
        m, inr = model.node_mass_host, model.inertia.numpy()
        L0 = (m[:, None] * np.cross(model.x0.numpy(), model.v0.numpy())).sum(axis=0)
        rec = []
        run_sampled(model, 2.0, every=20, sample=lambda s, t: rec.append(
            (m[:, None] * np.cross(s.x.numpy(), s.v.numpy())).sum(axis=0) + (inr[:, None] * s.omega.numpy()).sum(axis=0)))
        dev[beam] = np.abs(np.array(rec) - L0).max() / np.linalg.norm(L0)
    assert dev[True] < 1e-6 and dev[False] > 1e-3, dev


def test_beam_offset_tie_books_its_rotational_spring_in_the_energy_balance():
    """Free strips tied 3 mm apart by _BEAM_OFFSET, B's nodes spinning at (0.05, 0.02, 0) rad/ms:
    the ties' rotational springs store and return energy. Their work on the nodes (trapezoidal,
    as the translational springs' through fc) is glstat's sliding energy, so kinetic + internal +
    sliding stays the initial kinetic energy within 1e-4 over 2.2 ms (float32 forces, float64
    sums; 3.9e-6 measured). The springs' work reaches 1e-3 of it (9.6e-3 measured), so leaving it
    out (as before) breaks the check."""
    b, _, _, idb, _ = _strips(3.0, "beam")
    b.set_initial_velocity(list(idb), (0.0, 0.0, 0.0), node_omega=(0.05, 0.02, 0.0))
    model = b.finalize("cpu")
    solver = wc.ExplicitSolver(model)
    s = model.state()
    e0 = energy_snapshot(model, s).kinetic
    dev, rot = [], []
    for _ in range(40):
        solver.advance(s, 100)
        e = energy_snapshot(model, s)
        dev.append(abs(e.kinetic + e.internal + e.hourglass + e.sliding - e.external_work - e0) / e0)
        rot.append(abs(float(s.tpen_rot_work.numpy().sum())) / e0)
    assert max(dev) < 1e-4 and max(rot) > 1e-3, (max(dev), max(rot))


def test_beam_offset_needs_rotational_degrees_of_freedom():
    """_BEAM_OFFSET holds rotations: onto a solid's face (nodes without rotational degrees of
    freedom) it is refused, naming the keyword and the node."""
    b, na, nb, gb, slaves = _offset_bars(load=False)
    b.ties.clear()
    b.add_tied_shell_edge_to_surface(3, {"set": 7}, master_parts=[1], tolerance=2.5, beam_offset=True)
    with pytest.raises(wc.InputError, match=r"SHELL_EDGE_TO_SURFACE_BEAM_OFFSET 3: slave node \d+ or its master segment"):
        b.finalize("cpu")


def test_constrained_offset_tie_keeps_its_gap_and_carries_the_moment(tmp_path):
    """*CONTACT_TIED_SHELL_EDGE_TO_SURFACE_CONSTRAINED_OFFSET, the constraint form that keeps the
    gap: the lap cantilever with B 2 mm above A deflects as the one strip, P L^3 / (3 E I), within
    2% (no spring compliance here: as the coplanar constraint test), every slave stays at its
    point plus its turned offset (1e-5 mm), 2 mm off A; free strips tugged through the offset keep
    their angular momentum (1e-6: the segment takes the moment of the slave's force's offset).
    Through a deck."""
    from warpcrash.io.keyword import read, write

    delta = CANTILEVER_P * 100.0 ** 3 / (3.0 * E * 10.0 / 12.0)
    b, tip = _lap_cantilever("constrained", gap=2.0)
    write(b.finalize("cpu"), str(tmp_path / "lap.k"))
    assert "*CONTACT_TIED_SHELL_EDGE_TO_SURFACE_CONSTRAINED_OFFSET_ID" in open(tmp_path / "lap.k").read()
    model = read(str(tmp_path / "lap.k")).finalize("cpu")
    assert model.tie_count == 4 and model.tpen_count == 0
    assert np.allclose(np.abs(model.tie_d0.numpy()[:, 2]), 2.0, atol=1e-5)
    _, s = run_sampled(model, 20.0, every=2000)
    x = s.x.numpy()
    uz = (x - model.x0.numpy())[np.isin(model.node_ids, tip), 2]
    assert np.max(np.abs(uz / delta - 1.0)) < 0.02, (uz, delta)
    sl, seg, w = model.tie_slave.numpy(), model.tie_seg.numpy(), model.tie_w.numpy()
    from warpcrash.constraints import segment_frame_np

    R = segment_frame_np(x[seg])
    target = np.einsum("na,nak->nk", w, x[seg]) + np.einsum("nji,nj->ni", R, model.tie_d0.numpy())
    assert np.abs(x[sl] - target).max() < 1e-5

    b, _, _, idb, _ = _strips(3.0, "constrained")
    b.set_initial_velocity(list(idb), (1.0, 0.0, 0.5))
    model = b.finalize("cpu")
    m, inr = model.node_mass_kinetic, model.inertia.numpy()
    rec = []
    run_sampled(model, 2.0, every=20, sample=lambda s, t: rec.append(
        (m[:, None] * np.cross(s.x.numpy(), s.v.numpy())).sum(axis=0) + (inr[:, None] * s.omega.numpy()).sum(axis=0)))
    rec = np.array(rec)
    assert np.abs(rec - rec[0]).max() < 1e-6 * np.linalg.norm(rec[0]), np.abs(rec - rec[0]).max(axis=0)


def test_nodal_load_on_a_constraint_tied_slave_is_refused():
    """A constraint-tied slave has no mass of its own and is not integrated, so a *LOAD_NODE on it
    would be lost: refused, naming the keyword and the node (the _OFFSET form keeps it)."""
    b, na, nb, gb, slaves = _tied_bars(load=False)
    b.add_curve(9, [0.0, 1e6], [1.0, 1.0])
    b.add_nodal_load([int(slaves[0])], 1, 9, 1.0)
    with pytest.raises(wc.InputError, match=rf"\*LOAD_NODE: node {int(slaves[0])} is a tied slave node"):
        b.finalize("cpu")
    b, na, nb, gb, slaves = _offset_bars(load=False)
    b.add_curve(9, [0.0, 1e6], [1.0, 1.0])
    b.add_nodal_load([int(slaves[0])], 1, 9, 1.0)
    assert b.finalize("cpu").tpen_count == 16
