"""Structured mesh generators (host, numpy) for scenarios, tests and benchmarks."""
from __future__ import annotations

import numpy as np


def hex_block(nx: int, ny: int, nz: int, size=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0)):
    """Box of nx*ny*nz hexahedra: (coords (n, 3), connectivity (e, 8) as 0-based node indices in
    LS-DYNA order, node grid index (n, 3))."""
    lx, ly, lz = size
    gx = np.linspace(0.0, lx, nx + 1) + origin[0]
    gy = np.linspace(0.0, ly, ny + 1) + origin[1]
    gz = np.linspace(0.0, lz, nz + 1) + origin[2]
    X, Y, Z = np.meshgrid(gx, gy, gz, indexing="ij")
    coords = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    I, J, K = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), np.arange(nz + 1), indexing="ij")
    grid = np.stack([I.ravel(), J.ravel(), K.ravel()], axis=1)

    def nid(i, j, k):
        return (i * (ny + 1) + j) * (nz + 1) + k

    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    i, j, k = i.ravel(), j.ravel(), k.ravel()
    conn = np.stack(
        [nid(i, j, k), nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k),
         nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1), nid(i, j + 1, k + 1)],
        axis=1,
    )
    return coords, conn, grid


def add_hex_block(builder, pid: int, nx: int, ny: int, nz: int, size, origin=(0.0, 0.0, 0.0),
                  first_node: int = 1, first_element: int = 1):
    """Add a hex block to a ModelBuilder; returns (node ids, coords, grid index)."""
    coords, conn, grid = hex_block(nx, ny, nz, size, origin)
    nids = np.arange(first_node, first_node + len(coords))
    builder.add_nodes(nids, coords)
    builder.add_solids(np.arange(first_element, first_element + len(conn)), pid, nids[conn])
    return nids, coords, grid


def hex_sphere(radius: float, n: int, center=(0.0, 0.0, 0.0)):
    """Solid sphere of n^3 hexahedra: the cube [-1, 1]^3 mapped onto the ball (x' = x sqrt(1 -
    y^2/2 - z^2/2 + y^2 z^2/3) and cyclic), so the cube's faces land on the sphere. Returns
    (coords (m, 3), connectivity (n^3, 8), 0-based, LS-DYNA order)."""
    coords, conn, _ = hex_block(n, n, n, (2.0, 2.0, 2.0), (-1.0, -1.0, -1.0))
    x, y, z = coords.T
    x2, y2, z2 = x * x, y * y, z * z
    mapped = np.stack([x * np.sqrt(1 - y2 / 2 - z2 / 2 + y2 * z2 / 3),
                       y * np.sqrt(1 - z2 / 2 - x2 / 2 + z2 * x2 / 3),
                       z * np.sqrt(1 - x2 / 2 - y2 / 2 + x2 * y2 / 3)], axis=1)
    return mapped * radius + np.asarray(center, np.float64), conn


def quad_grid(p0, du, dv, nu: int, nv: int):
    """Structured quad patch p0 + i/nu du + j/nv dv: (coords ((nu+1)(nv+1), 3), quads (nu nv, 4))."""
    p0, du, dv = (np.asarray(a, np.float64) for a in (p0, du, dv))
    i, j = np.meshgrid(np.arange(nu + 1), np.arange(nv + 1), indexing="ij")
    coords = p0 + (i.reshape(-1, 1) / nu) * du + (j.reshape(-1, 1) / nv) * dv
    ids = np.arange((nu + 1) * (nv + 1)).reshape(nu + 1, nv + 1)
    quads = np.stack([ids[:-1, :-1].ravel(), ids[1:, :-1].ravel(), ids[1:, 1:].ravel(), ids[:-1, 1:].ravel()], 1)
    return coords, quads


def shell_sphere(radius: float, n: int, center=(0.0, 0.0, 0.0)):
    """Closed quad surface of a sphere: each cube face split n x n and projected (equal-angle) onto
    the sphere; shared edge nodes merged; quads ordered so the normal (n1..n4 right-hand rule)
    points outward. Returns (coords (m, 3), quads (6 n^2, 4), 0-based)."""
    a = np.tan(np.linspace(-np.pi / 4, np.pi / 4, n + 1))
    U, V = np.meshgrid(a, a, indexing="ij")
    one = np.ones_like(U)
    faces = [np.stack([one, U, V], -1), np.stack([-one, V, U], -1), np.stack([V, one, U], -1),
             np.stack([U, -one, V], -1), np.stack([U, V, one], -1), np.stack([V, U, -one], -1)]
    pts, quads = [], []
    for F in faces:
        P = F / np.linalg.norm(F, axis=-1, keepdims=True)
        base = sum(len(p) for p in pts)
        pts.append(P.reshape(-1, 3))
        ids = base + np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
        q = np.stack([ids[:-1, :-1].ravel(), ids[1:, :-1].ravel(), ids[1:, 1:].ravel(), ids[:-1, 1:].ravel()], 1)
        quads.append(q)
    P = np.concatenate(pts)
    Q = np.concatenate(quads)
    key = np.round(P * 1e9).astype(np.int64)
    uniq, inv = np.unique(key, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    coords = np.zeros((len(uniq), 3))
    coords[inv] = P
    Q = inv[Q]
    X = coords[Q]
    nrm = np.cross(X[:, 2] - X[:, 0], X[:, 3] - X[:, 1])
    flip = np.einsum("ij,ij->i", nrm, X.mean(axis=1)) < 0.0
    Q[flip] = Q[flip][:, ::-1]
    return coords * radius + np.asarray(center, np.float64), Q


def cylinder_surface(radius: float, length: float, n_around: int, n_along: int, base=(0.0, 0.0, 0.0),
                     axis=(0.0, 0.0, 1.0)):
    """Open cylinder mantle of quads from ``base`` along ``axis``: (coords, quads 0-based, normals
    outward)."""
    a = np.asarray(axis, np.float64)
    a = a / np.linalg.norm(a)
    e1 = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    ang = 2.0 * np.pi * np.arange(n_around) / n_around
    ring = radius * (np.cos(ang)[:, None] * e1 + np.sin(ang)[:, None] * e2)
    zs = np.linspace(0.0, length, n_along + 1)
    coords = (np.asarray(base, np.float64) + zs[:, None, None] * a + ring[None]).reshape(-1, 3)
    ids = np.arange(len(coords)).reshape(n_along + 1, n_around)
    j2 = (np.arange(n_around) + 1) % n_around
    quads = np.stack([ids[:-1, :].ravel(), ids[:-1, j2].ravel(), ids[1:, j2].ravel(), ids[1:, :].ravel()], 1)
    return coords, quads
