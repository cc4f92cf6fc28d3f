"""Spotwelds (*CONSTRAINED_SPOTWELD) with force failure, against their failure criterion."""
import numpy as np
import pytest

import warpcrash as wc
from warpcrash.io.results import read_csv


def weld_pull(direction, sn, ss, tmp_path, device):
    """Node 1 fixed, node 2 (1 mm above it) on a weld, pulled by a force ramp of 1 kN/ms along
    ``direction``; returns (swforc rows, fail time)."""
    b = wc.ModelBuilder()
    b.add_node(1, 0.0, 0.0, 0.0)
    b.add_node(2, 0.0, 0.0, 1.0)
    b.add_spc([1])
    b.add_mass(2, 2, 0.001)
    b.add_spotweld(5, 1, 2, sn=sn, ss=ss)
    lc = b.add_curve(1, [0.0, 20.0], [0.0, 20.0])
    k = {"x": 1, "z": 3}[direction]
    b.add_nodal_load([2], k, lc, 1.0)
    b.controls.dt_max = 1e-3
    b.controls.end_time = 12.0
    b.controls.glstat_dt = 0.01
    model = b.finalize(device)
    res = wc.simulate(model, str(tmp_path))
    names, sw = read_csv(str(tmp_path / "swforc.csv"))
    return names, sw, float(res.state.weld_fail_time.numpy()[0]), int(res.state.weld_failed.numpy()[0])


@pytest.mark.parametrize("direction", ["z", "x"])
def test_spotweld_fails_at_its_strength(direction, tmp_path, device):
    """Pulled slowly along its axis the weld fails when the normal force reaches SN = 5 kN, pulled
    across at SS = 8 kN: failure time = strength / ramp rate within 3%, and swforc shows the force
    at failure within 3% of the strength (kept in the rows after failure), below it before."""
    sn, ss = 5.0, 8.0
    names, sw, t_fail, failed = weld_pull(direction, sn, ss, tmp_path, device)
    strength = sn if direction == "z" else ss
    assert failed == 1
    assert abs(t_fail / strength - 1.0) < 0.03
    col = names.index("normal" if direction == "z" else "shear")
    broken = sw[sw[:, names.index("failed")] == 1]
    intact = sw[sw[:, names.index("failed")] == 0]
    assert abs(np.abs(broken[0, col]) / strength - 1.0) < 0.03
    assert np.abs(intact[:, col]).max() < strength
    assert abs(broken[0, names.index("fail_time")] - t_fail) < 1e-6  # written with 9 digits


def test_spotweld_input_errors():
    b = wc.ModelBuilder()
    with pytest.raises(wc.InputError, match=r"\*CONSTRAINED_SPOTWELD 3: both nodes are 4"):
        b.add_spotweld(3, 4, 4)
