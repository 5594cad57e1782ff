"""Rotor simulations: where a time march starts, and the march from there.

A march starts from rest (the rotor at speed with the blades undeflected: the paper's
sudden start, with the inflow of the periodic state), from the periodic state at the
case's controls, from the trimmed periodic state (when the case, or a companion case with
the same rotor and flight, has ``[trim]`` targets), or from a state saved by
``symrotor trim --save``. :func:`simulate` is the one driver of all four, used by
``symrotor simulate`` and the gust studies.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from .cases import Case
from .io import Progress
from .march import MarchResult, check_march_case, march, periodic_start
from .response import RotorResponse, solve_periodic
from .state import load_state
from .trim import solve_trim

#: How a march may start.
STARTS = ("rest", "trim")


@dataclass(frozen=True)
class MarchStart:
    """Where a march begins.

    Attributes
    ----------
    kind : str
        ``"rest"`` or ``"trim"`` (a periodic state, trimmed or not).
    case : Case
        The case to march: its controls are those of the start.
    state : tuple or None
        ``(q, v)`` of every blade, (n_blades, n) each; None from rest.
    inflow : float
        Inflow ratio at the start.
    """

    kind: str
    case: Case
    state: tuple | None
    inflow: float


@dataclass(frozen=True)
class Simulation:
    """A march and where it started."""

    start: MarchStart
    result: MarchResult


def rest_start(case: Case, progress: Progress | None = None) -> MarchStart:
    """The sudden start: blades at rest, with the inflow of the periodic state."""
    progress = progress or Progress(False)
    progress.stage("inflow of the periodic state (the march starts from rest with it)")
    return MarchStart("rest", case, None, solve_periodic(case, progress=progress).inflow)


def periodic_march_start(case: Case, response: RotorResponse) -> MarchStart:
    """The start on the periodic orbit of ``response`` (its blade-1 azimuth 0), marching ``case``."""
    return MarchStart("trim", case, periodic_start(response), response.inflow)


def trimmed_start(case: Case, trim_case: Case | None = None, progress: Progress | None = None) -> MarchStart:
    """The periodic state of ``case``, trimmed when it (or ``trim_case``) has ``[trim]`` targets.

    Parameters
    ----------
    case : Case
        The case to march.
    trim_case : Case, optional
        Whose ``[trim]`` targets to trim to (same rotor and flight as ``case``), e.g. the
        gust-free twin of a gust case; default ``case`` itself. Without targets the
        periodic state at ``case``'s controls is used.
    """
    source = case if trim_case is None else trim_case
    if source.trim is None:
        return periodic_march_start(case, solve_periodic(case, progress=progress))
    trimmed = solve_trim(source, source.trim, progress)
    return periodic_march_start(case.replace_controls(trimmed.controls), trimmed.response)


def saved_start(case: Case, path: str | Path) -> MarchStart:
    """The periodic state of a saved state's controls and inflow (``symrotor trim --save``)."""
    case, guesses = load_state(path, case)
    return periodic_march_start(case, solve_periodic(case, guesses=guesses))


def simulate(case: Case, revs: float, dpsi_deg: float = 2.0, start: str = "rest", state: str | Path | None = None,
             trim_case: Case | None = None, progress: Progress | None = None,
             progress_bar: bool | Callable[[int, int], None] = False, **options) -> Simulation:
    """March ``case`` for ``revs`` revolutions from the start asked for.

    Parameters
    ----------
    case : Case
    revs : float
        Revolutions.
    dpsi_deg : float
        Step, deg of azimuth.
    start : str
        ``"rest"`` or ``"trim"`` (:data:`STARTS`); a saved ``state`` implies ``"trim"``.
    state : path, optional
        A state saved by ``symrotor trim --save``.
    trim_case : Case, optional
        For ``"trim"``: whose targets to trim to (:func:`trimmed_start`).
    progress : Progress, optional
        Announces the stages.
    progress_bar : bool or callable
        The march's ``progress(done, total)`` callback (e.g. :meth:`symrotor.io.Progress.bar`),
        or True for a bar on stderr when it is a terminal.
    **options
        Passed to :func:`symrotor.march.march` (inflow_mode, scheme, method,
        gust_time_offset, compiled, ...).

    Raises
    ------
    ValueError
        For a ``start`` not in :data:`STARTS`.
    InputError
        For a case a march cannot run (:func:`symrotor.march.check_march_case`), before
        any work.
    """
    if start not in STARTS:
        raise ValueError(f"start must be one of {STARTS}, not {start!r}")
    check_march_case(case)
    bar = Progress(True) if progress_bar is True else None
    if state is not None:
        begin = saved_start(case, state)
    elif start == "trim":
        begin = trimmed_start(case, trim_case, progress)
    else:
        begin = rest_start(case, progress)
    if progress is not None:
        progress.stage(f"marching {revs:g} revolutions, output every {dpsi_deg:g} deg")
    callback = bar.bar if bar is not None else progress_bar or None
    try:
        result = march(begin.case, revs, dpsi_deg, start=begin.state, inflow=begin.inflow, progress=callback, **options)
    finally:
        if bar is not None:
            bar.close()
    return Simulation(begin, result)
