"""How the Radau route's stage tolerance shows in the gust cabin spectra (Fig. 14).

The horizontal-gust march of Fig. 14 (4-bladed rotor, mu = 0.05, 10 m/s front gust) is
run by several routes; each route's port vertical acceleration spectrum (undamped truss,
as the paper) is compared line by line with a converged reference, Newmark at 0.5 deg.
The residual a Radau step leaves below its tolerance is broadband noise in the hub loads,
and the undamped airframe modes pick out of it what lies at their frequencies, so the
weak lines of the spectrum are where a loose tolerance shows (docs/theory.md, section 13).

For each route: the largest and the median distance from the reference, in decades, over
the lines above 1e-3 of the largest, and the amplitudes at four weak lines. (The speed of
the routes is measured in studies/benchmarks/march_benchmark.py.)

Run: ``python studies/radau_tolerance.py [--out DIR] [--radau-steps DEG[:J] ...]`` (about
two minutes once the code is compiled; ``--radau-steps`` adds the Radau route at those
steps, at the default tolerance); writes ``radau_tolerance.csv`` (the spectra), ``radau_tolerance_summary.csv``
and ``radau_tolerance.png``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from common import MODELS, march_through_gust, markdown_table, out_directory, radau_options, write_csv  # noqa: E402
from symrotor.io import save_figure  # noqa: E402
from symrotor.newmark_block import NewmarkBlockOptions  # noqa: E402
from symrotor.radau import RadauOptions  # noqa: E402
from symrotor.vibration import transfer_for, transient_vibration  # noqa: E402

GUST, TRIM = "rotor4_gust_horizontal_mu005.toml", "rotor4_mu005.toml"
REFERENCE = "Newmark 0.5 deg"
#: label -> (output step, deg; march options)
ROUTES = {
    REFERENCE: (0.5, {"method": "implicit"}),
    "Newmark 2 deg": (2.0, {"method": "implicit"}),
    "Newmark 2 deg, generated step loop": (2.0, {"method": "implicit_block"}),
    "Newmark 2 deg, generated step loop, tol 1e-8": (2.0, {"method": "implicit_block",
                                                           "newmark_block": NewmarkBlockOptions(tol=1e-8)}),
    "Radau 24 deg, tol 1e-6": (2.0, {"method": "radau", "radau": RadauOptions(corrections=5, tol=1e-6)}),
    "Radau 24 deg, tol 1e-7": (2.0, {"method": "radau", "radau": RadauOptions(corrections=6, tol=1e-7)}),
    "Radau 24 deg, tol 1e-8 (default)": (2.0, {"method": "radau"}),
    "Radau 24 deg, tol 1e-9": (2.0, {"method": "radau", "radau": RadauOptions(corrections=10, tol=1e-9)}),
}
WEAK_LINES_HZ = (11.02, 28.5, 49.56, 58.47)


def hub_record(dpsi_deg: float, options: dict) -> tuple[np.ndarray, dict]:
    """The march's times (s) and hub loads (N, N m) on 2 deg samples."""
    _, res = march_through_gust(GUST, TRIM, dpsi_deg=dpsi_deg, **options)
    every = int(round(2.0 / dpsi_deg))
    return res.t[::every], {k: v[::every] for k, v in res.hub.items()}


def port_spectrum(cabin, t: np.ndarray, hub: dict, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies (Hz, to 60) and port vertical amplitudes (m/s^2) of the first ``samples``."""
    point, freq, _ = transient_vibration(t[:samples], {k: v[:samples] for k, v in hub.items()}, cabin, ["port"])
    keep = freq <= 60.0
    return freq[keep], np.abs(point[0].acceleration["z"][keep])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    ap.add_argument("--radau-steps", nargs="*", default=[], metavar="DEG[:J]",
                    help="also the Radau route with these steps, deg, each optionally with the steps that share "
                         "a Newton matrix (36:1); default tolerance")
    args = ap.parse_args()
    out = Path(args.out)
    extra = [radau_options(spec) for spec in args.radau_steps]
    routes = ROUTES | {f"Radau {o.step_deg:g} deg, matrix every {o.jacobian_every}, tol {o.tol:g}":
                       (2.0, {"method": "radau", "radau": o}) for o in extra}
    cabin = transfer_for(MODELS / "fuselage_truss.toml", ["port"], zeta=0.0)
    records = {label: hub_record(dpsi, options) for label, (dpsi, options) in routes.items()}
    # One record length for all: a march's duration is not a whole number of fine steps, so
    # the routes' sample counts differ by one or two, which would move every spectral line.
    samples = min(len(t) for t, _ in records.values()) - 1
    spectra = {}
    for label, (t, hub) in records.items():
        freq, spectra[label] = port_spectrum(cabin, t, hub, samples)
    ref = spectra[REFERENCE]
    strong = ref > 1e-3 * ref.max()
    lines = [int(np.argmin(np.abs(freq - f))) for f in WEAK_LINES_HZ]
    header = ["route", "max distance [decades]", "median distance [decades]"] + \
             [f"{freq[i]:.2f} Hz [m/s^2]" for i in lines]
    rows = []
    for label, amp in spectra.items():
        d = np.abs(np.log10(amp[strong]) - np.log10(ref[strong]))
        rows.append([label, float(d.max()), float(np.median(d))] + [float(amp[i]) for i in lines])
    print(markdown_table(header, rows))
    write_csv(out / "radau_tolerance_summary.csv", header, rows)
    write_csv(out / "radau_tolerance.csv", ["frequency_hz"] + [f"{k} port_z_m_s2" for k in spectra],
              [[f] + [spectra[k][i] for k in spectra] for i, f in enumerate(freq)])
    fig, ax = plt.subplots(figsize=(8, 4))
    for label, amp in spectra.items():
        ax.semilogy(freq, amp, lw=0.7, label=label)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("port vertical acceleration [m/s^2]")
    ax.set_title("Fig. 14 march (horizontal gust, mu = 0.05) by route and stage tolerance", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, out / "radau_tolerance.png", dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    main()
