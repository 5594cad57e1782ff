"""Saved periodic states: the trimmed controls, inflow and blade coordinates, as JSON.

Format ``symrotor-periodic-state-1``: ``case`` (the case file), ``controls_deg``
(``theta0``, ``theta1c``, ``theta1s``), ``inflow`` (lambda), ``harmonics`` (H), and
``blades``, per blade ``psi_rad`` (its K = 2H+1 collocation azimuths) and ``q`` (K rows of
the generalised coordinates, nondimensional, in the order flap, lag, torsion modes).
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from .cases import Case, Controls
from .errors import InputError
from .io import write_text

FORMAT = "symrotor-periodic-state-1"


def save_state(path: str | Path, case_file: str, controls: Controls, inflow: float, response) -> None:
    """Write a periodic state atomically."""
    data = {
        "format": FORMAT, "case": str(case_file),
        "controls_deg": {k: math.degrees(getattr(controls, k)) for k in ("theta0", "theta1c", "theta1s")},
        "inflow": inflow, "harmonics": response.harmonics,
        "blades": [{"blade": i + 1, "psi_rad": b.psi.tolist(), "q": b.q.tolist()} for i, b in enumerate(response.blades)],
    }
    write_text(path, json.dumps(data, indent=1) + "\n")


def load_state(path: str | Path, case: Case) -> tuple[Case, dict]:
    """The case with a saved state's controls and (fixed) inflow, and its coordinates by blade.

    Raises
    ------
    InputError
        If the file is not a state of this format or does not fit the case's rotor.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(str(path), "", "file not found") from None
    except json.JSONDecodeError as exc:
        raise InputError(str(path), "", f"not valid JSON: {exc}") from None
    if data.get("format") != FORMAT:
        raise InputError(str(path), "format", f"must be '{FORMAT}'")
    n = case.rotor.discretisation.n_dof
    blades = data["blades"]
    if len(blades) != case.rotor.n_blades or any(len(b["q"][0]) != n for b in blades):
        raise InputError(str(path), "blades", f"must hold {case.rotor.n_blades} blades of {n} coordinates (the case's rotor)")
    c = data["controls_deg"]
    controls = Controls(*(math.radians(c[k]) for k in ("theta0", "theta1c", "theta1s")))
    new = replace(case.replace_controls(controls), inflow_model="fixed", fixed_inflow=float(data["inflow"]),
                  harmonics=int(data["harmonics"]))
    return new, {i: np.array(b["q"]) for i, b in enumerate(blades)}
