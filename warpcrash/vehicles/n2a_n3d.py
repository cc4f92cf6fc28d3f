"""Main parameters of the JRC generic vehicle N2A & N3D (seed report, fig. 23 "Parameters.k" and
section 3.11), their units, defaults and ranges, the checks an analyst expects before a run, and
the derived parameters of the seed (velocities, frame section, frame material, box positions).

The ranges are the report's (IWA 14 limits for dimensions, brochure data for wheelbase, wheel and
frame section); groups without a stated range (mass, crash-related stiffness, turning, suspension)
only have to be positive. The vehicle model itself (mesh, parts, connections) is built elsewhere
from these values.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import InputError
from ..materials import frame_fitness_scaling


@dataclass(frozen=True)
class Parameter:
    name: str
    group: str
    unit: str
    default: float
    lo: float | None
    hi: float | None
    doc: str


_P = Parameter
PARAMETERS: tuple[Parameter, ...] = (
    _P("VELKMH", "velocity", "km/h", 48.0, 0.0, None, "initial velocity (tested: 16, 48, 100 km/h)"),
    _P("VEHL", "dimensions", "mm", 8500.0, 6090.0, 10800.0, "vehicle length"),
    _P("WHBASE", "dimensions", "mm", 5090.0, 3480.0, 6700.0, "wheelbase"),
    _P("WHTRCK", "dimensions", "mm", 1980.0, None, None, "wheel track"),
    _P("WHODIA", "dimensions", "mm", 910.0, 752.0, 1075.0, "wheel outer diameter"),
    _P("CGRCLR", "dimensions", "mm", 720.0, 420.0, 1070.0, "frame - ground clearance"),
    _P("RBMPZPOS", "dimensions", "mm", 425.0, 350.0, 550.0, "rear bumper height"),
    _P("CRGXPOS", "dimensions", "mm", 2000.0, 375.0, 4390.0, "cargo centre X on the flatbed"),
    _P("CRGYPOS", "dimensions", "mm", 0.0, -775.0, 775.0, "cargo centre Y on the flatbed"),
    _P("CRGXSIZ", "dimensions", "mm", 1500.0, 750.0, 8780.0, "cargo length (X)"),
    _P("CRGYSIZ", "dimensions", "mm", 1500.0, 750.0, 1500.0, "cargo width (Y)"),
    _P("CRGZSIZ", "dimensions", "mm", 1000.0, None, None, "cargo height (Z)"),
    _P("FCDIMO", "dimensions", "mm", 0.0, 4.0, 8.0, "frame profile thickness C (0: from the wheelbase)"),
    _P("FADIMO", "dimensions", "mm", 0.0, 170.0, 270.0, "frame profile height A (0: from the wheelbase)"),
    _P("CABADMAS", "mass", "kg", 300.0, 0.0, None, "cab additional mass"),
    _P("CARGMASS", "mass", "kg", 4790.0, 0.0, None, "cargo mass"),
    _P("ENGMAS", "mass", "kg", 750.0, 0.0, None, "engine mass"),
    _P("GBXMASS", "mass", "kg", 106.0, 0.0, None, "gearbox mass"),
    _P("BOX1MASS", "mass", "kg", 300.0, 0.0, None, "generic box 1 mass"),
    _P("BOX2MASS", "mass", "kg", 100.0, 0.0, None, "generic box 2 mass"),
    _P("BOX3MASS", "mass", "kg", 100.0, 0.0, None, "generic box 3 mass"),
    _P("BOX4MASS", "mass", "kg", 30.0, 0.0, None, "generic box 4 mass"),
    _P("BOX5MASS", "mass", "kg", 50.0, 0.0, None, "generic box 5 mass"),
    _P("FRAMFIT", "crash-related stiffness", "-", 1.0, 0.0, 1.0, "frame fitness (1 good, 0 poor)"),
    _P("FRCMSN", "crash-related stiffness", "kN", 100.0, 0.0, None, "front crossmember spotwelds, normal failure force"),
    _P("FRCMSS", "crash-related stiffness", "kN", 70.0, 0.0, None, "front crossmember spotwelds, shear failure force"),
    _P("FRBMPSN", "crash-related stiffness", "kN", 60.0, 0.0, None, "front bumper bar spotwelds, normal failure force"),
    _P("FRBMPSS", "crash-related stiffness", "kN", 30.0, 0.0, None, "front bumper bar spotwelds, shear failure force"),
    _P("CABATEPS", "crash-related stiffness", "-", 0.5, 0.0, None, "cab rear mounts, failure plastic strain"),
    _P("FTSPRING", "turning", "kN mm/rad", 1000.0, 0.0, None, "steering torsion spring"),
    _P("FTDAMP", "turning", "kN mm ms/rad", 8.0e5, 0.0, None, "steering torsion damper"),
    _P("FSPTB", "turning", "rad", 0.2, 0.0, None, "steering turn bound"),
    _P("FSPRING", "suspension", "kN/mm", 0.12, 0.0, None, "front spring stiffness"),
    _P("FSPUPB", "suspension", "mm", 70.0, 0.0, None, "front stopper, upper bound"),
    _P("FSPLOB", "suspension", "mm", 80.0, 0.0, None, "front stopper, lower bound"),
    _P("FDAMP", "suspension", "kN ms/mm", 1.5, 0.0, None, "front damper"),
    _P("RSPRING", "suspension", "kN/mm", 0.030, 0.0, None, "rear spring stiffness"),
    _P("RSPUPB", "suspension", "mm", 100.0, 0.0, None, "rear stopper, upper bound"),
    _P("RSPLOB", "suspension", "mm", 100.0, 0.0, None, "rear stopper, lower bound"),
    _P("RDAMP", "suspension", "kN ms/mm", 7.0, 0.0, None, "rear damper"),
)
BY_NAME = {p.name: p for p in PARAMETERS}
GROUPS = tuple(dict.fromkeys(p.group for p in PARAMETERS))

FRAME_B = 71.0  # frame flange B [mm], fixed (seed 3.11)
# Frame section trends with the wheelbase (seed fig. 27-28, brochure data): the figures are not
# given as numbers in the report; these straight lines span the stated ranges over the wheelbase
# range (an estimate until the curves are digitised).
WB_RANGE = (3480.0, 6700.0)
C_RANGE = (4.0, 8.0)
A_RANGE = (170.0, 270.0)


def _trend(wb: float, rng) -> float:
    s = (wb - WB_RANGE[0]) / (WB_RANGE[1] - WB_RANGE[0])
    return rng[0] + min(max(s, 0.0), 1.0) * (rng[1] - rng[0])


class TruckParameters(dict):
    """Main parameters by keyword name (defaults for those not given); ``check()`` refuses
    out-of-range values and absurd combinations with messages naming the parameters."""

    def __init__(self, values: dict | None = None, **kw):
        super().__init__({p.name: p.default for p in PARAMETERS})
        for k, v in {**(values or {}), **kw}.items():
            key = k.upper()
            if key not in BY_NAME:
                raise InputError(f"Parameters.k: unknown parameter {k!r} (known: {', '.join(BY_NAME)})")
            self[key] = float(v)
        self.check()

    def check(self) -> None:
        errs = []
        for p in PARAMETERS:
            v = self[p.name]
            if p.name in ("FCDIMO", "FADIMO") and v == 0.0:
                continue  # 0: derived from the wheelbase
            if p.lo is not None and v < p.lo or p.hi is not None and v > p.hi:
                errs.append(f"{p.name} = {v:g} {p.unit} outside its range [{p.lo:g}, {p.hi:g}]"
                            if p.hi is not None else f"{p.name} = {v:g} {p.unit} must be >= {p.lo:g}")
            if p.lo is None and v <= 0.0:
                errs.append(f"{p.name} = {v:g} {p.unit} must be > 0")
        if self["WHBASE"] >= self["VEHL"]:
            errs.append(f"WHBASE = {self['WHBASE']:g} mm is not shorter than the vehicle length VEHL = {self['VEHL']:g} mm")
        flat = self.flatbed_length()
        if self["CRGXSIZ"] > flat:
            errs.append(f"cargo length CRGXSIZ = {self['CRGXSIZ']:g} mm exceeds the flatbed ({flat:g} mm from VEHL, WHBASE)")
        half = 0.5 * self["CRGXSIZ"]
        if self["CRGXPOS"] - half < 0.0 or self["CRGXPOS"] + half > flat:
            errs.append(f"cargo CRGXPOS = {self['CRGXPOS']:g} mm with CRGXSIZ = {self['CRGXSIZ']:g} mm sticks out of "
                        f"the flatbed (0 .. {flat:g} mm)")
        if abs(self["CRGYPOS"]) + 0.5 * self["CRGYSIZ"] > 0.5 * FLATBED_WIDTH:
            errs.append(f"cargo CRGYPOS = {self['CRGYPOS']:g} mm with CRGYSIZ = {self['CRGYSIZ']:g} mm sticks out "
                        f"sideways (flatbed {FLATBED_WIDTH:g} mm wide)")
        if errs:
            raise InputError("Parameters.k: " + "; ".join(errs))

    def flatbed_length(self) -> float:
        """Flatbed length [mm]: the vehicle behind the cab (seed: the cab and its front overhang stay
        fixed, the rest stretches with VEHL)."""
        return self["VEHL"] - CAB_LENGTH

    def derived(self) -> dict:
        """The seed's derived parameters: TRVEL [mm/ms], ANGVEL [rad/ms] (wheels rolling),
        frame section A, B, C [mm], frame material factors (E, yield) from FRAMFIT."""
        trvel = self["VELKMH"] / 3.6
        e_f, y_f = frame_fitness_scaling(self["FRAMFIT"])
        return dict(
            TRVEL=trvel,
            ANGVEL=trvel / (0.5 * self["WHODIA"]),
            FADIM=self["FADIMO"] or _trend(self["WHBASE"], A_RANGE),
            FBDIM=FRAME_B,
            FCDIM=self["FCDIMO"] or _trend(self["WHBASE"], C_RANGE),
            FRAME_E_FACTOR=e_f,
            FRAME_YIELD_FACTOR=y_f,
        )

    def groups(self) -> dict:
        return {g: {p.name: self[p.name] for p in PARAMETERS if p.group == g} for g in GROUPS}

    def parameter_deck(self) -> str:
        """The main parameters as an LS-DYNA *PARAMETER block (the seed's Parameters.k layout: one
        R-typed value per line, grouped, with unit and range comments)."""
        out = ["*KEYWORD\n", "*PARAMETER\n"]
        for g in GROUPS:
            out.append(f"$ {g.upper()}\n")
            for p in PARAMETERS:
                if p.group == g:
                    rng = f" ({p.lo:g}, {p.hi:g})" if p.hi is not None else ""
                    out.append(f"$ {p.doc} [{p.unit}]{rng}\n")
                    out.append(f"R {p.name:<8}{self[p.name]:>10.6g}\n")
        out.append("*END\n")
        return "".join(out)


CAB_LENGTH = 2100.0  # cab and front overhang, fixed part of the model [mm] (seed fig. 30: area 1)
FLATBED_WIDTH = 2450.0  # flatbed width [mm] (IWA 14 N3D envelope)
