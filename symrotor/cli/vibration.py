"""``symrotor vibration CASE.toml`` or ``--march DIR``: seat acceleration and ISO 2631-1 comfort."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..cabin_vibration import (DEFAULT_DAMPING, DEFAULT_POINTS, Airframe, CaseVibration, MarchVibration, airframe,
                               case_vibration, march_vibration, periodicity_note, write_march_vibration)
from ..cases import MAX_HARMONICS, harmonics_field, load_case
from ..conventions import G0
from ..errors import InputError
from ..io import Output, check_output
from ..fe.model import DAMPING_FIELD
from ..targets import CONTROL_NAMES
from ..vibration import DIRECTIONS, TRANSIENT_ROUTE, WEIGHTING
from .harness import Field, JsonResult, Progress, argument, compiled_option, option

NAME = "vibration"
HELP = "cabin acceleration at fuselage points (harmonics in g) and ISO 2631-1 ride comfort"

#: Harmonics below this fraction of the largest amplitude are not printed in the table.
SHOWN_FRACTION = 1e-4
#: The output options, checked before the work starts (a directory written into).
OUTPUTS = {"out": Output("directory")}


def add_arguments(p) -> None:
    compiled_option(p, "compiled code only when it is already cached for the blade model, else CasADi's virtual "
                       "machine at once (a first run answers in seconds); --compiled builds it")
    p.add_argument("case", nargs="?", default=None, help="case file (TOML); not with --march")
    p.add_argument("--march", default=None, metavar="DIR",
                   help="instead of a case: the output directory of 'symrotor simulate' (records and spectra)")
    p.add_argument("--fuselage", default=None, help="fuselage file (default the one the case names)")
    p.add_argument("--points", default=",".join(DEFAULT_POINTS),
                   help=f"named fuselage points, comma separated (default {','.join(DEFAULT_POINTS)})")
    p.add_argument("--damping", type=option(DAMPING_FIELD), default=None,
                   help=f"modal damping ratio of the elastic modes, in [0, 1) (default the fuselage file's "
                        f"[modal] damping, else {DEFAULT_DAMPING:g}; 0 is the paper's undamped eq. 3)")
    p.add_argument("--trim", action="store_true", help="trim to the case's [trim] targets first")
    p.add_argument("--harmonics", type=option(harmonics_field(1)), default=None,
                   help=f"harmonics of the periodic solution, 2N + 1 .. {MAX_HARMONICS} (default the case's)")
    p.add_argument("--skip-revs", type=option(Field(int, "", 0, 100000)), default=0, help="with --march: whole revolutions left out at the start")
    p.add_argument("--out", default=None,
                   help="with --march: directory for the CSV and PNG (default DIR_vibration beside the march's "
                        "directory, which stays the march's own set of files)")
    p.add_argument("--plot", action="store_true", help="with --march: also write the records and spectra as PNG")


@dataclass(frozen=True)
class AirframeOutput:
    """The fuselage, its damping and the ISO 2631-1 weighting of each direction."""

    fuselage: str
    damping_ratio: float
    damping_source: str
    modes_used: int
    weighting: dict

    @classmethod
    def of(cls, frame: Airframe) -> "AirframeOutput":
        return cls(frame.source, frame.damping, frame.damping_source, len(frame.transfer.modes.omega),
                   {d: f"W_{WEIGHTING[d]}" for d in DIRECTIONS})


@dataclass(frozen=True)
class VibrationOutput(JsonResult):
    """The result of ``symrotor vibration CASE.toml`` (keys in ``docs/cli.md``)."""

    case: str
    mu: float
    trimmed: bool
    controls: dict
    inflow: float
    omega: float
    rotor_frequency_hz: float
    harmonics: int
    compiled: bool
    code_note: str | None
    gust_ignored: bool
    airframe: AirframeOutput
    points: list

    @classmethod
    def of(cls, case_file: str, result: CaseVibration) -> "VibrationOutput":
        res = result.response
        case = res.case
        controls = {f"{k}_deg": math.degrees(getattr(case.controls, k)) for k in CONTROL_NAMES}
        return cls(case_file, case.mu, result.trimmed, controls, res.inflow, case.rotor.omega,
                   case.rotor.omega / (2 * math.pi), res.harmonics, result.compiled, result.code_note,
                   case.gust is not None,
                   AirframeOutput.of(result.airframe), [p.to_json() for p in result.points])


@dataclass(frozen=True)
class MarchPoint:
    """One point through a march: peaks, r.m.s. (plain and weighted), total value, comfort."""

    point: str
    peak_ms2: dict
    peak_g: dict
    rms_ms2: dict
    weighted_rms_ms2: dict
    total_value_ms2: float
    comfort: list


@dataclass(frozen=True)
class MarchVibrationOutput(JsonResult):
    """The result of ``symrotor vibration --march DIR`` (keys in ``docs/cli.md``)."""

    march: str
    case: str | None
    march_completed: bool
    transform: str
    skip_revs: int
    revolutions: int
    samples: int
    duration_s: float
    sample_rate_hz: float
    frequency_resolution_hz: float
    omega: float
    airframe: AirframeOutput
    points: list
    end_mismatch: float
    note: str | None
    files: dict

    @classmethod
    def of(cls, result: MarchVibration, skip_revs: int, files: dict) -> "MarchVibrationOutput":
        dt = float(result.t[1] - result.t[0])
        points = []
        for i, p in enumerate(result.points):
            acc = result.acceleration[:, i, :]
            peak = {d: float(np.max(np.abs(acc[:, j]))) for j, d in enumerate(DIRECTIONS)}
            rms = {d: float(np.sqrt(np.mean(acc[:, j] ** 2))) for j, d in enumerate(DIRECTIONS)}
            points.append(MarchPoint(p.point, peak, {d: v / G0 for d, v in peak.items()}, rms, dict(p.weighted_rms),
                                     p.total_value, list(p.comfort)))
        return cls(result.record.directory, result.record.case, result.record.stopped is None, TRANSIENT_ROUTE,
                   skip_revs, result.revolutions, result.count, result.count * dt, 1.0 / dt, 1.0 / (result.count * dt),
                   result.omega, AirframeOutput.of(result.airframe), points, result.end_mismatch,
                   periodicity_note(result), files)


def _points(text: str) -> tuple:
    """The point names of a comma-separated ``--points``."""
    return tuple(p.strip() for p in text.split(",") if p.strip())


def _run_march(args) -> MarchVibrationOutput:
    """``--march DIR``: read the march, transform it, write its records and spectra."""
    if args.case is not None or args.trim or args.harmonics is not None:
        raise InputError("argument", "--march", "takes no case file, --trim or --harmonics (the march has its own)")
    skip = args.skip_revs
    march_dir = Path(args.march).resolve()
    out = Path(args.out).resolve() if args.out else march_dir.parent / f"{march_dir.name}_vibration"
    if out == march_dir or march_dir in out.parents:
        raise InputError("argument", "--out", f"must lie outside the march directory {args.march}, which holds "
                                              "the march's own set of files")
    if args.out is None:  # a given --out was checked by the harness before the work started
        check_output(out, OUTPUTS["out"], "--out")
    result = march_vibration(args.march, args.fuselage, _points(args.points), args.damping, skip)
    files = write_march_vibration(result, out, args.plot)
    return MarchVibrationOutput.of(result, skip, files)


def run(args, progress: Progress) -> VibrationOutput | MarchVibrationOutput:
    if args.march is not None:
        return _run_march(args)
    if args.case is None:
        raise InputError("argument", "case", "missing: give a case file, or --march DIR")
    for name, given in (("--out", args.out is not None), ("--plot", args.plot), ("--skip-revs", args.skip_revs)):
        if given:
            raise InputError("argument", name, "goes with --march DIR (a march's records), not with a case file")
    case = load_case(args.case)
    if args.harmonics is not None:
        case = replace(case, harmonics=argument("--harmonics", args.harmonics, harmonics_field(case.rotor.n_blades)))
    frame = airframe(args.fuselage, case, _points(args.points), args.damping)
    return VibrationOutput.of(args.case, case_vibration(case, frame, args.trim, args.compiled, progress))


def _show_airframe(a: AirframeOutput) -> None:
    print(f"fuselage {a.fuselage}: modal damping {a.damping_ratio:.1%} of critical ({a.damping_source}), "
          f"{a.modes_used} modes")


def _show_comfort(points: list) -> None:
    """The ISO 2631-1 table: weighted r.m.s. per direction, total value, comfort band."""
    print("ISO 2631-1 ride comfort (seated; W_d on x, y, W_k on z, band-limited 0.4-100 Hz), r.m.s. m/s^2:")
    print(f"  {'point':<12}{'a_wx':>9}{'a_wy':>9}{'a_wz':>9}{'a_v':>9}   comfort (Annex C)")
    for p in points:
        w = p["weighted_rms_ms2"]
        print(f"  {p['point']:<12}{w['x']:>9.4f}{w['y']:>9.4f}{w['z']:>9.4f}{p['total_value_ms2']:>9.4f}   "
              + " / ".join(p["comfort"]))


def show(out) -> None:
    if isinstance(out, MarchVibrationOutput):
        return _show_march(out)
    c = out.controls
    how = "trimmed" if out.trimmed else "case controls"
    print(f"{out.case}: mu {out.mu:.3f}, theta0 {c['theta0_deg']:.3f}, theta1c {c['theta1c_deg']:.3f}, "
          f"theta1s {c['theta1s_deg']:.3f} deg ({how}), lambda {out.inflow:.5f}, "
          f"{'compiled code' if out.compiled else 'virtual machine'}")
    if out.gust_ignored:
        print("note: the case's gust is transient; the periodic response ignores it (use simulate and --march)")
    _show_airframe(out.airframe)
    names = [p["point"] for p in out.points]
    print(f"acceleration amplitude (peak), g (1/rev = {out.rotor_frequency_hz:.3f} Hz):")
    print("     n    f Hz" + "".join(f"{f'{name} {d}':>14}" for name in names for d in DIRECTIONS))
    rows = list(zip(*(p["harmonics"][d] for p in out.points for d in DIRECTIONS)))
    largest = max((h["amplitude_g"] for row in rows for h in row), default=0.0)
    quiet = []  # harmonics at round-off against the largest: listed, not printed as values
    for row in rows:
        if max(h["amplitude_g"] for h in row) < SHOWN_FRACTION * largest:
            quiet.append(str(row[0]["n"]))
            continue
        print(f"  {row[0]['n']:>4}{row[0]['frequency_hz']:>8.2f}" + "".join(f"{h['amplitude_g']:>14.3g}" for h in row))
    if quiet:
        print(f"  (n = {', '.join(quiet)}: below {SHOWN_FRACTION:g} of the largest; all in --json)")
    _show_comfort(out.points)
    if out.code_note:
        print(f"note: {out.code_note}")


def _show_march(out: MarchVibrationOutput) -> None:
    print(f"{out.march}: {out.revolutions} revolutions ({out.samples} samples, {out.duration_s:.3f} s"
          + (f", after skipping {out.skip_revs}" if out.skip_revs else "") + f"), lines every "
          f"{out.frequency_resolution_hz:.3f} Hz" + ("" if out.march_completed else " (the march stopped early)"))
    print(f"transform: {out.transform}")
    if out.note:
        print(f"note: {out.note}")
    _show_airframe(out.airframe)
    print("peak acceleration, g:")
    for p in out.points:
        print(f"  {p.point:<12}" + "  ".join(f"{d} {p.peak_g[d]:.5f}" for d in DIRECTIONS))
    _show_comfort([{"point": p.point, "weighted_rms_ms2": p.weighted_rms_ms2, "total_value_ms2": p.total_value_ms2,
                    "comfort": p.comfort} for p in out.points])
    print("files: " + ", ".join(out.files.values()))
