"""Rotating frequencies of the paper's blade: at the Table 4 collectives, for the full and
the second-order (paper) forms, and their convergence with the number of modes.

Run: ``python studies/blade_frequencies.py [--out DIR]``; writes Markdown tables to
``DIR/blade_frequencies.md`` (default ``out/``) and prints them.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import replace
from pathlib import Path

from common import QUICK, out_directory
from symrotor.models import build_blade_model
from symrotor.io import write_text
from symrotor.modes import natural_modes, steady_deflection
from symrotor.rotordata import load_rotor

ROTOR = Path(__file__).resolve().parents[1] / "models" / "rotor_4blade.toml"
# Table 4 of the paper: 4-blade collectives 9.70, 10.2, 10.8 deg; 2-blade 15.0 deg.
COLLECTIVES_DEG = (0.0, 9.70, 10.2, 10.8, 15.0)


def _labelled(modes):
    count = {"flap": 0, "lag": 0, "torsion": 0}
    out = []
    for m in modes:
        count[m.field] += 1
        out.append((f"{m.field} {count[m.field]}", m.frequency))
    return out


def collective_table(rotor) -> str:
    rows = {}
    for ordering in ("full", "second_order"):
        model = build_blade_model(replace(rotor.discretisation, ordering=ordering))
        p = rotor.parameters(0).vector()
        for th in COLLECTIVES_DEG:
            modes = natural_modes(model, p, math.radians(th))
            phi = model.tip_deflection(steady_deflection(model, p, math.radians(th)))["phi_tip"]
            for label, f in _labelled(modes) + [("steady tip twist, deg", math.degrees(phi))]:
                rows.setdefault(label, {})[(ordering, th)] = f
    head = "| mode | " + " | ".join(f"{th:g} deg" for th in COLLECTIVES_DEG) + " | 2nd-order at 10.8 deg |"
    lines = [head, "|" + "---|" * (len(COLLECTIVES_DEG) + 2)]
    for label, vals in rows.items():
        cells = [f"{vals[('full', th)]:.4f}" for th in COLLECTIVES_DEG]
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {vals[('second_order', 10.8)]:.4f} |")
    return "\n".join(lines)


def convergence_table(rotor, theta_deg: float = 10.8) -> str:
    lines = ["| flap/lag/torsion modes | " + " | ".join(["flap 1", "lag 1", "flap 2", "torsion 1", "flap 3", "lag 2"]) + " |",
             "|---|" + "---|" * 6]
    for n in range(1, 4 if QUICK else 7):  # the quick form: up to 3 modes of each field
        nt = max(1, min(n, 4))
        disc = replace(rotor.discretisation, flap_modes=n, lag_modes=n, torsion_modes=nt)
        model = build_blade_model(disc)
        lab = dict(_labelled(natural_modes(model, rotor.parameters(0).vector(), math.radians(theta_deg))))
        cells = [f"{lab[k]:.4f}" if k in lab else "-" for k in ("flap 1", "lag 1", "flap 2", "torsion 1", "flap 3", "lag 2")]
        lines.append(f"| {n}/{n}/{nt} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    args = ap.parse_args()
    rotor = load_rotor(ROTOR)
    text = (
        "## Rotating frequencies (per rev, Omega = 44.4 rad/s) against collective\n\n"
        + collective_table(rotor)
        + "\n\n## Convergence with the number of modes (collective 10.8 deg, per rev)\n\n"
        + convergence_table(rotor)
        + "\n"
    )
    write_text(Path(args.out) / "blade_frequencies.md", text)
    print(text)


if __name__ == "__main__":
    main()
