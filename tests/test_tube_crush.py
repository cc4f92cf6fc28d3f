"""Square steel tube crushed axially with single surface contact (issue 5's validation case)."""
import os
import sys

import numpy as np
import pytest

from helpers import surface_crossings

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "scenarios"))
import tube_crush  # noqa: E402


@pytest.mark.xdist_group("long_b")
def test_square_tube_crush_force_and_folds(device):
    """50 x 50 x 1.5 mm tube (100 mm long on the CPU, 2.5 mm shells), sigma0 = 0.3 GPa, hit by a
    250 kg platen (moving rigid wall) at 10 m/s, single surface contact mu 0.2:
    - the mean force over the stroke past the initial buckling peak (from 10 mm) lies between
      0.9 x Wierzbicki-Abramowicz (9.56 sigma0 t^5/3 b^1/3 = 20.8 kN) and 1.1 x Abramowicz-Jones
      (13.06 ... = 28.4 kN), the issue's band (measured 24.6 kN = 0.87 AJ = 1.18 WA; beyond one
      fold length 2H = 31 mm, the progressive folds alone: 28.6 kN = 1.01 AJ; session 5, with the
      warping projection on the nodal rotations: 23.7 and 27.7 kN; contact thickness
      min(t, 0.4 x 2.5 mm) = 1.0 mm, LS-DYNA's default; with the full 1.5 mm: 23.4 and 27.2 kN then);
    - folds form progressively: at least 2 force peaks over 60 mm;
    - no mesh edge passes through a wall of the tube at the end (geometric check);
    - energy: the platen's loss equals the tube's internal + hourglass + sliding energy (ratio 1 within 1%).
    Over 64 mm (two fold cycles) the mean depends on the first fold, which forms softly (12-20 kN)
    with the top edge sliding on the platen; other set-ups are in the issue note. The mesh is not
    converged: 1.67 mm shells gave 0.90 AJ (and 1.12 AJ beyond 2H). The full 200 mm
    tube (4-5 folds) belongs on the GPU (benchmarks/gpu_checks.py)."""
    b = tube_crush.build(h=2.5, length=100.0, end_time=6.6, impactor="wall", dent_depth=20.0)
    model = b.finalize(device)
    d, F, solver, s = tube_crush.crush_history(model, 6.6, every=25)
    wa, aj = tube_crush.formulas()
    pm = tube_crush.mean_force(d, F, start=10.0)
    print(f"stroke {d[-1]:.1f} mm, mean {pm:.2f} kN = {pm / aj:.3f} AJ = {pm / wa:.3f} WA; "
          f"beyond 2H {tube_crush.mean_force(d, F, tube_crush.fold_length()):.2f} kN; peaks {tube_crush.force_peaks(d, F)}")
    assert d[-1] > 60.0
    assert 0.9 * wa < pm < 1.1 * aj
    assert tube_crush.force_peaks(d, F) >= 2
    tube = model.sh_nodes.numpy()[model.sh_part_host == 0]
    assert surface_crossings(s.x.numpy(), tube) == 0
    from warpcrash.io.results import energy_snapshot

    e = energy_snapshot(model, s)
    e0 = 0.5 * tube_crush.MASS * tube_crush.SPEED**2
    assert abs(e.total / (e0 + e.external_work) - 1.0) < 0.01
