"""Manufacturing scatter: how much 1/rev a fleet of 4-bladed rotors built within tolerance
puts into the port seat, at mu = 0.05 and 0.15, and which tolerance matters most.

The paper's 4-bladed rotor (``models/rotor_4blade.toml``) at the paper's two flight cases
(``models/cases/rotor4_mu005.toml`` and ``rotor4_mu015.toml``: Table 4's controls, shaft
3 deg nose down), on the proposed airframe (``models/fuselage_truss_placed.toml``, 2 % modal
damping). A perfect rotor puts only 4/rev into the cabin; a 1/rev comes from the blades
being unlike. Each rotor of the fleet draws, independently for each of its four blades:

==========================  =========================  ==========================  ==========
blade property              tolerance band             draw                        why
==========================  =========================  ==========================  ==========
lift slope (scale)          +/- 3 %                    truncated normal, std 1 %   [1]
mass per length (scale)     +/- 0.3 %                  truncated normal, std 0.1 % [2]
pitch offset                +/- 0.15 deg               truncated normal,           [3]
                                                       std 0.05 deg
==========================  =========================  ==========================  ==========

The band is three standard deviations (a process held to +/- 3 sigma) and no blade outside
it leaves the factory (the normal is truncated at the band).

[1] The lift slope of a production blade differs from its neighbour's through the airfoil
    contour (leading-edge and trailing-edge thickness held to a few tenths of a mm on a
    0.27 m chord), the surface finish and the twist of the trailing-edge tab: a few per
    cent of a (cf. the 2.5 % of blade 1 in the paper's dissimilar case, which is a gross
    case, not the scatter of a fleet).
[2] The running mass of a composite lay-up scatters by a per cent or more, but every blade
    leaves the factory with its static moment (first mass moment about the shaft) matched
    to a master blade by balance weights: what is left is the matching tolerance, taken
    as +/- 0.3 % of the blade's mass (an assumption: the paper gives none, and makers'
    figures are not published). A uniform scale of the mass per length is that residual
    as a whole-blade error; it keeps the blade's stiffnesses, so a heavier blade also has
    slightly lower natural frequencies. It is the in-plane centrifugal imbalance,
    ``dm r_cg Omega^2`` on the hub, that rocks the airframe: this tolerance dominates,
    and the 1/rev scales in proportion to it (the response is linear in the deviations,
    R^2 below), so ``tolerance_shares.csv`` gives the sensitivities to rescale for
    another tolerance.
[3] The pitch (track) of each blade is set by its pitch-link length and tab at rigging,
    within about +/- 0.1-0.2 deg of the blade's index; 0.15 deg is a typical tracking
    tolerance before in-flight track-and-balance.

Each rotor flies at the nominal controls of the case (no retrim: the cyclic a pilot adds
for a dissimilar rotor changes the mean hub moments, not the 1/rev, to first order). The
draws are common random numbers: rotor k has the same blades at both advance ratios.

Which tolerance matters most, from the draws: the 1/rev vertical acceleration is a complex
amplitude ``a`` (amplitude and phase of the port seat's z harmonic); it is regressed
linearly (least squares, real and imaginary parts) on the twelve blade deviations. The
variance share of a tolerance is the variance (``E|.|^2`` about the mean) of the part of
``a`` its four deviations explain, ``sum_blades g_j x_j``, over that of ``a``; the shares
add up to R^2 (how linear the response is) but for the small covariances of independent
draws. Because the rotor is axisymmetric the four blades' sensitivities ``|g_j|``
of one property agree (their phases differ by 90 deg), which the table shows.
(Exact derivatives from the optimisation work, the issue's second route, are not used:
this study gives the shares from the draws only.)

Runs on the sweep machinery (``symrotor.sweeprun``): ``OUT/sweep/`` holds one file per
finished case, so an interrupted study resumes where it stopped with the same command.

Run: ``python studies/tolerance_montecarlo.py [--out DIR] [--rotors N] [--quick]
[--workers N | --scheduler ADDRESS] [--json]``; default 1000 rotors (2000 cases);
``--quick`` 24 rotors. Writes ``tolerance_montecarlo.csv`` (one row per rotor and mu),
``tolerance_montecarlo.png`` (histograms, m/s^2 and g) and ``tolerance_shares.csv``
(variance shares and sensitivities), ``tolerance_montecarlo.md`` and, with ``--json``, the
summary on standard output.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tomllib
from pathlib import Path

import numpy as np

from common import CASES, MODELS, markdown_table, out_directory, read_table, run_study_sweep, write_csv
from symrotor.conventions import G0
from symrotor.io import Progress, write_text
from symrotor.sweep import load_sweep
from symrotor.sweeprun import run_sweep

#: The flight cases and their advance ratios.
FLIGHTS = {0.05: CASES / "rotor4_mu005.toml", 0.15: CASES / "rotor4_mu015.toml"}
#: Each tolerance: the sweep parameter of blade K, its draw (mean, std, band) and unit.
TOLERANCES = {
    "lift_slope": ("blades.{k}.scale.lift_slope", 1.0, 0.01, 0.03, "fraction"),
    "mass_per_length": ("blades.{k}.scale.mass_per_length", 1.0, 0.001, 0.003, "fraction"),
    "pitch_offset": ("blades.{k}.pitch_offset_deg", 0.0, 0.05, 0.15, "deg"),
}
BLADES = (1, 2, 3, 4)
POINT = "port"
#: Rotors of the full study and of --quick.
ROTORS, QUICK_ROTORS = 1000, 24
SEED = 2026


def sweep_text(rotors: int) -> str:
    """The sweep file: the two flight cases zipped, ``rotors`` draws of the twelve deviations."""
    raw = {mu: tomllib.loads(path.read_text()) for mu, path in FLIGHTS.items()}
    base = FLIGHTS[0.05]
    lines = [f'case = "{base}"', 'run = "response"', f"seed = {SEED}", f"samples = {rotors}", "",
             "[vibration]", f'points = ["{POINT}"]', f'fuselage = "{MODELS / "fuselage_truss_placed.toml"}"',
             "damping = 0.02", "", "[vary.zip]"]
    lines.append("flight.mu = [" + ", ".join(repr(mu) for mu in raw) + "]")
    for key in ("theta0_deg", "theta1c_deg", "theta1s_deg"):
        lines.append(f"controls.{key} = [" + ", ".join(repr(float(r["controls"][key])) for r in raw.values()) + "]")
    lines += ["", "[vary.random]"]
    for name, (param, mean, std, band, _) in TOLERANCES.items():
        for k in BLADES:
            lines.append(f'{param.format(k=k)} = {{ distribution = "truncnorm", mean = {mean!r}, std = {std!r}, '
                         f'low = {mean - band!r}, high = {mean + band!r} }}')
    return "\n".join(lines) + "\n"


def deviation_names() -> list[tuple[str, int, str]]:
    """``(tolerance, blade, parameter)`` of the twelve deviations, in the regression's order."""
    return [(name, k, spec[0].format(k=k)) for name, spec in TOLERANCES.items() for k in BLADES]


def one_per_rev(rows: list[dict]) -> dict:
    """The rows of each mu: deviations (n, 12), complex 1/rev a (m/s^2) and amplitude."""
    out = {}
    for mu in FLIGHTS:
        sel = [r for r in rows if math.isclose(float(r["flight.mu"]), mu) and r["converged"]]
        x = np.array([[float(r[p]) - TOLERANCES[t][1] for t, _, p in deviation_names()] for r in sel])
        amp = np.array([float(r[f"{POINT}_z_1_g"]) for r in sel]) * G0
        phase = np.radians([float(r[f"{POINT}_z_1_phase_deg"]) for r in sel])
        out[mu] = {"x": x, "a": amp * np.exp(1j * phase), "amp": amp, "rotor": [int(r["index"]) for r in sel]}
    return out


def variance_shares(x: np.ndarray, a: np.ndarray) -> dict:
    """Linear least squares of complex ``a`` on the deviations ``x``: sensitivities, shares, R^2."""
    design = np.column_stack([np.ones(len(a)), x - x.mean(axis=0)])
    coef, *_ = np.linalg.lstsq(design, a, rcond=None)
    g = coef[1:]
    total = np.mean(np.abs(a - a.mean()) ** 2)
    resid = np.mean(np.abs(a - design @ coef) ** 2)
    names = deviation_names()
    xc = x - x.mean(axis=0)
    shares = {}
    for t in TOLERANCES:
        mine = [j for j, (tt, _, _) in enumerate(names) if tt == t]
        shares[t] = float(np.mean(np.abs(xc[:, mine] @ g[mine]) ** 2) / total)
    sens = {t: [float(abs(gj)) for gj, (tt, _, _) in zip(g, names) if tt == t] for t in TOLERANCES}
    return {"shares": shares, "sensitivity": sens, "r2": float(1 - resid / total)}


def summary(data: dict) -> dict:
    """Statistics of the 1/rev amplitude (m/s^2) and the shares, per mu."""
    out = {}
    for mu, d in data.items():
        amp = d["amp"]
        p = np.percentile(amp, [5, 50, 95, 99])
        out[mu] = {"rotors": int(amp.size), "mean_ms2": float(amp.mean()), "std_ms2": float(amp.std(ddof=1)),
                   "p5_ms2": float(p[0]), "p50_ms2": float(p[1]), "p95_ms2": float(p[2]), "p99_ms2": float(p[3]),
                   "max_ms2": float(amp.max()), **variance_shares(d["x"], d["a"])}
    return out


def plot(data: dict, stats: dict, path: Path) -> None:
    """Histograms of the 1/rev vertical acceleration at the port seat, one panel per mu."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(data), figsize=(11, 4.2), constrained_layout=True)
    for ax, (mu, d) in zip(np.atleast_1d(axes), data.items()):
        s = stats[mu]
        ax.hist(d["amp"], bins=40, color="tab:blue", alpha=0.8)
        for key, style in (("p50_ms2", "-"), ("p95_ms2", "--")):
            ax.axvline(s[key], color="k", ls=style, lw=1, label=f"{key[:3]} {s[key]:.3f} m/s$^2$")
        ax.set_xlabel(r"1/rev vertical acceleration at the port seat, m/s$^2$")
        ax.set_ylabel("rotors")
        top = ax.secondary_xaxis("top", functions=(lambda v: v / G0, lambda v: v * G0))
        top.set_xlabel("g")
        share = ", ".join(f"{t} {v:.0%}" for t, v in s["shares"].items())
        ax.set_title(f"mu = {mu}: {s['rotors']} rotors\nvariance shares: {share}", fontsize=9)
        ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_outputs(out: Path, data: dict, stats: dict) -> dict:
    """The CSVs, the PNG and the Markdown summary; their paths."""
    names = deviation_names()
    header = ["rotor", "mu", *[p for _, _, p in names], f"{POINT}_z_1_ms2", f"{POINT}_z_1_g", f"{POINT}_z_1_phase_deg"]
    rows = []
    for mu, d in data.items():
        for k, rotor in enumerate(d["rotor"]):
            a = d["a"][k]
            rows.append([rotor, mu, *[float(v + TOLERANCES[t][1]) for v, (t, _, _) in zip(d["x"][k], names)],
                         float(abs(a)), float(abs(a) / G0), float(math.degrees(math.atan2(a.imag, a.real)))])
    files = {"csv": out / "tolerance_montecarlo.csv", "png": out / "tolerance_montecarlo.png",
             "shares": out / "tolerance_shares.csv", "md": out / "tolerance_montecarlo.md"}
    write_csv(files["csv"], header, rows)
    share_rows = [[mu, t, s["shares"][t], *s["sensitivity"][t], TOLERANCES[t][4], s["r2"]]
                  for mu, s in stats.items() for t in TOLERANCES]
    write_csv(files["shares"], ["mu", "tolerance", "variance_share", *[f"blade{k}_sensitivity_ms2_per_unit"
                                                                        for k in BLADES], "unit", "r2"], share_rows)
    plot(data, stats, files["png"])
    table = [[mu, s["rotors"], s["mean_ms2"], s["std_ms2"], s["p5_ms2"], s["p50_ms2"], s["p95_ms2"], s["p99_ms2"],
              s["max_ms2"], *[s["shares"][t] for t in TOLERANCES], s["r2"]] for mu, s in stats.items()]
    md = ("# Manufacturing tolerance Monte Carlo: 1/rev vertical acceleration at the port seat (m/s^2)\n\n"
          + markdown_table(["mu", "rotors", "mean", "std", "p5", "p50", "p95", "p99", "max",
                            *[f"share {t}" for t in TOLERANCES], "R^2"], table) + "\n")
    write_text(files["md"], md)
    return {k: str(v) for k, v in files.items()}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    ap.add_argument("--rotors", type=int, default=None, help=f"rotors drawn (default {ROTORS}; --quick {QUICK_ROTORS})")
    ap.add_argument("--quick", action="store_true", help=f"{QUICK_ROTORS} rotors: a smoke test, not the result")
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    where.add_argument("--scheduler", default=None, help="a Dask scheduler's address, or local[:N]")
    ap.add_argument("--json", action="store_true", help="the summary as JSON on standard output, no progress")
    args = ap.parse_args(argv)
    rotors = args.rotors or (QUICK_ROTORS if args.quick else ROTORS)
    if not 10 <= rotors <= 10**6 or not 1 <= args.workers <= 256:
        ap.error("--rotors must be in [10, 1e6] and --workers in [1, 256]")
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    name = "tolerance_sweep.toml" if rotors == ROTORS else f"tolerance_sweep_{rotors}.toml"
    sweep_path = out / name
    write_text(sweep_path, sweep_text(rotors))
    sweep = load_sweep(sweep_path)
    progress = Progress(not args.json)

    def report(done, failed, total, ran, elapsed):
        rate = f"{ran / elapsed:.3g} cases/s" if ran and elapsed > 0 else "-- cases/s"
        progress.status(f"tolerance Monte Carlo: {done}/{total} cases, {failed} failed, {rate}")

    run = run_study_sweep(sweep, out / sweep_path.stem, args.workers, args.scheduler, report)
    progress.close()
    if run is None:
        return 130
    rows = read_table(run.files["csv"])
    data = one_per_rev(rows)
    stats = summary(data)
    files = write_outputs(out, data, stats)
    result = {"rotors": rotors, "cases": run.total, "ran": run.ran, "skipped": run.skipped, "failed": run.failed,
              "wall_time_s": run.wall_time_s, "by_mu": {str(mu): s for mu, s in stats.items()}, "files": files}
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        print(Path(files["md"]).read_text())
        print(f"{run.total} cases ({run.ran} run now, {run.skipped} already done, {run.failed} failed); "
              + ", ".join(files.values()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
