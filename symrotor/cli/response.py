"""``symrotor response CASE.toml``: the periodic response and hub loads for given controls.

Also the JSON block of a periodic response (:class:`ResponseSummary`), shared with
``symrotor trim``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..models import build_blade_model
from ..cases import MAX_HARMONICS, Case, harmonics_field, load_case
from ..harmonics import as_list, padded_harmonics
from ..response import RotorResponse, solve_checked, solve_periodic
from ..state import load_state
from ..targets import CONTROL_NAMES
from .harness import JsonResult, Progress, argument, as_json, case_argument, compiled_option, option

NAME = "response"
HELP = "steady periodic response and hub loads for given controls"


def add_arguments(p) -> None:
    compiled_option(p)
    case_argument(p)
    p.add_argument("--harmonics", type=option(harmonics_field(1)), default=None,
                   help=f"harmonics of the periodic solution, 2N + 1 .. {MAX_HARMONICS} (default the case's)")
    p.add_argument("--no-check", action="store_true", help="skip the check with two more harmonics")
    p.add_argument("--contributions", action="store_true",
                   help="add each hub-load harmonic's split into blade-root-load harmonics")
    p.add_argument("--state", default=None, help="use the controls and inflow of a state saved by 'symrotor trim --save'")


@dataclass(frozen=True)
class Harmonic:
    """One harmonic ``A cos(n psi + phi)``; the mean (n = 0) keeps its sign in ``amplitude``."""

    n: int
    amplitude: float
    phase_deg: float


def harmonic_list(coeffs, scale: float = 1.0) -> list[Harmonic]:
    """Harmonic rows of complex harmonics 0..N (:func:`symrotor.harmonics.as_list`)."""
    return [Harmonic(**row) for row in as_list(coeffs, scale)]


def harmonic_block(table: dict, scale: float = 1.0) -> dict[str, list[Harmonic]]:
    """Harmonic rows of every entry of a table of complex harmonics."""
    return {k: harmonic_list(v, scale) for k, v in table.items()}


@dataclass(frozen=True)
class BladeSummary:
    """One blade's periodic response: tip deflections and root loads as harmonics."""

    blade: int
    tip: dict
    root_loads: dict
    root_loads_modal: dict
    newton_iterations: int
    residual: float


@dataclass(frozen=True)
class HarmonicCheck:
    """The harmonic counts compared and the largest relative change of the hub loads and C_T."""

    harmonics: list
    max_relative_change: float


@dataclass(frozen=True)
class ResponseSummary(JsonResult):
    """The JSON block of a periodic response (``symrotor response`` and ``symrotor trim``)."""

    CT: float
    inflow: float
    harmonics: int
    harmonic_check: HarmonicCheck | None
    blades: list
    hub_loads: dict
    hub_loads_eq2: dict

    @classmethod
    def of(cls, res: RotorResponse) -> "ResponseSummary":
        n_max = res.n_max
        disc = build_blade_model(res.case.rotor.discretisation).disc
        blades = []
        for i, b in enumerate(res.blades):
            tips = disc.tip_deflection(b.q)
            tip = {"w_tip_over_R": harmonic_list(padded_harmonics(tips["w_tip_over_R"], n_max)),
                   "v_tip_over_R": harmonic_list(padded_harmonics(tips["v_tip_over_R"], n_max)),
                   "phi_tip_deg": harmonic_list(padded_harmonics(tips["phi_tip"], n_max), 180 / math.pi)}
            blades.append(BladeSummary(i + 1, tip, harmonic_block(b.root_harmonics(n_max)),
                                       harmonic_block(b.root_harmonics(n_max, "modal")), b.iterations, b.residual))
        eq2 = res.hub_harmonics(with_torsion=False)
        check = None if res.harmonic_change is None else HarmonicCheck([res.harmonics, res.harmonics + 2],
                                                                       res.harmonic_change)
        return cls(res.ct, res.inflow, res.harmonics, check, blades, harmonic_block(res.hub_harmonics()),
                   {k: harmonic_list(eq2[k]) for k in ("Mx", "My")})

    def show_blades_and_hub(self) -> None:
        """Print each blade's tip flap and the hub-load harmonics."""
        for b in self.blades:
            w = b.tip["w_tip_over_R"]
            print(f"blade {b.blade}: tip w/R mean {w[0].amplitude:+.4f}, 1/rev {w[1].amplitude:.4f} "
                  f"at {w[1].phase_deg:+.1f} deg")
        print("hub loads (N, N m), amplitude per harmonic:")
        loads = self.hub_loads
        n_max = len(next(iter(loads.values())))
        print("   n " + "".join(f"{k:>12}" for k in loads))
        for n in range(n_max):
            print(f"{n:>4} " + "".join(f"{loads[k][n].amplitude:>12.4g}" for k in loads))


@dataclass(frozen=True)
class Contribution:
    """One blade-root load harmonic's complex contribution to a hub-load harmonic (``F_n`` convention)."""

    blade: int
    component: str
    n: int
    re: float
    im: float


def contribution_table(res: RotorResponse) -> dict:
    """``{load: {p: [Contribution]}}`` of the hub-load harmonics that have contributions."""
    return {load: {str(p): [Contribution(c["blade"], c["component"], c["n"], c["value"].real, c["value"].imag)
                            for c in lst] for p, lst in per.items() if lst}
            for load, per in res.hub_contributions().items()}


@dataclass(frozen=True)
class ResponseOutput:
    """The result of ``symrotor response`` (keys in ``docs/cli.md``)."""

    case: str
    mu: float
    shaft_angle_deg: float
    controls: dict
    gust_ignored: bool
    summary: ResponseSummary
    contributions: dict | None

    def to_json(self) -> dict:
        out = {"case": self.case, "mu": self.mu, "shaft_angle_deg": self.shaft_angle_deg, "controls": self.controls,
               "gust_ignored": self.gust_ignored, **self.summary.to_json()}
        if self.contributions is not None:
            out["contributions"] = as_json(self.contributions)
        return out


def _response_case(args) -> tuple[Case, dict | None]:
    """The case of the arguments (with a saved state's controls and inflow) and its starting guesses."""
    case = load_case(args.case)
    guesses = None
    if args.state:
        case, guesses = load_state(args.state, case)
    if args.harmonics is not None:
        h = argument("--harmonics", args.harmonics, harmonics_field(case.rotor.n_blades))
        case = replace(case, harmonics=h)
    return case, guesses


def run(args, progress: Progress) -> ResponseOutput:
    case, guesses = _response_case(args)
    progress.stage(f"building the blade model ({case.rotor.discretisation.n_dof} coordinates)")
    res = (solve_periodic(case, progress=progress, guesses=guesses) if args.no_check
           else solve_checked(case, progress, guesses))
    controls = {f"{k}_deg": math.degrees(getattr(case.controls, k)) for k in CONTROL_NAMES}
    return ResponseOutput(args.case, case.mu, math.degrees(case.shaft_angle), controls, case.gust is not None,
                          ResponseSummary.of(res), contribution_table(res) if args.contributions else None)


def show(out: ResponseOutput) -> None:
    c, s = out.controls, out.summary
    print(f"{out.case}: mu {out.mu:.3f}, shaft {out.shaft_angle_deg:g} deg, theta0 {c['theta0_deg']:.3f}, "
          f"theta1c {c['theta1c_deg']:.3f}, theta1s {c['theta1s_deg']:.3f} deg")
    print(f"CT {s.CT:.6f}  lambda {s.inflow:.6f}  harmonics {s.harmonics}", end="")
    print(f"  (change with H+2: {s.harmonic_check.max_relative_change:.1e})" if s.harmonic_check else "")
    if out.gust_ignored:
        print("note: the case's gust is transient; the periodic response ignores it")
    s.show_blades_and_hub()
