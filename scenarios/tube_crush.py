"""Square steel tube (50 x 50 x 1.5 mm, 200 mm, elastic-perfectly plastic) crushed axially by a
rigid mass (a moving planar rigid wall, or a *MAT_RIGID plate tied to the top edge; 250 kg at
10 m/s) with single surface contact: mean crush force against Wierzbicki-Abramowicz 9.56 and
Abramowicz-Jones 13.06 sigma0 t^(5/3) b^(1/3).

``warpcrash run scenarios/tube_crush.py`` runs the default (200 mm); ``python
scenarios/tube_crush.py [device] [h] [end]`` prints the crush force; the CPU test
(tests/test_tube_crush.py) crushes a 100 mm tube by 64 mm, the full tube with its GPU checks is
``python benchmarks/gpu_checks.py``.
"""
import numpy as np

from warpcrash import ModelBuilder

B, T, L, H = 50.0, 1.5, 200.0, 2.5  # width, wall, length, element size [mm]
SIGMA0 = 0.3  # flow stress [GPa] (elastic-perfectly plastic)
SPEED = 10.0  # mm/ms


MASS = 250.0  # crushing mass [kg]: 12.5 kJ, several times the crush energy of 100 mm


def build(h: float = H, length: float = L, end_time: float = 10.0, speed: float = SPEED, mass: float = MASS,
          impactor: str = "wall", dent_depth: float = 20.0) -> ModelBuilder:
    """The tube meshed with square shells of about ``h`` mm, fixed at z = 0, crushed from z =
    ``length`` by ``mass`` at ``speed``: ``impactor`` 'wall' a moving planar rigid wall (a platen:
    the top edge free against it, friction 1, as in drop tests), 'rigid' a *MAT_RIGID plate
    (part 2, guided along z) with the tube's top edge tied to it (*CONSTRAINED_EXTRA_NODES: a
    clamped end, stiffer first fold). A 0.1 mm dent ``dent_depth`` mm below the top triggers the
    first fold."""
    b = ModelBuilder()
    b.add_material_piecewise_linear_plasticity(1, 7.85e-6, 210.0, 0.3, sigy=SIGMA0, etan=0.0)
    b.add_section_shell(1, T, nip=5)
    b.add_hourglass(1, 4, 0.05)
    b.add_part(1, 1, 1, hgid=1, title="tube")
    per_side = int(round(B / h))
    h = B / per_side
    nz = int(round(length / h))
    # perimeter points (counter-clockwise square)
    s = np.arange(4 * per_side) * h
    xy = []
    for si in s:
        side, u = divmod(si, B)
        side = int(side)
        p = [(-B / 2 + u, -B / 2), (B / 2, -B / 2 + u), (B / 2 - u, B / 2), (-B / 2, B / 2 - u)][side]
        xy.append(p)
    xy = np.array(xy)
    n_per = len(xy)
    ids = np.arange(1, n_per * (nz + 1) + 1).reshape(nz + 1, n_per)
    z = np.linspace(0.0, length, nz + 1)
    pts = np.zeros((nz + 1, n_per, 3))
    pts[:, :, :2] = xy[None]
    pts[:, :, 2] = z[:, None]
    # trigger: 0.1 mm inward dent on two opposite faces near the top
    dent = 0.1 * np.exp(-((z - (length - dent_depth)) / 4.0) ** 2)
    on_x = np.isclose(np.abs(xy[:, 0]), B / 2)
    pts[:, on_x, 0] -= np.sign(xy[on_x, 0])[None] * dent[:, None]
    b.add_nodes(ids.ravel(), pts.reshape(-1, 3))
    conn = []
    for k in range(nz):
        for j in range(n_per):
            j2 = (j + 1) % n_per
            conn.append([ids[k, j], ids[k, j2], ids[k + 1, j2], ids[k + 1, j]])
    b.add_shells(np.arange(1, len(conn) + 1), 1, conn)
    b.add_spc(ids[0], True, True, True, True, True, True)
    if impactor == "wall":
        # the rigid mass: a planar wall just above the top end, moving down at ``speed``
        b.add_rigid_wall(1, (0.0, 0.0, length + 0.01), (0.0, 0.0, -1.0), nodes=list(ids.ravel()), friction=1.0,
                         mass=mass, velocity=speed)
        b.add_contact(1, "single_surface", parts=[1], friction=0.2)
    else:
        # the rigid mass: a 70 x 70 mm plate on the top end, density giving ``mass``, free along z only
        side, tp = 70.0, 1.0
        b.add_material_rigid(2, mass / (tp * side * side), cmo=1, con1=4, con2=7)
        b.add_section_shell(2, tp, nip=1)
        b.add_part(2, 2, 2, title="impactor")
        g = np.linspace(-side / 2, side / 2, 8)
        X, Y = np.meshgrid(g, g, indexing="ij")
        pid0 = int(ids.max()) + 1
        pids = pid0 + np.arange(64).reshape(8, 8)
        b.add_nodes(pids.ravel(), np.stack([X.ravel(), Y.ravel(), np.full(64, length + 0.5 * (T + tp))], 1))
        quads = [[pids[i, j], pids[i + 1, j], pids[i + 1, j + 1], pids[i, j + 1]] for i in range(7) for j in range(7)]
        b.add_shells(np.arange(len(conn) + 1, len(conn) + 1 + len(quads)), 2, quads)
        b.add_extra_nodes(2, list(ids[-1]))
        b.set_initial_velocity(list(pids.ravel()) + list(ids[-1]), (0.0, 0.0, -speed))
        b.add_contact(1, "single_surface", parts=[1], friction=0.2)  # the tube only: the plate is tied to it
    b.controls.end_time = end_time
    b.controls.glstat_dt = 0.1
    return b


def formulas() -> tuple[float, float]:
    """Mean crush force [kN] of Wierzbicki-Abramowicz (9.56) and Abramowicz-Jones (13.06, with the
    effective crushing distance) for this tube: k sigma0 t^(5/3) b^(1/3)."""
    base = SIGMA0 * T ** (5.0 / 3.0) * B ** (1.0 / 3.0)
    return 9.56 * base, 13.06 * base


def crush_history(model, end_time: float, every: int = 25):
    """Run and sample the impactor: (stroke [mm], force on it [kN], solver, state). Rigid plate:
    its travel and the z force of its nodes; wall: its displacement and rwforc force."""
    from warpcrash import ExplicitSolver

    solver = ExplicitSolver(model)
    s = model.state()
    stroke, force = [], []
    rigid = model.rigid_count > 0
    if rigid:
        body = np.nonzero(model.rigid.node_body == 0)[0]
        z0 = float(model.rigid.com[0][2])
    t = 0.0
    while t < end_time:
        solver.advance(s, every)
        t = float(s.time.numpy()[0])
        if rigid:
            stroke.append(z0 - float(s.rb_com.numpy()[0, 2]))
            force.append(float(s.f.numpy()[body, 2].sum()))
        else:
            stroke.append(-float(s.wall_disp.numpy()[0, 2]))
            force.append(float(s.wall_force.numpy()[0].sum(axis=0)[2]))
    return np.asarray(stroke), np.asarray(force), solver, s


def fold_length() -> float:
    """Abramowicz-Jones fold length 2H, H = 0.99 t^(1/3) b^(2/3) [mm]."""
    return 2.0 * 0.99 * T ** (1.0 / 3.0) * B ** (2.0 / 3.0)


def mean_force(stroke, force, start: float = 10.0) -> float:
    """Crush work over the stroke beyond ``start`` mm divided by that stroke (10 mm: past the initial
    buckling peak; over a short stroke the result depends on where the fold cycles start and end)."""
    sel = stroke >= start
    d, f = stroke[sel], force[sel]
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(d)) / (d[-1] - d[0]))


def force_peaks(stroke, force, window: float = 2.0) -> int:
    """Number of force peaks of the history (averaged over ``window`` mm of stroke) that rise above
    the mean force after having fallen below 0.7 of it: one per fold lobe."""
    grid = np.arange(stroke[0], stroke[-1], 0.1)
    f = np.interp(grid, stroke, force)
    k = max(1, int(round(window / 0.1)))
    f = np.convolve(f, np.ones(k) / k, mode="same")
    fm = mean_force(stroke, force)
    peaks, armed = 0, True
    for val in f[k:-k]:
        if armed and val > fm:
            peaks += 1
            armed = False
        elif val < 0.7 * fm:
            armed = True
    return peaks


def main():
    import sys

    import warp as wp

    wp.config.quiet = True
    dev = sys.argv[1] if len(sys.argv) > 1 else ("cuda" if wp.is_cuda_available() else "cpu")
    h = float(sys.argv[2]) if len(sys.argv) > 2 else H
    end = float(sys.argv[3]) if len(sys.argv) > 3 else 14.0
    m = build(h=h, end_time=end).finalize(dev)
    stroke, force, _, s = crush_history(m, end)
    wa, aj = formulas()
    pm = mean_force(stroke, force)
    print(f"{m.shell_count} shells, stroke {stroke[-1]:.1f} mm, mean force {pm:.2f} kN = {pm / aj:.3f} AJ = {pm / wa:.3f} WA, "
          f"{force_peaks(stroke, force)} peaks")


if __name__ == "__main__":
    main()
