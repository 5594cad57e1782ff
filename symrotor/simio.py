"""Writing march results: a self-describing ``.npz`` and CSV files of the main channels.

``march.npz`` holds ``t`` (s), ``psi`` (rad, blade 1), ``q`` (steps+1, blades, n,
nondimensional modal coordinates: flap, lag, torsion modes, each a tip value),
``tip_w_over_R``, ``tip_v_over_R``, ``tip_phi_rad`` (steps+1, blades), ``inflow``,
``root_force_N`` and ``root_moment_Nm`` (steps+1, blades, 3: rotating frame x radial, y lead,
z up; loads on the hub at the clamp), the hub loads ``T_N, H_N, Y_N, Mx_Nm, My_Nm, Q_Nm``
(hub frame: x aft, y advancing side, z up), ``newton_iterations`` per step and ``meta`` (a
JSON string: case, units, frames). ``hub_loads.csv`` and ``tip_deflections.csv`` repeat the
main channels.

The three files are one set (:func:`symrotor.io.write_file_set`): written into a
temporary sibling directory with ``manifest.json`` last (every file's size and SHA-256,
and ``stopped``: why the march stopped early, or null), then exchanged with the directory in
one atomic rename, so a kill at any instant leaves the previous complete set or the new
one. :func:`read_march` checks a directory against its manifest before reading it.
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from .io import MANIFEST, Output, read_manifest, write_file_set

#: The files of a march directory, by kind.
MARCH_FILES = {"npz": "march.npz", "hub_csv": "hub_loads.csv", "tip_csv": "tip_deflections.csv"}
#: What ``symrotor simulate --out`` must be: a new directory, or one holding a previous set.
MARCH_OUTPUT = Output("directory", members=(*MARCH_FILES.values(), MANIFEST))


def write_march(directory: str | Path, res, case, model) -> dict:
    """Write the histories of a march (a :class:`symrotor.march.MarchResult` of ``case``, whose
    blade model is ``model``) as one set of files; return the files written by kind.

    Raises
    ------
    OutputError
        If the directory cannot be written (or holds other files).
    """
    tips = model.disc.tip_deflection(res.q)
    meta = {"case": case.source, "stopped": res.stopped, "units": "SI; q nondimensional", "frames":
            "root loads: rotating frame (x radial, y lead, z up), on the hub at the clamp; "
            "hub loads: hub frame (x aft, y advancing side, z up), moments about the hub centre"}
    arrays = {"t": res.t, "psi": res.psi, "q": res.q, "tip_w_over_R": tips["w_tip_over_R"],
              "tip_v_over_R": tips["v_tip_over_R"], "tip_phi_rad": tips["phi_tip"], "inflow": res.inflow, "root_force_N": res.force,
              "root_moment_Nm": res.moment, "newton_iterations": res.newton_iterations,
              "meta": np.array(json.dumps(meta))}
    for key, unit in (("T", "N"), ("H", "N"), ("Y", "N"), ("Mx", "Nm"), ("My", "Nm"), ("Q", "Nm")):
        arrays[f"{key}_{unit}"] = res.hub[key]
    nb = res.q.shape[1]
    hub = np.column_stack([res.t, res.psi] + [res.hub[k] for k in ("T", "H", "Y", "Mx", "My", "Q")])
    tip = np.column_stack([res.t] + [tips["w_tip_over_R"][:, m] for m in range(nb)])
    texts = {"hub_csv": _csv(["t_s", "psi_rad", "T_N", "H_N", "Y_N", "Mx_Nm", "My_Nm", "Q_Nm"], hub),
             "tip_csv": _csv(["t_s"] + [f"w_tip_over_R_blade{m + 1}" for m in range(nb)], tip)}

    def npz(path: Path) -> None:
        with open(path, "wb") as fh:
            np.savez(fh, **arrays)

    def text(kind: str):
        return lambda path: path.write_text(texts[kind], encoding="utf-8")

    writers = {MARCH_FILES["npz"]: npz, MARCH_FILES["hub_csv"]: text("hub_csv"), MARCH_FILES["tip_csv"]: text("tip_csv")}
    info = {"case": case.source, "steps": len(res.t) - 1, "completed": res.stopped is None, "stopped": res.stopped}
    paths = write_file_set(directory, writers, info)
    return {kind: paths[name] for kind, name in MARCH_FILES.items()}


def read_march(directory: str | Path) -> tuple[dict, dict]:
    """The arrays of a march directory and its manifest, after checking the set against it.

    Raises
    ------
    InputError
        If the set is incomplete or a file differs from the manifest.
    """
    manifest = read_manifest(directory)
    with np.load(Path(directory) / MARCH_FILES["npz"]) as data:
        arrays = {k: data[k] for k in data.files}
    return arrays, manifest


def _csv(header, data) -> str:
    buf = io.StringIO()
    buf.write(",".join(header) + "\n")
    np.savetxt(buf, data, delimiter=",", fmt="%.10g")
    return buf.getvalue()
