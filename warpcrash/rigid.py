"""Host-side assembly of rigid bodies (numpy): which nodes move with which body, and each body's
mass, centre and inertia tensor.

Sources, LS-DYNA style:
- *MAT_RIGID parts, merged by *CONSTRAINED_RIGID_BODIES (PIDM, PIDS); mass and inertia are
  integrated over their elements (hexahedra 2x2x2 Gauss points, shells 2x2 points plus the
  thickness term t^2/12 m (1 - n n), beams 2 points along the axis);
- *CONSTRAINED_NODAL_RIGID_BODY: a node set moving as one body (point masses of its nodes);
- *CONSTRAINED_EXTRA_NODES: nodes attached to a rigid part's body;
- masses not from rigid elements at body nodes (*ELEMENT_MASS, shares of deformable elements
  attached to the body) are added as point masses, as LS-DYNA adds them to the body.
Initial velocities of a body are the least-squares rigid fit (v, omega) of its nodes' ones.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InputError

CHUNK = 256  # nodes per gather chunk (one block of kernels.rigid_body.RB_BLOCK threads each)
G2 = np.array([-1.0, 1.0]) / np.sqrt(3.0)


@dataclass
class RigidBodies:
    """Host arrays of the bodies of one model (see module docstring)."""

    labels: list  # per body: "part 3", "part 3+7", "nodal rigid body 2"
    first_part: np.ndarray  # part index the body's KE is reported under (matsum), or -1
    mass: np.ndarray
    com: np.ndarray  # (nb, 3)
    inertia: np.ndarray  # (nb, 3, 3) about the centre, world = body frame at t = 0
    con: np.ndarray  # constraint bits: 0-2 translation, 3-5 rotation (global)
    node_body: np.ndarray  # (nn,) body index or -1
    pm_curve: np.ndarray  # (nb, 6) prescribed velocity curve index per dof (x y z rx ry rz) or -1
    pm_scale: np.ndarray  # (nb, 6)
    pm_vad: np.ndarray  # (nb, 6) 0: the curve is the velocity, 1: the acceleration
    v0: np.ndarray  # (nb, 3)
    omega0: np.ndarray  # (nb, 3)
    chunk_body: np.ndarray
    chunk_start: np.ndarray
    chunk_count: np.ndarray
    chunk_nodes: np.ndarray
    body_chunk_start: np.ndarray
    body_chunk_count: np.ndarray
    density_scale: dict = None  # rigid part id -> density factor of its target mass (set_rigid_part_mass)
    load_curve: np.ndarray = None  # (nb, 6) *LOAD_RIGID_BODY curve index per dof (fx fy fz mx my mz) or -1
    load_scale: np.ndarray = None  # (nb, 6)

    @property
    def count(self) -> int:
        return len(self.mass)


def _con_bits(con1: int, con2: int) -> int:
    table = {0: 0, 1: 1, 2: 2, 3: 4, 4: 3, 5: 6, 6: 5, 7: 7}
    return table[int(con1)] | (table[int(con2)] << 3)


def _accumulate(m, c, I, w, pts):
    """Point masses w at pts: mass, first moment, second moment sum w r r^T."""
    m += w.sum()
    c += (w[:, None] * pts).sum(axis=0)
    I += np.einsum("i,ij,ik->jk", w, pts, pts)
    return m, c, I


def build(b, node_ids, xyz, node_mass, v0, part_ids, part_index, hex_nodes, hex_part, sh_nodes, sh_part, sh_t,
          bm_nodes, bm_part, part_area, node_index, curve_index, motions) -> RigidBodies | None:
    """Bodies of builder ``b`` (ModelBuilder) from its finalized element tables; None if none.
    motions: the prescribed motions (pid, dof, curve id, scale, vad) as finalize resolved them
    (vad 0 a velocity, 1 an acceleration; a displacement, VAD 2, came as its slope curve, vad 0)."""
    nn = len(node_ids)
    rigid_parts = [int(p) for p in part_ids if b.materials[b.parts[int(p)].mid].law == 20]
    if not rigid_parts and not b.nodal_rigid_bodies:
        if b.extra_nodes:
            raise InputError(f"*CONSTRAINED_EXTRA_NODES: part {b.extra_nodes[0][0]} is not a *MAT_RIGID part")
        return None
    # merge rigid parts (union-find on *CONSTRAINED_RIGID_BODIES)
    parent = {p: p for p in rigid_parts}

    def find(p):
        while parent[p] != p:
            parent[p] = parent[parent[p]]
            p = parent[p]
        return p

    for pm, ps in b.rigid_merges:
        for p in (pm, ps):
            if p not in parent:
                raise InputError(f"*CONSTRAINED_RIGID_BODIES: part {p} is not a *MAT_RIGID part")
        parent[find(ps)] = find(pm)
    roots = sorted({find(p) for p in rigid_parts})
    body_of_part = {p: roots.index(find(p)) for p in rigid_parts}
    nbody = len(roots) + len(b.nodal_rigid_bodies)
    labels = [f"part {r}" + "".join(f"+{p}" for p in rigid_parts if find(p) == r and p != r) for r in roots]
    labels += [f"*CONSTRAINED_NODAL_RIGID_BODY {pid}" for pid, _ in b.nodal_rigid_bodies]
    first_part = np.array([part_index[r] for r in roots] + [-1] * len(b.nodal_rigid_bodies), np.int64)
    pidx_body = np.full(len(part_ids), -1, np.int64)
    for p, bi in body_of_part.items():
        pidx_body[part_index[p]] = bi

    node_body = np.full(nn, -1, np.int64)
    rigid_elem_mass = np.zeros(nn)  # lumped masses of rigid elements (the rest is added as points)
    m = np.zeros(nbody)
    c1 = np.zeros((nbody, 3))
    S = np.zeros((nbody, 3, 3))  # sum m r r^T
    Ipar = np.zeros((nbody, 3, 3))  # extra inertia about each element's own points (shell thickness)
    # the same per part (summed into the bodies after, a *PART_INERTIA card replacing its part's)
    npart = len(part_ids)
    mp, c1p, Sp, Ipp = np.zeros(npart), np.zeros((npart, 3)), np.zeros((npart, 3, 3)), np.zeros((npart, 3, 3))

    def claim(nodes, bi, what):
        prev = node_body[nodes]
        clash = (prev >= 0) & (prev != bi)
        if clash.any():
            i = nodes[np.argmax(clash)]
            raise InputError(f"{what}: node {int(node_ids[i])} already belongs to rigid body '{labels[prev[np.argmax(clash)]]}'")
        node_body[nodes] = bi

    def rho_nominal(pi):
        return b.materials[b.parts[int(part_ids[pi])].mid].params["ro"]

    # rigid shells: their 2x2 points, unit-density weights and normals, once for the volumes and the bodies
    rs = np.nonzero(pidx_body[sh_part] >= 0)[0] if len(sh_nodes) else np.zeros(0, np.int64)
    rs_pts, rs_w1, rs_nrm = _shell_points(xyz[sh_nodes[rs]].reshape(-1, 4, 3), sh_t[rs], np.ones(len(rs)))

    # target part masses (density scaled): the part's volume first
    rho_scale = {}
    if b.rigid_mass_targets:
        vol = np.zeros(len(part_ids))
        for e in range(len(hex_nodes)):
            if pidx_body[hex_part[e]] >= 0:
                vol[hex_part[e]] += sum(w for _, w in _hex_points(xyz[hex_nodes[e]], 1.0))
        np.add.at(vol, sh_part[rs], rs_w1.sum(axis=1))
        for e in range(len(bm_nodes)):
            if pidx_body[bm_part[e]] >= 0:
                vol[bm_part[e]] += part_area[bm_part[e]] * np.linalg.norm(xyz[bm_nodes[e, 1]] - xyz[bm_nodes[e, 0]])
        for p, target in b.rigid_mass_targets.items():
            if p not in body_of_part:
                raise InputError(f"*PART {p}: a target mass needs a *MAT_RIGID part")
            pi = part_index[p]
            if vol[pi] <= 0.0:
                raise InputError(f"*PART {p}: no elements to carry the target mass")
            rho_scale[pi] = target / (vol[pi] * rho_nominal(pi))

    def rho_of(pi):
        return rho_nominal(pi) * rho_scale.get(int(pi), 1.0)

    # hexahedra: 2x2x2 Gauss points of the trilinear map
    for e in np.nonzero(pidx_body[hex_part] >= 0)[0] if len(hex_nodes) else []:
        bi, pi = pidx_body[hex_part[e]], hex_part[e]
        claim(hex_nodes[e], bi, f"*MAT_RIGID part {int(part_ids[hex_part[e]])}")
        pw = _hex_points(xyz[hex_nodes[e]], rho_of(hex_part[e]))
        w = np.array([q for _, q in pw])
        mp[pi], c1p[pi], Sp[pi] = _accumulate(mp[pi], c1p[pi], Sp[pi], w, np.array([p for p, _ in pw]))
        rigid_elem_mass[hex_nodes[e]] += w.sum() / 8.0 / rho_scale.get(int(hex_part[e]), 1.0)
    # shells: 2x2 points of the bilinear surface, thickness term
    # (all shells of a rigid part at once)
    for pi in np.unique(sh_part[rs]):
        sel = sh_part[rs] == pi
        es = rs[sel]
        bi = pidx_body[pi]
        conn = sh_nodes[es]
        claim(np.unique(conn), bi, f"*MAT_RIGID part {int(part_ids[pi])}")
        t = sh_t[es]
        pts, w, nrm = rs_pts[sel], rs_w1[sel] * rho_of(pi), rs_nrm[sel]
        mp[pi], c1p[pi], Sp[pi] = _accumulate(mp[pi], c1p[pi], Sp[pi], w.reshape(-1), pts.reshape(-1, 3))
        wt = (w * (t * t / 12.0)[:, None]).reshape(-1)
        nn_ = nrm.reshape(-1, 3)
        Ipp[pi] += wt.sum() * np.eye(3) - np.einsum("k,ki,kj->ij", wt, nn_, nn_)
        # the element's mass over its distinct nodes (a triangle's repeated node counts once)
        first = np.ones(conn.shape, bool)
        for k in range(1, 4):
            first[:, k] = np.all(conn[:, :k] != conn[:, k:k + 1], axis=1)
        share = w.sum(axis=1) / first.sum(axis=1) / rho_scale.get(int(pi), 1.0)
        np.add.at(rigid_elem_mass, conn[first], np.broadcast_to(share[:, None], conn.shape)[first])
    # beams: 2 points along the axis
    for e in np.nonzero(pidx_body[bm_part] >= 0)[0] if len(bm_nodes) else []:
        bi, pi = pidx_body[bm_part[e]], bm_part[e]
        P = xyz[bm_nodes[e]]
        claim(bm_nodes[e], bi, f"*MAT_RIGID part {int(part_ids[bm_part[e]])}")
        mass = rho_of(bm_part[e]) * part_area[bm_part[e]] * np.linalg.norm(P[1] - P[0])
        pts = np.array([P[0] * (1 - s) + P[1] * s for s in (0.5 + 0.5 * G2)])
        mp[pi], c1p[pi], Sp[pi] = _accumulate(mp[pi], c1p[pi], Sp[pi], np.full(2, mass / 2.0), pts)
        rigid_elem_mass[bm_nodes[e]] += mass / 2.0 / rho_scale.get(int(bm_part[e]), 1.0)
    # the parts into their bodies; a *PART_INERTIA card's mass TM, centre and inertia tensor (about
    # the centre) replace its part's elements' (second moment S = (tr I / 2) E - I + TM c c^T), so
    # in a merged body (*CONSTRAINED_RIGID_BODIES) the card is that part's share
    for pid, pi_ in b.part_inertia.items():
        if pid not in body_of_part:
            raise InputError(f"*PART_INERTIA {pid}: part {pid} is not a *MAT_RIGID part")
        pi = part_index[pid]
        c = xyz[node_index([pi_["node"]], f"*PART_INERTIA {pid} NODEID")[0]] if pi_["node"] else np.asarray(pi_["center"], float)
        I = np.asarray(pi_["inertia"], float)
        mp[pi], c1p[pi] = pi_["mass"], pi_["mass"] * c
        Sp[pi], Ipp[pi] = 0.5 * np.trace(I) * np.eye(3) - I + pi_["mass"] * np.outer(c, c), 0.0
    for pi in np.nonzero(pidx_body >= 0)[0]:
        bi = pidx_body[pi]
        m[bi] += mp[pi]
        c1[bi] += c1p[pi]
        S[bi] += Sp[pi]
        Ipar[bi] += Ipp[pi]
    # extra nodes and nodal rigid bodies
    for pid, nodes in b.extra_nodes:
        if pid not in body_of_part:
            raise InputError(f"*CONSTRAINED_EXTRA_NODES: part {pid} is not a *MAT_RIGID part")
        claim(node_index(nodes, f"*CONSTRAINED_EXTRA_NODES (part {pid})"), body_of_part[pid], f"*CONSTRAINED_EXTRA_NODES (part {pid})")
    for k, (pid, nodes) in enumerate(b.nodal_rigid_bodies):
        idx = node_index(nodes, f"*CONSTRAINED_NODAL_RIGID_BODY {pid}")
        if len(idx) < 2:
            raise InputError(f"*CONSTRAINED_NODAL_RIGID_BODY {pid}: needs at least 2 nodes")
        claim(idx, len(roots) + k, f"*CONSTRAINED_NODAL_RIGID_BODY {pid}")
    # point masses at body nodes that do not come from rigid elements
    pm = np.maximum(node_mass - rigid_elem_mass, 0.0)
    on = np.nonzero(node_body >= 0)[0]
    for bi in range(nbody):
        sel = on[node_body[on] == bi]
        if len(sel):
            m[bi], c1[bi], S[bi] = _accumulate(m[bi], c1[bi], S[bi], pm[sel], xyz[sel])
    for bi in range(nbody):
        if m[bi] <= 0.0:
            raise InputError(f"rigid body '{labels[bi]}': zero mass (density RO = 0 and no nodal masses)")
    com = c1 / m[:, None]
    inertia = np.zeros((nbody, 3, 3))
    for bi in range(nbody):
        Sc = S[bi] - m[bi] * np.outer(com[bi], com[bi])  # second moment about the centre
        inertia[bi] = np.trace(Sc) * np.eye(3) - Sc + Ipar[bi]
        ev = np.linalg.eigvalsh(inertia[bi])
        if ev.min() <= 1e-12 * max(ev.max(), 1e-300):
            # collinear nodes (e.g. a two-node body): a tiny isotropic part keeps I invertible
            inertia[bi] += np.eye(3) * max(ev.max(), m[bi]) * 1e-6
    # *PART_INERTIA initial velocities (VTX.., VRX..) set their body's
    over = {}
    for pid, pi_ in b.part_inertia.items():
        if any(pi_["velocity"]) or any(pi_["omega"]):
            over[body_of_part[pid]] = (np.asarray(pi_["velocity"]), np.asarray(pi_["omega"]))
    # constraints from the master part's *MAT_RIGID CMO / CON1 / CON2
    con = np.zeros(nbody, np.int64)
    for r in roots:
        prm = b.materials[b.parts[r].mid].params
        con[body_of_part[r]] = _con_bits(prm.get("con1", 0), prm.get("con2", 0))
    # prescribed velocities (*BOUNDARY_PRESCRIBED_MOTION_RIGID)
    pm_curve = np.full((nbody, 6), -1, np.int64)
    pm_scale = np.zeros((nbody, 6))
    pm_vad = np.zeros((nbody, 6), np.int64)
    for pid, dof, lcid, scale, vad in motions:
        if pid not in body_of_part:
            raise InputError(f"*BOUNDARY_PRESCRIBED_MOTION_RIGID: part {pid} is not a *MAT_RIGID part")
        k = dof - 1 if dof <= 3 else dof - 2
        pm_curve[body_of_part[pid], k] = curve_index(lcid)
        pm_scale[body_of_part[pid], k] = scale
        pm_vad[body_of_part[pid], k] = vad
    # loads on the bodies (*LOAD_RIGID_BODY): a curve per force / moment component, summed per dof
    load_curve = np.full((nbody, 6), -1, np.int64)
    load_scale = np.zeros((nbody, 6))
    for pid, dof, lcid, scale in b.rigid_loads:
        if pid not in body_of_part:
            raise InputError(f"*LOAD_RIGID_BODY: part {pid} is not a *MAT_RIGID part")
        bi, k = body_of_part[pid], dof - 1
        if load_curve[bi, k] >= 0:
            raise InputError(f"*LOAD_RIGID_BODY: part {pid} DOF {dof} is loaded twice (body '{labels[bi]}')")
        load_curve[bi, k] = curve_index(lcid)
        load_scale[bi, k] = scale
    # initial velocity: least-squares rigid fit of the nodes' velocities
    v_b = np.zeros((nbody, 3))
    w_b = np.zeros((nbody, 3))
    for bi in range(nbody):
        sel = np.nonzero(node_body == bi)[0]
        r = xyz[sel] - com[bi]
        A = np.zeros((3 * len(sel), 6))
        for k in range(3):
            A[k::3, k] = 1.0
        # omega x r = -[r]x omega
        A[0::3, 4], A[0::3, 5] = r[:, 2], -r[:, 1]
        A[1::3, 3], A[1::3, 5] = -r[:, 2], r[:, 0]
        A[2::3, 3], A[2::3, 4] = r[:, 1], -r[:, 0]
        sol = np.linalg.lstsq(A, v0[sel].reshape(-1), rcond=None)[0]
        v_b[bi], w_b[bi] = sol[:3], sol[3:]
        if bi in over:  # *PART_INERTIA VTX..VRZ: the body's own, its nodes' initial velocities follow
            v_b[bi], w_b[bi] = over[bi]
            v0[sel] = v_b[bi] + np.cross(w_b[bi], r)
    # gather chunks
    cb, cs, cc, cn, bcs, bcc = [], [], [], [], [], []
    for bi in range(nbody):
        sel = np.nonzero(node_body == bi)[0]
        bcs.append(len(cb))
        for k0 in range(0, len(sel), CHUNK):
            part = sel[k0:k0 + CHUNK]
            cb.append(bi)
            cs.append(len(cn))
            cc.append(len(part))
            cn.extend(part.tolist())
        bcc.append(len(cb) - bcs[-1])
    return RigidBodies(labels=labels, first_part=first_part, mass=m, com=com, inertia=inertia, con=con,
                       node_body=node_body, pm_curve=pm_curve, pm_scale=pm_scale, pm_vad=pm_vad, load_curve=load_curve,
                       load_scale=load_scale, v0=v_b, omega0=w_b, chunk_body=np.asarray(cb), chunk_start=np.asarray(cs),
                       chunk_count=np.asarray(cc), chunk_nodes=np.asarray(cn), body_chunk_start=np.asarray(bcs),
                       body_chunk_count=np.asarray(bcc),
                       density_scale={int(part_ids[pi]): float(f) for pi, f in rho_scale.items()})


def _hex_points(P, rho):
    """(point, mass weight) at the 2x2x2 Gauss points of a hexahedron."""
    out = []
    for a in G2:
        for bb in G2:
            for cc in G2:
                N, dN = _hex_shape(a, bb, cc)
                out.append((N @ P, rho * np.linalg.det(dN.T @ P)))
    return out


def _shell_points(P, t, rho):
    """Points (n, 4, 3), mass weights (n, 4) and unit normals (n, 4, 3) at the 2x2 points of the
    bilinear shells P (n, 4, 3) of thicknesses t (n,) and densities rho (n,)."""
    pts, w, nrm = [], [], []
    for a in G2:
        for bb in G2:
            N = 0.25 * np.array([(1 - a) * (1 - bb), (1 + a) * (1 - bb), (1 + a) * (1 + bb), (1 - a) * (1 + bb)])
            dNa = 0.25 * np.array([-(1 - bb), (1 - bb), (1 + bb), -(1 + bb)])
            dNb = 0.25 * np.array([-(1 - a), -(1 + a), (1 + a), (1 - a)])
            cr = np.cross(np.einsum("a,nai->ni", dNa, P), np.einsum("a,nai->ni", dNb, P))
            ln = np.linalg.norm(cr, axis=1)
            pts.append(np.einsum("a,nai->ni", N, P))
            w.append(rho * t * ln)
            nrm.append(cr / np.maximum(ln, 1e-300)[:, None])
    return np.stack(pts, axis=1), np.stack(w, axis=1), np.stack(nrm, axis=1)


def _hex_shape(a, b, c):
    s = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1], [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], float)
    N = 0.125 * (1 + s[:, 0] * a) * (1 + s[:, 1] * b) * (1 + s[:, 2] * c)
    dN = 0.125 * np.stack([s[:, 0] * (1 + s[:, 1] * b) * (1 + s[:, 2] * c),
                           s[:, 1] * (1 + s[:, 0] * a) * (1 + s[:, 2] * c),
                           s[:, 2] * (1 + s[:, 0] * a) * (1 + s[:, 1] * b)], axis=1)
    return N, dN
