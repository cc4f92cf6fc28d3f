"""Single-element material tests: uniaxial stress in one hex under slow prescribed stretching
(symmetry planes x=0, y=0, z=0; the x=1 face pulled), against the input curves.

Independent references: the input yield curve sigma_y(eps_p) (radial return must reproduce it,
1%: Newton tolerance 1e-6 plus the ringing of a 0.1 mm/ms load, < 0.1% of yield), and the
logarithmic plastic strain ln(L/L0) - sigma/E from the node positions (the Jaumann integration of
D must give the log strain, 1%).
"""
import numpy as np
import pytest

import warpcrash as wc
from helpers import run_sampled
from warpcrash.mesh import add_hex_block

RHO, E, NU = 7.85e-6, 210.0, 0.3
EPS = np.array([0.0, 0.02, 0.05, 0.1, 0.2, 0.4])
SIG = np.array([0.30, 0.36, 0.40, 0.44, 0.48, 0.52])


def one_element(device, material, speed, t_ramp=0.5):
    b = wc.ModelBuilder()
    material(b)
    b.add_section_solid(1)
    b.add_part(1, 1, 1)
    nids, xyz, grid = add_hex_block(b, 1, 1, 1, 1, (1.0, 1.0, 1.0))
    b.add_spc(nids[grid[:, 0] == 0], True, False, False)
    b.add_spc(nids[grid[:, 1] == 0], False, True, False)
    b.add_spc(nids[grid[:, 2] == 0], False, False, True)
    b.add_curve(100, [0.0, t_ramp, 1e6], [0.0, 1.0, 1.0])
    b.add_prescribed_velocity(nids[grid[:, 0] == 1], 1, 100, speed)
    b.controls.bulk_q2 = 0.2  # damps the start-up ringing
    b.controls.dt2ms = 2e-3  # quasi-static: mass scaling (reported as added mass)
    return b.finalize(device)


def plp_curve(b):
    b.add_curve(1, EPS, SIG)
    b.add_material_piecewise_linear_plasticity(1, RHO, E, NU, lcss=1, fail=0.3)


@pytest.mark.parametrize("speed", [0.1, -0.1])
def test_piecewise_linear_plasticity_follows_yield_curve(device, speed):
    model = one_element(device, plp_curve, speed)
    assert model.added_mass_per_part[0] > 0.0
    rec = []

    def sample(s, t):
        rec.append((s.x.numpy()[7, 0], s.stress.numpy()[0].copy(), s.eps_p.numpy()[0], s.failed.numpy()[0]))

    end = 4.2 if speed > 0 else 2.2
    run_sampled(model, end, every=20, sample=sample)
    lx = np.array([r[0] for r in rec])
    sxx = np.array([r[1][0] for r in rec])
    other = np.array([np.abs(r[1][1:]).max() for r in rec])
    ep = np.array([r[2] for r in rec])
    failed = np.array([r[3] for r in rec])
    sel = (ep > 0.01) & (failed == 0)
    assert sel.sum() > 20
    # |sigma_xx| equals the yield curve at the current plastic strain
    expected = np.interp(ep[sel], EPS, SIG)
    assert np.max(np.abs(np.abs(sxx[sel]) / expected - 1.0)) < 0.01
    # uniaxial: the other stress components stay ~0
    assert np.max(other[sel]) < 0.01 * SIG[0]
    # plastic strain = |ln(L/L0)| - |sigma|/E
    ep_log = np.abs(np.log(lx[sel])) - np.abs(sxx[sel]) / E
    assert np.max(np.abs(ep[sel] - ep_log)) < 0.01 * ep[sel].max()
    # erosion at FAIL = 0.3: the element is removed once eps_p reaches it, and not before
    if speed > 0:
        assert failed[-1] == 1
        first = np.argmax(failed == 1)
        assert ep[first] >= 0.3 and ep[first - 1] < 0.3


def test_plasticity_yield_and_tangent_modulus(device):
    # no curve: sigma_y = SIGY + E Et/(E - Et) eps_p
    sigy, etan = 0.25, 2.0

    def mat(b):
        b.add_material_piecewise_linear_plasticity(1, RHO, E, NU, sigy=sigy, etan=etan)

    model = one_element(device, mat, 0.1)
    rec = []
    run_sampled(model, 1.5, every=20, sample=lambda s, t: rec.append((s.stress.numpy()[0, 0], s.eps_p.numpy()[0])))
    sxx = np.array([r[0] for r in rec])
    ep = np.array([r[1] for r in rec])
    sel = ep > 0.01
    expected = sigy + E * etan / (E - etan) * ep[sel]
    assert np.max(np.abs(sxx[sel] / expected - 1.0)) < 0.01


def test_crushable_foam_follows_crush_curve(device):
    # nu = 0: uniaxial compression keeps the lateral sides; eps_v = 1 - V/V0 = 1 - L/L0
    ev = np.array([0.0, 0.1, 0.5, 0.7, 0.8])
    sy = np.array([2e-4, 3e-4, 4e-4, 1e-3, 4e-3])

    def mat(b):
        b.add_curve(1, ev, sy)
        b.add_material_crushable_foam(1, 5e-8, 0.02, 0.0, 1, tsc=1e-4, damp=0.0)

    model = one_element(device, mat, -0.1)
    rec = []
    run_sampled(model, 7.0, every=20, sample=lambda s, t: rec.append((s.x.numpy()[7, 0], s.stress.numpy()[0, 0])))
    lx = np.array([r[0] for r in rec])
    sxx = np.array([r[1] for r in rec])
    evol = 1.0 - lx
    sel = evol > 0.05
    assert evol.max() > 0.6
    expected = np.interp(evol[sel], ev, sy)
    assert np.max(np.abs(-sxx[sel] / expected - 1.0)) < 0.02


def test_frame_fitness_scaling():
    # seed: FRAMFIT 1 -> 100% E and yield; FRAMFIT 0 -> 56% E (25% diameter loss) and 55% yield
    assert wc.frame_fitness_scaling(1.0) == (1.0, 1.0)
    e0, y0 = wc.frame_fitness_scaling(0.0)
    assert round(e0, 2) == 0.56 and abs(y0 - 0.55) < 1e-12
    e5, y5 = wc.frame_fitness_scaling(0.5)
    assert e0 < e5 < 1.0 and y0 < y5 < 1.0
    with pytest.raises(wc.InputError, match="FRAMFIT"):
        wc.frame_fitness_scaling(1.2)


C_CS, P_CS = 0.0404, 5.0  # Cowper-Symonds C [1/ms] (40.4 /s) and P of mild steel (Jones, Structural Impact)


def _rate_model(kind, c=0.0, lcsr=False, table=None, beta=None, motion=([0.0, 0.5, 1e6], [0.0, 1.0, 1.0])):
    """One element of a perfectly plastic steel (SIGY 0.3 GPa, C, P, or with lcsr the same factor
    as an LCSR curve; or with table = (values, [(sigma_y0, slope)...]) a *DEFINE_TABLE of linear
    yield curves, one per value) pulled along x at 0.1 mm/ms (after a 0.5 ms ramp): a 1 mm hex or
    shell with symmetry edges, or a 1 mm beam on a fixed end. With beta a *MAT_PLASTIC_KINEMATIC
    (SIGY 0.3, ETAN 2 GPa, that BETA) instead; motion: the velocity curve (times 0.1 mm/ms)."""
    b = wc.ModelBuilder()
    if beta is not None:
        b.add_material_plastic_kinematic(1, RHO, E, NU, 0.3, KIN_ETAN, beta)
    elif table is not None:
        values, lines = table
        for k, (s0, slope) in enumerate(lines):
            b.add_curve(20 + k, [0.0, 1.0], [s0, s0 + slope])
        b.add_table(30, values, [20 + k for k in range(len(lines))])
        b.add_material_piecewise_linear_plasticity(1, RHO, E, NU, lcss=30)
    elif lcsr:  # the Cowper-Symonds factor tabulated finely over the rates of the test (0.07-0.1 /ms)
        rates = np.concatenate([[0.0], np.geomspace(1e-3, 1.0, 400)])
        b.add_curve(7, rates, 1.0 + (rates / c) ** (1.0 / P_CS))
        b.add_material_piecewise_linear_plasticity(1, RHO, E, NU, sigy=0.3, lcsr=7)
    else:
        b.add_material_piecewise_linear_plasticity(1, RHO, E, NU, sigy=0.3, c=c, p=P_CS)
    b.add_curve(100, *motion)
    if kind == "solid":
        b.add_section_solid(1)
        b.add_part(1, 1, 1)
        nids, xyz, grid = add_hex_block(b, 1, 1, 1, 1, (1.0, 1.0, 1.0))
        for k, dofs in enumerate(((True, False, False), (False, True, False), (False, False, True))):
            b.add_spc(nids[grid[:, k] == 0], *dofs)
        pulled = nids[grid[:, 0] == 1]
    elif kind == "shell":
        b.add_section_shell(1, 0.1, nip=3)
        b.add_part(1, 1, 1)
        b.add_nodes([1, 2, 3, 4], [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)])
        b.add_shells([1], 1, [[1, 2, 3, 4]])
        b.add_spc([1, 4], True, False, True, True, True, True)
        b.add_spc([2], False, True, True, True, True, True)
        b.add_spc([1], False, True, False)
        b.add_spc([3], False, False, True, True, True, True)
        pulled = [2, 3]
    else:
        b.add_section_beam(1, "rectangle", (1.0, 1.0))
        b.add_part(1, 1, 1)
        b.add_nodes([1, 2], [(0, 0, 0), (1, 0, 0)])
        b.add_beams([1], 1, [[1, 2]], np.array([0.0, 1.0, 0.0]))
        b.add_spc([1], True, True, True, True, True, True)
        b.add_spc([2], False, True, True, True, True, True)
        pulled = [2]
    b.add_prescribed_velocity(pulled, 1, 100, 0.1)
    b.controls.bulk_q2 = 0.2
    b.controls.dt2ms = 2e-3
    return b


def _pulled_element_history(model, kind, end=1.2):
    """Time, pulled length, axial stress and eps_p of the rate model's element over 1.2 ms (the
    shell's mid-surface point, the beam's section mean)."""
    rec = []

    def sample(s, t):
        if kind == "solid":
            sig, ep = s.stress.numpy()[0, 0], s.eps_p.numpy()[0]
        elif kind == "shell":
            sig, ep = s.sh_stress.numpy()[0, 1], s.sh_eps_p.numpy()[1]  # the one shell's mid-surface point (row 1)
        else:
            sig, ep = s.bm_stress.numpy()[:, 0].mean(), s.bm_eps_p.numpy().mean()
        rec.append((t, float(s.x.numpy()[1 if kind != "solid" else 7, 0]), sig, ep))

    run_sampled(model, end, every=10, sample=sample)
    return (np.array(a) for a in zip(*rec))


@pytest.mark.parametrize("kind", ["solid", "shell", "beam"])
def test_cowper_symonds_raises_the_flow_stress_by_its_rate_factor(tmp_path, kind):
    """*MAT_PIECEWISE_LINEAR_PLASTICITY C, P (VP = 0): the yield stress is scaled by
    1 + (eps_dot / C)^(1/P), eps_dot the effective strain rate. A perfectly plastic element
    stretched at 0.1 mm/ms over its 1 mm length flows at the true rate 0.1 / L: its axial stress
    is 0.3 GPa x (1 + (0.1 / (L C))^(1/P)), about 2.2 x SIGY, within 1% once plastic (solid, plane
    stress shell and beam: each element family's own return); with C = 0 it stays at SIGY (1%); the
    same factor given as an LCSR curve (factor vs rate, 400 points) gives the same stress (1%).
    Through a deck (C and P, or LCSR, on card 2, read back)."""
    from warpcrash.io.keyword import read, write

    for c, lcsr in ((C_CS, False), (0.0, False), (C_CS, True)):
        write(_rate_model(kind, c, lcsr).finalize("cpu"), str(tmp_path / "cs.k"))
        model = read(str(tmp_path / "cs.k")).finalize("cpu")
        t, lx, sxx, ep = _pulled_element_history(model, kind)
        sel = (t > 0.7) & (ep > 0.01)
        assert sel.sum() > 20
        expected = 0.3 * (1.0 + (0.1 / (lx[sel] * c)) ** (1.0 / P_CS)) if c else 0.3
        assert np.max(np.abs(sxx[sel] / expected - 1.0)) < 0.01, (kind, c, sxx[sel][:3], np.atleast_1d(expected)[:3])


# a table's curves: sigma_y0 [GPa], slope [GPa]; 20% stronger from A to C, as a mild steel from about
# 50 /s to 500 /s
YIELD_A, YIELD_B, YIELD_C = (0.30, 1.0), (0.36, 1.2), (0.42, 1.4)
RATE_TABLES = {  # name: (values, curves, weight of the upper curve at rate r, the two curves about r)
    "linear": ([0.05, 0.2], [YIELD_A, YIELD_B], lambda r: (r - 0.05) / 0.15, (YIELD_A, YIELD_B)),
    "log": (list(np.log([0.05, 0.2, 0.5])), [YIELD_A, YIELD_B, YIELD_C], lambda r: np.log(r / 0.05) / np.log(4.0),
            (YIELD_A, YIELD_B)),
    "below": ([0.2, 0.5], [YIELD_B, YIELD_C], lambda r: 0.0 * r, (YIELD_B, YIELD_C)),
}


@pytest.mark.parametrize("kind", ["solid", "shell", "beam"])
def test_rate_table_interpolates_the_yield_curves_at_the_strain_rate(tmp_path, kind):
    """*MAT_PIECEWISE_LINEAR_PLASTICITY LCSS as a *DEFINE_TABLE: a yield curve per strain rate; the
    yield stress at rate r lies between the curves of the rates about r, linear in r ("linear":
    rates 0.05 and 0.2 /ms), or linear in ln r when the table's values are ln rates (LS-DYNA: the
    first value negative; "log": ln 0.05, ln 0.2, ln 0.5); below the first rate the first curve
    alone, no extrapolation ("below": rates 0.2 and 0.5 /ms, an extrapolation would give 6% less).
    The element of the rate test flows at r = 0.1 / L (0.093-0.097 /ms): its axial stress is
    (1 - w) A(eps_p) + w B(eps_p) for its own eps_p, within 1% (as the Cowper-Symonds test; 1e-4
    measured), in each element family; the lower curve alone would be 6-9% off. With VP = 0 the
    yield stress follows each cycle's rate: a table ten times steeper (100% over 0.05-0.2 /ms) made
    the solid's stress oscillate up to 10% under the interpolation, the rate feeding back on itself
    (why LS-DYNA offers VP = 1), so this table is a mild steel's, 20% from A to C.
    Through a deck (*DEFINE_TABLE followed by its *DEFINE_CURVE blocks, written and read back)."""
    from warpcrash.io.keyword import read, write

    for name, (values, lines, weight, (lo, hi)) in RATE_TABLES.items():
        write(_rate_model(kind, table=(values, lines)).finalize("cpu"), str(tmp_path / "tab.k"))
        text = open(tmp_path / "tab.k").read()
        assert text.count("*DEFINE_TABLE") == 1
        model = read(str(tmp_path / "tab.k")).finalize("cpu")
        t, lx, sxx, ep = _pulled_element_history(model, kind)
        sel = (t > 0.7) & (ep > 0.01)
        assert sel.sum() > 20
        w = weight(0.1 / lx[sel])
        assert np.all((w >= 0.0) & (w < 1.0))
        expected = (1.0 - w) * (lo[0] + lo[1] * ep[sel]) + w * (hi[0] + hi[1] * ep[sel])
        assert np.max(np.abs(sxx[sel] / expected - 1.0)) < 0.01, (kind, name, sxx[sel][:3], expected[:3])


def test_rate_table_deck_errors(tmp_path):
    """*DEFINE_TABLE input errors name the table: fewer *DEFINE_CURVE blocks than values before
    the next keyword, decreasing values, and a table where only a curve can serve (a spring)."""
    from warpcrash.io.keyword import read

    head = "*KEYWORD\n*DEFINE_TABLE\n$ tbid\n       30\n{}*DEFINE_CURVE\n      20\n0.0,0.3\n1.0,1.3\n"
    p = tmp_path / "t.k"
    p.write_text(head.format("              0.05\n               0.2\n") + "*NODE\n1,0,0,0\n*END\n")
    with pytest.raises(wc.InputError, match=r"DEFINE_TABLE 30: 2 values need as many \*DEFINE_CURVE blocks.*1 came before \*NODE"):
        read(str(p))
    p.write_text(head.format("               0.2\n              0.05\n") + "*DEFINE_CURVE\n21\n0,0.6\n1,2.6\n*END\n")
    with pytest.raises(wc.InputError, match=r"t.k:4: \*DEFINE_TABLE: \*DEFINE_TABLE 30: values must be finite and increase"):
        read(str(p))
    b = wc.ModelBuilder()
    b.add_curve(20, [0.0, 1.0], [0.3, 1.3])
    b.add_table(30, [0.1], [20])
    b.add_material_spring_nonlinear_elastic(5, 30)
    b.add_nodes([1, 2], [(0, 0, 0), (1, 0, 0)])
    b.add_section_discrete(5)
    b.add_part(5, 5, 5)
    b.add_discrete(1, 5, 1, 2)
    with pytest.raises(wc.InputError, match="SPRING_NONLINEAR_ELASTIC 5: curve 30 is a \\*DEFINE_TABLE; only"):
        b.finalize("cpu")
    with pytest.raises(wc.InputError, match="DEFINE_TABLE 31: needs one curve per value"):
        b.add_table(31, [0.1, 0.2], [20])


KIN_ETAN = 2.0  # [GPa]: E_p = E Et / (E - Et) = 2.02 GPa


@pytest.mark.parametrize("kind", ["solid", "shell", "beam"])
def test_plastic_kinematic_reverse_yield_shows_the_bauschinger_effect(tmp_path, kind):
    """*MAT_PLASTIC_KINEMATIC (003) BETA: one element pulled at 0.1 mm/ms to about 4% plastic
    strain, then pushed back. Uniaxial combined linear hardening (Prager-Ziegler with isotropic
    part BETA E_p) gives, in tension sigma = SIGY + E_p eps_p, and in the reverse flow after
    eps_p,max: sigma = (1 - BETA) E_p (2 eps_p,max - eps_p) - SIGY - BETA E_p eps_p, eps_p the
    accumulated effective plastic strain; BETA = 0 reverses yield at sigma_max - 2 SIGY (the
    Bauschinger effect), BETA = 1 at -sigma_max. Each within 1% of SIGY (float32, the
    mass-scaled element's dynamics as in the rate test), in each element family, through a deck."""
    from warpcrash.io.keyword import read, write

    ep_hat = E * KIN_ETAN / (E - KIN_ETAN)
    motion = ([0.0, 0.05, 0.45, 0.55, 2.0], [0.0, 1.0, 1.0, -1.0, -1.0])  # out, back through zero
    for beta in (0.0, 0.5, 1.0):
        write(_rate_model(kind, beta=beta, motion=motion).finalize("cpu"), str(tmp_path / "kin.k"))
        assert ("*MAT_PLASTIC_KINEMATIC" in open(tmp_path / "kin.k").read()) == (beta < 1.0)
        model = read(str(tmp_path / "kin.k")).finalize("cpu")
        t, lx, sxx, ep = _pulled_element_history(model, kind, end=1.1)
        i_max = int(np.argmax(lx))
        ep_max = ep[i_max]
        fwd = (t < t[i_max]) & (ep > 0.005)
        rev = (t > t[i_max]) & (ep > ep_max + 0.005)
        assert fwd.sum() > 10 and rev.sum() > 10 and 0.02 < ep_max < 0.06, (kind, beta, ep_max)
        assert np.max(np.abs(sxx[fwd] - (0.3 + ep_hat * ep[fwd]))) < 0.003, (kind, beta)
        ref = (1.0 - beta) * ep_hat * (2.0 * ep_max - ep[rev]) - 0.3 - beta * ep_hat * ep[rev]
        assert np.max(np.abs(sxx[rev] - ref)) < 0.003, (kind, beta, sxx[rev][:3], ref[:3])
