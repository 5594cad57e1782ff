"""Figs 12-15 of the paper: spectra of the port vertical acceleration of the 4-bladed
rotor's airframe through a vertical (Figs 12-13) and a horizontal (front, Figs 14-15)
1 - cos gust, at mu = 0.05 and 0.15.

The trimmed rotor (Table 4 collective, zero hub moments) is marched from its periodic state
at t = 99 s on the gust clock (the gust arrives 100 s after the sudden start), through the
gust and 2 s beyond (the default Radau route, output every 2 deg). The hub-load histories
are Fourier transformed over the record and passed through the truss accelerance (eq. 4,
:func:`symrotor.vibration.transient_vibration`); the
amplitude spectrum of the port vertical acceleration is drawn 0-60 Hz. The symmetric rotor
without gust has only the 4/rev line (28.3 Hz) and its multiples.

Run: ``python studies/fig12_15_gust_spectra.py [--out DIR]`` (the first run compiles the
march, under a minute); writes PNG and CSV per figure.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from common import MODELS, march_through_gust, out_directory, write_csv  # noqa: E402
from symrotor.vibration import transfer_for, transient_vibration  # noqa: E402
from symrotor.io import save_figure  # noqa: E402

FIGURES = ((12, "vertical", 0.05), (13, "vertical", 0.15), (14, "horizontal", 0.05), (15, "horizontal", 0.15))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    out = Path(ap.parse_args().out)
    cabin = transfer_for(MODELS / "fuselage_truss.toml", ["port"], zeta=0.0)  # undamped, as the paper
    for fig_no, direction, mu in FIGURES:
        tag = f"mu{int(mu * 100):03d}"
        case, res = march_through_gust(f"rotor4_gust_{direction}_{tag}.toml", f"rotor4_{tag}.toml")
        # Whole revolutions (the last sample is the first one period on), mean removed.
        point, freq, _ = transient_vibration(res.t[:-1], {k: v[:-1] for k, v in res.hub.items()}, cabin, ["port"])
        keep = freq <= 60.0
        acc = np.abs(point[0].acceleration["z"][keep])
        freq = freq[keep]
        fig, ax = plt.subplots(figsize=(8, 4))
        ax.semilogy(freq, acc, lw=0.8)
        ax.axvline(4 * case.rotor.omega / (2 * np.pi), color="0.6", ls=":", lw=0.8)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("port vertical acceleration [m/s^2]")
        ax.set_title(f"Fig. {fig_no}: {direction} gust (V_g = {case.gust.amplitude:g} m/s), mu = {mu:.2f}", fontsize=10)
        ax.grid(alpha=0.3, which="both")
        fig.tight_layout()
        save_figure(fig, out / f"fig{fig_no:02d}_gust_spectrum.png", dpi=130)
        plt.close(fig)
        write_csv(out / f"fig{fig_no:02d}_gust_spectrum.csv", ["frequency_hz", "port_z_m_s2"],
                  [[f, a] for f, a in zip(freq, acc)])
        low = acc[freq < 20].max()
        four = acc[np.argmin(np.abs(freq - 4 * case.rotor.omega / (2 * np.pi)))]
        print(f"Fig. {fig_no}: {res.t[-1] - res.t[0]:.2f} s marched ({len(res.t) - 1} samples) in {res.wall_time:.1f} s wall; peak below 20 Hz {low:.4g} m/s^2, "
              f"at 4/rev {four:.4g} m/s^2; stopped: {res.stopped}", flush=True)


if __name__ == "__main__":
    main()
