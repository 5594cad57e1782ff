"""``symrotor stability CASE.toml``: Floquet stability of the blades about the (trimmed) periodic orbit."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..cases import load_case
from ..stability import RotorFloquet, rotor_floquet
from ..targets import CONTROL_NAMES
from .harness import Field, JsonResult, Progress, case_argument, compiled_option, option

NAME = "stability"
HELP = "Floquet stability of the blades about the (trimmed) periodic orbit"


def add_arguments(p) -> None:
    compiled_option(p)
    case_argument(p, "case file (TOML); trimmed first when it has a [trim] table")
    p.add_argument("--steps", type=option(Field(int, "", 90, 20000)), default=720,
                   help="integration steps per revolution, 90 .. 20000 (default 720)")


@dataclass(frozen=True)
class FloquetRow:
    """One Floquet mode: field, frequency, damping, decay rate (positive = stable), |multiplier|."""

    field: str
    frequency_per_rev: float
    frequency_hz: float
    damping_ratio: float
    decay_rate_1_per_s: float
    multiplier_abs: float


@dataclass(frozen=True)
class BladeStability:
    """A distinct blade (1-based), the blades sharing its solution and its modes."""

    blade: int
    same_as: list
    modes: list


@dataclass(frozen=True)
class StabilityOutput(JsonResult):
    """The result of ``symrotor stability`` (keys in ``docs/cli.md``)."""

    case: str
    mu: float
    trimmed: bool
    controls_deg: dict
    inflow: float
    steps: int
    blades: list

    @classmethod
    def of(cls, case_file: str, res: RotorFloquet) -> "StabilityOutput":
        omega = res.case.rotor.omega
        blades = [BladeStability(b.blade + 1, [j + 1 for j in b.same_as], [
            FloquetRow(m.field, m.frequency, m.frequency * omega / (2 * math.pi), m.damping_ratio, m.decay * omega,
                       abs(m.multiplier)) for m in b.modes]) for b in res.blades]
        controls = {k: math.degrees(getattr(res.controls, k)) for k in CONTROL_NAMES}
        return cls(case_file, res.case.mu, res.trimmed, controls, res.inflow, res.steps, blades)


def run(args, progress: Progress) -> StabilityOutput:
    case = load_case(args.case)
    return StabilityOutput.of(args.case, rotor_floquet(case, args.steps, progress))


def show(out: StabilityOutput) -> None:
    c = out.controls_deg
    print(f"{out.case}: mu {out.mu:.3f}, theta0 {c['theta0']:.3f}, theta1c {c['theta1c']:.3f}, "
          f"theta1s {c['theta1s']:.3f} deg{' (trimmed)' if out.trimmed else ''}")
    for b in out.blades:
        print(f"blade {b.blade} (and {b.same_as}):  field     per rev      Hz   damping ratio   decay 1/s")
        for m in b.modes:
            print(f"   {m.field:<10}{m.frequency_per_rev:>10.4f}{m.frequency_hz:>9.3f}"
                  f"{m.damping_ratio:>14.4f}{m.decay_rate_1_per_s:>12.3f}")
