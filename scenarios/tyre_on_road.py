"""One truck wheel standing on the road: the truck's pressurised tyre (``tyre_mesh``, the same
mesh as in the truck) on a rigid rim that carries a quarter-vehicle mass and may move only
vertically (*MAT_RIGID CMO 1, CON1 4, CON2 7), gravity, the rigid road as a stonewall.

Without the tyre damping (``damping=0``) the energy balance holds to 0.002 J over 1.5 s while the
wheel bounces (tests/test_truck.py). Sessions 4-5 saw total - external work grow here (12 J by
1.5 s) and took it for the tyre gaining energy; it was the shell's internal energy integrated on
the end-of-step area instead of the mid-step one (docs/TRUCK.md). The damping (beta = 16 us,
5% of critical at 1 kHz) is the rubber's hysteresis.
Environment: WARPCRASH_WHEEL_MASS [kg].

Run: ``warpcrash run scenarios/tyre_on_road.py``.
"""
from __future__ import annotations

import math
import os

import numpy as np

from warpcrash import ModelBuilder
from warpcrash.vehicles.truck import (GRAVITY, PRESSURE_RAMP, RIM_RATIO, THICKNESS, TYRE, TYRE_DAMPING_BETA, TYRE_PRESSURE,
                                      TYRE_WIDTH, tyre_mesh)

MASS = float(os.environ.get("WARPCRASH_WHEEL_MASS", "1500"))  # quarter of a 6 t axle [kg]
END_TIME = 1500.0  # ms


def build(mass: float = MASS, diameter: float = 926.0, width: float = TYRE_WIDTH, h: float = 150.0,
          end_time: float = END_TIME, rigid_rim: bool = True, nip: int = 2,
          damping: float = TYRE_DAMPING_BETA) -> ModelBuilder:
    """``damping``: the tyre's Rayleigh beta [ms] (the truck's; 0 shows the growth).
    ``rigid_rim`` False: the rim an elastic steel band of the same mass (its nodes held in x
    and y), to tell the rigid-body coupling from the tyre's own behaviour."""
    R = 0.5 * diameter
    b = ModelBuilder()
    if rigid_rim:
        b.add_material_rigid(1, 7.85e-6, cmo=1, con1=4, con2=7)
    else:
        band = 2.0 * math.pi * RIM_RATIO * R * width * 5.0  # volume of the 5 mm band [mm^3]
        b.add_material_elastic(1, mass / band, 210.0, 0.3)
    b.add_material_elastic(2, TYRE["ro"], TYRE["e"], TYRE["pr"])
    b.add_section_shell(1, 5.0, nip=2)
    b.add_section_shell(2, THICKNESS["tyre"], nip=int(nip))
    b.add_part(1, 1, 1, title="rim")
    b.add_part(2, 2, 2, title="tyre")
    n_around = max(12, int(round(2.0 * math.pi * R / h / 2.0)) * 2)
    rim_c, rim_q, tc, tri = tyre_mesh((0.0, 0.0, R), R, RIM_RATIO * R, width, n_around, max(2, int(round(width / h))))
    nid = np.arange(1, len(tc) + 1)
    b.add_nodes(nid, tc)  # the rim's first and last rings are the tyre's (the beads)
    mid = len(tc) + 1 + np.arange(len(rim_c) - 2 * n_around)
    b.add_nodes(mid, rim_c[n_around:-n_around])
    rim = np.concatenate([nid[:n_around], mid, nid[-n_around:]])
    b.add_shells(np.arange(1, len(rim_q) + 1), 1, rim[rim_q])
    if rigid_rim:
        b.set_rigid_part_mass(1, mass)
    else:
        b.add_spc(rim, True, True, False, False, False, False)
    te = 1000 + np.arange(len(tri))
    b.add_shells(te, 2, nid[tri])
    if damping > 0.0:
        b.add_damping_part_stiffness(2, damping)
    tr = np.linspace(0.0, PRESSURE_RAMP, 9)
    b.add_curve(9, list(tr) + [1e9], list(0.5 - 0.5 * np.cos(np.pi * tr / PRESSURE_RAMP)) + [1.0])
    b.add_shell_pressure(shells=te, lcid=9, scale=TYRE_PRESSURE)
    b.set_gravity(0.0, 0.0, -GRAVITY)
    b.add_rigid_wall(1, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), friction=0.3)
    b.controls.end_time = end_time
    b.controls.glstat_dt = 5.0
    return b
