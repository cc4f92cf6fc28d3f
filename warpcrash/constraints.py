"""Host-side assembly of the penalty constraints (joints, spotwelds) and joint stiffnesses:
node pairs, axes and each pair's effective mass m* at the joint (kernels/constraints.py).

Effective mass of a node: its lumped mass; on a rigid body the body's mass at that point,
1 / (1/M + r^2 / I_min) (r from the centre, I_min the smallest principal inertia: a lower
bound, so the penalty spring stays below the stability limit); fixed nodes and fully
constrained bodies count as infinitely heavy. A pair's m* = m1 m2 / (m1 + m2).
"""
from __future__ import annotations

import numpy as np

from .errors import InputError

INF = 1.0e30


def node_effective_mass(node_mass, bc_mask, xyz, rbs) -> np.ndarray:
    m = np.where((bc_mask & 7) == 7, INF, node_mass).astype(np.float64)
    if rbs is not None:
        on = np.nonzero(rbs.node_body >= 0)[0]
        bi = rbs.node_body[on]
        r2 = ((xyz[on] - rbs.com[bi]) ** 2).sum(axis=1)
        imin = np.array([np.linalg.eigvalsh(I).min() for I in rbs.inertia])[bi]
        meff = 1.0 / (1.0 / rbs.mass[bi] + r2 / imin)
        fixed = (rbs.con[bi] & 63) == 63
        m[on] = np.where(fixed, INF, meff)
    return m


def pair_mass(m1, m2):
    m1, m2 = np.asarray(m1, float), np.asarray(m2, float)
    out = np.where(m1 >= INF, m2, np.where(m2 >= INF, m1, m1 * m2 / np.maximum(m1 + m2, 1e-300)))
    return out


def build(b, xyz, node_mass, bc_mask, rbs, node_index, part_index, sh_nodes) -> dict:
    """Arrays of joints, spotwelds and joint stiffnesses (empty lists become length-0 arrays)."""
    me = node_effective_mass(node_mass, bc_mask, xyz, rbs)
    pairs, axis, scale, jpair_id, jdamp = [], [], [], [], []
    for j in b.joints:
        key = f"*CONSTRAINED_JOINT_{j['kind'].upper()} {j['jid']}"
        idx = node_index(j["nodes"], key)
        if j["kind"] == "spherical":
            pp, ax = [(0, 1)], [(-1, -1)]
        elif j["kind"] in ("revolute", "cylindrical"):
            # cylindrical: the same two pairs on the axis, each free to slide along N1 -> N3
            pp = [(0, 1), (2, 3)]
            ax = [(-1, -1)] * 2 if j["kind"] == "revolute" else [(idx[0], idx[2])] * 2
            if np.linalg.norm(xyz[idx[2]] - xyz[idx[0]]) <= 0.0:
                raise InputError(f"{key}: nodes N1 and N3 coincide (they define the axis)")
        else:
            pp, ax = [(0, 1), (2, 3), (4, 5)], [(idx[0], idx[2])] * 3
            if np.linalg.norm(xyz[idx[2]] - xyz[idx[0]]) <= 0.0:
                raise InputError(f"{key}: nodes N1 and N3 coincide (they define the axis)")
        for (a, c), axp in zip(pp, ax):
            if rbs is not None and rbs.node_body[idx[a]] >= 0 and rbs.node_body[idx[a]] == rbs.node_body[idx[c]]:
                raise InputError(f"{key}: both nodes of a pair are on rigid body '{rbs.labels[rbs.node_body[idx[a]]]}'")
            pairs.append((idx[a], idx[c]))
            axis.append(axp)
            scale.append(0.1 * j["rps"])
            jdamp.append(j.get("damp", 1.0))
            jpair_id.append(j["jid"])
    pairs = np.asarray(pairs, np.int64).reshape(-1, 2)
    jm = pair_mass(me[pairs[:, 0]], me[pairs[:, 1]]) if len(pairs) else np.zeros(0)
    # spotwelds
    wp_, wn, ws, wt, wid, wo = [], [], [], [], [], []
    shell_normal = None
    for w in b.spotwelds:
        key = f"*CONSTRAINED_SPOTWELD {w['wid']}"
        i1, i2 = node_index([w["n1"], w["n2"]], key)
        d = xyz[i2] - xyz[i1]
        if np.linalg.norm(d) > 1e-9:
            n = d / np.linalg.norm(d)
        else:  # coincident nodes: the mean normal of the shells at the first node (else the second)
            if shell_normal is None:
                shell_normal = _nodal_shell_normals(xyz, sh_nodes)
            n = shell_normal[i1] if np.linalg.norm(shell_normal[i1]) > 0.0 else shell_normal[i2]
            if np.linalg.norm(n) == 0.0:
                raise InputError(f"{key}: coincident nodes and no shell at node {w['n1']} or {w['n2']} to give the weld axis")
        wp_.append((i1, i2))
        wn.append(n)
        wo.append(d)
        ws.append((w["sn"], w["ss"], w["n"], w["m"]))
        wt.append(w["tf"])
        wid.append(w["wid"])
    wpairs = np.asarray(wp_, np.int64).reshape(-1, 2)
    wm = pair_mass(me[wpairs[:, 0]], me[wpairs[:, 1]]) if len(wpairs) else np.zeros(0)
    if len(wm) and np.any(wm >= INF):
        k = int(np.argmax(wm >= INF))
        raise InputError(f"*CONSTRAINED_SPOTWELD {wid[k]}: both nodes are fixed")
    # joint stiffness between rigid bodies
    sb, sa, sc, sid = [], [], [], []
    for js in b.joint_stiffness:
        key = f"*CONSTRAINED_JOINT_STIFFNESS {js['sid']}"
        if rbs is None:
            raise InputError(f"{key}: needs rigid bodies")
        bodies = []
        for p in (js["pida"], js["pidb"]):
            lab = [k for k, lb in enumerate(rbs.labels) if lb.split()[0] == "part" and p in
                   [int(t) for t in lb.split()[1].split("+")]]
            if not lab:
                raise InputError(f"{key}: part {p} is not a *MAT_RIGID part")
            bodies.append(lab[0])
        sb.append(bodies)
        sa.append(js["axis"])
        sc.append((js["k"], js["c"], js["stop"], js["k_stop"]))
        sid.append(js["sid"])
    return dict(joint_pairs=pairs, joint_axis=np.asarray(axis, np.int64).reshape(-1, 2), joint_scale=np.asarray(scale),
                joint_meff=np.minimum(jm, INF), joint_damp=np.asarray(jdamp), joint_pair_id=np.asarray(jpair_id, np.int64),
                weld_pairs=wpairs, weld_normal=np.asarray(wn).reshape(-1, 3), weld_offset=np.asarray(wo).reshape(-1, 3), weld_strength=np.asarray(ws).reshape(-1, 4),
                weld_tf=np.asarray(wt), weld_meff=wm, weld_ids=np.asarray(wid, np.int64),
                js_bodies=np.asarray(sb, np.int64).reshape(-1, 2), js_axis=np.asarray(sa).reshape(-1, 3),
                js_coef=np.asarray(sc).reshape(-1, 4), js_ids=np.asarray(sid, np.int64))


def _nodal_shell_normals(xyz, sh_nodes):
    n = np.zeros_like(xyz)
    if len(sh_nodes):
        P = xyz[sh_nodes]
        cr = np.cross(P[:, 2] - P[:, 0], P[:, 3] - P[:, 1])
        for k in range(4):
            np.add.at(n, sh_nodes[:, k], cr)
    ln = np.linalg.norm(n, axis=1)
    return np.divide(n, ln[:, None], out=np.zeros_like(n), where=ln[:, None] > 0)


def _project_on_quads(p, P, iters: int = 12):
    """Closest points of points p (n, 3) on bilinear quads P (n, 4, 3) (triangles: P3 = P4):
    Gauss-Newton on (xi, eta) in [-1, 1]^2. Returns (xi, eta, distance, shape weights (n, 4))."""
    sx = np.array([-1.0, 1.0, 1.0, -1.0])
    sy = np.array([-1.0, -1.0, 1.0, 1.0])
    xi = np.zeros(len(p))
    eta = np.zeros(len(p))
    for _ in range(iters):
        N = 0.25 * (1 + np.outer(xi, sx)) * (1 + np.outer(eta, sy))
        dNx = 0.25 * sx[None, :] * (1 + np.outer(eta, sy))
        dNy = 0.25 * sy[None, :] * (1 + np.outer(xi, sx))
        x = np.einsum("na,nak->nk", N, P)
        tx = np.einsum("na,nak->nk", dNx, P)
        ty = np.einsum("na,nak->nk", dNy, P)
        r = x - p
        a11, a12, a22 = (tx * tx).sum(1), (tx * ty).sum(1), (ty * ty).sum(1)
        b1, b2 = -(r * tx).sum(1), -(r * ty).sum(1)
        det = np.where(np.abs(a11 * a22 - a12 * a12) > 1e-30, a11 * a22 - a12 * a12, 1e-30)
        xi = np.clip(xi + (a22 * b1 - a12 * b2) / det, -1.0, 1.0)
        eta = np.clip(eta + (a11 * b2 - a12 * b1) / det, -1.0, 1.0)
    N = 0.25 * (1 + np.outer(xi, sx)) * (1 + np.outer(eta, sy))
    return xi, eta, np.linalg.norm(np.einsum("na,nak->nk", N, P) - p, axis=1), N


def shell_node_half(nn, sh_nodes, sh_t):
    """Half the thickness of each node's thickest shell (0 off shells)."""
    half = np.zeros(nn)
    if len(sh_nodes):
        np.maximum.at(half, np.asarray(sh_nodes).reshape(-1), np.repeat(0.5 * np.asarray(sh_t), 4))
    return half


def tie_keyword(t) -> str:
    """The LS-DYNA keyword of a builder tie (``ModelBuilder.ties`` entry), without the '*' and _ID."""
    form = "_BEAM_OFFSET" if t.get("moments") else ("_OFFSET" if t.get("offset") else
                                                    ("_CONSTRAINED_OFFSET" if t.get("constrained_offset") else ""))
    return f"CONTACT_TIED_{'SHELL_EDGE' if t.get('rotations') or t.get('shell_edge') else 'NODES'}_TO_SURFACE{form}"


def _tie_key(t) -> str:
    return f"*{tie_keyword(t)} {t['cid']}"


def _segment_offsets(xyz, ids, seg, w):
    """Each node's offset from its segment point, d0 = R0^T (x_s - sum N_k x_k), in the segment's
    corotational axes R0 (segment_frame_np)."""
    return np.einsum("nij,nj->ni", segment_frame_np(xyz[seg]), xyz[ids] - np.einsum("na,nak->nk", w, xyz[seg]))


def _tie_search(b, ties, node_ids, xyz, node_half, node_index, part_index, surface, sh_nodes, sh_t, all_faces, part_nodes,
                notes):
    """Per tie: (tie, slave node indices within reach, their segments' nodes (n, 4), the shape
    function weights of their closest points (n, 4)): each slave node goes to the nearest master
    segment (shell or exterior solid face, not one of its own) within the tie's tolerance (default:
    the larger of half the summed shell thicknesses of the segment and the node, and 5% of the
    segment's longest diagonal). Untied nodes of a slave node set are noted."""
    for t in ties:
        key = _tie_key(t)
        sl = part_nodes(t["slave"]["parts"], key) if isinstance(t["slave"], dict) else node_index(t["slave"], key)
        for p in t["master"] or []:
            if p not in part_index:
                raise InputError(f"{key}: part {p} is not defined")
        sh, fa = surface(key, [part_index[p] for p in t["master"] or []], t.get("master_segs"), "master")
        quads = np.concatenate([np.asarray(sh_nodes)[sh].reshape(-1, 4), all_faces[fa].reshape(-1, 4)]).astype(np.int64)
        thick = np.concatenate([np.asarray(sh_t)[sh], np.zeros(int(fa.sum()))])
        if not len(quads):
            raise InputError(f"{key}: the master side has no shell or solid segments")
        P = xyz[quads]
        cen = P.mean(axis=1)
        diag = np.maximum(np.linalg.norm(P[:, 2] - P[:, 0], axis=1), np.linalg.norm(P[:, 3] - P[:, 1], axis=1))
        kc = min(8, len(quads))
        for a in range(0, len(sl), 512):
            ids = sl[a:a + 512]
            d2 = ((xyz[ids][:, None, :] - cen[None, :, :]) ** 2).sum(-1)
            cand = np.argpartition(d2, kc - 1, axis=1)[:, :kc] if kc < len(quads) else np.tile(np.arange(len(quads)), (len(ids), 1))
            best = np.full(len(ids), -1)
            best_d = np.full(len(ids), np.inf)
            best_w = np.zeros((len(ids), 4))
            for c in range(cand.shape[1]):
                q = cand[:, c]
                _, _, dist, N = _project_on_quads(xyz[ids], P[q])
                own = (quads[q] == ids[:, None]).any(axis=1)  # a segment of the node itself
                tol = t["tolerance"] if t["tolerance"] > 0 else np.maximum(thick[q] / 2 + node_half[ids], 0.05 * diag[q])
                ok = (dist <= tol * (1 + 1e-9)) & ~own & (dist < best_d)
                best = np.where(ok, q, best)
                best_d = np.where(ok, dist, best_d)
                best_w = np.where(ok[:, None], N, best_w)
            tied = best >= 0
            if (~tied).any() and not isinstance(t["slave"], dict):  # a slave part's far nodes are free by design
                notes.append(f"{key}: {int((~tied).sum())} slave node(s) found no master segment within the tie "
                             f"tolerance and stay free (first: node {int(node_ids[ids[~tied][0]])})")
            yield t, ids[tied], quads[best[tied]], best_w[tied]


def segment_frame_np(P):
    """Rows e1, e2, e3 of each segment's frame (n, 3, 3) from its nodes P (n, 4, 3), as
    kernels.common.corotational_axes: e3 along the diagonals' cross product, e1 along side 1-2."""
    e3 = np.cross(P[:, 2] - P[:, 0], P[:, 3] - P[:, 1])
    e3 /= np.linalg.norm(e3, axis=1)[:, None]
    r = P[:, 1] - P[:, 0]
    e1 = r - (r * e3).sum(1)[:, None] * e3
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    return np.stack([e1, np.cross(e3, e1), e3], axis=1)


def build_offset_ties(b, node_ids, xyz, node_mass, inertia, bc_mask, node_index, part_index, surface, sh_nodes, sh_t,
                      all_faces, part_nodes, rbs):
    """*CONTACT_TIED_NODES_TO_SURFACE_OFFSET and _SHELL_EDGE_TO_SURFACE_OFFSET, LS-DYNA's penalty
    form: each slave node within reach of a master segment (as the constraint form finds them)
    stays where it is; its offset from its closest point, d0 = R0^T (x_s - sum N_k x_k) in the
    segment's frame R0, is kept by a spring k = 0.1 SFS m* / dt^2 (as joints and spotwelds;
    m* the node's and the point's effective mass) on g = x_s - sum N_k x_k - R d0.
    Rotations are free; _SHELL_EDGE_TO_SURFACE_BEAM_OFFSET (``moments``) also holds the slave's
    rotation to the segment's by a rotational spring k_r = 0.1 SFS I* / dt^2 (I* the slave's and
    the point's rotational inertia in series) and gives the segment the offset's moment. Unlike
    constraint ties, a node may be tied more than once, and either side may be on a rigid body,
    have an SPC or a prescribed motion. Returns (slave indices, segment nodes (n, 4), weights
    (n, 4), offsets (n, 3), spring scale 0.1 SFS (n,), m* (n,), tie ids, moment flags (n,),
    I* (n,)) or None, and warnings."""
    nn = len(xyz)
    node_half = shell_node_half(nn, sh_nodes, sh_t)
    me = node_effective_mass(node_mass, bc_mask, xyz, rbs)
    notes, out = [], []
    for t, ids, seg, w in _tie_search(b, [t for t in b.ties if t.get("offset")], node_ids, xyz, node_half, node_index,
                                      part_index, surface, sh_nodes, sh_t, all_faces, part_nodes, notes):
        if rbs is not None:
            same = (rbs.node_body[ids] >= 0) & (rbs.node_body[seg] == rbs.node_body[ids][:, None]).all(axis=1)
            ids, seg, w = ids[~same], seg[~same], w[~same]  # a node and a segment of one rigid body need no tie
        m_point = np.minimum((w * me[seg]).sum(axis=1), INF)
        meff = pair_mass(me[ids], m_point)
        keep = meff < INF  # both sides held: nothing to tie
        ids, seg, w, meff = ids[keep], seg[keep], w[keep], meff[keep]
        d0 = _segment_offsets(xyz, ids, seg, w)
        ieff = np.zeros(len(ids))
        if t.get("moments"):
            inr = np.asarray(inertia) if inertia is not None and len(inertia) == nn else np.zeros(nn)
            on_body = np.zeros(nn, bool) if rbs is None else rbs.node_body >= 0
            has = lambda n: (inr[n] > 0.0) | on_body[n]  # noqa: E731  (shell and beam nodes, rigid bodies)
            bad = ~has(ids) | ~np.all(has(seg) | (w == 0.0), axis=1)
            if bad.any():
                raise InputError(f"{_tie_key(t)}: slave node {int(node_ids[ids[bad][0]])} or its master segment has no "
                                 "rotational degrees of freedom (shell or beam nodes, or a rigid body, on both sides)")
            i_pt = np.where(on_body[seg], INF, inr[seg])
            ieff = pair_mass(np.where(on_body[ids], INF, inr[ids]), np.minimum((w * i_pt).sum(axis=1), INF))
            ieff = np.where(ieff >= INF, 0.0, ieff)  # both sides on rigid bodies: their joint is not this tie's
        out.append((ids, seg, w, d0, np.full(len(ids), 0.1 * t["sfs"]), meff, np.full(len(ids), t["cid"], np.int64),
                    np.full(len(ids), int(bool(t.get("moments"))), np.int32), ieff))
    if not out or not sum(len(o[0]) for o in out):
        return None, notes
    sl, seg, w, d0, k, meff, tid, rot, ieff = (np.concatenate([o[j] for o in out]) for j in range(9))
    return (sl.astype(np.int32), seg.astype(np.int32), w.astype(np.float32), d0.astype(np.float32), k.astype(np.float32),
            meff.astype(np.float32), tid, rot.astype(np.int32), ieff.astype(np.float32)), notes


def build_ties(b, node_ids, xyz, v0, node_mass, inertia, bc_mask, pm_index, rbs, node_index, part_index, surface, sh_nodes,
               sh_t, all_faces, part_nodes):
    """*CONTACT_TIED_NODES_TO_SURFACE in constraint form (LS-DYNA's: the slave node is moved onto
    the master surface and then follows it). Each slave node is tied to the master segment
    (shell or exterior solid face) nearest to it, if its distance is within the tie's tolerance
    (default: the larger of half the summed shell thicknesses of the segment and the node, and
    5% of the segment's longest diagonal); it gets the shape function weights N_k of its closest
    point, moves there (xyz, v0 updated in place), and its translational mass moves to the
    segment's nodes (m_k += N_k m_s; node_mass updated in place, m_s = 0: node_update then
    leaves it to kernels.constraints.tied_slave_motion; its rotation stays its own, or for a
    shell edge tie goes with the segment's too: inertia updated in place the same way);
    _CONSTRAINED_OFFSET slaves stay where they are and keep their offset instead. Returns (slave
    indices, segment nodes (n, 4), weights (n, 4), rotation flags, tie ids, offsets in the
    segments' axes (n, 3), 0 but for _CONSTRAINED_OFFSET) and warnings for untied slave nodes.
    part_nodes(pids, key): the node indices of parts (SSTYP 2 / 3)."""
    nn = len(xyz)
    node_half = shell_node_half(nn, sh_nodes, sh_t)
    slaves, segs, weights, tids, rots, offs, notes = [], [], [], [], [], [], []
    for t, ids, seg, w in _tie_search(b, [t for t in b.ties if not t.get("offset")], node_ids, xyz, node_half, node_index,
                                      part_index, surface, sh_nodes, sh_t, all_faces, part_nodes, notes):
        slaves.append(ids)
        segs.append(seg)
        weights.append(w)
        tids += [t["cid"]] * len(ids)
        rots += [int(t.get("rotations", False))] * len(ids)
        offs += [bool(t.get("constrained_offset", False))] * len(ids)
    if not slaves:
        return None, notes
    sl = np.concatenate(slaves)
    seg = np.concatenate(segs)
    w = np.concatenate(weights)
    uniq, cnt = np.unique(sl, return_counts=True)
    if (cnt > 1).any():
        raise InputError(f"*CONTACT_TIED_NODES_TO_SURFACE: node {int(node_ids[uniq[cnt > 1][0]])} is tied twice")
    chained = np.isin(sl, seg)
    if chained.any():
        raise InputError(f"*CONTACT_TIED_NODES_TO_SURFACE: node {int(node_ids[sl[chained][0]])} is a tied slave node and a "
                         "node of a tied master segment (chained ties are not supported)")
    held = ((bc_mask[sl] & 7) != 0) | (pm_index[sl] >= 0)
    if rbs is not None:
        held |= rbs.node_body[sl] >= 0
        on_body = (rbs.node_body[seg] >= 0).any(axis=1)
        if on_body.any():
            raise InputError(f"*CONTACT_TIED_NODES_TO_SURFACE: slave node {int(node_ids[sl[on_body][0]])} would be tied to a "
                             "segment of a rigid part: use *CONSTRAINED_EXTRA_NODES for nodes that move with a rigid body")
    if held.any():
        raise InputError(f"*CONTACT_TIED_NODES_TO_SURFACE: slave node {int(node_ids[sl[held][0]])} has an SPC, a prescribed "
                         "motion or is on a rigid body; tie the free side")
    rot = np.asarray(rots, np.int32)
    if rot.any():
        inr = np.asarray(inertia) if inertia is not None and len(inertia) == nn else np.zeros(nn)
        no_rot = (rot != 0) & ((inr[sl] <= 0.0) | (inr[seg] <= 0.0).any(axis=1))
        if no_rot.any():
            raise InputError(f"*CONTACT_TIED_SHELL_EDGE_TO_SURFACE: slave node {int(node_ids[sl[no_rot][0]])} or its master "
                             "segment has no rotational degrees of freedom (shell or beam nodes are needed on both sides)")
        r = rot != 0
        np.add.at(inertia, seg[r].reshape(-1), (w[r] * inr[sl[r]][:, None]).reshape(-1))
        inertia[sl[r]] = 0.0
    # _CONSTRAINED_OFFSET slaves keep their offset (in the segment's axes); the others move onto the surface
    keep = np.asarray(offs, bool)
    d0 = np.zeros((len(sl), 3))
    if keep.any():
        d0[keep] = _segment_offsets(xyz, sl[keep], seg[keep], w[keep])
    xyz[sl[~keep]] = np.einsum("na,nak->nk", w[~keep], xyz[seg[~keep]])
    v0[sl] = np.einsum("na,nak->nk", w, v0[seg])
    np.add.at(node_mass, seg.reshape(-1), (w * node_mass[sl][:, None]).reshape(-1))
    node_mass[sl] = 0.0
    return (sl.astype(np.int32), seg.astype(np.int32), w.astype(np.float32), rot, np.asarray(tids, np.int64),
            d0.astype(np.float32)), notes

