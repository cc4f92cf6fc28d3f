"""The generic N2A/N3D truck's parameter set (seed fig. 23): defaults, ranges, checks, derived values."""
import numpy as np
import pytest

import warpcrash as wc

from warpcrash.vehicles.n2a_n3d import PARAMETERS, TruckParameters


def test_defaults_are_the_seed_values():
    p = TruckParameters()
    seed = dict(VELKMH=48, VEHL=8500, WHBASE=5090, WHTRCK=1980, WHODIA=910, CGRCLR=720, RBMPZPOS=425, CRGXPOS=2000,
                CRGYPOS=0, CRGXSIZ=1500, CRGYSIZ=1500, CRGZSIZ=1000, FCDIMO=0, FADIMO=0, CABADMAS=300, CARGMASS=4790,
                ENGMAS=750, GBXMASS=106, BOX1MASS=300, BOX2MASS=100, BOX3MASS=100, BOX4MASS=30, BOX5MASS=50,
                FRAMFIT=1.0, FRCMSN=100, FRCMSS=70, FRBMPSN=60, FRBMPSS=30, CABATEPS=0.5, FTSPRING=1000, FTDAMP=8e5,
                FSPTB=0.2, FSPRING=0.12, FSPUPB=70, FSPLOB=80, FDAMP=1.5, RSPRING=0.030, RSPUPB=100, RSPLOB=100, RDAMP=7.0)
    assert set(seed) == {q.name for q in PARAMETERS}
    for k, v in seed.items():
        assert p[k] == v, k


def test_out_of_range_and_absurd_setups_are_refused_by_name():
    with pytest.raises(wc.InputError, match=r"WHBASE = 7000 mm outside its range \[3480, 6700\]"):
        TruckParameters(WHBASE=7000)
    with pytest.raises(wc.InputError, match=r"FRAMFIT = 1.5"):
        TruckParameters(FRAMFIT=1.5)
    with pytest.raises(wc.InputError, match=r"cargo length CRGXSIZ = 8000 mm exceeds the flatbed"):
        TruckParameters(CRGXSIZ=8000)
    with pytest.raises(wc.InputError, match=r"WHBASE = 6500 mm is not shorter than the vehicle length VEHL = 6200"):
        TruckParameters(VEHL=6200, WHBASE=6500)
    with pytest.raises(wc.InputError, match=r"unknown parameter 'WHEELS'"):
        TruckParameters(WHEELS=6)
    with pytest.raises(wc.InputError, match=r"ENGMAS = -5 kg must be >= 0"):
        TruckParameters(ENGMAS=-5)


def test_derived_parameters():
    """TRVEL = VELKMH / 3.6 mm/ms, ANGVEL = TRVEL / (WHODIA / 2) (rolling wheels); frame A and C from
    the wheelbase when 0 (ends of the ranges at the ends of the wheelbase range), B = 71 mm; FRAMFIT 0
    gives 56% stiffness and 55% yield."""
    d = TruckParameters(VELKMH=100.0).derived()
    assert abs(d["TRVEL"] - 27.7778) < 1e-4 and abs(d["ANGVEL"] - 27.7778 / 455.0) < 1e-6
    assert d["FBDIM"] == 71.0
    lo = TruckParameters(WHBASE=3480.0, VEHL=6500.0, CRGXPOS=1000.0).derived()
    hi = TruckParameters(WHBASE=6700.0, VEHL=10800.0).derived()
    assert (lo["FADIM"], lo["FCDIM"], hi["FADIM"], hi["FCDIM"]) == (170.0, 4.0, 270.0, 8.0)
    assert TruckParameters(FADIMO=200.0).derived()["FADIM"] == 200.0
    d0 = TruckParameters(FRAMFIT=0.0).derived()
    assert abs(d0["FRAME_E_FACTOR"] - 0.5625) < 1e-12 and abs(d0["FRAME_YIELD_FACTOR"] - 0.55) < 1e-12


def test_parameter_deck_reads_back(tmp_path):
    """The parameters written as the seed's Parameters.k (*PARAMETER, R-typed) read back through
    the keyword reader to the same values."""
    p = TruckParameters(VELKMH=100.0, WHBASE=4200.0)
    (tmp_path / "Parameters.k").write_text(p.parameter_deck())
    from warpcrash.io.keyword import DeckReader

    r = DeckReader()
    r.read(str(tmp_path / "Parameters.k"))
    for q in PARAMETERS:
        assert np.isclose(r.globals[q.name.lower()], p[q.name]), q.name
