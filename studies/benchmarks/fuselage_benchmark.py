"""Benchmark: the shipped fuselage truss, assembly + the first 100 modes + a 4000-frequency
FRF (0-60 Hz) from all six hub load components to the three translations of every named
point, by modal superposition; the direct sparse method's time for the same sweep beside it.

Run: ``python studies/benchmarks/fuselage_benchmark.py``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from common import MODELS  # noqa: E402
from symrotor.fe.assembly import assemble  # noqa: E402
from symrotor.fe.frf import direct_frf, modal_frf, residual_flexibility  # noqa: E402
from symrotor.fe.modal import natural_modes  # noqa: E402
from symrotor.fe.model import load_fuselage  # noqa: E402


def main() -> None:
    model = load_fuselage(MODELS / "fuselage_truss.toml")
    outs = [model.dof(p, d) for p in model.points for d in "xyz"]
    ins = [model.dof("hub", d) for d in ("x", "y", "z", "rx", "ry", "rz")]
    omega = 2 * np.pi * np.linspace(0.0, 60.0, 4000)
    t0 = time.perf_counter()
    stiff, mass = assemble(model)
    t1 = time.perf_counter()
    modes = natural_modes(stiff, mass, model.xyz, 100)
    t2 = time.perf_counter()
    resid = residual_flexibility(stiff, mass, modes, outs, ins)
    h_modal = modal_frf(modes, outs, ins, omega, residual=resid)
    t3 = time.perf_counter()
    h_direct = direct_frf(stiff, mass, outs, ins, omega[1:])
    t4 = time.perf_counter()
    total = t3 - t0
    gap = np.max(np.abs(h_modal[1:] - h_direct)) / np.max(np.abs(h_direct))
    print(f"model: {model.n_nodes} nodes, {len(model.elements)} elements, {model.n_dof} DOFs")
    print(f"assembly:                          {t1 - t0:8.3f} s")
    print(f"100 modes (dense eigh):            {t2 - t1:8.3f} s")
    print(f"modal FRF, 4000 freq x {len(outs)} out x 6 in: {t3 - t2:8.3f} s")
    print(f"total (goal < 2 s):                {total:8.3f} s  {'met' if total < 2 else 'NOT met'}")
    print(f"direct sparse FRF, same sweep:     {t4 - t3:8.3f} s  ({(t4 - t3) / (t3 - t2):.0f} x the modal sweep)")
    print(f"largest modal-direct difference:   {gap:.1e} of the peak (100 modes + residual flexibility)")


if __name__ == "__main__":
    main()
