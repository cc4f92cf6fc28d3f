"""Stream a run to rerun (live viewer or ``.rrd`` file).

Entity layout (timeline ``sim_time``, simulated time as a duration in seconds, so the viewer
shows milliseconds):
- ``/model/part_<pid>``: exterior surface mesh, topology logged when it changes (erosion),
  vertex positions and colours (effective plastic strain, :func:`warpcrash.io.surface.strain_colors`,
  0 blue .. 0.2 red) every frame; ``/model/part_<pid>/beams``: beam line strips;
- ``/model/walls/wall_<id>``: rigid walls as quads; ``/history/nodes`` and ``/history/traj_<nid>``;
- ``/energy/<quantity>`` for every glstat quantity and the energy ratio;
- ``/matsum/part_<pid>/internal``; ``/forces/wall_<id>/normal``;
- ``/events/failure``: text log of element failures as they appear.
A default blueprint opens a 3D view, the energy plot and the force plot.
"""
from __future__ import annotations

import os

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from .sinks import FrameSink
from .surface import alive_triangles, part_surfaces, strain_colors, wall_surface

GLSTAT_SERIES = ("kinetic", "internal", "hourglass", "damping", "sliding", "external_work", "eroded_internal", "total")


class RerunSink(FrameSink):
    """Writes frames to ``path`` (.rrd) or, with ``spawn=True``, to a live viewer."""

    def __init__(self, path: str | None = None, spawn: bool = False, app_id: str = "warpcrash"):
        self.rec = rr.RecordingStream(app_id)
        if path:
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            self.rec.save(path)
        elif spawn:
            self.rec.spawn()
        self.path = path
        self.frames = 0

    def begin(self, model) -> None:
        self.surfaces = part_surfaces(model)
        self._alive = {}
        self._traj = {int(model.node_ids[i]): [] for i in model.history_nodes}
        self._failed_before = 0
        self.rec.send_blueprint(rrb.Blueprint(
            rrb.Horizontal(
                rrb.Spatial3DView(name="model", origin="/", contents=["/model/**", "/history/**"]),
                rrb.Vertical(rrb.TimeSeriesView(name="energy", origin="/energy"),
                             rrb.TimeSeriesView(name="forces", origin="/forces")),
                column_shares=[3, 2],
            ),
            collapse_panels=True,
        ))
        self._moving_walls = bool(len(model.wall_ids)) and bool((model.wall_mass.numpy() > 0.0).any())
        size = float(np.ptp(model.x0.numpy(), axis=0).max() or 1.0)
        for w, wid in enumerate(model.wall_ids):
            verts, tri = wall_surface(model, w, size)
            self.rec.log(f"model/walls/wall_{int(wid)}", rr.Mesh3D(vertex_positions=verts, triangle_indices=tri,
                                                                  albedo_factor=[0.6, 0.6, 0.6, 0.4]), static=True)

    def log_frame(self, model, state, snap, ratio, wall_forces, ff) -> None:
        rec = self.rec
        rec.set_time("sim_time", duration=snap.time * 1e-3)  # model time in ms
        colors = strain_colors(ff.node_eps)
        for surf in self.surfaces:
            path = f"model/part_{surf.part_id}"
            if len(surf.triangles):
                alive = alive_triangles(surf, ff)
                prev = self._alive.get(surf.part_id)
                if prev is None or not np.array_equal(prev, alive):
                    rec.log(path, rr.Mesh3D.from_fields(triangle_indices=surf.triangles[alive]))
                    self._alive[surf.part_id] = alive
                rec.log(path, rr.Mesh3D.from_fields(vertex_positions=ff.x[surf.nodes].astype(np.float32),
                                                    vertex_colors=colors[surf.nodes]))
            if len(surf.lines):
                keep = ~ff.beam_failed[surf.line_element]
                segs = ff.x[surf.nodes][surf.lines[keep]].astype(np.float32)
                rec.log(path + "/beams", rr.LineStrips3D(segs, colors=colors[surf.nodes][surf.lines[keep][:, 0]]))
        if len(model.history_nodes):
            hx = ff.x[model.history_nodes]
            rec.log("history/nodes", rr.Points3D(hx, radii=0.5, labels=[str(int(model.node_ids[i])) for i in model.history_nodes]))
            for k, i in enumerate(model.history_nodes):
                tr = self._traj[int(model.node_ids[i])]
                tr.append(hx[k])
                rec.log(f"history/traj_{int(model.node_ids[i])}", rr.LineStrips3D([np.asarray(tr, np.float32)]))
        for name in GLSTAT_SERIES:
            rec.log(f"energy/{name}", rr.Scalars(float(getattr(snap, name) if name != "total" else snap.total)))
        rec.log("energy/energy_ratio", rr.Scalars(float(ratio)))
        for p, pid in enumerate(model.part_ids):
            rec.log(f"matsum/part_{int(pid)}/internal", rr.Scalars(float(snap.part_internal[p])))
        if self._moving_walls:
            disp = state.wall_disp.numpy()
            for w, wid in enumerate(model.wall_ids):
                rec.log(f"model/walls/wall_{int(wid)}", rr.Transform3D(translation=disp[w]))
        for wid, F, normal in wall_forces:
            rec.log(f"forces/wall_{int(wid)}/normal", rr.Scalars(float(normal)))
        nfail = int(ff.hex_failed.sum() + ff.shell_failed.sum() + ff.beam_failed.sum())
        if nfail > self._failed_before:
            rec.log("events/failure", rr.TextLog(f"{nfail - self._failed_before} element(s) failed (total {nfail})", level="WARN"))
            self._failed_before = nfail
        self.frames += 1

    def end(self) -> None:
        self.rec.flush()
        self.rec.disconnect()
