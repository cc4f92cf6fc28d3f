"""Seed test 4.2, linear track (CEN/TR 16303): the default truck at 100 km/h for 1.5 s on the rigid
road with friction 0.3, gravity on. The vehicle should travel 41.7 m straight, keep its speed and
stay within its suspension stoppers. Measurement points as in scenarios/idle.py.

Status (coarse mesh, no self contact): meets the issue's limits (tests/test_truck.py runs the full
1.5 s: travel, lateral drift of the frame, cab and axle points, speed loss, stoppers); see
docs/TRUCK.md, Findings, for the tyre facets and the bumper brace that made it so.
Fine mesh (WARPCRASH_TRUCK_H=18, self contact, 178 s on an H100, session 18; 124 s in session 19): travel
41.58 m, speed loss 0.3%, stoppers untouched, energy ratio 1.0000, but a lateral drift of 96-204 mm (the cab
201 mm; limit 100): the free steering's response to the default vehicle's lateral CG offset (docs/TRUCK.md,
Session 18).
Run: ``warpcrash run scenarios/linear_track.py``.
"""
from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import idle  # noqa: E402  (the idle scenario's truck, gravity and road)

from warpcrash import ModelBuilder
from warpcrash.vehicles.truck import set_travel

VELKMH = 100.0
END_TIME = 1500.0  # ms


def build(params=None, h: float = idle.H, end_time: float = END_TIME, self_contact: bool = True,
          dt2ms: float = 0.0) -> ModelBuilder:
    T = idle.truck(dict(params or {}, VELKMH=VELKMH), h, self_contact, dt2ms)
    set_travel(T)
    b = T.builder
    b.controls.end_time = end_time
    b.controls.glstat_dt = 5.0
    return b
