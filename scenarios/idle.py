"""Seed test 4.1, vehicle in idle (CEN/TR 16303): the default truck under gravity only for 1.5 s,
standing on the rigid road (friction 0.3). Measurement points (seed fig. 39): the flatbed's lead
edge and the flatbed above the rear axle, written to nodout; energies to glstat.

Status (coarse mesh, no self contact): energy ratio 0.994-1.000 over 1.5 s; the flatbed points sink
17-37 mm in a weakly damped ~1 Hz pitch (docs/TRUCK.md, Findings; tests/test_truck.py runs the 1.5 s mass-scaled, with `dt2ms`).
Fine mesh (WARPCRASH_TRUCK_H=18, self contact, 1.5 s in 176 s on an H100, session 18; 118 s in session 19): energy
ratio 0.9975-1.0000, sliding energy under 40 J, the flatbed points sink 31.1 and 17.1-17.3 mm (docs/TRUCK.md).
Run: ``warpcrash run scenarios/idle.py`` (coarse mesh; ``H`` sets the element size).
"""
from __future__ import annotations

import os

from warpcrash import ModelBuilder
from warpcrash.vehicles.truck import GRAVITY, apply_preload, build_truck, preset, set_travel

H = float(os.environ.get("WARPCRASH_TRUCK_H", "150"))
END_TIME = 1500.0  # ms


def road(b: ModelBuilder, friction: float = 0.3) -> None:
    """The rigid road: a stonewall at z = 0 for every node."""
    b.add_rigid_wall(1, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), friction=friction)


def truck(params=None, h: float = H, self_contact: bool = True, dt2ms: float = 0.0):
    """The truck on the road under gravity, its springs preloaded for the static wheel loads of
    the model as it will run: with DT2MS (*CONTROL_TIMESTEP) set here, of the mass-scaled model
    (set after the preload, the added mass's weight would sink the soft rear springs: docs/TRUCK.md)."""
    T = build_truck(params, h=h, self_contact=self_contact)
    b = T.builder
    b.controls.dt2ms = dt2ms
    b.set_gravity(0.0, 0.0, -GRAVITY)
    road(b)
    apply_preload(T)
    return T


def n2a_rolling(velkmh: float, params=None, h: float = H, self_contact: bool = True):
    """The N2A preset (the seed's bollard vehicle, 7500 kg) on the road under gravity, every node
    travelling at ``velkmh`` along -x and the wheels rolling (the crash tests' vehicle)."""
    T = truck(preset("n2a_bollard", h=h, VELKMH=velkmh, **(params or {})), h, self_contact)
    set_travel(T)
    return T


def barrier_contact(T, pid: int, friction: float = 0.3) -> int:
    """A nodes-to-surface contact of every vehicle node against the rigid barrier part ``pid``, so
    that the rigid parts (engine, cargo, axles) meet it too (analytic walls skip rigid-body nodes)."""
    b = T.builder
    return b.add_contact(max([c["cid"] for c in b.contacts] + [0]) + 1, "nodes_to_surface", slave_nodes=T.node_ids,
                         master_parts=[pid], friction=friction)


def build(params=None, h: float = H, end_time: float = END_TIME, self_contact: bool = True,
          dt2ms: float = 0.0) -> ModelBuilder:
    T = truck(params, h, self_contact, dt2ms)
    b = T.builder
    b.controls.end_time = end_time
    b.controls.glstat_dt = 5.0
    return b
