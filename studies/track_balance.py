"""Track and balance of the paper's dissimilar rotor: which adjustment cancels how much of the
1/rev at the seats, in hover and at mu = 0.05, 0.10 and 0.15 together; and which blade is off,
identified from the seats' 1/rev alone.

The rotor is models/cases/rotor4_asym_design_mu015.toml (blade 1's lift slope +2.5 %, a trim
tab and a tip balance-weight station at their neutral values), trimmed at every condition to
the same thrust and zero hub moments. The adjustments (symrotor balance, docs/optimisation.md):
pitch links (deg), trim tabs (cm0) and tip weights (kg), each alone and all together, from exact
influence coefficients, confirmed by nonlinear trims. The identification fits one blade's error
(lift slope or pitch) to the odd rotor's 1/rev at mu = 0.05 and 0.15, noise-free and with 5 %
noise (10 draws).

Writes ``track_balance.csv/.png`` (the 1/rev vertical acceleration at both seats per condition:
as built and after each adjustment), ``track_balance_adjustments.csv``,
``track_balance_identify.csv`` and ``track_balance.md``.

Run: ``python studies/track_balance.py [--out DIR]``.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np

from common import CASES, markdown_table, out_directory, write_csv
from symrotor.balance import balance, identify
from symrotor.cabin_vibration import airframe
from symrotor.cases import load_case
from symrotor.conventions import G0
from symrotor.io import save_figure, write_text

CASE = CASES / "rotor4_asym_design_mu015.toml"
POINTS = ("port", "starboard")
MUS = [0.0, 0.05, 0.10, 0.15]
KINDS = ["pitch", "tab", "weight"]
#: The identification: the conditions it uses (of MUS), the noise and the number of noisy draws.
ID_MUS, NOISE, DRAWS = [0.05, 0.15], 0.05, 10


def _plot(path: Path, rows: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    labels = list(rows)
    width = 0.8 / len(labels)
    for ax, (j, point) in zip(axes, enumerate(POINTS)):
        for k, label in enumerate(labels):
            ax.bar(np.arange(len(MUS)) + (k - (len(labels) - 1) / 2) * width,
                   [v[j] for v in rows[label]], width, label=label)
        ax.set_xticks(range(len(MUS)), [f"mu {m:g}" for m in MUS])
        ax.set_yscale("log")
        ax.set_title(f"{point} seat, 1/rev vertical")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("acceleration amplitude, g")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    out = Path(ap.parse_args().out)
    case = load_case(CASE)
    transfer = airframe(None, case, POINTS).transfer
    res = balance(case, case.trim, MUS, KINDS, transfer, POINTS)
    g = lambda values: [list(np.abs(v) / G0) for v in values]  # noqa: E731
    bars = {"as built": g(res.before), **{f"{k} alone": g(v["after"]) for k, v in res.by_kind.items()},
            "all three": g(res.after)}
    rows = [[m, label, *bars[label][c]] for c, m in enumerate(MUS) for label in bars]
    write_csv(out / "track_balance.csv", ["mu", "rotor", "port g", "starboard g"], rows)
    _plot(out / "track_balance.png", bars)
    adj_rows = [[kind, "all three", *res.adjustments[kind]] for kind in KINDS]
    adj_rows += [[kind, "alone", *v["adjustment"]] for kind, v in res.by_kind.items()]
    adj_header = ["adjustment", "with", *[f"blade {b + 1}" for b in range(case.rotor.n_blades)]]
    write_csv(out / "track_balance_adjustments.csv", adj_header, adj_rows)
    removed = [[label, *[100 * (1 - np.linalg.norm(bars[label][c]) / np.linalg.norm(bars["as built"][c]))
                          for c in range(len(MUS))]] for label in bars if label != "as built"]

    # Identification: the odd rotor's 1/rev as the measurement, the nominal rotor as the model.
    nominal = replace(case, rotor=replace(case.rotor, blades=(case.rotor.blades[1],) * case.rotor.n_blades))
    measured = [np.array(res.before[MUS.index(m)]) for m in ID_MUS]
    id_rows = []
    clean = identify(nominal, case.trim, ID_MUS, measured, transfer, POINTS, kinds=("lift_slope", "pitch"))
    id_rows.append(["noise-free", clean[0].blade, clean[0].kind, clean[0].error, clean[0].residual])
    rng = np.random.default_rng(2026)
    found = []
    for _ in range(DRAWS):
        noisy = [m * (1 + NOISE * (rng.standard_normal(m.shape) + 1j * rng.standard_normal(m.shape)))
                 for m in measured]
        best = identify(nominal, case.trim, ID_MUS, noisy, transfer, POINTS, kinds=("lift_slope", "pitch"), fits=1)[0]
        found.append((best.blade, best.kind, best.error))
        id_rows.append([f"{NOISE:.0%} noise", best.blade, best.kind, best.error, best.residual])
    write_csv(out / "track_balance_identify.csv", ["measurement", "blade", "kind", "error", "residual"], id_rows)
    right = [e for b, k, e in found if (b, k) == (1, "lift_slope")]
    text = ("## Track and balance of the dissimilar rotor (blade 1 lift slope +2.5 %)\n\n"
            "1/rev vertical acceleration at the seats, g:\n\n"
            + markdown_table(["mu", "rotor", "port g", "starboard g"], rows, "{:.5f}")
            + "\n\nShare of the 1/rev removed, %:\n\n"
            + markdown_table(["adjustment", *[f"mu {m:g}" for m in MUS]], removed, "{:.1f}")
            + "\n\nAdjustments (pitch deg, tab cm0, weight kg):\n\n" + markdown_table(adj_header, adj_rows, "{:+.4f}")
            + f"\n\nIdentification from the 1/rev alone: noise-free blade {clean[0].blade} {clean[0].kind} "
              f"error {clean[0].error:+.6f} (planted +0.025), residual {clean[0].residual:.1e}; with "
              f"{NOISE:.0%} noise, {len(right)} of {DRAWS} draws name blade 1's lift slope, error "
              + (f"{np.mean(right):+.4f} +- {np.std(right):.4f}" if right else "n/a") + ".\n")
    write_text(out / "track_balance.md", text)
    print(text)


if __name__ == "__main__":
    main()
