"""Spring-mass oscillator, damped oscillator and nonlinear spring against closed-form solutions.

m = 1 kg, k = 1 kN/mm: omega = 1 rad/ms, T = 2 pi ms. The time step is capped at T/500, where
central difference's period error (omega dt)^2/24 is 7e-6, so 0.5% (period, amplitude) and 2%
(decay rate) leave room only for a wrong model, not for the integrator.
"""
import numpy as np

import warpcrash as wc
from helpers import run_sampled, zero_crossings

M, K = 1.0, 1.0
T = 2.0 * np.pi * np.sqrt(M / K)


def oscillator(device, c=0.0, curve=None, v0=1.0):
    b = wc.ModelBuilder()
    b.add_node(1, 0.0, 0.0, 0.0)
    b.add_node(2, 100.0, 0.0, 0.0)
    b.add_section_discrete(1)
    if curve is not None:
        b.add_curve(5, *curve)
        b.add_material_spring_nonlinear_elastic(1, 5)
    else:
        b.add_material_spring_elastic(1, K)
    b.add_part(1, 1, 1)
    b.add_discrete(1, 1, 1, 2)
    if c > 0.0:
        b.add_material_damper_viscous(2, c)
        b.add_part(2, 1, 2)
        b.add_discrete(2, 2, 1, 2)
    b.add_mass(1, 2, M)
    b.add_spc([1])
    b.add_spc([2], dofx=False)
    b.set_initial_velocity([2], (v0, 0.0, 0.0))
    b.controls.dt_max = T / 500.0
    return b.finalize(device)


def sampled(model, t_end):
    ts, xs = [], []

    def rec(s, t):
        ts.append(t)
        xs.append(s.x.numpy()[1, 0] - 100.0)

    run_sampled(model, t_end, sample=rec)
    return np.array(ts), np.array(xs)


def test_spring_mass_period_and_amplitude(device):
    model = oscillator(device)
    t, x = sampled(model, 2.2 * T)
    up = zero_crossings(t, x)
    period = np.diff(up).mean()
    assert abs(period / T - 1.0) < 0.005
    amplitude = 1.0 * np.sqrt(M / K)  # v0 / omega
    assert abs(x.max() / amplitude - 1.0) < 0.005
    assert abs(-x.min() / amplitude - 1.0) < 0.005


def test_damped_oscillator_decay_rate(device):
    c = 0.1  # zeta = c / (2 sqrt(k m)) = 0.05
    model = oscillator(device, c=c)
    t, x = sampled(model, 4.2 * T)
    # successive positive peaks decay as exp(-c/(2m) t)
    pk = np.nonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]) & (x[1:-1] > 0))[0] + 1
    rate = -np.polyfit(t[pk], np.log(x[pk]), 1)[0]
    assert abs(rate / (c / (2.0 * M)) - 1.0) < 0.02
    wd = np.sqrt(K / M) * np.sqrt(1.0 - 0.05**2)
    assert abs(np.diff(t[pk]).mean() / (2 * np.pi / wd) - 1.0) < 0.005


def test_nonlinear_spring_follows_curve(device):
    # stiffening curve F(d); the mass' peak displacement obeys energy: 1/2 m v0^2 = int_0^dmax F dd
    d = np.array([-10.0, -1.0, 0.0, 1.0, 10.0])
    f = np.array([-19.0, -1.0, 0.0, 1.0, 19.0])  # slope 1 up to |d| = 1, then 2
    model = oscillator(device, curve=(d, f), v0=2.0)
    t, x = sampled(model, 1.2 * T)
    # 1/2 * 4 = 0.5 + (dmax - 1) + (dmax - 1)^2  ->  dmax = 1 + (-1 + sqrt(1 + 6)) / 2
    dmax = 1.0 + (-1.0 + np.sqrt(7.0)) / 2.0
    assert abs(x.max() / dmax - 1.0) < 0.005


def test_suspension_components_follow_their_laws(tmp_path, device):
    """Suspension element (spring 2 kN/mm, damper 0.05 kN ms/mm, bump stop after 20 mm compression,
    rebound stop after 30 mm extension, stoppers 50 kN/mm) driven at 1 mm/ms into compression to
    -40 mm and back out to +40 mm: deforc's four forces equal k d, c d', k_s (d + 20) below -20
    and k_s (d - 30) above 30 at every output (1%, of the largest value of each)."""
    import warpcrash as wc
    from warpcrash.io.results import read_csv

    b = wc.ModelBuilder()
    b.add_node(1, 0.0, 0.0, 0.0)
    b.add_node(2, 0.0, 0.0, 500.0)
    b.add_spc([1])
    b.add_mass(2, 2, 1.0)
    ids = b.add_suspension(10, 10, 1, 2, k=2.0, c=0.05, upper=20.0, lower=30.0, k_stop=50.0)
    lc = b.add_curve(99, [0.0, 40.0, 40.001, 200.0], [-1.0, -1.0, 1.0, 1.0])
    b.add_prescribed_velocity([2], 3, lc, 1.0)
    b.controls.dt_max = 0.01
    b.controls.end_time = 120.0
    b.controls.glstat_dt = 1.0
    wc.simulate(b.finalize(device), str(tmp_path))
    names, de = read_csv(str(tmp_path / "deforc.csv"))
    t = np.unique(de[:, 0])
    F = {k: de[de[:, 1] == e, 2] for k, e in ids.items()}
    d = np.where(t <= 40.0, -t, -40.0 + (t - 40.0))
    rate = np.where(t <= 40.0, -1.0, 1.0)
    ok = (np.abs(t - 40.0) > 0.05) & (t > 0.05)  # the reversal instant and the start (no force yet)
    exact = {"A": 2.0 * d, "B": 0.05 * rate, "C": np.where(d < -20.0, 50.0 * (d + 20.0), 0.0),
             "D": np.where(d > 30.0, 50.0 * (d - 30.0), 0.0)}
    for k in "ABCD":
        err = np.abs(F[k][ok] - exact[k][ok]).max()
        assert err < 0.01 * np.abs(exact[k]).max(), (k, err)


def test_discrete_scale_and_offset_preload(tmp_path):
    """*ELEMENT_DISCRETE S and OFFSET: a 2 kN/mm spring with S = 1.5 and OFFSET = 10 mm pulls with
    1.5 x 2 x 10 = 30 kN at t = 0 (a preloaded suspension spring); the deck round trip keeps both."""
    import warpcrash as wc
    from warpcrash.io.keyword import read, write

    b = wc.ModelBuilder()
    b.add_node(1, 0.0, 0.0, 0.0)
    b.add_node(2, 0.0, 0.0, 500.0)
    b.add_spc([1, 2])
    b.add_material_spring_elastic(1, 2.0)
    b.add_section_discrete(1)
    b.add_part(1, 1, 1)
    b.add_discrete(1, 1, 1, 2, scale=1.5, offset=10.0)
    b.controls.end_time = 0.01
    for m in (b.finalize("cpu"), None):
        if m is None:
            write(b, str(tmp_path / "d.k"))
            m = read(str(tmp_path / "d.k")).finalize("cpu")
        solver = wc.ExplicitSolver(m)
        s = m.state()
        solver.advance(s, 2)
        assert abs(float(s.d_force.numpy()[0]) - 30.0) < 1e-4
