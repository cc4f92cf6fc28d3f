"""Model (immutable topology and parameters on the device) and State (time-varying arrays).

Every array is flat, structure of arrays, indexed by internal indices 0..n-1; user (LS-DYNA) ids
live in the ``*_ids`` host arrays. Units: the model's consistent system (default mm, ms, kg, kN,
GPa; energy in kN*mm = J).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import warp as wp

from .kernels.common import mat34, vec6
from .kernels.rigid_wall import WALL_CHUNK



@dataclass
class UnitSystem:
    """Names of the consistent unit system, used in result file headers."""

    length: str = "mm"
    time: str = "ms"
    mass: str = "kg"
    force: str = "kN"
    stress: str = "GPa"
    energy: str = "J"

    @property
    def velocity(self) -> str:
        return f"{self.length}/{self.time}"

    @property
    def acceleration(self) -> str:
        return f"{self.length}/{self.time}^2"


@dataclass
class Controls:
    """Run controls (LS-DYNA *CONTROL_TERMINATION, *CONTROL_TIMESTEP, *CONTROL_BULK_VISCOSITY,
    *DATABASE_* intervals)."""

    end_time: float = 1.0
    """ENDTIM [ms]."""
    end_cycles: int = 0
    """*CONTROL_TERMINATION ENDCYC: stop after this many cycles (0: no limit)."""
    dt_min_factor: float = 0.0
    """*CONTROL_TERMINATION DTMIN: stop once the step falls below DTMIN x the first step (0: never);
    checked after each block of cycles (the host reads dt there anyway), not every cycle."""
    tssfac: float = 0.9
    """Time step scale factor TSSFAC [-]."""
    dt_max: float = 0.0
    """Largest time step allowed [ms] (0: none)."""
    dt_max_curve: int | None = None
    """LCTM: curve id of the largest time step vs time [ms] (overrides dt_max)."""
    dt2ms: float = 0.0
    """Mass scaling |DT2MS| [ms] (0: none), as LS-DYNA's DT2MS < 0: elements whose dt is below it get
    the mass that raises it to |DT2MS|; the step is then at least TSSFAC |DT2MS|."""
    dt2ms_uniform: bool = False
    """LS-DYNA's DT2MS > 0 instead: every deformable element's dt is brought to |DT2MS|, mass added
    where it is below and taken away where it is above (the added mass can be negative)."""
    bulk_q1: float = 1.5
    """Quadratic bulk viscosity coefficient Q1 [-]."""
    bulk_q2: float = 0.06
    """Linear bulk viscosity coefficient Q2 [-]."""
    glstat_dt: float = 0.0
    """Interval of glstat/matsum/rwforc/nodout output [ms] (0: end_time / 100)."""
    energy_ratio_limit: float = 1.5
    """A run whose energy ratio passes this stops as unstable."""
    mass_damping: float = 0.0
    """Global mass-proportional damping D_s [1/ms] (*DAMPING_GLOBAL)."""
    rwpnal: float = 0.0
    """RWPNAL (*CONTROL_CONTACT card 1): > 0, the nodes of rigid bodies meet the rigid walls through a
    penalty force, stiffness RWPNAL x RW_PENALTY m / dt^2 per node (kernels/rigid_wall.py); 0, they
    pass through them, as LS-DYNA's constraint method ignores rigid-body nodes."""
    contact_rebuild_cycles: int = 10
    """NSBCS (*CONTROL_CONTACT card 2): cycles of motion at the largest speed that the contact
    candidates' motion margin covers [-] (margin 4 x NSBCS x dt x the largest speed, between 0.2
    and 1 half diagonal of each segment). LS-DYNA sorts every NSBCS cycles; here the broad phase
    runs when the contact nodes' measured relative motion since the last one reaches the smallest
    segment's margin (solver.update_contact_candidates), so no node moves past its candidates
    whatever its speed does, and a model that only translates is not sorted again."""


@dataclass
class ContactInterface:
    """One penalty contact interface: slave nodes against segments (quads; triangles n3 = n4)."""

    cid: int
    kind: str
    friction: float  # FS, static Coulomb coefficient
    sofscl: float
    slave_nodes: wp.array
    slave_half_thick: wp.array  # shell offset of each slave node [mm]
    seg_nodes: wp.array  # (n_seg, 4)
    seg_half_thick: wp.array  # shell offset of each segment [mm] (0: solid face)
    seg_two_sided: wp.array  # 1: shell (both sides), 0: solid face (outward normal)
    seg_elem: wp.array  # element of the segment: shell index, or -1 - hex index
    origin: tuple  # float32 broad-phase frame origin [mm]
    seg_k: wp.array = None  # SOFT = 0 segment stiffness [kN/mm]
    slave_k: wp.array = None  # SOFT = 0 slave node stiffness [kN/mm] (0: none, the segment's is used)
    soft: int = 1
    fd: float = 0.0  # dynamic Coulomb coefficient
    dc: float = 0.0  # exponential decay coefficient [ms/mm]
    vdc: float = 0.0  # viscous damping, percent of critical
    vc: float = 0.0  # VC: friction force at most VC x the contacted segment's area [GPa] (0: no limit)
    ignore: int = 0  # IGNORE: 1 tolerates initial penetrations (tracked per slave node)
    class_start: list = None  # first segment of each size class (segments stored class by class)
    class_count: list = None  # segments per size class
    class_radius: list = None  # reach of each size class [mm]
    # surface to surface: each segment's and slave node's side (0 slave parts, 1 master parts); a
    # node meets only the other side's segments (sided = 0: one side, arrays of length 1)
    sided: int = 0
    seg_side: wp.array = None
    slave_side: wp.array = None
    slave_side_host: np.ndarray | None = None
    seg_reach: wp.array = None  # largest reach of each segment [mm] (its diagonal + thickness offsets)
    seg_half_diag: wp.array = None  # half of each segment's longer diagonal [mm]

    @property
    def radius(self) -> float:
        """Broad-phase reach of the segments [mm]: the largest class reach (each slave node adds
        its own half thickness)."""
        return max(self.class_radius)


@dataclass
class Model:
    """Topology and parameters of one model on one device; immutable during a run.

    Node arrays have shape (node_count,), hex arrays (hex_count,), discrete arrays
    (discrete_count,), part arrays (part_count,), material arrays (material_count,).
    """

    device: str
    units: UnitSystem
    controls: Controls
    # nodes
    node_ids: np.ndarray  # host, user node ids
    x0: wp.array  # initial coordinates [mm], vec3d
    v0: wp.array  # initial velocities [mm/ms], vec3d
    mass: wp.array  # lumped nodal mass incl. added mass [kg], float32
    bc_mask: wp.array  # SPC bits 0..2 = x, y, z fixed, int32
    spc_frame: wp.array  # per node: its SPC's local frame (row of spc_frames) or -1 global (length 1: all global)
    spc_frames: wp.array  # (n_frames,) mat33, rows the local x, y, z axes (*BOUNDARY_SPC CID)
    pm_index: wp.array  # row of pm_curve/pm_scale or -1, int32
    pm_curve: wp.array  # prescribed velocity curve per dof or -1, (n_pm, 3) int32
    pm_scale: wp.array  # prescribed velocity scale per dof, (n_pm, 3) float32
    pm_vad: wp.array  # VAD per dof: 0 velocity, 1 acceleration, 2 displacement, (n_pm, 3) int32
    # curves (flattened, scale factors and offsets applied)
    curve_ids: np.ndarray
    c_start: wp.array
    c_count: wp.array
    cx: wp.array
    cy: wp.array
    # materials and parts
    material_ids: np.ndarray
    mat_law: wp.array  # LS-DYNA law number, int32
    mat_params: wp.array  # (material_count, N_MAT_PARAMS) float32, see kernels.materials
    mat_curve: wp.array  # yield / crush curve index or -1
    mat_rate_curve: wp.array  # LCSR curve index (yield scale vs strain rate) or -1
    mat_table: wp.array  # LCSS *DEFINE_TABLE: the curve row of its strain rates (mat_curve -1), or -1
    part_ids: np.ndarray
    part_titles: list
    part_mat: wp.array  # material index per part
    part_hg_type: wp.array  # hourglass IHQ per part
    part_hg_coef: wp.array  # hourglass QM per part
    # hexahedra
    hex_ids: np.ndarray
    hex_nodes: wp.array  # (hex_count, 8) node indices
    hex_part: wp.array  # part index
    hex_vol0: wp.array  # initial volume [mm^3]
    hex_rho_scale: wp.array  # density factor from mass scaling (1 = none)
    # discrete elements
    discrete_ids: np.ndarray
    d_nodes: wp.array  # (discrete_count, 2)
    d_part: np.ndarray  # host part index
    d_kind: wp.array  # DISCRETE_SPRING_LINEAR / _CURVE / DAMPER
    d_coef: wp.array  # K [kN/mm] or C [kN ms/mm]
    d_curve: wp.array  # force-deflection curve index or -1
    d_len0: wp.array  # undeformed length [mm] (initial length minus OFFSET)
    d_scale: wp.array  # S: force scale factor
    # loads
    gravity: tuple
    gravity_curve: int
    dt_max_curve: int  # curve index of the dt cap (LCTM) or -1
    # analytic rigid walls (kernels.rigid_wall): plane, cylinder, prism; planar walls may move
    wall_ids: np.ndarray
    wall_point: wp.array  # vec3d: point of the plane / base point of the solid
    wall_normal: wp.array  # unit vec3d: plane normal (allowed side) / axis of the solid
    wall_mu: wp.array  # Coulomb friction
    wall_mask: wp.array  # per node bit w: node is slave of wall w
    wall_kind: wp.array  # 0 plane, 1 cylinder, 2 prism, 3 finite plane
    wall_e1: wp.array  # unit vec3d, profile u axis of prisms
    wall_radius: wp.array  # cylinder radius [mm]
    wall_length: wp.array  # solid length along the axis [mm]
    wall_mass: wp.array  # moving planar wall mass [kg] (0: fixed)
    wall_v0: np.ndarray  # (n_wall, 3) initial wall velocity [mm/ms]
    wall_hp: wp.array  # prism profile half-planes (n_u, n_v, c), vec3
    wall_hp_start: wp.array
    wall_hp_count: wp.array
    # history nodes
    history_nodes: np.ndarray  # host node indices
    # rotational degrees of freedom and nodal loads
    inertia: wp.array  # lumped rotational inertia [kg mm^2] per node (shell/beam nodes), or length 1 if none
    load_index: wp.array  # row of load_curve/load_scale or -1
    load_curve: wp.array  # (n_loaded, 6) curve per dof (forces, moments) or -1
    load_scale: wp.array  # (n_loaded, 6) scale factors
    # Belytschko-Tsay shells
    shell_ids: np.ndarray
    sh_nodes: wp.array  # (shell_count, 4) node indices (triangle: n3 = n4)
    sh_part: wp.array
    sh_part_host: np.ndarray
    sh_ip_offset: wp.array  # row of this shell's first integration point in the point arrays
    sh_ip_stride: wp.array  # rows between its points: point k at sh_ip_offset + k sh_ip_stride (builder.shell_point_rows)
    sh_rho_scale: wp.array  # density factor from mass scaling (1 = none)
    sh_ip_shell: wp.array  # the shell of each integration-point row (the inverse of sh_ip_offset)
    sh_thick0: wp.array  # initial thickness [mm]
    sh_ip_count: int
    part_ip_start: wp.array  # first row of the part's rule in quad_z/quad_w
    part_nip: wp.array  # integration points through the thickness
    part_shear_factor: wp.array  # transverse shear factor (shells, beams)
    part_stiffness_damping: wp.array  # Rayleigh beta [time] per part (*DAMPING_PART_STIFFNESS; shells)
    part_thick_update: wp.array  # 1: shell thickness follows the thickness strain
    quad_z: wp.array  # through-thickness points in [-1, 1]
    quad_w: wp.array  # weights (sum 2)
    # beams
    beam_ids: np.ndarray
    bm_nodes: wp.array  # (beam_count, 2)
    bm_part: wp.array
    bm_part_host: np.ndarray
    bm_sp_offset: wp.array  # first row of this beam's section points in the sp arrays
    bm_sp_beam: wp.array  # the beam of each section-point row (the inverse of bm_sp_offset)
    bm_rho_scale: wp.array  # density factor from mass scaling (1 = none)
    bm_e2_0: wp.array  # initial section y axis (unit, normal to the beam)
    bm_sp_count: int
    part_sp_start: wp.array  # first row of the part's section points in sec_y/sec_z/sec_w
    part_sp_count: wp.array
    part_torsion_j: wp.array  # torsion constant J [mm^4]
    sec_y: wp.array  # section point y [mm]
    sec_z: wp.array  # section point z [mm]
    sec_w: wp.array  # section point area weight [mm^2]
    inertia_host: np.ndarray
    # host bookkeeping
    node_mass_host: np.ndarray
    added_mass_per_part: np.ndarray  # [kg]
    node_part_share: tuple  # (node idx, part idx, mass fraction) for per-part kinetic energy
    hex_part_host: np.ndarray
    contacts: list = field(default_factory=list)  # ContactInterface
    curves: object = None  # kernels.common.CurveTable over c_start, c_count, cx, cy
    mats: object = None  # kernels.materials.MaterialTable over mat_law, mat_params, mat_curve
    walls: object = None  # kernels.rigid_wall.WallTable over the wall_* arrays
    rigid: object = None  # rigid.RigidBodies (host) or None; device tables built in __post_init__
    rb: object = None  # kernels.rigid_body.RigidBodyTable
    rb_node_body: wp.array = None  # body index per node or -1 (length 1 without bodies)
    rb_offset: wp.array = None  # body-frame offset of each body node from the centre [mm], vec3d
    constraints: dict = None  # constraints.build host arrays (joints, spotwelds, joint stiffness)
    # *CONTACT_TIED_NODES_TO_SURFACE: slave node, its segment's nodes (n, 4) and shape weights
    # (vec4); the slaves' translational mass is their segments' (mass), node_mass_kinetic the
    # nodal masses of the kinetic energy then (None without ties: node_mass_host)
    omega0: wp.array = None  # initial rotational velocities of shell and beam nodes [rad/ms] (vec3)
    tie_slave: wp.array = None
    tie_seg: wp.array = None
    tie_w: wp.array = None
    tie_rot: wp.array = None  # 1: the slave's rotation tied too (*CONTACT_TIED_SHELL_EDGE_TO_SURFACE)
    tie_d0: wp.array = None  # _CONSTRAINED_OFFSET: the slave's offset in its segment's corotational axes (vec3; else 0)
    tie_count: int = 0
    # *CONTACT_TIED_..._TO_SURFACE_OFFSET (penalty): slave node, segment nodes (n, 4), weights
    # (vec4), offset in the segment's axes (vec3), spring scale 0.1 SFS, m*, tie id (host)
    tpen_slave: wp.array = None
    tpen_seg: wp.array = None
    tpen_w: wp.array = None
    tpen_d0: wp.array = None
    tpen_scale: wp.array = None
    tpen_meff: wp.array = None
    tpen_ids: np.ndarray = None
    tpen_rot: wp.array = None  # 1: _BEAM_OFFSET (rotation held, the offset's moment carried)
    tpen_ieff: wp.array = None  # I* of the rotational spring [kg mm^2]
    tpen_count: int = 0
    node_mass_kinetic: np.ndarray = None
    rw_pen_nodes: wp.array = None  # rigid-body nodes under a rigid wall, pushed out by a penalty (RWPNAL > 0)
    pr_nodes: wp.array = None  # segments under pressure (*LOAD_SHELL_SET, *LOAD_SEGMENT(_SET)): (k, 4) node indices
    pr_shells: wp.array = None  # each loaded segment's shell (its failure ends the load), or -1
    pr_curve: wp.array = None  # pressure curve index or -1
    pr_scale: wp.array = None  # pressure scale [GPa]
    cons: dict = None  # their device arrays (see _build_constraint_tables)
    source: object = None  # the ModelBuilder this model was finalized from (host; for deck export)

    def __post_init__(self):
        from .kernels.common import CurveTable
        from .kernels.materials import MaterialTable

        self.curves = CurveTable()
        self.curves.start, self.curves.count, self.curves.x, self.curves.y = self.c_start, self.c_count, self.cx, self.cy
        self.mats = MaterialTable()
        self.mats.law, self.mats.params, self.mats.curve = self.mat_law, self.mat_params, self.mat_curve
        self.mats.rate_curve = self.mat_rate_curve
        self.mats.table = self.mat_table
        from .kernels.rigid_wall import WallTable

        self.walls = WallTable()
        w = self.walls
        w.kind, w.point, w.axis, w.e1, w.radius, w.length = (self.wall_kind, self.wall_point, self.wall_normal,
                                                             self.wall_e1, self.wall_radius, self.wall_length)
        w.mu, w.mass, w.hp, w.hp_start, w.hp_count = self.wall_mu, self.wall_mass, self.wall_hp, self.wall_hp_start, self.wall_hp_count
        self._build_rigid_tables()
        self._build_constraint_tables()

    def _build_constraint_tables(self):
        c = self.constraints or {}
        d = self.device

        def up(name, dtype, empty_shape):
            a = c.get(name)
            if a is None or len(a) == 0:
                return wp.zeros(empty_shape, dtype=dtype, device=d)
            return wp.array(np.asarray(a), dtype=dtype, device=d)

        self.cons = dict(
            joint_pairs=up("joint_pairs", int, (0, 2)), joint_axis=up("joint_axis", int, (0, 2)),
            joint_scale=up("joint_scale", float, 0), joint_meff=up("joint_meff", float, 0),
            joint_damp=up("joint_damp", float, 0),
            weld_pairs=up("weld_pairs", int, (0, 2)), weld_normal=up("weld_normal", wp.vec3, 0),
            weld_offset=up("weld_offset", wp.vec3, 0),
            weld_meff=up("weld_meff", float, 0), weld_strength=up("weld_strength", wp.vec4, 0),
            js_bodies=up("js_bodies", int, (0, 2)), js_axis=up("js_axis", wp.vec3d, 0), js_coef=up("js_coef", wp.vec4, 0),
        )

    @property
    def joint_pair_count(self) -> int:
        return 0 if not self.constraints else len(self.constraints["joint_pairs"])

    @property
    def weld_count(self) -> int:
        return 0 if not self.constraints else len(self.constraints["weld_pairs"])

    @property
    def joint_stiffness_count(self) -> int:
        return 0 if not self.constraints else len(self.constraints["js_bodies"])

    def _build_rigid_tables(self):
        from .kernels.rigid_body import RigidBodyTable

        d = self.device
        r = self.rigid
        t = RigidBodyTable()
        if r is None:
            self.rb_node_body = wp.full(1, -1, dtype=int, device=d)
            self.rb_offset = wp.zeros(1, dtype=wp.vec3d, device=d)
            i1 = wp.zeros(1, dtype=int, device=d)
            t.mass, t.inertia, t.inertia_inv = (wp.zeros(1, dtype=wp.float64, device=d), wp.zeros(1, dtype=wp.mat33d, device=d),
                                                wp.zeros(1, dtype=wp.mat33d, device=d))
            t.con = t.chunk_body = t.chunk_start = t.chunk_count = t.chunk_nodes = i1
            t.body_chunk_start = t.body_chunk_count = i1
            t.pm_curve = wp.full((1, 6), -1, dtype=int, device=d)
            t.pm_scale = wp.zeros((1, 6), dtype=float, device=d)
            t.pm_vad = wp.zeros((1, 6), dtype=int, device=d)
            t.load_curve = wp.full((1, 6), -1, dtype=int, device=d)
            t.load_scale = wp.zeros((1, 6), dtype=float, device=d)
            self.rb = t
            return
        x0 = self.x0.numpy()
        off = np.zeros((len(x0), 3))
        on = r.node_body >= 0
        off[on] = x0[on] - r.com[r.node_body[on]]
        self.rb_node_body = wp.array(r.node_body.astype(np.int32), dtype=int, device=d)
        self.rb_offset = wp.array(off, dtype=wp.vec3d, device=d)
        i32 = lambda a: wp.array(np.asarray(a, np.int32), dtype=int, device=d)  # noqa: E731
        t.mass = wp.array(r.mass, dtype=wp.float64, device=d)
        t.inertia = wp.array(r.inertia, dtype=wp.mat33d, device=d)
        t.inertia_inv = wp.array(np.linalg.inv(r.inertia), dtype=wp.mat33d, device=d)
        t.con = i32(r.con)
        t.pm_curve = wp.array(r.pm_curve.astype(np.int32), dtype=int, device=d)
        t.pm_scale = wp.array(r.pm_scale.astype(np.float32), dtype=float, device=d)
        t.pm_vad = wp.array(r.pm_vad.astype(np.int32), dtype=int, device=d)
        t.load_curve = wp.array(r.load_curve.astype(np.int32), dtype=int, device=d)
        t.load_scale = wp.array(r.load_scale.astype(np.float32), dtype=float, device=d)
        t.chunk_body, t.chunk_start, t.chunk_count, t.chunk_nodes = (i32(r.chunk_body), i32(r.chunk_start),
                                                                     i32(r.chunk_count), i32(r.chunk_nodes))
        t.body_chunk_start, t.body_chunk_count = i32(r.body_chunk_start), i32(r.body_chunk_count)
        self.rb = t

    @property
    def rigid_count(self) -> int:
        return 0 if self.rigid is None else self.rigid.count

    @property
    def has_sliding(self) -> bool:
        """Contacts or penalty ties: their forces' work is the sliding interface energy."""
        return bool(self.contacts) or self.tpen_count > 0

    @property
    def node_count(self) -> int:
        return len(self.node_ids)

    @property
    def hex_count(self) -> int:
        return len(self.hex_ids)

    @property
    def discrete_count(self) -> int:
        return len(self.discrete_ids)

    @property
    def shell_count(self) -> int:
        return len(self.shell_ids)

    def shell_point_rows(self) -> np.ndarray:
        """(shell_count, largest point count) host table: column k holds the row of each shell's
        point k in the point arrays (sh_stress, sh_eps_p, ...), -1 past its part's NIP."""
        nip = self.part_nip.numpy()[self.sh_part_host]
        k = np.arange(int(nip.max()) if len(nip) else 0)
        rows = self.sh_ip_offset.numpy()[:, None] + k[None, :] * self.sh_ip_stride.numpy()[:, None]
        return np.where(k[None, :] < nip[:, None], rows, -1)

    @property
    def beam_count(self) -> int:
        return len(self.beam_ids)

    @property
    def has_rotations(self) -> bool:
        return self.shell_count + self.beam_count > 0

    @property
    def spc_nodes(self) -> np.ndarray:
        """Indices of the nodes with a *BOUNDARY_SPC dof (bc_mask bits 0-5), rigid-body nodes
        excluded (their bodies carry them): the nodes whose reactions spcforc sums."""
        if getattr(self, "_spc_nodes", None) is None:
            mask = self.bc_mask.numpy() & 63
            rb = self.rb_node_body.numpy() if self.rb_node_body.shape[0] == self.node_count else None
            self._spc_nodes = np.nonzero((mask != 0) & (True if rb is None else rb < 0))[0]
        return self._spc_nodes

    @property
    def element_count(self) -> int:
        return self.hex_count + self.discrete_count + self.shell_count + self.beam_count

    @property
    def dt_offsets(self) -> dict:
        """Offsets of each element family in the shared element-dt buffer."""
        o = {"hex": 0, "discrete": self.hex_count}
        o["shell"] = o["discrete"] + self.discrete_count
        o["beam"] = o["shell"] + self.shell_count
        return o

    @property
    def total_mass(self) -> float:
        return float(self.node_mass_host.sum(dtype=np.float64))

    def state(self) -> "State":
        """Allocate the initial State (t = 0, initial coordinates and velocities)."""
        d = self.device
        nn, nh, nd = self.node_count, self.hex_count, self.discrete_count
        ns, nb = self.shell_count, self.beam_count
        nr = nn if self.has_rotations else 1
        kin = bool((self.mat_law.numpy() == 3).any())  # MAT_003 BETA < 1: back stresses per stress point
        return State(
            omega=wp.clone(self.omega0) if (self.has_rotations and self.omega0 is not None) else wp.zeros(nr, dtype=wp.vec3, device=d),
            alpha=wp.zeros(nr, dtype=wp.vec3, device=d),
            moment=wp.zeros(nr, dtype=wp.vec3, device=d),
            sh_thick=wp.clone(self.sh_thick0),
            sh_stress=wp.zeros((6, max(self.sh_ip_count, 1)), dtype=float, device=d),
            sh_eps_p=wp.zeros(max(self.sh_ip_count, 1), dtype=float, device=d),
            sh_back=wp.zeros((6, max(self.sh_ip_count, 1) if kin else 1), dtype=float, device=d),
            sh_hg=wp.zeros((5, ns), dtype=float, device=d),
            sh_ie=wp.zeros(ns, dtype=wp.float64, device=d),
            sh_hge=wp.zeros(ns, dtype=wp.float64, device=d),
            sh_failed=wp.zeros(ns, dtype=int, device=d),
            bm_e2=wp.clone(self.bm_e2_0),
            bm_stress=wp.zeros(max(self.bm_sp_count, 1), dtype=wp.vec3, device=d),
            bm_eps_p=wp.zeros(max(self.bm_sp_count, 1), dtype=float, device=d),
            bm_back=wp.zeros(max(self.bm_sp_count, 1) if kin else 1, dtype=wp.vec3, device=d),
            bm_torque=wp.zeros(nb, dtype=float, device=d),
            bm_ie=wp.zeros(nb, dtype=wp.float64, device=d),
            bm_failed=wp.zeros(nb, dtype=int, device=d),
            x=wp.clone(self.x0),
            v=wp.clone(self.v0),
            a=wp.zeros(nn, dtype=wp.vec3, device=d),
            f=wp.zeros(nn, dtype=wp.vec3, device=d),
            ext_work=wp.zeros(nn, dtype=wp.float64, device=d),
            damp_work=wp.zeros(nn, dtype=wp.float64, device=d),
            ext_pending=wp.zeros(nn, dtype=wp.float64, device=d),
            damp_pending=wp.zeros(nn, dtype=wp.float64, device=d),
            wall_force=wp.zeros((max(len(self.wall_ids), 1), nn), dtype=wp.vec3, device=d),
            wall_disp=wp.zeros(max(len(self.wall_ids), 1), dtype=wp.vec3d, device=d),
            wall_vel=wp.array(self.wall_v0.astype(np.float64), dtype=wp.vec3d, device=d),
            wall_partial=wp.zeros((max(len(self.wall_ids), 1), -(-nn // WALL_CHUNK)), dtype=wp.vec3d, device=d),
            wall_work=wp.zeros(max(len(self.wall_ids), 1), dtype=wp.float64, device=d),
            wall_pending=wp.zeros(max(len(self.wall_ids), 1), dtype=wp.float64, device=d),
            **_rigid_state_arrays(self),
            **_constraint_state_arrays(self),
            f_press=wp.zeros(nn if (self.pr_shells is not None and self.pr_shells.shape[0]) else 1, dtype=wp.vec3, device=d),
            spc_force=wp.zeros(nn if len(self.spc_nodes) else 1, dtype=wp.vec3, device=d),
            spc_moment=wp.zeros(nr if len(self.spc_nodes) else 1, dtype=wp.vec3, device=d),
            wall_ke=wp.array(0.5 * self.wall_mass.numpy().astype(np.float64) * (self.wall_v0 ** 2).sum(axis=1), dtype=wp.float64, device=d),
            stress=wp.zeros(nh, dtype=vec6, device=d),
            eps_p=wp.zeros(nh, dtype=float, device=d),
            back=wp.zeros(max(nh, 1) if kin else 1, dtype=vec6, device=d),
            hg_stress=wp.zeros(nh, dtype=mat34, device=d),
            visc_stress=wp.zeros(nh, dtype=vec6, device=d),
            ie=wp.zeros(nh, dtype=wp.float64, device=d),
            hge=wp.zeros(nh, dtype=wp.float64, device=d),
            failed=wp.zeros(nh, dtype=int, device=d),
            d_force=wp.zeros(nd, dtype=float, device=d),
            d_ie=wp.zeros(nd, dtype=wp.float64, device=d),
            elem_dt=wp.zeros(max(nh + nd + ns + nb, 1), dtype=float, device=d),
            fc=wp.zeros(nn if self.has_sliding else 1, dtype=wp.vec3, device=d),
            contact_work=wp.zeros(nn if self.has_sliding else 1, dtype=wp.float64, device=d),
            contact_pending=wp.zeros(nn if self.has_sliding else 1, dtype=wp.float64, device=d),
            contact_force=[wp.zeros(c.slave_nodes.shape[0], dtype=wp.vec3, device=d) for c in self.contacts],
            contact_init_pen=[wp.full(c.slave_nodes.shape[0], -1.0, dtype=float, device=d) for c in self.contacts],
            dt=wp.zeros(2, dtype=float, device=d),
            time=wp.zeros(1, dtype=wp.float64, device=d),
            cycle=wp.zeros(1, dtype=int, device=d),
            status=wp.zeros(2, dtype=int, device=d),
        )


def _rigid_state_arrays(model) -> dict:
    """State arrays of the rigid bodies (length 1 placeholders without bodies)."""
    d = model.device
    r = model.rigid
    nb = max(model.rigid_count, 1)
    nc = max(len(r.chunk_body), 1) if r is not None else 1
    com = r.com if r is not None else np.zeros((1, 3))
    L = np.einsum("bij,bj->bi", r.inertia, r.omega0) if r is not None else np.zeros((1, 3))
    ke = 0.5 * (r.mass * (r.v0 ** 2).sum(1) + (L * r.omega0).sum(1)) if r is not None else np.zeros(1)
    quat = np.tile([0.0, 0.0, 0.0, 1.0], (nb, 1))
    return dict(
        rb_com=wp.array(com, dtype=wp.vec3d, device=d),
        rb_vel=wp.array(r.v0 if r is not None else np.zeros((1, 3)), dtype=wp.vec3d, device=d),
        rb_quat=wp.array(quat, dtype=wp.quatd, device=d),
        rb_L=wp.array(L, dtype=wp.vec3d, device=d),
        rb_omega=wp.array(r.omega0 if r is not None else np.zeros((1, 3)), dtype=wp.vec3d, device=d),
        rb_ext_work=wp.zeros(nb, dtype=wp.float64, device=d),
        rb_ext_pending=wp.zeros(nb, dtype=wp.float64, device=d),
        rb_ke=wp.array(ke, dtype=wp.float64, device=d),
        rb_partial_f=wp.zeros(nc, dtype=wp.vec3d, device=d),
        rb_partial_t=wp.zeros(nc, dtype=wp.vec3d, device=d),
        rb_extra_t=wp.zeros(nb, dtype=wp.vec3d, device=d),
    )


def _constraint_state_arrays(model) -> dict:
    d = model.device
    tf = model.constraints["weld_tf"] if model.weld_count else np.zeros(0)
    return dict(
        joint_force=wp.zeros(model.joint_pair_count, dtype=wp.vec3, device=d),
        weld_failed=wp.zeros(model.weld_count, dtype=int, device=d),
        weld_rot=wp.array(np.tile([0.0, 0.0, 0.0, 1.0], (model.weld_count, 1)).astype(np.float32), dtype=wp.quat, device=d),
        weld_fail_time=wp.array(np.asarray(tf, np.float64), dtype=wp.float64, device=d),
        weld_fn=wp.zeros(model.weld_count, dtype=float, device=d),
        weld_fs=wp.zeros(model.weld_count, dtype=float, device=d),
        js_angle=wp.zeros(model.joint_stiffness_count, dtype=float, device=d),
        tpen_theta=wp.zeros(model.tpen_count, dtype=wp.vec3, device=d),
        tpen_moment=wp.zeros(model.tpen_count, dtype=wp.vec3, device=d),
        tpen_rot_work=wp.zeros(model.tpen_count, dtype=wp.float64, device=d),
    )


@dataclass
class State:
    """Time-varying arrays. Nodal: x (vec3d) [mm], v (vec3d) [mm/ms] at t-dt/2 after a cycle,
    a (vec3) [mm/ms^2], f (vec3) [kN]; ext_work / damp_work per node: work up to t^n [J];
    ext_pending / damp_pending: f^n/2 . (x^{n+1} - x^n), the half interval not yet closed [J].
    Hex history: stress (Cauchy, Voigt) [GPa], eps_p effective plastic strain, hg_stress hourglass
    generalized forces [kN] (viscous forms: last cycle's),
    visc_stress bulk-viscosity/damping stress of the last cycle [GPa], ie / hge internal and hourglass energy [J], failed (1 = eroded).
    Discrete: d_force [kN], d_ie [J]. Scalars on the device: dt = [dt^{n-1/2}, dt^{n+1/2}] [ms],
    time [ms], cycle, status = [first non-finite node + 1, first inverted hex + 1]."""

    x: wp.array
    v: wp.array
    a: wp.array
    f: wp.array
    ext_work: wp.array
    damp_work: wp.array
    ext_pending: wp.array
    damp_pending: wp.array
    wall_force: wp.array
    # analytic walls: displacement [mm] and velocity [mm/ms] (moving walls), per-block force sums,
    # work of the nodes on the wall, its pending half and kinetic energy [J]
    wall_disp: wp.array
    wall_vel: wp.array
    wall_partial: wp.array
    wall_work: wp.array
    wall_pending: wp.array
    wall_ke: wp.array
    # rigid bodies: centre [mm], velocity [mm/ms], orientation, angular momentum [kg mm^2/ms],
    # angular velocity [rad/ms] (at t - dt/2), work of gravity and constraints, KE [J]; gather sums
    rb_com: wp.array
    rb_vel: wp.array
    rb_quat: wp.array
    rb_L: wp.array
    rb_omega: wp.array
    rb_ext_work: wp.array
    rb_ext_pending: wp.array
    rb_ke: wp.array
    rb_partial_f: wp.array  # per gather chunk: force and torque about the centre
    rb_partial_t: wp.array
    rb_extra_t: wp.array
    # constraints: joint pair forces [kN]; spotwelds failed flag, failure time (TF until then) [ms],
    # normal / shear force [kN]; joint stiffness angle [rad]
    joint_force: wp.array
    weld_failed: wp.array
    weld_rot: wp.array  # rotation of each weld's offset since t = 0
    weld_fail_time: wp.array
    weld_fn: wp.array
    weld_fs: wp.array
    js_angle: wp.array
    tpen_theta: wp.array  # _BEAM_OFFSET ties: the slave's rotation relative to its segment [rad], vec3
    tpen_moment: wp.array  # _BEAM_OFFSET ties: the rotational spring's moment on the slave, last cycle [kN mm]
    tpen_rot_work: wp.array  # _BEAM_OFFSET ties: the rotational spring's work on the nodes [J] (float64; glstat sliding)
    f_press: wp.array  # nodal forces of the pressure loads [kN] (length 1 without)
    # *BOUNDARY_SPC reactions at t^n [kN, kN mm]: the force / moment the constraint applies to each
    # constrained node, written by node_update for those nodes only (length 1 without SPCs)
    spc_force: wp.array
    spc_moment: wp.array
    stress: wp.array
    eps_p: wp.array
    back: wp.array  # MAT_003 back stress (deviatoric, Voigt) [GPa]; 1 row unless the model has MAT_003 BETA < 1
    hg_stress: wp.array
    visc_stress: wp.array
    ie: wp.array
    hge: wp.array
    failed: wp.array
    d_force: wp.array
    d_ie: wp.array
    elem_dt: wp.array
    dt: wp.array
    time: wp.array
    cycle: wp.array
    status: wp.array
    # rotational dofs: angular velocity at t - dt/2 [rad/ms], angular acceleration, moment [kN mm]
    omega: wp.array = None
    alpha: wp.array = None
    moment: wp.array = None
    # shells: thickness [mm]; per integration point row (Model.shell_point_rows): local stress
    # (Voigt, zz = 0) [GPa], component-major (6, rows), eps_p; hourglass generalized forces
    # (5, shells), internal / hourglass energy [J], failed (1 eroded, 2 collapsed)
    sh_thick: wp.array = None
    sh_stress: wp.array = None
    sh_eps_p: wp.array = None
    sh_back: wp.array = None  # MAT_003 back stress per point, (6, rows) (plane-stress form b, dev b = alpha) [GPa]; 1 row without MAT_003
    sh_hg: wp.array = None
    sh_ie: wp.array = None
    sh_hge: wp.array = None
    sh_failed: wp.array = None
    # beams: section y axis (unit), per section point (sigma_xx, tau_xy, tau_xz) [GPa] and eps_p,
    # torque [kN mm], internal energy [J], failed
    bm_e2: wp.array = None
    bm_stress: wp.array = None
    bm_eps_p: wp.array = None
    bm_back: wp.array = None  # MAT_003 back stress per section point (sigma, tau_xy, tau_xz) [GPa]; 1 row without MAT_003
    bm_torque: wp.array = None
    bm_ie: wp.array = None
    bm_failed: wp.array = None
    # contact: nodal contact forces [kN], their work and pending half [J], force per slave node
    fc: wp.array = None
    contact_work: wp.array = None
    contact_pending: wp.array = None
    contact_force: list = None
    contact_init_pen: list = None  # per interface, per slave node: tolerated initial penetration [mm] (IGNORE)
    extra: dict = field(default_factory=dict)
