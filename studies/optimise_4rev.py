"""Lower the paper rotor's 4/rev vertical acceleration at the seats (mu = 0.15) by changing its
blades, the trim held and the blade's mass within 5 %.

The design problem is models/cases/rotor4_tuning_mu015.toml: the paper's 4-bladed rotor with
three tuning-mass stations (0.5, 0.7, 0.9 R) and a mass and flap-stiffness distribution over
three nodes, the 4/rev vertical acceleration at the port and starboard seats of the default
airframe (2 % modal damping) as the objective, every rotating blade frequency at least
0.1/rev from an integer harmonic, the blade's mass and first moment within 5 % and every
root load's peak within 1.5 times its initial value (symrotor optimize, docs/optimisation.md).

Writes ``optimise_4rev_design.csv`` (the design variables before and after),
``optimise_4rev_spectra.csv/.png`` (the seats' vertical acceleration harmonics 1..8/rev
before and after, damped and undamped airframe), ``optimise_4rev_fan.csv/.png`` (the
rotating blade frequencies against rotor speed, before and after) and
``optimise_4rev.md``; the optimised rotor and case files in ``optimise_4rev/``.

Run: ``python studies/optimise_4rev.py [--out DIR]``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from common import CASES, MODELS, markdown_table, out_directory, write_csv
from symrotor.cabin_vibration import airframe
from symrotor.cases import load_case
from symrotor.conventions import G0
from symrotor.design import designed_files, load_design
from symrotor.io import save_figure, write_text
from symrotor.models import build_blade_model
from symrotor.modes import fan_diagram
from symrotor.optimize import OptimizationProblem, optimise
from symrotor.response import solve_periodic
from symrotor.vibration import periodic_vibration, transfer_for

CASE = CASES / "rotor4_tuning_mu015.toml"
POINTS = ["port", "starboard"]
ORDERS = range(1, 9)
SPEEDS = np.linspace(0.0, 1.2, 25)


def _spectra(case, frames: dict) -> dict:
    """The seats' vertical acceleration harmonics (g) of a trimmed case, per airframe."""
    from symrotor.trim import solve_trim

    hub = solve_trim(case, case.trim).response.hub_harmonics()
    return {name: {p.point: np.abs(p.acceleration["z"]) / G0
                   for p in periodic_vibration(hub, case.rotor.omega, t, POINTS, ORDERS)} for name, t in frames.items()}


def _fan(case) -> np.ndarray:
    """Rotating frequencies (per rev of the reference speed) against rotor speed, at the trim collective."""
    from symrotor.trim import solve_trim

    theta0 = solve_trim(case, case.trim).controls.theta0
    model = build_blade_model(case.rotor.discretisation)
    modes = fan_diagram(model, case.rotor.parameters(0).vector(), theta0, SPEEDS)
    return np.array([[m.frequency for m in at] for at in modes])


def _plot_spectra(path: Path, before: dict, after: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    orders = np.array(list(ORDERS))
    for ax, point in zip(axes, POINTS):
        ax.bar(orders - 0.2, before["damped"][point], 0.4, label="paper rotor")
        ax.bar(orders + 0.2, after["damped"][point], 0.4, label="optimised")
        ax.set_yscale("log")
        ax.set_xlabel("harmonic n (n/rev)")
        ax.set_title(f"{point} seat, vertical, mu = 0.15")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("acceleration amplitude, g")
    axes[0].legend()
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


def _plot_fan(path: Path, before: np.ndarray, after: np.ndarray) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 5))
    for j in range(before.shape[1]):
        ax.plot(SPEEDS, before[:, j], "C0--", lw=1, label="paper rotor" if j == 0 else None)
        ax.plot(SPEEDS, after[:, j], "C1-", lw=1.5, label="optimised" if j == 0 else None)
    for n in range(1, 11):
        ax.plot(SPEEDS, n * SPEEDS, "k:", lw=0.6)
    ax.axvline(1.0, color="grey", lw=0.8)
    ax.set_xlabel("rotor speed / reference speed")
    ax.set_ylabel("blade frequency / reference speed (per rev)")
    ax.set_ylim(0, 12)
    ax.set_title("rotating blade frequencies in vacuum")
    ax.legend()
    save_figure(fig, path)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    out = Path(ap.parse_args().out)
    case = load_case(CASE)
    space, goal = load_design(CASE, case, tuple(POINTS))
    frame = airframe(None, case, goal.points)
    problem = OptimizationProblem(case, case.trim, space, goal, frame.transfer)
    res = optimise(problem)
    print(f"IPOPT {res.status} after {res.iterations} iterations, {res.solve_time_s:.1f} s; objective x "
          f"{res.final.objective / res.initial.objective:.4f}", flush=True)
    design_dir = out / "optimise_4rev"
    design_dir.mkdir(parents=True, exist_ok=True)
    header = f"Written by studies/optimise_4rev.py: the design IPOPT ended on ({res.status})."
    for name, text in designed_files(CASE, space, res.d, header).items():
        write_text(design_dir / name, text)
    optimised = load_case(design_dir / "case.toml")

    frames = {"damped": frame.transfer, "undamped": transfer_for(MODELS / "fuselage_truss_placed.toml", POINTS, 0.0)}
    before, after = _spectra(case, frames), _spectra(optimised, frames)
    rows = [[n, name, p, before[name][p][k], after[name][p][k], after[name][p][k] / before[name][p][k]]
            for name in frames for p in POINTS for k, n in enumerate(ORDERS)]
    header = ["n/rev", "airframe", "point", "before g", "after g", "after/before"]
    write_csv(out / "optimise_4rev_spectra.csv", header, rows)
    _plot_spectra(out / "optimise_4rev_spectra.png", before, after)

    fan0, fan1 = _fan(case), _fan(optimised)
    write_csv(out / "optimise_4rev_fan.csv", ["speed"] + [f"before {j + 1}" for j in range(fan0.shape[1])]
              + [f"after {j + 1}" for j in range(fan1.shape[1])],
              [[s, *a, *b] for s, a, b in zip(SPEEDS, fan0, fan1)])
    _plot_fan(out / "optimise_4rev_fan.png", fan0, fan1)

    design_rows = [[name, res.initial.values[name], res.final.values[name]] for name in res.final.values]
    design_rows += [["blade mass kg", res.initial.mass_kg[0], res.final.mass_kg[0]],
                    ["first moment kg m", res.initial.first_moment_kgm[0], res.final.first_moment_kgm[0]]]
    write_csv(out / "optimise_4rev_design.csv", ["variable", "before", "after"], design_rows)
    four = [row for row in rows if row[0] == 4]
    text = (f"## 4/rev vertical seat acceleration, mu = 0.15: the paper rotor and the optimised blade\n\n"
            f"IPOPT {res.status}, {res.iterations} iterations, {res.solve_time_s:.1f} s "
            f"(+ {res.build_time_s:.1f} s build), constraint violation {res.violation:.1e}.\n\n"
            + markdown_table(header, four, "{:.5g}") + "\n\n### Design\n\n"
            + markdown_table(["variable", "before", "after"], design_rows, "{:.5g}") + "\n\n### Rotating frequencies (per rev)\n\n"
            + markdown_table(["", *[f"mode {j + 1}" for j in range(len(res.final.frequencies[0]))]],
                             [["before", *res.initial.frequencies[0]], ["after", *res.final.frequencies[0]]], "{:.3f}")
            + "\n")
    write_text(out / "optimise_4rev.md", text)
    write_text(out / "optimise_4rev.json", json.dumps({"status": res.status, "iterations": res.iterations,
                                                       "objective_ratio": res.final.objective / res.initial.objective,
                                                       "initial": vars(res.initial), "final": vars(res.final)},
                                                      indent=1, default=float) + "\n")
    print(text)


if __name__ == "__main__":
    main()
