"""Energy balance of prestressed elements (conservation law: kinetic + internal = external work).

A bar held at x = 0 and pulled at x = L by a constant end force oscillates between 0 and twice
its static strain: every element is in tension all the time while its volume (hexes), area
(shells) or length (beams) oscillates. The internal energy increment sigma : de V must use the
configuration de was computed on (the mid-step one); with the end-of-step one each cycle adds
sigma : de dV/2, always positive here: session 6 found the truck's tyres (6% hoop prestress)
"gaining" 12 J of internal energy over 1.5 s that way.
"""
import numpy as np
import pytest

import warpcrash as wc
from helpers import run_sampled
from warpcrash.io.results import energy_snapshot
from warpcrash.mesh import add_hex_block, quad_grid

RHO, E, NU = 7.85e-6, 210.0, 0.3
L, W = 40.0, 10.0
SIGMA = 0.2  # end stress [GPa]: static strain ~1e-3, elastic


def pulled_bar(family: str, ihq: int = 4, kick: float = 0.0, bend: float = 0.0, dt: float = 0.0):
    """``kick``: random initial z velocities [mm/ms] of the free nodes (seeds out-of-plane modes);
    ``dt``: a fixed time step [ms] (*CONTROL_TIMESTEP DT2MAX) below every element's."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, NU)
    b.add_hourglass(1, ihq, 0.1)
    if family == "hex":
        b.add_section_solid(1)
        b.add_part(1, 1, 1, hgid=1)
        nids, xyz, _ = add_hex_block(b, 1, 8, 2, 2, (L, W, W))
        area = W * W
    elif family == "beam":
        b.add_section_beam(1, "rectangle", (W, W))
        b.add_part(1, 1, 1)
        xyz = np.stack([np.linspace(0.0, L, 9), np.zeros(9), np.zeros(9)], 1)
        nids = np.arange(1, 10)
        b.add_nodes(nids, xyz)
        b.add_beams(np.arange(1, 9), 1, np.stack([nids[:-1], nids[1:]], 1), np.array([0.0, 1.0, 0.0]))
        area = W * W
    else:
        t = 1.0
        b.add_section_shell(1, t, nip=5)
        b.add_part(1, 1, 1, hgid=1)
        xyz, quads = quad_grid((0.0, 0.0, 0.0), (L, 0.0, 0.0), (0.0, W, 0.0), 8, 2)
        nids = np.arange(1, len(xyz) + 1)
        b.add_nodes(nids, xyz)
        b.add_shells(np.arange(1, len(quads) + 1), 1, nids[quads])
        area = W * t
    b.add_spc(nids[np.isclose(xyz[:, 0], 0.0)], True, True, True, True, True, True)
    # consistent nodal forces of a uniform end traction (bilinear faces / linear edges: interior
    # nodes of the end carry full shares, its edges half, its corners a quarter): no hourglass
    b.add_curve(1, [0.0, 1e9], [1.0, 1.0])
    end = np.isclose(xyz[:, 0], L)
    share = np.ones(len(xyz))
    for k in {"hex": (1, 2), "shell": (1,), "beam": ()}[family]:
        share *= np.where(np.isclose(xyz[:, k], 0.0) | np.isclose(xyz[:, k], W), 0.5, 1.0)
    share = share[end] / share[end].sum()
    for nid, f in zip(nids[end], share):
        b.add_nodal_load([nid], 1, 1, SIGMA * area * f)
        if bend:  # and a transverse end force of bend x the axial one (bending on top of the tension)
            b.add_nodal_load([nid], 3, 1, bend * SIGMA * area * f)
    b.controls.dt_max = dt
    if kick:
        rng = np.random.default_rng(1)
        for nid in nids[~np.isclose(xyz[:, 0], 0.0)]:
            b.set_initial_velocity([nid], (0.0, 0.0, kick * rng.standard_normal()))
    return b


@pytest.mark.parametrize("family,bend", [("hex", 0.02), ("shell", 0.002), ("beam", 0.02)])
def test_prestressed_bar_keeps_its_energy_balance(family, bend):
    """A constant end force (step load, axial plus ``bend`` of it transverse) on an elastic bar,
    5000 cycles (~120 axial periods) at a fixed dt (the leapfrog's kinetic-energy measure is exact
    only for a constant step: with the elements' own, length-dependent dt the balance drifts
    ~1e-3 of the work from that alone): kinetic + internal (+ hourglass) energy minus the
    force's work drifts by less than 5e-5 of the static work F u (measured: hex 6e-6, shell 7e-6,
    beam 9e-7; with the end-of-step volume / area / beam geometry: hex 4.0e-3, shell 4.8e-2, beam
    5.9e-4). The balance starts off by ~0.8% of F u (the step load's first half step, a constant
    offset: bounded at 3%). The bar really oscillates: the work swings between ~0 and 2 F u."""
    model = pulled_bar(family, bend=bend, dt=5e-4).finalize("cpu")
    snaps = []
    run_sampled(model, 1e9, every=50, max_cycles=5000, sample=lambda st, t: snaps.append(energy_snapshot(model, st)))
    work = np.array([sn.external_work for sn in snaps])
    err = np.array([sn.kinetic + sn.internal + sn.hourglass - sn.external_work for sn in snaps])
    static = SIGMA ** 2 / E * (L * W * (1.0 if family == "shell" else W))  # F u_static = sigma^2 V / E
    assert work.max() > 1.5 * static and work.min() < 0.5 * work.max()  # peaks at 2 F u_static
    assert abs(err[0]) < 0.03 * static
    assert np.abs(err - err[0]).max() < 5e-5 * static, np.abs(err - err[0]).max() / static


def test_tensioned_plate_with_viscous_hourglass_stays_flat():
    """The shell bar above with viscous hourglass control (IHQ 1, the LS-DYNA default) and random
    out-of-plane velocities of 0.01 mm/ms seeded: over 5000 cycles it stays flat (|z| below
    0.01 mm; the kick alone moves nodes ~1e-3 mm). Session 6 found a zig-zag w mode growing here
    from ~1.2 ms to 0.4 mm (12 J of kinetic energy drawn from the end force's work): the warping
    projection carried the nodes' offsets with the nodal rotations and returned z_a e3 x f as
    nodal moments, coupling the membrane force to the rotational DOFs. It now uses the element's
    own tilt rate (from the out-of-plane velocities), its transpose going back as z forces."""
    model = pulled_bar("shell", ihq=1, kick=0.01).finalize("cpu")
    _, s = run_sampled(model, 1e9, every=500, max_cycles=5000)
    assert np.abs(s.x.numpy()[:, 2]).max() < 0.01
