"""Figs 7-10 of the paper: Argand diagrams of the cabin vertical acceleration at the port
and starboard points, one segment per blade-root load harmonic (summed over the blades):
4/rev for the symmetric 4-bladed rotor at mu = 0.05 and 0.15 (Figs 7-8), 1/rev for the
rotor with one blade's lift slope +2.5 % (Figs 9-10). Table 4 controls, undamped truss.

Each hub-load harmonic is split exactly into the contributions of the blade-root load
harmonics (``RotorResponse.hub_contributions``); each contribution goes through the
accelerance ``H_A(n Omega)`` from the six hub loads (eq. 4), and the segments are drawn
head to tail: the last point is the total acceleration harmonic.

Run: ``python studies/fig07_10_argand.py [--out DIR]``; writes PNG and CSV per figure.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from common import MODELS, out_directory, study_case, write_csv  # noqa: E402
from symrotor.cabin import CabinTransfer, hub_load_vector  # noqa: E402
from symrotor.io import save_figure  # noqa: E402
from symrotor.response import solve_periodic  # noqa: E402

LOADS = ("T", "H", "Y", "Mx", "My", "Q")
FIGURES = ((7, "rotor4_mu005", 4), (8, "rotor4_mu015", 4), (9, "rotor4_asym_mu005", 1), (10, "rotor4_asym_mu015", 1))


def segments(case_file: str, n: int, h_frf) -> list[tuple[str, np.ndarray]]:
    """(label, complex acceleration at the outputs) per blade-root load harmonic."""
    res = solve_periodic(study_case(f"{case_file}.toml"))
    contrib = res.hub_contributions()
    parts: dict[tuple[str, int], dict] = {}
    for load in LOADS:
        for c in contrib[load][n]:
            per_load = parts.setdefault((c["component"], c["n"]), dict.fromkeys(LOADS, 0j))
            per_load[load] += c["value"]
    out = [(f"{comp} {k}/rev", h_frf @ hub_load_vector(loads)) for (comp, k), loads in parts.items()]
    return sorted(out, key=lambda s: -np.max(np.abs(s[1])))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    out = Path(ap.parse_args().out)
    cabin = CabinTransfer(MODELS / "fuselage_truss.toml", [("port", "z"), ("starboard", "z")])
    for fig_no, case_file, n in FIGURES:
        omega = study_case(f"{case_file}.toml").rotor.omega
        segs = segments(case_file, n, cabin.accelerance(n * omega)[0])
        fig, axes = plt.subplots(1, 2, figsize=(10, 4.6))
        rows = []
        for j, (ax, point) in enumerate(zip(axes, ("port", "starboard"))):
            z = 0j
            for label, acc in segs:
                if abs(acc[j]) < 1e-4 * max(abs(s[1][j]) for s in segs):
                    continue
                ax.plot([z.real, (z + acc[j]).real], [z.imag, (z + acc[j]).imag], lw=1.5, label=label)
                rows.append([point, label, acc[j].real, acc[j].imag])
                z += acc[j]
            ax.plot([0, z.real], [0, z.imag], "k--", lw=0.8, label=f"total |a| = {abs(z):.3g} m/s^2")
            ax.plot(z.real, z.imag, "ko", ms=4)
            ax.set_title(f"{point}", fontsize=10)
            ax.set_xlabel("Re [m/s^2]")
            ax.set_ylabel("Im [m/s^2]")
            ax.axis("equal")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        fig.suptitle(f"Fig. {fig_no}: {n}/rev vertical acceleration, {case_file}")
        fig.tight_layout()
        save_figure(fig, out / f"fig{fig_no:02d}_argand.png", dpi=130)
        plt.close(fig)
        write_csv(out / f"fig{fig_no:02d}_argand.csv", ["point", "blade-root harmonic", "re_m_s2", "im_m_s2"], rows)
        totals = [sum(s[1][j] for s in segs) for j in (0, 1)]
        print(f"Fig. {fig_no}: {n}/rev |a| port {abs(totals[0]):.4g} m/s^2, starboard {abs(totals[1]):.4g} m/s^2; "
              f"largest segments: " + ", ".join(label for label, _ in segs[:4]), flush=True)


if __name__ == "__main__":
    main()
