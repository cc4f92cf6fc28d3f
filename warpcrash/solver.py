"""Explicit central-difference solver. One cycle is a fixed sequence of launches with no host
read, so it can be captured in a CUDA graph:

    forces   : clear f; hex_internal_forces; discrete_forces     (f^n, element dt)
               shell_bt_forces; beam_section_kinematics -> beam_section_stress
               (per section point) -> beam_resultant_forces
    contact  : candidate_pair_penetrations -> contact_nodes_to_segments; contact_overflow_nodes (penalty, per slave node)
    joints   : joint_pair_forces; spotweld_forces                (penalty pairs)
               tied_offset_forces                                (penalty ties, _OFFSET)
               tied_force_transfer                               (tied slaves' forces to their segments)
    time step: dt_block_min -> dt_finalize (tiled)               (dt^{n+1/2}, t^{n+1})
    rigid    : rigid_wall_penalty_forces (RWPNAL > 0) -> rigid_body_gather -> rigid_body_update (tiled)
               (bodies' v, L, q at n+1/2 / n+1)
    nodes    : node_update                                       (a^n, v^{n+1/2}, x^{n+1})
               tied_slave_motion                                 (tied slaves at their segment points)
    walls    : wall_force_block_sum -> moving_wall_update       (moving rigid walls only)

With contact, each cycle begins with wp.capture_if (a conditional graph node) on the flag that the
last cycle's trigger set -> the broad-phase rebuild
(segment centroids, grid_cell_keys -> a scan -> grid_cell_fill -> grid_cell_order; contact_candidates -> scan ->
candidate_pairs: every slave node's candidate segments as (segment, node) pairs); then
candidate_pair_penetrations -> contact_nodes_to_segments. The trigger is a force source of its
own (a concurrent branch): contact_motion_block_bounds -> contact_rebuild_due (the contact nodes'
relative motion since the last rebuild, plus the next cycle's at most, against the candidates'
motion margin) sets the flag for the next cycle.
"""
from __future__ import annotations

import warnings
import weakref

import numpy as np
import warp as wp

from .errors import InputError
from .kernels.beam import BEAM_BLOCK, BEAM_CPU_POINTS, BeamSections, beam_resultant_forces, beam_section_kinematics, beam_section_stress
from .kernels.common import vec6
from .kernels.constraints import (joint_pair_forces, joint_stiffness_torques, spotweld_forces, tied_force_transfer,
                                 tied_offset_forces, tied_slave_motion)
from .kernels.contact import (CONTACT_BLOCK, ContactFields, ContactSurface, SegmentGrid, candidate_pair_penetrations, candidate_pairs,
                              contact_candidates, contact_nodes_to_segments,
                              contact_overflow_nodes, grid_cell_fill, grid_cell_keys, grid_cell_order, grid_query_radius, segment_centroids,
                              MOTION_CHUNK, SPEED_BLOCK, SPEED_CHUNK, contact_margin_finalize, contact_motion_block_bounds, motion_bounds,
                              contact_motion_reference, contact_rebuild_due, node_speed_block_max)
from .kernels.discrete import discrete_forces
from .kernels.shell_bt import (SHELL_BLOCK, SHELL_CPU_POINTS, ShellSections, shell_bt_forces, shell_point_stresses, shell_rates,
                               shell_resultant_forces, shell_section_kinematics)
from .kernels.nodes import cycle_start, node_update
from .kernels.pressure import segment_pressure_forces
from .kernels.rigid_body import RB_BLOCK, rigid_body_gather, rigid_body_update
from .kernels.rigid_wall import WALL_BLOCK, moving_wall_update, rigid_wall_penalty_forces, wall_force_block_sum
from .kernels.scan import IntScan
from .kernels.solid_hex import hex_internal_forces
from .kernels.time_step import DT_BLOCK, DT_CHUNK, dt_block_min, dt_finalize
from .model import Model, State

OVERFLOW_LANES = 1024  # threads of contact_overflow_nodes (they stride over the overflowed nodes)
CONTACT_REBUILD_CYCLES = 10  # default broad-phase rebuild interval (NSBCS; the reach covers the motion meanwhile)
CONTACT_CANDIDATES = 96  # segments kept per slave node at a rebuild (more: counted in contact_overflow;
# the fine truck at rest has up to 20, the 99th percentile 11, the mean 0.94)
CONTACT_PAIRS_PER_NODE = 16  # candidate pairs stored per slave node on average (beyond them: overflow, as above)


class CandidatePairs:
    """One interface's broad-phase result: per slave node its candidates as the broad phase found
    them (a row of CONTACT_CANDIDATES), its count (-1: overflowed, left to the grid walk every
    cycle) and first pair (the exclusive scan of kept); then the (segment, slave node) pairs in
    node order, a node's in cell order, and each pair's penetration of this cycle [mm]."""

    def __init__(self, slaves: int, cap: int, device):
        n = max(slaves, 1)
        self.rows = wp.zeros((n, cap), dtype=int, device=device)
        self.count = wp.zeros(n, dtype=int, device=device)
        self.kept = wp.zeros(n, dtype=int, device=device)
        self.start = wp.zeros(n, dtype=int, device=device)
        pairs = max(int(n * CONTACT_PAIRS_PER_NODE), 1)
        self.seg = wp.zeros(pairs, dtype=int, device=device)
        self.node = wp.zeros(pairs, dtype=int, device=device)
        self.pen = wp.zeros(pairs, dtype=float, device=device)

    def lists(self) -> list:
        """Host copy: per slave node its candidate segments (None where it overflowed)."""
        count, start, seg = self.count.numpy(), self.start.numpy(), self.seg.numpy()
        return [None if c < 0 else seg[a:a + c] for c, a in zip(count, start)]


def segment_grid(c, device) -> SegmentGrid:
    """The broad-phase grid of one contact interface (its segments stored class by class): per
    size class a cell width of the class's reach and about 8 cells per segment (8 to 128 per axis)."""
    g = SegmentGrid()
    ns = c.seg_nodes.shape[0]
    dims = [int(max(8, min(128, round(n_k ** (1.0 / 3.0) * 2)))) for n_k in c.class_count]
    cell0 = np.concatenate([[0], np.cumsum([d ** 3 for d in dims])]).astype(np.int32)
    seg_class = np.zeros(ns, np.int32)
    for k, (start, n_k) in enumerate(zip(c.class_start, c.class_count)):
        seg_class[start:start + n_k] = k
    g.class_width = wp.array(np.asarray(c.class_radius, np.float32), dtype=float, device=device)
    reach, hd = c.seg_reach.numpy(), c.seg_half_diag.numpy()
    cls = [slice(start, start + n_k) for start, n_k in zip(c.class_start, c.class_count)]
    g.class_core = wp.array(np.array([(reach[k] - hd[k]).max() for k in cls], np.float32), dtype=float, device=device)
    g.class_half_diag = wp.array(np.array([hd[k].max() for k in cls], np.float32), dtype=float, device=device)
    g.class_query = wp.clone(g.class_width)
    g.class_dim = wp.array(np.asarray(dims, np.int32), dtype=int, device=device)
    g.class_cell0 = wp.array(cell0[:-1], dtype=int, device=device)
    g.seg_class = wp.array(seg_class, dtype=int, device=device)
    g.keys = wp.zeros(max(ns, 1), dtype=int, device=device)
    g.ids = wp.zeros(max(ns, 1), dtype=int, device=device)
    g.pts = wp.zeros(max(ns, 1), dtype=wp.vec4, device=device)
    g.cell_start = wp.zeros(int(cell0[-1]), dtype=int, device=device)
    g.cell_end = wp.zeros(int(cell0[-1]), dtype=int, device=device)
    return g


def prescribed_speed_bound(m: Model) -> float:
    """The largest speed any prescribed motion reaches at any time [mm/ms] (*BOUNDARY_PRESCRIBED_MOTION
    on nodes and on rigid bodies' translations: |scale| x the curve's largest |value| per dof; a
    displacement curve (VAD 2) its largest slope; an acceleration (VAD 1, nodes and bodies) adds
    nothing: the speed it builds is measured at each rebuild), so that the broad phase's margin covers a motion that
    starts between two rebuilds."""
    cs, cn, cx, cy = m.curves.start.numpy(), m.curves.count.numpy(), m.curves.x.numpy(), m.curves.y.numpy()
    cmax = np.array([np.abs(cy[a:a + n]).max() if n else 0.0 for a, n in zip(cs, cn)] + [0.0])
    slope = np.array([np.abs(np.diff(cy[a:a + n]) / np.maximum(np.diff(cx[a:a + n]), 1e-30)).max() if n > 1 else 0.0
                      for a, n in zip(cs, cn)] + [0.0])
    best = 0.0
    vad, node_curve = m.pm_vad.numpy(), m.pm_curve.numpy()
    rb_curve = m.rb.pm_curve.numpy()[:, :3]
    node_peak = np.where(vad == 2, slope[node_curve], np.where(vad == 1, 0.0, cmax[node_curve]))
    rb_peak = np.where(m.rb.pm_vad.numpy()[:, :3] == 1, 0.0, cmax[rb_curve])  # (VAD 2 came as a velocity curve)
    for curve, scale, peak in ((node_curve, m.pm_scale.numpy(), node_peak),
                               (rb_curve, m.rb.pm_scale.numpy()[:, :3], rb_peak)):
        comp = np.where(curve >= 0, np.abs(scale) * peak, 0.0)  # curve -1 reads the trailing 0
        if comp.size:
            best = max(best, float(np.sqrt((comp ** 2).sum(axis=1)).max()))
    return best


def beam_sections(m: Model) -> BeamSections:
    """The beam kernels' view of a Model's beams and their sections."""
    b = BeamSections()
    b.nodes, b.part, b.sp_offset, b.sp_beam, b.rho_scale = m.bm_nodes, m.bm_part, m.bm_sp_offset, m.bm_sp_beam, m.bm_rho_scale
    for name in ("part_mat", "part_sp_start", "part_sp_count", "part_torsion_j", "part_shear_factor", "sec_y", "sec_z", "sec_w"):
        setattr(b, name, getattr(m, name))
    return b


def shell_sections(m: Model) -> ShellSections:
    """The shell kernels' view of a Model's shells and their sections."""
    sh = ShellSections()
    sh.nodes, sh.part, sh.ip_offset, sh.ip_shell, sh.rho_scale = m.sh_nodes, m.sh_part, m.sh_ip_offset, m.sh_ip_shell, m.sh_rho_scale
    sh.ip_stride = m.sh_ip_stride
    for name in ("part_mat", "part_hg_type", "part_hg_coef", "part_ip_start", "part_nip", "part_shear_factor",
                 "part_stiffness_damping", "part_thick_update", "quad_z", "quad_w"):
        setattr(sh, name, getattr(m, name))
    return sh


def contact_surface(c) -> ContactSurface:
    """The kernels' view of one contact interface (its arrays and *CONTACT card values)."""
    cs = ContactSurface()
    for name in ("slave_nodes", "slave_half_thick", "slave_k", "seg_nodes", "seg_half_thick", "seg_two_sided",
                 "seg_elem", "seg_k", "seg_reach", "seg_half_diag", "seg_side", "slave_side"):
        setattr(cs, name, getattr(c, name))
    cs.origin = wp.vec3d(*c.origin)
    cs.class_count = len(c.class_start)
    cs.sided = int(c.sided)
    cs.soft, cs.sofscl, cs.fs, cs.fd = int(c.soft), float(c.sofscl), float(c.friction), float(c.fd)
    cs.dc, cs.vdc, cs.vc, cs.ignore = float(c.dc), float(c.vdc), float(c.vc), int(c.ignore)
    return cs


class ExplicitSolver:
    """Advances a State of one Model; holds only scratch arrays, no global state."""

    def __init__(self, model: Model, shell_split: bool = False, concurrent: bool = True):
        """shell_split: run the shells in three launches (kinematics per shell -> stress per
        integration point -> resultants per shell) instead of one thread per shell through all
        three; the same results (bit for bit on the CPU), a choice of speed only. concurrent (a
        GPU): run the cycle's independent force sources on streams of their own (branches of the
        captured graph); False runs them one after another, as on the CPU."""
        self.model = model
        n = max(model.element_count, 1)
        self.dt_partial = wp.zeros((n + DT_CHUNK - 1) // DT_CHUNK, dtype=float, device=model.device)  # one per block
        self._graphs: dict[tuple[int, int], tuple[State, wp.Graph]] = {}  # (id(State), cycles)
        self._warm = False  # a broad phase has run uncaptured (advance)
        dev = wp.get_device(model.device)
        # the broad phase in the graphs as a conditional node (CUDA 12.4+ driver and toolkit; Warp
        # records it on the CPU), else every NSBCS cycles (also after a failed capture: _run_block)
        self.conditional_rebuild = not dev.is_cuda or wp.is_conditional_graph_supported()
        self._moving_walls = bool(len(model.wall_ids)) and bool((model.wall_mass.numpy() > 0.0).any())
        self._surfaces = [contact_surface(c) for c in model.contacts]  # per interface: its ContactSurface
        self._grids = []  # per interface: its SegmentGrid
        self._centroids = []
        self._cands = []  # per interface: its CandidatePairs
        self._cell_scans, self._pair_scans = [], []  # per interface: the scans of its cell counts and its kept pairs
        self._overflowed = []
        self._fields = {}  # (id(State), interface): (that State, its ContactFields)
        self._snapshots = {}  # id(State): (that State, (solid, shell) failure flags at the cycle's start)
        self._needs_flags = bool(model.contacts) or model.pr_shells.shape[0] > 0  # (contact and pressure read them)
        self.contact_candidate_limit = CONTACT_CANDIDATES
        self.contact_rebuild_cycles = int(model.controls.contact_rebuild_cycles) or CONTACT_REBUILD_CYCLES  # NSBCS
        if self.contact_rebuild_cycles < 1:
            raise InputError(f"*CONTROL_CONTACT: NSBCS = {self.contact_rebuild_cycles} must be >= 1")
        self._shells = shell_sections(model) if model.shell_count else None
        self.shell_split = bool(shell_split) and model.shell_count > 0
        if self.shell_split:  # per cycle the shells' strain rates and point works
            self._shell_rates = wp.zeros(model.shell_count, dtype=shell_rates, device=model.device)
            self._shell_point_work = wp.zeros(model.sh_ip_count, dtype=wp.vec4, device=model.device)
        if model.beam_count:  # beams: the sections' view, and per cycle the strain rates and point works
            self._beams = beam_sections(model)
            self._beam_rates = wp.zeros(model.beam_count, dtype=vec6, device=model.device)
            self._beam_mid_length = wp.zeros(model.beam_count, dtype=float, device=model.device)
            self._beam_point_work = wp.zeros(model.bm_sp_count, dtype=float, device=model.device)
        for c in model.contacts:
            self._grids.append(segment_grid(c, model.device))
            self._centroids.append(wp.zeros(c.seg_nodes.shape[0], dtype=wp.vec3, device=model.device))
            ns = c.slave_nodes.shape[0]
            self._cands.append(CandidatePairs(ns, self.contact_candidate_limit, model.device))
            # the broad phase's prefix sums, preallocated (a conditional node's body may allocate nothing)
            self._cell_scans.append(IntScan(self._grids[-1].cell_start.shape[0], model.device))
            self._pair_scans.append(IntScan(ns, model.device))
            # the slave nodes that overflowed at the last rebuild, and how many
            self._overflowed.append((wp.zeros(ns, dtype=int, device=model.device), wp.zeros(1, dtype=int, device=model.device)))
        # the broad phase's motion margin [mm], from the largest nodal speed at each rebuild
        self._speed_partial = wp.zeros((model.node_count + SPEED_CHUNK - 1) // SPEED_CHUNK, dtype=float, device=model.device)
        self.contact_margin = wp.full(1, -1.0, dtype=float, device=model.device)  # (-1: no rebuild yet)
        # the rebuild's trigger: the contact nodes' displacements since the last one (contact_rebuild_due)
        nodes = np.unique(np.concatenate([np.zeros(0, np.int32)] + [c.slave_nodes.numpy() for c in model.contacts]
                                         + [c.seg_nodes.numpy().ravel() for c in model.contacts])).astype(np.int32)
        self._motion_nodes = wp.array(nodes, dtype=int, device=model.device)
        self._motion_ref = wp.zeros(len(nodes), dtype=wp.vec3d, device=model.device)
        nb = max((len(nodes) + MOTION_CHUNK - 1) // MOTION_CHUNK, 1)
        self._motion_bounds = wp.zeros(nb, dtype=motion_bounds, device=model.device)
        self._motion_centre = wp.zeros(1, dtype=wp.vec3, device=model.device)
        self._hd_min = float(min((c.seg_half_diag.numpy().min() for c in model.contacts if c.seg_half_diag.shape[0]), default=0.0))
        self._rebuild_due = wp.ones(1, dtype=wp.int32, device=model.device)  # (set by each cycle's trigger for the next; first: due)
        self._trigger_state = None  # weak reference to the State the trigger last measured (_note_state)
        self.contact_rebuilds = wp.zeros(1, dtype=int, device=model.device)  # broad-phase rebuilds so far
        self._prescribed_speed = prescribed_speed_bound(model) if model.contacts else 0.0
        # per interface: slave nodes that had more candidates than CONTACT_CANDIDATES (summed over rebuilds)
        self.contact_overflow = wp.zeros(max(len(model.contacts), 1), dtype=int, device=model.device)
        self._force_tasks = self._force_sources()
        self.concurrent = bool(concurrent) and dev.is_cuda and len(self._force_tasks) > 1
        self._streams = [wp.Stream(dev) for _ in self._force_tasks] if self.concurrent else []
        self._events = [wp.Event(dev) for _ in self._force_tasks] if self.concurrent else []
        self._fork_event = None

    def _force_sources(self) -> list:
        """The cycle's force sources present in the model: each reads the State as the cycle
        starts (contact and pressure the failure flags' copy, _failed_at_start), only adds to f /
        moment / fc (atomics) and writes its own history, so they may run at once. On the CPU, and
        with concurrent=False, they run in this order."""
        m = self.model
        tasks = [(self._hex_forces, m.hex_count), (self._discrete_forces, m.discrete_count),
                 (self._shell_forces, m.shell_count), (self._pressure_forces, m.pr_shells.shape[0]),
                 (self._beam_forces, m.beam_count), (self._contact_interfaces, len(m.contacts)),
                 (self._penalty_constraints, m.joint_pair_count + m.weld_count + m.tpen_count),
                 (self._rigid_body_loads, m.rigid_count and m.joint_stiffness_count),
                 (self.contact_rebuild_check, len(m.contacts))]
        return [fn for fn, n in tasks if n]

    def _run_tasks(self, s: State, tasks: list) -> None:
        """Run independent stages: on a GPU each on a stream of its own, forked from and joined
        back to the device's current stream (branches of a graph being captured); otherwise one
        after another."""
        if not self.concurrent:
            for fn in tasks:
                fn(s)
            return
        main = wp.get_stream(self.model.device)
        if self._fork_event is not None:  # (benchmarks: a timing event at the fork)
            main.record_event(self._fork_event)
        for fn, st, ev in zip(tasks, self._streams, self._events):
            st.wait_stream(main)
            with wp.ScopedStream(st, sync_enter=False):
                fn(s)
            st.record_event(ev)
        for ev in self._events[:len(tasks)]:
            main.wait_event(ev)

    # ------------------------------------------------------------------ stages
    def element_forces(self, s: State) -> None:
        """f^n from the element families at x^n, and each element's stable dt."""
        self._clear_forces(s, contact=False)
        for family in (self._hex_forces, self._discrete_forces, self._shell_forces, self._pressure_forces, self._beam_forces):
            family(s)

    def _clear_forces(self, s: State, contact: bool = True) -> None:
        """The cycle's force accumulators to zero (and, with contact, the contact / penalty-tie
        force fc); the failure flags as the cycle starts copied for contact and pressure (one
        launch)."""
        m = self.model
        hf, sf = self._failed_at_start(s)
        n = max(s.f.shape[0], s.moment.shape[0], s.failed.shape[0], s.sh_failed.shape[0])
        wp.launch(cycle_start, n, inputs=[int(contact and bool(m.contacts or m.tpen_count)), int(self._needs_flags)],
                  outputs=[s.f, s.moment, s.fc, s.failed, s.sh_failed, hf, sf], device=m.device)

    def _failed_at_start(self, s: State):
        """(solid, shell) failure flags of State s as its cycle starts: contact and pressure read
        these, not the element kernels' own, so that they need not wait for this cycle's element
        updates (an element that fails drops out of contact and pressure from the next cycle on,
        as LS-DYNA removes eroded segments after the cycle). Allocated at first use, outside any
        capture (advance() asks before capturing)."""
        owner, snap = self._snapshots.get(id(s), (None, None))
        if owner is not s:
            snap = (wp.zeros_like(s.failed), wp.zeros_like(s.sh_failed))
            self._snapshots[id(s)] = (s, snap)
        return snap

    def _hex_forces(self, s: State) -> None:
        m = self.model
        if m.hex_count:
            wp.launch(
                hex_internal_forces,
                m.hex_count,
                inputs=[m.hex_nodes, m.hex_part, m.hex_vol0, m.hex_rho_scale, m.part_mat, m.part_hg_type, m.part_hg_coef,
                        m.mats, m.curves,
                        float(m.controls.bulk_q1), float(m.controls.bulk_q2), s.x, s.v, s.dt, 0],
                outputs=[s.stress, s.eps_p, s.back, s.hg_stress, s.visc_stress, s.ie, s.hge, s.failed, s.f, s.elem_dt, s.status],
                device=m.device,
            )

    def _discrete_forces(self, s: State) -> None:
        m = self.model
        if m.discrete_count:
            wp.launch(
                discrete_forces,
                m.discrete_count,
                inputs=[m.d_nodes, m.d_kind, m.d_coef, m.d_curve, m.d_len0, m.d_scale, m.curves,
                        m.mass, s.x, s.v, s.dt, m.dt_offsets["discrete"]],
                outputs=[s.d_force, s.d_ie, s.f, s.elem_dt],
                device=m.device,
            )

    def _shell_forces(self, s: State) -> None:
        m = self.model
        off = m.dt_offsets
        if m.shell_count and not self.shell_split:
            wp.launch(shell_bt_forces, m.shell_count,
                      inputs=[self._shells, m.mats, m.curves, s.x, s.v, s.omega, s.dt, off["shell"]],
                      outputs=[s.sh_thick, s.sh_stress, s.sh_eps_p, s.sh_back, s.sh_hg, s.sh_ie, s.sh_hge, s.sh_failed,
                               s.f, s.moment, s.elem_dt],
                      block_dim=SHELL_BLOCK, device=m.device)
        elif m.shell_count:
            sh, rates, work = self._shells, self._shell_rates, self._shell_point_work
            wp.launch(shell_section_kinematics, m.shell_count,
                      inputs=[sh, m.mats, s.x, s.v, s.omega, s.dt, off["shell"], s.sh_thick],
                      outputs=[s.sh_hg, s.sh_hge, s.sh_failed, rates, s.elem_dt], device=m.device)
            per = 1 if wp.get_device(m.device).is_cuda else SHELL_CPU_POINTS
            wp.launch(shell_point_stresses, (m.sh_ip_count + per - 1) // per,
                      inputs=[sh, m.mats, m.curves, s.dt, s.sh_thick, s.sh_failed, rates, per],
                      outputs=[s.sh_stress, s.sh_eps_p, s.sh_back, work], device=m.device)
            wp.launch(shell_resultant_forces, m.shell_count,
                      inputs=[sh, m.mats, s.x, s.dt, rates, s.sh_stress, work],
                      outputs=[s.sh_thick, s.sh_hg, s.sh_ie, s.sh_failed, s.f, s.moment], device=m.device)

    def _pressure_forces(self, s: State) -> None:
        m = self.model
        if m.pr_shells.shape[0]:
            s.f_press.zero_()
            wp.launch(segment_pressure_forces, m.pr_shells.shape[0],
                      inputs=[m.pr_nodes, m.pr_shells, self._failed_at_start(s)[1], m.pr_curve, m.pr_scale, m.curves, s.x, s.time],
                      outputs=[s.f_press], device=m.device)

    def _beam_forces(self, s: State) -> None:
        m = self.model
        if m.beam_count:
            b, rates, lm, work = self._beams, self._beam_rates, self._beam_mid_length, self._beam_point_work
            wp.launch(beam_section_kinematics, m.beam_count,
                      inputs=[b, m.mats, s.x, s.v, s.omega, s.dt, m.dt_offsets["beam"], s.bm_failed],
                      outputs=[s.bm_e2, rates, lm, s.elem_dt], device=m.device)
            per = 1 if wp.get_device(m.device).is_cuda else BEAM_CPU_POINTS
            wp.launch(beam_section_stress, (m.bm_sp_count + per - 1) // per,
                      inputs=[b, m.mats, m.curves, s.dt, s.bm_failed, rates, per],
                      outputs=[s.bm_stress, s.bm_eps_p, s.bm_back, work], device=m.device)
            wp.launch_tiled(beam_resultant_forces, dim=[m.beam_count],
                            inputs=[b, m.mats, s.x, s.dt, rates, lm, s.bm_e2, s.bm_stress, s.bm_eps_p, work],
                            outputs=[s.bm_torque, s.bm_ie, s.bm_failed, s.f, s.moment], block_dim=BEAM_BLOCK, device=m.device)

    def update_contact_candidates(self, s: State) -> None:
        """The broad phase when the last cycle's trigger asked for it (a conditional graph node when
        captured; the first cycle always), then this cycle's trigger (contact_rebuild_check), which
        decides the next cycle's."""
        self._rebuild_when_due(s)
        self.contact_rebuild_check(s)

    def _rebuild_when_due(self, s: State) -> None:
        """The broad phase when the last cycle's trigger set the flag (a conditional graph node
        when captured)."""
        wp.capture_if(self._rebuild_due, on_true=self.rebuild_contact, s=s)

    def _note_state(self, s: State) -> None:
        """Host side, outside any capture: a State other than the one the trigger last measured
        (another run, a restart) rebuilds at its first cycle, since the trigger's flag was set
        from the other State's motion. (After editing a State's x by hand, call rebuild_contact.)"""
        if self.model.contacts and (self._trigger_state is None or self._trigger_state() is not s):
            self._rebuild_due.fill_(1)
            self._trigger_state = weakref.ref(s)

    def contact_rebuild_check(self, s: State) -> None:
        """The broad phase's trigger: whether the next cycle must rebuild the candidates, from this
        cycle's x^n and v^{n-1/2} (contact_rebuild_due), into a device flag. It reads the State as
        the cycle starts and writes only its own arrays, so in step() it is one of the force
        sources' concurrent branches, off the cycle's critical path (session 23, H100: the
        trigger before the fork cost the cycle 10.7-11.7 us)."""
        m = self.model
        nb = self._motion_bounds.shape[0]
        wp.launch_tiled(contact_motion_block_bounds, dim=[nb],
                        inputs=[s.x, s.v, self._motion_ref, self._motion_nodes, self._motion_centre, MOTION_CHUNK],
                        outputs=[self._motion_bounds], block_dim=SPEED_BLOCK, device=m.device)
        wp.launch_tiled(contact_rebuild_due, dim=[1],
                        inputs=[self._motion_bounds, self.contact_margin, self._hd_min, self._prescribed_speed, s.dt],
                        outputs=[self._rebuild_due, self._motion_centre], block_dim=SPEED_BLOCK, device=m.device)

    def rebuild_contact(self, s: State) -> None:
        """Broad phase (when the motion since the last one asks for it: update_contact_candidates):
        the segments sorted into their size class's grid cells by centroid, then each slave node's
        candidate segments within the reach (size + thickness offsets + the motion margin, which
        covers NSBCS cycles at the largest speed), which the cycles until the next rebuild test."""
        m = self.model
        wp.launch(contact_motion_reference, self._motion_nodes.shape[0], inputs=[s.x, self._motion_nodes],
                  outputs=[self._motion_ref, self._motion_centre, self.contact_rebuilds], device=m.device)
        nb = self._speed_partial.shape[0]
        wp.launch_tiled(node_speed_block_max, dim=[nb], inputs=[s.v, m.node_count], outputs=[self._speed_partial],
                        block_dim=SPEED_BLOCK, device=m.device)
        wp.launch_tiled(contact_margin_finalize, dim=[1], inputs=[self._speed_partial, self._prescribed_speed, s.dt, self.contact_rebuild_cycles],
                        outputs=[self.contact_margin], block_dim=SPEED_BLOCK, device=m.device)
        for k, (cs, g, cen, cp) in enumerate(zip(self._surfaces, self._grids, self._centroids, self._cands)):
            ns = cs.seg_nodes.shape[0]
            wp.launch(segment_centroids, ns, inputs=[cs, s.x], outputs=[cen], device=m.device)
            # a counting sort by cell: counts, their scan into the cells' ranges, the fill, each cell in index order
            g.cell_end.zero_()
            wp.launch(grid_cell_keys, ns, inputs=[g, cen], device=m.device)
            self._cell_scans[k](g.cell_end, g.cell_start, g.cell_end)
            wp.launch(grid_cell_fill, ns, inputs=[g], device=m.device)
            wp.launch(grid_cell_order, g.cell_start.shape[0], inputs=[g, cs, cen, self.contact_margin], device=m.device)
            wp.launch(grid_query_radius, cs.class_count, inputs=[g, self.contact_margin], device=m.device)
            ovf_nodes, ovf_count = self._overflowed[k]
            ovf_count.zero_()
            ovf = self.contact_overflow[k:k + 1]
            n_sl = cs.slave_nodes.shape[0]
            wp.launch(contact_candidates, n_sl, inputs=[cs, g, s.x], outputs=[cp.rows, cp.count, cp.kept, ovf, ovf_nodes, ovf_count],
                      device=m.device)
            self._pair_scans[k](cp.kept, cp.start)
            wp.launch(candidate_pairs, n_sl, inputs=[cp.rows, cp.start], outputs=[cp.count, ovf, ovf_nodes, ovf_count, cp.seg, cp.node],
                      device=m.device)

    def contact_forces(self, s: State) -> None:
        """Penalty contact forces of every interface (added to f and to the contact array fc)."""
        if self.model.contacts:  # (the failure flags as copied at the cycle's start by element_forces)
            s.fc.zero_()
            self._contact_interfaces(s)

    def _contact_interfaces(self, s: State) -> None:
        m = self.model
        for k, (cs, g, cp) in enumerate(zip(self._surfaces, self._grids, self._cands)):
            cf = self._contact_fields(s, k)
            n = cs.slave_nodes.shape[0]
            wp.launch(candidate_pair_penetrations, n, inputs=[cs, cf, cp.start, cp.kept, cp.seg, cp.node, n], outputs=[cp.pen],
                      device=m.device)
            wp.launch(contact_nodes_to_segments, n, inputs=[cs, cp.start, cp.count, cp.seg, cp.pen, cf], block_dim=CONTACT_BLOCK,
                      device=m.device)
            # the nodes whose candidate list overflowed at the last rebuild (none: every thread returns at once)
            lanes = min(n, OVERFLOW_LANES)
            wp.launch(contact_overflow_nodes, lanes, inputs=[cs, g, *self._overflowed[k], lanes, cf], device=m.device)

    def _contact_fields(self, s: State, k: int) -> ContactFields:
        """The ContactFields of State s for interface k (made once per State and interface)."""
        key = (id(s), k)
        owner, cf = self._fields.get(key, (None, None))
        if owner is not s:
            m = self.model
            cf = ContactFields()
            cf.hex_failed, cf.sh_failed = self._failed_at_start(s)
            cf.mass, cf.bc_mask = m.mass, m.bc_mask
            cf.x, cf.v, cf.dt, cf.f, cf.fc = s.x, s.v, s.dt, s.f, s.fc
            cf.slave_force, cf.init_pen = s.contact_force[k], s.contact_init_pen[k]
            self._fields[key] = (s, cf)
        return cf

    def constraint_forces(self, s: State) -> None:
        """Penalty joints and spotwelds (node-pair springs, kernels/constraints.py); the tied slave
        nodes' forces to their segments."""
        if self.model.tpen_count and not self.model.contacts:
            s.fc.zero_()
        self._penalty_constraints(s)
        self._tie_transfer(s)

    def _penalty_constraints(self, s: State) -> None:
        m = self.model
        c = m.cons
        if m.joint_pair_count:
            wp.launch(joint_pair_forces, m.joint_pair_count,
                      inputs=[c["joint_pairs"], c["joint_axis"], c["joint_scale"], c["joint_damp"], c["joint_meff"], s.x, s.v, s.dt],
                      outputs=[s.f, s.joint_force], device=m.device)
        if m.weld_count:
            wp.launch(spotweld_forces, m.weld_count,
                      inputs=[c["weld_pairs"], c["weld_normal"], c["weld_offset"], c["weld_meff"], c["weld_strength"], s.x,
                              s.omega, s.dt, s.time],
                      outputs=[s.f, s.weld_rot, s.weld_failed, s.weld_fail_time, s.weld_fn, s.weld_fs], device=m.device)
        if m.tpen_count:  # penalty (OFFSET) ties, booked with the contacts' work
            wp.launch(tied_offset_forces, m.tpen_count,
                      inputs=[m.tpen_slave, m.tpen_seg, m.tpen_w, m.tpen_d0, m.tpen_scale, m.tpen_meff, m.tpen_rot,
                              m.tpen_ieff, s.x, s.omega, s.dt],
                      outputs=[s.f, s.fc, s.moment, s.tpen_theta, s.tpen_moment, s.tpen_rot_work], device=m.device)

    def _tie_transfer(self, s: State) -> None:
        m = self.model
        if m.tie_count:  # last: the tied slaves' whole force, contact and constraints included, to their segments
            wp.launch(tied_force_transfer, m.tie_count, inputs=[m.tie_slave, m.tie_seg, m.tie_w, m.tie_rot, m.tie_d0, s.x],
                      outputs=[s.f, s.moment, s.f_press], device=m.device)

    def time_step(self, s: State) -> None:
        """dt^{n+1/2} = TSSFAC min_e dt_e (hierarchical reduction), t^{n+1} = t^n + dt."""
        m = self.model
        ne = m.element_count
        wp.launch_tiled(dt_block_min, dim=[self.dt_partial.shape[0]], inputs=[s.elem_dt, ne], outputs=[self.dt_partial],
                        block_dim=DT_BLOCK, device=m.device)
        wp.launch_tiled(dt_finalize, dim=[1], inputs=[self.dt_partial, float(m.controls.tssfac), float(m.controls.dt_max),
                                                  int(m.dt_max_curve), m.curves],
                        outputs=[s.dt, s.time, s.cycle], block_dim=DT_BLOCK, device=m.device)

    def rigid_bodies(self, s: State) -> None:
        """Rigid bodies: gather nodal forces per body, integrate the 6-DOF motion (before the node
        update, which places the bodies' nodes)."""
        self._rigid_body_loads(s)
        self._rigid_body_motion(s)

    def _rigid_body_loads(self, s: State) -> None:
        """The rigid bodies' joint-stiffness torques, from their motion as the cycle starts."""
        m = self.model
        if not m.rigid_count:
            return
        s.rb_extra_t.zero_()
        if m.joint_stiffness_count:
            c = m.cons
            wp.launch(joint_stiffness_torques, m.joint_stiffness_count,
                      inputs=[c["js_bodies"], c["js_axis"], c["js_coef"], s.rb_quat, s.rb_omega],
                      outputs=[s.rb_extra_t, s.js_angle], device=m.device)

    def _rigid_body_motion(self, s: State) -> None:
        """Rigid-wall penalty forces (RWPNAL > 0: on this cycle's dt), then the nodal forces
        gathered per body and the 6-DOF motion integrated."""
        m = self.model
        if not m.rigid_count:
            return
        if m.rw_pen_nodes.shape[0]:  # RWPNAL > 0: rigid-body nodes inside rigid walls
            wp.launch(rigid_wall_penalty_forces, m.rw_pen_nodes.shape[0],
                      inputs=[m.walls, s.wall_disp, s.wall_vel, m.rw_pen_nodes, m.wall_mask, m.mass, s.x, s.v, s.dt,
                              float(m.controls.rwpnal)],
                      outputs=[s.f, s.wall_force], device=m.device)
        wp.launch_tiled(rigid_body_gather, dim=[len(m.rigid.chunk_body)], inputs=[m.rb, s.f, s.moment, s.x, s.rb_com],
                        outputs=[s.rb_partial_f, s.rb_partial_t], block_dim=RB_BLOCK, device=m.device)
        wp.launch_tiled(rigid_body_update, dim=[m.rigid_count],
                        inputs=[m.rb, s.rb_partial_f, s.rb_partial_t, s.rb_extra_t, wp.vec3(*m.gravity), int(m.gravity_curve),
                                m.curves, s.dt, s.time],
                        outputs=[s.rb_com, s.rb_vel, s.rb_quat, s.rb_L, s.rb_omega, s.rb_ext_work, s.rb_ext_pending, s.rb_ke],
                        block_dim=RB_BLOCK, device=m.device)

    def node_update(self, s: State) -> None:
        """Central difference update with BCs, gravity, damping and rigid walls."""
        m = self.model
        wp.launch(
            node_update,
            m.node_count,
            inputs=[m.mass, m.bc_mask, m.spc_frame, m.spc_frames, m.pm_index, m.pm_curve, m.pm_scale, m.pm_vad, m.x0, wp.vec3(*m.gravity), int(m.gravity_curve),
                    float(m.controls.mass_damping), m.wall_mask, int(m.rw_pen_nodes.shape[0] > 0), m.walls, s.wall_disp, s.wall_vel,
                    m.load_index, m.load_curve, m.load_scale, s.f_press, m.inertia,
                    m.rb_node_body, m.rb_offset, s.rb_com, s.rb_quat, s.rb_omega,
                    m.curves, s.dt, s.time, s.f, s.moment],
            outputs=[s.x, s.v, s.a, s.omega, s.alpha, s.fc, s.contact_work, s.contact_pending, s.ext_work, s.ext_pending, s.damp_work, s.damp_pending, s.wall_force,
                     s.spc_force, s.spc_moment, s.status],
            device=m.device,
        )
        if m.tie_count:  # the tied slave nodes at their segments' points
            wp.launch(tied_slave_motion, m.tie_count, inputs=[m.tie_slave, m.tie_seg, m.tie_w, m.tie_rot, m.tie_d0],
                      outputs=[s.x, s.v, s.a, s.omega, s.alpha], device=m.device)
        if self._moving_walls:
            # fixed-order sums of the nodal wall forces: a block per WALL_CHUNK nodes, then a block per wall
            wp.launch_tiled(wall_force_block_sum, dim=list(s.wall_partial.shape), inputs=[s.wall_force],
                            outputs=[s.wall_partial], block_dim=WALL_BLOCK, device=m.device)
            wp.launch_tiled(moving_wall_update, dim=[len(m.wall_ids)], inputs=[m.walls, s.wall_partial, s.dt],
                            outputs=[s.wall_disp, s.wall_vel, s.wall_work, s.wall_pending, s.wall_ke],
                            block_dim=WALL_BLOCK, device=m.device)

    def step(self, s: State, rebuild_contact: bool | None = None) -> None:
        """One cycle, in place: forces at t, dt, a = F/m, v at t+dt/2, x at t+dt. The force
        sources run as concurrent branches on a GPU (_force_tasks), in this order on the CPU.
        rebuild_contact: None, the broad phase when the last cycle's trigger asked for it (the
        trigger, contact_rebuild_check, is one of the force sources); True, always; False, never.
        It runs before the force sources fork (it reads x, v and dt as the cycle starts; a
        conditional graph node is inserted on the capture's own stream with no forked work
        outstanding)."""
        if not wp.get_device(self.model.device).is_capturing:
            self._note_state(s)
        self._clear_forces(s)
        if rebuild_contact is not False and self.model.contacts:
            (self.rebuild_contact if rebuild_contact else self._rebuild_when_due)(s)
        self._run_tasks(s, self._force_tasks)
        self._tie_transfer(s)  # last: the tied slaves' whole force to their segments
        self.time_step(s)
        if self._rigid_body_loads not in self._force_tasks:
            self._rigid_body_loads(s)  # (zeroes the extra torques)
        self._rigid_body_motion(s)
        self.node_update(s)

    # ------------------------------------------------------------------ many cycles
    def advance(self, s: State, cycles: int, use_graph: bool | None = None) -> None:
        """Run ``cycles`` cycles with no host synchronisation, as captured graphs (one per State and
        block size, replayed): CUDA graphs on a GPU; on the CPU Warp records the launches and replays
        them in C++, the same results without the per-launch Python cost (~25% of a truck cycle). With
        contact each cycle begins with its conditional broad phase (update_contact_candidates), a
        conditional graph node."""
        dev = wp.get_device(self.model.device)
        self._failed_at_start(s)  # (allocated here, not inside a capture)
        self._note_state(s)
        if use_graph is None:
            use_graph = True  # CUDA graphs on a GPU; Warp records and replays the launches in C++ on the CPU
        if self.model.contacts and not self._warm:
            # the first broad phase uncaptured (captured runs or not: the same sequence), so that
            # its modules are loaded outside any capture
            self.rebuild_contact(s)
            self._warm = True
        block = 64  # cycles per graph, halved down to what is left
        while cycles > 0:
            while block > cycles:
                block //= 2
            self._run_block(s, block, use_graph, dev)
            cycles -= block

    def _run_block(self, s: State, cycles: int, use_graph: bool, dev) -> None:
        """``cycles`` cycles, replayed from a graph captured at first use."""
        if not use_graph:
            for _ in range(cycles):
                self.step(s)
            return
        key = (id(s), cycles)
        owner, g = self._graphs.get(key, (None, None))
        if owner is s:
            wp.capture_launch(g)
            return
        # first use, or another State that took a freed one's id; the first launch instantiates
        # the graph, where a conditional body the driver refuses would show (nothing has run then)
        try:
            g = self._capture(s, cycles, dev)
            wp.capture_launch(g)
        except Exception as err:  # noqa: BLE001 (any capture or instantiation failure)
            if not (self.model.contacts and self.conditional_rebuild):
                raise
            warnings.warn(f"contact: the broad phase as a conditional graph node failed on {dev} ({err}); "
                          f"it now runs every NSBCS = {self.contact_rebuild_cycles} cycles in the graphs", RuntimeWarning)
            self.conditional_rebuild = False
            self._graphs.clear()
            g = self._capture(s, cycles, dev)
            wp.capture_launch(g)
        self._graphs[key] = (s, g)  # the State stays alive while its graph may be replayed

    def _capture(self, s: State, cycles: int, dev) -> wp.Graph:
        """A graph of ``cycles`` cycles: each with its conditional broad phase, or (conditional_rebuild
        off) the broad phase every NSBCS cycles from the block's first."""
        with wp.ScopedCapture(device=dev) as cap:
            for c in range(cycles):
                self.step(s, rebuild_contact=None if self.conditional_rebuild else c % self.contact_rebuild_cycles == 0)
        return cap.graph
