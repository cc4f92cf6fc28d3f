"""Result files, the CLI on the default scenario, per-part sums, and no recompilation."""
import json
import os
import subprocess
import sys

import warp as wp

import warpcrash as wc
from warpcrash.io.results import read_csv
from warpcrash.mesh import add_hex_block

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def two_part_model(device, n=2):
    """Two elastic blocks (parts 10 and 20) colliding, with a spring, a mass and a wall."""
    b = wc.ModelBuilder()
    b.add_material_elastic(1, 7.85e-6, 210.0, 0.3)
    b.add_material_elastic(2, 2.7e-6, 70.0, 0.33)
    b.add_section_solid(1)
    b.add_part(10, 1, 1, title="steel")
    b.add_part(20, 1, 2, title="alu")
    n1, x1, g1 = add_hex_block(b, 10, n, n, n, (10.0, 10.0, 10.0), origin=(0.0, 0.0, 0.0))
    n2, x2, g2 = add_hex_block(b, 20, n, n, n, (10.0, 10.0, 10.0), origin=(0.0, 0.0, 10.5), first_node=1001, first_element=1001)
    b.set_initial_velocity(list(n2), (0.0, 0.0, -5.0))
    b.add_rigid_wall(3, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), nodes=list(n1))
    b.add_rigid_wall(4, (0.0, 0.0, 10.2), (0.0, 0.0, 1.0), nodes=list(n2))
    b.add_history_nodes([n1[0], n2[-1]])
    b.controls.end_time = 0.05
    return b


def test_result_files_and_headers(tmp_path, device):
    model = two_part_model(device).finalize(device)
    res = wc.simulate(model, str(tmp_path))
    names, g = read_csv(str(tmp_path / "glstat.csv"))
    assert names == ["time", "dt", "kinetic", "internal", "hourglass", "damping", "sliding", "external_work", "eroded",
                     "total", "energy_ratio", "added_mass", "cycle"]
    header = (tmp_path / "glstat.csv").read_text().splitlines()[0]
    assert "time[ms]" in header and "kinetic[J]" in header
    # a frame every end_time/100 (default), or every cycle when dt is longer than that
    assert len(g) >= min(100, res.summary["cycles"])
    # matsum per part sums to glstat
    mn, ms = read_csv(str(tmp_path / "matsum.csv"))
    last = ms[ms[:, 0] == ms[-1, 0]]
    assert set(last[:, 1].astype(int)) == {10, 20}
    assert abs(last[:, 2].sum() - g[-1, names.index("internal")]) < 1e-9 + 1e-6 * abs(g[-1, 3])
    assert abs(last[:, 3].sum() - g[-1, names.index("kinetic")]) < 1e-9 + 1e-6 * abs(g[-1, 2])
    # nodout: the two history nodes every frame
    nn, nd = read_csv(str(tmp_path / "nodout.csv"))
    assert set(nd[:, 1].astype(int)) == {1, 1027}  # second block ids 1001..1027
    # rwforc: both walls
    rn, rw = read_csv(str(tmp_path / "rwforc.csv"))
    assert set(rw[:, 1].astype(int)) == {3, 4}
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["nodes"] == 54 and summary["solids"] == 16 and summary["termination"] == "normal"
    assert abs(summary["total_mass"] - (7.85e-6 + 2.7e-6) * 1000.0) < 1e-9
    assert summary["cycles"] == res.summary["cycles"] > 0


def test_part_kinetic_energy_split(device):
    """matsum kinetic energy: the moving block's own 1/2 m v^2 before impact, the other 0."""
    model = two_part_model(device).finalize(device)
    from warpcrash.io.results import energy_snapshot

    s = model.state()
    wc.ExplicitSolver(model).advance(s, 3)
    snap = energy_snapshot(model, s)
    assert snap.part_kinetic[0] < 1e-12
    assert abs(snap.part_kinetic[1] / (0.5 * 2.7e-6 * 1000.0 * 25.0) - 1.0) < 1e-6


def test_cli_runs_default_scenario(tmp_path):
    out = tmp_path / "bar"
    r = subprocess.run([sys.executable, "-m", "warpcrash.cli", "run", "scenarios/bar_impact.py", "--end-time", "0.02",
                        "--out", str(out)], capture_output=True, text=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": os.pathsep.join([ROOT, os.environ.get("PYTHONPATH", "")])})
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert abs(summary["simulated_time"] - 0.02) < 1e-3
    for f in ("glstat.csv", "matsum.csv", "nodout.csv", "rwforc.csv"):
        assert (out / f).stat().st_size > 0
    r = subprocess.run([sys.executable, "-m", "warpcrash.cli", "--help"], capture_output=True, text=True, cwd=ROOT,
                       env={**os.environ, "PYTHONPATH": os.pathsep.join([ROOT, os.environ.get("PYTHONPATH", "")])})
    assert r.returncode == 0 and "run" in r.stdout


def test_no_recompilation_after_warmup(tmp_path, device):
    """Models of other sizes, materials and element mixes reuse the compiled kernels: no new
    module binaries appear in the kernel cache. The warm-up model has every element family the
    second one has (hex and a discrete spring): a family's module compiles once, at its first run,
    so with an empty cache a family first seen in the second model would compile there."""
    w = two_part_model(device)
    w.add_section_discrete(2)
    w.add_material_spring_elastic(4, 1.0)
    w.add_part(40, 2, 4)
    w.add_discrete(9001, 40, 1, 1001)
    wc.simulate(w.finalize(device), str(tmp_path / "a"))
    cache = wp.config.kernel_cache_dir

    def entries():
        return set(os.listdir(cache))

    before = entries()
    b = two_part_model(device, n=3)
    b.add_curve(9, [0.0, 1.0], [0.3, 0.5])
    b.add_material_piecewise_linear_plasticity(3, 7.85e-6, 210.0, 0.3, lcss=9)
    b.add_part(30, 1, 3)
    add_hex_block(b, 30, 1, 1, 1, (1.0, 1.0, 1.0), origin=(50.0, 0.0, 0.0), first_node=5001, first_element=5001)
    b.add_section_discrete(2)
    b.add_material_spring_elastic(4, 1.0)
    b.add_part(40, 2, 4)
    b.add_discrete(9001, 40, 5001, 5002)
    b.set_gravity(0.0, 0.0, -9.81e-3)
    wc.simulate(b.finalize(device), str(tmp_path / "b"))
    assert entries() == before


def test_cli_mass_report(tmp_path, capsys):
    """`warpcrash mass DECK --axles XF XR` prints the masses, centre of gravity and axle loads."""
    from warpcrash.cli import main
    from warpcrash.io.keyword import write

    b = wc.ModelBuilder()
    b.add_node(1, 0.0, 0.0, 0.0)
    b.add_node(2, -1000.0, 0.0, 0.0)
    b.add_mass(1, 1, 300.0)
    b.add_mass(2, 2, 100.0)
    b.controls.dt_max = 1e-3
    write(b, str(tmp_path / "m.k"))
    assert main(["mass", str(tmp_path / "m.k"), "--axles", "0", "-1000"]) == 0
    text = capsys.readouterr().out
    assert "total mass 400.0000 kg" in text and "centre of gravity (-250.00" in text
    assert "front 2.943 kN, rear 0.981 kN" in text  # 400 kg g split 3:1


def test_cli_export_writes_a_deck_that_reads_back(tmp_path, capsys):
    """``warpcrash export``: a scenario written as one deck and as the seed's include files
    (Main.k -> Vehicle_Main.k, Road_Main.k, ...) reads back with the same elements and mass (1e-9:
    the same numbers written in 17 digits)."""
    from warpcrash.cli import main
    from warpcrash.io.keyword import read
    from warpcrash.io.mass_report import mass_report

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    scen = os.path.join(root, "scenarios", "bar_impact.py")
    assert main(["export", scen, str(tmp_path / "bar.k")]) == 0
    assert main(["export", scen, str(tmp_path / "deck")]) == 0
    printed = capsys.readouterr().out.split()
    assert str(tmp_path / "deck" / "Main.k") in printed and str(tmp_path / "deck" / "Road_Main.k") in printed
    ref = read(str(tmp_path / "bar.k")).finalize("cpu")
    split = read(str(tmp_path / "deck" / "Main.k")).finalize("cpu")
    assert split.hex_count == ref.hex_count > 0 and split.shell_count == ref.shell_count
    assert abs(mass_report(split)["total"] - mass_report(ref)["total"]) <= 1e-9 * mass_report(ref)["total"]
    assert len(split.wall_ids) == len(ref.wall_ids) == 1
    assert main(["export", os.path.join(root, "scenarios", "missing.py"), str(tmp_path / "x.k")]) == 2
