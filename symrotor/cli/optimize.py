"""``symrotor optimize CASE.toml``: change the blades so that one rotor harmonic shakes the cabin less."""

from __future__ import annotations

import json
import warnings
from dataclasses import dataclass

from ..cabin_vibration import DEFAULT_POINTS, airframe, compiled_route
from ..cases import load_case
from ..design import load_design, designed_files
from ..errors import InputError
from ..io import Output, write_file_set
from ..optimize import MAX_ITER, OptimizationProblem, OptimizationResult, optimise
from .harness import Field, JsonResult, Progress, case_argument, compiled_option, option

NAME = "optimize"
HELP = "design optimisation of the blades (IPOPT, exact gradients): less N/rev cabin vibration, trim held"

#: The output options, checked before the work starts (a set of files replaced as a whole).
OUTPUTS = {"out": Output("directory", members=("rotor.toml", "case.toml", "result.json", "manifest.json"))}


def add_arguments(p) -> None:
    compiled_option(p, "compiled code when it is already cached for the blade model, else CasADi's virtual "
                       "machine at once; --compiled builds it")
    case_argument(p, "case file (TOML) with a [trim] table and optionally a [design] table")
    p.add_argument("--objective", choices=("cabin", "hub"), default=None,
                   help="cabin: the N/rev seat accelerations; hub: the N/rev hub loads (default the case's [design] "
                        "objective, else cabin)")
    p.add_argument("--harmonic", type=option(Field(int, "", 1, 20)), default=None,
                   help="the rotor harmonic n of the objective, 1 .. H - 1 (default the case's [design], else the "
                        "blade count)")
    p.add_argument("--fuselage", default=None, help="fuselage file (default the one the case names)")
    p.add_argument("--max-iter", type=option(Field(int, "", 1, 10000)), default=MAX_ITER,
                   help=f"IPOPT iteration cap (default {MAX_ITER})")
    p.add_argument("--out", default=None, help="directory for the optimised rotor.toml, case.toml and result.json")


@dataclass(frozen=True)
class OptimizeOutput(JsonResult):
    """The result of ``symrotor optimize`` (keys in ``docs/cli.md``)."""

    case: str
    objective: str
    harmonic: int
    status: str
    success: bool
    iterations: int
    solve_time_s: float
    build_time_s: float
    constraint_violation: float
    objective_ratio: float
    initial: dict
    final: dict
    frequency_bands: list
    undamped_frequencies_initial: list
    undamped_frequencies_final: list
    files: dict

    @classmethod
    def of(cls, case_file: str, goal, res: OptimizationResult, files: dict) -> "OptimizeOutput":
        ratio = res.final.objective / res.initial.objective if res.initial.objective else float("nan")
        return cls(case_file, goal.objective, goal.harmonic, res.status, res.success, res.iterations, res.solve_time_s,
                   res.build_time_s, res.violation, ratio, vars(res.initial), vars(res.final), res.bands,
                   res.undamped_initial, res.undamped_final, files)

    def outcome(self) -> tuple[int, str] | None:
        if self.success:
            return None
        return 3, (f"the optimisation did not converge: IPOPT status {self.status}, constraint violation "
                   f"{self.constraint_violation:.2e}; the best point found is reported")


def run(args, progress: Progress) -> OptimizeOutput:
    case = load_case(args.case)
    if case.trim is None:
        raise InputError(args.case, "trim", "missing table: the design is optimised with the case's trim held")
    space, goal = load_design(args.case, case, DEFAULT_POINTS)
    if args.objective:
        goal = type(goal)(**{**vars(goal), "objective": args.objective})
    if args.harmonic:
        goal = type(goal)(**{**vars(goal), "harmonic": args.harmonic})
    if not 1 <= goal.harmonic < case.harmonics:
        source, field = ("argument", "--harmonic") if args.harmonic else (args.case, "design.harmonic")
        raise InputError(source, field, f"must be in [1, {case.harmonics - 1}] (below the case's harmonics "
                                        f"H = {case.harmonics}; got {goal.harmonic})")
    transfer = None
    if goal.objective == "cabin":
        try:
            transfer = airframe(args.fuselage, case, goal.points).transfer
        except InputError as exc:
            if exc.field != "--points":
                raise
            raise InputError(args.case, "design.points", exc.problem) from None
    use, note = compiled_route(case, args.compiled)  # as `symrotor vibration`: no compile wait by default
    if note:
        warnings.warn(note, stacklevel=2)
    progress.stage("building the trim NLP with the design variables")
    problem = OptimizationProblem(case, case.trim, space, goal, transfer, compiled=use, announce=progress.stage,
                                  max_iter=args.max_iter)
    res = optimise(problem, progress)
    files = {}
    if args.out:
        state = ("the optimised design" if res.success else
                 f"the best point of an optimisation that did not converge (IPOPT {res.status})")
        texts = designed_files(args.case, space, res.d, f"Written by symrotor optimize from {args.case}: {state}.",
                               args.fuselage, res.final.controls_deg)
        summary = OptimizeOutput.of(args.case, goal, res, {}).to_json()

        def writer(text):
            return lambda path: path.write_text(text, encoding="utf-8")

        writers = {name: writer(text) for name, text in texts.items()}
        writers["result.json"] = writer(json.dumps(summary, indent=1) + "\n")
        files = write_file_set(args.out, writers, {"command": "optimize", "case": args.case})
    return OptimizeOutput.of(args.case, goal, res, files)


def _design_line(point: dict) -> str:
    return ", ".join(f"{k} {v:.6g}" for k, v in point["values"].items())


def show(out: OptimizeOutput) -> None:
    print(f"{out.case}: {out.objective} objective at {out.harmonic}/rev, IPOPT {out.status} after {out.iterations} "
          f"iterations, {out.solve_time_s:.1f} s (+ {out.build_time_s:.1f} s build), violation {out.constraint_violation:.1e}")
    unit = "m/s^2" if out.objective == "cabin" else "N (moments over R)"
    print(f"objective (sum of squared {out.harmonic}/rev amplitudes): final / initial = {out.objective_ratio:.3g}")
    for label, point in (("initial", out.initial), ("final", out.final)):
        amps = ", ".join(f"{k} {v:.4g}" for k, v in point["amplitudes"].items())
        ctrl = ", ".join(f"{k} {v:.3f}" for k, v in point["controls_deg"].items())
        print(f"{label:8s} {_design_line(point)}")
        print(f"         {out.harmonic}/rev amplitudes, {unit}: {amps}")
        print(f"         trimmed controls {ctrl} deg; blade 1 mass {point['mass_kg'][0]:.3f} kg")
        print("         blade 1 frequencies, per rev: " + " ".join(f"{f:.3f}" for f in point["frequencies"][0]))
    for name, path in out.files.items():
        print(f"wrote {path}")
