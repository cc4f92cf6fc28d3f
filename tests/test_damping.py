"""Rayleigh stiffness damping of shell parts (*DAMPING_PART_STIFFNESS) against the damped
oscillator."""
import numpy as np
import pytest

import warpcrash as wc
from helpers import run_sampled


def strip(beta, n=20, L=200.0, w=10.0):
    """Steel shell strip (membrane bar), end x = 0 held in x, lateral edges free, started in its
    first axial mode v = v0 sin(pi x / 2L)."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    b.add_section_shell(1, 1.0, nip=1)
    b.add_part(1, 1, 1)
    xs = np.linspace(0.0, L, n + 1)
    ids = np.arange(1, 2 * (n + 1) + 1).reshape(2, n + 1)
    for j, y in enumerate((0.0, w)):
        b.add_nodes(ids[j], np.stack([xs, np.full_like(xs, y), np.zeros_like(xs)], 1))
    b.add_shells(np.arange(1, n + 1), 1, [[ids[0, i], ids[0, i + 1], ids[1, i + 1], ids[1, i]] for i in range(n)])
    b.add_spc(list(ids[:, 0]), True, False, True, True, True, True)
    b.add_spc(list(ids[:, 1:].ravel()), False, False, True, True, True, True)
    for j in range(2):
        for i, x in enumerate(xs):
            b.set_initial_velocity([int(ids[j, i])], (1.0 * np.sin(0.5 * np.pi * x / L), 0.0, 0.0))
    if beta > 0.0:
        b.add_damping_part_stiffness(1, beta)
    return b


def test_stiffness_damping_ratio_of_the_first_axial_mode(device):
    """Fixed-free steel strip in its first axial mode (omega = pi c / 2L, c = sqrt(E / rho), 200 mm:
    40.6 rad/ms): with beta = 2 zeta / omega for zeta = 5%, the tip's logarithmic decrement over
    three periods gives zeta = beta omega / 2 within 5% (omega from the measured period), and the
    energy balance holds (the damping work is in the internal energy: total / initial within 1%);
    without damping the amplitude stays within 1%."""
    L = 200.0
    omega = 0.5 * np.pi * np.sqrt(210.0 / 7.85e-6) / L
    beta = 2.0 * 0.05 / omega
    out = {}
    for bt in (0.0, beta):
        model = strip(bt).finalize(device)
        tip = int(np.nonzero(model.node_ids == 21)[0][0])
        t, u = [], []
        _, s = run_sampled(model, 0.8, every=1, sample=lambda s, tt: (t.append(tt), u.append(s.x.numpy()[tip, 0] - L)))
        t, u = np.array(t), np.array(u)
        k = np.nonzero((u[1:-1] > u[:-2]) & (u[1:-1] >= u[2:]) & (u[1:-1] > 0))[0] + 1
        out[bt] = (t[k], u[k], s, model)
    tp, up, s, model = out[beta]
    assert len(tp) >= 4
    delta = np.log(up[0] / up[3]) / 3.0
    zeta = delta / np.sqrt(4.0 * np.pi**2 + delta**2)
    period = (tp[3] - tp[0]) / 3.0
    omega_n = 2.0 * np.pi / period / np.sqrt(1.0 - zeta**2)
    assert abs(zeta / (0.5 * beta * omega_n) - 1.0) < 0.05
    from warpcrash.io.results import energy_snapshot

    e = energy_snapshot(model, s)
    e0 = energy_snapshot(model, model.state())
    assert abs(e.total / e0.total - 1.0) < 0.01
    t0, u0, _, _ = out[0.0]
    assert abs(u0[3] / u0[0] - 1.0) < 0.01


def test_stiffness_damping_input_errors():
    b = strip(0.0)
    with pytest.raises(wc.InputError, match=r"\*DAMPING_PART_STIFFNESS: part 1: COEF = -1"):
        b.add_damping_part_stiffness(1, -1.0)
    b.add_damping_part_stiffness(9, 0.1)
    with pytest.raises(wc.InputError, match=r"\*DAMPING_PART_STIFFNESS: part 9 is not defined"):
        b.finalize("cpu")


def test_stiffness_damping_deck_round_trip(tmp_path, device):
    """*DAMPING_PART_STIFFNESS written with the model reads back to the same beta, directly and as
    the _SET form over a part set."""
    from warpcrash.io.keyword import read, write

    m = strip(0.004).finalize(device)
    write(m, str(tmp_path / "d.k"))
    m2 = read(str(tmp_path / "d.k")).finalize(device)
    assert m2.part_stiffness_damping.numpy()[0] == pytest.approx(0.004)
    text = (tmp_path / "d.k").read_text().replace("*DAMPING_PART_STIFFNESS\n", "*SET_PART_LIST\n7\n1\n*DAMPING_PART_STIFFNESS_SET\n")
    text = text.replace("*DAMPING_PART_STIFFNESS_SET\n1,0.004", "*DAMPING_PART_STIFFNESS_SET\n7,0.004")
    (tmp_path / "s.k").write_text(text)
    assert read(str(tmp_path / "s.k")).finalize(device).part_stiffness_damping.numpy()[0] == pytest.approx(0.004)
