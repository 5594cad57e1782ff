"""The paper's Tables 5 and 6: 1/rev and 4/rev vertical acceleration (in g) at the port and
starboard cabin points of the 4-bladed rotor with one blade's lift slope +2.5 % (and of
identical blades), at mu = 0.05 and 0.15 (Table 4 controls, momentum inflow), undamped as
in the paper: eq. (4), a_n = H_A(n Omega) F_n, with the six hub-load harmonics
F_n = (H, Y, T, Mx, My, -Q) applied at the hub.

"ours" is the default airframe, the truss placed by frequency (models/fuselage_truss_placed.toml,
docs/fuselage.md); the first truss (models/fuselage_truss.toml), whose tail-boom modes sit
10 % below 1/rev, is given beside it.

Run: ``python studies/table05_06_cabin.py [--out DIR]``; writes ``table05_06_cabin.md``
and ``.csv``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from common import MODELS, markdown_table, out_directory, study_case, write_csv
from symrotor.conventions import G0
from symrotor.io import write_text
from symrotor.response import solve_periodic
from symrotor.vibration import periodic_vibration, transfer_for

#: The default airframe first ("ours"), then the first truss.
TRUSSES = ("fuselage_truss_placed.toml", "fuselage_truss.toml")
# The paper's Tables 5 (mu = 0.05) and 6 (mu = 0.15): vertical acceleration, g.
PAPER = {(0.05, 1): (0.01480, 0.0152), (0.05, 4): (0.0009, 0.0009),
         (0.15, 1): (0.0144, 0.0143), (0.15, 4): (0.0321, 0.0324)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    out = Path(ap.parse_args().out)
    points = ["port", "starboard"]
    cabins = [transfer_for(MODELS / name, points, zeta=0.0) for name in TRUSSES]  # undamped, as the paper
    rows = []
    for mu in (0.05, 0.15):
        for name in ("asym", "sym"):
            tag = f"rotor4_{'asym_' if name == 'asym' else ''}mu{int(mu * 100):03d}.toml"
            case = study_case(tag)
            hub = solve_periodic(case).hub_harmonics()
            seats = [periodic_vibration(hub, case.rotor.omega, cabin, points, (1, 4)) for cabin in cabins]
            for j, n in enumerate((1, 4)):
                acc = [[abs(p.acceleration["z"][j]) / G0 for p in truss] for truss in seats]
                paper = PAPER[(mu, n)] if name == "asym" else ("", "")
                rows.append([mu, name, n, *acc[0], *paper, *acc[1]])
                print(f"mu {mu:.2f} {name:4s} {n}/rev: port {acc[0][0]:.5f} g, starboard {acc[0][1]:.5f} g  "
                      f"(paper {paper}; first truss {acc[1][0]:.5f}, {acc[1][1]:.5f})", flush=True)
    header = ["mu", "rotor", "n/rev", "port g (ours)", "starboard g (ours)", "port g (paper)", "starboard g (paper)",
              "port g (first truss)", "starboard g (first truss)"]
    write_csv(out / "table05_06_cabin.csv", header, rows)
    text = "## Vertical cabin acceleration (g), ours beside the paper's Tables 5-6\n\n" + markdown_table(header, rows, "{:.5f}") + "\n"
    write_text(out / "table05_06_cabin.md", text)
    print(text)


if __name__ == "__main__":
    main()
