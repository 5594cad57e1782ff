"""Cabin vibration of a flight case or of a march on disk: the drivers of ``symrotor vibration``.

Two routes to the acceleration at named fuselage points (the airframe and the transforms
are :mod:`symrotor.vibration`'s):

* **periodic** (:func:`case_vibration`): the case's periodic response at its controls (or
  trimmed first), its hub-load harmonics ``F_n`` and ``a_n = H_A(n Omega) F_n`` for
  ``n = 1 .. 2N + 1``; the ISO 2631-1 weighted r.m.s. sums those lines;
* **march** (:func:`march_vibration`): the hub-load history of ``symrotor simulate`` over
  whole revolutions, taken as one period of a Fourier series (FFT, no window, no zero
  padding), every line through the accelerance and back to time by the inverse FFT; the
  weighted r.m.s. is that of the weighted record over the run.

The airframe (:func:`airframe`) is the fuselage file given, else the one the case names;
its elastic modes are damped at the ratio given, else the file's ``[modal] damping``, else
:data:`DEFAULT_DAMPING`. Units SI (m/s^2, Hz, s); ``amplitude_g`` in standard gravities.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .cabin import CabinTransfer
from .cases import Case, load_case
from .codegen import compile_default, compiling, runs_compiled
from .errors import InputError
from .fe.analysis import modal_damping
from .fe.model import FuselageModel, load_fuselage
from .io import Progress
from .models import build_blade_model
from .response import PERIODIC_FUNCTIONS, RotorResponse, solve_periodic
from .simio import MarchRecord, read_march, write_csv
from .trim import solve_trim
from .vibration import DIRECTIONS, periodic_vibration, transfer_for, transient_vibration

#: The cabin points of the paper's Tables 5-6.
DEFAULT_POINTS = ("port", "starboard")
#: Modal damping of the elastic modes when neither the command line nor the fuselage file
#: sets one: 2 % of critical, the value fuselage analysts assume (0 is the paper's eq. 3).
DEFAULT_DAMPING = 0.02
#: The node the rotor's loads go into.
HUB = "hub"


@dataclass(frozen=True)
class Airframe:
    """The fuselage of a vibration analysis and its accelerance to the points.

    Attributes
    ----------
    source : str
        The fuselage file.
    points : tuple of str
    damping : float
        Modal damping ratio of the elastic modes.
    damping_source : str
        ``"argument"``, ``"fuselage file"`` or ``"default"``.
    transfer : CabinTransfer
        Hub loads to the x, y, z acceleration of every point.
    """

    source: str
    points: tuple
    damping: float
    damping_source: str
    transfer: CabinTransfer


def _check_points(model: FuselageModel, points: tuple) -> None:
    """Refuse a fuselage without the hub and point names it does not have."""
    if HUB not in model.points and HUB not in model.node_names:
        raise InputError(model.source, "points.hub", "missing: the fuselage needs a 'hub' point (or node), "
                                                     "where the rotor's loads go in")
    if not points:
        raise InputError("argument", "--points", "no points given")
    for point in points:
        if point not in model.points and point not in model.node_names:
            raise InputError("argument", "--points", f"unknown point '{point}' of {model.source}; "
                                                     f"its named points: {', '.join(model.points)} (or any node name)")
    if len(set(points)) != len(points):
        raise InputError("argument", "--points", "a point is named twice")


def airframe(fuselage: str | Path | None, case: Case | None, points=DEFAULT_POINTS,
             damping: float | None = None, model: FuselageModel | None = None) -> Airframe:
    """The airframe of an analysis: ``fuselage``, else the file ``case`` names.

    Parameters
    ----------
    fuselage : str or Path, optional
        A fuselage file; None for the case's.
    case : Case, optional
        The case whose ``fuselage`` key is used when ``fuselage`` is None.
    points : sequence of str
        Named points (or nodes) of the fuselage.
    damping : float, optional
        Modal damping ratio (already checked to be in [0, 1)); None for the file's
        ``[modal] damping``, else :data:`DEFAULT_DAMPING`.
    model : FuselageModel, optional
        The fuselage already parsed (the file with a sweep's values set) instead of reading it.

    Raises
    ------
    InputError
        No fuselage, a fuselage without the hub, or an unknown point.
    """
    path = fuselage if fuselage is not None else (case.fuselage if case is not None else None)
    if path is None:
        where = case.source if case is not None else "argument"
        raise InputError(where, "fuselage", "no fuselage: name one in the case (fuselage = \"...\") or give --fuselage")
    if fuselage is None and not Path(path).is_file():
        raise InputError(case.source, "fuselage", f"fuselage file {path} not found")
    model = load_fuselage(path) if model is None else model
    points = tuple(points)
    _check_points(model, points)
    zeta, source = modal_damping(model, damping, DEFAULT_DAMPING)
    return Airframe(str(path), points, zeta, source, transfer_for(model, list(points), zeta=zeta))


def compiled_route(case: Case, compiled: bool | None) -> tuple[bool, str | None]:
    """Whether the rotor solves run compiled code, and a note when they do not though they could.

    ``compiled`` True or False decides; None (the vibration command's default) runs
    compiled code only when it is enabled (:func:`symrotor.codegen.compile_default`) and
    already cached for this blade model, so that a first run answers in seconds on CasADi's
    virtual machine instead of compiling for a minute or more.
    """
    if compiled is not None:
        return compiled, None
    if not compile_default():
        return False, None
    # One compiled set serves the periodic solver and the trim.
    if build_blade_model(case.rotor.discretisation).fast_is_cached(PERIODIC_FUNCTIONS):
        return True, None
    return False, ("ran on CasADi's virtual machine: no compiled code is cached for this blade model; "
                   "--compiled builds it once (a minute or more) and later runs load it")


@dataclass(frozen=True)
class CaseVibration:
    """Seat vibration of a flight case (:func:`case_vibration`).

    Attributes
    ----------
    response : RotorResponse
        The periodic response (its case carries the controls used).
    trimmed : bool
    compiled : bool
        Whether the rotor solves ran compiled code.
    code_note : str or None
        Why they did not though compiled code is enabled (:func:`compiled_route`).
    airframe : Airframe
    points : list of PointVibration
        One per point, harmonics ``n = 1 .. 2N + 1``.
    """

    response: RotorResponse
    trimmed: bool
    compiled: bool
    code_note: str | None
    airframe: Airframe
    points: list


def case_vibration(case: Case, frame: Airframe, trim: bool = False, compiled: bool | None = None,
                   progress: Progress | None = None) -> CaseVibration:
    """Periodic response (trimmed first with ``trim``), hub loads and the points' vibration.

    Raises
    ------
    InputError
        ``trim`` for a case without a ``[trim]`` table.
    ConvergenceError
        If the trim or the periodic solve does not converge.
    """
    progress = progress or Progress(False)
    if trim and case.trim is None:
        raise InputError(case.source, "trim", "missing table: the case has no trim targets for --trim")
    use, note = compiled_route(case, compiled)
    with compiling(use):
        if trim:
            response = solve_trim(case, case.trim, progress).response
        else:
            progress.stage(f"periodic response, H = {case.harmonics}")
            response = solve_periodic(case, progress=progress)
    progress.stage(f"hub loads through {frame.source} ({len(frame.transfer.modes.omega)} modes, "
                   f"damping {frame.damping:.1%})")
    seats = periodic_vibration(response.hub_harmonics(), case.rotor.omega, frame.transfer, list(frame.points),
                               range(1, response.n_max + 1))
    return CaseVibration(response, trim, runs_compiled(use), note, frame, seats)


@dataclass(frozen=True)
class MarchVibration:
    """Seat vibration through a march (:func:`march_vibration`).

    Attributes
    ----------
    record : MarchRecord
        The march as read.
    first, count : int
        The samples used: ``count`` from index ``first``, whole revolutions.
    revolutions : int
    omega : float
        Rotor speed of the march, rad/s (from its azimuth and time).
    airframe : Airframe
    points : list of PointVibration
        Lines at ``k / T`` (``T`` the record's length), weighted r.m.s. over the record.
    t : numpy.ndarray
        (count,) times of the samples used, s.
    acceleration : numpy.ndarray
        (count, n_points, 3) acceleration at the points, x, y, z, m/s^2, mean removed.
    end_mismatch : float
        How far the hub loads one period after the window's start are from those at its
        start: the largest over the six loads of the difference over the load's range in
        the window. The transform takes the window as one period, so a record that is not
        periodic (a transient, a gust) wraps its end onto its start.
    """

    record: MarchRecord
    first: int
    count: int
    revolutions: int
    omega: float
    airframe: Airframe
    points: list
    t: np.ndarray
    acceleration: np.ndarray
    end_mismatch: float

    @property
    def frequency_hz(self) -> np.ndarray:
        """Frequencies of the spectral lines, Hz."""
        return self.points[0].frequency_hz


def whole_revolutions(record: MarchRecord, skip_revs: int) -> tuple[int, int, int, float]:
    """``(first, count, revolutions, omega)``: the longest run of whole revolutions of
    ``record`` after its first ``skip_revs``, with the last sample (one period after the
    first) left out, and the rotor speed (rad/s).

    Raises
    ------
    InputError
        Unequal steps, a step that does not divide a revolution, or less than one
        revolution left.
    """
    t, psi, src = record.t, record.psi, record.directory
    if len(t) < 3:
        raise InputError(src, "t", f"{len(t)} samples: too short for a spectrum")
    dt, dpsi = np.diff(t), np.diff(psi)
    if not (np.allclose(dt, dt[0], rtol=1e-6) and np.allclose(dpsi, dpsi[0], rtol=1e-6)) or dt[0] <= 0:
        raise InputError(src, "t", "samples are not equally spaced in time and azimuth")
    per_rev_float = 2 * math.pi / dpsi[0]
    per_rev = int(round(per_rev_float))
    if abs(per_rev_float - per_rev) > 1e-6 * per_rev:
        raise InputError(src, "psi", f"the azimuth step {math.degrees(dpsi[0]):g} deg does not divide a revolution; "
                                     "march with a --dpsi-deg that divides 360")
    first = skip_revs * per_rev
    revs = (len(t) - 1 - first) // per_rev
    if revs < 1:
        done = (len(t) - 1) / per_rev
        raise InputError(src, "t", f"{done:.2f} revolutions marched: less than one whole revolution after "
                                   f"skipping {skip_revs}")
    return first, revs * per_rev, revs, float(dpsi[0] / dt[0])


def march_vibration(directory: str | Path, fuselage: str | Path | None = None, points=DEFAULT_POINTS,
                    damping: float | None = None, skip_revs: int = 0) -> MarchVibration:
    """The vibration at ``points`` through a march written by ``symrotor simulate``.

    Parameters
    ----------
    directory : str or Path
        The march's output directory.
    fuselage : str or Path, optional
        The airframe; None for the one the march's case file names.
    points, damping
        As for :func:`airframe`.
    skip_revs : int
        Whole revolutions left out at the start (e.g. a sudden start's transient).

    Raises
    ------
    InputError
        A directory that is not a march, a record without a whole revolution, no fuselage.
    """
    record = read_march(directory)
    first, count, revs, omega = whole_revolutions(record, skip_revs)
    case = None
    if fuselage is None:
        if record.case is None or not Path(record.case).is_file():
            raise InputError(record.directory, "fuselage", f"the march's case {record.case} cannot be read for its "
                                                           "fuselage; give --fuselage")
        case = load_case(record.case)
    frame = airframe(fuselage, case, points, damping)
    used = slice(first, first + count)
    t = record.t[used]
    seats, _, acc = transient_vibration(t, {k: v[used] for k, v in record.hub.items()}, frame.transfer,
                                        list(frame.points))
    end = min(first + count, len(record.t) - 1)  # the sample one period on
    mismatch = max(abs(v[end] - v[first]) / max(np.ptp(v[used]), 1e-300) for v in record.hub.values())
    return MarchVibration(record, first, count, revs, omega, frame, seats, t, acc, float(mismatch))


#: Above this end mismatch (:class:`MarchVibration`) the record is said not to be periodic.
PERIODIC_TOLERANCE = 0.05


def periodicity_note(result: MarchVibration) -> str | None:
    """A warning when the window is not periodic enough for the transform, else None."""
    if result.end_mismatch <= PERIODIC_TOLERANCE:
        return None
    return (f"the record is not periodic (its hub loads one period on differ from its start by "
            f"{100 * result.end_mismatch:.0f} % of their range): the transform wraps its end onto its start, "
            "which shows as spurious peaks at both ends and broadband lines; start the march on the periodic "
            "orbit (--start trim), skip its start-up with --skip-revs, or read the spectrum as indicative")


def _columns(points: tuple, suffix: str) -> list[str]:
    return [f"{p}_{d}_{suffix}" for p in points for d in DIRECTIONS]


def write_march_vibration(result: MarchVibration, directory: str | Path, plot: bool = False) -> dict:
    """Write the acceleration records and amplitude spectra (CSV; PNG with ``plot``).

    Files in ``directory``: ``vibration_time.csv`` (``t_s`` and ``<point>_<x|y|z>_ms2``),
    ``vibration_spectrum.csv`` (``frequency_hz`` and ``<point>_<x|y|z>_amplitude_ms2``, the
    peak amplitude of each Fourier line) and, with ``plot``, ``vibration_time.png`` and
    ``vibration_spectrum.png``. Returns the files written by kind.
    """
    d = Path(directory)
    points = result.airframe.points
    acc = result.acceleration.reshape(len(result.t), -1)
    spectra = np.column_stack([np.abs(p.acceleration[k]) for p in result.points for k in DIRECTIONS])
    files = {"time_csv": str(d / "vibration_time.csv"), "spectrum_csv": str(d / "vibration_spectrum.csv")}
    write_csv(files["time_csv"], ["t_s"] + _columns(points, "ms2"), np.column_stack([result.t, acc]))
    write_csv(files["spectrum_csv"], ["frequency_hz"] + _columns(points, "amplitude_ms2"),
              np.column_stack([result.frequency_hz, spectra]))
    if plot:
        from .plotting import vibration_plots

        files["time_png"], files["spectrum_png"] = str(d / "vibration_time.png"), str(d / "vibration_spectrum.png")
        vibration_plots(result.t, result.acceleration, result.frequency_hz, spectra.reshape(-1, len(points), 3),
                        points, result.omega, files["time_png"], files["spectrum_png"])
    return files
