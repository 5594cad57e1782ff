"""Fig. 2 of the paper: accelerance of the port cabin point (vertical) per vertical hub
force, 0-60 Hz, log magnitude, for the shipped truss (undamped, as in the paper).

Run: ``python studies/fig02_frf.py [--out DIR]``; writes ``fig02_frf.png`` and ``.csv``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from common import MODELS, out_directory, write_csv
from symrotor.cabin import HUB_DOFS, CabinTransfer
from symrotor.plotting import frf_plot
from symrotor.rotordata import load_rotor


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    out = Path(ap.parse_args().out)
    cabin = CabinTransfer(MODELS / "fuselage_truss.toml", [("port", "z")])
    freq = np.linspace(0.0, 60.0, 6001)
    h = cabin.accelerance(2 * np.pi * freq)[:, 0, HUB_DOFS.index("z")]
    omega = load_rotor(MODELS / "rotor_4blade.toml").omega  # the n/rev lines of the paper's rotors
    frf_plot(freq, np.abs(h), out / "fig02_frf.png", "Fig. 2: port vertical acceleration per hub vertical force", "(m/s^2)/N",
             omega)
    write_csv(out / "fig02_frf.csv", ["frequency_hz", "magnitude_m_s2_per_N", "phase_deg"],
              [[f, abs(v), np.degrees(np.angle(v))] for f, v in zip(freq, h)])
    f = cabin.modes.frequencies_hz
    print(f"wrote {out / 'fig02_frf.png'}; elastic modes below 60 Hz: {int(np.sum((f > 0) & (f < 60)))}")


if __name__ == "__main__":
    main()
