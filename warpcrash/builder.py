"""ModelBuilder: host-side (numpy) assembly of a model with LS-DYNA style user ids.

``finalize(device)`` checks the input, computes lumped masses (and mass scaling) and uploads a
:class:`~warpcrash.model.Model`. Every error names the keyword, part, element or material at fault.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import warnings

import numpy as np
import warp as wp

from .errors import InputError
from .kernels import discrete as kd
from .kernels import materials as km
from .kernels.materials import MaterialTable
from .kernels.solid_hex import hex_setup
from .model import Controls, Model, UnitSystem

HG_DEFAULT_TYPE = 1  # LS-DYNA IHQ default: standard viscous
HG_DEFAULT_QM = 0.1


def mass_scaling_factor(tau: np.ndarray, target: float, beta=0.0, uniform: bool = False) -> np.ndarray:
    """*CONTROL_TIMESTEP DT2MS: the density factor that brings an element's stable dt =
    sqrt(tau^2 + beta^2) - beta (tau = L / c, ~ sqrt(rho); beta the stiffness damping, 0 without)
    to ``target``, i.e. tau^2 -> target (target + 2 beta): LS-DYNA's DT2MS < 0 only where dt is
    below (elsewhere 1), DT2MS > 0 (``uniform``) everywhere, mass taken away where dt is above.
    1 everywhere for target 0. Rigid parts pass tau = inf (1)."""
    tau = np.asarray(tau, np.float64)
    beta = np.broadcast_to(np.asarray(beta, np.float64), tau.shape)
    f = np.ones_like(tau)
    if target > 0.0:
        sel = np.isfinite(tau) if uniform else np.sqrt(tau**2 + beta**2) - beta < target
        f[sel] = target * (target + 2.0 * beta[sel]) / tau[sel] ** 2
    return f


@dataclass
class Material:
    mid: int
    law: int
    keyword: str
    params: dict
    curve: int | None = None


@dataclass
class Part:
    pid: int
    secid: int
    mid: int
    hgid: int | None = None
    title: str = ""


@dataclass
class RigidWall:
    wid: int
    point: tuple
    normal: tuple  # plane normal (allowed side) or axis of a solid
    nodes: np.ndarray | None  # node ids; None = all nodes
    friction: float = 0.0
    kind: str = "planar"  # planar, planar_finite, cylinder, prism
    e1: tuple = (1.0, 0.0, 0.0)  # prism profile u axis (normal to the axis); finite plane: its edge l
    radius: float = 0.0  # cylinder radius; finite plane: LENM (along m = n x l)
    length: float = 0.0  # cylinder / prism length; finite plane: LENL (along l)
    profile: list = field(default_factory=list)  # prism half-planes (n_u, n_v, c), n unit outward
    mass: float = 0.0  # moving planar wall
    velocity: tuple = (0.0, 0.0, 0.0)
    outline: np.ndarray | None = None  # prism profile vertices (u, v), for output and export


@dataclass
class PrescribedVelocity:
    nodes: np.ndarray
    dof: int  # 1, 2, 3 = x, y, z
    lcid: int
    scale: float
    vad: int = 0  # LS-DYNA VAD: 0 velocity, 1 acceleration, 2 displacement


CONTACT_SIZE_CLASSES = 4  # segment size classes of a contact interface (ratio 2 in diagonal)


SHELL_POINT_GROUP = 32  # shells whose integration points are interleaved (one warp of shell threads)


def shell_point_rows(nips: np.ndarray, group: int = SHELL_POINT_GROUP):
    """Rows of the shells' through-thickness points in the point arrays (stress, eps_p, ...):
    point k of shell e at row offset[e] + k stride[e]. Shells go in aligned windows of ``group``
    (the threads of one warp); each run of equal point count in a window stores its g shells'
    point k in g consecutive rows (stride g), so a warp reads and writes each point's data in
    one contiguous piece. Returns (offset, stride, shell of each row); no row is left unused."""
    n = len(nips)
    if n == 0:
        z = np.zeros(0, np.int32)
        return z, z, z
    e = np.arange(n)
    first = (e % group == 0) | np.concatenate([[True], nips[1:] != nips[:-1]])
    run = np.cumsum(first) - 1
    start = e[first]
    length = np.diff(np.append(start, n))
    base = np.concatenate([[0], np.cumsum(length * nips[start])[:-1]])
    offset = (base[run] + e - start[run]).astype(np.int32)
    stride = length[run].astype(np.int32)
    owner = np.repeat(e, nips)
    k = np.arange(len(owner)) - np.repeat(np.cumsum(nips) - nips, nips)
    shell = np.empty(len(owner), np.int32)
    shell[offset[owner] + k * stride[owner]] = owner
    return offset, stride, shell


def part_element_nodes(pidx, *tables) -> np.ndarray:
    """The node indices of the elements of part indices ``pidx``; tables: (connectivity, part
    index per element) pairs (shells, solids, beams)."""
    rows = [np.asarray(conn)[np.isin(part, pidx)].reshape(-1) for conn, part in tables if len(conn)]
    return np.unique(np.concatenate(rows + [np.zeros(0, np.int64)])).astype(np.int64)


def slope_curve(x, y):
    """The velocity curve of a displacement curve (x, y): its slope, constant on each interval
    (two points per interval, the second 1e-6 of it before the next point, so the abscissae
    increase strictly), 0 before the first point and after the last (the displacement holds; flat
    segments there, since curves extrapolate their end segments)."""
    x, y = np.asarray(x, np.float64), np.asarray(y, np.float64)
    if len(x) < 2:
        return np.array([0.0]), np.array([0.0])
    dx = np.diff(x)
    v = np.divide(np.diff(y), dx, out=np.zeros(len(dx)), where=dx > 0.0)
    keep = dx > 0.0
    xs, vs = [], []
    for a, b, s in zip(x[:-1][keep], x[1:][keep], v[keep]):
        eps = 1e-6 * (b - a)
        xs += [a + eps if xs else a, b - eps]
        vs += [s, s]
    span = x[-1] - x[0]
    xs += [x[-1] + 1e-6 * span, x[-1] + 1e6 * span]  # a flat end: curves extrapolate their last segment
    vs += [0.0, 0.0]
    if x[0] > 0.0:
        xs[:0] = [x[0] - 1e6 * span, x[0] - 1e-6 * span]
        vs[:0] = [0.0, 0.0]
    return np.asarray(xs), np.asarray(vs)


class ModelBuilder:
    """Collects nodes, elements, parts, materials, sets, loads and controls (host, numpy)."""

    def __init__(self, units: UnitSystem | None = None):
        self.units = units or UnitSystem()
        self.controls = Controls()
        self._node_ids: list[np.ndarray] = []
        self._node_xyz: list[np.ndarray] = []
        self.curves: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self.tables: dict[int, tuple[np.ndarray, list[int]]] = {}  # *DEFINE_TABLE: values, their curve ids
        self.materials: dict[int, Material] = {}
        self.sections: dict[int, dict] = {}
        self.hourglass: dict[int, tuple[int, float]] = {}
        self.parts: dict[int, Part] = {}
        self.stiffness_damping: dict[int, float] = {}  # part id -> Rayleigh beta (*DAMPING_PART_STIFFNESS)
        self._hex_ids: list[np.ndarray] = []
        self._hex_part: list[np.ndarray] = []
        self._hex_conn: list[np.ndarray] = []
        self._sh_ids: list[np.ndarray] = []
        self._sh_part: list[np.ndarray] = []
        self._sh_conn: list[np.ndarray] = []
        self._bm_ids: list[np.ndarray] = []
        self._bm_part: list[np.ndarray] = []
        self._bm_conn: list[np.ndarray] = []
        self._bm_orient: list[np.ndarray] = []
        self._loads: list = []
        self._pressures: list = []  # (shell ids or None, part ids or None, lcid, scale)
        self._seg_pressures: list = []  # (segments (k, 4) node ids, lcid, scale, keyword)
        self._d_ids: list[int] = []
        self._d_part: list[int] = []
        self._d_nodes: list[tuple[int, int]] = []
        self._d_opts: list[tuple[float, float]] = []  # (S force scale, OFFSET initial deflection)
        self._masses: list[tuple[int, int, float]] = []
        self.node_sets: dict[int, np.ndarray] = {}
        self.part_sets: dict[int, np.ndarray] = {}
        self.shell_sets: dict[int, np.ndarray] = {}
        self.segment_sets: dict[int, np.ndarray] = {}  # sid -> (k, 4) node ids (a triangle: n4 = n3)
        # (nodes, 6 dof flags, frame): frame None (global axes) or a CID's frame (rows: local x, y, z)
        self._spc: list[tuple[np.ndarray | None, tuple, np.ndarray | None]] = []
        self._pv: list[PrescribedVelocity] = []
        self._init_v: list[tuple[np.ndarray | None, np.ndarray, np.ndarray | None, np.ndarray | None]] = []
        self.gravity = (0.0, 0.0, 0.0)
        self.gravity_lcid: int | None = None
        self.walls: list[RigidWall] = []
        self.contacts: list[dict] = []
        self.ties: list[dict] = []  # *CONTACT_TIED_NODES_TO_SURFACE
        self.history_nodes: list[int] = []
        self.rigid_merges: list[tuple[int, int]] = []  # *CONSTRAINED_RIGID_BODIES (master, slave part)
        self.rigid_mass_targets: dict[int, float] = {}  # rigid part -> mass [kg] (density scaled)
        self.part_inertia: dict[int, dict] = {}  # rigid part -> *PART_INERTIA mass, centre, inertia, velocities
        # deck export in include files (keyword_writer.write_files): part id -> file, and the
        # parameters written to Parameters.k (documentation: the mesh is already expanded)
        self.part_file: dict[int, str] = {}
        self.deck_parameters: dict[str, float] = {}
        self.rigid_motion: list[tuple[int, int, int, float, int]] = []  # prescribed rigid-body motions (pid, dof, lcid, scale, vad)
        self.rigid_loads: list[tuple[int, int, int, float]] = []  # *LOAD_RIGID_BODY (pid, dof, lcid, scale)
        self.nodal_rigid_bodies: list[tuple[int, np.ndarray]] = []  # *CONSTRAINED_NODAL_RIGID_BODY
        self.extra_nodes: list[tuple[int, np.ndarray]] = []  # *CONSTRAINED_EXTRA_NODES (part, nodes)
        self.joints: list[dict] = []  # *CONSTRAINED_JOINT_*
        self.spotwelds: list[dict] = []  # *CONSTRAINED_SPOTWELD
        self.joint_stiffness: list[dict] = []  # rotational spring/damper/stop between rigid bodies

    # ---------------------------------------------------------------- nodes, curves, sets
    def add_node(self, nid: int, x: float, y: float, z: float) -> None:
        self.add_nodes([nid], [[x, y, z]])

    def add_nodes(self, nids, xyz) -> None:
        """*NODE: ids (n,) and coordinates (n, 3) [mm]."""
        nids = np.asarray(nids, dtype=np.int64).reshape(-1)
        xyz = np.asarray(xyz, dtype=np.float64).reshape(-1, 3)
        if len(nids) != len(xyz):
            raise InputError(f"*NODE: {len(nids)} ids but {len(xyz)} coordinate rows")
        self._node_ids.append(nids)
        self._node_xyz.append(xyz)

    def add_curve(self, lcid: int, x, y, sfa: float = 1.0, sfo: float = 1.0, offa: float = 0.0, offo: float = 0.0) -> int:
        """*DEFINE_CURVE: abscissa scaled by SFA and offset OFFA, ordinate by SFO and OFFO."""
        x = np.asarray(x, dtype=np.float64) * sfa + offa
        y = np.asarray(y, dtype=np.float64) * sfo + offo
        if len(x) != len(y) or len(x) == 0:
            raise InputError(f"*DEFINE_CURVE {lcid}: needs matching, non-empty abscissa and ordinate")
        if np.any(np.diff(x) < 0.0):
            raise InputError(f"*DEFINE_CURVE {lcid}: abscissa values must increase")
        if lcid in self.curves or lcid in self.tables:
            raise InputError(f"*DEFINE_CURVE {lcid}: defined twice" + (" (a *DEFINE_TABLE has that id)" if lcid in self.tables else ""))
        self.curves[lcid] = (x, y)
        return lcid

    def add_table(self, tbid: int, values, curve_ids, sfa: float = 1.0, offa: float = 0.0) -> int:
        """*DEFINE_TABLE: one curve per value (for *MAT_024 LCSS: yield stress vs effective plastic
        strain at each strain rate [1/ms]; all values the natural log of the rate if the first is
        negative), values scaled by SFA and offset by OFFA. Tables and curves share one id space."""
        v = np.asarray(values, dtype=np.float64).reshape(-1) * sfa + offa
        ids = [int(c) for c in curve_ids]
        if tbid in self.tables or tbid in self.curves:
            raise InputError(f"*DEFINE_TABLE {tbid}: id defined twice (tables and curves share ids)")
        if len(v) == 0 or len(v) != len(ids):
            raise InputError(f"*DEFINE_TABLE {tbid}: needs one curve per value ({len(v)} values, {len(ids)} curves)")
        if not np.all(np.isfinite(v)) or np.any(np.diff(v) <= 0.0):
            raise InputError(f"*DEFINE_TABLE {tbid}: values must be finite and increase ({', '.join(f'{a:g}' for a in v)})")
        self.tables[tbid] = (v, ids)
        return tbid

    def add_node_set(self, sid: int, nids) -> int:
        """*SET_NODE_LIST."""
        self.node_sets[sid] = np.asarray(nids, dtype=np.int64).reshape(-1)
        return sid

    @staticmethod
    def _segment_rows(segments, keyword: str) -> np.ndarray:
        """Segments as (k, 4) node ids: quads, or triangles given by three nodes or with n4 = n3."""
        rows = [list(map(int, r)) for r in segments]
        for r in rows:
            if len(r) == 3:
                r.append(r[2])
            if len(r) != 4 or len(set(r)) < 3:
                raise InputError(f"{keyword}: segment {r} needs 3 or 4 distinct nodes")
        if not rows:
            raise InputError(f"{keyword}: no segments")
        return np.asarray(rows, dtype=np.int64).reshape(-1, 4)

    def add_segment_set(self, sid: int, segments) -> int:
        """*SET_SEGMENT: quads (n1, n2, n3, n4) or triangles (n4 = n3, or three nodes) by node id;
        each must be the face of a shell or of a solid element when a contact uses it."""
        self.segment_sets[sid] = self._segment_rows(segments, f"*SET_SEGMENT {sid}")
        return sid

    def _segments_of(self, segs, keyword: str):
        """Segments given as node ids (rows of 3 or 4) or {'set': sid} of a *SET_SEGMENT; None stays None."""
        if segs is None:
            return None
        if isinstance(segs, dict) and "set" in segs:
            if segs["set"] not in self.segment_sets:
                raise InputError(f"{keyword}: segment set {segs['set']} is not defined (*SET_SEGMENT)")
            return self.segment_sets[segs["set"]]
        return self._segment_rows(segs, keyword)

    @staticmethod
    def _rows_by_nodes(conn, rows=None) -> dict:
        """{sorted node indices of row r: r} over the rows ``rows`` of ``conn`` (default all): the
        lookup of a segment given by its nodes in any order."""
        rows = np.arange(len(conn)) if rows is None else rows
        return {tuple(k): int(r) for r, k in zip(rows, np.sort(np.asarray(conn)[rows], axis=1))}

    def add_part_set(self, sid: int, pids) -> int:
        """*SET_PART_LIST."""
        self.part_sets[sid] = np.asarray(pids, dtype=np.int64).reshape(-1)
        return sid

    # ---------------------------------------------------------------- materials, sections, parts
    def _add_material(self, mid: int, law: int, keyword: str, params: dict, curve: int | None = None) -> int:
        if mid in self.materials:
            raise InputError(f"{keyword} {mid}: material id defined twice")
        for k, val in params.items():
            if not np.isfinite(val):
                raise InputError(f"{keyword} {mid}: {k} is not a finite number")
        if "ro" in params and params["ro"] <= 0.0:
            raise InputError(f"{keyword} {mid}: density RO = {params['ro']} must be positive")
        if "e" in params and params["e"] <= 0.0:
            raise InputError(f"{keyword} {mid}: Young's modulus E = {params['e']} must be positive")
        if "pr" in params and not (-1.0 < params["pr"] < 0.5):
            raise InputError(f"{keyword} {mid}: Poisson's ratio PR = {params['pr']} must lie in (-1, 0.5)")
        self.materials[mid] = Material(mid, law, keyword, dict(params), curve)
        return mid

    def add_material_elastic(self, mid: int, ro: float, e: float, pr: float) -> int:
        """*MAT_ELASTIC (001): RO [kg/mm^3], E [GPa], PR."""
        return self._add_material(mid, 1, "*MAT_ELASTIC", dict(ro=ro, e=e, pr=pr))

    def add_material_piecewise_linear_plasticity(
        self, mid: int, ro: float, e: float, pr: float, sigy: float = 0.0, etan: float = 0.0, fail: float = 0.0, lcss: int | None = None,
        c: float = 0.0, p: float = 0.0, lcsr: int | None = None,
    ) -> int:
        """*MAT_PIECEWISE_LINEAR_PLASTICITY (024): yield curve LCSS (sigma_y vs eps_p) or SIGY + ETAN;
        FAIL effective plastic strain at which the element erodes (0: never); C [1/ms], P: the
        Cowper-Symonds strain-rate factor 1 + (eps_dot / C)^(1/P) on the yield stress, eps_dot the
        effective (deviatoric) strain rate of the cycle (LS-DYNA VP = 0; C = 0: rate independent);
        or LCSR, a curve of that factor vs the strain rate [1/ms] (it replaces C, P)."""
        if c < 0.0 or p < 0.0 or (c > 0.0 and p <= 0.0):
            raise InputError(f"*MAT_PIECEWISE_LINEAR_PLASTICITY {mid}: strain-rate parameters C = {c}, P = {p}: both > 0, or C = 0")
        if lcss is None and sigy <= 0.0:
            raise InputError(f"*MAT_PIECEWISE_LINEAR_PLASTICITY {mid}: needs SIGY > 0 or a yield curve LCSS")
        if etan < 0.0 or etan >= e:
            raise InputError(f"*MAT_PIECEWISE_LINEAR_PLASTICITY {mid}: ETAN = {etan} must lie in [0, E)")
        return self._add_material(
            mid, 24, "*MAT_PIECEWISE_LINEAR_PLASTICITY", dict(ro=ro, e=e, pr=pr, sigy=sigy, etan=etan, fail=fail, c=c, p=p, **({"lcsr": lcsr} if lcsr else {})), lcss
        )

    def add_material_plastic_kinematic(
        self, mid: int, ro: float, e: float, pr: float, sigy: float, etan: float = 0.0, beta: float = 0.0,
        src: float = 0.0, srp: float = 0.0, fs: float = 0.0,
    ) -> int:
        """*MAT_PLASTIC_KINEMATIC (003): bilinear J2 plasticity, SIGY and tangent ETAN, hardening
        BETA from kinematic (0: a back stress moves with the yield surface, Bauschinger effect) to
        isotropic (1); SRC [1/ms], SRP the Cowper-Symonds factor on the yield stress; FS the
        effective plastic strain at which the element erodes (0: never). BETA = 1 is MAT_024's
        isotropic return."""
        if not (0.0 <= beta <= 1.0):
            raise InputError(f"*MAT_PLASTIC_KINEMATIC {mid}: BETA = {beta} must lie in [0, 1]")
        if sigy <= 0.0:
            raise InputError(f"*MAT_PLASTIC_KINEMATIC {mid}: SIGY = {sigy} must be > 0")
        if beta == 1.0:
            return self.add_material_piecewise_linear_plasticity(mid, ro, e, pr, sigy, etan, fs, None, src, srp)
        if src < 0.0 or srp < 0.0 or (src > 0.0 and srp <= 0.0):
            raise InputError(f"*MAT_PLASTIC_KINEMATIC {mid}: strain-rate parameters SRC = {src}, SRP = {srp}: both > 0, or SRC = 0")
        if etan < 0.0 or etan >= e:
            raise InputError(f"*MAT_PLASTIC_KINEMATIC {mid}: ETAN = {etan} must lie in [0, E)")
        return self._add_material(mid, 3, "*MAT_PLASTIC_KINEMATIC",
                                  dict(ro=ro, e=e, pr=pr, sigy=sigy, etan=etan, fail=fs, c=src, p=srp, beta=beta))

    def add_material_crushable_foam(self, mid: int, ro: float, e: float, pr: float, lcid: int, tsc: float = 0.0, damp: float = 0.1) -> int:
        """*MAT_CRUSHABLE_FOAM (063): LCID yield stress vs volumetric strain (1 - V/V0), TSC tension
        cutoff [GPa], DAMP viscous damping coefficient (0.05..0.5 recommended)."""
        return self._add_material(mid, 63, "*MAT_CRUSHABLE_FOAM", dict(ro=ro, e=e, pr=pr, tsc=tsc, damp=damp), lcid)

    def add_material_rigid(self, mid: int, ro: float, e: float = 210.0, pr: float = 0.3, cmo: int = 0,
                           con1: int = 0, con2: int = 0) -> int:
        """*MAT_RIGID (020): RO, E, PR (E, PR only for contact stiffness); CMO = 1 with CON1 / CON2
        constrains the body's global translations / rotations (0 free, 1 x, 2 y, 3 z, 4 xy, 5 yz,
        6 zx, 7 all)."""
        key = "*MAT_RIGID"
        if cmo not in (0, 1):
            raise InputError(f"{key} {mid}: CMO = {cmo} is not supported (0, or 1: global constraints)")
        for name, v in (("CON1", con1), ("CON2", con2)):
            if int(v) != v or not (0 <= v <= 7):
                raise InputError(f"{key} {mid}: {name} = {v} must be an integer 0..7")
        if cmo == 0:
            con1 = con2 = 0
        return self._add_material(mid, 20, key, dict(ro=ro, e=e, pr=pr, con1=int(con1), con2=int(con2)))

    def add_material_null(self, mid: int, ro: float, e: float = 0.0, pr: float = 0.0) -> int:
        """*MAT_NULL (009) for shells: RO gives them mass, they carry no stress and set no time
        step; YM (``e``), PR only for their contact stiffness (SOFT = 0), as LS-DYNA's null shells
        (contact skins over solids, light cover panels). Solids need an equation of state: refused."""
        if e < 0.0:
            raise InputError(f"*MAT_NULL {mid}: YM = {e} must be >= 0")
        return self._add_material(mid, 9, "*MAT_NULL", dict(ro=ro, e=e, pr=pr) if e > 0.0 else dict(ro=ro))

    def set_rigid_part_mass(self, pid: int, mass: float) -> None:
        """Give rigid part ``pid`` the mass ``mass`` [kg] by scaling its density over its elements (as
        the seed's ENGMAS, GBXMASS, CARGMASS, BOXnMASS parameters set densities)."""
        if mass <= 0.0:
            raise InputError(f"*PART {pid}: target mass must be > 0")
        self.rigid_mass_targets[int(pid)] = float(mass)

    def set_part_inertia(self, pid: int, mass: float, center, inertia, velocity=(0.0, 0.0, 0.0),
                         omega=(0.0, 0.0, 0.0), node: int = 0) -> None:
        """*PART_INERTIA of rigid part ``pid``: its body's mass TM [kg], centre (XC, YC, ZC) [mm] (or
        the position of ``node`` NODEID when given) and inertia tensor about the centre in global
        axes, (IXX, IXY, IXZ, IYY, IYZ, IZZ) [kg mm^2], instead of those of its elements; the body
        starts with ``velocity`` (VTX..VTZ) [mm/ms] and ``omega`` (VRX..VRZ) [rad/ms] at the centre
        when either is nonzero (else from the nodes' initial velocities). The part must be a body of
        its own (not merged by *CONSTRAINED_RIGID_BODIES)."""
        key = f"*PART_INERTIA {pid}"
        I6 = np.asarray(inertia, np.float64).reshape(-1)
        if I6.shape != (6,):
            raise InputError(f"{key}: inertia needs the six components IXX IXY IXZ IYY IYZ IZZ")
        Ixx, Ixy, Ixz, Iyy, Iyz, Izz = I6
        I = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
        ev = np.linalg.eigvalsh(I)
        if mass <= 0.0:
            raise InputError(f"{key}: TM = {mass:g} must be > 0")
        if ev.min() <= 0.0 or ev.max() > ev.sum() - ev.max() + 1e-9 * ev.max():
            raise InputError(f"{key}: the inertia tensor is not positive definite or breaks the triangle "
                             f"inequality of a real body (principal values {', '.join(f'{v:.4g}' for v in ev)})")
        self.part_inertia[int(pid)] = dict(mass=float(mass), center=tuple(float(v) for v in center), inertia=I,
                                           velocity=tuple(float(v) for v in velocity),
                                           omega=tuple(float(v) for v in omega), node=int(node))

    def merge_rigid_bodies(self, pidm: int, pids: int) -> None:
        """*CONSTRAINED_RIGID_BODIES: rigid part ``pids`` moves with rigid part ``pidm``."""
        self.rigid_merges.append((int(pidm), int(pids)))

    def add_nodal_rigid_body(self, pid: int, nodes) -> int:
        """*CONSTRAINED_NODAL_RIGID_BODY: the nodes (ids or {'set': sid}) move as one rigid body with
        the nodes' masses."""
        self.nodal_rigid_bodies.append((int(pid), self._nodes_of(nodes, f"*CONSTRAINED_NODAL_RIGID_BODY {pid}")))
        return pid

    def add_extra_nodes(self, pid: int, nodes) -> None:
        """*CONSTRAINED_EXTRA_NODES: the nodes move with rigid part ``pid`` (their masses join it)."""
        self.extra_nodes.append((int(pid), self._nodes_of(nodes, f"*CONSTRAINED_EXTRA_NODES {pid}")))

    def add_joint(self, jid: int, kind: str, nodes, rps: float = 1.0, damp: float = 1.0) -> int:
        """*CONSTRAINED_JOINT_SPHERICAL (nodes N1 N2), _REVOLUTE (N1 N2 N3 N4: pairs N1-N2 and N3-N4 on
        the axis), _CYLINDRICAL (as revolute, the pairs also free along the axis N1 -> N3) or
        _TRANSLATIONAL (N1..N6: three pairs, free along N1 -> N3): penalty springs
        k = 0.1 RPS m* / dt^2 between the pairs (node ids; N1, N3, N5 on the first body), damped
        with DAMP x their critical damping (the joint's violation only)."""
        need = {"spherical": 2, "revolute": 4, "cylindrical": 4, "translational": 6}
        key = f"*CONSTRAINED_JOINT_{kind.upper()} {jid}"
        if kind not in need:
            raise InputError(f"*CONSTRAINED_JOINT {jid}: kind {kind!r} unknown (spherical, revolute, cylindrical, translational)")
        nodes = [int(n) for n in nodes]
        if len(nodes) != need[kind]:
            raise InputError(f"{key}: needs {need[kind]} nodes, got {len(nodes)}")
        if rps <= 0.0:
            raise InputError(f"{key}: RPS must be > 0")
        if not (0.0 <= damp <= 1.0):
            raise InputError(f"{key}: DAMP = {damp} must lie in [0, 1]")
        self.joints.append(dict(jid=int(jid), kind=kind, nodes=nodes, rps=float(rps), damp=float(damp)))
        return jid

    def add_spotweld(self, wid: int, n1: int, n2: int, sn: float = 0.0, ss: float = 0.0, n: float = 2.0,
                     m: float = 2.0, tf: float = 1.0e20) -> int:
        """*CONSTRAINED_SPOTWELD: nodes n1, n2 held together until (|f_n|/SN)^N + (|f_s|/SS)^M >= 1
        (SN or SS 0: that term is left out; both 0: never) or the time TF [ms]."""
        key = f"*CONSTRAINED_SPOTWELD {wid}"
        if n1 == n2:
            raise InputError(f"{key}: both nodes are {n1}")
        if sn < 0.0 or ss < 0.0 or n <= 0.0 or m <= 0.0:
            raise InputError(f"{key}: SN, SS must be >= 0 and the exponents N, M > 0")
        self.spotwelds.append(dict(wid=int(wid), n1=int(n1), n2=int(n2), sn=float(sn), ss=float(ss), n=float(n),
                                   m=float(m), tf=float(tf) if tf > 0.0 else 1.0e20))
        return wid

    def add_joint_stiffness(self, sid: int, pida: int, pidb: int, axis, k: float = 0.0, c: float = 0.0,
                            stop: float = 0.0, k_stop: float = 0.0) -> int:
        """Rotational spring k [kN mm/rad], damper c [kN mm ms/rad] and stop angle [rad] with stop
        stiffness k_stop about ``axis`` (global at t = 0, moving with rigid part ``pida``) between the
        rigid bodies of parts ``pida`` and ``pidb`` (the steering's FTSPRING, FTDAMP, FSPTB;
        LS-DYNA *CONSTRAINED_JOINT_STIFFNESS_GENERALIZED about one axis)."""
        a = np.asarray(axis, np.float64)
        if a.shape != (3,) or np.linalg.norm(a) == 0.0:
            raise InputError(f"*CONSTRAINED_JOINT_STIFFNESS {sid}: axis has zero length")
        if min(k, c, stop, k_stop) < 0.0:
            raise InputError(f"*CONSTRAINED_JOINT_STIFFNESS {sid}: k, c, stop and k_stop must be >= 0")
        self.joint_stiffness.append(dict(sid=int(sid), pida=int(pida), pidb=int(pidb), axis=tuple(a / np.linalg.norm(a)),
                                         k=float(k), c=float(c), stop=float(stop), k_stop=float(k_stop)))
        return sid

    def add_material_spring_elastic(self, mid: int, k: float) -> int:
        """*MAT_SPRING_ELASTIC (S01): K [kN/mm]."""
        return self._add_material(mid, 1001, "*MAT_SPRING_ELASTIC", dict(k=k))

    def add_material_damper_viscous(self, mid: int, dc: float) -> int:
        """*MAT_DAMPER_VISCOUS (S02): DC [kN ms/mm]."""
        return self._add_material(mid, 1002, "*MAT_DAMPER_VISCOUS", dict(dc=dc))

    def add_material_spring_nonlinear_elastic(self, mid: int, lcd: int) -> int:
        """*MAT_SPRING_NONLINEAR_ELASTIC (S04): LCD force [kN] vs deflection [mm]."""
        return self._add_material(mid, 1004, "*MAT_SPRING_NONLINEAR_ELASTIC", {}, lcd)

    def add_section_solid(self, secid: int, elform: int = 1) -> int:
        """*SECTION_SOLID; ELFORM 1 (constant stress, hourglass controlled)."""
        if elform not in (0, 1):
            raise InputError(f"*SECTION_SOLID {secid}: ELFORM {elform} is not supported (use 1)")
        self.sections[secid] = dict(kind="solid", elform=1)
        return secid

    def add_section_discrete(self, secid: int) -> int:
        """*SECTION_DISCRETE (translational springs/dampers)."""
        self.sections[secid] = dict(kind="discrete")
        return secid

    def add_section_shell(self, secid: int, t: float, nip: int = 5, rule: str = "gauss", elform: int = 2,
                          shrf: float = 5.0 / 6.0, thickness_update: bool = False) -> int:
        """*SECTION_SHELL: thickness T1 [mm], NIP points through the thickness (Gauss or Lobatto, QR),
        ELFORM 2 (Belytschko-Tsay), SHRF shear factor, ISTUPD thickness update."""
        from .sections import thickness_rule

        if elform not in (0, 2, 10):
            raise InputError(f"*SECTION_SHELL {secid}: ELFORM {elform} is not supported (2: Belytschko-Tsay)")
        if not (t > 0.0 and np.isfinite(t)):
            raise InputError(f"*SECTION_SHELL {secid}: thickness T1 = {t} must be positive")
        if not (0.0 < shrf <= 1.0):
            raise InputError(f"*SECTION_SHELL {secid}: SHRF = {shrf} must lie in (0, 1]")
        try:
            z, w = thickness_rule(nip, rule)
        except InputError as err:
            raise InputError(f"*SECTION_SHELL {secid}: {str(err).split(': ', 1)[1]}") from None
        self.sections[secid] = dict(kind="shell", t=float(t), nip=int(nip), z=z, w=w, shrf=float(shrf), istupd=bool(thickness_update))
        return secid

    def add_section_beam(self, secid: int, shape: str, dims, elform: int = 1, shrf: float = 5.0 / 6.0, nsp: int = 6) -> int:
        """*SECTION_BEAM: cross section 'rectangle' (b, h), 'box' (b, h, t), 'circle' (d) or 'tube' (d, t)
        [mm]; b and the first axis along the orientation vector (e2)."""
        from .sections import beam_section_points

        if elform not in (1, 2):
            raise InputError(f"*SECTION_BEAM {secid}: ELFORM {elform} is not supported (1: Hughes-Liu, 2: Belytschko-Schwer)")
        try:
            pts = beam_section_points(shape, dims, nsp)
        except InputError as err:
            raise InputError(f"*SECTION_BEAM {secid} {str(err).split('*SECTION_BEAM ', 1)[1]}") from None
        self.sections[secid] = dict(kind="beam", shape=shape, dims=tuple(dims), pts=pts, shrf=float(shrf))
        return secid

    def add_hourglass(self, hgid: int, ihq: int = HG_DEFAULT_TYPE, qm: float = HG_DEFAULT_QM) -> int:
        """*HOURGLASS: IHQ 1-3 viscous, 4-5 stiffness (Flanagan-Belytschko); QM coefficient."""
        if ihq not in (1, 2, 3, 4, 5):
            raise InputError(f"*HOURGLASS {hgid}: IHQ {ihq} is not supported (1-5)")
        if qm < 0.0:
            raise InputError(f"*HOURGLASS {hgid}: QM must be >= 0")
        self.hourglass[hgid] = (ihq, qm)
        return hgid

    def add_damping_part_stiffness(self, pid: int, beta: float) -> None:
        """*DAMPING_PART_STIFFNESS: Rayleigh stiffness damping of a shell part, a viscous stress
        beta C : D (C the elastic stiffness, D the strain rate; damping ratio beta omega / 2 at a
        frequency omega), beta [time units] as OpenRadioss reads this keyword's COEF. Its work is
        dissipated into the part's internal energy; the part's time step shrinks to stay stable
        (dt (sqrt(1 + z^2) - z), z = beta c / L_s)."""
        if not (np.isfinite(beta) and beta >= 0.0):
            raise InputError(f"*DAMPING_PART_STIFFNESS: part {pid}: COEF = {beta} must be >= 0 (Rayleigh beta)")
        self.stiffness_damping[int(pid)] = float(beta)

    def add_part(self, pid: int, secid: int, mid: int, hgid: int | None = None, title: str = "") -> int:
        """*PART: section SECID, material MID, hourglass HGID."""
        if pid in self.parts:
            raise InputError(f"*PART {pid}: part id defined twice")
        self.parts[pid] = Part(pid, secid, mid, hgid, title)
        return pid

    # ---------------------------------------------------------------- elements
    def add_solid(self, eid: int, pid: int, nodes) -> None:
        self.add_solids([eid], pid, [nodes])

    def add_solids(self, eids, pid: int, conn) -> None:
        """*ELEMENT_SOLID: ids (n,), part id, node ids (n, 8) in LS-DYNA order (4 accepted for tets,
        6 for wedges: expanded to degenerate hexes)."""
        conn = np.asarray(conn, dtype=np.int64)
        if conn.ndim == 1:
            conn = conn.reshape(1, -1)
        if conn.shape[1] == 4:  # tet n1 n2 n3 n4 -> n1 n2 n3 n3 n4 n4 n4 n4
            conn = conn[:, [0, 1, 2, 2, 3, 3, 3, 3]]
        elif conn.shape[1] == 6:  # wedge -> n1 n2 n3 n3 n4 n5 n6 n6
            conn = conn[:, [0, 1, 2, 2, 3, 4, 5, 5]]
        elif conn.shape[1] != 8:
            raise InputError(f"*ELEMENT_SOLID part {pid}: elements need 4, 6 or 8 nodes, got {conn.shape[1]}")
        else:
            # LS-DYNA's 8-node tetrahedron N1 N2 N3 N4 N4 N4 N4 N4 maps the hex's bottom face onto the
            # warped quad N1 N2 N3 N4: half the tet's volume (and mass). As a hex it is the
            # triangle N1 N2 N3 N3 under the apex N4 (the pentahedron N1 .. N4 N5 N5 N6 N6 is a
            # proper wedge as given)
            tet = np.all(conn[:, 4:] == conn[:, 3:4], axis=1) & (conn[:, 2] != conn[:, 3])
            if tet.any():
                conn = conn.copy()
                conn[tet] = conn[tet][:, [0, 1, 2, 2, 3, 3, 3, 3]]
        eids = np.asarray(eids, dtype=np.int64).reshape(-1)
        self._hex_ids.append(eids)
        self._hex_conn.append(conn)
        self._hex_part.append(np.full(len(eids), pid, dtype=np.int64))

    def add_shells(self, eids, pid: int, conn) -> None:
        """*ELEMENT_SHELL: ids (n,), part id, node ids (n, 4) (a triangle: 3 nodes or n3 = n4)."""
        conn = np.asarray(conn, dtype=np.int64)
        if conn.ndim == 1:
            conn = conn.reshape(1, -1)
        if conn.shape[1] == 3:
            conn = conn[:, [0, 1, 2, 2]]
        elif conn.shape[1] != 4:
            raise InputError(f"*ELEMENT_SHELL part {pid}: elements need 3 or 4 nodes, got {conn.shape[1]}")
        eids = np.asarray(eids, dtype=np.int64).reshape(-1)
        self._sh_ids.append(eids)
        self._sh_conn.append(conn)
        self._sh_part.append(np.full(len(eids), pid, dtype=np.int64))

    def add_shell(self, eid: int, pid: int, nodes) -> None:
        self.add_shells([eid], pid, [nodes])

    def add_beams(self, eids, pid: int, conn, orientation=None) -> None:
        """*ELEMENT_BEAM: ids, part id, node ids (n, 2) and a section orientation: node ids (n,) of a
        third node (N3) or vectors (n, 3) or one vector (3,) giving e2 (the section's y axis)."""
        conn = np.asarray(conn, dtype=np.int64).reshape(-1, 2)
        eids = np.asarray(eids, dtype=np.int64).reshape(-1)
        if orientation is None:
            raise InputError(f"*ELEMENT_BEAM {int(eids[0])}: needs a third node or an orientation vector")
        o = np.asarray(orientation)
        if o.ndim == 1 and o.shape[0] == 3 and o.dtype.kind == "f":
            o = np.tile(o, (len(eids), 1))
        self._bm_ids.append(eids)
        self._bm_conn.append(conn)
        self._bm_part.append(np.full(len(eids), pid, dtype=np.int64))
        self._bm_orient.append(o)

    def add_beam(self, eid: int, pid: int, n1: int, n2: int, orientation) -> None:
        o = np.asarray(orientation)
        self.add_beams([eid], pid, [[n1, n2]], o.reshape(1, -1) if o.ndim == 1 and o.size == 3 else [int(o)])

    def add_nodal_load(self, nodes, dof: int, lcid: int, scale: float = 1.0) -> None:
        """*LOAD_NODE_POINT/SET: force (DOF 1-3) [kN] or moment (DOF 4-6) [kN mm] = scale * curve(t)."""
        if dof not in (1, 2, 3, 4, 5, 6):
            raise InputError(f"*LOAD_NODE: DOF {dof} not supported (1-6)")
        self._loads.append((self._nodes_of(nodes, "*LOAD_NODE"), dof, lcid, float(scale)))

    def add_shell_pressure(self, shells=None, parts=None, lcid: int | None = None, scale: float = 1.0) -> None:
        """*LOAD_SHELL_SET: pressure scale * curve(t) [GPa] (constant without a curve) on the shells
        (element ids, or {'set': sid} of *SET_SHELL_LIST) or on every shell of ``parts``; positive
        pushes against the shell normal (n1..n4 right-hand rule), as in LS-DYNA."""
        if shells is None and not parts:
            raise InputError("*LOAD_SHELL_SET: needs shells or parts")
        if isinstance(shells, dict):
            sid = shells["set"]
            if sid not in self.shell_sets:
                raise InputError(f"*LOAD_SHELL_SET: shell set {sid} is not defined (*SET_SHELL_LIST)")
            shells = self.shell_sets[sid]
        self._pressures.append((None if shells is None else np.asarray(shells, np.int64).reshape(-1),
                                None if parts is None else [int(p) for p in parts], lcid, float(scale)))

    def add_segment_pressure(self, segments, lcid: int | None = None, scale: float = 1.0) -> None:
        """*LOAD_SEGMENT_SET / *LOAD_SEGMENT: pressure scale * curve(t) [GPa] (constant without a curve)
        on segments (node ids (k, 4), a triangle n4 = n3, or {'set': sid} of *SET_SEGMENT) of shells,
        solids or neither; positive pushes against the normal of n1..n4 (right-hand rule), as in
        LS-DYNA: into a solid whose face is numbered with its outward normal."""
        key = "*LOAD_SEGMENT_SET" if isinstance(segments, dict) else "*LOAD_SEGMENT"
        if segments is None:
            raise InputError(f"{key}: needs segments")
        self._seg_pressures.append((self._segments_of(segments, key), lcid, float(scale), key))

    def add_shell_set(self, sid: int, eids) -> int:
        """*SET_SHELL_LIST."""
        self.shell_sets[sid] = np.asarray(eids, dtype=np.int64).reshape(-1)
        return sid

    def add_suspension(self, eid: int, pid: int, n1: int, n2: int, k: float, c: float, upper: float, lower: float,
                       k_stop: float | None = None) -> dict:
        """Suspension between n1 (axle) and n2 (frame), as four *ELEMENT_DISCRETE on the same nodes, so
        deforc reports each force (seed figures 54-55): A a linear spring k [kN/mm] (*MAT_SPRING_ELASTIC),
        B a linear damper c [kN ms/mm] (*MAT_DAMPER_VISCOUS), C the upper (bump) stopper beyond a
        compression of ``upper`` mm and D the lower (rebound) stopper beyond an extension of ``lower``
        mm, both with stiffness k_stop (default 100 k; *MAT_SPRING_NONLINEAR_ELASTIC gap curves).
        Elements, parts, sections and materials use ids eid..eid+3 and pid..pid+3."""
        key = f"suspension {eid}"
        if min(k, c, upper, lower) < 0.0:
            raise InputError(f"{key}: k, c and the stopper gaps must be >= 0")
        ks = 100.0 * k if k_stop is None else k_stop
        if ks <= 0.0:
            raise InputError(f"{key}: stopper stiffness must be > 0")
        lc0 = max(list(self.curves) + list(self.tables) + [0]) + 1
        self.add_curve(lc0, [-upper - 1.0, -upper, 0.0], [-ks, 0.0, 0.0])  # compression beyond the gap
        self.add_curve(lc0 + 1, [0.0, lower, lower + 1.0], [0.0, 0.0, ks])  # extension beyond the gap
        mats = [self.add_material_spring_elastic(pid, k), self.add_material_damper_viscous(pid + 1, c),
                self.add_material_spring_nonlinear_elastic(pid + 2, lc0),
                self.add_material_spring_nonlinear_elastic(pid + 3, lc0 + 1)]
        out = {}
        for j, (name, mid) in enumerate(zip("ABCD", mats)):
            self.add_section_discrete(pid + j)
            self.add_part(pid + j, pid + j, mid, title=f"suspension {eid} {name}")
            self.add_discrete(eid + j, pid + j, n1, n2)
            out[name] = eid + j
        return out

    def add_discrete(self, eid: int, pid: int, n1: int, n2: int, scale: float = 1.0, offset: float = 0.0) -> None:
        """*ELEMENT_DISCRETE between nodes n1 and n2; S ``scale`` multiplies the force, OFFSET
        ``offset`` [mm] is an initial deflection (positive: tension at t = 0, a preload)."""
        if scale == 0.0:
            scale = 1.0  # LS-DYNA: S = 0 means 1
        self._d_ids.append(eid)
        self._d_part.append(pid)
        self._d_nodes.append((n1, n2))
        self._d_opts.append((float(scale), float(offset)))

    def add_mass(self, eid: int, nid: int, mass: float) -> None:
        """*ELEMENT_MASS: lumped mass [kg] on a node."""
        if mass < 0.0:
            raise InputError(f"*ELEMENT_MASS {eid}: mass {mass} must be >= 0")
        self._masses.append((eid, nid, mass))

    # ---------------------------------------------------------------- conditions and loads
    def _nodes_of(self, nodes, keyword: str) -> np.ndarray:
        if isinstance(nodes, str) and nodes == "all":
            return None
        if isinstance(nodes, dict) and "set" in nodes:
            sid = nodes["set"]
            if sid not in self.node_sets:
                raise InputError(f"{keyword}: node set {sid} is not defined")
            return self.node_sets[sid]
        return np.asarray(nodes, dtype=np.int64).reshape(-1)

    def add_spc(self, nodes, dofx: bool = True, dofy: bool = True, dofz: bool = True,
                dofrx: bool = False, dofry: bool = False, dofrz: bool = False, frame=None) -> None:
        """*BOUNDARY_SPC_NODE/SET: fix translations and rotations (node ids, {'set': sid} or 'all'),
        along global axes or, with ``frame`` (3 x 3, rows the local x, y, z axes: a CID's
        *DEFINE_COORDINATE_SYSTEM), along the local ones."""
        if frame is not None:
            R = np.asarray(frame, np.float64).reshape(3, 3)
            if not np.allclose(R @ R.T, np.eye(3), atol=1e-9):
                raise InputError("*BOUNDARY_SPC: the local frame is not orthonormal")
            frame = R
        self._spc.append((self._nodes_of(nodes, "*BOUNDARY_SPC"),
                          (bool(dofx), bool(dofy), bool(dofz), bool(dofrx), bool(dofry), bool(dofrz)), frame))

    def add_prescribed_velocity(self, nodes, dof: int, lcid: int, scale: float = 1.0) -> None:
        """*BOUNDARY_PRESCRIBED_MOTION_NODE/SET with VAD=0 (velocity): DOF 1/2/3, curve LCID of v(t)."""
        self.add_prescribed_motion(nodes, dof, 0, lcid, scale)

    def add_prescribed_motion(self, nodes, dof: int, vad: int, lcid: int, scale: float = 1.0) -> None:
        """*BOUNDARY_PRESCRIBED_MOTION_NODE/SET: DOF 1/2/3 follows scale x curve LCID of time as a
        velocity (VAD 0, taken at t^{n+1/2}), an acceleration (VAD 1, at t^n) or a displacement from
        the initial position (VAD 2: x^{n+1} = x0 + d(t^{n+1}))."""
        if dof not in (1, 2, 3):
            raise InputError(f"*BOUNDARY_PRESCRIBED_MOTION: DOF {dof} not supported (1, 2, 3)")
        if vad not in (0, 1, 2):
            raise InputError(f"*BOUNDARY_PRESCRIBED_MOTION: VAD {vad} not supported (0 velocity, 1 acceleration, 2 displacement)")
        self._pv.append(PrescribedVelocity(self._nodes_of(nodes, "*BOUNDARY_PRESCRIBED_MOTION"), dof, lcid, scale, int(vad)))

    def add_prescribed_rigid_velocity(self, pid: int, dof: int, lcid: int, scale: float = 1.0, vad: int = 0) -> None:
        """*BOUNDARY_PRESCRIBED_MOTION_RIGID: the rigid body of part ``pid`` gets the velocity
        scale * curve(t) (VAD 0) in DOF 1/2/3 (translation x/y/z of its centre) or 5/6/7 (rotation
        about global x/y/z); VAD 2: the curve is the displacement (or rotation) from the start,
        and the body moves at its slope, constant between the curve's points (so it passes every
        point's displacement, within one step's travel at a slope change; a nonzero value at
        t = 0 is not a jump: the motion starts from there); VAD 1: the curve is the acceleration
        (angular acceleration), v^{n+1/2} = v^{n-1/2} + dt_avg a(t^n) from the body's velocity, as
        for nodes."""
        if dof not in (1, 2, 3, 5, 6, 7):
            raise InputError(f"*BOUNDARY_PRESCRIBED_MOTION_RIGID part {pid}: DOF {dof} not supported (1-3, 5-7)")
        if vad not in (0, 1, 2):
            raise InputError(f"*BOUNDARY_PRESCRIBED_MOTION_RIGID part {pid}: VAD {vad} not supported (0 velocity, 1 acceleration, "
                             "2 displacement)")
        self.rigid_motion.append((int(pid), int(dof), lcid, float(scale), int(vad)))

    def add_rigid_body_load(self, pid: int, dof: int, lcid: int, scale: float = 1.0) -> None:
        """*LOAD_RIGID_BODY: on the rigid body of part ``pid``, at its centre, the force scale x
        curve(t) [kN] along global x/y/z (DOF 1/2/3) or the moment [kN mm] about global x/y/z
        (DOF 4/5/6)."""
        if dof not in (1, 2, 3, 4, 5, 6):
            raise InputError(f"*LOAD_RIGID_BODY part {pid}: DOF {dof} not supported (1-3 force, 4-6 moment)")
        self.rigid_loads.append((int(pid), int(dof), lcid, float(scale)))

    def set_initial_velocity(self, nodes, velocity, omega=None, center=None, node_omega=None) -> None:
        """*INITIAL_VELOCITY(_GENERATION): v = v_t + omega x (x - center) [mm/ms, rad/ms]; a spin
        omega also sets the nodes' rotational velocities (shell and beam nodes: a rigid spin).
        ``node_omega``: *INITIAL_VELOCITY_NODE VXR VYR VZR, the nodes' rotational velocities
        alone [rad/ms]. ``velocity`` one vector, or one per node."""
        self._init_v.append(
            (
                self._nodes_of(nodes, "*INITIAL_VELOCITY"),
                np.asarray(velocity, dtype=np.float64),
                None if omega is None else np.asarray(omega, dtype=np.float64),
                None if center is None else np.asarray(center, dtype=np.float64),
                None if node_omega is None else np.asarray(node_omega, dtype=np.float64),
            )
        )

    def set_gravity(self, gx: float, gy: float, gz: float, lcid: int | None = None) -> None:
        """*LOAD_BODY_X/Y/Z: body acceleration [mm/ms^2] (e.g. (0, 0, -9.81e-3)), optional time curve."""
        self.gravity = (float(gx), float(gy), float(gz))
        self.gravity_lcid = lcid

    def add_rigid_wall(self, wid: int, point, normal, nodes="all", friction: float = 0.0,
                       mass: float = 0.0, velocity: float = 0.0, edge=None, size=None) -> int:
        """*RIGIDWALL_PLANAR: infinite stonewall through ``point``, ``normal`` towards the allowed side.
        ``mass`` > 0: *RIGIDWALL_PLANAR_MOVING, a wall of that mass [kg] moving along its normal
        with initial speed ``velocity`` [mm/ms] (positive: towards the allowed side). ``edge`` and
        ``size`` = (LENL, LENM) [mm]: _FINITE, the rectangle from ``point`` along l (``edge``, a
        vector, its part normal to the wall) and m = n x l; only nodes whose projection on the
        plane lies inside it meet the wall."""
        key = "*RIGIDWALL_PLANAR" + ("_MOVING" if mass else "") + ("_FINITE" if edge is not None else "")
        n = self._wall_axis(wid, key, normal)
        if mass < 0.0:
            raise InputError(f"{key} {wid}: mass must be >= 0")
        kind, e1, lenl, lenm = "planar", (1.0, 0.0, 0.0), 0.0, 0.0
        if edge is not None:
            lvec = np.asarray(edge, np.float64)
            lvec = lvec - np.dot(lvec, n) * np.asarray(n)
            if np.linalg.norm(lvec) <= 1e-9 * max(1.0, np.linalg.norm(edge)):
                raise InputError(f"{key} {wid}: the edge vector l (XHEV - XT) is parallel to the normal or zero")
            lenl, lenm = (float(v) for v in (size if size is not None else (0.0, 0.0)))
            if lenl <= 0.0 or lenm <= 0.0:
                raise InputError(f"{key} {wid}: LENL and LENM must be > 0 (got {lenl:g}, {lenm:g})")
            kind, e1 = "planar_finite", tuple(lvec / np.linalg.norm(lvec))
        return self._add_wall(RigidWall(wid, tuple(point), n, self._nodes_of(nodes, key), friction, kind=kind, e1=e1,
                                        length=lenl, radius=lenm, mass=float(mass),
                                        velocity=tuple(float(velocity) * np.asarray(n))), key)

    def add_rigid_wall_cylinder(self, wid: int, base, axis, radius: float, length: float, nodes="all",
                                friction: float = 0.0) -> int:
        """*RIGIDWALL_GEOMETRIC_CYLINDER: a solid rigid cylinder (a bollard) from ``base`` along
        ``axis`` over ``length``, of ``radius`` [mm]; the slave nodes stay outside."""
        key = "*RIGIDWALL_GEOMETRIC_CYLINDER"
        n = self._wall_axis(wid, key, axis)
        if radius <= 0.0 or length <= 0.0:
            raise InputError(f"{key} {wid}: radius and length must be > 0")
        return self._add_wall(RigidWall(wid, tuple(base), n, self._nodes_of(nodes, key), friction, kind="cylinder",
                                        radius=float(radius), length=float(length)), key)

    def add_rigid_wall_prism(self, wid: int, base, axis, e1, profile, length: float, nodes="all",
                             friction: float = 0.0, keyword: str = "*RIGIDWALL_GEOMETRIC_PRISM") -> int:
        """A solid rigid prism: the convex polygon ``profile`` [(u, v), ...] (mm, in the plane of
        ``e1`` and ``axis`` x ``e1`` through ``base``) extruded along ``axis`` over ``length``: a
        curb, a speed bump, a box (*RIGIDWALL_GEOMETRIC_PRISM). Slave nodes stay outside."""
        n = self._wall_axis(wid, keyword, axis)
        u = np.asarray(e1, np.float64)
        u = u - np.dot(u, n) * np.asarray(n)
        if np.linalg.norm(u) < 1e-9:
            raise InputError(f"{keyword} {wid}: profile axis e1 is parallel to the extrusion axis")
        u = u / np.linalg.norm(u)
        P = np.asarray(profile, np.float64).reshape(-1, 2)
        if len(P) < 3 or length <= 0.0:
            raise InputError(f"{keyword} {wid}: needs a profile of >= 3 points and length > 0")
        area2 = np.sum(P[:, 0] * np.roll(P[:, 1], -1) - np.roll(P[:, 0], -1) * P[:, 1])
        if area2 < 0.0:
            P = P[::-1]
        hp = []
        for k in range(len(P)):
            a, b2 = P[k], P[(k + 1) % len(P)]
            e = b2 - a
            if np.linalg.norm(e) == 0.0:
                raise InputError(f"{keyword} {wid}: profile point {k} is repeated")
            nrm = np.array([e[1], -e[0]]) / np.linalg.norm(e)  # outward of a counter-clockwise polygon
            c = float(nrm @ a)
            if np.any(P @ nrm > c + 1e-9 * max(1.0, np.abs(P).max())):
                raise InputError(f"{keyword} {wid}: the profile is not convex (split it into convex prisms)")
            hp.append((float(nrm[0]), float(nrm[1]), c))
        return self._add_wall(RigidWall(wid, tuple(base), n, self._nodes_of(nodes, keyword), friction, kind="prism",
                                        e1=tuple(u), length=float(length), profile=hp, outline=P), keyword)

    def _wall_axis(self, wid, key, normal) -> tuple:
        n = np.asarray(normal, dtype=np.float64)
        if n.shape != (3,) or np.linalg.norm(n) == 0.0:
            raise InputError(f"{key} {wid}: normal/axis has zero length")
        return tuple(n / np.linalg.norm(n))

    def _add_wall(self, wall: RigidWall, key: str) -> int:
        if wall.friction < 0.0:
            raise InputError(f"{key} {wall.wid}: friction must be >= 0")
        if len(self.walls) >= 31:
            raise InputError(f"{key} {wall.wid}: at most 31 rigid walls")
        if any(w.wid == wall.wid for w in self.walls):
            raise InputError(f"{key} {wall.wid}: wall id used twice")
        self.walls.append(wall)
        return wall.wid

    def add_contact(self, cid: int, kind: str = "single_surface", parts=None, slave_nodes=None, master_parts=None,
                    friction: float = 0.0, sofscl: float = 0.1, fd: float | None = None, dc: float = 0.0,
                    vdc: float = 0.0, soft: int = 1, slsfac: float = 0.1, sfs: float = 1.0, sfm: float = 1.0,
                    ignore: int = 0, ssthk: int = 0, vc: float = 0.0, master_segments=None, slave_segments=None) -> int:
        """Penalty contact: ``kind`` 'single_surface' (*CONTACT_AUTOMATIC_SINGLE_SURFACE: every node and
        segment of ``parts``), 'nodes_to_surface' (*CONTACT_AUTOMATIC_NODES_TO_SURFACE: ``slave_nodes``
        (ids, {'set': sid}; or the nodes of the parts ``parts``) against the segments of
        ``master_parts``) or 'surface_to_surface' (*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE: the nodes
        of ``parts`` against the segments of ``master_parts`` and the nodes of ``master_parts``
        against the segments of ``parts``, LS-DYNA's symmetric two passes in one interface; no
        contact within a side). Segments: shell quads (both sides, offset by half the thickness)
        and exterior solid faces. ``master_segments`` (*SET_SEGMENT, MSTYP 0: node ids (k, 4) or
        {'set': sid}) instead of ``master_parts``, and for surface to surface ``slave_segments``
        (SSTYP 0) instead of ``parts``: the faces of shells or solids these segments name (each must
        be one), with their element's thickness and stiffness.

        ``friction`` FS and ``fd`` FD (default FS) with decay ``dc`` DC [ms/mm]: mu = FD + (FS - FD)
        exp(-DC |v_rel|), at most ``vc`` VC [GPa] x the contacted segment's area (0: no limit); ``vdc``
        VDC viscous damping in percent of critical; ``soft`` 1 (SOFSCL
        m*/dt^2) or 0 (SLSFAC x SFS/SFM x bulk-modulus stiffness); ``ignore`` IGNORE 1 tolerates the
        penetrations present at t = 0 (each slave node's shrinks as it backs out), 0 pushes them out.
        ``ssthk`` (*CONTROL_CONTACT SSTHK): 0, a single surface's contact thickness of a shell is
        min(t, 0.4 x its shortest edge), as LS-DYNA's, so that a mesh finer than its thickness does
        not put each node in contact with its neighbours' segments; 1 the full shell thickness."""
        key = f"*CONTACT {cid}"
        if kind not in ("single_surface", "nodes_to_surface", "surface_to_surface"):
            raise InputError(f"{key}: kind {kind!r} unknown (single_surface, nodes_to_surface, surface_to_surface)")
        fd = friction if fd is None else fd
        if friction < 0.0 or fd < 0.0 or dc < 0.0 or vc < 0.0:
            raise InputError(f"{key}: friction FS, FD, decay DC and viscous limit VC must be >= 0")
        if sofscl <= 0.0 or slsfac <= 0.0 or sfs <= 0.0 or sfm <= 0.0:
            raise InputError(f"{key}: SOFSCL, SLSFAC, SFS and SFM must be > 0")
        if not (0.0 <= vdc < 100.0):
            raise InputError(f"{key}: VDC = {vdc} must lie in [0, 100) percent of critical damping")
        if soft not in (0, 1):
            raise InputError(f"{key}: SOFT = {soft} is not supported (0 or 1)")
        if ignore not in (0, 1):
            raise InputError(f"{key}: IGNORE = {ignore} is not supported (0 or 1)")
        if ssthk not in (0, 1):
            raise InputError(f"*CONTROL_CONTACT: SSTHK = {ssthk} is not supported (0 or 1)")
        if kind == "single_surface" and not parts:
            raise InputError(f"*CONTACT_AUTOMATIC_SINGLE_SURFACE {cid}: needs parts")
        msegs = self._segments_of(master_segments, key)
        ssegs = self._segments_of(slave_segments, key)
        if (msegs is not None or ssegs is not None) and kind == "single_surface":
            raise InputError(f"*CONTACT_AUTOMATIC_SINGLE_SURFACE {cid}: segment sets are not supported here (parts)")
        if ssegs is not None and kind != "surface_to_surface":
            raise InputError(f"*CONTACT_AUTOMATIC_NODES_TO_SURFACE {cid}: the slave side is nodes or parts, not segments")
        has_master = bool(master_parts) or msegs is not None
        if kind == "nodes_to_surface" and ((slave_nodes is None and not parts) or not has_master):
            raise InputError(f"*CONTACT_AUTOMATIC_NODES_TO_SURFACE {cid}: needs slave nodes (or parts) and master parts (or segments)")
        if kind == "surface_to_surface" and (not (parts or ssegs is not None) or not has_master):
            raise InputError(f"*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE {cid}: needs slave parts (or segments) and master parts (or segments)")
        self.contacts.append(dict(cid=cid, kind=kind, parts=None if parts is None else [int(p) for p in parts],
                                  slave=None if slave_nodes is None else self._nodes_of(slave_nodes, key),
                                  master=None if not master_parts else [int(p) for p in master_parts],
                                  master_segs=msegs, slave_segs=ssegs,
                                  friction=float(friction), fd=float(fd), dc=float(dc), vdc=float(vdc), soft=int(soft),
                                  sofscl=float(sofscl), slsfac=float(slsfac), sfs=float(sfs), sfm=float(sfm),
                                  ignore=int(ignore), ssthk=int(ssthk), vc=float(vc)))
        return cid

    def add_tied_shell_edge_to_surface(self, cid: int, slave_nodes, master_parts=None, master_segments=None,
                                       tolerance: float = 0.0, offset: bool = False, sfs: float = 1.0,
                                       beam_offset: bool = False, constrained_offset: bool = False) -> int:
        """*CONTACT_TIED_SHELL_EDGE_TO_SURFACE (constraint form): as add_tied_nodes_to_surface, and
        the slave nodes' rotations are tied too (omega_s = sum N_k omega_k, their rotational
        inertia and moments carried by the segment's nodes): a shell edge tied onto a shell
        surface carries bending moments. The slave nodes and the master segments' nodes must have
        rotational degrees of freedom (shells, beams). ``offset``: the _OFFSET (penalty) form, as
        add_tied_nodes_to_surface's: translations only, as LS-DYNA's. ``beam_offset``: the
        _BEAM_OFFSET (penalty) form: the offset kept as by _OFFSET, the slave's rotation held to the
        segment's by a rotational spring and the offset's moment carried (a lap joint with a gap
        carries bending); slave and segment nodes need rotational degrees of freedom (shell, beam
        or rigid-body nodes). ``constrained_offset``: _CONSTRAINED_OFFSET, the constraint form
        keeping the gap (see add_tied_nodes_to_surface), rotations tied."""
        offset = offset or beam_offset
        return self.add_tied_nodes_to_surface(cid, slave_nodes, master_parts, master_segments, tolerance,
                                              rotations=not offset, offset=offset, sfs=sfs, shell_edge=True,
                                              moments=beam_offset, constrained_offset=constrained_offset)

    def add_tied_nodes_to_surface(self, cid: int, slave_nodes, master_parts=None, master_segments=None,
                                  tolerance: float = 0.0, rotations: bool = False, offset: bool = False, sfs: float = 1.0,
                                  shell_edge: bool = False, moments: bool = False, constrained_offset: bool = False) -> int:
        """*CONTACT_TIED_NODES_TO_SURFACE (constraint form): each slave node (ids, {'set': sid}, or
        {'parts': [pid, ...]}: the nodes of those parts' elements)
        within ``tolerance`` [mm] of a master segment (shells and exterior solid faces of
        ``master_parts``, or the *SET_SEGMENT ``master_segments``) is moved onto its closest point
        and follows the segment there, its mass and force carried by the segment's nodes (shape
        function weights): no gap, no penalty stiffness. Default tolerance (0): the larger of half
        the summed shell thicknesses (segment and node) and 5% of the segment's longest diagonal.
        Slave nodes out of reach stay free (a warning). The slave's rotation (shell node) is not
        tied. Not for slave nodes with SPCs, prescribed motion or on rigid bodies, nor onto rigid parts.

        ``offset`` (*CONTACT_TIED_NODES_TO_SURFACE_OFFSET, LS-DYNA's penalty form): the slave nodes
        stay where they are and keep their offset from their closest points (in the segment's
        corotational axes) through a spring k = 0.1 SFS m* / dt^2 (``sfs``: card 3 SFS); rotations
        free; rigid parts, SPCs and nodes tied more than once are allowed; the spring's work is in
        the sliding energy (kernels.constraints.tied_offset_forces).

        ``constrained_offset`` (_CONSTRAINED_OFFSET): the constraint form, but the slave node is not
        moved: it keeps its offset from its closest point in the segment's corotational axes (x_s =
        sum N_k x_k + R d0), and the segment takes the moment of its force's offset too."""
        from .constraints import tie_keyword

        edge = shell_edge or rotations or moments
        offset = offset or moments
        tie = dict(cid=cid, rotations=bool(rotations), offset=bool(offset), shell_edge=bool(edge), moments=bool(moments),
                   constrained_offset=bool(constrained_offset))
        key = f"*{tie_keyword(tie)} {cid}"
        if tolerance < 0.0:
            raise InputError(f"{key}: tolerance {tolerance} must be >= 0")
        if offset and rotations:
            raise InputError(f"{key}: the _OFFSET (penalty) form ties translations only")
        if offset and constrained_offset:
            raise InputError(f"{key}: _CONSTRAINED_OFFSET is the constraint form, not a penalty (_OFFSET) one")
        if not sfs > 0.0:
            raise InputError(f"{key}: SFS {sfs} must be > 0")
        msegs = self._segments_of(master_segments, key)
        if not master_parts and msegs is None:
            raise InputError(f"{key}: needs master parts or a master segment set")
        if isinstance(slave_nodes, dict) and "parts" in slave_nodes:  # SSTYP 2 / 3: the nodes of these parts
            sl = {"parts": [int(p) for p in slave_nodes["parts"]]}
        else:
            sl = self._nodes_of(slave_nodes, key)
            if sl is None or not len(sl):
                raise InputError(f"{key}: needs slave nodes")
        self.ties.append(dict(tie, slave=sl, master=None if not master_parts else [int(p) for p in master_parts],
                              master_segs=msegs, tolerance=float(tolerance), sfs=float(sfs)))
        return cid

    def add_history_nodes(self, nids) -> None:
        """*DATABASE_HISTORY_NODE: nodes written to nodout."""
        self.history_nodes.extend(int(n) for n in np.asarray(nids).reshape(-1))

    # ---------------------------------------------------------------- finalize
    def finalize(self, device: str | None = None) -> Model:
        """Check the input and build the device Model."""
        device = str(wp.get_device(device))
        node_ids = np.concatenate(self._node_ids) if self._node_ids else np.zeros(0, np.int64)
        xyz = np.concatenate(self._node_xyz) if self._node_xyz else np.zeros((0, 3))
        if len(node_ids) == 0:
            raise InputError("*NODE: the model has no nodes")
        uniq, counts = np.unique(node_ids, return_counts=True)
        if np.any(counts > 1):
            raise InputError(f"*NODE: node id {int(uniq[counts > 1][0])} defined twice")
        if not np.all(np.isfinite(xyz)):
            bad = node_ids[~np.all(np.isfinite(xyz), axis=1)][0]
            raise InputError(f"*NODE {int(bad)}: coordinates are not finite")
        order = np.argsort(node_ids, kind="stable")
        node_ids, xyz = node_ids[order], xyz[order]
        nn = len(node_ids)

        def node_index(ids, what: str) -> np.ndarray:
            ids = np.asarray(ids, dtype=np.int64)
            idx = np.searchsorted(node_ids, ids)
            idx = np.clip(idx, 0, nn - 1)
            bad = node_ids[idx] != ids
            if np.any(bad):
                raise InputError(f"{what}: references node {int(ids[bad].reshape(-1)[0])} which is not defined")
            return idx

        # curves (and the velocity curves of the displacement-prescribed rigid bodies, VAD 2)
        curves, rigid_motion = dict(self.curves), []
        next_id = max(list(self.curves) + list(self.tables) + [0]) + 1
        for pid, dof, lcid, scale, vad in self.rigid_motion:
            if vad == 2:
                if int(lcid) not in self.curves:
                    raise InputError(f"*BOUNDARY_PRESCRIBED_MOTION_RIGID part {pid}: curve {lcid} is not defined (*DEFINE_CURVE)")
                curves[next_id] = slope_curve(*self.curves[int(lcid)])
                lcid, next_id, vad = next_id, next_id + 1, 0
            rigid_motion.append((pid, dof, lcid, scale, vad))
        curve_ids = np.array(sorted(curves), dtype=np.int64)
        curve_index = {int(c): i for i, c in enumerate(curve_ids)}
        starts, cnts, cxs, cys, pos = [], [], [], [], 0
        for c in curve_ids:
            x, y = curves[int(c)]
            starts.append(pos)
            cnts.append(len(x))
            cxs.append(x)
            cys.append(y)
            pos += len(x)

        def curve_idx(lcid, what: str) -> int:
            if lcid is None:
                return -1
            if int(lcid) in self.tables:
                raise InputError(f"{what}: {lcid} is a *DEFINE_TABLE; a curve (*DEFINE_CURVE) is needed here")
            if int(lcid) not in curve_index:
                raise InputError(f"{what}: curve {lcid} is not defined (*DEFINE_CURVE)")
            return curve_index[int(lcid)]

        # tables: one row after the curves each, x its values, y the rows of its curves
        table_index = {}
        for t in sorted(self.tables):
            v, ids = self.tables[t]
            rows = [curve_idx(c, f"*DEFINE_TABLE {t}") for c in ids]
            table_index[t] = len(starts)
            starts.append(pos)
            cnts.append(len(v))
            cxs.append(v)
            cys.append(np.asarray(rows, np.float64))
            pos += len(v)

        # materials
        material_ids = np.array(sorted(self.materials), dtype=np.int64)
        mat_index = {int(m): i for i, m in enumerate(material_ids)}
        nm = max(len(material_ids), 1)
        mat_law = np.zeros(nm, np.int32)
        mat_params = np.zeros((nm, km.N_MAT_PARAMS), np.float32)
        mat_curve = np.full(nm, -1, np.int32)
        mat_rate_curve = np.full(nm, -1, np.int32)
        mat_table = np.full(nm, -1, np.int32)
        for i, mid in enumerate(material_ids):
            mat = self.materials[int(mid)]
            p = mat.params
            mat_law[i] = mat.law
            mat_params[i, :] = [p.get("ro", 0.0), p.get("e", 0.0), p.get("pr", 0.0), p.get("sigy", 0.0), p.get("etan", 0.0),
                                p.get("fail", 0.0), p.get("tsc", 0.0), p.get("damp", 0.0), p.get("c", 0.0), p.get("p", 0.0),
                                p.get("beta", 1.0)]
            if mat.curve is not None and int(mat.curve) in table_index:
                if mat.law != 24:
                    raise InputError(f"{mat.keyword} {int(mid)}: curve {mat.curve} is a *DEFINE_TABLE; only "
                                     "*MAT_PIECEWISE_LINEAR_PLASTICITY LCSS takes a table")
                mat_table[i] = table_index[int(mat.curve)]
            else:
                mat_curve[i] = curve_idx(mat.curve, f"{mat.keyword} {int(mid)}")
                mat_rate_curve[i] = curve_idx(p.get("lcsr"), f"{mat.keyword} {int(mid)} LCSR")

        # parts
        part_ids = np.array(sorted(self.parts), dtype=np.int64)
        part_index = {int(p): i for i, p in enumerate(part_ids)}
        npart = max(len(part_ids), 1)
        part_mat = np.zeros(npart, np.int32)
        part_hg_type = np.full(npart, HG_DEFAULT_TYPE, np.int32)
        part_hg_coef = np.full(npart, HG_DEFAULT_QM, np.float32)
        for i, pid in enumerate(part_ids):
            part = self.parts[int(pid)]
            if part.mid not in mat_index:
                raise InputError(f"*PART {int(pid)}: material {part.mid} is not defined")
            if part.secid not in self.sections:
                raise InputError(f"*PART {int(pid)}: section {part.secid} is not defined")
            if part.hgid is not None and part.hgid != 0:
                if part.hgid not in self.hourglass:
                    raise InputError(f"*PART {int(pid)}: hourglass {part.hgid} is not defined")
                part_hg_type[i], part_hg_coef[i] = self.hourglass[part.hgid]
            part_mat[i] = mat_index[part.mid]

        def part_idx(pid, what: str) -> int:
            if int(pid) not in part_index:
                raise InputError(f"{what}: part {pid} is not defined (*PART)")
            return part_index[int(pid)]

        def family_parts(pids, ids, element_kw: str, section_kind: str, section_kw: str, laws, family: str):
            """Part index per element of one family, checking each part's section kind and material
            law once; yields (pid, part index, section) for the family's own tables."""
            out = np.zeros(len(pids), np.int32)
            found = []
            for pid in np.unique(pids):
                pi = part_idx(pid, f"{element_kw} {int(ids[pids == pid][0])}")
                part = self.parts[int(pid)]
                sec = self.sections[part.secid]
                if sec["kind"] != section_kind:
                    raise InputError(f"{element_kw} part {int(pid)}: section {part.secid} is not a {section_kw}")
                mat = self.materials[part.mid]
                if mat.law not in laws:
                    raise InputError(f"*PART {int(pid)}: {mat.keyword} {part.mid} cannot be used by {family} elements")
                out[pids == pid] = pi
                found.append((pid, pi, sec))
            return out, found

        # hexahedra
        if self._hex_ids:
            hex_ids = np.concatenate(self._hex_ids)
            hex_conn_ids = np.concatenate(self._hex_conn)
            hex_pid = np.concatenate(self._hex_part)
        else:
            hex_ids, hex_conn_ids, hex_pid = np.zeros(0, np.int64), np.zeros((0, 8), np.int64), np.zeros(0, np.int64)
        nh = len(hex_ids)
        hex_part, _ = family_parts(hex_pid, hex_ids, "*ELEMENT_SOLID", "solid", "*SECTION_SOLID", (1, 3, 20, 24, 63), "solid")
        hex_nodes = np.zeros((nh, 8), np.int32)
        if nh:
            ids = hex_conn_ids.reshape(-1)
            idx = np.searchsorted(node_ids, ids).clip(0, nn - 1)
            bad = node_ids[idx] != ids
            if np.any(bad):
                e = int(hex_ids[np.argmax(bad.reshape(nh, 8).any(axis=1))])
                raise InputError(f"*ELEMENT_SOLID {e}: references node {int(ids[bad][0])} which is not defined")
            hex_nodes = idx.reshape(nh, 8).astype(np.int32)

        # discrete elements
        nd = len(self._d_ids)
        discrete_ids = np.asarray(self._d_ids, dtype=np.int64)
        d_nodes = np.zeros((nd, 2), np.int32)
        d_part = np.zeros(nd, np.int32)
        d_kind = np.zeros(nd, np.int32)
        d_coef = np.zeros(nd, np.float32)
        d_curve = np.full(nd, -1, np.int32)
        for k in range(nd):
            eid, pid = self._d_ids[k], self._d_part[k]
            what = f"*ELEMENT_DISCRETE {eid}"
            d_part[k] = part_idx(pid, what)
            d_nodes[k] = node_index(self._d_nodes[k], what)
            if d_nodes[k, 0] == d_nodes[k, 1]:
                raise InputError(f"{what}: both ends are node {self._d_nodes[k][0]}")
            part = self.parts[int(pid)]
            if self.sections[part.secid]["kind"] != "discrete":
                raise InputError(f"{what}: part {pid} section {part.secid} is not a *SECTION_DISCRETE")
            mat = self.materials[part.mid]
            if mat.law == 1001:
                d_kind[k], d_coef[k] = int(kd.DISCRETE_SPRING_LINEAR), mat.params["k"]
            elif mat.law == 1002:
                d_kind[k], d_coef[k] = int(kd.DISCRETE_DAMPER), mat.params["dc"]
            elif mat.law == 1004:
                d_kind[k] = int(kd.DISCRETE_SPRING_CURVE)
                d_curve[k] = curve_idx(mat.curve, f"*MAT_SPRING_NONLINEAR_ELASTIC {part.mid}")
            else:
                raise InputError(f"{what}: part {pid} has {mat.keyword} {part.mid}, not a spring/damper material")
        d_len0 = np.linalg.norm(xyz[d_nodes[:, 1]] - xyz[d_nodes[:, 0]], axis=1) if nd else np.zeros(0)
        d_scale = np.asarray([o[0] for o in self._d_opts], np.float32) if nd else np.zeros(0, np.float32)
        if nd:
            d_len0 = d_len0 - np.asarray([o[1] for o in self._d_opts])  # OFFSET: deflection at t = 0
        d_len0 = d_len0.astype(np.float32)

        # boundary conditions
        bc_mask = np.zeros(nn, np.int32)
        spc_frame = np.full(nn, -1, np.int32)  # the node's SPC frame (index into spc_frames) or -1: global
        spc_frames = []
        for nodes, dofs, frame in self._spc:
            idx = np.arange(nn) if nodes is None else node_index(nodes, "*BOUNDARY_SPC")
            f = -1
            if frame is not None:
                f = len(spc_frames)
                spc_frames.append(frame)
            clash = idx[(bc_mask[idx] != 0) & (spc_frame[idx] != f)]
            if len(clash) and any(d for d in dofs):
                raise InputError(f"*BOUNDARY_SPC: node {int(node_ids[clash[0]])} is constrained in two different "
                                 "coordinate systems (global / CID); use one per node")
            if any(d for d in dofs):
                spc_frame[idx] = f
            for k in range(6):
                if dofs[k]:
                    bc_mask[idx] |= 1 << k
        spc_frames_arr = np.asarray(spc_frames if spc_frames else [np.eye(3)], np.float64).reshape(-1, 3, 3)
        pm_index = np.full(nn, -1, np.int32)
        pm_rows: dict[int, int] = {}
        pm_curve_l, pm_scale_l, pm_vad_l = [], [], []
        for pv in self._pv:
            idx = np.arange(nn) if pv.nodes is None else node_index(pv.nodes, "*BOUNDARY_PRESCRIBED_MOTION")
            ci = curve_idx(pv.lcid, "*BOUNDARY_PRESCRIBED_MOTION")
            for i in idx:
                if i not in pm_rows:
                    pm_rows[int(i)] = len(pm_curve_l)
                    pm_curve_l.append([-1, -1, -1])
                    pm_scale_l.append([0.0, 0.0, 0.0])
                    pm_vad_l.append([0, 0, 0])
                r = pm_rows[int(i)]
                pm_curve_l[r][pv.dof - 1] = ci
                pm_scale_l[r][pv.dof - 1] = pv.scale
                pm_vad_l[r][pv.dof - 1] = pv.vad
                pm_index[i] = r
        pm_curve = np.asarray(pm_curve_l, np.int32).reshape(-1, 3)
        pm_scale = np.asarray(pm_scale_l, np.float32).reshape(-1, 3)
        pm_vad = np.asarray(pm_vad_l, np.int32).reshape(-1, 3)
        if len(pm_curve) == 0:
            pm_curve, pm_scale, pm_vad = np.full((1, 3), -1, np.int32), np.zeros((1, 3), np.float32), np.zeros((1, 3), np.int32)

        # initial velocity
        v0 = np.zeros((nn, 3))
        omega0 = np.zeros((nn, 3))  # rotational velocities of shell and beam nodes
        for nodes, vt, om, ctr, nom in self._init_v:
            idx = np.arange(nn) if nodes is None else node_index(nodes, "*INITIAL_VELOCITY")
            vv = np.broadcast_to(vt, (len(idx), 3)).copy()
            if om is not None:
                c = np.zeros(3) if ctr is None else ctr
                vv += np.cross(om, xyz[idx] - c)
                omega0[idx] = om
            if nom is not None:
                omega0[idx] = nom
            v0[idx] = vv

        # walls
        wall_mask = np.zeros(nn, np.int32)
        for w, wall in enumerate(self.walls):
            idx = np.arange(nn) if wall.nodes is None else node_index(wall.nodes, f"*RIGIDWALL {wall.wid}")
            wall_mask[idx] |= 1 << w
        nw = max(len(self.walls), 1)
        wall_point = np.zeros((nw, 3))
        wall_normal = np.tile([0.0, 0.0, 1.0], (nw, 1))
        wall_e1 = np.tile([1.0, 0.0, 0.0], (nw, 1))
        wall_mu, wall_radius, wall_length, wall_mass = (np.zeros(nw, np.float32) for _ in range(4))
        wall_kind, hp_start, hp_count = (np.zeros(nw, np.int32) for _ in range(3))
        wall_v0 = np.zeros((nw, 3))
        hp = []
        kinds = {"planar": 0, "cylinder": 1, "prism": 2, "planar_finite": 3}
        for w, wall in enumerate(self.walls):
            wall_point[w], wall_normal[w], wall_mu[w] = wall.point, wall.normal, wall.friction
            wall_kind[w], wall_e1[w], wall_radius[w], wall_length[w] = kinds[wall.kind], wall.e1, wall.radius, wall.length
            wall_mass[w], wall_v0[w] = wall.mass, wall.velocity
            hp_start[w], hp_count[w] = len(hp), len(wall.profile)
            hp.extend(wall.profile)
        hp = np.asarray(hp if hp else [(0.0, 0.0, 0.0)], np.float32)

        history = node_index(self.history_nodes, "*DATABASE_HISTORY_NODE") if self.history_nodes else np.zeros(0, np.int64)
        gcurve = curve_idx(self.gravity_lcid, "*LOAD_BODY")
        lctm = curve_idx(self.controls.dt_max_curve, "*CONTROL_TIMESTEP LCTM")

        # geometry checks, volumes and element time steps on the device (same functions as the cycle)
        d = device
        x0_dev = wp.array(xyz, dtype=wp.vec3d, device=d)
        vol = wp.zeros(nh, dtype=float, device=d)
        det_min = wp.zeros(nh, dtype=float, device=d)
        dt_el = wp.zeros(nh, dtype=float, device=d)
        hex_nodes_dev = wp.array(hex_nodes, dtype=int, device=d)
        hex_part_dev = wp.array(hex_part, dtype=int, device=d)
        part_mat_dev = wp.array(part_mat, dtype=int, device=d)
        mat_params_dev = wp.array(mat_params, dtype=float, device=d)
        if nh:
            mt = MaterialTable()
            mt.law = wp.array(mat_law, dtype=int, device=d)
            mt.params = mat_params_dev
            mt.curve = wp.array(mat_curve, dtype=int, device=d)
            mt.rate_curve = wp.array(mat_rate_curve, dtype=int, device=d)
            mt.table = wp.array(mat_table, dtype=int, device=d)
            wp.launch(hex_setup, nh, inputs=[hex_nodes_dev, hex_part_dev, part_mat_dev, mt, x0_dev, float(self.controls.bulk_q2)],
                      outputs=[vol, det_min, dt_el], device=d)
        vol_h, det_h, dt_h = vol.numpy(), det_min.numpy(), dt_el.numpy()
        if nh:
            dt_h = np.where(mat_law[part_mat[hex_part]] == 20, np.inf, dt_h)  # rigid: no dt limit, no mass scaling
        if nh:
            bad = np.nonzero((det_h <= 0.0) | (vol_h <= 0.0))[0]
            if len(bad):
                e = bad[0]
                raise InputError(
                    f"*ELEMENT_SOLID {int(hex_ids[e])} (part {int(part_ids[hex_part[e]])}): inverted or degenerate element "
                    f"(volume {vol_h[e]:.4g}, min Jacobian {det_h[e]:.4g}); check the node order"
                )

        # shells (Belytschko-Tsay)
        def gather(ids_l, conn_l, part_l, width):
            if ids_l:
                return np.concatenate(ids_l), np.concatenate(conn_l).reshape(-1, width), np.concatenate(part_l)
            return np.zeros(0, np.int64), np.zeros((0, width), np.int64), np.zeros(0, np.int64)

        sh_ids, sh_conn_ids, sh_pid = gather(self._sh_ids, self._sh_conn, self._sh_part, 4)
        nsh = len(sh_ids)
        part_ip_start = np.zeros(npart, np.int32)
        part_nip = np.zeros(npart, np.int32)
        part_shear = np.full(npart, 5.0 / 6.0, np.float32)
        part_tupd = np.zeros(npart, np.int32)
        part_beta = np.zeros(npart, np.float32)
        for pid, beta in self.stiffness_damping.items():
            if pid not in part_index:
                raise InputError(f"*DAMPING_PART_STIFFNESS: part {pid} is not defined")
            part_beta[part_index[pid]] = beta
        quad_z, quad_w = [0.0], [2.0]
        sh_part, sh_found = family_parts(sh_pid, sh_ids, "*ELEMENT_SHELL", "shell", "*SECTION_SHELL", (1, 3, 9, 20, 24), "shell")
        for pid, pi, sec in sh_found:
            part_ip_start[pi], part_nip[pi] = len(quad_z), sec["nip"]
            quad_z.extend(sec["z"])
            quad_w.extend(sec["w"])
            part_shear[pi], part_tupd[pi] = sec["shrf"], int(sec["istupd"])
        sh_nodes = np.zeros((nsh, 4), np.int32)
        sh_area = np.zeros(nsh)
        sh_t = np.zeros(nsh)
        if nsh:
            sh_nodes = node_index(sh_conn_ids, "*ELEMENT_SHELL").astype(np.int32)
            P = xyz[sh_nodes]
            sh_area = 0.5 * np.linalg.norm(np.cross(P[:, 2] - P[:, 0], P[:, 3] - P[:, 1]), axis=1)
            deg = np.nonzero(sh_area <= 1e-12 * np.maximum(np.linalg.norm(P[:, 2] - P[:, 0], axis=1) ** 2, 1e-300))[0]
            if len(deg):
                e = deg[0]
                raise InputError(f"*ELEMENT_SHELL {int(sh_ids[e])} (part {int(part_ids[sh_part[e]])}): collapsed element (zero area)")
            sh_t = np.array([self.sections[self.parts[int(part_ids[pi])].secid]["t"] for pi in sh_part])
        sh_ip_offset, sh_ip_stride, sh_ip_shell = shell_point_rows(part_nip[sh_part] if nsh else np.zeros(0, np.int32))
        n_sh_ip = len(sh_ip_shell)

        # beams (corotational, integrated section)
        bm_ids, bm_conn_ids, bm_pid = gather(self._bm_ids, self._bm_conn, self._bm_part, 2)
        nbm = len(bm_ids)
        part_sp_start = np.zeros(npart, np.int32)
        part_sp_count = np.zeros(npart, np.int32)
        part_j = np.zeros(npart, np.float32)
        part_area = np.zeros(npart)
        part_iyz = np.zeros((npart, 2))
        sec_y, sec_z, sec_w = [0.0], [0.0], [0.0]
        bm_part, bm_found = family_parts(bm_pid, bm_ids, "*ELEMENT_BEAM", "beam", "*SECTION_BEAM", (1, 3, 20, 24), "beam")
        for pid, pi, sec in bm_found:
            y, z, w, A, Iy, Iz, J = sec["pts"]
            part_sp_start[pi], part_sp_count[pi] = len(sec_y), len(w)
            sec_y.extend(y)
            sec_z.extend(z)
            sec_w.extend(w)
            part_j[pi], part_area[pi], part_iyz[pi] = J, A, (Iy, Iz)
            part_shear[pi] = sec["shrf"]
        bm_nodes = np.zeros((nbm, 2), np.int32)
        bm_e2 = np.zeros((nbm, 3))
        bm_len = np.zeros(nbm)
        if nbm:
            bm_nodes = node_index(bm_conn_ids, "*ELEMENT_BEAM").astype(np.int32)
            ax = xyz[bm_nodes[:, 1]] - xyz[bm_nodes[:, 0]]
            bm_len = np.linalg.norm(ax, axis=1)
            if np.any(bm_len <= 0.0):
                e = int(np.argmin(bm_len))
                raise InputError(f"*ELEMENT_BEAM {int(bm_ids[e])}: zero length")
            e1 = ax / bm_len[:, None]
            orient = np.concatenate([np.asarray(o) for o in self._bm_orient]) if self._bm_orient else np.zeros((0, 3))
            if orient.ndim == 1:  # third nodes
                n3 = node_index(orient.astype(np.int64), "*ELEMENT_BEAM (third node)")
                ref = xyz[n3] - xyz[bm_nodes[:, 0]]
            else:
                ref = orient.astype(np.float64)
            perp = ref - np.einsum("ij,ij->i", ref, e1)[:, None] * e1
            nrm = np.linalg.norm(perp, axis=1)
            bad = np.nonzero(nrm <= 1e-6 * np.maximum(np.linalg.norm(ref, axis=1), 1e-300))[0]
            if len(bad):
                raise InputError(f"*ELEMENT_BEAM {int(bm_ids[bad[0]])}: orientation is parallel to the beam axis")
            bm_e2 = perp / nrm[:, None]
        bm_sp_offset = np.zeros(nbm, np.int32)
        if nbm:
            bm_sp_offset[1:] = np.cumsum(part_sp_count[bm_part])[:-1]
        n_bm_sp = int(part_sp_count[bm_part].sum()) if nbm else 0
        sp_beam = np.repeat(np.arange(nbm, dtype=np.int32), part_sp_count[bm_part]) if nbm else np.zeros(0, np.int32)

        # lumped masses: rho V / 8 per hex node, rho t A / 4 per shell node, rho A L / 2 per beam
        # node, *ELEMENT_MASS; rotational inertia for shell and beam nodes
        rho_el = mat_params[part_mat[hex_part], int(km.P_RHO)].astype(np.float64) if nh else np.zeros(0)
        el_mass = rho_el * vol_h
        added_el = np.zeros(nh)
        dt2ms, uniform = abs(self.controls.dt2ms), bool(self.controls.dt2ms_uniform)
        if nh:
            added_el = el_mass * (mass_scaling_factor(dt_h, dt2ms, uniform=uniform) - 1.0)  # rigid: dt_h inf
        slots_node, slots_part, slots_mass = [], [], []
        if nh:
            slots_node.append(hex_nodes.reshape(-1))
            slots_part.append(np.repeat(hex_part, 8))
            slots_mass.append(np.repeat((el_mass + added_el) / 8.0, 8))
        inertia = np.zeros(nn)
        sh_rho_scale, bm_rho_scale = np.ones(nsh), np.ones(nbm)
        added_sh, added_bm = np.zeros(nsh), np.zeros(nbm)
        if nsh:
            rho_sh = mat_params[part_mat[sh_part], int(km.P_RHO)].astype(np.float64)
            E_s = mat_params[part_mat[sh_part], int(km.P_E)].astype(np.float64)
            nu_s = mat_params[part_mat[sh_part], int(km.P_NU)].astype(np.float64)
            side = np.stack([np.linalg.norm(P[:, (k + 1) % 4] - P[:, k], axis=1) for k in range(4)], axis=1).max(axis=1)
            tri_sh = sh_nodes[:, 2] == sh_nodes[:, 3]  # triangles (degenerate quads)
            Ls = np.where(tri_sh, 2.0, 1.0) * sh_area / side  # triangles: 2 A / longest side
            # shell dt (shell_bt_forces): tau = L_s / c, c = sqrt(E / (rho (1 - nu^2))), with stiffness damping
            stress_free = np.isin(mat_law[part_mat[sh_part]], (9, 20))  # null and rigid shells: no dt limit
            with np.errstate(divide="ignore", invalid="ignore"):
                tau_sh = np.where(stress_free, np.inf, Ls / np.sqrt(E_s / (rho_sh * (1.0 - nu_s**2))))
            sh_rho_scale = mass_scaling_factor(tau_sh, dt2ms, part_beta[sh_part], uniform)
            added_sh = rho_sh * sh_t * sh_area * (sh_rho_scale - 1.0)
            m_sh = rho_sh * sh_t * sh_area * sh_rho_scale
            slots_node.append(sh_nodes.reshape(-1))
            slots_part.append(np.repeat(sh_part, 4))
            # a quarter of the mass to each corner, a third for triangles (n3 = n4: slot 4 empty), as
            # LS-DYNA's C0 triangle: the merged node with half the mass halved the stable step
            slots_mass.append((m_sh[:, None] * np.where(tri_sh[:, None], [1 / 3, 1 / 3, 1 / 3, 0.0], 0.25)).reshape(-1))
            # lumped rotational inertia per node: m/4 (t^2 + A) / 12, raised where needed so that the
            # transverse-shear rotation mode (stiffness A kappa G t / 4 per node) stays at c / L_s,
            # half the translational stability limit (rotational inertia scaling, as LS-DYNA does)
            G_s = E_s / (2 * (1 + nu_s))
            i_req = sh_area * part_shear[sh_part] * G_s * sh_t * Ls**2 * rho_sh * sh_rho_scale * (1 - nu_s**2) / (4 * np.where(E_s > 0, E_s, 1.0))
            i_slot = np.maximum(m_sh / 4.0 * (sh_t**2 + sh_area) / 12.0, i_req)
            np.add.at(inertia, sh_nodes.reshape(-1), np.repeat(i_slot, 4))
        if nbm:
            E_b = mat_params[part_mat[bm_part], int(km.P_E)].astype(np.float64)
            nu_b = mat_params[part_mat[bm_part], int(km.P_NU)].astype(np.float64)
            rho_b = mat_params[part_mat[bm_part], int(km.P_RHO)].astype(np.float64)
            G_b = E_b / (2 * (1 + nu_b))
            A_b, Iy_b, Iz_b, J_b = part_area[bm_part], part_iyz[bm_part, 0], part_iyz[bm_part, 1], part_j[bm_part]
            # beam dt (beam_section_kinematics): L / sqrt(E / rho)
            bm_rho_scale = mass_scaling_factor(np.where(mat_law[part_mat[bm_part]] != 20, bm_len / np.sqrt(E_b / rho_b), np.inf), dt2ms,
                                               uniform=uniform)
            added_bm = rho_b * A_b * bm_len * (bm_rho_scale - 1.0)
            rho_b = rho_b * bm_rho_scale  # the rotational inertia below scales with it
            m_b = rho_b * A_b * bm_len
            slots_node.append(bm_nodes.reshape(-1))
            slots_part.append(np.repeat(bm_part, 2))
            slots_mass.append(np.repeat(m_b / 2.0, 2))
            # rotational inertia: physical rho L/2 (Iy + Iz), raised where a rotational mode would be
            # faster than 80% of the axial limit 2c/L: I >= k_rot / (1.6 c / L)^2 (k_rot: bending,
            # shear, torsion stiffness at a node)
            k_rot = np.maximum.reduce([4 * E_b * np.maximum(Iy_b, Iz_b) / bm_len, part_shear[bm_part] * G_b * A_b * bm_len / 4,
                                       G_b * J_b / bm_len])
            i_node = np.maximum(rho_b * bm_len / 2 * (Iy_b + Iz_b), k_rot * rho_b * bm_len**2 / (2.56 * E_b))
            np.add.at(inertia, bm_nodes.reshape(-1), np.repeat(i_node, 2))
        node_mass = np.zeros(nn)
        if slots_node:
            sn_all, sp_all, sm_all = np.concatenate(slots_node), np.concatenate(slots_part), np.concatenate(slots_mass)
            np.add.at(node_mass, sn_all, sm_all)
        for eid, nid, m in self._masses:
            node_mass[node_index([nid], f"*ELEMENT_MASS {eid}")[0]] += m
        if dt2ms > 0.0 and nd:
            # springs and dampers below the target step get nodal mass: their dt 2 sqrt(m*/k) (spring)
            # or 2 m*/c (damper) >= DT2MS needs m* >= k DT2MS^2 / 4 (c DT2MS / 2), which each end at
            # 2 m* guarantees (m* >= min(m1, m2) / 2); never taken away, also with DT2MS > 0
            k_d = np.abs(d_coef.astype(np.float64))
            for k in np.nonzero(d_kind == int(kd.DISCRETE_SPRING_CURVE))[0]:
                cx, cy = self.curves[int(curve_ids[d_curve[k]])]
                k_d[k] = abs(float(d_scale[k])) * (np.abs(np.diff(cy) / np.maximum(np.diff(cx), 1e-30)).max() if len(cx) > 1 else 0.0)
            damper = d_kind == int(kd.DISCRETE_DAMPER)
            m1, m2 = node_mass[d_nodes[:, 0]], node_mass[d_nodes[:, 1]]
            m_star = m1 * m2 / np.maximum(m1 + m2, 1e-300)
            need = np.where(damper, 0.5 * k_d * dt2ms, 0.25 * k_d * dt2ms ** 2)  # the m* the target needs
            low = (m_star < need * (1.0 - 1e-9)) & (k_d > 0.0)
            req = np.zeros(nn)
            np.maximum.at(req, d_nodes[low].reshape(-1), np.repeat(2.0 * need[low], 2))
            add = np.maximum(req - node_mass, 0.0)
            hit = np.nonzero(add > 0.0)[0]
            spring_added = np.zeros(npart)
            if len(hit):  # the added mass is the (first) spring's part's, for matsum and the report
                owner = {int(n): int(d_part[k]) for k in np.nonzero(low)[0] for n in d_nodes[k]}
                hit_part = np.array([owner[int(n)] for n in hit])
                node_mass[hit] += add[hit]
                np.add.at(spring_added, hit_part, add[hit])
                slots_node.append(hit.astype(np.int32))
                slots_part.append(hit_part.astype(np.int32))
                slots_mass.append(add[hit])
                sn_all, sp_all, sm_all = np.concatenate(slots_node), np.concatenate(slots_part), np.concatenate(slots_mass)
        else:
            spring_added = None
        added_per_part = np.zeros(npart) if spring_added is None else spring_added
        if nh:
            np.add.at(added_per_part, hex_part, added_el)
        if nsh:
            np.add.at(added_per_part, sh_part, added_sh)
        if nbm:
            np.add.at(added_per_part, bm_part, added_bm)

        # node -> part mass shares (per-part kinetic energy in matsum)
        if slots_node:
            key = sn_all.astype(np.int64) * npart + sp_all.astype(np.int64)
            ukey, inv = np.unique(key, return_inverse=True)
            msum = np.bincount(inv, weights=sm_all)
            sn, sp = ukey // npart, ukey % npart
            frac = msum / np.where(node_mass[sn] > 0, node_mass[sn], 1.0)
            node_part_share = (sn, sp, frac)
        else:
            node_part_share = (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0))

        # nodal loads
        load_index = np.full(nn, -1, np.int32)
        load_rows: dict[int, int] = {}
        load_curve_l, load_scale_l = [], []
        for nodes, dof, lcid, scale in self._loads:
            idx = np.arange(nn) if nodes is None else node_index(nodes, "*LOAD_NODE")
            ci = curve_idx(lcid, "*LOAD_NODE")
            for i in idx:
                if int(i) not in load_rows:
                    load_rows[int(i)] = len(load_curve_l)
                    load_curve_l.append([-1] * 6)
                    load_scale_l.append([0.0] * 6)
                r = load_rows[int(i)]
                load_curve_l[r][dof - 1] = ci
                load_scale_l[r][dof - 1] += scale
                load_index[i] = r
        load_curve = np.asarray(load_curve_l, np.int32).reshape(-1, 6)
        load_scale = np.asarray(load_scale_l, np.float32).reshape(-1, 6)
        if len(load_curve) == 0:
            load_curve, load_scale = np.full((1, 6), -1, np.int32), np.zeros((1, 6), np.float32)

        n_rigid_el = int(np.sum(mat_law[part_mat[hex_part]] == 20)) + int(np.sum(mat_law[part_mat[sh_part]] == 20)) \
            + int(np.sum(mat_law[part_mat[bm_part]] == 20))
        if nh + nd + nsh + nbm - n_rigid_el == 0 and self.controls.dt_max <= 0.0 and self.controls.dt_max_curve is None:
            raise InputError("*CONTROL_TIMESTEP: a model without deformable elements needs a maximum time step (dt_max)")

        # rigid bodies (host assembly; warpcrash/rigid.py)
        from . import rigid as rigid_mod

        rbs = rigid_mod.build(self, node_ids, xyz, node_mass, v0, part_ids, part_index, hex_nodes, hex_part, sh_nodes,
                              sh_part, sh_t, bm_nodes, bm_part, part_area, node_index,
                              lambda lc: curve_idx(lc, "*BOUNDARY_PRESCRIBED_MOTION_RIGID"), rigid_motion)
        # zero-mass check: a free node that carries an element or load needs mass
        used = np.zeros(nn, bool)
        if slots_node:
            used[sn_all] = True
        if nd:
            used[d_nodes.reshape(-1)] = True
        free = ((bc_mask & 7) != 7) & ((rbs.node_body < 0) if rbs is not None else True)  # body nodes move with their body
        if self.controls.rwpnal < 0.0:
            raise InputError(f"*CONTROL_CONTACT: RWPNAL = {self.controls.rwpnal} < 0 (every node by penalty) is not supported "
                             "(0: rigid-body nodes pass the rigid walls, > 0: they meet them by a penalty)")
        rw_pen = np.nonzero((wall_mask != 0) & (rbs.node_body >= 0))[0] if (rbs is not None and self.controls.rwpnal > 0.0) \
            else np.zeros(0, np.int64)
        bad = np.nonzero(used & free & (node_mass <= 0.0))[0]
        if len(bad):
            nid = int(node_ids[bad[0]])
            where = ""
            if nd:
                hit = np.nonzero((d_nodes == bad[0]).any(axis=1))[0]
                if len(hit):
                    where = f" (used by *ELEMENT_DISCRETE {int(discrete_ids[hit[0]])})"
            raise InputError(f"*NODE {nid}: zero mass on an unconstrained node{where}; add *ELEMENT_MASS or fix it")

        if rbs is not None:
            on_rb = rbs.node_body >= 0
            bad = np.nonzero(on_rb & (bc_mask != 0))[0]
            if len(bad):
                raise InputError(f"*BOUNDARY_SPC: node {int(node_ids[bad[0]])} belongs to rigid body "
                                 f"'{rbs.labels[rbs.node_body[bad[0]]]}'; constrain the body with *MAT_RIGID CMO/CON1/CON2")
            bad = np.nonzero(on_rb & ((pm_index >= 0) | (load_index >= 0)))[0]
            if len(bad):
                raise InputError(f"node {int(node_ids[bad[0]])} of rigid body '{rbs.labels[rbs.node_body[bad[0]]]}': "
                                 "prescribed motion and nodal loads on rigid-body nodes are not supported yet")
        # shell pressure loads
        pr_sh, pr_nodes, pr_curve, pr_scale = [], [], [], []
        for shells, parts, lcid, scale in self._pressures:
            if shells is not None:
                order = np.argsort(sh_ids)
                pos = np.searchsorted(sh_ids[order], shells).clip(0, max(nsh - 1, 0))
                bad = sh_ids[order][pos] != shells if nsh else np.ones(len(shells), bool)
                if np.any(bad):
                    raise InputError(f"*LOAD_SHELL_SET: shell {int(shells[np.argmax(bad)])} is not defined")
                sel = order[pos]
            else:
                sel = np.nonzero(np.isin(sh_part, [part_idx(p, "*LOAD_SHELL_SET") for p in parts]))[0]
            pr_sh.append(sel)
            pr_nodes.append(sh_nodes[sel].reshape(-1, 4))
            pr_curve.append(np.full(len(sel), curve_idx(lcid, "*LOAD_SHELL_SET")))
            pr_scale.append(np.full(len(sel), scale))
        shell_of_key = self._rows_by_nodes(sh_nodes) if self._seg_pressures else {}
        for segs, lcid, scale, key in self._seg_pressures:
            q = node_index(segs, f"{key}: segment")
            pr_nodes.append(q)
            pr_sh.append(np.array([shell_of_key.get(tuple(k), -1) for k in np.sort(q, axis=1)], np.int64))
            pr_curve.append(np.full(len(q), curve_idx(lcid, key)))
            pr_scale.append(np.full(len(q), scale))
        pr_sh = np.concatenate(pr_sh).astype(np.int32) if pr_sh else np.zeros(0, np.int32)
        pr_nodes = np.concatenate(pr_nodes).astype(np.int32) if pr_nodes else np.zeros((0, 4), np.int32)
        from . import constraints as constraints_mod

        node_mass_dyn = node_mass  # the masses the cycle integrates (ties move slaves' to their segments)
        ties = tpen = None
        # the segments ties and contacts act on, found once for both
        selector = self._surface_selector(sh_nodes, sh_part, hex_nodes, hex_part, node_index) if (self.ties or self.contacts) else None
        if self.ties:
            surface, all_faces, _, _ = selector
            node_mass_dyn = node_mass.copy()
            def part_nodes(pids, key):  # the nodes of the shells, solids and beams of parts pids
                for p in pids:
                    if p not in part_index:
                        raise InputError(f"{key}: slave part {p} is not defined")
                return part_element_nodes([part_index[p] for p in pids], (sh_nodes, sh_part), (hex_nodes, hex_part),
                                          (bm_nodes, bm_part))

            ties, notes = constraints_mod.build_ties(self, node_ids, xyz, v0, node_mass_dyn, inertia, bc_mask, pm_index, rbs,
                                                     node_index, part_index, surface, sh_nodes, sh_t, all_faces, part_nodes)
            tpen, notes_pen = constraints_mod.build_offset_ties(self, node_ids, xyz, node_mass_dyn, inertia, bc_mask, node_index,
                                                                part_index, surface, sh_nodes, sh_t, all_faces, part_nodes, rbs)
            for note in notes + notes_pen:
                warnings.warn(note, stacklevel=2)
            if ties is not None and tpen is not None:  # a massless constraint slave gives a penalty tie no stiffness
                both = np.intersect1d(ties[0], np.concatenate([tpen[0], tpen[1].reshape(-1)]))
                if len(both):
                    raise InputError(f"*CONTACT_TIED_..._TO_SURFACE_OFFSET: node {int(node_ids[both[0]])} is a slave of a "
                                     "constraint tie (no _OFFSET): tie it by one form only")
            x0_dev = wp.array(xyz, dtype=wp.vec3d, device=d)  # the slaves moved onto their segments
        cons = constraints_mod.build(self, xyz, node_mass_dyn, bc_mask, rbs, node_index, part_index, sh_nodes)
        if ties is not None:  # a massless slave would give a spring, joint or weld no stiffness and no step limit
            linked = np.concatenate([d_nodes.reshape(-1), np.asarray(cons["joint_pairs"]).reshape(-1),
                                     np.asarray(cons["weld_pairs"]).reshape(-1)]).astype(np.int64)
            both = np.intersect1d(ties[0], linked)
            if len(both):
                raise InputError(f"*CONTACT_TIED_..._TO_SURFACE: slave node {int(node_ids[both[0]])} is also a node of a spring, "
                                 "joint or spotweld: tie another node, or attach those to the master side")
            loaded = ties[0][load_index[ties[0]] >= 0]  # node_update integrates no massless node: the load would be lost
            if len(loaded):
                raise InputError(f"*LOAD_NODE: node {int(node_ids[loaded[0]])} is a tied slave node (constraint form, no mass of "
                                 "its own) and would lose its load: load a node of its master segment, or tie it by the _OFFSET form")
        arr = lambda a, dt: wp.array(a, dtype=dt, device=d)  # noqa: E731
        contacts = self._contact_interfaces(d, node_ids, xyz, node_index, part_ids, part_index, hex_nodes, hex_part,
                                            vol.numpy() if nh else np.zeros(0), sh_nodes, sh_part, sh_t, bm_nodes, bm_part,
                                            selector)
        model = Model(
            device=d,
            units=self.units,
            controls=self.controls,
            node_ids=node_ids,
            x0=x0_dev,
            v0=arr(v0, wp.vec3d),
            mass=arr(node_mass_dyn.astype(np.float32), float),
            bc_mask=arr(bc_mask, int),
            spc_frame=arr(spc_frame if spc_frames else np.full(1, -1, np.int32), int),
            spc_frames=arr(spc_frames_arr, wp.mat33d),
            pm_index=arr(pm_index, int),
            pm_curve=arr(pm_curve, int),
            pm_scale=arr(pm_scale, float),
            pm_vad=arr(pm_vad, int),
            curve_ids=curve_ids,
            c_start=arr(np.asarray(starts or [0], np.int32), int),
            c_count=arr(np.asarray(cnts or [0], np.int32), int),
            cx=arr(np.concatenate(cxs).astype(np.float32) if cxs else np.zeros(1, np.float32), float),
            cy=arr(np.concatenate(cys).astype(np.float32) if cys else np.zeros(1, np.float32), float),
            material_ids=material_ids,
            mat_law=arr(mat_law, int),
            mat_params=mat_params_dev,
            mat_curve=arr(mat_curve, int),
            mat_rate_curve=arr(mat_rate_curve, int),
            mat_table=arr(mat_table, int),
            part_ids=part_ids,
            part_titles=[self.parts[int(p)].title for p in part_ids],
            part_mat=part_mat_dev,
            part_hg_type=arr(part_hg_type, int),
            part_hg_coef=arr(part_hg_coef, float),
            hex_ids=hex_ids,
            hex_nodes=hex_nodes_dev,
            hex_part=hex_part_dev,
            hex_vol0=vol,
            hex_rho_scale=arr((1.0 + added_el / np.where(el_mass > 0, el_mass, 1.0)).astype(np.float32), float),
            discrete_ids=discrete_ids,
            d_nodes=arr(d_nodes, int),
            d_part=d_part,
            d_kind=arr(d_kind, int),
            d_coef=arr(d_coef, float),
            d_curve=arr(d_curve, int),
            d_len0=arr(d_len0, float),
            d_scale=arr(d_scale, float),
            gravity=self.gravity,
            gravity_curve=gcurve,
            dt_max_curve=lctm,
            wall_ids=np.asarray([w.wid for w in self.walls], np.int64),
            wall_point=arr(wall_point, wp.vec3d),
            wall_normal=arr(wall_normal, wp.vec3d),
            wall_mu=arr(wall_mu, float),
            wall_mask=arr(wall_mask, int),
            rw_pen_nodes=arr(rw_pen.astype(np.int32), int),
            wall_kind=arr(wall_kind, int),
            wall_e1=arr(wall_e1, wp.vec3d),
            wall_radius=arr(wall_radius, float),
            wall_length=arr(wall_length, float),
            wall_mass=arr(wall_mass, float),
            wall_v0=wall_v0,
            wall_hp=arr(hp, wp.vec3),
            wall_hp_start=arr(hp_start, int),
            wall_hp_count=arr(hp_count, int),
            history_nodes=np.asarray(history, np.int64),
            inertia=arr(inertia.astype(np.float32) if (nsh + nbm) else np.zeros(1, np.float32), float),
            omega0=arr(omega0.astype(np.float32) if (nsh + nbm) else np.zeros((1, 3), np.float32), wp.vec3),
            load_index=arr(load_index, int),
            load_curve=arr(load_curve, int),
            load_scale=arr(load_scale, float),
            shell_ids=sh_ids,
            sh_nodes=arr(sh_nodes, int),
            sh_part=arr(sh_part, int),
            sh_part_host=sh_part,
            sh_ip_offset=arr(sh_ip_offset, int),
            sh_rho_scale=arr(sh_rho_scale.astype(np.float32), float),
            sh_ip_shell=arr(sh_ip_shell, int),
            sh_ip_stride=arr(sh_ip_stride, int),
            sh_thick0=arr(sh_t.astype(np.float32), float),
            sh_ip_count=n_sh_ip,
            part_ip_start=arr(part_ip_start, int),
            part_nip=arr(part_nip, int),
            part_shear_factor=arr(part_shear, float),
            part_stiffness_damping=arr(part_beta, float),
            part_thick_update=arr(part_tupd, int),
            quad_z=arr(np.asarray(quad_z, np.float32), float),
            quad_w=arr(np.asarray(quad_w, np.float32), float),
            beam_ids=bm_ids,
            bm_nodes=arr(bm_nodes, int),
            bm_part=arr(bm_part, int),
            bm_part_host=bm_part,
            bm_sp_offset=arr(bm_sp_offset, int),
            bm_sp_beam=arr(sp_beam, int),
            bm_rho_scale=arr(bm_rho_scale.astype(np.float32), float),
            bm_e2_0=arr(bm_e2.astype(np.float32), wp.vec3),
            bm_sp_count=n_bm_sp,
            part_sp_start=arr(part_sp_start, int),
            part_sp_count=arr(part_sp_count, int),
            part_torsion_j=arr(part_j, float),
            sec_y=arr(np.asarray(sec_y, np.float32), float),
            sec_z=arr(np.asarray(sec_z, np.float32), float),
            sec_w=arr(np.asarray(sec_w, np.float32), float),
            inertia_host=inertia,
            source=self,
            contacts=contacts,
            rigid=rbs,
            constraints=cons,
            pr_nodes=wp.array(pr_nodes, dtype=int, device=d),
            pr_shells=wp.array(pr_sh, dtype=int, device=d),
            pr_curve=wp.array(np.concatenate(pr_curve).astype(np.int32) if pr_curve else np.zeros(0, np.int32), dtype=int, device=d),
            pr_scale=wp.array(np.concatenate(pr_scale).astype(np.float32) if pr_scale else np.zeros(0, np.float32), dtype=float, device=d),
            node_mass_host=node_mass,
            node_mass_kinetic=None if ties is None else node_mass_dyn,
            tie_slave=arr(ties[0] if ties else np.zeros(0, np.int32), int),
            tie_seg=arr(ties[1] if ties else np.zeros((0, 4), np.int32), int),
            tie_w=arr(ties[2] if ties else np.zeros((0, 4), np.float32), wp.vec4),
            tie_rot=arr(ties[3] if ties else np.zeros(0, np.int32), int),
            tie_d0=arr(ties[5] if ties else np.zeros((0, 3), np.float32), wp.vec3),
            tie_count=len(ties[0]) if ties else 0,
            tpen_slave=arr(tpen[0] if tpen else np.zeros(0, np.int32), int),
            tpen_seg=arr(tpen[1] if tpen else np.zeros((0, 4), np.int32), int),
            tpen_w=arr(tpen[2] if tpen else np.zeros((0, 4), np.float32), wp.vec4),
            tpen_d0=arr(tpen[3] if tpen else np.zeros((0, 3), np.float32), wp.vec3),
            tpen_scale=arr(tpen[4] if tpen else np.zeros(0, np.float32), float),
            tpen_meff=arr(tpen[5] if tpen else np.zeros(0, np.float32), float),
            tpen_ids=tpen[6] if tpen else np.zeros(0, np.int64),
            tpen_rot=arr(tpen[7] if tpen else np.zeros(0, np.int32), int),
            tpen_ieff=arr(tpen[8] if tpen else np.zeros(0, np.float32), float),
            tpen_count=len(tpen[0]) if tpen else 0,
            added_mass_per_part=added_per_part,
            node_part_share=node_part_share,
            hex_part_host=hex_part,
        )
        return model

    def _surface_selector(self, sh_nodes, sh_part, hex_nodes, hex_part, node_index):
        """The segments contacts and ties act on: shells and exterior solid faces (a face no other
        solid shares). Returns (surface, all_faces, face_elem, face_outer): all_faces the (6 n_hex, 4)
        faces, face_elem their solid, face_outer the exterior mask, and surface(key, pidx, segs, what)
        the (shell mask, face mask) of the segments of parts pidx, or of the segments segs (node
        ids, *SET_SEGMENT) matched to the shells and exterior solid faces they name (key, what:
        the keyword and side named in errors)."""
        from .io.surface import HEX_FACES

        all_faces = hex_nodes[:, HEX_FACES].reshape(-1, 4) if len(hex_nodes) else np.zeros((0, 4), np.int64)
        face_elem = np.repeat(np.arange(len(hex_nodes)), 6)
        if len(all_faces):
            _, inv, cnt = np.unique(np.sort(all_faces, axis=1), axis=0, return_inverse=True, return_counts=True)
            face_outer = cnt[inv.reshape(-1)] == 1
        else:
            face_outer = np.zeros(0, bool)
        seg_table = {}  # sorted node indices -> ("shell" or "face", index): *SET_SEGMENT lookups

        def surface(key, pidx, segs, what):
            if segs is None:
                return np.isin(sh_part, pidx), np.isin(hex_part[face_elem], pidx) & face_outer
            if not seg_table:  # shells win over a solid face on the same nodes
                seg_table.update((k, ("face", i)) for k, i in self._rows_by_nodes(all_faces, np.nonzero(face_outer)[0]).items())
                seg_table.update((k, ("shell", i)) for k, i in self._rows_by_nodes(sh_nodes).items())
            sh, fa = np.zeros(len(sh_nodes), bool), np.zeros(len(all_faces), bool)
            for ids, q in zip(segs, np.sort(node_index(segs, f"{key}: {what} segment"), axis=1)):
                hit = seg_table.get(tuple(q))
                if hit is None:
                    raise InputError(f"{key}: {what} segment {tuple(int(n) for n in ids)} (*SET_SEGMENT) is not "
                                     "the face of a shell or the exterior face of a solid element")
                (sh if hit[0] == "shell" else fa)[hit[1]] = True
            return sh, fa

        return surface, all_faces, face_elem, face_outer

    def _contact_interfaces(self, d, node_ids, xyz, node_index, part_ids, part_index, hex_nodes, hex_part, hex_vol, sh_nodes,
                            sh_part, sh_t, bm_nodes, bm_part, selector):
        """Device data of each contact interface: slave nodes, segments, thickness offsets. Beams of a
        single surface's parts contribute their nodes as slaves, offset by half the section's size.
        ``selector``: _surface_selector's result (None without contacts)."""
        from .model import ContactInterface

        out = []
        if not self.contacts:
            return out
        nn = len(node_ids)
        # contact thickness of each shell: t, or for a single surface with SSTHK = 0,
        # min(t, 0.4 x shortest edge) (LS-DYNA); a node's half thickness is its shells' largest
        sh_t_single = sh_t
        if len(sh_nodes):
            P = xyz[sh_nodes]
            edges = np.linalg.norm(P - np.roll(P, -1, axis=1), axis=2)
            edges = np.where(edges > 0.0, edges, np.inf)  # a triangle's collapsed edge n3 = n4
            sh_t_single = np.minimum(sh_t, 0.4 * edges.min(axis=1))

        from .constraints import shell_node_half

        shell_half, shell_half_single = shell_node_half(nn, sh_nodes, sh_t), shell_node_half(nn, sh_nodes, sh_t_single)
        half_size = np.array([0.5 * max(self.sections[self.parts[int(p)].secid].get("dims", (0.0,))[:2])
                              if self.sections[self.parts[int(p)].secid]["kind"] == "beam" else 0.0 for p in part_ids])

        def beam_half(pidx):
            # half the section size of the beams of parts pidx (None: every beam) at their nodes; a
            # beam outside the interface (a stiffener on a contact shell) gives its nodes no offset
            half = np.zeros(nn)
            if len(bm_nodes):
                sel = np.ones(len(bm_part), bool) if pidx is None else np.isin(bm_part, pidx)
                np.maximum.at(half, bm_nodes[sel].reshape(-1), np.repeat(half_size[bm_part[sel]], 2))
            return half
        # SOFT = 0 stiffness of every shell and exterior solid face: K A / max diagonal (shells),
        # K A^2 / V (solids), K = E / (3 (1 - 2 nu)) the bulk modulus of the part's material
        bulk = np.zeros(len(part_ids))
        for i, pid in enumerate(part_ids):
            prm = self.materials[self.parts[int(pid)].mid].params
            if "e" in prm:
                bulk[i] = prm["e"] / (3.0 * (1.0 - 2.0 * prm.get("pr", 0.0)))

        def quad_area_diag(q):
            P = xyz[q]
            d1, d2 = P[:, 2] - P[:, 0], P[:, 3] - P[:, 1]
            return 0.5 * np.linalg.norm(np.cross(d1, d2), axis=1), np.maximum(np.linalg.norm(d1, axis=1), np.linalg.norm(d2, axis=1))

        sh_k = np.zeros(len(sh_nodes))
        if len(sh_nodes):
            A, dg = quad_area_diag(sh_nodes)
            sh_k = bulk[sh_part] * A / np.maximum(dg, 1e-30)
        surface, all_faces, face_elem, face_outer = selector
        face_k = np.zeros(len(all_faces))
        if len(all_faces):
            A, _ = quad_area_diag(all_faces)
            face_k = np.repeat(bulk[hex_part] / np.maximum(hex_vol, 1e-30), 6) * A * A
        # a node's own stiffness: the mean over its shells and solid faces
        node_k_sum = np.zeros(nn)
        node_k_cnt = np.zeros(nn)
        for conn, k in ((sh_nodes, sh_k), (all_faces, face_k)):
            if len(conn):
                np.add.at(node_k_sum, conn.reshape(-1), np.repeat(k, 4))
                np.add.at(node_k_cnt, conn.reshape(-1), 1.0)
        node_k = np.divide(node_k_sum, node_k_cnt, out=np.zeros(nn), where=node_k_cnt > 0)

        def part_nodes(pi):  # the nodes of the elements of parts pi (shells, solids, beams)
            return part_element_nodes(pi, (sh_nodes, sh_part), (hex_nodes, hex_part), (bm_nodes, bm_part))

        for c in self.contacts:
            cid = c["cid"]
            sided = c["kind"] == "surface_to_surface"
            for p in list(c["parts"] or []) + list(c["master"] or []):
                if p not in part_index:
                    raise InputError(f"*CONTACT {cid}: part {p} is not defined")
            slave_pidx = [part_index[p] for p in c["parts"] or []]
            # the segments: single surface its parts', nodes to surface the master's, surface to
            # surface both sides' (side 1 the master's, side 0 the slave's)
            if c["kind"] == "single_surface":
                m_sh, m_fa = surface(f"*CONTACT {cid}", slave_pidx, None, "")
                sh_sel, fa_sel = m_sh, m_fa
            else:
                m_sh, m_fa = surface(f"*CONTACT {cid}", [part_index[p] for p in c["master"] or []], c.get("master_segs"), "master")
                sh_sel, fa_sel = m_sh, m_fa
                if sided:
                    s_sh, s_fa = surface(f"*CONTACT {cid}", slave_pidx, c.get("slave_segs"), "slave")
                    sh_sel, fa_sel = m_sh | s_sh, m_fa | s_fa
            capped = c["kind"] == "single_surface" and c.get("ssthk", 0) == 0
            t_c, shell_h = (sh_t_single, shell_half_single) if capped else (sh_t, shell_half)
            sh_i, fa_i = np.nonzero(sh_sel)[0], np.nonzero(fa_sel)[0]
            seg = np.concatenate([sh_nodes[sh_i].reshape(-1, 4), all_faces[fa_i].reshape(-1, 4)]).astype(np.int32)
            half = np.concatenate([0.5 * t_c[sh_i], np.zeros(len(fa_i))])
            two = np.concatenate([np.ones(len(sh_i), np.int32), np.zeros(len(fa_i), np.int32)])
            elem = np.concatenate([sh_i, -1 - face_elem[fa_i]])
            segk = np.concatenate([sh_k[sh_i], face_k[fa_i]])
            seg_side = np.concatenate([m_sh[sh_i], m_fa[fa_i]]).astype(np.int32)
            if len(seg) == 0:
                raise InputError(f"*CONTACT {cid}: the master parts have no shell or solid segments")
            if c["kind"] in ("single_surface", "surface_to_surface"):
                bpidx = slave_pidx + [part_index[p] for p in c["master"] or []] if sided else slave_pidx
                beam_nodes = bm_nodes[np.isin(bm_part, bpidx)].reshape(-1) if len(bm_nodes) else np.zeros(0, np.int32)
                slave = np.unique(np.concatenate([seg.reshape(-1), beam_nodes]))
                node_h = np.maximum(shell_h, beam_half(bpidx))
            elif c["slave"] is None and c["parts"]:
                slave = part_nodes(slave_pidx)
                node_h = np.maximum(shell_h, beam_half(slave_pidx))
            else:
                slave = np.arange(nn) if c["slave"] is None else node_index(c["slave"], f"*CONTACT {cid}")
                node_h = np.maximum(shell_h, beam_half(None))
            # a node of the slave side is on side 0 (one on both sides too), the rest on side 1
            slave_side = np.zeros(0, np.int32)
            if sided:
                side0 = np.union1d(part_nodes(slave_pidx), np.concatenate([sh_nodes[s_sh].reshape(-1), all_faces[s_fa].reshape(-1)]))
                slave_side = (~np.isin(slave, side0)).astype(np.int32)
            P = xyz[seg]
            diag = np.maximum(np.linalg.norm(P[:, 2] - P[:, 0], axis=1), np.linalg.norm(P[:, 3] - P[:, 1], axis=1))
            # size classes (diagonal up to 2, 4, 8 x the median, and beyond), each in its own grid
            # with its own reach, so that a few coarse segments (a road, a rim band) do not set
            # every node's search radius; segments are stored class by class
            cls = np.minimum(np.ceil(np.log2(np.maximum(diag / (2.0 * np.median(diag)), 1.0))).astype(int),
                             CONTACT_SIZE_CLASSES - 1)
            order = np.argsort(cls, kind="stable")
            seg, cls, diag = seg[order], cls[order], diag[order]
            half, two, elem, segk = (a[order] for a in (half, two, elem, segk))
            seg_side = seg_side[order] if sided else seg_side
            # each segment's largest reach: half its diagonal (centroid to its farthest point), its
            # thickness offset, and a motion margin of at most half a diagonal (10 cycles: safe
            # below ~5% of the wave speed, ~300 m/s relative in steel); a class's grid reaches as
            # far as its farthest-reaching segment; the broad phase adds each slave node's own
            # thickness offset (one thick beam must not widen every node's search) and uses the
            # margin the motion needs (kernels/contact.py: contact_margin_finalize)
            seg_reach = diag + half
            class_start, class_count, class_radius = [], [], []
            for k in np.unique(cls):
                sel = np.nonzero(cls == k)[0]
                class_start.append(int(sel[0]))
                class_count.append(len(sel))
                class_radius.append(float(seg_reach[sel].max()))
            scale = c["slsfac"]
            out.append(ContactInterface(
                cid=cid, kind=c["kind"], friction=c["friction"], sofscl=c["sofscl"],
                class_start=class_start, class_count=class_count, class_radius=class_radius,
                seg_reach=wp.array(seg_reach.astype(np.float32), dtype=float, device=d),
                seg_half_diag=wp.array((0.5 * diag).astype(np.float32), dtype=float, device=d),
                soft=c["soft"], fd=c["fd"], dc=c["dc"], vdc=c["vdc"], vc=c.get("vc", 0.0), ignore=c.get("ignore", 0),
                seg_k=wp.array((scale * c["sfm"] * segk).astype(np.float32), dtype=float, device=d),
                slave_k=wp.array((scale * c["sfs"] * node_k[slave]).astype(np.float32), dtype=float, device=d),
                slave_nodes=wp.array(slave.astype(np.int32), dtype=int, device=d),
                slave_half_thick=wp.array(node_h[slave].astype(np.float32), dtype=float, device=d),
                seg_nodes=wp.array(seg, dtype=int, device=d),
                seg_half_thick=wp.array(half.astype(np.float32), dtype=float, device=d),
                seg_two_sided=wp.array(two.astype(np.int32), dtype=int, device=d),
                seg_elem=wp.array(elem.astype(np.int32), dtype=int, device=d),
                origin=tuple(xyz.mean(axis=0)),
                sided=int(sided),
                seg_side=wp.array(seg_side if sided else np.zeros(1, np.int32), dtype=int, device=d),
                slave_side=wp.array(slave_side if sided else np.zeros(1, np.int32), dtype=int, device=d),
                slave_side_host=slave_side if sided else None,
            ))
        return out
