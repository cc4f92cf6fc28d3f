"""Result files of a run, LS-DYNA ASCII database style, as CSV with units in the header.

glstat.csv  time, dt, kinetic, internal, hourglass, damping, sliding, external_work, eroded_internal,
            total, energy_ratio, added_mass
rcforc.csv  time, contact_id, fx fy fz, side                 (contact force on each side: side 1 the
            slave nodes, side 2 the master segments = minus side 1)
matsum.csv  time, part_id, internal, kinetic, hourglass, added_mass (mass scaling)
nodout.csv  time, node_id, x y z, vx vy vz, ax ay az        (*DATABASE_HISTORY_NODE nodes)
rwforc.csv  time, wall_id, fx fy fz, normal                 (force on the wall)
spcforc.csv time, fx fy fz, mx my mz                        (*BOUNDARY_SPC reactions summed over the
            constrained nodes: the force and nodal moment the constraints apply to the model)
swforc.csv  time, weld_id, normal, shear, failed, fail_time  (*CONSTRAINED_SPOTWELD; fail_time -1 intact;
            once failed, normal and shear are the forces at failure)
deforc.csv  time, element_id, force                          (discrete elements, tension positive)
jntforc.csv time, joint_id, fx fy fz                         (penalty joint force, summed over its pairs)
mass_report.txt  masses per part and rigid body, total, centre of gravity (at the start)

Energies are read back and summed on the host (float64) only at output frames; the cycle never
waits for them. Energies refer to t^n (the last force evaluation); nodout positions to t^{n+1}.
"""
from __future__ import annotations

import csv
import json
import os
from dataclasses import dataclass

import numpy as np

from ..model import Model, State


@dataclass
class EnergySnapshot:
    time: float
    dt: float
    kinetic: float
    internal: float
    hourglass: float
    damping: float
    sliding: float
    external_work: float
    eroded_internal: float
    added_mass: float
    cycle: int
    part_internal: np.ndarray
    part_kinetic: np.ndarray
    part_hourglass: np.ndarray

    @property
    def total(self) -> float:
        return self.kinetic + self.internal + self.hourglass + self.damping + self.sliding + self.eroded_internal


def energy_snapshot(model: Model, s: State) -> EnergySnapshot:
    """Energy balance of a state (host reduction in float64)."""
    dt = s.dt.numpy().astype(np.float64)
    t_new = float(s.time.numpy()[0])
    ha = 0.5 * (dt[0] + dt[1])
    m = model.node_mass_host if model.node_mass_kinetic is None else model.node_mass_kinetic  # tied slaves' mass is their segments'
    v = s.v.numpy()
    a = s.a.numpy().astype(np.float64)
    # KE^n = 1/2 m v^{n-1/2} . v^{n+1/2}: the energy conserved by the leapfrog scheme
    v_old = v - ha * a
    ke_node = 0.5 * m * np.einsum("ij,ij->i", v_old, v)
    if model.has_rotations:
        w = s.omega.numpy().astype(np.float64)
        w_old = w - ha * s.alpha.numpy().astype(np.float64)
        ke_node = ke_node + 0.5 * model.inertia_host * np.einsum("ij,ij->i", w_old, w)
    npart = max(len(model.part_ids), 1)
    part_ie = np.zeros(npart)
    part_hg = np.zeros(npart)
    eroded = 0.0
    if model.hex_count:
        ie = s.ie.numpy()
        hge = s.hge.numpy()
        failed = s.failed.numpy() != 0
        part_ie += np.bincount(model.hex_part_host[~failed], weights=ie[~failed], minlength=npart)
        part_hg += np.bincount(model.hex_part_host, weights=hge, minlength=npart)
        eroded = float(ie[failed].sum())
    if model.discrete_count:
        part_ie += np.bincount(model.d_part, weights=s.d_ie.numpy(), minlength=npart)
    if model.shell_count:
        ie = s.sh_ie.numpy()
        failed = s.sh_failed.numpy() != 0
        part_ie += np.bincount(model.sh_part_host[~failed], weights=ie[~failed], minlength=npart)
        part_hg += np.bincount(model.sh_part_host, weights=s.sh_hge.numpy(), minlength=npart)
        eroded += float(ie[failed].sum())
    if model.beam_count:
        ie = s.bm_ie.numpy()
        failed = s.bm_failed.numpy() != 0
        part_ie += np.bincount(model.bm_part_host[~failed], weights=ie[~failed], minlength=npart)
        eroded += float(ie[failed].sum())
    rb_ke = rb_work = 0.0
    if model.rigid_count:
        # rigid-body nodes carry no kinetic energy of their own: the bodies' (element-integrated
        # mass and inertia) replaces it
        ke_node = np.where(model.rigid.node_body >= 0, 0.0, ke_node)
        body_ke = s.rb_ke.numpy()
        rb_ke, rb_work = float(body_ke.sum()), float(s.rb_ext_work.numpy().sum())
    sn, sp, frac = model.node_part_share
    part_ke = np.bincount(sp, weights=ke_node[sn] * frac, minlength=npart) if len(sn) else np.zeros(npart)
    if model.rigid_count:
        fp = model.rigid.first_part
        np.add.at(part_ke, fp[fp >= 0], body_ke[fp >= 0])
    # moving rigid walls: their kinetic energy and the work the nodes did on them
    wall_ke = wall_work = 0.0
    if len(model.wall_ids):
        wall_ke = float(s.wall_ke.numpy().sum())
        wall_work = float(s.wall_work.numpy().sum())
    return EnergySnapshot(
        time=t_new - dt[1],
        dt=float(dt[1]),
        kinetic=float(ke_node.sum()) + wall_ke + rb_ke,
        internal=float(part_ie.sum()),
        hourglass=float(part_hg.sum()),
        damping=float(s.damp_work.numpy().sum()),
        sliding=-(float(s.contact_work.numpy().sum()) + float(s.tpen_rot_work.numpy().sum())) if model.has_sliding else 0.0,
        external_work=float(s.ext_work.numpy().sum()) + wall_work + rb_work,
        eroded_internal=eroded,
        added_mass=float(model.added_mass_per_part.sum()),
        cycle=int(s.cycle.numpy()[0]),
        part_internal=part_ie,
        part_kinetic=part_ke,
        part_hourglass=part_hg,
    )


class ResultWriter:
    """Writes the result files of one run into ``out_dir``."""

    def __init__(self, model: Model, out_dir: str):
        self.model = model
        self.out_dir = out_dir
        os.makedirs(out_dir, exist_ok=True)
        u = model.units
        e, t = u.energy, u.time
        self.e0: float | None = None
        self.last: EnergySnapshot | None = None
        self.rows = 0
        self._files = {}
        from .mass_report import format_mass_report, mass_report

        with open(os.path.join(out_dir, "mass_report.txt"), "w") as fh:  # as d3hsp's mass summary
            fh.write(format_mass_report(mass_report(model), dict(zip(map(int, model.part_ids), model.part_titles))))
        self._glstat = self._open(
            "glstat.csv",
            [f"time[{t}]", f"dt[{t}]", f"kinetic[{e}]", f"internal[{e}]", f"hourglass[{e}]", f"damping[{e}]",
             f"sliding[{e}]", f"external_work[{e}]", f"eroded[{e}]", f"total[{e}]", "energy_ratio[-]", f"added_mass[{u.mass}]", "cycle"],
        )
        self._matsum = self._open("matsum.csv", [f"time[{t}]", "part_id", f"internal[{e}]", f"kinetic[{e}]", f"hourglass[{e}]",
                                                  f"added_mass[{u.mass}]"])
        self._nodout = None
        if len(model.history_nodes):
            L, V, A = u.length, u.velocity, u.acceleration
            self._nodout = self._open(
                "nodout.csv",
                [f"time[{t}]", "node_id", f"x[{L}]", f"y[{L}]", f"z[{L}]", f"vx[{V}]", f"vy[{V}]", f"vz[{V}]",
                 f"ax[{A}]", f"ay[{A}]", f"az[{A}]"],
            )
        self._rcforc = None
        if model.contacts:
            F = u.force
            self._rcforc = self._open("rcforc.csv", [f"time[{t}]", "contact_id", f"fx[{F}]", f"fy[{F}]", f"fz[{F}]", "side[-]"])
        F = u.force
        self._swforc = self._open("swforc.csv", [f"time[{t}]", "weld_id", f"normal[{F}]", f"shear[{F}]", "failed",
                                                 f"fail_time[{t}]"]) if model.weld_count else None
        self._deforc = self._open("deforc.csv", [f"time[{t}]", "element_id", f"force[{F}]"]) if model.discrete_count else None
        self._jntforc = self._open("jntforc.csv", [f"time[{t}]", "joint_id", f"fx[{F}]", f"fy[{F}]", f"fz[{F}]"]) \
            if model.joint_pair_count else None
        self._spcforc = None
        if len(model.spc_nodes):
            M = f"{u.force} {u.length}"
            self._spcforc = self._open("spcforc.csv", [f"time[{t}]", f"fx[{F}]", f"fy[{F}]", f"fz[{F}]", f"mx[{M}]",
                                                      f"my[{M}]", f"mz[{M}]"])
        self._rwforc = None
        if len(model.wall_ids):
            F = u.force
            self._rwforc = self._open("rwforc.csv", [f"time[{t}]", "wall_id", f"fx[{F}]", f"fy[{F}]", f"fz[{F}]", f"normal[{F}]"])

    def _open(self, name: str, header: list[str]):
        fh = open(os.path.join(self.out_dir, name), "w", newline="")
        w = csv.writer(fh)
        w.writerow(header)
        self._files[name] = fh
        return w

    def energy_ratio(self, snap: EnergySnapshot) -> float:
        if self.e0 is None:
            self.e0 = snap.total - snap.external_work
        denom = self.e0 + snap.external_work
        scale = max(abs(self.e0), abs(snap.external_work), abs(snap.total), 1e-30)
        if abs(denom) <= 1e-12 * scale or scale <= 1e-30:
            return 1.0
        return snap.total / denom

    def write(self, s: State) -> EnergySnapshot:
        """Append one output frame; returns its energy snapshot."""
        m = self.model
        snap = energy_snapshot(m, s)
        ratio = self.energy_ratio(snap)
        self._glstat.writerow([f"{snap.time:.9g}", f"{snap.dt:.6g}", f"{snap.kinetic:.9g}", f"{snap.internal:.9g}",
                               f"{snap.hourglass:.9g}", f"{snap.damping:.9g}", f"{snap.sliding:.9g}", f"{snap.external_work:.9g}",
                               f"{snap.eroded_internal:.9g}", f"{snap.total:.9g}", f"{ratio:.9g}",
                               f"{snap.added_mass:.9g}", snap.cycle])
        for p, pid in enumerate(m.part_ids):
            self._matsum.writerow([f"{snap.time:.9g}", int(pid), f"{snap.part_internal[p]:.9g}",
                                   f"{snap.part_kinetic[p]:.9g}", f"{snap.part_hourglass[p]:.9g}",
                                   f"{m.added_mass_per_part[p]:.9g}"])
        t_new = float(s.time.numpy()[0])
        if self._nodout is not None:
            idx = m.history_nodes
            x, v, a = s.x.numpy()[idx], s.v.numpy()[idx], s.a.numpy()[idx]
            for k, i in enumerate(idx):
                self._nodout.writerow([f"{t_new:.9g}", int(m.node_ids[i]), *(f"{c:.12g}" for c in x[k]),
                                       *(f"{c:.9g}" for c in v[k]), *(f"{c:.9g}" for c in a[k])])
        if self._rcforc is not None:
            for c, cf in zip(m.contacts, s.contact_force):
                fs = cf.numpy().astype(np.float64)
                if c.sided:  # surface to surface: a master node's force acts on the slave side reversed
                    fs = fs * np.where(c.slave_side_host == 0, 1.0, -1.0)[:, None]
                F = fs.sum(axis=0)  # on the slave side
                self._rcforc.writerow([f"{snap.time:.9g}", c.cid, *(f"{v:.9g}" for v in F), 1])
                self._rcforc.writerow([f"{snap.time:.9g}", c.cid, *(f"{-v:.9g}" for v in F), 2])
        if self._swforc is not None:
            fn, fs, fl, ft = s.weld_fn.numpy(), s.weld_fs.numpy(), s.weld_failed.numpy(), s.weld_fail_time.numpy()
            for k, wid in enumerate(m.constraints["weld_ids"]):
                self._swforc.writerow([f"{snap.time:.9g}", int(wid), f"{fn[k]:.9g}", f"{fs[k]:.9g}", int(fl[k]),
                                       f"{ft[k] if fl[k] else -1.0:.9g}"])
        if self._deforc is not None:
            for eid, fv in zip(m.discrete_ids, s.d_force.numpy()):
                self._deforc.writerow([f"{snap.time:.9g}", int(eid), f"{fv:.9g}"])
        if self._jntforc is not None:
            jf = s.joint_force.numpy().astype(np.float64)
            ids = m.constraints["joint_pair_id"]
            for jid in dict.fromkeys(ids.tolist()):
                F = jf[ids == jid].sum(axis=0)
                self._jntforc.writerow([f"{snap.time:.9g}", int(jid), *(f"{c:.9g}" for c in F)])
        if self._spcforc is not None:
            F, Mo = spc_reaction_totals(m, s)
            self._spcforc.writerow([f"{snap.time:.9g}", *(f"{c:.9g}" for c in F), *(f"{c:.9g}" for c in Mo)])
        if self._rwforc is not None:
            for wid, F, normal in wall_force_totals(m, s):
                self._rwforc.writerow([f"{snap.time:.9g}", int(wid), *(f"{c:.9g}" for c in F), f"{normal:.9g}"])
        self.rows += 1
        self.last = snap
        self.last_ratio = ratio
        return snap

    def flush(self) -> None:
        for fh in self._files.values():
            fh.flush()

    def close(self, summary: dict) -> None:
        for fh in self._files.values():
            fh.close()
        with open(os.path.join(self.out_dir, "summary.json"), "w") as fh:
            json.dump(summary, fh, indent=2)


def wall_force_totals(model: Model, s: State) -> list:
    """[(wall id, force on the wall (3,), normal force)] [kN]: planar walls (finite or not) the
    compression along the normal, solid walls (cylinder, prism) the magnitude of the force."""
    if not len(model.wall_ids):
        return []
    wf = s.wall_force.numpy().astype(np.float64)
    normals = model.wall_normal.numpy()
    kinds = model.wall_kind.numpy()
    out = []
    for w, wid in enumerate(model.wall_ids):
        F = wf[w].sum(axis=0)
        fn = -np.dot(F, normals[w]) if kinds[w] in (0, 3) else np.linalg.norm(F)
        out.append((int(wid), F, float(fn)))
    return out


def spc_reaction_totals(model: Model, s: State) -> tuple[np.ndarray, np.ndarray]:
    """Sum of the *BOUNDARY_SPC reactions at t^n over the constrained nodes: force [kN] and nodal
    moment [kN mm] that the constraints apply to the model (at rest they balance the loads)."""
    idx = model.spc_nodes
    F = s.spc_force.numpy()[idx].astype(np.float64).sum(axis=0) if len(idx) else np.zeros(3)
    Mo = np.zeros(3)
    if len(idx) and s.spc_moment.shape[0] == model.node_count:
        Mo = s.spc_moment.numpy()[idx].astype(np.float64).sum(axis=0)
    return F, Mo


def read_csv(path: str) -> tuple[list[str], np.ndarray]:
    """Read one of our result CSVs: (header names without units, float array)."""
    with open(path) as fh:
        r = csv.reader(fh)
        header = next(r)
        rows = [[float(c) for c in row] for row in r]
    names = [h.split("[")[0] for h in header]
    return names, np.asarray(rows, dtype=np.float64).reshape(-1, len(header))


def element_results(model: Model, s: State) -> dict:
    """Per-element result fields for results files and colouring (host arrays, element order):
    solids: von Mises [GPa], effective plastic strain, failed; shells: mid-surface von Mises,
    largest plastic strain through the thickness, thickness [mm], failed; beams: largest plastic
    strain over the section, failed."""
    out = {}
    if model.hex_count:
        st = s.stress.numpy().astype(np.float64)
        out["solid"] = dict(ids=model.hex_ids, von_mises=_von_mises(st), eps_p=s.eps_p.numpy(), failed=s.failed.numpy())
    if model.shell_count:
        nip = model.part_nip.numpy()[model.sh_part_host]
        rows = model.shell_point_rows()
        st = s.sh_stress.numpy().astype(np.float64).T  # (rows, 6)
        ep = s.sh_eps_p.numpy()
        mid = rows[np.arange(len(nip)), nip // 2]
        ep_max = np.where(rows >= 0, ep[np.maximum(rows, 0)], -np.inf).max(axis=1)
        out["shell"] = dict(ids=model.shell_ids, von_mises=_von_mises(st[mid]), eps_p=ep_max,
                            thickness=s.sh_thick.numpy(), failed=s.sh_failed.numpy())
    if model.beam_count:
        cnt = model.part_sp_count.numpy()[model.bm_part_host]
        off = model.bm_sp_offset.numpy()
        ep = s.bm_eps_p.numpy()
        out["beam"] = dict(ids=model.beam_ids, eps_p=np.maximum.reduceat(ep[: off[-1] + cnt[-1]], off), failed=s.bm_failed.numpy())
    return out


def _von_mises(st: np.ndarray) -> np.ndarray:
    sxx, syy, szz, sxy, syz, szx = st.T
    return np.sqrt(0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2) + 3.0 * (sxy**2 + syz**2 + szx**2))
