"""Mass report (d3hsp-like): masses, centre of gravity and axle loads against hand sums."""
import numpy as np

import warpcrash as wc
from test_rigid import rigid_box
from warpcrash.io.mass_report import format_mass_report, mass_report
from warpcrash.mesh import add_hex_block


def test_mass_report_sums_parts_bodies_and_points():
    """A steel block (part 1), a rigid box set to 750 kg (part 2) and a 5 kg point mass: total,
    centre of gravity and the static loads on two 'axles' at x = 0 and x = -1000 equal the hand
    computation (1e-7: densities are float32 on the device; loads sum to M g)."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    b.add_section_solid(1)
    b.add_part(1, 1, 1, title="block")
    add_hex_block(b, 1, 2, 2, 2, (100.0, 100.0, 100.0), origin=(0.0, 0.0, 0.0))
    rigid_box(b, 2, 2, (1, 1, 1), (200.0, 100.0, 100.0), (-1200.0, 0.0, 0.0), first_node=100, first_elem=100)
    b.set_rigid_part_mass(2, 750.0)
    b.add_node(500, -500.0, 0.0, 300.0)
    b.add_mass(500, 500, 5.0)
    m = b.finalize("cpu")
    rep = mass_report(m, axles_x=(0.0, -1000.0))
    m1 = 7.85e-6 * 1e6
    M = m1 + 750.0 + 5.0
    cg = (m1 * np.array([50.0, 50.0, 50.0]) + 750.0 * np.array([-1100.0, 50.0, 50.0]) + 5.0 * np.array([-500.0, 0.0, 300.0])) / M
    assert abs(rep["total"] - M) < 1e-7 * M
    assert np.allclose(rep["cg"], cg, rtol=1e-7)
    assert abs(rep["parts"][1] - m1) < 1e-7 * m1 and rep["bodies"][0]["mass"] == 750.0
    W = M * 9.81e-3
    rear = W * (cg[0] - 0.0) / (-1000.0)
    assert np.isclose(rep["axle_loads"]["rear"], rear) and np.isclose(rep["axle_loads"]["front"] + rear, W)
    text = format_mass_report(rep, {1: "block"})
    assert "total mass" in text and "block" in text
