"""Writing march results: a self-describing ``.npz`` and CSV files of the main channels.

``march.npz`` holds ``t`` (s), ``psi`` (rad, blade 1), ``q`` (steps+1, blades, n,
nondimensional modal coordinates: flap, lag, torsion modes, each a tip value),
``tip_w_over_R``, ``tip_v_over_R``, ``tip_phi_rad`` (steps+1, blades), ``inflow``,
``root_force_N`` and ``root_moment_Nm`` (steps+1, blades, 3: rotating frame x radial, y lead,
z up; loads on the hub at the clamp), the hub loads ``T_N, H_N, Y_N, Mx_Nm, My_Nm, Q_Nm``
(hub frame: x aft, y advancing side, z up), ``newton_iterations`` per step and ``meta`` (a
JSON string: case, units, frames). ``hub_loads.csv`` and ``tip_deflections.csv`` repeat the
main channels. :func:`read_march` reads a march directory back (time, azimuth and hub
loads), checking that it is one.

The three files are one set (:func:`symrotor.io.write_file_set`): written into a
temporary sibling directory with ``manifest.json`` last (every file's size and SHA-256,
and ``stopped``: why the march stopped early, or null), then exchanged with the directory in
one atomic rename, so a kill at any instant leaves the previous complete set or the new
one. The readers check a directory against its manifest before reading it.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import InputError
from .io import MANIFEST, Output, read_manifest, write_file_set, write_text

#: The files of a march directory, by kind.
MARCH_FILES = {"npz": "march.npz", "hub_csv": "hub_loads.csv", "tip_csv": "tip_deflections.csv"}
#: What ``symrotor simulate --out`` must be: a new directory, or one holding a previous set.
MARCH_OUTPUT = Output("directory", members=(*MARCH_FILES.values(), MANIFEST))

#: The march archive in a march directory.
MARCH_FILE = MARCH_FILES["npz"]
#: The hub loads and their units, as the archive names them (``T_N`` ...).
HUB_CHANNELS = (("T", "N"), ("H", "N"), ("Y", "N"), ("Mx", "Nm"), ("My", "Nm"), ("Q", "Nm"))


def write_march(directory: str | Path, res, case, model) -> dict:
    """Write the histories of a march (a :class:`symrotor.march.MarchResult` of ``case``, whose
    blade model is ``model``) as one set of files; return the files written by kind.

    Raises
    ------
    OutputError
        If the directory cannot be written (or holds other files).
    """
    tips = model.disc.tip_deflection(res.q)
    meta = {"case": str(Path(case.source).resolve()), "stopped": res.stopped, "units": "SI; q nondimensional", "frames":
            "root loads: rotating frame (x radial, y lead, z up), on the hub at the clamp; "
            "hub loads: hub frame (x aft, y advancing side, z up), moments about the hub centre"}
    arrays = {"t": res.t, "psi": res.psi, "q": res.q, "tip_w_over_R": tips["w_tip_over_R"],
              "tip_v_over_R": tips["v_tip_over_R"], "tip_phi_rad": tips["phi_tip"], "inflow": res.inflow, "root_force_N": res.force,
              "root_moment_Nm": res.moment, "newton_iterations": res.newton_iterations,
              "meta": np.array(json.dumps(meta))}
    for key, unit in HUB_CHANNELS:
        arrays[f"{key}_{unit}"] = res.hub[key]
    nb = res.q.shape[1]
    hub = np.column_stack([res.t, res.psi] + [res.hub[k] for k, _ in HUB_CHANNELS])
    tip = np.column_stack([res.t] + [tips["w_tip_over_R"][:, m] for m in range(nb)])
    texts = {"hub_csv": csv_text(["t_s", "psi_rad"] + [f"{k}_{u}" for k, u in HUB_CHANNELS], hub),
             "tip_csv": csv_text(["t_s"] + [f"w_tip_over_R_blade{m + 1}" for m in range(nb)], tip)}

    def npz(path: Path) -> None:
        with open(path, "wb") as fh:
            np.savez(fh, **arrays)

    def text(kind: str):
        return lambda path: path.write_text(texts[kind], encoding="utf-8")

    writers = {MARCH_FILES["npz"]: npz, MARCH_FILES["hub_csv"]: text("hub_csv"), MARCH_FILES["tip_csv"]: text("tip_csv")}
    info = {"case": str(Path(case.source).resolve()), "steps": len(res.t) - 1, "completed": res.stopped is None, "stopped": res.stopped}
    paths = write_file_set(directory, writers, info)
    return {kind: paths[name] for kind, name in MARCH_FILES.items()}


def csv_text(header: list[str], data: np.ndarray) -> str:
    """A table of numbers (rows of ``data`` under ``header``) as CSV text."""
    buf = io.StringIO()
    buf.write(",".join(header) + "\n")
    np.savetxt(buf, data, delimiter=",", fmt="%.10g")
    return buf.getvalue()


def write_csv(target: str | Path, header: list[str], data: np.ndarray) -> None:
    """Write a table of numbers as CSV (:func:`csv_text`), atomically."""
    write_text(target, csv_text(header, data))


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


def read_march_set(directory: str | Path) -> tuple[dict, dict]:
    """The arrays of a march directory and its manifest, after checking the set against it.

    Raises
    ------
    InputError
        Naming the directory or file when it is not a march directory: missing, no archive,
        a set incomplete or differing from its manifest, an unreadable archive.
    """
    d = Path(directory)
    if not d.is_dir():
        raise InputError(str(d), "", "not a directory (give the --out directory of 'symrotor simulate')")
    path = d / MARCH_FILE
    if not path.is_file():
        raise InputError(str(d), "", f"no {MARCH_FILE}: not the output directory of 'symrotor simulate'")
    manifest = read_manifest(d)
    if MARCH_FILE not in manifest["files"]:
        raise InputError(str(d), MANIFEST, f"does not list {MARCH_FILE}: not a march's set of files")
    try:
        with np.load(path, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}, manifest
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise InputError(str(path), "", f"not a readable march archive ({exc})") from None


def read_march(directory: str | Path) -> MarchRecord:
    """Read the time, azimuth and hub loads of a march written by :func:`write_march`.

    Raises
    ------
    InputError
        Naming the directory or file when it is not a march directory: missing, no
        archive, an unreadable archive or one without the channels.
    """
    arrays, _ = read_march_set(directory)
    d, path = Path(directory), Path(directory) / MARCH_FILE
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
