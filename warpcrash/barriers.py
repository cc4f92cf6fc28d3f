"""Rigid barriers as shell parts, for use with the penalty contacts (nodes to surface, single
surface): the road (a ground plane), a planar wall, a cylinder (bollard) and an extruded profile
(curb, speed bump). A barrier is a *MAT_RIGID part held in all six degrees of freedom (CMO 1,
CON1 7, CON2 7, as LS-DYNA models a bollard): it never moves, its elements set no time step
limit, and its force history is the master side of that contact in rcforc. The same shapes exist as analytic walls
(ModelBuilder.add_rigid_wall / _cylinder / _prism); a barrier part is the choice when the
vehicle's shells and solids must hit it with their thickness and with segment contact.

Each function adds nodes, one part (its section and an elastic steel material) and shells with
ids above those in use, and returns the barrier's node ids.
"""
from __future__ import annotations

import numpy as np

from .builder import ModelBuilder
from .errors import InputError
from .mesh import quad_grid

STEEL = dict(ro=7.85e-6, e=210.0, pr=0.3)


def _next_ids(b: ModelBuilder) -> tuple[int, int]:
    nmax = max((int(a.max()) for a in b._node_ids if len(a)), default=0)
    emax = max([0] + [int(a.max()) for a in b._sh_ids if len(a)] + [int(a.max()) for a in b._hex_ids if len(a)])
    return nmax + 1, emax + 1


def _add_fixed_part(b: ModelBuilder, pid: int, coords: np.ndarray, quads: np.ndarray, thickness: float,
                    title: str) -> np.ndarray:
    if pid in b.parts:
        raise InputError(f"*PART {pid}: id used twice (barrier '{title}')")
    n0, e0 = _next_ids(b)
    mid = max(list(b.materials) + [0]) + 1
    sid = max(list(b.sections) + [0]) + 1
    b.add_material_rigid(mid, STEEL["ro"], STEEL["e"], STEEL["pr"], cmo=1, con1=7, con2=7)
    b.add_section_shell(sid, thickness, nip=1)
    b.add_part(pid, sid, mid, title=title)
    nids = np.arange(n0, n0 + len(coords))
    b.add_nodes(nids, coords)
    b.add_shells(np.arange(e0, e0 + len(quads)), pid, nids[quads])
    return nids


def ground_plane(b: ModelBuilder, pid: int, corner, size_u, size_v, element_size: float,
                 u=(1.0, 0.0, 0.0), v=(0.0, 1.0, 0.0), thickness: float = 1.0) -> np.ndarray:
    """A rigid rectangle from ``corner`` along ``u`` (``size_u`` mm) and ``v`` (``size_v`` mm); its
    contact side is either (shell segments are two-sided). Also a planar rigid wall (stand it up)."""
    u, v = (np.asarray(a, np.float64) / np.linalg.norm(a) for a in (u, v))
    nu = max(1, int(round(size_u / element_size)))
    nv = max(1, int(round(size_v / element_size)))
    coords, quads = quad_grid(corner, size_u * u, size_v * v, nu, nv)
    return _add_fixed_part(b, pid, coords, quads, thickness, "rigid plane")


def cylinder(b: ModelBuilder, pid: int, base, axis, radius: float, length: float, element_size: float,
             thickness: float = 1.0) -> np.ndarray:
    """A rigid cylinder mantle (a bollard) from ``base`` along ``axis`` over ``length``, closed by a
    flat top cap of quads and triangles."""
    a = np.asarray(axis, np.float64)
    a = a / np.linalg.norm(a)
    e1 = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    nc = max(8, int(round(2.0 * np.pi * radius / element_size)))
    nl = max(1, int(round(length / element_size)))
    ang = 2.0 * np.pi * np.arange(nc) / nc
    ring = radius * (np.cos(ang)[:, None] * e1 + np.sin(ang)[:, None] * e2)
    zs = np.linspace(0.0, length, nl + 1)
    coords = (np.asarray(base, np.float64) + zs[:, None, None] * a + ring[None]).reshape(-1, 3)
    ids = np.arange(len(coords)).reshape(nl + 1, nc)
    quads = [[ids[k, j], ids[k, (j + 1) % nc], ids[k + 1, (j + 1) % nc], ids[k + 1, j]] for k in range(nl) for j in range(nc)]
    # top cap: a fan of triangles around the centre (n3 = n4)
    c = len(coords)
    coords = np.vstack([coords, np.asarray(base, np.float64) + length * a])
    quads += [[ids[nl, j], ids[nl, (j + 1) % nc], c, c] for j in range(nc)]
    return _add_fixed_part(b, pid, coords, np.asarray(quads), thickness, "rigid cylinder")


def extruded_profile(b: ModelBuilder, pid: int, base, axis, e1, profile, length: float, element_size: float,
                     thickness: float = 1.0) -> np.ndarray:
    """A rigid surface swept from the polyline ``profile`` [(u, v), ...] (mm, u along ``e1``, v along
    ``axis`` x ``e1``, through ``base``) along ``axis`` over ``length``: a curb or speed bump
    (an open polyline is fine: the road side need not be closed)."""
    a = np.asarray(axis, np.float64)
    a = a / np.linalg.norm(a)
    u = np.asarray(e1, np.float64)
    u = u - np.dot(u, a) * a
    u /= np.linalg.norm(u)
    w = np.cross(a, u)
    P = np.asarray(profile, np.float64).reshape(-1, 2)
    if len(P) < 2:
        raise InputError(f"*PART {pid}: an extruded profile needs at least 2 points")
    pts = [P[0]]
    for k in range(len(P) - 1):  # resample every profile edge at the element size
        seg = P[k + 1] - P[k]
        m = max(1, int(round(np.linalg.norm(seg) / element_size)))
        pts += [P[k] + seg * (i / m) for i in range(1, m + 1)]
    pts = np.asarray(pts)
    nl = max(1, int(round(length / element_size)))
    zs = np.linspace(0.0, length, nl + 1)
    sec = np.asarray(base, np.float64) + pts[:, :1] * u + pts[:, 1:2] * w
    coords = (sec[None] + zs[:, None, None] * a).reshape(-1, 3)
    n = len(pts)
    ids = np.arange(len(coords)).reshape(nl + 1, n)
    quads = np.array([[ids[k, j], ids[k, j + 1], ids[k + 1, j + 1], ids[k + 1, j]] for k in range(nl) for j in range(n - 1)])
    return _add_fixed_part(b, pid, coords, quads, thickness, "rigid extruded profile")
