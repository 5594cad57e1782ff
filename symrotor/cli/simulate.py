"""``symrotor simulate CASE.toml --out DIR``: time march of the rotor (Radau by default, or Newmark)."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import interrupts
from ..models import build_blade_model
from ..cases import GUST_FIELDS, load_case
from ..codegen import compile_default, runs_compiled
from ..errors import InputError
from ..march import INFLOW_MODES
from ..newmark import Scheme
from ..radau import RadauOptions
from ..simio import MARCH_OUTPUT, write_march
from ..simulation import STARTS, Simulation, simulate
from .harness import EXIT_INTERRUPTED, EXIT_SOLVER, Field, JsonResult, Progress, case_argument, compiled_option, option

NAME = "simulate"
HELP = "time march of the rotor: sudden or trimmed start, gusts (Radau IIA by default, or Newmark)"

#: The schemes of ``--scheme``: Newmark parameters and the march method.
SCHEMES = {"radau": (Scheme(), "radau"), "newmark": (Scheme(), "implicit"), "hht": (Scheme.hht(-0.1), "implicit"),
           "paper": (Scheme(), "paper")}
#: What each scheme is, in words (printed, and ``route`` in the JSON).
ROUTES = {"radau": "Radau IIA (order 5, simplified Newton), steps of at most --step-deg ending on the gust's edges, "
                   "output by quintic Hermite interpolation",
          "newmark": "implicit Newmark (trapezoidal), exact Newton", "hht": "HHT-alpha (alpha = -0.1), exact Newton",
          "paper": "the paper's scheme: Newmark on a constant linear part, the rest explicit"}
DEFAULT_REVS = 10.0
#: Most output samples of a march (its histories are held in memory).
MAX_SAMPLES = 5_000_000
#: The output options, checked before the work starts: a new directory or a previous march's.
OUTPUTS = {"out": MARCH_OUTPUT}
#: How long a march may be: revolutions, or seconds.
REVS = Field(float, "", 0.0, 1e5, low_open=True)
DURATION = Field(float, "s", 0.0, 1e4, low_open=True)


def route(scheme: str | None, inflow: str) -> str:
    """The scheme to run: as asked, or the fastest accurate one (Radau; Newmark for a
    quasi-static inflow, which Radau's generated step loop does not follow)."""
    if scheme is not None:
        return scheme
    return "newmark" if inflow == "quasi_static" else "radau"


def add_arguments(p) -> None:
    compiled_option(p)
    case_argument(p)
    length = p.add_mutually_exclusive_group()
    length.add_argument("--revs", type=option(REVS), default=None, help="revolutions to march (default 10)")
    length.add_argument("--duration", type=option(DURATION), default=None, help="seconds to march")
    p.add_argument("--start", choices=STARTS, default="rest",
                   help="rest: rotor at speed, blades at rest (the paper's sudden start); trim: the periodic state")
    p.add_argument("--state", default=None, help="start from a state saved by 'symrotor trim --save' (implies --start trim)")
    p.add_argument("--dpsi-deg", type=option(Field(float, "deg", 0.0, 30.0, low_open=True)), default=2.0,
                   help="output spacing, deg of azimuth, and the step of newmark, hht and paper (default 2)")
    p.add_argument("--scheme", choices=tuple(SCHEMES), default=None,
                   help="radau (Radau IIA, order 5, steps of at most --step-deg; the default), newmark (beta 1/4, "
                        "gamma 1/2), hht (alpha -0.1) or the paper's explicit-RHS scheme; newmark by default with "
                        "--inflow quasi_static")
    p.add_argument("--step-deg", type=option(Field(float, "deg", 0.0, 90.0, low_open=True)),
                   default=RadauOptions().step_deg,
                   help=f"radau's largest step, deg of azimuth (default {RadauOptions().step_deg:g})")
    p.add_argument("--inflow", choices=INFLOW_MODES, default="fixed", help="inflow during the march")
    p.add_argument("--gust-clock", type=option(Field(float, "s", 0.0, GUST_FIELDS["onset"].high)), default=0.0,
                   help="time of the march start on the gust's clock, s (e.g. 99 to start 1 s before a gust at 100 s)")
    p.add_argument("--out", required=True,
                   help="directory for the histories (npz, CSV): new, or one a previous march wrote (replaced whole)")


@dataclass(frozen=True)
class FinalState:
    """The last step of the march: time, blade-1 azimuth, thrust, inflow and every blade's tip flap."""

    t_s: float
    psi_deg: float
    thrust_N: float
    inflow: float
    w_tip_over_R: list


@dataclass(frozen=True)
class SimulateOutput(JsonResult):
    """The result of ``symrotor simulate`` (keys in ``docs/cli.md``)."""

    case: str
    start: str
    scheme: str
    route: str
    compiled: bool
    inflow_mode: str
    dpsi_deg: float
    step_deg: float
    steps: int
    simulated_s: float
    wall_time_s: float
    realtime_ratio: float | None
    newton_iterations_mean: float
    newton_iterations_max: int
    completed: bool
    stopped: str | None
    final: FinalState
    files: dict

    @classmethod
    def of(cls, args, scheme: str, dpsi: float, step: float, sim: Simulation, files: dict) -> "SimulateOutput":
        res, disc = sim.result, sim.start.case.rotor.discretisation
        simulated = float(res.t[-1])
        its = res.newton_iterations
        tips = disc.tip_deflection(res.q)["w_tip_over_R"][-1]
        final = FinalState(simulated, math.degrees(float(res.psi[-1])) % 360, float(res.hub["T"][-1]),
                           float(res.inflow[-1]), [float(x) for x in tips])
        return cls(args.case, sim.start.kind, scheme, ROUTES[scheme], runs_compiled(compile_default()), args.inflow,
                   dpsi, step,
                   len(res.t) - 1, simulated, res.wall_time,
                   simulated / res.wall_time if res.wall_time else None,
                   float(np.mean(its)) if len(its) else 0.0, int(np.max(its)) if len(its) else 0,
                   res.stopped is None, res.stopped, final, files)

    def outcome(self) -> tuple[int, str] | None:
        """Exit status and line of a march that stopped early (its steps are written): 130 when
        interrupted, 3 when a step failed; None when it completed."""
        if self.completed:
            return None
        where = f"the {self.steps} samples up to there are in {Path(self.files['npz']).parent}"
        if self.stopped.startswith("interrupted"):
            return EXIT_INTERRUPTED, f"{self.stopped}; {where}"
        return EXIT_SOLVER, f"the march stopped early: {self.stopped}; {where}"


def _revolutions(args, omega: float) -> float:
    """How long to march, revolutions, from ``--duration`` (s) or ``--revs``."""
    if args.duration is not None:
        return args.duration * omega / (2 * math.pi)
    return DEFAULT_REVS if args.revs is None else args.revs


def _warn_if_the_gust_is_missed(case, clock: float, revs: float) -> None:
    """One warning line when the case's gust lies outside the march (e.g. the shipped gust
    cases marched from 0 s, whose gust arrives at 100 s: ``--gust-clock``)."""
    if case.gust is None or case.flight_speed <= 0:  # a gust in hover is refused by the march itself
        return
    start, end = clock, clock + revs * 2 * math.pi / case.rotor.omega
    onset, over = case.gust.onset, case.gust.onset + case.gust.duration(case.flight_speed)
    if end <= onset or start >= over:
        warnings.warn(f"the march covers {start:g}-{end:.3g} s on the gust clock and the gust {onset:g}-{over:.3g} s: "
                      f"it never meets the gust (start it near the gust with --gust-clock {max(onset - 1, 0):g})",
                      stacklevel=2)


def run(args, progress: Progress) -> SimulateOutput:
    case = load_case(args.case)
    dpsi, step = args.dpsi_deg, args.step_deg
    revs = _revolutions(args, case.rotor.omega)
    samples = round(revs * 360.0 / dpsi)
    if samples < 1:  # else a march of no step, written as if it had run
        raise InputError("argument", "--duration" if args.duration is not None else "--revs",
                         f"must be at least one output step of {dpsi:g} deg ({dpsi / 360:g} revolutions, "
                         f"{2 * math.pi * dpsi / 360 / case.rotor.omega:.3g} s); got {revs:g} revolutions")
    if samples > MAX_SAMPLES:  # the histories are held in memory: ~1 kB per sample for four blades
        raise InputError("argument", "--dpsi-deg", f"{samples:.3g} output samples ({revs:g} revolutions every "
                                                   f"{dpsi:g} deg): at most {MAX_SAMPLES:.0e}; march less or "
                                                   "sample coarser")
    _warn_if_the_gust_is_missed(case, args.gust_clock, revs)
    name = route(args.scheme, args.inflow)
    if name == "radau" and args.inflow == "quasi_static":
        raise InputError("argument", "--scheme", "radau holds the inflow fixed; a quasi-static inflow needs newmark or hht")
    scheme, method = SCHEMES[name]
    sim = simulate(case, revs, dpsi, start=args.start, state=args.state, progress=progress, inflow_mode=args.inflow,
                   scheme=scheme, method=method, gust_time_offset=args.gust_clock, progress_bar=progress.bar,
                   radau=RadauOptions(step_deg=step), announce=progress.stage)
    with interrupts.deferred():  # the steps computed are written, even on a second Ctrl-C
        files = write_march(args.out, sim.result, sim.start.case, build_blade_model(case.rotor.discretisation))
    return SimulateOutput.of(args, name, dpsi, step if name == "radau" else dpsi, sim, files)


def show(out: SimulateOutput) -> None:
    code = "compiled C" if out.compiled else "CasADi's virtual machine"
    size = "at most " if out.scheme == "radau" else ""
    print(f"route: {out.scheme}: {out.route}; steps of {size}{out.step_deg:g} deg on {code}")
    print(f"{out.case}: {out.steps} samples every {out.dpsi_deg:g} deg from {out.start}, "
          f"{out.simulated_s:.3f} s simulated in {out.wall_time_s:.2f} s "
          f"({out.realtime_ratio:.2f} x real time), {out.newton_iterations_mean:.2f} Newton iterations per step")
    if not out.completed:
        print(f"stopped early: {out.stopped}")
    f = out.final
    print(f"final: thrust {f.thrust_N:.1f} N, lambda {f.inflow:.5f}, tip w/R " + ", ".join(f"{w:+.4f}" for w in f.w_tip_over_R))
    print("files: " + ", ".join(out.files.values()))
