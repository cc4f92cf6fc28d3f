"""One truck wheel standing on the road: the truck's pressurised tyre (``tyre_mesh``, the same
mesh as in the truck) on a rigid rim that carries a quarter-vehicle mass and may move only
vertically (*MAT_RIGID CMO 1, CON1 4, CON2 7), gravity, the rigid road as a stonewall.

A 5 s CPU reproduction of the truck's open energy problem (docs/TRUCK.md): without the tyre
damping (``damping=0``) and the default 1500 kg, total - external work grows exponentially from
the start (session 4: 0.1, 0.5, 2.4, 30, 250 J at 0.1, 0.3, 0.6, 0.8, 0.9 s; +35 kJ by 1.5 s;
session 5, same command: 0.16, 0.5, 1.5, 2.5, 3.1, 12 J at 0.1, 0.3, 0.6, 0.8, 0.9, 1.5 s, a
doubling every ~0.3 s, the same with the session-4 code, so the earlier figures came from another
setting; an in-plane frame on the diagonals' bisector instead of side 1-2 changed nothing). The same
happens with quads (slower), with road friction 0, with a penalty contact road instead of the
stonewall, with 1 instead of 2 points through the thickness and at a 4x smaller time step; it
does not happen without pressure, without the road (free wheel), and is slow with the rim held
fixed (16 J by 1.5 s) or with a 10x stiffer tyre (4 J); a total-strain (St. Venant-Kirchhoff)
membrane instead of the hypoelastic one slowed it 5x without removing it. With the truck's tyre
damping (beta = 16 us, 5% of critical at 1 kHz) the balance holds to 0.1 J over 1.5 s.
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
