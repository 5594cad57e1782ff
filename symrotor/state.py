"""Saved periodic states: the trimmed controls, inflow and blade coordinates, as JSON.

Format ``symrotor-periodic-state-2``: ``case`` (the case file), ``rotor`` (``n_blades``,
``n_dof`` and ``fingerprint``, a hash of everything that defines the rotor's equations:
:meth:`symrotor.rotordata.RotorData.fingerprint`), ``flight`` (``mu``,
``shaft_angle_deg``), ``controls_deg`` (``theta0``, ``theta1c``, ``theta1s``), ``inflow``
(lambda), ``harmonics`` (H), and ``blades``, per blade ``blade`` (1-based), ``psi_rad``
(its K = 2H+1 collocation azimuths) and ``q`` (K rows of the generalised coordinates,
nondimensional, in the order flap, lag, torsion modes).

A state is checked like a case file when it is read (:func:`load_state`): the format, every
field's type and range (the controls and inflow within what a case file accepts), and that
it belongs to the case it is used with: the same rotor, flight condition and harmonics.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from .cases import CONTROL_FIELDS, FLIGHT_FIELDS, INFLOW_FIELDS, Case, Controls, harmonics_field
from .conventions import MAX_COORDINATE
from .errors import InputError
from .harmonics import collocation_points
from .io import write_text
from .targets import CONTROL_NAMES
from .validation import Field, check_list, check_table, check_tables, check_value, read_text

FORMAT = "symrotor-periodic-state-2"
#: The fields of a state and their tables.
TOP_LEVEL = ("format", "case", "rotor", "flight", "controls_deg", "inflow", "harmonics", "blades")
ROTOR_FIELDS = {"n_blades": Field(int, "", 1, 12), "n_dof": Field(int, "", 1, 30), "fingerprint": Field(str)}
STATE_CONTROLS = {name: CONTROL_FIELDS[f"{name}_deg"] for name in CONTROL_NAMES}
#: A generalised coordinate (a tip deflection over R or a tip twist in rad).
COORDINATE = Field(float, "", -MAX_COORDINATE, MAX_COORDINATE)
AZIMUTH = Field(float, "rad", 0.0, 2 * math.pi)
#: How closely a state's flight condition must match the case's.
MATCH_TOLERANCE = 1e-9


def save_state(path: str | Path, case_file: str, controls: Controls, inflow: float, response) -> None:
    """Write the periodic state of ``response`` (at ``controls`` and ``inflow``) atomically."""
    case = response.case
    data = {
        "format": FORMAT, "case": str(case_file),
        "rotor": {"n_blades": case.rotor.n_blades, "n_dof": case.rotor.discretisation.n_dof,
                  "fingerprint": case.rotor.fingerprint()},
        "flight": {"mu": case.mu, "shaft_angle_deg": math.degrees(case.shaft_angle)},
        "controls_deg": {k: math.degrees(getattr(controls, k)) for k in CONTROL_NAMES},
        "inflow": inflow, "harmonics": response.harmonics,
        "blades": [{"blade": i + 1, "psi_rad": b.psi.tolist(), "q": b.q.tolist()} for i, b in enumerate(response.blades)],
    }
    write_text(path, json.dumps(data, indent=1) + "\n")


def _read(source: str) -> dict:
    """The top-level table of a state file, its format and keys checked."""
    try:
        data = json.loads(read_text(source))
    except json.JSONDecodeError as exc:
        raise InputError(source, "", f"not valid JSON: {exc}") from None
    except RecursionError:
        raise InputError(source, "", "nested too deeply to be a saved state") from None
    if not isinstance(data, dict):
        raise InputError(source, "", f"must be a JSON object (a state saved by symrotor trim --save), "
                                     f"not {type(data).__name__}")
    if data.get("format") != FORMAT:
        raise InputError(source, "format", f"must be '{FORMAT}' (got {data.get('format')!r}); "
                                           "save the state again with symrotor trim --save")
    for key in data:
        if key not in TOP_LEVEL:
            raise InputError(source, key, "unknown key; allowed: " + ", ".join(TOP_LEVEL))
    for key in TOP_LEVEL:
        if key not in data:
            raise InputError(source, key, "missing")
    check_value(source, "case", data["case"], Field(str))
    return data


def _check_fits(source: str, data: dict, case: Case) -> int:
    """Check that the state belongs to ``case`` (rotor, flight, harmonics); return H."""
    rotor = check_table(source, "rotor", data["rotor"], ROTOR_FIELDS)
    n_dof = case.rotor.discretisation.n_dof
    if (rotor["n_blades"], rotor["n_dof"]) != (case.rotor.n_blades, n_dof):
        raise InputError(source, "rotor", f"the state has {rotor['n_blades']} blades of {rotor['n_dof']} coordinates, "
                                          f"the case's rotor {case.rotor.n_blades} of {n_dof}")
    if rotor["fingerprint"] != case.rotor.fingerprint():
        raise InputError(source, "rotor.fingerprint", f"the state is of another rotor than {case.source}'s "
                                                      f"({case.rotor.source}, with the case's overrides)")
    flight = check_table(source, "flight", data["flight"], FLIGHT_FIELDS)
    for key, value in (("mu", case.mu), ("shaft_angle_deg", math.degrees(case.shaft_angle))):
        if abs(flight[key] - value) > MATCH_TOLERANCE:
            raise InputError(source, f"flight.{key}", f"the state is at {flight[key]:g}, the case at {value:g}")
    h = check_value(source, "harmonics", data["harmonics"], harmonics_field(case.rotor.n_blades, required=True))
    if h != case.harmonics:
        raise InputError(source, "harmonics", f"the state has H = {h}, the case H = {case.harmonics} "
                                              "([solver] harmonics)")
    return h


def _blades(source: str, data: dict, n_blades: int, n_dof: int, h: int) -> dict[int, np.ndarray]:
    """Each blade's coordinates (K, n) by 0-based index, every value checked."""
    blades = check_tables(source, "blades", data["blades"])
    if len(blades) != n_blades:
        raise InputError(source, "blades", f"must hold {n_blades} blades (the case's rotor), not {len(blades)}")
    k = 2 * h + 1
    out = {}
    for i, b in enumerate(blades):
        where = f"blades[{i}]"
        check_table(source, where, b, {"blade": Field(int, "", i + 1, i + 1)}, extra_ok=("psi_rad", "q"))
        psi = check_list(source, f"{where}.psi_rad", b.get("psi_rad"), AZIMUTH, length=k)
        if np.max(np.abs(np.array(psi) - collocation_points(h))) > MATCH_TOLERANCE:
            raise InputError(source, f"{where}.psi_rad", f"must be the {k} collocation azimuths of H = {h}")
        rows = b.get("q")
        if not isinstance(rows, list) or len(rows) != k:
            raise InputError(source, f"{where}.q", f"must be a list of {k} rows (K = 2H + 1) of {n_dof} coordinates")
        out[i] = np.array([check_list(source, f"{where}.q[{j}]", row, COORDINATE, length=n_dof)
                           for j, row in enumerate(rows)])
    return out


def load_state(path: str | Path, case: Case) -> tuple[Case, dict]:
    """The case with a saved state's controls and (fixed) inflow, and its coordinates by blade.

    Raises
    ------
    InputError
        Naming the file and the field: not a state of this format, a value of the wrong type
        or out of the range a case file accepts, or a state of another rotor, flight
        condition or number of harmonics than ``case``'s.
    """
    source = str(path)
    data = _read(source)
    h = _check_fits(source, data, case)
    c = check_table(source, "controls_deg", data["controls_deg"], STATE_CONTROLS)
    lam = check_value(source, "inflow", data["inflow"], replace(INFLOW_FIELDS["lambda"], required=True))
    guesses = _blades(source, data, case.rotor.n_blades, case.rotor.discretisation.n_dof, h)
    controls = Controls(*(math.radians(c[k]) for k in CONTROL_NAMES))
    new = replace(case.replace_controls(controls), inflow_model="fixed", fixed_inflow=lam)
    return new, guesses
