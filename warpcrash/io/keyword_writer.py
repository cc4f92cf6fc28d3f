"""Write a model as an LS-DYNA keyword deck that LS-DYNA, OpenRadioss and our reader accept.

*NODE cards use the fixed I8, 3E16 layout (10 significant digits); every other card is written in
comma free format so that no value loses precision to a 10-column field.
"""
from __future__ import annotations

import numpy as np

from ..builder import ModelBuilder
from ..constraints import tie_keyword
from ..errors import InputError
from ..model import Model

LAW_KEYWORD = {1: "*MAT_ELASTIC", 3: "*MAT_PLASTIC_KINEMATIC", 9: "*MAT_NULL", 20: "*MAT_RIGID", 24: "*MAT_PIECEWISE_LINEAR_PLASTICITY", 63: "*MAT_CRUSHABLE_FOAM",
               1001: "*MAT_SPRING_ELASTIC", 1002: "*MAT_DAMPER_VISCOUS", 1004: "*MAT_SPRING_NONLINEAR_ELASTIC"}


def _f(v) -> str:
    return repr(float(v)) if not isinstance(v, (int, np.integer)) else str(int(v))


def _row(*vals) -> str:
    return ",".join(_f(v) for v in vals) + "\n"


def _id_rows(ids) -> list[str]:
    """Ids 8 to a card (the layout of *SET_*_LIST and *DATABASE_HISTORY_NODE)."""
    ids = [int(i) for i in ids]
    return [_row(*ids[i:i + 8]) for i in range(0, len(ids), 8)]


def write(model, path: str) -> None:
    """Write ``model`` (a Model or the ModelBuilder it came from) to one deck file."""
    with open(path, "w") as fh:
        fh.writelines(_deck_lines(model))


def _deck_lines(model) -> list[str]:
    b = model.source if isinstance(model, Model) else model
    if not isinstance(b, ModelBuilder):
        raise InputError("write: needs a Model made by ModelBuilder.finalize or a ModelBuilder")
    out = ["*KEYWORD\n", "$ written by warpcrash; units as the model's (default mm, ms, kg, kN, GPa)\n"]
    # rigid parts with a target mass (set_rigid_part_mass) get a *MAT_RIGID of their own, with
    # the density that gives that mass (as the seed's mass parameters set densities)
    part_mid = {pid: part.mid for pid, part in b.parts.items()}
    extra_mats = []
    if b.rigid_mass_targets:
        rig = (model if isinstance(model, Model) else b.finalize("cpu")).rigid
        next_mid = max(b.materials) + 1
        for pid in sorted(b.rigid_mass_targets):
            m0 = b.materials[b.parts[pid].mid]
            params = dict(m0.params, ro=m0.params["ro"] * rig.density_scale.get(pid, 1.0))
            extra_mats.append((next_mid, type(m0)(next_mid, m0.law, m0.keyword, params, m0.curve)))
            part_mid[pid] = next_mid
            next_mid += 1
    c = b.controls
    out += ["*CONTROL_TERMINATION\n", _row(c.end_time, c.end_cycles, c.dt_min_factor)]
    free_curve = [max(list(b.curves) + list(b.tables) + [0]) + 1]  # ids for the flat curves written here
    lctm = c.dt_max_curve or 0
    if c.dt_max and not lctm:  # a constant cap is a flat LCTM curve
        lctm = free_curve[0]
        free_curve[0] += 1
        out += ["*DEFINE_CURVE\n", _row(lctm, 0, 1.0, 1.0), _row(0.0, c.dt_max), _row(1e20, c.dt_max)]
    out += ["*CONTROL_TIMESTEP\n", _row(0.0, c.tssfac, 0, 0.0, c.dt2ms if c.dt2ms_uniform else -c.dt2ms, lctm)]
    out += ["*CONTROL_BULK_VISCOSITY\n", _row(c.bulk_q1, c.bulk_q2)]
    if c.mass_damping:
        out += ["*DAMPING_GLOBAL\n", _row(0, c.mass_damping)]
    if b.stiffness_damping:
        out += ["*DAMPING_PART_STIFFNESS\n"] + [_row(pid, beta) for pid, beta in sorted(b.stiffness_damping.items())]
    if c.glstat_dt:
        for kw in ("GLSTAT", "MATSUM", "NODOUT", "RWFORC"):
            out += [f"*DATABASE_{kw}\n", _row(c.glstat_dt)]
    ids = np.concatenate(b._node_ids) if b._node_ids else np.zeros(0, np.int64)
    xyz = np.concatenate(b._node_xyz) if b._node_xyz else np.zeros((0, 3))
    next_id = int(ids.max()) + 1 if len(ids) else 1
    extra_nodes = []
    # beams given by orientation vectors get orientation nodes (LS-DYNA needs N3)
    beam_rows = []
    for eids, parts, conn, orient in zip(b._bm_ids, b._bm_part, b._bm_conn, b._bm_orient):
        o = np.asarray(orient)
        for k in range(len(eids)):
            if o.ndim == 1:
                n3 = int(o[k])
            else:
                n1 = int(conn[k, 0])
                i1 = np.nonzero(ids == n1)[0][0]
                extra_nodes.append((next_id, xyz[i1] + o[k] / np.linalg.norm(o[k])))
                n3 = next_id
                next_id += 1
            beam_rows.append((int(eids[k]), int(parts[k]), int(conn[k, 0]), int(conn[k, 1]), n3))
    out.append("*NODE\n")
    for nid, p in zip(ids, xyz):
        out.append(f"{int(nid):8d}{p[0]:16.9e}{p[1]:16.9e}{p[2]:16.9e}\n")
    for nid, p in extra_nodes:
        out.append(f"{nid:8d}{p[0]:16.9e}{p[1]:16.9e}{p[2]:16.9e}\n")
    def curve_rows(lcid, x, y):
        return ["*DEFINE_CURVE\n", _row(lcid, 0, 1.0, 1.0, 0.0, 0.0)] + [_row(a, o) for a, o in zip(x, y)]

    in_table = {c for _, ids in b.tables.values() for c in ids}
    for lcid, (x, y) in sorted(b.curves.items()):
        if lcid not in in_table:
            out += curve_rows(lcid, x, y)
    written = set()
    for tbid, (values, ids) in sorted(b.tables.items()):  # a table's curves follow it, in order
        out += ["*DEFINE_TABLE\n", _row(tbid, 1.0, 0.0)] + [f"{v:20.12e}\n" for v in values]
        for lcid in ids:
            if lcid in written:  # a curve in two tables: a copy under a free id
                lcid_out, free_curve[0] = free_curve[0], free_curve[0] + 1
            else:
                lcid_out = lcid
                written.add(lcid)
            out += curve_rows(lcid_out, *b.curves[lcid])
    for mid, m in sorted(b.materials.items()) + extra_mats:
        p = m.params
        kw = LAW_KEYWORD[m.law]
        out.append(kw + "\n")
        if m.law == 1:
            out.append(_row(mid, p["ro"], p["e"], p["pr"]))
        elif m.law == 3:
            out += [_row(mid, p["ro"], p["e"], p["pr"], p["sigy"], p["etan"], p["beta"]),
                    _row(p.get("c", 0.0), p.get("p", 0.0), p["fail"], 0.0)]
        elif m.law == 9:
            out.append(_row(mid, p["ro"], 0.0, 0.0, 0.0, 0.0, p.get("e", 0.0), p.get("pr", 0.0)))
        elif m.law == 20:
            cmo = 1 if (p.get("con1", 0) or p.get("con2", 0)) else 0
            out += [_row(mid, p["ro"], p["e"], p["pr"]), _row(cmo, p.get("con1", 0), p.get("con2", 0))]
        elif m.law == 24:
            out += [_row(mid, p["ro"], p["e"], p["pr"], p["sigy"], p["etan"], p["fail"] if p["fail"] > 0 else 1e21),
                    _row(p.get("c", 0.0), p.get("p", 0.0), m.curve or 0, p.get("lcsr", 0))]
        elif m.law == 63:
            out.append(_row(mid, p["ro"], p["e"], p["pr"], m.curve, p["tsc"], p["damp"]))
        elif m.law == 1001:
            out.append(_row(mid, p["k"]))
        elif m.law == 1002:
            out.append(_row(mid, p["dc"]))
        elif m.law == 1004:
            out.append(_row(mid, m.curve))
    shells = [s for s in b.sections.values() if s["kind"] == "shell"]
    lob = [len(s["z"]) > 1 and abs(abs(s["z"][0]) - 1.0) < 1e-12 for s in shells]
    upd = [bool(s["istupd"]) for s in shells]
    if shells:
        if any(lob) and not all(lob):
            raise InputError("write: shell sections mix Gauss and Lobatto rules (LS-DYNA sets the rule globally: *CONTROL_SHELL INTGRD)")
        if any(upd) and not all(upd):
            raise InputError("write: thickness update on some shell sections only (LS-DYNA sets it globally: *CONTROL_SHELL ISTUPD)")
        out += ["*CONTROL_SHELL\n", _row(20.0, 0, 0, 1 if all(upd) else 0), _row(0.0, 1 if all(lob) else 0)]
    for secid, s in sorted(b.sections.items()):
        if s["kind"] == "solid":
            out += ["*SECTION_SOLID\n", _row(secid, 1)]
        elif s["kind"] == "shell":
            out += ["*SECTION_SHELL\n", _row(secid, 2, s["shrf"], s["nip"], 1, 0), _row(s["t"], s["t"], s["t"], s["t"])]
        elif s["kind"] == "beam":
            shape, d = s["shape"], s["dims"]
            if shape == "rectangle":
                out += ["*SECTION_BEAM\n", _row(secid, 1, s["shrf"], 2, 0), _row(d[0], d[0], d[1], d[1])]
            elif shape in ("circle", "tube"):
                di = 0.0 if shape == "circle" else d[0] - 2 * d[1]
                out += ["*SECTION_BEAM\n", _row(secid, 1, s["shrf"], 2, 1), _row(d[0], d[0], di, di)]
            else:  # box: a standard section ICST 5 (rectangular tubing W, TF, D, TW) of *INTEGRATION_BEAM
                out += ["*SECTION_BEAM\n", _row(secid, 1, s["shrf"], -secid, 2), _row(0.0, 0.0, 0.0, 0.0)]
                out += ["*INTEGRATION_BEAM\n", _row(secid, 0, 0.0, 5), _row(d[0], d[2], d[1], d[2])]
        elif s["kind"] == "discrete":
            out += ["*SECTION_DISCRETE\n", _row(secid, 0)]
    for hgid, (ihq, qm) in sorted(b.hourglass.items()):
        if hgid > 0:
            out += ["*HOURGLASS\n", _row(hgid, ihq, qm)]
    for pid, part in sorted(b.parts.items()):
        hg = part.hgid if part.hgid and part.hgid > 0 else 0
        pin = b.part_inertia.get(pid)
        out += ["*PART_INERTIA\n" if pin else "*PART\n", (part.title or f"part {pid}") + "\n",
                _row(pid, part.secid, part_mid[pid], 0, hg)]
        if pin:  # centre, mass, global inertia tensor, initial velocities
            I = pin["inertia"]
            out += [_row(*pin["center"], pin["mass"], 0, pin["node"]), _row(I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2]),
                    _row(*pin["velocity"], *pin["omega"])]
    if b._hex_ids:
        out.append("*ELEMENT_SOLID\n")
        for eids, parts, conn in zip(b._hex_ids, b._hex_part, b._hex_conn):
            for e, p, cn in zip(eids, parts, conn):
                out.append(_row(int(e), int(p), *[int(n) for n in cn]))
    if b._sh_ids:
        out.append("*ELEMENT_SHELL\n")
        for eids, parts, conn in zip(b._sh_ids, b._sh_part, b._sh_conn):
            for e, p, cn in zip(eids, parts, conn):
                out.append(_row(int(e), int(p), *[int(n) for n in cn]))
    if beam_rows:
        out.append("*ELEMENT_BEAM\n")
        out += [_row(*r) for r in beam_rows]
    if b._d_ids:
        out.append("*ELEMENT_DISCRETE\n")
        for e, p, (n1, n2), (sf, off) in zip(b._d_ids, b._d_part, b._d_nodes, b._d_opts):
            out.append(_row(int(e), int(p), int(n1), int(n2), 0, sf, 0, off))
    if b._masses:
        out.append("*ELEMENT_MASS\n")
        out += [_row(int(e), int(n), m) for e, n, m in b._masses]
    for sid, nodes in sorted(b.node_sets.items()):
        out += ["*SET_NODE_LIST\n", _row(sid)] + _id_rows(nodes)
    for sid, pids in sorted(b.part_sets.items()):
        out += ["*SET_PART_LIST\n", _row(sid)] + _id_rows(pids)
    set_id = [max(list(b.node_sets) + list(b.part_sets) + list(b.shell_sets) + [0]) + 1]

    def node_set(nodes) -> int:
        sid = set_id[0]
        set_id[0] += 1
        out.extend(["*SET_NODE_LIST\n", _row(sid)] + _id_rows(nodes))
        return sid

    all_nodes = ids
    for nodes, dofs, frame in b._spc:
        sid = node_set(all_nodes if nodes is None else nodes)
        cid = 0
        if frame is not None:  # a local frame: its own *DEFINE_COORDINATE_SYSTEM (origin, x axis, x-y plane)
            cid = set_id[0]
            set_id[0] += 1
            out += ["*DEFINE_COORDINATE_SYSTEM\n", _row(cid, 0.0, 0.0, 0.0, *frame[0]), _row(*frame[1])]
        out += ["*BOUNDARY_SPC_SET\n", _row(sid, cid, *[int(d) for d in dofs])]
    for pv in b._pv:
        sid = node_set(all_nodes if pv.nodes is None else pv.nodes)
        out += ["*BOUNDARY_PRESCRIBED_MOTION_SET\n", _row(sid, pv.dof, pv.vad, pv.lcid, pv.scale)]
    for nodes, v, om, ctr, nom in b._init_v:
        if nom is not None or np.ndim(v) == 2:  # per node: *INITIAL_VELOCITY_NODE, with VXR VYR VZR
            nl = all_nodes if nodes is None else nodes
            vv = np.broadcast_to(v, (len(nl), 3))
            ww = np.broadcast_to(np.zeros(3) if nom is None else nom, (len(nl), 3))
            out += ["*INITIAL_VELOCITY_NODE\n"] + [_row(int(n), *a, *c) for n, a, c in zip(nl, vv, ww)]
            continue
        sid = node_set(all_nodes if nodes is None else nodes)
        w = 0.0 if om is None else float(np.linalg.norm(om))
        axis = (0.0, 0.0, 1.0) if om is None or w == 0.0 else tuple(om / w)
        cc = (0.0, 0.0, 0.0) if ctr is None else tuple(ctr)
        out += ["*INITIAL_VELOCITY_GENERATION\n", _row(sid, 3, w, *v), _row(*cc, *axis)]
    g = b.gravity
    if any(g):
        lc = b.gravity_lcid
        if lc is None:  # constant body load: a flat curve
            lc = free_curve[0]
            free_curve[0] += 1
            out += ["*DEFINE_CURVE\n", _row(lc, 0, 1.0, 1.0), _row(0.0, 1.0), _row(1e20, 1.0)]
        for k, axis in enumerate("XYZ"):
            if g[k]:
                out += [f"*LOAD_BODY_{axis}\n", _row(lc, -g[k])]  # LS-DYNA sign: +SF accelerates towards -axis
    for nodes, dof, lcid, scale in b._loads:
        sid = node_set(all_nodes if nodes is None else nodes)
        out += ["*LOAD_NODE_SET\n", _row(sid, dof, lcid, scale)]
    for w in b.walls:
        sid = 0 if w.nodes is None else node_set(w.nodes)
        out += _wall_cards(w, sid)
    # rigid bodies and constraints
    if b.rigid_merges:
        out.append("*CONSTRAINED_RIGID_BODIES\n")
        out += [_row(pm, ps) for pm, ps in b.rigid_merges]
    for pid, dof, lcid, scale, vad in b.rigid_motion:
        out += ["*BOUNDARY_PRESCRIBED_MOTION_RIGID\n", _row(pid, dof, vad, lcid, scale)]
    for pid, dof, lcid, scale in b.rigid_loads:
        out += ["*LOAD_RIGID_BODY\n", _row(pid, dof, lcid, scale)]
    for pid, nodes in b.nodal_rigid_bodies:
        out += ["*CONSTRAINED_NODAL_RIGID_BODY\n", _row(pid, 0, node_set(nodes))]
    for pid, nodes in b.extra_nodes:
        out += ["*CONSTRAINED_EXTRA_NODES_SET\n", _row(pid, node_set(nodes))]
    for j in b.joints:
        out += [f"*CONSTRAINED_JOINT_{j['kind'].upper()}_ID\n", _row(j["jid"]),
                _row(*(j["nodes"] + [0] * (6 - len(j["nodes"]))), j["rps"], j.get("damp", 1.0))]
    for w in b.spotwelds:
        out += ["*CONSTRAINED_SPOTWELD_ID\n", _row(w["wid"]), _row(w["n1"], w["n2"], w["sn"], w["ss"], w["n"], w["m"], w["tf"])]
    for js in b.joint_stiffness:
        # a coordinate system with its z axis on the joint axis; linear moment / damping curves about psi
        a = np.asarray(js["axis"], float)
        ex = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        ex /= np.linalg.norm(ex)
        ey = np.cross(a, ex)
        cid = set_id[0]
        set_id[0] += 1
        out += ["*DEFINE_COORDINATE_SYSTEM\n", _row(cid, 0.0, 0.0, 0.0, *ex), _row(*ey)]
        lcs = []
        for val in (js["k"], js["c"]):
            if val:
                lcs.append(free_curve[0])
                out += ["*DEFINE_CURVE\n", _row(free_curve[0], 0, 1.0, 1.0), _row(-1.0, -val), _row(1.0, val)]
                free_curve[0] += 1
            else:
                lcs.append(0)
        deg = float(np.degrees(js["stop"]))
        out += ["*CONSTRAINED_JOINT_STIFFNESS_GENERALIZED\n", _row(js["sid"], js["pida"], js["pidb"], cid, cid, 0),
                _row(0, 0, lcs[0], 0, 0, lcs[1]), _row(0.0, 0.0, 0.0, 0.0, js["k_stop"], 0.0),
                _row(0.0, 0.0, 0.0, 0.0, -deg, deg)]
    def pressure_load(keyword, set_rows, lcid, scale):
        """A pressure load on a new set (its card rows after the SID card); a constant pressure
        (no curve) gets a flat curve of its own."""
        if lcid is None:
            lcid = free_curve[0]
            free_curve[0] += 1
            out.extend(["*DEFINE_CURVE\n", _row(lcid, 0, 1.0, 1.0), _row(0.0, 1.0), _row(1e20, 1.0)])
        sid = set_id[0]
        set_id[0] += 1
        set_kw = "*SET_SHELL_LIST" if keyword == "*LOAD_SHELL_SET" else "*SET_SEGMENT"
        out.extend([set_kw + "\n", _row(sid)] + set_rows + [keyword + "\n", _row(sid, lcid, scale)])

    for shells, parts, lcid, scale in b._pressures:
        if shells is None:
            shells = np.concatenate([np.asarray(e)[np.isin(pp, parts)] for e, pp in zip(b._sh_ids, b._sh_part)])
        pressure_load("*LOAD_SHELL_SET", _id_rows(shells), lcid, scale)
    for segs, lcid, scale, _ in b._seg_pressures:
        pressure_load("*LOAD_SEGMENT_SET", [_row(*(int(n) for n in q)) for q in segs], lcid, scale)
    slsfac = {con["slsfac"] for con in b.contacts}
    if len(slsfac) > 1:
        raise InputError("*CONTROL_CONTACT: contacts with different SLSFAC cannot share one deck")
    ssthk = {con.get("ssthk", 0) for con in b.contacts if con["kind"] == "single_surface"}
    if len(ssthk) > 1:
        raise InputError("*CONTROL_CONTACT: single surface contacts with different SSTHK cannot share one deck")
    ssthk = ssthk.pop() if ssthk else 0
    nsbcs = b.controls.contact_rebuild_cycles
    rwpnal = b.controls.rwpnal
    if (slsfac and slsfac != {0.1}) or ssthk or nsbcs != 10 or rwpnal:
        out += ["*CONTROL_CONTACT\n", _row(slsfac.pop() if slsfac else 0.1, rwpnal)]
        if ssthk or nsbcs != 10:
            out += [_row(0, 0, nsbcs, 0, 4.0, ssthk)]
    def surface_set(parts, segs):
        """A contact side's set id and type: a *SET_SEGMENT (0) or a *SET_PART_LIST (2)."""
        sid = set_id[0]
        set_id[0] += 1
        if segs is not None:
            out.extend(["*SET_SEGMENT\n", _row(sid)] + [_row(*(int(n) for n in q)) for q in segs])
            return sid, 0
        out.extend(["*SET_PART_LIST\n", _row(sid)] + _id_rows(parts))
        return sid, 2

    for con in b.contacts:
        if con["kind"] == "single_surface":
            sid, _ = surface_set(con["parts"], None)
            out += ["*CONTACT_AUTOMATIC_SINGLE_SURFACE_ID\n", _row(con["cid"]), _row(sid, 0, 2, 0)] + _contact_cards(con)
        elif con["kind"] == "surface_to_surface" or (con["slave"] is None and con["parts"]):
            ssid, sstyp = surface_set(con["parts"], con.get("slave_segs"))
            msid, mstyp = surface_set(con["master"], con.get("master_segs"))
            name = "SURFACE_TO_SURFACE" if con["kind"] == "surface_to_surface" else "NODES_TO_SURFACE"
            out += [f"*CONTACT_AUTOMATIC_{name}_ID\n", _row(con["cid"]), _row(ssid, msid, sstyp, mstyp)] + _contact_cards(con)
        else:
            nsid = node_set(all_nodes if con["slave"] is None else con["slave"])
            msid, mstyp = surface_set(con["master"], con.get("master_segs"))
            out += ["*CONTACT_AUTOMATIC_NODES_TO_SURFACE_ID\n", _row(con["cid"]), _row(nsid, msid, 4, mstyp)] + _contact_cards(con)
    for t in b.ties:
        if isinstance(t["slave"], dict):  # slave parts: a part set (SSTYP 2)
            nsid, sstyp = surface_set(t["slave"]["parts"], None)
        else:
            nsid, sstyp = node_set(t["slave"]), 4
        msid, mstyp = surface_set(t["master"], t.get("master_segs"))
        out += [f"*{tie_keyword(t)}_ID\n", _row(t["cid"]), _row(nsid, msid, sstyp, mstyp), _row(0.0, 0.0),
                _row(t.get("sfs", 1.0), 1.0, -t["tolerance"] if t["tolerance"] > 0.0 else 0.0)]  # SST < 0: the tie's reach
    if b.history_nodes:
        out.append("*DATABASE_HISTORY_NODE\n")
        out += _id_rows(b.history_nodes)
    out.append("*END\n")
    return out


# the seed's file structure (report section 2, fig. 1): Main.k includes the vehicle, the road and
# the barrier; the vehicle's main file includes its parameters, one file per major section and
# the shared files (materials, sections, sets, contacts, curves)
_SHARED_FILES = ("Curves.k", "Material.k", "Section.k", "Set.k")
_ROW_FILES = {"*MAT_": "Material.k", "*SECTION_": "Section.k", "*INTEGRATION_BEAM": "Section.k", "*SET_": "Set.k",
              "*DEFINE_CURVE": "Curves.k", "*CONTACT_": "Contact.k", "*CONTROL_CONTACT": "Main.k",
              "*CONTROL_": "Main.k", "*DATABASE_": "Main.k", "*DAMPING_GLOBAL": "Main.k", "*LOAD_BODY_": "Main.k",
              "*BOUNDARY_": "Main.k", "*RIGIDWALL_": "Road_Main.k", "*INITIAL_VELOCITY": "Vehicle_Main.k",
              "*HOURGLASS": "Vehicle_Main.k", "*DAMPING_PART_STIFFNESS": "Vehicle_Main.k"}


def _blocks(lines: list[str]) -> list[list[str]]:
    out = []
    for ln in lines:
        if ln.startswith("*"):
            out.append([ln])
        elif out:
            out[-1].append(ln)
    return out


def _first_int(row: str) -> int:
    return int(row.split(",")[0])


def write_files(model, out_dir: str, part_file: dict | None = None, parameters: dict | None = None,
                main: str = "Main.k") -> list[str]:
    """Write ``model`` as the seed's set of include files in ``out_dir`` and return their names.

    ``part_file`` maps part ids to the section file of their elements (e.g. 'Frame.k'); nodes go
    with the first element that uses them, rigid-body extra nodes and joint stiffness with their
    part, joints and spotwelds with their first node, everything else of the vehicle to
    Others.k. ``main`` (controls, outputs, gravity, history nodes) includes Vehicle_Main.k
    (initial velocity, hourglass, damping; it includes Parameters.k with ``parameters`` as
    *PARAMETER, the shared files, the section files, Others.k and Contact.k) and Road_Main.k
    (the rigid walls); the parameters document the vehicle, the mesh is already expanded.
    Without ``part_file`` / ``parameters``: the builder's ``part_file`` / ``deck_parameters``."""
    import os

    b = model.source if isinstance(model, Model) else model
    part_file = b.part_file if part_file is None else part_file
    parameters = b.deck_parameters if parameters is None else parameters
    os.makedirs(out_dir, exist_ok=True)

    names = set(part_file.values()) | {main}
    for fname in names:
        if os.path.basename(fname) != fname or not fname.endswith(".k"):
            raise InputError(f"write_files: {fname!r} must be a plain file name ending in .k")
    blocks = _blocks(_deck_lines(model))
    files: dict[str, list[str]] = {}

    def put(fname, lines):
        files.setdefault(fname, []).extend(lines)

    def put_rows(blk, file_of):
        # one keyword block split by row, the keyword line repeated in every file it reaches
        per: dict[str, list[str]] = {}
        for row in blk[1:]:
            per.setdefault(file_of(row), []).append(row)
        for fn, rows in per.items():
            put(fn, [blk[0]] + rows)

    # node -> file: the file of the first element (by part) that uses it
    node_file: dict[int, str] = {}
    for blk in blocks:
        kw = blk[0].strip()
        if kw in ("*ELEMENT_SOLID", "*ELEMENT_SHELL", "*ELEMENT_BEAM", "*ELEMENT_DISCRETE"):
            for row in blk[1:]:
                f = row.split(",")
                fn = part_file.get(int(f[1]), "Others.k")
                for n in f[2:10 if kw == "*ELEMENT_SOLID" else 6 if kw == "*ELEMENT_SHELL" else 4]:
                    node_file.setdefault(int(n), fn)
    for blk in blocks:
        kw = blk[0].strip()
        if kw in ("*KEYWORD", "*END") or kw.startswith("$"):
            continue
        rows = blk[1:]
        if kw == "*NODE":
            put_rows(blk, lambda row: node_file.get(int(row[:8]), "Others.k"))
        elif kw == "*ELEMENT_MASS":  # eid, node, mass: with its node
            put_rows(blk, lambda row: node_file.get(int(row.split(",")[1]), "Others.k"))
        elif kw.startswith("*ELEMENT_"):  # eid, pid, ...: with its part
            put_rows(blk, lambda row: part_file.get(int(row.split(",")[1]), "Others.k"))
        elif kw == "*PART":
            put(part_file.get(_first_int(rows[1]), "Others.k"), blk)
        elif kw in ("*CONSTRAINED_EXTRA_NODES_SET", "*CONSTRAINED_NODAL_RIGID_BODY"):
            put(part_file.get(_first_int(rows[0]), "Others.k"), blk)
        elif kw == "*CONSTRAINED_JOINT_STIFFNESS_GENERALIZED":
            put(part_file.get(int(rows[0].split(",")[1]), "Others.k"), blk)
        elif kw.startswith("*CONSTRAINED_JOINT_") or kw.startswith("*CONSTRAINED_SPOTWELD"):
            put(node_file.get(_first_int(rows[1]), "Others.k"), blk)
        else:
            fn = next((f for k, f in _ROW_FILES.items() if kw.startswith(k)), "Others.k")
            put(main if fn == "Main.k" else fn, blk)
    section_files = [f for f in dict.fromkeys(part_file.values()) if f in files]
    vm = ["*KEYWORD\n", "$ the vehicle: parameters, shared files, sections (warpcrash, seed file structure)\n"]
    if parameters:
        files["Parameters.k"] = ["*PARAMETER\n"] + [f"R {k},{_f(v)}\n" for k, v in parameters.items()]
        vm += ["*INCLUDE\n", "Parameters.k\n"]
    for fn in dict.fromkeys(list(_SHARED_FILES) + section_files + ["Others.k", "Contact.k"]):
        if fn in files and fn != "Vehicle_Main.k":
            vm += ["*INCLUDE\n", fn + "\n"]
    vm += files.pop("Vehicle_Main.k", []) + ["*END\n"]
    mainl = ["*KEYWORD\n", "$ written by warpcrash; units as the model's (default mm, ms, kg, kN, GPa)\n",
             "*INCLUDE\n", "Vehicle_Main.k\n"]
    if "Road_Main.k" in files:
        mainl += ["*INCLUDE\n", "Road_Main.k\n"]
    mainl += files.pop(main, []) + ["*END\n"]
    written = [main, "Vehicle_Main.k"]
    for fn, lines in [(main, mainl), ("Vehicle_Main.k", vm)] + sorted(files.items()):
        if fn not in (main, "Vehicle_Main.k"):
            lines = ["*KEYWORD\n"] + lines + ["*END\n"]
            written.append(fn)
        with open(os.path.join(out_dir, fn), "w") as fh:
            fh.writelines(lines)
    return written


def _wall_cards(w, sid: int) -> list:
    """Keyword cards of one analytic rigid wall (planar, finite, moving planar, cylinder, box prism)."""
    p, n = np.asarray(w.point, float), np.asarray(w.normal, float)
    if w.kind in ("planar", "planar_finite"):
        finite = w.kind == "planar_finite"
        cards = [_row(w.wid), _row(sid), _row(*p, *(p + n), w.friction)]
        if finite:  # head of the edge vector l, LENL, LENM
            cards.append(_row(*(p + np.asarray(w.e1, float)), w.length, w.radius))
        if w.mass > 0.0:
            cards.append(_row(w.mass, float(np.dot(w.velocity, n))))
        name = "*RIGIDWALL_PLANAR" + ("_FINITE" if finite else "") + ("_MOVING" if w.mass > 0.0 else "") + "_ID\n"
        return [name] + cards
    if w.kind == "cylinder":
        return ["*RIGIDWALL_GEOMETRIC_CYLINDER_ID\n", _row(w.wid), _row(sid), _row(*p, *(p + n), w.friction),
                _row(w.radius, w.length)]
    # prism: LS-DYNA's box only (tail at a corner of the base face, normal n, edge l = axis, m = n x l)
    P = np.asarray(w.outline, float)
    rect = len(P) == 4
    if rect:
        ea, eb = P[1] - P[0], P[3] - P[0]
        rect = abs(np.dot(ea, eb)) <= 1e-9 * np.dot(ea, ea) and np.allclose(P[2], P[1] + eb)
    if not rect:
        raise InputError(f"*RIGIDWALL {w.wid}: a non-rectangular prism profile has no LS-DYNA keyword "
                         "(model it as a rigid shell part, warpcrash.barriers)")
    e1 = np.asarray(w.e1, float)
    e2 = np.cross(n, e1)
    to3 = lambda q: q[0] * e1 + q[1] * e2  # noqa: E731
    D2 = to3(eb) / np.linalg.norm(eb)
    tail = p + to3(P[1])
    nrm = -D2
    return ["*RIGIDWALL_GEOMETRIC_PRISM_ID\n", _row(w.wid), _row(sid), _row(*tail, *(tail + nrm), w.friction),
            _row(*n, w.length, np.linalg.norm(ea), np.linalg.norm(eb))]


def _contact_cards(con: dict) -> list:
    """Cards 2, 3 and A of an automatic contact: FS FD DC VC VDC, SFS SFM, SOFT SOFSCL; with IGNORE
    also cards B (defaults) and C (IGAP IGNORE)."""
    out = [_row(con["friction"], con["fd"], con["dc"], con.get("vc", 0.0), con["vdc"]), _row(con["sfs"], con["sfm"]),
           _row(con["soft"], con["sofscl"])]
    if con.get("ignore", 0):
        out += [_row(0.0), _row(0, con["ignore"])]
    return out
