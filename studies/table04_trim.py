"""Table 4 of the paper: trim controls of the 2- and 4-bladed rotors at mu = 0.05, 0.10,
0.15, under several trim definitions, beside the paper's angles.

The paper does not say which trim it solved. Its collectives imply, in our model, the
same thrust for both rotors at mu = 0.05 (about 22.6 kN, 2.5 times the Table 1 masses plus
payload), so the definitions tried are: that thrust held constant, or the paper's
collective held, each with zero tip flapping or zero hub moments; and, for contrast, the
weight of Table 1 plus the 180 kg payload and the blades.

Run: ``python studies/table04_trim.py [--out DIR]``; writes ``table04_trim.csv`` and
``table04_trim.md`` and prints the Markdown.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from common import markdown_table, out_directory, study_case, write_csv
from symrotor.io import write_text
from symrotor.trim import TrimSpec, solve_trim

TABLE4 = {  # the paper's Table 4: theta0, theta1c, theta1s in deg
    ("rotor2", 0.05): (15.0, 0.26, -1.32), ("rotor2", 0.10): (15.0, 0.54, -2.70),
    ("rotor2", 0.15): (15.0, 0.87, -4.70), ("rotor4", 0.05): (9.70, 0.26, -1.32),
    ("rotor4", 0.10): (10.2, 0.54, -2.70), ("rotor4", 0.15): (10.8, 0.85, -4.17),
}
# Table 1 masses (structure 420, engine 180, tail gearbox 40, end plate 2 kg) + 180 kg payload.
AIRFRAME_KG = 420 + 180 + 40 + 2 + 180
IMPLIED_KG = 2306.0  # thrust the paper's mu = 0.05 collectives give both rotors, kg


def definitions(case, rotor_name):
    blades_kg = case.rotor.n_blades * case.rotor.base_blade.mass_per_length * case.rotor.length
    return {
        "A: T = 2306 kg, zero flapping": TrimSpec("gross_mass", IMPLIED_KG, "zero_flapping"),
        "B: T = 2306 kg, zero hub moments": TrimSpec("gross_mass", IMPLIED_KG, "zero_hub_moments"),
        "C: paper theta0, zero flapping": TrimSpec(attitude="zero_flapping", fixed=("theta0",)),
        "D: paper theta0, zero hub moments": TrimSpec(attitude="zero_hub_moments", fixed=("theta0",)),
        f"E: T = weight ({AIRFRAME_KG} kg + blades), zero hub moments":
            TrimSpec("gross_mass", AIRFRAME_KG + blades_kg, "zero_hub_moments"),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    out = Path(ap.parse_args().out)
    rows, errors = [], {}
    for (rotor, mu), paper in TABLE4.items():
        case = study_case(f"{rotor}_mu{int(mu * 100):03d}.toml")
        for name, spec in definitions(case, rotor).items():
            res = solve_trim(case, spec)
            ours = [math.degrees(v) for v in (res.controls.theta0, res.controls.theta1c, res.controls.theta1s)]
            diff = [o - p for o, p in zip(ours, paper)]
            errors.setdefault(name, []).extend(diff)
            rows.append([rotor, mu, name.split(":")[0], *paper, *ours, *diff, res.targets["CT"],
                         res.targets["thrust_N"], res.inflow, res.iterations])
            print(f"{rotor} mu={mu:.2f} {name}: {ours[0]:.2f} {ours[1]:.3f} {ours[2]:.3f}", flush=True)
    header = ["rotor", "mu", "def", "paper theta0", "paper theta1c", "paper theta1s", "theta0", "theta1c", "theta1s",
              "d theta0", "d theta1c", "d theta1s", "C_T", "thrust N", "lambda", "IPOPT iterations"]
    write_csv(out / "table04_trim.csv", header, rows)
    rms = {k: float(np.sqrt(np.mean(np.square(v)))) for k, v in errors.items()}
    best = min(rms, key=rms.get)
    text = ("## Table 4 against trim definitions (deg)\n\n" + markdown_table(header, rows, "{:.3f}")
            + "\n\n## RMS difference from Table 4 over all angles (deg)\n\n"
            + markdown_table(["definition", "RMS"], [[k, v] for k, v in rms.items()], "{:.3f}")
            + f"\n\nClosest: {best}\n")
    write_text(out / "table04_trim.md", text)
    print(text)


if __name__ == "__main__":
    main()
