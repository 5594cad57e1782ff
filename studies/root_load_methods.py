"""Root loads of the paper's 4-bladed rotor blade (mu = 0.15, Table 4 controls) by force
summation and by the modal (curvature) method against the number of modes, and the full
nonlinear against the second-order (paper) equations.

Run: ``python studies/root_load_methods.py [--out DIR]``; writes ``root_load_methods.md``.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np

from common import CASES, QUICK, markdown_table, out_directory
from symrotor.models import build_blade_model
from symrotor.cases import load_case
from symrotor.codegen import compiling
from symrotor.io import write_text
from symrotor.response import solve_periodic

CASE = CASES / "rotor4_mu015.toml"


def _with_disc(case, **changes):
    rotor = case.rotor
    disc = replace(rotor.discretisation, **changes)
    return replace(case, rotor=replace(rotor, discretisation=disc))


def methods_table(case) -> str:
    rows = []
    for n in range(1, 2 if QUICK else 6):  # the quick form: one mode of each field
        c = _with_disc(case, flap_modes=n, lag_modes=n, torsion_modes=min(n, 2))
        blade = solve_periodic(c).blades[0]
        s, m = blade.root_harmonics(5), blade.root_harmonics(5, "modal")
        row = [f"{n}/{n}/{min(n, 2)}"]
        for comp, k in (("N_F", 0), ("N_F", 1), ("N_L", 0), ("N_L", 1), ("S_z", 1), ("N_F", 3)):
            row += [float(abs(s[comp][k])), float(abs(m[comp][k]))]
        rows.append(row)
    head = ["modes"] + [f"{c} {k}/rev" for c, k in (("N_F", 0), ("N_F", 1), ("N_L", 0), ("N_L", 1), ("S_z", 1), ("N_F", 3))]
    head = [head[0]] + [f"{h} {w}" for h in head[1:] for w in ("sum", "modal")]
    return markdown_table(head, rows, "{:.1f}")


def ordering_table(case) -> str:
    rows = []
    for name in ("rotor4_mu015.toml",) if QUICK else ("rotor4_mu005.toml", "rotor4_mu015.toml"):
        results = {}
        for ordering in ("full", "second_order"):
            c = _with_disc(load_case(CASES / name), ordering=ordering)
            res = solve_periodic(c)
            model = build_blade_model(c.rotor.discretisation)
            tip = np.array([model.tip_deflection(q)["w_tip_over_R"] for q in res.blades[0].q])
            hub = res.hub_harmonics()
            results[ordering] = [res.ct, tip.mean(), 2 * np.abs(np.fft.rfft(tip)[1]) / len(tip),
                                 abs(hub["T"][4]), abs(hub["Mx"][4]), abs(hub["H"][4])]
        for label, f, o in zip(("C_T", "w_tip/R mean", "w_tip/R 1/rev", "T 4/rev N", "Mx 4/rev N m", "H 4/rev N"),
                               results["full"], results["second_order"]):
            rows.append([name.split(".")[0], label, f, o, (o - f) / f * 100])
    return markdown_table(["case", "quantity", "full", "second order", "difference %"], rows, "{:.5g}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    out = Path(ap.parse_args().out)
    case = load_case(CASE)
    # Each discretisation here is solved once or twice: compiling it would cost more than it saves.
    with compiling(False):
        text = ("## Root loads (N, N m) by force summation and modal method, mu = 0.15\n\n" + methods_table(case)
                + "\n\n## Full against second-order equations\n\n" + ordering_table(case) + "\n")
    write_text(out / "root_load_methods.md", text)
    print(text)


if __name__ == "__main__":
    main()
