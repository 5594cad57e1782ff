"""Writing march results: a self-describing ``.npz`` and CSV files of the main channels.

``march.npz`` holds ``t`` (s), ``psi`` (rad, blade 1), ``q`` (steps+1, blades, n,
nondimensional modal coordinates: flap, lag, torsion modes, each a tip value),
``tip_w_over_R``, ``tip_v_over_R``, ``tip_phi_rad`` (steps+1, blades), ``inflow``,
``root_force_N`` and ``root_moment_Nm`` (steps+1, blades, 3: rotating frame x radial, y lead,
z up; loads on the hub at the clamp), the hub loads ``T_N, H_N, Y_N, Mx_Nm, My_Nm, Q_Nm``
(hub frame: x aft, y advancing side, z up), ``newton_iterations`` per step and ``meta`` (a
JSON string: case, units, frames). ``hub_loads.csv`` and ``tip_deflections.csv`` repeat the
main channels. Every file is written atomically. :func:`read_march` reads a march directory
back (time, azimuth and hub loads), checking that it is one.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import InputError
from .io import atomic_path, write_text

#: The march archive in a march directory.
MARCH_FILE = "march.npz"
#: The hub loads and their units, as the archive names them (``T_N`` ...).
HUB_CHANNELS = (("T", "N"), ("H", "N"), ("Y", "N"), ("Mx", "Nm"), ("My", "Nm"), ("Q", "Nm"))


def write_march(directory: str | Path, res, case, model) -> dict:
    """Write the histories of a march (a :class:`symrotor.march.MarchResult` of ``case``, whose
    blade model is ``model``); return the files written by kind."""
    d = Path(directory)
    tips = model.disc.tip_deflection(res.q)
    meta = {"case": case.source, "stopped": res.stopped, "units": "SI; q nondimensional", "frames":
            "root loads: rotating frame (x radial, y lead, z up), on the hub at the clamp; "
            "hub loads: hub frame (x aft, y advancing side, z up), moments about the hub centre"}
    arrays = {"t": res.t, "psi": res.psi, "q": res.q, "tip_w_over_R": tips["w_tip_over_R"],
              "tip_v_over_R": tips["v_tip_over_R"], "tip_phi_rad": tips["phi_tip"], "inflow": res.inflow, "root_force_N": res.force,
              "root_moment_Nm": res.moment, "newton_iterations": res.newton_iterations,
              "meta": np.array(json.dumps(meta))}
    for key, unit in HUB_CHANNELS:
        arrays[f"{key}_{unit}"] = res.hub[key]
    with atomic_path(d / MARCH_FILE) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
    nb = res.q.shape[1]
    hub = np.column_stack([res.t, res.psi] + [res.hub[k] for k in ("T", "H", "Y", "Mx", "My", "Q")])
    write_csv(d / "hub_loads.csv", ["t_s", "psi_rad", "T_N", "H_N", "Y_N", "Mx_Nm", "My_Nm", "Q_Nm"], hub)
    tip = np.column_stack([res.t] + [tips["w_tip_over_R"][:, m] for m in range(nb)])
    write_csv(d / "tip_deflections.csv", ["t_s"] + [f"w_tip_over_R_blade{m + 1}" for m in range(nb)], tip)
    return {"npz": str(d / MARCH_FILE), "hub_csv": str(d / "hub_loads.csv"), "tip_csv": str(d / "tip_deflections.csv")}


def write_csv(target: str | Path, header: list[str], data: np.ndarray) -> None:
    """Write a table of numbers (rows of ``data`` under ``header``) as CSV, atomically."""
    buf = io.StringIO()
    buf.write(",".join(header) + "\n")
    np.savetxt(buf, data, delimiter=",", fmt="%.10g")
    write_text(target, buf.getvalue())


@dataclass(frozen=True)
class MarchRecord:
    """The hub-load history of a march read back from its directory.

    Attributes
    ----------
    directory : str
    case : str or None
        The case file the march ran (from the archive's ``meta``).
    stopped : str or None
        Why the march stopped early, or None if it completed.
    t : numpy.ndarray
        Times, s, from the start of the march.
    psi : numpy.ndarray
        Blade 1's azimuth, rad.
    hub : dict
        ``T, H, Y`` (N) and ``Mx, My, Q`` (N m) at ``t``, hub frame.
    """

    directory: str
    case: str | None
    stopped: str | None
    t: np.ndarray
    psi: np.ndarray
    hub: dict


def read_march(directory: str | Path) -> MarchRecord:
    """Read the time, azimuth and hub loads of a march written by :func:`write_march`.

    Raises
    ------
    InputError
        Naming the directory or file when it is not a march directory: missing, no
        archive, an unreadable archive or one without the channels.
    """
    d = Path(directory)
    if not d.is_dir():
        raise InputError(str(d), "", "not a directory (give the --out directory of 'symrotor simulate')")
    path = d / MARCH_FILE
    if not path.is_file():
        raise InputError(str(d), "", f"no {MARCH_FILE}: not the output directory of 'symrotor simulate'")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise InputError(str(path), "", f"not a readable march archive ({exc})") from None
    needed = ["t", "psi", "meta"] + [f"{k}_{u}" for k, u in HUB_CHANNELS]
    missing = [k for k in needed if k not in arrays]
    if missing:
        raise InputError(str(path), missing[0], f"missing from the archive (needs {', '.join(needed)})")
    try:
        meta = json.loads(str(arrays["meta"]))
    except ValueError:
        raise InputError(str(path), "meta", "not a JSON string") from None
    hub = {k: np.asarray(arrays[f"{k}_{u}"], dtype=float) for k, u in HUB_CHANNELS}
    t = np.asarray(arrays["t"], dtype=float)
    if any(v.shape != t.shape for v in hub.values()) or arrays["psi"].shape != t.shape or t.ndim != 1:
        raise InputError(str(path), "t", "the time, azimuth and hub-load channels differ in length")
    return MarchRecord(str(d), meta.get("case"), meta.get("stopped"), t, np.asarray(arrays["psi"], dtype=float), hub)
