"""Fig. 11 of the paper: tip flap w/R of the 4-bladed rotor through a vertical 1 - cos gust
at mu = 0.15 (gust 25 R long, arriving 100 s after the sudden start).

The sudden-start transient has died out long before 100 s (the slowest blade mode, the
first lag mode, decays with 0.88 1/s, i.e. by e in 1.1 s), so the march starts from the
trimmed periodic state at t = 99 s on the gust clock, marches through the gust
(3.75 s at this speed) and 2 s beyond, with 2 deg steps.

Run: ``python studies/fig11_gust_tip.py [--out DIR] [--dpsi-deg D]``; writes
``fig11_gust_tip.png`` and ``fig11_gust_tip.csv``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from common import GUST_MARCH_START, march_through_gust, out_directory, write_csv  # noqa: E402
from symrotor.io import save_figure  # noqa: E402

def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    ap.add_argument("--dpsi-deg", type=float, default=None, help="output spacing, deg (default 2, quick form 4)")
    args = ap.parse_args()
    out = Path(args.out)
    case, res = march_through_gust("rotor4_gust_vertical_mu015.toml", "rotor4_mu015.toml", args.dpsi_deg,
                                   progress_bar=sys.stderr.isatty())
    t = res.t + GUST_MARCH_START
    tip = case.rotor.discretisation.tip_deflection(res.q[:, 0])["w_tip_over_R"]
    vg, _ = case.gust.velocity(t, case.flight_speed)
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, tip, lw=0.7, label="blade 1 tip w/R")
    ax2 = ax.twinx()
    ax2.plot(t, vg, color="tab:red", lw=1.0, label="gust v_g [m/s]")
    ax2.set_ylabel("v_g [m/s]", color="tab:red")
    ax.set_xlabel("time since the sudden start [s]")
    ax.set_ylabel("w_tip / R")
    ax.set_title(f"Fig. 11: tip flap through a vertical gust (V_g = {case.gust.amplitude:g} m/s), mu = 0.15")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, out / "fig11_gust_tip.png", dpi=130)
    plt.close(fig)
    write_csv(out / "fig11_gust_tip.csv", ["t_s", "w_tip_over_R_blade1", "gust_m_s", "thrust_N"],
              [[a, b, c, d] for a, b, c, d in zip(t, tip, vg, res.hub["T"])])
    before = tip[t < case.gust.onset]
    print(f"marched {t[-1] - t[0]:.2f} s ({len(t) - 1} samples) in {res.wall_time:.1f} s wall; tip w/R before the gust "
          f"{before.min():.4f}..{before.max():.4f}, peak in the gust {tip.max():.4f}; stopped: {res.stopped}")


if __name__ == "__main__":
    main()
