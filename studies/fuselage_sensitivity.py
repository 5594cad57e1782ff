"""How Tables 5-6 depend on the airframe: the 1/rev and 4/rev vertical cabin acceleration
(g, port and starboard) of the 4-bladed rotor with one blade's lift slope +2.5 % at
mu = 0.05 and 0.15, as the airframe's lowest elastic modes move and with modal damping 0-4 %.

Stiffness sweeps, for the shipped truss (``fuselage_truss.toml``) and the proposed one
(``fuselage_truss_placed.toml``): the tail-boom tubes (section ``boom``), the cabin and
engine-bay frames (``frame``) or the pylon and engine mounts (``mast`` and ``strut``) get
their own material with E and G times s, s = 1/16 ... 16, density unchanged (so the 420 kg
of structure keeps its distribution);
and every section at once, which moves every elastic frequency by sqrt(s) with the same
mode shapes, so that sweep is the base truss's H_A(n Omega / sqrt(s)) (exact, tested).
The rigid airframe (the mass line) is every modulus times 1e6: elastic modes above 6 kHz.
Damping sweep: modal damping ratio 0-4 % of both trusses. The rotor's hub-load harmonics
are solved once per case and reused for every airframe.

Run: ``python studies/fuselage_sensitivity.py [--out DIR]``; writes
``fuselage_sensitivity_shipped.png``/``.csv``, ``fuselage_sensitivity_placed.png``/``.csv``,
``fuselage_damping.png``/``.csv`` and ``fuselage_sensitivity.md``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # hundreds of small dense eigensolves: threads only contend

import argparse  # noqa: E402
import copy  # noqa: E402
import tomllib  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from common import CASES, MODELS, markdown_table, out_directory, write_csv  # noqa: E402
from symrotor.cabin import CabinTransfer, hub_load_vector  # noqa: E402
from symrotor.cases import load_case  # noqa: E402
from symrotor.conventions import G0  # noqa: E402
from symrotor.fe.model import parse_fuselage  # noqa: E402
from symrotor.io import write_text  # noqa: E402
from symrotor.response import solve_periodic  # noqa: E402
from table05_06_cabin import PAPER  # noqa: E402

TRUSSES = {"shipped": "fuselage_truss.toml", "placed": "fuselage_truss_placed.toml"}
#: Stiffness knobs: the sections whose E and G are scaled (None: every section).
KNOBS = {"tail boom": ("boom",), "cabin frames": ("frame",), "pylon and mounts": ("mast", "strut"),
         "whole airframe": None}
SCALES = np.geomspace(1 / 16, 16, 33)
WHOLE_SCALES = np.geomspace(1 / 16, 16, 401)  # cheap: one truss at mapped frequencies
ZETAS = np.linspace(0.0, 0.04, 17)
SWEEP_ZETAS = (0.0, 0.02)  # undamped as the paper, 2 % as the vibration command
RIGID = 1e6
OUTPUTS = [("port", "z"), ("starboard", "z")]
MUS = (0.05, 0.15)
N_FREQ = 12
#: A variant counts as plausible when none of its elastic modes lies this close to 1/rev,
#: 2/rev or 4/rev (the usual separation margin; the proposed truss keeps 17 %).
PLAUSIBLE_MARGIN = 0.10


def hub_harmonics() -> tuple[float, dict]:
    """Rotor speed and the six hub-load harmonics of each case: {(mu, 'asym'|'sym'): loads}."""
    loads = {}
    for mu in MUS:
        for rotor in ("asym", "sym"):
            case = load_case(CASES / f"rotor4_{'asym_' if rotor == 'asym' else ''}mu{int(mu * 100):03d}.toml")
            loads[(mu, rotor)] = solve_periodic(case).hub_harmonics()
    return case.rotor.omega, loads


def modal_split(cabin: CabinTransfer, omega: float, loads: np.ndarray, count: int = 3) -> list[tuple]:
    """The ``count`` elastic modes that add most to the first output's acceleration at
    ``omega`` (undamped): (frequency Hz, |contribution| g), and the rigid-body part (g)."""
    phi_o, phi_i = cabin.modes.shapes[cabin.outputs[0]], cabin.modes.shapes[cabin.inputs]
    wr = cabin.modes.omega
    part = phi_o * (phi_i.T @ loads)
    el = np.arange(len(wr)) >= cabin.modes.n_rigid
    part[el] *= -omega**2 / (wr[el] ** 2 - omega**2)
    top = np.argsort(-np.abs(np.where(el, part, 0.0)))[:count]
    return [(wr[r] / (2 * np.pi), abs(part[r]) / G0) for r in top], abs(part[~el].sum()) / G0


def stiffened(raw: dict, sections, factor: float) -> dict:
    """``raw`` with ``sections`` (all when None) on their own material with E and G times ``factor``."""
    raw = copy.deepcopy(raw)
    for name in raw["sections"] if sections is None else sections:
        sec = raw["sections"][name]
        mat = dict(raw["materials"][sec["material"]])
        mat["E"] *= factor
        mat["G"] *= factor
        raw["materials"][f"{name}_scaled"] = mat
        raw["sections"][name] = dict(sec, material=f"{name}_scaled")
    return raw


def levels(cabin: CabinTransfer, omega: float, loads: dict, freq_scale=1.0) -> dict:
    """{(mu, n): (port, starboard) g} of the asymmetric rotor; the airframe's frequencies
    times ``freq_scale`` (an array gives one row per value)."""
    out = {}
    for mu in MUS:
        for n in (1, 4):
            w = n * omega / np.atleast_1d(freq_scale)
            acc = cabin.accelerance(w) @ hub_load_vector(loads[(mu, "asym")], n)
            out[(mu, n)] = np.abs(acc) / G0
    return out


def margins(freq: np.ndarray, rev: float, orders=(1, 2, 4, 8)) -> np.ndarray:
    """Relative distance of each frequency from the nearest of the ``orders`` x 1/rev."""
    lines = rev * np.array(orders)
    return np.min(np.abs(freq[:, None] / lines[None, :] - 1), axis=1)


def sweep(raw: dict, omega: float, loads: dict) -> list[dict]:
    """Every stiffness variant of one truss: frequencies, the clearance of all its elastic
    modes from 1, 2 and 4/rev, and the levels at each sweep damping."""
    rev = omega / (2 * np.pi)
    rows = []
    for knob, sections in KNOBS.items():
        if sections is None:  # exact frequency scaling of the base truss
            for zeta in SWEEP_ZETAS:
                cabin = CabinTransfer(parse_fuselage(raw, "base"), OUTPUTS, zeta=zeta)
                lv = levels(cabin, omega, loads, np.sqrt(WHOLE_SCALES))
                f = cabin.modes.frequencies_hz[6:6 + N_FREQ]
                for i, s in enumerate(WHOLE_SCALES):
                    every = np.sqrt(s) * cabin.modes.frequencies_hz[6:]
                    rows.append(dict(knob=knob, scale=s, zeta=zeta, freq=np.sqrt(s) * f, n60=int(np.sum(every < 60)),
                                     clear=margins(every, rev, (1, 2, 4)).min(),
                                     levels={k: v[i] for k, v in lv.items()}))
            continue
        for s in SCALES:
            model = parse_fuselage(stiffened(raw, sections, s), f"{knob} x {s:.3g}")
            for zeta in SWEEP_ZETAS:
                cabin = CabinTransfer(model, OUTPUTS, zeta=zeta)
                f = cabin.modes.frequencies_hz[6:]
                rows.append(dict(knob=knob, scale=s, zeta=zeta, freq=f[:N_FREQ], n60=int(np.sum(f < 60)),
                                 clear=margins(f, rev, (1, 2, 4)).min(),
                                 levels={k: v[0] for k, v in levels(cabin, omega, loads).items()}))
    return rows


def rigid_levels(raw: dict, omega: float, loads: dict) -> dict:
    cabin = CabinTransfer(parse_fuselage(stiffened(raw, None, RIGID), "rigid"), OUTPUTS)
    return {k: v[0] for k, v in levels(cabin, omega, loads).items()}


def plot_sweep(rows: list[dict], rigid: dict, rev: float, target: Path, title: str) -> None:
    import matplotlib.pyplot as plt

    from symrotor.io import save_figure

    fig, axes = plt.subplots(3, len(KNOBS), figsize=(16, 9.5), sharex=True, sharey="row")
    colours = {0.05: "tab:blue", 0.15: "tab:red"}
    for j, knob in enumerate(KNOBS):
        sel = [r for r in rows if r["knob"] == knob]
        s = np.array([r["scale"] for r in sel if r["zeta"] == 0.0])
        ax = axes[0, j]
        for n in (1, 2, 4, 8):
            ax.axhspan(0.85 * n * rev, 1.15 * n * rev, color="0.9", lw=0)
            ax.axhline(n * rev, color="0.6", lw=0.7, ls=":")
            ax.annotate(f"{n}/rev", (s[0], n * rev), fontsize=7, color="0.4", va="bottom")
        freq = np.array([r["freq"] for r in sel if r["zeta"] == 0.0])
        ax.semilogx(s, freq[:, :8], color="k", lw=0.9)
        ax.set_ylim(0, 62)
        ax.set_title(f"{knob}: E, G times s", fontsize=9)
        for i, n in enumerate((1, 4)):
            ax = axes[1 + i, j]
            for mu in MUS:
                c = colours[mu]
                for zeta, lw, alpha in ((0.02, 1.3, 1.0), (0.0, 0.7, 0.45)):
                    lv = np.array([r["levels"][(mu, n)] for r in sel if r["zeta"] == zeta])
                    label = f"mu {mu}, zeta {zeta:.0%}" if j == 0 else None
                    ax.semilogy(s, lv[:, 0], color=c, lw=lw, alpha=alpha, label=label and f"port, {label}")
                    if zeta:
                        ax.semilogy(s, lv[:, 1], color=c, lw=lw, ls="--", label=label and f"starboard, {label}")
                ax.axhline(rigid[(mu, n)][0], color=c, ls="-.", lw=1.0,
                           label=f"rigid airframe, port, mu {mu}" if j == 0 else None)
            ax.set_ylim(1e-4 if n == 4 else 3e-3, 3.0)
            ax.set_ylabel(f"{n}/rev vertical acceleration [g]" if j == 0 else "")
    for ax in axes[:, :].ravel():
        ax.axvline(1.0, color="0.3", lw=0.7, ls=":")
        ax.grid(alpha=0.3, which="both")
    axes[0, 0].set_ylabel("lowest 8 elastic modes [Hz]")
    for ax in axes[-1]:
        ax.set_xlabel("stiffness scale s [-] (s = 1: the truss as in its file)")
    fig.legend(*axes[1, 0].get_legend_handles_labels(), loc="lower center", ncol=4, fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    save_figure(fig, target, dpi=120)
    plt.close(fig)


def plot_damping(data: dict, rigid: dict, target: Path) -> None:
    import matplotlib.pyplot as plt

    from symrotor.io import save_figure

    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    styles = {"shipped": "0.35", "placed": "tab:green"}
    for i, n in enumerate((1, 4)):
        for j, mu in enumerate(MUS):
            ax = axes[i, j]
            for truss, colour in styles.items():
                lv = np.array([d[(mu, n)] for d in data[truss]])
                ax.semilogy(100 * ZETAS, lv[:, 0], color=colour, label=f"{truss}, port")
                ax.semilogy(100 * ZETAS, lv[:, 1], color=colour, ls="--", label=f"{truss}, starboard")
                ax.axhline(rigid[truss][(mu, n)][0], color=colour, ls="-.", lw=0.9, label=f"rigid airframe ({truss} masses), port")
            ax.axhline(PAPER[(mu, n)][0], color="k", ls=":", lw=1.0, label="paper (undamped), port")
            ax.set_title(f"{n}/rev, mu = {mu}", fontsize=9)
            ax.set_ylabel("vertical acceleration [g]")
            ax.grid(alpha=0.3, which="both")
    for ax in axes[-1]:
        ax.set_xlabel("modal damping ratio zeta [% of critical]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Cabin vertical acceleration against modal damping (asymmetric 4-bladed rotor)", fontsize=10)
    fig.tight_layout()
    save_figure(fig, target, dpi=120)
    plt.close(fig)


def sweep_csv(rows: list[dict], rigid: dict) -> tuple[list, list]:
    header = (["knob", "scale", *[f"f{k + 1}_hz" for k in range(N_FREQ)], "modes_below_60hz",
               "clearance_from_1_2_4rev", "zeta", "mu"]
              + [f"{p}_{n}rev_g" for n in (1, 4) for p in ("port", "starboard")])
    out = []
    for r in rows:
        for mu in MUS:
            out.append([r["knob"], float(r["scale"]), *map(float, r["freq"]), r["n60"], float(r["clear"]), r["zeta"], mu,
                        *[float(v) for n in (1, 4) for v in r["levels"][(mu, n)]]])
    for mu in MUS:
        out.append(["rigid", RIGID, *[""] * N_FREQ, 0, "", 0.0, mu, *[float(v) for n in (1, 4) for v in rigid[(mu, n)]]])
    return header, out


def spread(rows: list[dict], zeta: float, margin: float = PLAUSIBLE_MARGIN) -> tuple[dict, int]:
    """Min and max (port, starboard) of each level over the variants at one damping ratio
    whose elastic modes all keep ``margin`` from 1, 2 and 4/rev; and how many there are."""
    ok = [r for r in rows if r["zeta"] == zeta and r["clear"] >= margin]
    table = {k: np.array([r["levels"][k] for r in ok]) for k in ok[0]["levels"]}
    return {k: (v.min(axis=0), v.max(axis=0)) for k, v in table.items()}, len(ok)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", type=out_directory)
    out = Path(ap.parse_args().out)
    omega, loads = hub_harmonics()
    rev = omega / (2 * np.pi)
    raws = {}
    for name, file in TRUSSES.items():
        with open(MODELS / file, "rb") as fh:
            raws[name] = tomllib.load(fh)
    rigid = {name: rigid_levels(raw, omega, loads) for name, raw in raws.items()}
    damping = {}
    base = {}
    for name, raw in raws.items():
        model = parse_fuselage(raw, TRUSSES[name])
        cabins = [CabinTransfer(model, OUTPUTS, zeta=z) for z in ZETAS]
        damping[name] = [{k: v[0] for k, v in levels(c, omega, loads).items()} for c in cabins]
        base[name] = cabins[0].modes.frequencies_hz[6:]
        sym4 = {mu: np.abs(cabins[0].acceleration(4 * omega, hub_load_vector(loads[(mu, "sym")], 4))) / G0 for mu in MUS}
        print(f"{name}: lowest {N_FREQ} elastic modes (Hz) " + " ".join(f"{f:.2f}" for f in base[name][:N_FREQ])
              + f"; {int(np.sum(base[name] < 60))} below 60 Hz; nearest 1/2/4/8-rev margin of the lowest "
              f"{N_FREQ}: {margins(base[name][:N_FREQ], rev).min():.1%}")
        print(f"  4/rev with identical blades (g, port/starboard): "
              + ", ".join(f"mu {mu}: {v[0]:.5f}/{v[1]:.5f}" for mu, v in sym4.items()))
        for mu, n in ((0.05, 1), (0.15, 4)):
            top, rigid_part = modal_split(cabins[0], n * omega, hub_load_vector(loads[(mu, "asym")], n))
            print(f"  port {n}/rev, mu {mu}, undamped: rigid-body part {rigid_part:.4f} g; largest modal parts "
                  + ", ".join(f"{f:.2f} Hz {a:.4f} g" for f, a in top))
    sweeps = {}
    for name, raw in raws.items():
        sweeps[name] = sweep(raw, omega, loads)
        header, rows = sweep_csv(sweeps[name], rigid[name])
        write_csv(out / f"fuselage_sensitivity_{name}.csv", header, rows)
        plot_sweep(sweeps[name], rigid[name], rev, out / f"fuselage_sensitivity_{name}.png",
                   f"Cabin vertical acceleration against airframe stiffness: {name} truss ({TRUSSES[name]}), "
                   "asymmetric 4-bladed rotor")
    plot_damping(damping, rigid, out / "fuselage_damping.png")
    header = ["truss", "zeta", "mu"] + [f"{p}_{n}rev_g" for n in (1, 4) for p in ("port", "starboard")]
    rows = [[name, float(z), mu, *[float(v) for n in (1, 4) for v in d[(mu, n)]]]
            for name in TRUSSES for z, d in zip(ZETAS, damping[name]) for mu in MUS]
    rows += [[f"rigid ({name} masses)", 0.0, mu, *[float(v) for n in (1, 4) for v in rigid[name][(mu, n)]]]
             for name in TRUSSES for mu in MUS]
    write_csv(out / "fuselage_damping.csv", header, rows)
    write_text(out / "fuselage_sensitivity.md", report(base, damping, rigid, sweeps, rev))
    print(report(base, damping, rigid, sweeps, rev))


def report(base, damping, rigid, sweeps, rev) -> str:
    """The Markdown tables: Tables 5-6 for both trusses beside the paper's, the frequencies
    of the lowest modes, and the spread over the plausible airframes and damping ratios."""
    i2 = int(np.argmin(np.abs(ZETAS - 0.02)))
    header = ["mu", "n/rev", "point", "paper", "placed, undamped", "placed, 2 %", "shipped, undamped", "shipped, 2 %",
              "rigid airframe"]
    rows = [[mu, n, point, PAPER[(mu, n)][p], damping["placed"][0][(mu, n)][p], damping["placed"][i2][(mu, n)][p],
             damping["shipped"][0][(mu, n)][p], damping["shipped"][i2][(mu, n)][p], rigid["placed"][(mu, n)][p]]
            for mu in MUS for n in (1, 4) for p, point in enumerate(("port", "starboard"))]
    text = ["## Tables 5-6: vertical cabin acceleration (g), asymmetric 4-bladed rotor", "",
            markdown_table(header, rows, "{:.4f}"), ""]
    fhead = ["mode", *[f"{k + 1}" for k in range(N_FREQ)]]
    frows = [[f"{name} (Hz)", *[float(f) for f in base[name][:N_FREQ]]] for name in TRUSSES]
    frows += [[f"{name}: nearest n/rev", *[_nearest(f, rev) for f in base[name][:N_FREQ]]] for name in TRUSSES]
    text += [f"## Lowest {N_FREQ} elastic modes (1/rev = {rev:.2f} Hz)", "", markdown_table(fhead, frows, "{:.2f}"), ""]
    shead = ["mu", "n/rev", "point", "placed, 2 %", "plausible trusses, 2 %", "plausible trusses, undamped",
             "every variant, 2 %", "placed, zeta 1-3 %"]
    i1, i3 = int(np.argmin(np.abs(ZETAS - 0.01))), int(np.argmin(np.abs(ZETAS - 0.03)))
    s2, n2 = spread(sweeps["placed"], 0.02)
    s0, _ = spread(sweeps["placed"], 0.0)
    sa, na = spread(sweeps["placed"], 0.02, margin=0.0)
    srows = []
    for mu in MUS:
        for n in (1, 4):
            for p, point in enumerate(("port", "starboard")):
                zs = [damping["placed"][i][(mu, n)][p] for i in range(i1, i3 + 1)]
                srows.append([mu, n, point, damping["placed"][i2][(mu, n)][p],
                              f"{s2[(mu, n)][0][p]:.4f}-{s2[(mu, n)][1][p]:.4f}",
                              f"{s0[(mu, n)][0][p]:.4f}-{s0[(mu, n)][1][p]:.4f}",
                              f"{sa[(mu, n)][0][p]:.4f}-{sa[(mu, n)][1][p]:.4f}",
                              f"{min(zs):.4f}-{max(zs):.4f}"])
    text += [f"## Spread (g) over the placed truss's stiffness variants: plausible = the {n2} of {na} with no "
             f"elastic mode within {PLAUSIBLE_MARGIN:.0%} of 1, 2 or 4/rev", "",
             markdown_table(shead, srows, "{:.4f}"), ""]
    return "\n".join(text)


def _nearest(f: float, rev: float) -> str:
    n = min((1, 2, 4, 8), key=lambda k: abs(f / (k * rev) - 1))
    return f"{100 * (f / (n * rev) - 1):+.0f} % of {n}/rev"


if __name__ == "__main__":
    main()
