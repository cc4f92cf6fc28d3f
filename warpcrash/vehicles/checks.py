"""The seed's acceptance figures of the truck's idle and linear-track tests (seed 4.1, 4.2),
computed from a run's result files (glstat.csv, nodout.csv, deforc.csv) and the truck's measurement points
(``Truck.points``: name -> node id). Used by tests/test_truck.py and for GPU runs:

    python -m warpcrash.vehicles.checks idle OUT_DIR [--h 18]
    python -m warpcrash.vehicles.checks linear_track OUT_DIR [--h 18]

(the truck is rebuilt with the run's element size ``h`` to map names to node ids; its mesh is
deterministic).
"""
from __future__ import annotations

import argparse
import os

import numpy as np

from ..io.results import read_csv

FLATBED_POINTS = ("flatbed lead edge", "flatbed above rear axle")  # seed fig. 39
TRACK_POINTS = ("cab", "flatbed lead edge", "flatbed above rear axle", "flatbed rear end", "frame front left",
                "front axle", "rear axle", "front bumper")


def point_rows(nodout: np.ndarray, node_id: int) -> np.ndarray:
    """nodout rows of one node (columns: time, id, x y z, vx vy vz, ax ay az)."""
    return nodout[nodout[:, 1] == node_id]


def energy_ratio_range(glstat: np.ndarray) -> tuple:
    """min, max of glstat's energy ratio (total / (initial + external work)) after t = 0."""
    return float(glstat[1:, 10].min()), float(glstat[1:, 10].max())


def sliding_energy_range(glstat: np.ndarray) -> tuple:
    """min, max of glstat's sliding (contact interface) energy [J] and the most negative one as a
    share of the peak internal energy: a contact that makes energy (initial penetrations, offsets
    too thick for the mesh) shows as a negative sliding energy; LS-DYNA practice treats more than
    ~10% of the internal energy as a defect of the model (session 18: -745 kJ against 720 kJ)."""
    sl, ie = glstat[:, 6] + 0.0, glstat[:, 3]  # + 0.0: no "-0.0"
    peak = float(np.abs(ie).max())
    return float(sl.min()), float(sl.max()), (float(sl.min()) / peak if peak > 0.0 else 0.0)


def flatbed_sink(nodout: np.ndarray, points: dict, t_from: float) -> dict:
    """Mean sink [mm] (z fall from the first row) of the flatbed points at t >= t_from."""
    out = {}
    for name in FLATBED_POINTS:
        r = point_rows(nodout, points[name])
        w = r[:, 0] >= t_from
        out[name] = float(-(r[w, 4] - r[0, 4]).mean())
    return out


def track_figures(nodout: np.ndarray, points: dict, late_from: float, names=TRACK_POINTS) -> dict:
    """Per point: travel along -x [mm], largest lateral (y) drift [mm], mean -x velocity at
    t >= late_from [mm/ms]."""
    out = {}
    for name in names:
        r = point_rows(nodout, points[name])
        if len(r) == 0:  # a point the run did not write (an older run's history nodes)
            continue
        late = r[:, 0] >= late_from
        out[name] = dict(travel=float(r[0, 2] - r[-1, 2]), drift=float(np.abs(r[:, 3] - r[0, 3]).max()),
                         speed=float(-r[late, 5].mean()))
    return out


def stopper_force_max(deforc: np.ndarray, suspensions: dict) -> float:
    """Largest |force| [kN] in the suspensions' stopper elements (C upper, D lower; deforc.csv
    columns time, element id, force): 0 while every wheel stays between its stoppers."""
    ids = [e for sus in suspensions.values() for k, e in sus.items() if k in "CD"]
    sel = np.isin(deforc[:, 1], ids)
    return float(np.abs(deforc[sel, 2]).max()) if sel.any() else 0.0


def _main(argv=None) -> None:
    ap = argparse.ArgumentParser(prog="python -m warpcrash.vehicles.checks")
    ap.add_argument("test", choices=("idle", "linear_track"))
    ap.add_argument("out", help="the run's output folder (glstat.csv, nodout.csv; deforc.csv if there)")
    ap.add_argument("--h", type=float, default=150.0, help="the run's element size [mm]")
    a = ap.parse_args(argv)
    from .truck import build_truck

    velkmh = 100.0 if a.test == "linear_track" else None
    T = build_truck(dict(VELKMH=velkmh) if velkmh else None, h=a.h, self_contact=False)
    _, g = read_csv(os.path.join(a.out, "glstat.csv"))
    _, n = read_csv(os.path.join(a.out, "nodout.csv"))
    t_end = float(g[-1, 0])
    lo, hi = energy_ratio_range(g)
    print(f"end time {t_end:.1f} ms, energy ratio {lo:.5f} .. {hi:.5f}")
    s_lo, s_hi, share = sliding_energy_range(g)
    print(f"sliding energy {s_lo:.1f} .. {s_hi:.1f} J ({share:+.1%} of the peak internal energy"
          f"{'; the contact makes energy' if share < -0.1 else ''})")
    if a.test == "idle":
        for name, s in flatbed_sink(n, T.points, 0.5 * t_end).items():
            print(f"{name}: mean sink over {0.5 * t_end:.0f}-{t_end:.0f} ms {s:.1f} mm (seed 20-30)")
        late = g[:, 0] >= 2.0 * t_end / 3.0
        print(f"kinetic energy over the last third: {g[late, 2].min():.1f} .. {g[late, 2].max():.1f} J")
    else:
        v0 = velkmh / 3.6
        for name, f in track_figures(n, T.points, t_end - 50.0).items():
            print(f"{name}: travel {f['travel'] / 1000.0:.3f} m ({f['travel'] / (v0 * t_end) - 1.0:+.2%}), "
                  f"drift {f['drift']:.1f} mm, speed loss {1.0 - f['speed'] / v0:.2%}")
        path = os.path.join(a.out, "deforc.csv")
        if os.path.exists(path):
            _, d = read_csv(path)
            print(f"largest suspension stopper force {stopper_force_max(d, T.suspensions):.3g} kN (0: between the stoppers)")


if __name__ == "__main__":
    _main()
