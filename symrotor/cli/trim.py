"""``symrotor trim CASE.toml``: periodic trim of the rotor to the case's ``[trim]`` targets."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, fields

from ..cases import load_case
from ..errors import InputError
from ..state import save_state
from ..trim import TIME_LIMIT, TrimResult, solve_trim
from .harness import Field, Output, Progress, as_json, case_argument, compiled_option, option
from .response import ResponseSummary

NAME = "trim"
HELP = "periodic trim of the rotor (IPOPT) to the case's [trim] targets"

#: The output options, checked before the work starts.
OUTPUTS = {"save": Output("file", (".json",))}


def add_arguments(p) -> None:
    compiled_option(p)
    case_argument(p, "case file (TOML) with a [trim] table")
    p.add_argument("--save", default=None, help="write the trimmed periodic state (JSON) for other commands")
    p.add_argument("--time-limit", type=option(Field(float, "s", 0.0, 3600.0, low_open=True)), default=TIME_LIMIT,
                   help=f"wall time the IPOPT solves may take, s (default {TIME_LIMIT:g})")


@dataclass(frozen=True)
class TrimOutput:
    """The result of ``symrotor trim`` (keys in ``docs/cli.md``)."""

    case: str
    mu: float
    shaft_angle_deg: float
    theta0_deg: float
    theta1c_deg: float
    theta1s_deg: float
    inflow: float
    CT: float
    targets: dict
    iterations: int
    constraint_violation: float
    status: str
    solve_time_s: float
    build_time_s: float
    state: str | None
    summary: ResponseSummary

    @classmethod
    def of(cls, case_file: str, res: TrimResult, state: str | None) -> "TrimOutput":
        case, ctrl = res.response.case, res.controls
        return cls(case_file, case.mu, math.degrees(case.shaft_angle), math.degrees(ctrl.theta0),
                   math.degrees(ctrl.theta1c), math.degrees(ctrl.theta1s), res.inflow, res.targets["CT"], res.targets,
                   res.iterations, res.constraint_violation, res.status, res.solve_time, res.build_time, state,
                   ResponseSummary.of(res.response))

    def to_json(self) -> dict:
        out = {f.name: as_json(getattr(self, f.name)) for f in fields(self) if f.name != "summary"}
        # The response block without its C_T and inflow: the trim's own are above.
        out.update({k: v for k, v in self.summary.to_json().items() if k not in ("CT", "inflow")})
        return out


#: Blade loading C_T / sigma above which stall matters: a mean blade lift coefficient
#: 6 C_T / sigma of 0.9 (Johnson, Helicopter Theory, 1980, s. 2.4), with the retreating
#: blade's sections well above it in forward flight.
STALL_LOADING = 0.15


def run(args, progress: Progress) -> TrimOutput:
    case = load_case(args.case)
    if case.trim is None:
        raise InputError(args.case, "trim", "missing table: the case has no trim targets")
    res = solve_trim(case, case.trim, progress, time_limit=args.time_limit)
    loading = res.targets["CT"] / case.rotor.solidity
    if loading > STALL_LOADING:  # the airfoil is linear: it does not stall, a real blade would
        warnings.warn(f"blade loading C_T/sigma = {loading:.3f} (mean lift coefficient {6 * loading:.2f}) is above "
                      f"{STALL_LOADING:g}, where a real rotor's blades begin to stall; the linear (Greenberg) "
                      "airloads do not, so read this trim with care", stacklevel=2)
    if args.save:
        save_state(args.save, args.case, res.controls, res.inflow, res.response)
    return TrimOutput.of(args.case, res, args.save)


def show(out: TrimOutput) -> None:
    print(f"{out.case}: trimmed in {out.iterations} IPOPT iterations ({out.status}), "
          f"violation {out.constraint_violation:.1e}, {out.solve_time_s:.2f} s (+ {out.build_time_s:.2f} s build)")
    print(f"theta0 {out.theta0_deg:.4f}  theta1c {out.theta1c_deg:.4f}  theta1s {out.theta1s_deg:.4f} deg  "
          f"lambda {out.inflow:.6f}  CT {out.CT:.6f}")
    t = out.targets
    print(f"thrust {t['thrust_N']:.1f} N  H {t['H_N']:.1f} N  Y {t['Y_N']:.1f} N  Mx {t['Mx_Nm']:.1f}  My {t['My_Nm']:.1f}  "
          f"Q {t['Q_Nm']:.1f} N m  tip beta1c {t['beta1c_tip_deg']:.4f}  beta1s {t['beta1s_tip_deg']:.4f} deg")
    if out.state:
        print(f"state written to {out.state}")
