"""The generic N2A/N3D flatbed truck as a finite-element model, built from ``TruckParameters``.

Frame of reference as in the seed (report 4.4): the truck travels in -X, Z up, ground at z = 0; the
front face of the bumper at x = 0, the front axle at x = FRONT_OVERHANG, the rear axle WHBASE
behind it. Units mm, ms, kg, kN, GPa.

Structure (seed 3.4-3.10) and how each piece is represented:
  - frame rails: C-section shells (web A = FADIM, flanges B = 71, thickness C = FCDIM), steel #1
    scaled by FRAMFIT; 7 crossmembers as beams (1: circular tube 100, 2-6: 100 x 100 box, 7 the
    rear one); crossmembers 1 and 2 (front, gearbox) on spotwelds failing at FRCMSN / FRCMSS;
  - flatbed: shell plate on two box longerons (beams sharing its nodes), the longerons tied to the
    rail top flanges by spotwelds without failure;
  - daily cab: a shell box (steel #2) with an elastic windshield on failing spotwelds, four cab
    mounts (beams; the rear pair fails at CABATEPS), six cab point masses of CABADMAS / 6;
  - front bumper (plastic shells) on a reinforcement beam, tied to the rail ends by spotwelds
    failing at FRBMPSN / FRBMPSS; rear underrun bar at RBMPZPOS;
  - engine: rigid block (ENGMAS) merged with the rigid gearbox (GBXMASS), a crushable-foam cover in
    front of it and the 70 GPa radiator shell part on the foam's front face, an oil pan (shells)
    below, four engine mounts (beams, FAIL 5) to the rails;
  - front axle: solid hexes (steel #1), its joint nodes held by a nodal rigid body at the centre;
    front knuckles (rigid) on vertical revolute joints (kingpins) with the turning spring
    FTSPRING / FTDAMP / FSPTB, steering arms joined by a tie rod (beam, spherical joints) in
    Ackermann layout (arm lines meet at the rear axle's centre);
  - rear axle with differential: one rigid body; each wheel (rigid rim + elastic tyre shells, E 0.3,
    nu 0.45, 850 kPa inside) on a revolute joint to its knuckle / the rear axle;
  - axle guidance: each axle on one vertical translational joint to a rigid guide tied to the rails
    (*CONSTRAINED_EXTRA_NODES), so the axle moves up and down only (no roll; the seed's stabilisers
    are left out: see docs/TRUCK.md); per wheel a suspension (linear spring, damper, upper and lower
    stoppers; deforc A-D) between the axle and the rail above it;
  - cargo (rigid, CARGMASS, size and position from CRG*), lashed to the flatbed (the flatbed nodes
    under it move with it); five rigid boxes (BOXnMASS) on box-holder beams.

Suspension preload: the report gives the linear spring rates (FSPRING 0.12, RSPRING 0.03 kN/mm)
but not the force at the built length; a rear wheel carries ~35 kN, which 0.03 kN/mm could only
hold after 1.2 m. The model is therefore built at its ride height and each linear spring carries
the static load of its wheel there (*ELEMENT_DISCRETE OFFSET), computed from the built masses by
statics (rigid sprung mass on two axles, lever rule); docs/TRUCK.md.

Structure masses the report does not give (axles, hubs, rims) are fixed component masses
(``COMPONENT_MASS``); the report says the densities of these parts are fixed and not meant for mass
distribution.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..builder import ModelBuilder
from ..errors import InputError
from ..mesh import hex_block, quad_grid
from .n2a_n3d import CAB_LENGTH, FLATBED_WIDTH, TruckParameters

FRONT_OVERHANG = 1300.0  # bumper face to front axle [mm] (area 1 of seed fig. 30, fixed)
FRAME_WIDTH = 850.0  # between the rail webs [mm] (EU truck frames: 850 mm outside)
CAB_X = (100.0, 2000.0)  # cab from behind the bumper to its rear wall [mm]
CAB_WIDTH, CAB_HEIGHT = 2300.0, 1700.0
CAB_ROOF_CROWN = 120.0  # rise of the roof's transverse arch [mm]
CAB_FLOOR_GAP = 150.0  # cab floor above the rail top [mm]
TYRE_WIDTH = 295.0  # 295/80 R22.5 (seed tab. 3)
RIM_RATIO = 571.5 / 1043.5  # rim / outer diameter of the default tyre type, kept when WHODIA scales
TYRE_PRESSURE = 8.5e-4  # 850 kPa [GPa]
# Rubber hysteresis as Rayleigh stiffness damping (*DAMPING_PART_STIFFNESS) of the tyres: a loss
# factor eta ~ 0.1 (damping ratio eta / 2 = 5%) at 1 kHz, the tyres' membrane modes; beta = eta /
# omega (scenarios/tyre_on_road.py runs one wheel with and without it).
TYRE_DAMPING_BETA = 0.1 / (2.0 * math.pi * 1.0)  # [ms]
PRESSURE_RAMP = 20.0  # [ms] (hoop period of the tyre ~6 ms)
GUIDE_MASS = 100.0  # spring hangers and the sprung half of the leaf packs, per axle [kg]
GRAVITY = 9.81e-3  # [mm/ms^2]

STEEL1 = dict(ro=7.85e-6, e=210.0, pr=0.28, sigy=0.6, etan=1.14, fail=0.3)  # conventional structural steel #1
STEEL2 = dict(ro=7.85e-6, e=207.0, pr=0.28, sigy=0.45, etan=1.0, fail=0.3)  # steel #2 (cab)
STEEL3 = dict(ro=7.85e-6, e=210.0, pr=0.28, sigy=0.35, etan=1.0, fail=0.3)  # steel #3 (flatbed, crossmembers)
PLASTIC = dict(ro=1.2e-6, e=40.0, pr=0.30, sigy=0.05, etan=0.10, fail=0.1)  # bumper, steps (seed 3.6)
ENGINE_SHELL = dict(ro=2.7e-6, e=70.0, pr=0.28, sigy=0.1, etan=0.01, fail=0.5)
OIL_PAN = dict(ro=7.85e-6, e=210.0, pr=0.28, sigy=0.3, etan=1.5, fail=0.5)
HOLDER = dict(ro=7.85e-6, e=210.0, pr=0.30, sigy=0.2, etan=1.0, fail=5.0)  # box holders, engine mounts
WINDOW = dict(ro=2.5e-6, e=72.0, pr=0.22)
TYRE = dict(ro=1.5e-6, e=0.3, pr=0.45)  # E, nu from the seed; rubber + cords ~1.5 t/m^3
# elements around a tyre at least, whatever the mesh size: a tyre of n facets rolls like a polygon,
# each tread node landing at v sin(pi / n) (20 facets at 150 mm: 4.4 m/s at 100 km/h, a 185 Hz
# hammering that steered the coarse truck and cost speed); 64 facets (45 mm tread elements, whose
# time step stays above the steel's) land at 1.4 m/s
TYRE_MIN_AROUND = 64
# The parts whose elements set the fine truck's step (the seed's 3 us: the plastic bumper, c = 6.1
# mm/us; the solid front axle; the rear underrun bar) are meshed no finer than this, the rest at h:
# a graded mesh like the seed's 14-47 mm, so that h = 18 gives ~150k elements at the 3 us step.
STEP_PART_H = 20.0  # [mm]
XBEARER_PITCH, POST_PITCH = 600.0, 150.0  # flatbed cross-bearers and longeron posts along x [mm]
# The mounts' legs reach this far along the rail from the mount (cab and engine mounts: a tripod;
# the rear underrun bar's hangers twice as far): a fixed footprint, not one node station (which
# made the fine truck's mounts narrow, nearly parallel legs). The coarse mesh's station, ~150 mm.
MOUNT_SPAN = 150.0  # [mm]
FINE_H = 18.0  # the fine mesh's element size [mm] (the GPU runs): 166,783 elements, 2.96 us
# The cab's flat 1 mm panels set no step; they are meshed no finer than the seed's coarsest cab
# elements (14-47 mm), so that the fine cab is the seed's and the fine truck stays under 200k.
CAB_H = 40.0  # [mm]
# The windshield's seam carries this much per mm of its length (normal and shear), shared among its
# spotwelds by their seam length, so the seam's strength does not change with the mesh.
WINDOW_SEAM_STRENGTH = 0.1  # [kN/mm]
THICKNESS = dict(cab=1.0, window=5.0, flatbed=3.0, bumper=4.0, tyre=20.0, radiator=2.0, oil_pan=2.0, rigid=2.0)

# Fixed component masses [kg] of parts the report models as rigid without a mass parameter:
# typical values for a 12 t two-axle truck (the report gives none). The rear axle (with
# differential, hubs and brakes; 600-800 kg on trucks of this class) is the closure term: 605 kg
# makes the default vehicle the seed's 9600 kg test vehicle (tab. 1).
COMPONENT_MASS = dict(rear_axle=605.0, front_knuckle=90.0, rim_front=45.0, rim_rear=45.0)
REAR_TYRES_DUAL = True  # N3D rear axles run twin tyres: one wheel of twice the width


@dataclass
class Truck:
    """What the builder made: the builder itself plus the ids scenarios and tests need."""
    builder: ModelBuilder
    params: TruckParameters
    parts: dict = field(default_factory=dict)  # name -> part id
    part_groups: dict = field(default_factory=dict)  # parameter group -> part ids (mass report)
    points: dict = field(default_factory=dict)  # measurement point name -> node id
    suspensions: dict = field(default_factory=dict)  # wheel -> {'A'..'D': element id}
    wheel_parts: list = field(default_factory=list)
    tyre_parts: list = field(default_factory=list)
    axle_x: tuple = (0.0, 0.0)
    static_wheel_load: dict = field(default_factory=dict)  # wheel -> [kN] spring preload
    sets: dict = field(default_factory=dict)  # seed part sets: name -> part set id
    node_ids: np.ndarray = None  # the vehicle's node ids


class _Ids:
    """Running id counters (nodes, elements, parts) for one vehicle in a builder."""

    def __init__(self, node=1, elem=1, part=1):
        self.node, self.elem, self.part = node, elem, part

    def nodes(self, n):
        out = np.arange(self.node, self.node + n)
        self.node += n
        return out

    def elems(self, n):
        out = np.arange(self.elem, self.elem + n)
        self.elem += n
        return out

    def pid(self):
        self.part += 1
        return self.part - 1


def _merge(coords, quads, tol=1e-6):
    """Merge coincident nodes of a patch set: (coords, quads) with shared nodes."""
    key = np.round(coords / tol).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return coords[first], inv.reshape(-1)[quads]


def _box_surface(lo, hi, h):
    """Closed quad surface of an axis-aligned box, element size about h, normals outward."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    d = hi - lo
    n = [max(1, int(round(d[i] / h))) for i in range(3)]
    ex, ey, ez = np.eye(3)
    faces = [(lo, d[1] * ey, d[0] * ex, n[1], n[0]), (lo + d[2] * ez, d[0] * ex, d[1] * ey, n[0], n[1]),
             (lo, d[0] * ex, d[2] * ez, n[0], n[2]), (lo + d[1] * ey, d[2] * ez, d[0] * ex, n[2], n[0]),
             (lo, d[2] * ez, d[1] * ey, n[2], n[1]), (lo + d[0] * ex, d[1] * ey, d[2] * ez, n[1], n[2])]
    cs, qs, base = [], [], 0
    for p0, du, dv, nu, nv in faces:
        c, q = quad_grid(p0, du, dv, nu, nv)
        cs.append(c)
        qs.append(q + base)
        base += len(c)
    return _merge(np.concatenate(cs), np.concatenate(qs))


def _seam_lengths(coords, quads):
    """Each boundary node's share of a quad patch's boundary: half its boundary edges' lengths."""
    e = np.sort(np.stack([quads, np.roll(quads, -1, axis=1)], axis=-1).reshape(-1, 2), axis=1)
    edges, count = np.unique(e, axis=0, return_counts=True)
    out: dict[int, float] = {}
    for a, b_ in edges[count == 1]:  # an edge of one quad only lies on the patch's boundary
        half = 0.5 * float(np.linalg.norm(coords[a] - coords[b_]))
        out[int(a)] = out.get(int(a), 0.0) + half
        out[int(b_)] = out.get(int(b_), 0.0) + half
    return out


class _Mesher:
    """Adds meshed pieces to the builder and keeps the node coordinates for lookups."""

    def __init__(self, b: ModelBuilder, ids: _Ids, h: float):
        self.b, self.ids, self.h = b, ids, h
        self.xyz: dict[int, np.ndarray] = {}

    def n(self, length, minimum=1, h=None):
        return max(minimum, int(round(length / (h or self.h))))

    def nodes(self, coords):
        coords = np.asarray(coords, float).reshape(-1, 3)
        nids = self.ids.nodes(len(coords))
        self.b.add_nodes(nids.copy(), coords)
        for i, c in zip(nids, coords):
            self.xyz[int(i)] = c
        return nids

    def shells(self, pid, coords, quads):
        nids = self.nodes(coords)
        eids = self.ids.elems(len(quads))
        self.b.add_shells(eids, pid, nids[quads])
        return nids, eids

    def beams(self, pid, nids, orientation):
        nids = np.asarray(nids)
        conn = np.stack([nids[:-1], nids[1:]], 1)
        eids = self.ids.elems(len(conn))
        self.b.add_beams(eids, pid, conn, np.asarray(orientation, float))
        return eids

    def legs(self, pid, apex, bases, orientation):
        """Beams from each base node to the one apex node: a triangulated (tripod or V) support.
        A single post on a shell node is a pin (shells have no drilling stiffness) and a set of
        parallel posts is a mechanism."""
        for bn in bases:
            self.beams(pid, [int(bn), int(apex)], orientation)

    def line(self, p0, p1, n):
        p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
        return self.nodes(p0 + np.linspace(0.0, 1.0, n + 1)[:, None] * (p1 - p0))

    def nearest(self, nids, point):
        nids = np.asarray(nids)
        d = [np.linalg.norm(self.xyz[int(i)] - point) for i in nids]
        return int(nids[int(np.argmin(d))])

    def within(self, nids, lo, hi):
        lo, hi = np.asarray(lo), np.asarray(hi)
        return np.array([int(i) for i in nids if np.all(self.xyz[int(i)] >= lo - 1e-6) and np.all(self.xyz[int(i)] <= hi + 1e-6)], np.int64)


def _plastic(b, mid, m, scale_e=1.0, scale_y=1.0):
    b.add_material_piecewise_linear_plasticity(mid, ro=m["ro"], e=m["e"] * scale_e, pr=m["pr"], sigy=m["sigy"] * scale_y,
                                               etan=m["etan"], fail=m["fail"])
    return mid


def tyre_mesh(centre, R: float, r_rim: float, width: float, n_around: int, n_width: int):
    """Rim band and pressurised tyre of one wheel about the y axis through ``centre``.

    Returns (rim coordinates, rim quads, tyre coordinates, tyre triangles as degenerate quads);
    the tyre's first and last n_around points are the rim's first and last rings (the beads). The profile
    in (y, r): bead at r_rim -> sidewall -> tread (n_width elements) -> sidewall -> bead, built
    at the unpressurised radius R0 = R / (1 + p R / (E t)), so that 850 kPa (membrane hoop strain
    p R / (E t)) inflates the tread to R. Every element is oriented inward, so the positive
    pressure acts outward. Triangles: a one-point quad's hourglass modes have no stiffness
    against the follower pressure's load stiffness (~p h per node against ~qm G t^3 / h^2), which
    at coarse meshes lets the tyre wrinkle and balloon; constant-strain triangles have no such
    mode. The split diagonals alternate (no chirality), and each triangle's merged node (n3 = n4,
    weight 1/2) lies off the rigid bead rings."""
    xa, wy, zc = (float(c) for c in centre)
    ang = 2.0 * np.pi * (np.arange(n_around) + 0.5) / n_around
    ring = np.stack([np.cos(ang), np.sin(ang)], 1)
    y0, y1 = wy - 0.5 * width, wy + 0.5 * width
    # rim band: n_width + 1 rings across (segments near the mesh size: one band across the width
    # would give rim segments of the tyre's width, and a contact reach that takes in the whole wheel)
    rim_c = np.array([[xa + r_rim * c, y, zc + r_rim * sn] for y in np.linspace(y0, y1, n_width + 1) for c, sn in ring])
    k = np.arange(n_around)
    rim_q = np.concatenate([np.stack([j * n_around + k, j * n_around + (k + 1) % n_around,
                                      (j + 1) * n_around + (k + 1) % n_around, (j + 1) * n_around + k], 1) for j in range(n_width)])
    R0 = R / (1.0 + TYRE_PRESSURE * R / (TYRE["e"] * THICKNESS["tyre"]))
    yy = np.linspace(y0, y1, n_width + 1)
    prof = [(y0, r_rim), (y0, 0.5 * (r_rim + R0))] + [(y, R0) for y in yy] + [(y1, 0.5 * (r_rim + R0)), (y1, r_rim)]
    tc = np.array([[xa + r * c, y, zc + r * sn] for (y, r) in prof for c, sn in ring])
    npf = len(prof)
    g = np.arange(len(tc)).reshape(npf, n_around)
    j2 = (np.arange(n_around) + 1) % n_around
    tq = np.stack([g[:-1, :].ravel(), g[1:, :].ravel(), g[1:, j2].ravel(), g[:-1, j2].ravel()], 1)
    X = tc[tq]
    nrm = np.cross(X[:, 2] - X[:, 0], X[:, 3] - X[:, 1])
    rad = X.mean(1) - np.array([xa, wy, zc])
    rad[:, 1] = np.where(np.abs(X.mean(1)[:, 1] - wy) > 0.5 * width - 1.0, X.mean(1)[:, 1] - wy, 0.0)
    outward = np.einsum("ij,ij->i", nrm, rad) > 0.0
    tq[outward] = tq[outward][:, ::-1]
    # split diagonals alternate like a checkerboard: a mesh of one diagonal direction is chiral
    # and, rolling, pushes sideways like a tyre's ply steer
    q_ring, q_col = np.divmod(np.arange(len(tq)), n_around)
    flip = ((q_ring + q_col) % 2 == 1)[:, None]
    tris = np.concatenate([np.where(flip, tq[:, [0, 1, 2]], tq[:, [3, 0, 1]]),
                           np.where(flip, tq[:, [0, 2, 3]], tq[:, [1, 2, 3]])])
    # each triangle turned (orientation kept) so that its repeated last node is off the bead rings
    ring_of = np.arange(len(tc)) // n_around
    for _ in range(2):
        on_bead = (ring_of[tris[:, 2]] == 0) | (ring_of[tris[:, 2]] == npf - 1)
        tris[on_bead] = tris[on_bead][:, [1, 2, 0]]
    tri = np.concatenate([tris, tris[:, 2:3]], axis=1)
    return rim_c, rim_q, tc, tri


def build_truck(params: TruckParameters | dict | None = None, h: float = 150.0, builder: ModelBuilder | None = None,
                self_contact: bool = True, first_id: int = 1) -> Truck:
    """Build the truck into ``builder`` (a new one by default) with element size about ``h`` mm
    (150: coarse, < 15k elements, for the CPU; 40: near the seed's 14-47 mm). Gravity, the road
    and the initial velocity are the scenario's (``scenarios/idle.py``, ``linear_track.py``)."""
    p = params if isinstance(params, TruckParameters) else TruckParameters(params or {})
    if not (10.0 <= h <= 400.0):
        raise InputError(f"truck mesh size h = {h} mm outside [10, 400]")
    dv = p.derived()
    b = builder or ModelBuilder()
    ids = _Ids(first_id, first_id, first_id)
    M = _Mesher(b, ids, h)
    h_step = max(h, STEP_PART_H)  # the parts that set the step
    T = Truck(b, p)
    groups = {g: [] for g in ("frame", "cab", "flatbed", "engine", "axles", "wheels", "bumper", "cargo", "boxes",
                              "mounts", "suspension")}

    def part(name, group, secid, mid, title=None, hg=None):
        pid = ids.pid()
        b.add_part(pid, secid, mid, hgid=hg, title=title or name)
        T.parts[name] = pid
        groups[group].append(pid)
        return pid

    mid_of, sec_of = {}, {}

    def mat(name, kind, **kw):
        if name not in mid_of:
            mid = ids.pid() + 10000
            if kind == "plastic":
                _plastic(b, mid, kw["m"], kw.get("se", 1.0), kw.get("sy", 1.0))
            elif kind == "elastic":
                b.add_material_elastic(mid, **kw["m"])
            elif kind == "rigid":
                b.add_material_rigid(mid, ro=7.85e-6, e=210.0, pr=0.3)
            elif kind == "foam":
                lc = mid
                b.add_curve(lc, [0.0, 0.5, 0.8, 0.9], [0.0005, 0.001, 0.01, 0.1])
                b.add_material_crushable_foam(mid, ro=1.0e-7, e=0.05, pr=0.0, lcid=lc, damp=0.1)
            mid_of[name] = mid
        return mid_of[name]

    def shell_sec(t, nip=3):
        key = ("shell", t, nip)
        if key not in sec_of:
            sec_of[key] = b.add_section_shell(ids.pid() + 20000, t, nip=nip)
        return sec_of[key]

    def beam_sec(shape, dims):
        key = ("beam", shape, tuple(dims))
        if key not in sec_of:
            sec_of[key] = b.add_section_beam(ids.pid() + 20000, shape, dims)
        return sec_of[key]

    hg = b.add_hourglass(ids.pid() + 30000, ihq=4, qm=0.1)
    xf = FRONT_OVERHANG
    xr = xf + p["WHBASE"]
    T.axle_x = (xf, xr)
    R = 0.5 * p["WHODIA"]
    A, B, C = dv["FADIM"], dv["FBDIM"], dv["FCDIM"]
    z0 = p["CGRCLR"]  # rail bottom
    z1 = z0 + A  # rail top
    yw = 0.5 * FRAME_WIDTH
    x_rail = (FRONT_OVERHANG - 1100.0, p["VEHL"] - 50.0)
    e_f, y_f = dv["FRAME_E_FACTOR"], dv["FRAME_YIELD_FACTOR"]

    # ---- frame rails: C-sections, web at y = +-yw, flanges towards the centre; x stations shared
    n_x = M.n(x_rail[1] - x_rail[0])
    xs = np.linspace(x_rail[0], x_rail[1], n_x + 1)
    p_rail = part("frame rails", "frame", shell_sec(C), mat("frame", "plastic", m=STEEL1, se=e_f, sy=y_f), hg=hg)
    rails = {}
    nw = M.n(A, 2)
    for side in (-1, 1):
        y_in = side * (yw - B)
        prof = ([(side * yw, z0 + A * k / nw) for k in range(nw + 1)])
        prof = [(y_in, z0)] + prof + [(y_in, z1)]
        coords = np.array([[x, y, z] for x in xs for (y, z) in prof])
        m_ = len(prof)
        ij = np.arange(len(coords)).reshape(len(xs), m_)
        quads = np.stack([ij[:-1, :-1].ravel(), ij[1:, :-1].ravel(), ij[1:, 1:].ravel(), ij[:-1, 1:].ravel()], 1)
        if side > 0:
            quads = quads[:, ::-1]
        nids, _ = M.shells(p_rail, coords, quads)
        grid = nids.reshape(len(xs), m_)
        rails[side] = dict(bottom=grid[:, 1], top=grid[:, -2], web=grid[:, 1:-1], mid=grid[:, 1 + nw // 2],
                           flange_in_top=grid[:, -1], all=nids)

    def rail_node(side, x, row="mid"):
        return int(rails[side][row][int(np.argmin(np.abs(xs - x)))])

    # ---- crossmembers: 1 circular tube at the front, 2 (gearbox) .. 6 boxes, 7 at the rear end
    x_cm = [x_rail[0] + 50.0, xf + 1700.0] + list(np.linspace(xf + 1700.0, xr, 4)[1:]) + [x_rail[1] - 50.0]
    x_cm.insert(5, 0.5 * (xr + x_rail[1]))
    p_cm1 = part("crossmember 1", "frame", beam_sec("tube", (100.0, 5.0)), mat("steel3", "plastic", m=STEEL3))
    p_cm = part("crossmembers 2-7", "frame", beam_sec("box", (100.0, 100.0, 5.0)), mat("steel3", "plastic", m=STEEL3))
    weld_id = [first_id * 1000 + 1]

    def weld(n1, n2, sn=0.0, ss=0.0):
        b.add_spotweld(weld_id[0], int(n1), int(n2), sn=sn, ss=ss)
        weld_id[0] += 1

    for k, x in enumerate(x_cm):
        ends = {s: rail_node(s, x) for s in (-1, 1)}
        xa = M.xyz[ends[-1]][0]
        nb = M.n(FRAME_WIDTH, 2)
        line = M.line((xa, -yw, M.xyz[ends[-1]][2]), (xa, yw, M.xyz[ends[1]][2]), nb)
        M.beams(p_cm1 if k == 0 else p_cm, line, (0.0, 0.0, 1.0))
        for s, nid in ((-1, line[0]), (1, line[-1])):
            if k < 2:  # front and gearbox crossmembers: spotwelds with failure (seed fig. 17)
                weld(nid, ends[s], p["FRCMSN"], p["FRCMSS"])
            else:
                weld(nid, ends[s])

    # ---- flatbed: plate on two longerons (beams on its nodes), longerons welded to the rail tops
    xb0 = CAB_LENGTH + 50.0
    zb = z1 + 100.0
    ix0 = int(np.argmin(np.abs(xs - xb0)))
    xb = xs[ix0:]
    T.flatbed_x0 = float(xb[0])
    # a node line over each rail web: the overhangs and the middle divided evenly on their own
    # (moving the nearest node of one even division made a column of slivers that set the fine
    # truck's dt); the middle in an even count, so that a node row runs on the centre line
    yr, w2 = yw - 0.5 * B, 0.5 * FLATBED_WIDTH
    n_side, n_mid = M.n(w2 - yr, 2), 2 * M.n(yr, 1)
    ys = np.concatenate([np.linspace(-w2, -yr, n_side + 1)[:-1], np.linspace(-yr, yr, n_mid + 1)[:-1],
                         np.linspace(yr, w2, n_side + 1)])
    coords = np.array([[x, y, zb] for x in xb for y in ys])
    ij = np.arange(len(coords)).reshape(len(xb), len(ys))
    quads = np.stack([ij[:-1, :-1].ravel(), ij[1:, :-1].ravel(), ij[1:, 1:].ravel(), ij[:-1, 1:].ravel()], 1)
    p_bed = part("flatbed", "flatbed", shell_sec(THICKNESS["flatbed"]), mat("steel3", "plastic", m=STEEL3), hg=hg)
    bed, _ = M.shells(p_bed, coords, quads)
    bed = bed.reshape(len(xb), len(ys))
    p_lon = part("flatbed longerons", "flatbed", beam_sec("box", (80.0, 100.0, 5.0)), mat("steel3", "plastic", m=STEEL3))
    p_post = part("flatbed posts", "flatbed", beam_sec("box", (50.0, 50.0, 3.0)), mat("steel3", "plastic", m=STEEL3))
    p_xb = part("flatbed cross-bearers", "flatbed", beam_sec("box", (40.0, 60.0, 2.0)), mat("steel3", "plastic", m=STEEL3))
    # cross-bearers and posts at a fixed pitch, whatever the mesh (one per node station made the fine
    # truck's flatbed 900 kg heavier and far stiffer than the coarse one's)
    dx = float(np.mean(np.diff(xb)))
    xb_step, post_step = max(1, int(round(XBEARER_PITCH / dx))), max(1, int(round(POST_PITCH / dx)))
    for i in range(0, len(xb), xb_step):  # cross-bearers carry the plate's side overhangs
        M.beams(p_xb, bed[i, :], (0.0, 0.0, 1.0))
    for s in (-1, 1):
        j = int(np.argmin(np.abs(ys - s * (yw - 0.5 * B))))
        M.beams(p_lon, bed[:, j], (0.0, 0.0, 1.0))
        stations = list(range(0, len(xb), post_step))
        for k, i in enumerate(stations):  # longeron on the rail: a post and spotwelds (no failure) per station
            top = rail_node(s, xb[i], "flange_in_top")
            post = M.line(M.xyz[int(bed[i, j])], M.xyz[top], 1)
            M.beams(p_post, post, (1.0, 0.0, 0.0))
            weld(post[0], bed[i, j])
            weld(post[1], top)
            if k + 1 < len(stations):  # diagonal to the next station: the posts form a truss, not a parallelogram
                M.beams(p_post, [post[0], rail_node(s, xb[stations[k + 1]], "flange_in_top")], (0.0, 1.0, 0.0))

    # ---- cab: shell box on four mounts, windshield on failing spotwelds, six point masses
    zc0 = z1 + CAB_FLOOR_GAP
    cab_lo, cab_hi = (CAB_X[0], -0.5 * CAB_WIDTH, zc0), (CAB_X[1], 0.5 * CAB_WIDTH, zc0 + CAB_HEIGHT)
    cc, cq = _box_surface(cab_lo, cab_hi, max(h, CAB_H))
    top = np.abs(cc[:, 2] - cab_hi[2]) < 1e-6  # crowned roof (a flat 1 mm sheet sags under its own weight)
    cc[top, 2] += CAB_ROOF_CROWN * (1.0 - (2.0 * cc[top, 1] / CAB_WIDTH) ** 2)
    X = cc[cq].mean(axis=1)
    win = (X[:, 0] < CAB_X[0] + 1.0) & (X[:, 2] > zc0 + 0.45 * CAB_HEIGHT) & (np.abs(X[:, 1]) < 0.4 * CAB_WIDTH)  # A-pillars stay
    p_cab = part("cab", "cab", shell_sec(THICKNESS["cab"]), mat("steel2", "plastic", m=STEEL2), hg=hg)
    cab_nodes, _ = M.shells(p_cab, cc, cq[~win])
    wq = cq[win]
    used = np.unique(wq)
    remap = {int(u): k for k, u in enumerate(used)}
    p_win = part("windshield", "cab", shell_sec(THICKNESS["window"], nip=2), mat("window", "elastic", m=WINDOW))
    win_nodes, _ = M.shells(p_win, cc[used], np.vectorize(remap.get)(wq))
    cab_used = set(np.unique(cq[~win]).tolist())
    seam = _seam_lengths(cc, wq)  # node -> its share of the windshield's boundary [mm]
    for k, u in enumerate(used):  # shared edge of windshield and cab: spotwelds with failure
        if int(u) in cab_used:
            f = WINDOW_SEAM_STRENGTH * seam[int(u)]
            weld(win_nodes[k], cab_nodes[int(u)], sn=f, ss=f)
    floor = [int(cab_nodes[i]) for i in range(len(cc)) if abs(cc[i, 2] - zc0) < 1e-6 and i in cab_used]
    # cab floor frame: a longitudinal beam on each floor node row over the rails (mounts and point
    # masses sit on it; a bare 1 mm floor sags between the mounts)
    p_cff = part("cab floor frame", "cab", beam_sec("box", (60.0, 80.0, 3.0)), mat("steel2", "plastic", m=STEEL2))
    fl_xyz = np.array([M.xyz[n] for n in floor])
    for s in (-1, 1):
        yrow = fl_xyz[np.argmin(np.abs(fl_xyz[:, 1] - s * yw)), 1]
        row = [floor[i] for i in np.argsort(fl_xyz[:, 0]) if abs(fl_xyz[i, 1] - yrow) < 1e-6]
        M.beams(p_cff, row, (0.0, 0.0, 1.0))
    p_mount = part("cab mounts front", "mounts", beam_sec("box", (60.0, 60.0, 4.0)), mat("holder", "plastic", m=HOLDER))
    p_mount_r = part("cab mounts rear", "mounts", beam_sec("box", (60.0, 60.0, 4.0)),
                     mat("cab rear mount", "plastic", m=dict(HOLDER, fail=p["CABATEPS"])))
    for pid_, x in ((p_mount, CAB_X[0] + 200.0), (p_mount_r, CAB_X[1] - 100.0)):
        for s in (-1, 1):
            top = rail_node(s, x, "flange_in_top")
            cn = M.nearest(floor, M.xyz[top] + np.array([0.0, 0.0, CAB_FLOOR_GAP]))
            apex = M.nodes([M.xyz[cn]])[0]
            M.legs(pid_, apex, [top, rail_node(s, x - MOUNT_SPAN, "top"), rail_node(s, x + MOUNT_SPAN, "top")], (1.0, 0.0, 0.0))
            weld(apex, cn)
    eid_mass = first_id * 1000 + 500
    # six point masses (seats, dashboard, ...) on the floor over the rails, front, middle and rear
    for k, (xm, fy) in enumerate([(x, s) for x in (CAB_X[0] + 200.0, 0.5 * sum(CAB_X), CAB_X[1] - 100.0) for s in (-1, 1)]):
        target = np.array([xm, fy * yw, zc0])
        b.add_mass(eid_mass + k, M.nearest(floor, target), p["CABADMAS"] / 6.0)
    # measurement points on nodes of cab shells (the box's nodes inside the windshield opening carry none)
    cab_shell_nodes = [int(cab_nodes[i]) for i in sorted(cab_used)]
    T.points["cab"] = M.nearest(cab_shell_nodes, np.array([CAB_X[0], 0.0, zc0 + CAB_HEIGHT]))
    T.points["cab rear"] = M.nearest(cab_shell_nodes, np.array([CAB_X[1], 0.0, zc0 + 0.5 * CAB_HEIGHT]))

    # ---- front bumper on its reinforcement beam, welded to the rail front ends
    p_bmp = part("front bumper", "bumper", shell_sec(THICKNESS["bumper"]), mat("plastic", "plastic", m=PLASTIC), hg=hg)
    zb0, zb1 = z0 - 150.0, z1 + 50.0
    bc, bq = quad_grid((0.0, -0.5 * CAB_WIDTH, zb0), (0.0, CAB_WIDTH, 0.0), (0.0, 0.0, zb1 - zb0), M.n(CAB_WIDTH, 4, h_step),
                       M.n(zb1 - zb0, 1, h_step))
    bmp, _ = M.shells(p_bmp, bc, bq)
    p_bre = part("bumper reinforcement", "bumper", beam_sec("box", (60.0, 100.0, 4.0)), mat("steel3", "plastic", m=STEEL3))
    for s in (-1, 1):  # per rail a triangle of arms (web top, bottom, diagonal): the web's nodes pin in its plane
        for row, z_b in (("top", z1), ("bottom", z0), ("top", z0)):
            end = rail_node(s, x_rail[0], row)
            bn = M.nearest(bmp, np.array([0.0, s * yw, z_b]))
            arm = M.line(M.xyz[bn], M.xyz[end], max(1, M.n(x_rail[0])))
            M.beams(p_bre, arm, (0.0, 0.0, 1.0))
            weld(arm[0], bn)
            weld(arm[-1], end, p["FRBMPSN"], p["FRBMPSS"])
    # those arms lie in the two rails' vertical planes and the welds carry no moment: sideways the
    # bumper would be a parallelogram mechanism (it swung 80 mm on the linear track); a V in plan
    # from the bumper's top centre to both rail ends braces it
    bc_top = M.nearest(bmp, np.array([0.0, 0.0, z1]))
    T.points["front bumper"] = int(bc_top)
    for s in (-1, 1):
        end = rail_node(s, x_rail[0], "top")
        arm = M.line(M.xyz[bc_top], M.xyz[end], max(1, M.n(float(np.linalg.norm(M.xyz[end] - M.xyz[bc_top])))))
        M.beams(p_bre, arm, (0.0, 0.0, 1.0))
        weld(arm[0], bc_top)
        weld(arm[-1], end, p["FRBMPSN"], p["FRBMPSS"])
    p_rub = part("rear underrun bar", "bumper", beam_sec("box", (60.0, 100.0, 4.0)), mat("steel3", "plastic", m=STEEL3))
    xu = x_rail[1] - 50.0
    bar = M.line((xu, -0.5 * CAB_WIDTH + 100.0, p["RBMPZPOS"]), (xu, 0.5 * CAB_WIDTH - 100.0, p["RBMPZPOS"]), M.n(CAB_WIDTH, 4, h_step))
    M.beams(p_rub, bar, (0.0, 0.0, 1.0))
    for s in (-1, 1):  # a V of two hangers per rail (a single hanger would swing)
        foot = M.nearest(bar, np.array([xu, s * yw, p["RBMPZPOS"]]))
        M.legs(p_rub, foot, [rail_node(s, xu, "bottom"), rail_node(s, xu - 2.0 * MOUNT_SPAN, "bottom")], (0.0, 1.0, 0.0))

    # ---- engine: rigid block + gearbox (merged), foam cover, radiator shells, oil pan, mounts
    rigid = mat("rigid", "rigid")
    sec_r = shell_sec(THICKNESS["rigid"], nip=1)
    e_lo, e_hi = np.array([xf + 150.0, -300.0, 520.0]), np.array([xf + 950.0, 300.0, min(1050.0, zc0 - 30.0)])
    p_eng = part("engine block", "engine", sec_r, rigid)
    ec, eq = _box_surface(e_lo, e_hi, h)
    eng, _ = M.shells(p_eng, ec, eq)
    b.set_rigid_part_mass(p_eng, p["ENGMAS"])
    p_gbx = part("gearbox", "engine", sec_r, rigid)
    gc, gq = _box_surface((e_hi[0], -200.0, 600.0), (e_hi[0] + 500.0, 200.0, 900.0), h)
    M.shells(p_gbx, gc, gq)
    b.set_rigid_part_mass(p_gbx, p["GBXMASS"])
    b.merge_rigid_bodies(p_eng, p_gbx)
    p_foam = part("engine cover (foam)", "engine", b.add_section_solid(ids.pid() + 20000), mat("foam", "foam"), hg=hg)
    fd = 200.0
    nf = [1, M.n(e_hi[1] - e_lo[1], 2), M.n(e_hi[2] - e_lo[2], 2)]
    fc, fq, _ = hex_block(nf[0], nf[1], nf[2], (fd, e_hi[1] - e_lo[1], e_hi[2] - e_lo[2]), (e_lo[0] - fd, e_lo[1], e_lo[2]))
    fn = M.nodes(fc)
    b.add_solids(ids.elems(len(fq)), p_foam, fn[fq])
    b.add_extra_nodes(p_eng, fn[np.abs(fc[:, 0] - e_lo[0]) < 1e-6])  # foam glued to the block
    front = np.abs(fc[:, 0] - (e_lo[0] - fd)) < 1e-6
    p_rad = part("radiator, fan, filters", "engine", shell_sec(THICKNESS["radiator"]), mat("engine shell", "plastic", m=ENGINE_SHELL), hg=hg)
    gi = np.arange(len(fc)).reshape(nf[0] + 1, nf[1] + 1, nf[2] + 1)[0]
    rq = np.stack([gi[:-1, :-1].ravel(), gi[:-1, 1:].ravel(), gi[1:, 1:].ravel(), gi[1:, :-1].ravel()], 1)
    assert front[gi].all()
    b.add_shells(ids.elems(len(rq)), p_rad, fn[rq])
    p_pan = part("oil pan", "engine", shell_sec(THICKNESS["oil_pan"]), mat("oil pan", "plastic", m=OIL_PAN), hg=hg)
    pc, pq = quad_grid((e_lo[0] + 100.0, e_lo[1] + 100.0, e_lo[2]), (500.0, 0.0, 0.0), (0.0, 400.0, 0.0), M.n(500.0), M.n(400.0))
    pc[:, 2] -= 60.0 * np.sin(np.pi * (pc[:, 0] - pc[:, 0].min()) / 500.0) * np.sin(np.pi * (pc[:, 1] - pc[:, 1].min()) / 400.0)
    pan, _ = M.shells(p_pan, pc, pq)
    edge = [int(n) for n in pan if abs(M.xyz[int(n)][2] - e_lo[2]) < 1e-6]
    b.add_extra_nodes(p_eng, edge)
    p_em = part("engine mounts", "mounts", beam_sec("circle", (40.0,)), mat("holder", "plastic", m=HOLDER))
    for x in (e_lo[0] + 200.0, e_hi[0] + 400.0):
        for s in (-1, 1):
            rn = rail_node(s, x, "bottom")
            q = M.xyz[rn]
            inner = M.nodes([[q[0], s * (yw - B), q[2]]])
            b.add_extra_nodes(p_eng, inner)
            M.legs(p_em, inner[0], [rn, rail_node(s, q[0] - MOUNT_SPAN, "bottom"), rail_node(s, q[0] + MOUNT_SPAN, "bottom")],
                   (1.0, 0.0, 0.0))

    # ---- axles, guides, knuckles, wheels, suspensions
    half_track = 0.5 * p["WHTRCK"]
    r_rim = RIM_RATIO * R
    n_around = max(TYRE_MIN_AROUND, int(round(2.0 * math.pi * R / h / 2.0)) * 2)
    p_fax = part("front axle", "axles", b.add_section_solid(ids.pid() + 20000), mat("frame", "plastic", m=STEEL1, se=e_f, sy=y_f), hg=hg)
    na = M.n(2.0 * half_track, 4, h_step)
    ac, aq, _ = hex_block(1, na, 1, (100.0, 2.0 * half_track, 100.0), (xf - 50.0, -half_track, R - 50.0))
    an = M.nodes(ac)
    b.add_solids(ids.elems(len(aq)), p_fax, an[aq])
    p_rax = part("rear axle, differential", "axles", sec_r, rigid)
    rc, rq2 = _box_surface((xr - 60.0, -half_track, R - 60.0), (xr + 60.0, half_track, R + 60.0), h)
    rn_, _ = M.shells(p_rax, rc, rq2)
    b.set_rigid_part_mass(p_rax, COMPONENT_MASS["rear_axle"])
    p_dif = part("differential", "axles", sec_r, rigid)
    dc_, dq = _box_surface((xr - 250.0, -200.0, R - 200.0), (xr - 60.0, 200.0, R + 150.0), h)
    M.shells(p_dif, dc_, dq)
    b.set_rigid_part_mass(p_dif, 1.0)
    b.merge_rigid_bodies(p_rax, p_dif)
    # nodal rigid body at the front axle's centre carries its joint nodes
    centre = [int(n) for n in an if abs(M.xyz[int(n)][1]) < 0.5 * FRAME_WIDTH + 1e-6]
    jid = [first_id * 1000 + 700]

    def joint(kind, nodes):
        b.add_joint(jid[0], kind, nodes)
        jid[0] += 1

    body_nodes = {xf: [], xr: []}
    guides = {}
    for xa in (xf, xr):
        # rigid guide tied to the rail webs over the axle; translational joint along z at the centre
        p_g = part(f"axle guide {'front' if xa == xf else 'rear'}", "frame", sec_r, rigid)
        gcrd, gq_ = quad_grid((xa - 100.0, -yw, z0), (200.0, 0.0, 0.0), (0.0, 2.0 * yw, 0.0), 1, 2)
        gn, _ = M.shells(p_g, gcrd, gq_)
        b.set_rigid_part_mass(p_g, GUIDE_MASS)
        # the webs under the guide (its 200 mm, at least one station each side) move with it
        ix = np.nonzero(np.abs(xs - xa) <= max(100.0, 1.01 * (xs[1] - xs[0])))[0]
        tie = np.concatenate([rails[s]["web"][ix].ravel() for s in (-1, 1)])
        b.add_extra_nodes(p_g, tie)
        guides[xa] = p_g
        pts = [(xa, 0.0, R), (xa, 0.0, R + 100.0), (xa + 100.0, 0.0, R)]
        g_side = M.nodes(pts)
        a_side = M.nodes(pts)
        b.add_extra_nodes(p_g, g_side)
        body_nodes[xa] = list(a_side)
        joint("translational", [g_side[0], a_side[0], g_side[1], a_side[1], g_side[2], a_side[2]])
    front_centre = centre + list(body_nodes[xf])  # a nodal rigid body, made once the spring nodes exist
    b.add_extra_nodes(p_rax, body_nodes[xr])

    # preload: static wheel loads of the sprung mass, filled in once masses are known (below)
    wheels = []
    # tyre pressure ramped in smoothly over PRESSURE_RAMP ms (a sudden 850 kPa rings the membranes)
    lc_p = first_id * 1000 + 990
    tr = np.linspace(0.0, PRESSURE_RAMP, 9)
    b.add_curve(lc_p, list(tr) + [1.0e9], list(0.5 - 0.5 * np.cos(np.pi * tr / PRESSURE_RAMP)) + [1.0])
    for xa, front in ((xf, True), (xr, False)):
        for s in (-1, 1):
            wname = f"{'front' if front else 'rear'} {'left' if s > 0 else 'right'}"
            wy = s * half_track
            width = TYRE_WIDTH * (2.0 if (REAR_TYRES_DUAL and not front) else 1.0)
            if front:  # knuckle: rigid, kingpin revolute (z) to the axle end, steering arm towards the rear
                p_k = part(f"knuckle {wname}", "axles", sec_r, rigid)
                kc, kq = _box_surface((xa - 80.0, wy - s * 180.0 - 60.0, R - 80.0), (xa + 80.0, wy - s * 180.0 + 60.0, R + 80.0), h)
                M.shells(p_k, kc, kq)
                b.set_rigid_part_mass(p_k, COMPONENT_MASS["front_knuckle"])
                kp = np.array([xa, wy - s * 180.0, R])
                k_side = M.nodes([kp, kp + (0, 0, 150.0)])
                a_end = M.nodes([kp, kp + (0, 0, 150.0)])
                b.add_extra_nodes(p_k, k_side)
                # axle end: a dummy rigid shell holding the bar's end nodes and the kingpin's axle side
                p_ae = part(f"front axle end {wname}", "axles", sec_r, rigid)
                M.shells(p_ae, np.array([kp + (-50, -20, -50), kp + (50, -20, -50), kp + (50, 20, -50), kp + (-50, 20, -50)]),
                         np.array([[0, 1, 2, 3]]))
                b.set_rigid_part_mass(p_ae, 1.0)
                # the bar's last 100 mm (the kingpin boss; at least one element) is held by it
                end_nodes = [int(n) for n in an if abs(M.xyz[int(n)][1] - wy) < max(100.0, 2.0 * half_track / na) + 1e-6]
                b.add_extra_nodes(p_ae, end_nodes + list(a_end))
                joint("revolute", [k_side[0], a_end[0], k_side[1], a_end[1]])
                hub_body = p_k
                # Ackermann: arm end on the line from the kingpin to the rear axle centre
                d = np.array([xr - kp[0], -kp[1], 0.0])
                arm = kp + 250.0 * d / np.linalg.norm(d)
                arm_n = M.nodes([arm])
                b.add_extra_nodes(p_k, arm_n)
                wheels.append(dict(name=wname, knuckle=p_k, axle_end=p_ae, arm=int(arm_n[0]), kp=kp))
            else:
                hub_body = p_rax
                wheels.append(dict(name=wname))
            # wheel: rigid rim band + tyre (tread, two sidewalls), revolute about y to the hub body
            p_rim = part(f"rim {wname}", "wheels", sec_r, rigid)
            p_tyre = part(f"tyre {wname}", "wheels", shell_sec(THICKNESS["tyre"], nip=2), mat("tyre", "elastic", m=TYRE))
            T.wheel_parts.append(p_rim)
            T.tyre_parts.append(p_tyre)
            rim_c, rim_q, tc, tq = tyre_mesh((xa, wy, R), R, r_rim, width, n_around, M.n(width, 2))
            rim_n, _ = M.shells(p_rim, rim_c, rim_q)
            b.set_rigid_part_mass(p_rim, COMPONENT_MASS["rim_front" if front else "rim_rear"] * width / TYRE_WIDTH)
            # beads are the rim's nodes (first and last rings), the rest new
            tn = np.concatenate([rim_n[:n_around], M.nodes(tc[n_around:-n_around]), rim_n[-n_around:]])
            conn = tn[tq]
            teids = ids.elems(len(conn))
            b.add_shells(teids, p_tyre, conn)
            b.add_damping_part_stiffness(p_tyre, TYRE_DAMPING_BETA)
            b.add_shell_pressure(shells=teids, lcid=lc_p, scale=TYRE_PRESSURE)
            centre_w = np.array([xa, wy, R])
            w_side = M.nodes([centre_w, centre_w + (0, s * 150.0, 0)])
            h_side = M.nodes([centre_w, centre_w + (0, s * 150.0, 0)])
            b.add_extra_nodes(p_rim, w_side)
            if front:
                b.add_extra_nodes(hub_body, h_side)
            else:
                b.add_extra_nodes(p_rax, h_side)
            joint("revolute", [w_side[0], h_side[0], w_side[1], h_side[1]])
            wheels[-1].update(rim=p_rim, tyre=p_tyre, centre=centre_w, x=xa, side=s, front=front,
                              nodes=np.unique(np.concatenate([rim_n, tn, w_side])))
    # tie rod between the steering arms (spherical joints)
    fw = [w for w in wheels if w["front"]]
    p_tr = part("tie rod", "axles", beam_sec("circle", (40.0,)), mat("steel3", "plastic", m=STEEL3))
    a0, a1 = M.xyz[fw[0]["arm"]], M.xyz[fw[1]["arm"]]
    rod = M.line(a0, a1, M.n(np.linalg.norm(a1 - a0), 2))
    M.beams(p_tr, rod, (0.0, 0.0, 1.0))
    joint("spherical", [fw[0]["arm"], rod[0]])
    joint("spherical", [fw[1]["arm"], rod[-1]])
    for w in fw:  # turning spring and damper with the turn bound (seed: FTSPRING, FTDAMP, FSPTB)
        b.add_joint_stiffness(jid[0], w["knuckle"], w["axle_end"], (0.0, 0.0, 1.0), k=p["FTSPRING"], c=p["FTDAMP"],
                              stop=p["FSPTB"], k_stop=100.0 * p["FTSPRING"])
        jid[0] += 1

    # ---- cargo (rigid, lashed) and the five boxes (rigid, on holder beams)
    p_crg = part("cargo", "cargo", sec_r, rigid)
    cx = xb[0] + p["CRGXPOS"]
    cy = p["CRGYPOS"]
    clo = (cx - 0.5 * p["CRGXSIZ"], cy - 0.5 * p["CRGYSIZ"], zb + 1.0)
    chi = (cx + 0.5 * p["CRGXSIZ"], cy + 0.5 * p["CRGYSIZ"], zb + 1.0 + p["CRGZSIZ"])
    crc, crq = _box_surface(clo, chi, max(h, 250.0))
    M.shells(p_crg, crc, crq)
    b.set_rigid_part_mass(p_crg, p["CARGMASS"])
    under = [int(n) for n in bed.ravel() if clo[0] <= M.xyz[int(n)][0] <= chi[0] and clo[1] <= M.xyz[int(n)][1] <= chi[1]]
    if not under:
        under = [M.nearest(bed.ravel(), np.array([cx, cy, zb]))]
    b.add_extra_nodes(p_crg, under)
    p_hold = part("box holders", "boxes", beam_sec("box", (50.0, 50.0, 4.0)), mat("holder", "plastic", m=HOLDER))
    box_x = [xf + 1000.0, xf + 1000.0, xr - 0.35 * (xr - xf), xr + 0.35 * (x_rail[1] - xr), 0.5 * (xf + 1000.0 + 600.0 + xr - 0.35 * (xr - xf))]
    box_y = [-1, 1, -1, 1, 1]
    box_size = [(600.0, 500.0, 500.0), (500.0, 400.0, 400.0), (500.0, 400.0, 400.0), (300.0, 300.0, 300.0), (400.0, 300.0, 300.0)]
    T.box_x = []
    for k in range(5):
        sx, sy, sz = box_size[k]
        s = box_y[k]
        x0 = box_x[k]
        y_in = s * (yw + 120.0)  # holders 120 mm long
        lo = (x0, min(y_in, y_in + s * sy), z0 + 0.5 * A - 0.5 * sz)
        hi = (x0 + sx, max(y_in, y_in + s * sy), z0 + 0.5 * A + 0.5 * sz)
        pb = part(f"box {k + 1}", "boxes", sec_r, rigid)
        bc_, bq_ = _box_surface(lo, hi, h)
        bn_, _ = M.shells(pb, bc_, bq_)
        b.set_rigid_part_mass(pb, p[f"BOX{k + 1}MASS"])
        T.box_x.append(x0)
        for xh in (x0 + 0.25 * sx, x0 + 0.75 * sx):  # holders at the web's top and bottom (no pivot)
            for row in ("top", "bottom"):
                rn = rail_node(s, xh, row)
                q = M.xyz[rn]
                holder = M.nodes([[q[0], y_in, q[2]]])
                b.add_extra_nodes(pb, holder)
                M.beams(p_hold, [rn, holder[0]], (1.0, 0.0, 0.0))

    # ---- suspensions: axle body node under each rail, spring to the rail bottom above it
    for w in wheels:
        xa, s = w["x"], w["side"]
        q = M.xyz[rail_node(s, xa, "bottom")]
        rn = int(M.nodes([q])[0])  # upper end on the axle guide (spring hanger)
        b.add_extra_nodes(guides[xa], [rn])
        an_ = M.nodes([[q[0], q[1], R]])
        if w["front"]:
            front_centre.append(int(an_[0]))
        else:
            b.add_extra_nodes(p_rax, an_)
        w["spring_nodes"] = (int(an_[0]), rn)
    b.add_nodal_rigid_body(ids.pid(), front_centre)
    T.unsprung_nrb = b.nodal_rigid_bodies[-1][0]
    T.wheels = wheels
    T.part_groups = groups
    _suspension(T, wheels, ids, b, p, R)
    # ---- measurement points (seed fig. 39): flatbed lead edge and above the rear wheels
    mid_j = len(ys) // 2
    T.points["flatbed lead edge"] = int(bed[0, mid_j])
    T.points["flatbed above rear axle"] = int(bed[int(np.argmin(np.abs(xb - xr))), mid_j])
    T.points["flatbed rear end"] = int(bed[-1, mid_j])
    T.points["frame front left"] = rail_node(1, x_rail[0], "top")
    T.points["front axle"] = body_nodes[xf][0]
    T.points["rear axle"] = body_nodes[xr][0]
    # the bollard test's points (seed 4.5, fig. 66): M1, M2 on the cab (here its front top and the
    # rear wall's middle: the figure's exact spots are not given in numbers), M3 on the front
    # bumper, M4 and M5 on the front and rear axle axes
    for mk, name in (("M1", "cab"), ("M2", "cab rear"), ("M3", "front bumper"), ("M4", "front axle"), ("M5", "rear axle")):
        T.points[mk] = T.points[name]
    b.add_history_nodes(list(dict.fromkeys(T.points.values())))
    # ---- part sets (seed): all tyres, parts to crash, contact parts
    T.sets["tyres"] = b.add_part_set(first_id * 1000 + 901, T.tyre_parts)
    # mechanism parts built inside one another (axle bar in the knuckles, dummy axle ends, guides)
    # stay out of the contact: they would start interpenetrated
    mech = {pid for name, pid in T.parts.items() if name.startswith(("knuckle", "front axle", "axle guide", "engine cover"))}
    shells_parts = [pid for pid, pt in b.parts.items() if pid >= first_id and b.sections[pt.secid]["kind"] in ("shell", "solid")
                    and pid not in T.tyre_parts and pid not in mech]
    T.sets["crash"] = b.add_part_set(first_id * 1000 + 902, shells_parts)
    T.contact_parts = shells_parts + T.tyre_parts
    if self_contact:
        # IGNORE 1: parts joined by welds and shared edges start within each other's thickness
        b.add_contact(first_id * 1000 + 1, "single_surface", parts=T.contact_parts, friction=0.3, ignore=1)
    T.node_ids = np.arange(first_id, ids.node)  # the vehicle's nodes (barriers added later are not)
    # deck export in the seed's include files (write_deck, warpcrash export)
    b.part_file.update({pid: SEED_FILES.get(g, "Others.k") for g, pids in T.part_groups.items() for pid in pids})
    b.deck_parameters.update({k: float(v) for k, v in p.items() if isinstance(v, (int, float))})
    return T


def _suspension(T, wheels, ids, b, p, R):
    """Springs, dampers and stoppers per wheel, the linear spring preloaded with the wheel's static
    load (sprung mass on two axles by the lever rule: see the module docstring)."""
    xf, xr = T.axle_x
    T.suspension_preload_pending = []
    for w in wheels:
        key = "F" if w["front"] else "R"
        pid = ids.pid()
        ids.part += 3
        eid = ids.elems(4)[0]
        n1, n2 = w["spring_nodes"]
        T.suspensions[w["name"]] = b.add_suspension(int(eid), pid, n1, n2, k=p[f"{key}SPRING"], c=p[f"{key}DAMP"],
                                                    upper=p[f"{key}SPUPB"], lower=p[f"{key}SPLOB"])
        T.part_groups["suspension"].extend(range(pid, pid + 4))
        T.suspension_preload_pending.append((w, T.suspensions[w["name"]]["A"]))


def static_wheel_loads(T: Truck, model, g: float = GRAVITY) -> dict:
    """Static load [kN] of the sprung mass on each suspension: axle loads by moments about the
    axles, split left/right by moments about the track, less the unsprung masses (axles, knuckles,
    wheels) that sit on the tyres directly."""
    from ..io.mass_report import mass_report

    rep = mass_report(model)
    xf, xr = T.axle_x
    track = T.params["WHTRCK"]
    unsprung = set(T.part_groups["axles"]) | set(T.part_groups["wheels"])
    m_tot, mom = rep["total"], np.asarray(rep["cg"]) * rep["total"]
    pid_index = {int(p): i for i, p in enumerate(model.part_ids)}
    # unsprung deformable parts (front axle bar, tyres, tie rod): mass and x from their nodes
    m_u, mom_u = 0.0, np.zeros(3)
    for pid, mp in rep["parts"].items():
        if pid in unsprung:
            sn, sp, frac = model.node_part_share
            sel = sp == pid_index[pid]
            w = frac[sel] * model.node_mass_host[sn[sel]]
            m_u += mp
            mom_u += mp * (w[:, None] * model.x0.numpy()[sn[sel]]).sum(0) / max(w.sum(), 1e-30)
    for bd in rep["bodies"]:
        lab = bd["label"].split()
        parts = [int(t) for t in lab[1].split("+")] if lab[0] == "part" else [int(lab[-1])]
        if any(q in unsprung for q in parts) or (lab[0] != "part" and parts[0] == T.unsprung_nrb):
            m_u += bd["mass"]
            mom_u += bd["mass"] * np.asarray(bd["com"])
    m_s = m_tot - m_u
    cg = (mom - mom_u) / m_s
    rear = m_s * g * (cg[0] - xf) / (xr - xf)
    front = m_s * g - rear
    out = {}
    for w in T.wheels:
        axle = front if w["front"] else rear
        out[w["name"]] = axle * (0.5 + w["side"] * cg[1] / track)
    T.sprung_mass, T.sprung_cg = m_s, cg
    return out


def apply_preload(T: Truck) -> dict:
    """Give each linear suspension spring the static load of its wheel as OFFSET (compression),
    from a host-side finalize of the same builder; returns the loads [kN] by wheel."""
    b = T.builder
    loads = static_wheel_loads(T, b.finalize(None))
    for w, eid in T.suspension_preload_pending:
        k = T.params["FSPRING" if w["front"] else "RSPRING"]
        i = b._d_ids.index(eid)
        b._d_opts[i] = (b._d_opts[i][0], -loads[w["name"]] / k)  # OFFSET < 0: compressed by F / k at t = 0
    T.static_wheel_load = loads
    return loads


# Named vehicles. The seed's N2A bollard vehicle (7500 kg, report 4.5) had its dimensions and masses
# adjusted to the real test truck (fig. 65, a figure only): here N2A-typical dimensions (tab. 3 tyre
# 245/70 R17.5, shorter wheelbase and body) and the cargo as ballast to the test mass, as a test
# house ballasts a vehicle (IWA 14 test masses).
PRESETS = {
    "n3d_default": dict(params={}, test_mass=None),
    "n2a_bollard": dict(params=dict(VELKMH=48.0, VEHL=7200.0, WHBASE=3900.0, WHODIA=787.5, CGRCLR=650.0, ENGMAS=500.0,
                                    CABADMAS=200.0, CRGXPOS=1800.0, CRGXSIZ=1200.0), test_mass=7500.0),
}


def total_mass(params: TruckParameters, h: float) -> float:
    from ..io.mass_report import mass_report

    return mass_report(build_truck(params, h=h, self_contact=False).builder.finalize(None))["total"]


def preset(name: str, h: float = 150.0, **overrides) -> TruckParameters:
    """Parameters of a named vehicle; with a test mass the cargo (CARGMASS) is the ballast that
    brings the built model to it (one host-side build to weigh it)."""
    if name not in PRESETS:
        raise InputError(f"truck preset {name!r} unknown ({', '.join(PRESETS)})")
    spec = PRESETS[name]
    p = TruckParameters({**spec["params"], **overrides})
    if spec["test_mass"] is not None and "CARGMASS" not in {k.upper() for k in overrides}:
        cargo = p["CARGMASS"] + spec["test_mass"] - total_mass(p, h)
        if cargo <= 0.0:
            raise InputError(f"truck preset {name}: the vehicle without cargo already exceeds {spec['test_mass']} kg")
        p = TruckParameters({**p, "CARGMASS": cargo})
    return p


def set_travel(T: Truck, velkmh: float | None = None) -> None:
    """Seed 3.9: every node of the vehicle translates at TRVEL in -X (*INITIAL_VELOCITY_GENERATION),
    the wheels also roll: omega_y = -TRVEL / R about their centres (no slip at the road). Nodes
    of barriers in the same builder keep their rest."""
    v = (T.params["VELKMH"] if velkmh is None else velkmh) / 3.6  # km/h -> mm/ms
    R = 0.5 * T.params["WHODIA"]
    T.builder.set_initial_velocity(T.node_ids, (-v, 0.0, 0.0))
    for w in T.wheels:
        T.builder.set_initial_velocity(w["nodes"], (-v, 0.0, 0.0), omega=(0.0, -v / R, 0.0), center=w["centre"])


# seed report section 2: the vehicle's major sections, one include file each
SEED_FILES = {"frame": "Frame.k", "bumper": "Frame.k", "mounts": "Cab.k", "cab": "Cab.k", "flatbed": "Flatbed.k",
              "cargo": "Flatbed.k", "engine": "Drivetrain.k", "axles": "Drivetrain.k", "suspension": "Drivetrain.k",
              "wheels": "Wheels.k", "boxes": "Others.k"}


def write_deck(T: Truck, out_dir: str) -> list[str]:
    """Export the truck (with whatever the scenario added: road, gravity, travel velocity) as an
    LS-DYNA deck in the seed's file structure: Main.k -> Vehicle_Main.k (Parameters.k with the
    main parameters, Frame.k, Wheels.k, Drivetrain.k, Cab.k, Flatbed.k, Others.k, Material.k,
    Section.k, Set.k, Contact.k, Curves.k) and Road_Main.k. Returns the file names. (The same
    as ``warpcrash export SCENARIO DIR``: build_truck records the files on its builder.)"""
    from ..io.keyword_writer import write_files

    return write_files(T.builder, out_dir)
