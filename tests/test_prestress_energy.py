"""Energy balance of prestressed elements (conservation law: kinetic + internal = external work).

A bar held at x = 0 and pulled at x = L by a constant end force oscillates between 0 and twice
its static strain: every element is in tension all the time while its volume (hexes) or area
(shells) oscillates. The internal energy increment sigma : de V must use the volume of the
configuration de was computed on (the mid-step one); with the end-of-step volume each cycle
adds sigma : de dV/2, always positive here: session 6 found the truck's tyres (6% hoop
prestress) "gaining" 12 J of internal energy over 1.5 s that way, and this bar 3-30%.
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


def pulled_bar(family: str, ihq: int = 4, kick: float = 0.0):
    """``kick``: random initial z velocities [mm/ms] of the free nodes (seeds out-of-plane modes)."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, RHO, E, NU)
    b.add_hourglass(1, ihq, 0.1)
    if family == "hex":
        b.add_section_solid(1)
        b.add_part(1, 1, 1, hgid=1)
        nids, xyz, _ = add_hex_block(b, 1, 8, 2, 2, (L, W, W))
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
    for k in (1, 2) if family == "hex" else (1,):
        share *= np.where(np.isclose(xyz[:, k], 0.0) | np.isclose(xyz[:, k], W), 0.5, 1.0)
    share = share[end] / share[end].sum()
    for nid, f in zip(nids[end], share):
        b.add_nodal_load([nid], 1, 1, SIGMA * area * f)
    if kick:
        rng = np.random.default_rng(1)
        for nid in nids[~np.isclose(xyz[:, 0], 0.0)]:
            b.set_initial_velocity([nid], (0.0, 0.0, kick * rng.standard_normal()))
    return b


@pytest.mark.parametrize("family", ["hex", "shell"])
def test_prestressed_bar_keeps_its_energy_balance(family):
    """A constant end force (step load) on an elastic bar, 5000 cycles (~170 axial periods):
    kinetic + internal (+ hourglass) energy minus the force's work drifts by less than 0.1% of
    that work (measured: hex 0.05%, shell 0.001%; with the end-of-step volume 0.34% and 4.7%).
    The balance starts off by ~1% of the work (the step load's first half step, a constant
    offset: bounded at 2%). The bar really oscillates: the work swings between ~0 and 2 F u_static."""
    model = pulled_bar(family).finalize("cpu")
    snaps = []
    run_sampled(model, 1e9, every=50, max_cycles=5000, sample=lambda st, t: snaps.append(energy_snapshot(model, st)))
    work = np.array([sn.external_work for sn in snaps])
    err = np.array([sn.kinetic + sn.internal + sn.hourglass - sn.external_work for sn in snaps])
    static = SIGMA ** 2 / E * (L * W * (W if family == "hex" else 1.0))  # F u_static = sigma^2 V / E
    assert work.max() > 1.5 * static and work.min() < 0.5 * work.max()  # peaks at 2 F u_static
    assert abs(err[0]) < 0.02 * work.max()
    assert np.abs(err - err[0]).max() < 1e-3 * work.max(), np.abs(err - err[0]).max() / work.max()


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
