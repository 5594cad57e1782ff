"""Figs 3-6 of the paper: harmonics of one blade's root vertical shear (2- and 4-bladed
rotors, mu = 0.05, 0.10, 0.15) and of the 4-bladed rotor's thrust with one blade's lift
slope 2.5 % higher (mu = 0.05 and 0.15), at the Table 4 controls.

Run: ``python studies/fig03_06_hub_harmonics.py [--out DIR]`` (default ``out/``); writes
PNG and CSV per figure and ``hub_harmonics.md``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from common import markdown_table, out_directory, study_case, write_csv  # noqa: E402
from symrotor.io import save_figure, write_text  # noqa: E402
from symrotor.response import solve_periodic  # noqa: E402

MUS = (0.05, 0.10, 0.15)
N_SHOW = 8  # the 2-bladed cases resolve 2N + 4 = 8 harmonics


def _bars(ax, series: dict, ylabel: str) -> None:
    """Bars on a log scale; harmonics at round-off (below 1e-9 of the largest) are not drawn."""
    width = 0.8 / len(series)
    for i, (label, amp) in enumerate(series.items()):
        amp = np.asarray(amp[: N_SHOW + 1], dtype=float)
        amp = np.where(amp > 1e-9 * amp.max(), amp, np.nan)
        n = np.arange(len(amp))
        ax.bar(n + (i - (len(series) - 1) / 2) * width, amp, width, label=label)
    ax.set_yscale("log")
    ax.set_xlabel("harmonic n [per rev]")
    ax.set_ylabel(ylabel)
    ax.set_xticks(range(N_SHOW + 1))
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")


def root_shear(rotor: str, out: Path) -> list:
    series, rows = {}, []
    for mu in MUS:
        res = solve_periodic(study_case(f"{rotor}_mu{int(mu * 100):03d}.toml"))
        amp = np.abs(res.blades[0].root_harmonics(N_SHOW)["S_z"])
        series[f"mu = {mu:.2f}"] = amp
        rows.append([mu, res.ct, res.inflow] + list(amp))
    fig_no = 3 if rotor == "rotor2" else 4
    fig, ax = plt.subplots(figsize=(7, 4))
    _bars(ax, series, "|S_z| harmonic amplitude [N]")
    ax.set_title(f"Fig. {fig_no}: {rotor[-1]}-bladed rotor, root vertical shear of one blade")
    fig.tight_layout()
    save_figure(fig, out / f"fig{fig_no:02d}_root_shear_{rotor}.png", dpi=130)
    plt.close(fig)
    write_csv(out / f"fig{fig_no:02d}_root_shear_{rotor}.csv", ["mu", "CT", "lambda"] + [f"S_z_{n}_N" for n in range(N_SHOW + 1)], rows)
    return rows


def thrust_asymmetry(mu: float, out: Path) -> list:
    tag = f"mu{int(mu * 100):03d}"
    sym = solve_periodic(study_case(f"rotor4_{tag}.toml"))
    asym = solve_periodic(study_case(f"rotor4_asym_{tag}.toml"))
    t_sym, t_asym = np.abs(sym.hub_harmonics()["T"]), np.abs(asym.hub_harmonics()["T"])
    fig_no = 5 if mu < 0.1 else 6
    fig, ax = plt.subplots(figsize=(7, 4))
    _bars(ax, {"identical blades": t_sym, "blade 1: lift slope +2.5 %": t_asym}, "|T| harmonic amplitude [N]")
    ax.set_title(f"Fig. {fig_no}: 4-bladed rotor thrust, mu = {mu:.2f}")
    fig.tight_layout()
    save_figure(fig, out / f"fig{fig_no:02d}_thrust_asym_{tag}.png", dpi=130)
    plt.close(fig)
    write_csv(out / f"fig{fig_no:02d}_thrust_asym_{tag}.csv", ["n", "T_symmetric_N", "T_asymmetric_N"],
              [[n, a, b] for n, (a, b) in enumerate(zip(t_sym, t_asym))])
    return [mu, sym.ct, asym.ct, sym.inflow, asym.inflow, t_sym[1], t_asym[1], t_sym[4], t_asym[4], t_asym[1] / t_asym[4]]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    out = Path(ap.parse_args().out)
    text = []
    for rotor in ("rotor2", "rotor4"):
        rows = root_shear(rotor, out)
        text.append(f"### {rotor[-1]}-bladed rotor: C_T, lambda and one blade's root vertical shear harmonics (N)")
        text.append(markdown_table(["mu", "C_T", "lambda"] + [f"{n}/rev" for n in range(6)], [r[:9] for r in rows]))
    rows = [thrust_asymmetry(mu, out) for mu in (0.05, 0.15)]
    text.append("\n### 4-bladed rotor thrust harmonics (N): identical blades against blade 1 with lift slope +2.5 %")
    text.append(markdown_table(["mu", "C_T sym", "C_T asym", "lambda sym", "lambda asym", "1/rev sym", "1/rev asym",
                                "4/rev sym", "4/rev asym", "asym 1/rev : 4/rev"], rows))
    body = "\n\n".join(text) + "\n"
    write_text(out / "hub_harmonics.md", body)
    print(body)


if __name__ == "__main__":
    main()
