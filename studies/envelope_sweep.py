"""Flight envelope: the 1/rev and 4/rev vertical acceleration at the port seat over advance
ratio mu = 0 - 0.3 and thrust 0.5 - 1.5 times the weight, as contour plots.

The paper's dissimilar 4-bladed rotor (``models/cases/rotor4_asym_mu005.toml``: blade 1's
lift slope +2.5 %, so that there is a 1/rev to map; a rotor of identical blades has none),
shaft 3 deg nose down, on the proposed airframe (``models/fuselage_truss_placed.toml``,
2 % modal damping). The weight W is the rotor thrust of the paper's mu = 0.05 case at its
Table 4 controls (the periodic response of ``rotor4_mu005.toml``: 22.5 kN, C_T = 0.0072):
the paper gives the rotor's operating point, not the helicopter's mass, and its truss
(928 kg with payload and rotor) is a dynamic model of the airframe, not the weight the
rotor carries. At each point the rotor is trimmed to the thrust asked for with zero
hub roll and pitch moments (collective and both cyclics free, least control change), and
the seat vibration is that of the trimmed periodic response.

A point that fails to trim (the thrust is out of the rotor's reach, IPOPT does not
converge) is a row of the table with its reason, and a cross on the plot.

Runs on the sweep machinery (``symrotor.sweeprun``): ``OUT/envelope_sweep/`` holds one file
per finished case, so an interrupted study resumes with the same command.

Run: ``python studies/envelope_sweep.py [--out DIR] [--quick] [--workers N | --scheduler
ADDRESS] [--json]``: 7 advance ratios x 5 thrusts (``--quick``: 3 x 3). Writes
``envelope_sweep.csv``, ``envelope_sweep.png`` and ``envelope_sweep.md``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from common import CASES, MODELS, markdown_table, out_directory, read_table, run_study_sweep, write_csv
from symrotor.cases import load_case
from symrotor.conventions import G0
from symrotor.io import Progress, write_text
from symrotor.sweep import load_sweep

BASE = CASES / "rotor4_asym_mu005.toml"
WEIGHT_CASE = CASES / "rotor4_mu005.toml"
POINT = "port"
MUS = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3]
THRUSTS = [0.5, 0.75, 1.0, 1.25, 1.5]
QUICK_MUS, QUICK_THRUSTS = [0.0, 0.15, 0.3], [0.5, 1.0, 1.5]


def weight() -> float:
    """W: the mean thrust of the paper's mu = 0.05 case at Table 4's controls, N, rounded to
    0.1 N so that its last bits (which move with the BLAS threads and the compiled code) do
    not change the cases' thrusts, and with them their keys: a rerun resumes."""
    from symrotor.codegen import compiling
    from symrotor.response import solve_periodic
    with compiling(True):
        return round(float(solve_periodic(load_case(WEIGHT_CASE)).hub_harmonics()["T"][0].real), 1)


def case_text(w: float) -> str:
    """The base case: the dissimilar rotor with a thrust and zero-hub-moment trim."""
    lines = BASE.read_text().splitlines()
    body = "\n".join(line for line in lines if not line.startswith(("rotor =", "fuselage =")))
    body = body.split("[trim]")[0]
    return (f'rotor = "{MODELS / "rotor_4blade.toml"}"\nfuselage = "{MODELS / "fuselage_truss_placed.toml"}"\n'
            + body + f'[trim]\nthrust = "thrust"\nthrust_N = {w!r}\nattitude = "zero_hub_moments"\n')


def sweep_text(case: Path, w: float, mus: list, thrusts: list) -> str:
    """The sweep file: trim and seat vibration on the grid of mu and T / W."""
    return (f'case = "{case}"\nrun = "trim"\n[vibration]\npoints = ["{POINT}"]\ndamping = 0.02\n[vary.grid]\n'
            f"flight.mu = {mus!r}\ntrim.thrust_N = {[k * w for k in thrusts]!r}\n")


def plot(grid: dict, mus: list, thrusts: list, w: float, path: Path) -> None:
    """Contours of the 1/rev and 4/rev port-seat vertical acceleration (m/s^2); crosses where no trim."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), constrained_layout=True)
    m, t = np.meshgrid(mus, thrusts, indexing="ij")
    for ax, n in zip(axes, (1, 4)):
        z = grid[n]
        if np.isfinite(z).sum() >= 4:
            cs = ax.contourf(m, t, np.ma.masked_invalid(z), levels=12, cmap="viridis")
            fig.colorbar(cs, ax=ax, label=f"{n}/rev vertical acceleration, m/s$^2$")
        ok = np.isfinite(z)
        ax.plot(m[ok], t[ok], "k.", ms=3, label="trimmed")
        if (~ok).any():
            ax.plot(m[~ok], t[~ok], "rx", ms=7, label="no trim")
        ax.set_xlabel("advance ratio mu")
        ax.set_ylabel("thrust / W")
        ax.set_title(f"{n}/rev vertical at the port seat (W = {w / 1000:.1f} kN, the mu = 0.05 case's thrust)",
                     fontsize=9)
        ax.legend(fontsize=8, loc="upper left")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    ap.add_argument("--quick", action="store_true", help="3 x 3 points: a smoke test")
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    where.add_argument("--scheduler", default=None, help="a Dask scheduler's address, or local[:N]")
    ap.add_argument("--json", action="store_true", help="the summary as JSON on standard output, no progress")
    args = ap.parse_args(argv)
    if not 1 <= args.workers <= 256:
        ap.error("--workers must be in [1, 256]")
    mus, thrusts = (QUICK_MUS, QUICK_THRUSTS) if args.quick else (MUS, THRUSTS)
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    w = weight()
    stem = "envelope_sweep_quick" if args.quick else "envelope_sweep"
    case_path = out / f"{stem}_case.toml"
    write_text(case_path, case_text(w))
    sweep_path = out / f"{stem}.toml"
    write_text(sweep_path, sweep_text(case_path, w, mus, thrusts))
    sweep = load_sweep(sweep_path)
    progress = Progress(not args.json)

    def report(done, failed, total, ran, elapsed):
        progress.status(f"envelope: {done}/{total} cases, {failed} failed")

    run = run_study_sweep(sweep, out / stem, args.workers, args.scheduler, report)
    progress.close()
    if run is None:
        return 130
    rows = read_table(run.files["csv"])
    grid = {n: np.full((len(mus), len(thrusts)), np.nan) for n in (1, 4)}
    header = ["mu", "thrust_over_W", "thrust_N", "converged", "reason", "theta0_deg", "theta1c_deg", "theta1s_deg",
              "CT", *[f"{POINT}_z_{n}_{u}" for n in (1, 4) for u in ("ms2", "g")]]
    table = []
    for r in rows:
        i = mus.index(float(r["flight.mu"]))
        j = [round(k * w, 6) for k in thrusts].index(round(float(r["trim.thrust_N"]), 6))
        vals = {n: float(r[f"{POINT}_z_{n}_g"]) * G0 if r["converged"] else math.nan for n in (1, 4)}
        for n in (1, 4):
            grid[n][i, j] = vals[n]
        controls = [float(r[k]) if r["converged"] else math.nan
                    for k in ("theta0_deg", "theta1c_deg", "theta1s_deg", "CT")]
        table.append([mus[i], thrusts[j], float(r["trim.thrust_N"]), r["converged"], r["reason"], *controls,
                      *[v for n in (1, 4) for v in (vals[n], vals[n] / G0)]])
    files = {"csv": out / f"{stem}.csv", "png": out / f"{stem}.png", "md": out / f"{stem}.md"}
    write_csv(files["csv"], header, table)
    plot(grid, mus, thrusts, w, files["png"])
    failed = [r for r in table if not r[3]]
    md = (f"# Envelope: port-seat vertical acceleration (m/s^2), W = {w:.1f} N\n\n"
          + "\n\n".join(f"## {n}/rev\n\n" + markdown_table(["mu \\ T/W", *map(str, thrusts)],
                                                          [[mu, *grid[n][i]] for i, mu in enumerate(mus)])
                        for n in (1, 4))
          + f"\n\n{len(failed)} of {len(table)} points did not trim:\n\n"
          + "".join(f"- mu = {r[0]}, T/W = {r[1]}: {r[4]}\n" for r in failed))
    write_text(files["md"], md)
    result = {"weight_N": w, "points": len(table), "failed": len(failed), "ran": run.ran, "skipped": run.skipped,
              "wall_time_s": run.wall_time_s, "files": {k: str(v) for k, v in files.items()},
              "failures": [{"mu": r[0], "thrust_over_W": r[1], "reason": r[4]} for r in failed]}
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        print(md)
        print(", ".join(str(v) for v in files.values()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
