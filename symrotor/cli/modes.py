"""``symrotor modes ROTOR.toml``: rotating natural frequencies of a blade in vacuum, fan diagram."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..io import FIGURE_SUFFIXES
from ..modes import BladeModes, rotating_modes
from ..rotordata import ROTOR_FIELDS, RotorData, load_rotor
from .harness import Field, JsonResult, Output, Progress, argument, option

NAME = "modes"
HELP = "rotating natural frequencies of a blade in vacuum"

#: The output options, checked before the work starts.
OUTPUTS = {"plot": Output("file", FIGURE_SUFFIXES)}
#: ``--omega`` up to this many times the rotor file's speed.
MAX_SPEED_RATIO = 10.0


def add_arguments(p) -> None:
    p.add_argument("rotor", help="rotor file (TOML)")
    p.add_argument("--collective-deg", type=option(Field(float, "deg", -30, 30)), default=0.0,
                   help="constant pitch about which to linearise, deg, in [-30, 30] (default 0)")
    p.add_argument("--omega", type=option(Field(float, "rad/s", 0.0, 10 * ROTOR_FIELDS["omega"].high, low_open=True)),
                   default=None, help="rotor speed, rad/s, up to 10 times the file's (default: the file's)")
    p.add_argument("--blade", type=option(Field(int, "", 1, ROTOR_FIELDS["n_blades"].high)), default=1,
                   help="blade number, 1-based (default 1)")
    p.add_argument("--plot", default=None, help="write a fan diagram (0..1.2 omega) to this PNG (or .pdf, .svg)")


@dataclass(frozen=True)
class SteadyTip:
    """Tip deflection of the steady state."""

    w_tip_over_R: float
    v_tip_over_R: float
    phi_tip_deg: float


@dataclass(frozen=True)
class ModeRow:
    """One mode: its dominant field, frequency (Hz and per rev of the rotor speed), energy shares."""

    field: str
    frequency_hz: float
    frequency_per_rev: float
    stability: str
    growth_rate_per_rev: float
    shares: dict


@dataclass(frozen=True)
class ModesOutput(JsonResult):
    """The result of ``symrotor modes`` (keys in ``docs/cli.md``)."""

    rotor: str
    blade: int
    omega: float
    collective_deg: float
    ordering: str
    steady_tip: SteadyTip
    modes: list
    plot: str | None

    @classmethod
    def of(cls, rotor_file: str, rotor: RotorData, collective_deg: float, res: BladeModes,
           plot: str | None) -> "ModesOutput":
        speed_ratio = res.omega / rotor.omega
        tip = SteadyTip(res.steady_tip["w_tip_over_R"], res.steady_tip["v_tip_over_R"],
                        math.degrees(res.steady_tip["phi_tip"]))
        rows = [ModeRow(m.field, m.frequency * rotor.omega / (2 * math.pi), m.frequency / speed_ratio, m.stability,
                        max(m.decay, 0.0) / speed_ratio if m.stability != "stable" else 0.0, m.shares)
                for m in res.modes]
        return cls(rotor_file, res.blade + 1, res.omega, collective_deg, rotor.discretisation.ordering, tip, rows, plot)


def run(args, progress: Progress) -> ModesOutput:
    rotor = load_rotor(args.rotor)
    theta_deg = args.collective_deg
    omega = rotor.omega if args.omega is None else argument(
        "--omega", args.omega, Field(float, "rad/s", 0.0, MAX_SPEED_RATIO * rotor.omega, low_open=True))
    blade = argument("--blade", args.blade, Field(int, "", 1, rotor.n_blades))
    progress.stage(f"steady deflection and natural modes ({rotor.discretisation.n_dof} coordinates)"
                   + (", fan diagram 0 to 1.2 omega" if args.plot else ""))
    result = rotating_modes(rotor, blade - 1, omega, math.radians(theta_deg), fan=bool(args.plot))
    if args.plot:
        from ..plotting import fan_plot

        fan_plot(result.fan_speeds, result.fan, rotor.omega, args.plot,
                 title=f"{args.rotor}: blade {blade}, collective {theta_deg:g} deg")
    return ModesOutput.of(args.rotor, rotor, theta_deg, result, args.plot or None)


def show(out: ModesOutput) -> None:
    print(f"{out.rotor}  blade {out.blade}  omega {out.omega:.4g} rad/s  "
          f"collective {out.collective_deg:g} deg  ({out.ordering})")
    tip = out.steady_tip
    print(f"steady tip: w/R {tip.w_tip_over_R:+.3e}  v/R {tip.v_tip_over_R:+.3e}  phi {tip.phi_tip_deg:+.4f} deg")
    print(f"{'mode':>4}  {'field':<8}{'per rev':>10}{'Hz':>10}")
    for i, m in enumerate(out.modes, 1):
        if m.stability == "stable":
            print(f"{i:>4}  {m.field:<8}{m.frequency_per_rev:>10.4f}{m.frequency_hz:>10.3f}")
        else:  # a frequency of 0 alone would read as a mode without stiffness: say that it grows
            print(f"{i:>4}  {m.field:<8}{m.frequency_per_rev:>10.4f}{m.frequency_hz:>10.3f}  {m.stability.upper()}: "
                  f"grows at {m.growth_rate_per_rev:.4g} per rev (by e in {1 / (2 * math.pi * m.growth_rate_per_rev):.3g} "
                  f"revolutions)")
    if out.plot:
        print(f"fan diagram written to {out.plot}")
