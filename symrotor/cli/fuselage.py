"""``symrotor fuselage MODEL.toml``: the fuselage FE model's masses, modes, an accelerance, a Nastran deck."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..fe import nastran
from ..fe.analysis import SWEEP_HZ, FuselageSurvey, fuselage_survey, modal_damping
from ..fe.model import DAMPING_FIELD, DIRECTIONS, FuselageModel, load_fuselage
from ..io import FIGURE_SUFFIXES
from .harness import Field, JsonResult, Output, Progress, argument, option

NAME = "fuselage"
HELP = "fuselage FE model: masses, natural frequencies, FRF, Nastran export"

#: The sweep drawn by ``--plot`` when ``--frf`` is not given.
DEFAULT_SWEEP = "port:z,hub:z"
#: Rotor speed whose 1, 2 and 4/rev the plot marks, rad/s: the paper's rotors (the
#: fuselage file knows no rotor).
PLOT_ROTOR_SPEED = 44.4


#: The output options, checked before the work starts.
OUTPUTS = {"plot": Output("file", FIGURE_SUFFIXES), "export_bdf": Output("file", (".bdf", ".dat", ".nas"))}
#: The modes reported: the six rigid-body modes and at least one elastic mode (at most the
#: model's DOFs not held by a support, checked once the model is read).
MODES = Field(int, "", 7, 100000)


def add_arguments(p) -> None:
    p.add_argument("model", help="fuselage file (TOML)")
    p.add_argument("--modes", type=option(MODES), default=30,
                   help="number of modes, rigid-body modes included (default 30)")
    p.add_argument("--frf", default=None, metavar="OUT:DIR,IN:DIR",
                   help="accelerance sweep 0-60 Hz, e.g. port:z,hub:z (DIR one of x y z rx ry rz)")
    p.add_argument("--damping", type=option(DAMPING_FIELD), default=None,
                   help="modal damping ratio of the FRF, in [0, 1) (default the file's [modal] damping, else 0)")
    p.add_argument("--plot", default=None, help="write the FRF magnitude (log scale) as PNG (or .pdf, .svg)")
    p.add_argument("--export-bdf", default=None,
                   help="write the model as a Nastran SOL 103 bulk data file (.bdf, .dat or .nas)")


@dataclass(frozen=True)
class Masses:
    """Total mass and mass by group, kg."""

    total: float
    groups: dict


@dataclass(frozen=True)
class SweepOutput:
    """An accelerance sweep 0-60 Hz."""

    output: str
    input: str
    damping_ratio: float
    modes_used: int
    residual_flexibility: bool
    frequency_hz: list
    magnitude: list
    phase_deg: list
    unit: str


@dataclass(frozen=True)
class FuselageOutput(JsonResult):
    """The result of ``symrotor fuselage`` (keys in ``docs/cli.md``)."""

    model: str
    n_nodes: int
    n_elements: int
    n_dof: int
    masses: Masses
    rigid_body_modes: int
    frequencies_hz: list
    elastic_modes_below_60_hz: int | None
    points: dict
    frf: SweepOutput | None
    plot: str | None
    bdf: str | None

    @classmethod
    def of(cls, model_file: str, survey: FuselageSurvey, sweep_text: str | None, plot: str | None,
           bdf: str | None) -> "FuselageOutput":
        model, modes = survey.dynamics.model, survey.dynamics.modes
        groups = model.group_masses()
        f = modes.frequencies_hz
        below = elastic_modes_below(f, modes.n_rigid, SWEEP_HZ[-1], len(survey.dynamics.active))
        frf = None
        if survey.sweep is not None:
            s = survey.sweep
            out_text, in_text = sweep_text.split(",")
            frf = SweepOutput(out_text, in_text, s.damping_ratio, s.modes_used, s.residual_flexibility,
                              s.frequency_hz.tolist(), np.abs(s.response).tolist(),
                              np.degrees(np.angle(s.response)).tolist(), s.unit)
        return cls(model_file, model.n_nodes, len(model.elements), model.n_dof,
                   Masses(sum(groups.values()), groups), modes.n_rigid, f.tolist(), below,
                   {k: model.node_names[v] for k, v in model.points.items()}, frf, plot, bdf)


def elastic_modes_below(frequencies_hz: np.ndarray, n_rigid: int, limit_hz: float, n_dof: int) -> int | None:
    """How many elastic modes lie below ``limit_hz``, or None if the modes computed stop short
    of it (the count would miss the modes not computed) and are not all the model has."""
    elastic = frequencies_hz[n_rigid:]
    if len(frequencies_hz) < n_dof and (len(elastic) == 0 or elastic[-1] < limit_hz):
        return None
    return int(np.sum(elastic < limit_hz))


def sweep_pair(model: FuselageModel, text: str) -> tuple:
    """``((point, dir), (point, dir))`` of an ``OUT:DIR,IN:DIR`` argument.

    Raises
    ------
    InputError
        For a malformed argument, an unknown point or direction, or a DOF held by a support.
    """
    parts = text.split(",")
    if len(parts) != 2 or any(p.count(":") != 1 for p in parts):
        raise InputError("argument", "--frf", "must be OUT:DIR,IN:DIR, e.g. port:z,hub:z")
    pairs = []
    for p in parts:
        point, direction = p.split(":")
        if point not in model.points and point not in model.node_names:
            raise InputError("argument", "--frf", f"unknown point or node '{point}'; points: {', '.join(model.points)}")
        if direction not in DIRECTIONS:
            raise InputError("argument", "--frf", f"direction '{direction}' must be one of x y z rx ry rz")
        pairs.append((point, direction))
    if any(model.dof(*pair) in model.supports for pair in pairs):
        raise InputError("argument", "--frf", "a DOF of the sweep is held by a support")
    return tuple(pairs)


def run(args, progress: Progress) -> FuselageOutput:
    if args.export_bdf and not nastran.available():
        raise InputError("argument", "--export-bdf", nastran.NEEDS_PYNASTRAN)
    model = load_fuselage(args.model)
    free = len(model.active_dofs())  # the modes there are: one per DOF not held by a support
    count = argument("--modes", args.modes, Field(int, "", min(MODES.low, free), free))
    zeta, _ = modal_damping(model, args.damping, 0.0)  # undamped unless asked: the paper's eq. 3
    text = args.frf or (DEFAULT_SWEEP if args.plot else None)
    pair = sweep_pair(model, text) if text else None
    progress.stage(f"{len(model.elements)} elements, {model.n_dof} DOFs: {count} natural modes"
                   + (f", FRF {text} 0-60 Hz" if text else ""))
    survey = fuselage_survey(model, count, pair, zeta)
    if args.plot:
        from ..plotting import frf_plot

        s = survey.sweep
        frf_plot(s.frequency_hz, np.abs(s.response), args.plot, f"accelerance {text} ({model.source})", s.unit,
                 PLOT_ROTOR_SPEED)
    if args.export_bdf:
        nastran.export_bdf(model, args.export_bdf, n_modes=len(survey.dynamics.modes.omega))
    return FuselageOutput.of(args.model, survey, text, args.plot or None, args.export_bdf or None)


def show(out: FuselageOutput) -> None:
    m = out.masses
    print(f"{out.model}: {out.n_nodes} nodes, {out.n_elements} elements, {out.n_dof} DOFs")
    print(f"mass {m.total:.1f} kg: " + ", ".join(f"{k} {v:.1f}" for k, v in m.groups.items()))
    print(f"{out.rigid_body_modes} rigid-body modes; elastic modes (Hz):")
    el = out.frequencies_hz[out.rigid_body_modes:]
    for i in range(0, len(el), 8):
        print("  " + "".join(f"{v:8.2f}" for v in el[i:i + 8]))
    if out.elastic_modes_below_60_hz is not None:
        print(f"elastic modes below 60 Hz: {out.elastic_modes_below_60_hz}")
    elif len(el):
        print(f"elastic modes below 60 Hz: at least {len(el)} (the {len(out.frequencies_hz)} modes computed reach "
              f"{el[-1]:.1f} Hz; ask --modes for more)")
    for path, label in ((out.plot, "FRF plot"), (out.bdf, "Nastran bulk data")):
        if path:
            print(f"{label} written to {path}")
