"""Flight cases: a rotor, a flight condition, controls, blade overrides and an optional gust.

A case file is TOML (keys in ``docs/data.md``):

```toml
rotor = "../rotor_4blade.toml"      # path relative to this file
fuselage = "../fuselage_truss_placed.toml" # optional: the airframe of `symrotor vibration`
[flight]
mu = 0.15                           # advance ratio V cos(alpha_s) / (Omega R)
shaft_angle_deg = 3.0               # nose down positive
[controls]
theta0_deg = 10.8
theta1c_deg = 0.85
theta1s_deg = -4.17
[inflow]
model = "momentum"                  # or "fixed", with lambda = ...
[[overrides]]                       # blade overrides, as in rotor files
blade = 1
scale = { lift_slope = 1.025 }
[gust]
direction = "vertical"              # or "horizontal" (head-on)
amplitude = 1.0                     # V_g, m/s
onset = 100.0                       # s
length = 112.5                      # m (the paper: 25 R)
[solver]
harmonics = 12                      # per blade, time-spectral
```
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, replace
from pathlib import Path

import casadi as ca
import numpy as np

from .errors import InputError
from .gust import DIRECTIONS, Gust, flight_speed
from .inflow import INFLOW_MODELS
from .rotordata import RotorData, parse_rotor
from .targets import ATTITUDES, CONTROL_NAMES, OBJECTIVES, THRUST_KINDS, TrimSpec
from .validation import Field, check_table, check_tables, check_value, load_toml

FLIGHT_FIELDS = {
    "mu": Field(float, "", 0.0, 0.5),
    "shaft_angle_deg": Field(float, "deg", -15.0, 15.0),
}
CONTROL_FIELDS = {
    "theta0_deg": Field(float, "deg", -10.0, 30.0),
    "theta1c_deg": Field(float, "deg", -20.0, 20.0),
    "theta1s_deg": Field(float, "deg", -20.0, 20.0),
}
INFLOW_FIELDS = {
    "model": Field(str, "", choices=INFLOW_MODELS),
    "lambda": Field(float, "", -0.2, 0.3, required=False),
}
GUST_FIELDS = {
    "direction": Field(str, "", choices=DIRECTIONS),
    "amplitude": Field(float, "m/s", 0.0, 50.0, low_open=True),
    "onset": Field(float, "s", 0.0, 1e5),
    "length": Field(float, "m", 0.1, 1e5),
}
#: Most harmonics of the time-spectral periodic solution.
MAX_HARMONICS = 40


def harmonics_field(n_blades: int, required: bool = False) -> Field:
    """H of the periodic solution, the one range of a case file's ``[solver] harmonics``, of
    ``--harmonics`` and of a saved state: at least 2N + 1, so that every hub-load harmonic
    reported (0 .. 2N + 1, whose N/rev needs the blades' N - 1 .. N + 1) is complete."""
    return Field(int, "", 2 * n_blades + 1, MAX_HARMONICS, required=required)


def solver_fields(n_blades: int) -> dict:
    """The ``[solver]`` table of a case on a rotor of ``n_blades`` blades."""
    return {"harmonics": harmonics_field(n_blades),
            "tolerance": Field(float, "", 1e-14, 1e-3, required=False, default=1e-10)}


TRIM_FIELDS = {
    "thrust": Field(str, "", choices=THRUST_KINDS, required=False, default="none"),
    "gross_mass_kg": Field(float, "kg", 0.0, 20000.0, low_open=True, required=False),
    "thrust_N": Field(float, "N", 0.0, 2e5, low_open=True, required=False),
    "CT": Field(float, "", 0.0, 0.05, low_open=True, required=False),
    "attitude": Field(str, "", choices=ATTITUDES, required=False, default="none"),
    "Mx_Nm": Field(float, "N m", -1e7, 1e7, required=False, default=0.0),
    "My_Nm": Field(float, "N m", -1e7, 1e7, required=False, default=0.0),
    "flat_plate_area_m2": Field(float, "m^2", 0.0, 20.0, low_open=True, required=False),
    "objective": Field(str, "", choices=OBJECTIVES, required=False, default="least_control"),
}
TRIM_VALUE_KEY = {"gross_mass": "gross_mass_kg", "thrust": "thrust_N", "CT": "CT"}
TOP_LEVEL = ("rotor", "fuselage", "flight", "controls", "inflow", "overrides", "gust", "solver", "trim", "design")


def swashplate_pitch(theta0, theta1c, theta1s, psi, spin: float = 1.0) -> tuple:
    """Pitch ``theta = theta0 + theta1c cos(psi) + theta1s sin(psi)`` and its first two rates per tau.

    Parameters
    ----------
    theta0, theta1c, theta1s : float or casadi expression
        Controls, rad.
    psi : float, numpy.ndarray or casadi expression
        Azimuths, rad.
    spin : float
        Rotor speed over ``Omega_ref`` (``d/dtau = spin d/dpsi``).

    Returns
    -------
    tuple
        ``(theta, dtheta/dtau, d2theta/dtau2)``, each shaped like ``psi`` times the controls.
    """
    symbolic = isinstance(psi, (ca.SX, ca.MX))
    c, s = (ca.cos(psi), ca.sin(psi)) if symbolic else (np.cos(psi), np.sin(psi))
    return (theta0 + theta1c * c + theta1s * s,
            spin * (-theta1c * s + theta1s * c),
            -spin**2 * (theta1c * c + theta1s * s))


def pitch_jacobian(psi: float, spin: float = 1.0) -> np.ndarray:
    """``d(theta, theta', theta'')/d(theta0, theta1c, theta1s)`` at one azimuth, (3, 3).

    The pitch law is linear in the controls, so its columns are the law at unit controls.
    """
    return np.array([swashplate_pitch(*unit, psi, spin) for unit in np.eye(3)]).T


@dataclass(frozen=True)
class Controls:
    """Swash-plate pitch ``theta0 + theta1c cos(psi) + theta1s sin(psi)``, rad (:func:`swashplate_pitch`)."""

    theta0: float
    theta1c: float
    theta1s: float

    def pitch(self, psi, spin: float = 1.0):
        """``[theta, dtheta/dtau, d2theta/dtau2]`` at azimuths ``psi`` (rotor speed ratio ``spin``), last axis."""
        return np.stack(swashplate_pitch(self.theta0, self.theta1c, self.theta1s, psi, spin), axis=-1)


@dataclass(frozen=True)
class Case:
    """A validated flight case.

    Attributes
    ----------
    source : str
        The case file.
    rotor : RotorData
        The rotor with the case's blade overrides applied.
    mu : float
        Advance ratio.
    shaft_angle : float
        rad, nose down positive.
    controls : Controls
    inflow_model : str
        ``"momentum"`` or ``"fixed"``.
    fixed_inflow : float or None
        Total inflow ratio when ``inflow_model == "fixed"``.
    gust : Gust or None
    harmonics : int
        Harmonics of the time-spectral periodic solution.
    tolerance : float
        Newton tolerance on the residual's infinity norm.
    trim : TrimSpec or None
        The targets of the case's ``[trim]`` table, if any.
    fuselage : str or None
        The fuselage file the case names (``fuselage``, resolved from the case's
        directory, not read here), the airframe of its cabin vibration; None if it names none.
    """

    source: str
    rotor: RotorData
    mu: float
    shaft_angle: float
    controls: Controls
    inflow_model: str
    fixed_inflow: float | None
    gust: Gust | None
    harmonics: int
    tolerance: float
    trim: TrimSpec | None = None
    fuselage: str | None = None

    @property
    def flight_speed(self) -> float:
        """True air speed, m/s (:func:`symrotor.gust.flight_speed`)."""
        return flight_speed(self.mu, self.shaft_angle, self.rotor.omega, self.rotor.radius)

    def replace_controls(self, controls: Controls) -> "Case":
        """A copy with other controls."""
        return replace(self, controls=controls)


def _table(source: str, raw: dict, key: str, specs: dict, required: bool = True) -> dict:
    """Check table ``key``; an absent optional table gives its defaults (empty if none)."""
    if key not in raw and required:
        raise InputError(source, key, "missing table")
    return check_table(source, key, raw.get(key, {}), specs)


def load_case(path: str | Path) -> Case:
    """Load and validate a case file (and the rotor file it names).

    Raises
    ------
    InputError
        Naming the file, the field and the allowed range of the first bad value.
    """
    return parse_case(load_toml(path), path)


def parse_case(raw: dict, path: str | Path, rotor_raw: dict | None = None) -> Case:
    """Validate a parsed case file into a Case (what :func:`load_case` does after reading).

    Parameters
    ----------
    raw : dict
        The parsed TOML of the case.
    path : str or Path
        The case file: messages name it, and the rotor and fuselage paths are relative to it.
    rotor_raw : dict, optional
        The parsed rotor file, instead of reading the one the case names (a sweep's case
        with rotor fields changed); the case's ``rotor`` key still names its source.

    Raises
    ------
    InputError
        Naming the file, the field and the allowed range of the first bad value.
    """
    path = Path(path)
    source = str(path)
    for key in raw:
        if key not in TOP_LEVEL:
            raise InputError(source, key, "unknown key; allowed: " + ", ".join(TOP_LEVEL))
    if "rotor" not in raw:
        raise InputError(source, "rotor", "missing (path of the rotor file, relative to this file)")
    rotor_path = path.parent / check_value(source, "rotor", raw["rotor"], Field(str))
    if rotor_raw is None and not os.path.lexists(rotor_path):
        raise InputError(source, "rotor", f"rotor file {rotor_path} not found")
    overrides = check_tables(source, "overrides", raw.get("overrides", []))
    rotor_raw = load_toml(rotor_path) if rotor_raw is None else rotor_raw
    rotor = parse_rotor(rotor_raw, str(rotor_path), overrides, source)
    fuselage = _fuselage_path(source, path, raw) if "fuselage" in raw else None

    flight = _table(source, raw, "flight", FLIGHT_FIELDS)
    if "controls" in raw or "trim" not in raw:
        controls = _table(source, raw, "controls", CONTROL_FIELDS)
    else:  # a trimmed case may start from zero controls
        controls = dict.fromkeys(CONTROL_FIELDS, 0.0)
    inflow = _table(source, raw, "inflow", INFLOW_FIELDS)
    if inflow["model"] == "fixed" and "lambda" not in inflow:
        raise InputError(source, "inflow.lambda", "missing: a fixed inflow needs lambda, in [-0.2, 0.3]")
    gust = _table(source, raw, "gust", GUST_FIELDS) if "gust" in raw else {}
    trim = _trim_spec(source, raw) if "trim" in raw else None
    solver = _table(source, raw, "solver", solver_fields(rotor.n_blades), required=False)
    harmonics = solver.get("harmonics", 2 * rotor.n_blades + 4)
    return Case(
        source=source, rotor=rotor, mu=flight["mu"], shaft_angle=math.radians(flight["shaft_angle_deg"]),
        controls=Controls(*(math.radians(controls[f"{name}_deg"]) for name in CONTROL_NAMES)),
        inflow_model=inflow["model"], fixed_inflow=inflow.get("lambda"),
        gust=Gust(**gust) if gust else None, harmonics=harmonics, tolerance=solver["tolerance"], trim=trim,
        fuselage=fuselage,
    )


def _fuselage_path(source: str, path: Path, raw: dict) -> str:
    """The fuselage file a case names, relative to the case file. Only the cabin-vibration
    analyses read it (and say if it is missing), so a case copied without it still runs."""
    return os.path.normpath(path.parent / check_value(source, "fuselage", raw["fuselage"], Field(str)))


def _trim_spec(source: str, raw: dict) -> TrimSpec:
    """The TrimSpec of a ``[trim]`` table (controls named in ``fix`` keep their case values)."""
    table = dict(raw["trim"]) if isinstance(raw["trim"], dict) else raw["trim"]
    fix = table.pop("fix", []) if isinstance(table, dict) else []
    t = check_table(source, "trim", table, TRIM_FIELDS)
    if not isinstance(fix, list) or any(not isinstance(f, str) or f not in CONTROL_NAMES for f in fix) \
            or len(set(fix)) != len(fix):
        raise InputError(source, "trim.fix", f"must be a list of distinct control names from {CONTROL_NAMES}")
    value = 0.0
    if t["thrust"] != "none":
        key = TRIM_VALUE_KEY[t["thrust"]]
        if key not in t:
            raise InputError(source, f"trim.{key}", f"missing: thrust = \"{t['thrust']}\" needs {key}")
        value = t[key]
    spec = TrimSpec(thrust=t["thrust"], value=value, attitude=t["attitude"], moments=(t["Mx_Nm"], t["My_Nm"]),
                    flat_plate_area=t.get("flat_plate_area_m2"), fixed=tuple(fix), objective=t["objective"])
    spec.check(source)
    return spec
