"""Shared helpers of the study scripts: paths, the checked ``--out``, CSV and Markdown output."""

from __future__ import annotations

import argparse
import csv
import io
import math
import os
from dataclasses import replace
from pathlib import Path

from symrotor.errors import InputError
from symrotor.io import Output, check_output, write_text

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
CASES = MODELS / "cases"


#: Where the gust marches start on the gust clock, s: the paper's gust arrives 100 s after
#: the sudden start, long after the start transient has died (docs/theory.md, section 13).
GUST_MARCH_START = 99.0

#: The quick form of the studies, asked for by ``symrotor paper --quick`` through
#: ``$SYMROTOR_PAPER_QUICK=1`` (:data:`symrotor.paper.QUICK_ENV`): the fewest harmonics the
#: periodic solution allows, gust marches with coarser output and a shorter tail. A smoke
#: test of every study, not the reproduction.
QUICK = os.environ.get("SYMROTOR_PAPER_QUICK", "").strip() not in ("", "0")
#: Seconds marched after the gust has passed: full and quick.
GUST_TAIL_S = 0.5 if QUICK else 2.0
#: Output spacing of the gust marches, deg of azimuth: full and quick.
GUST_DPSI_DEG = 4.0 if QUICK else 2.0


def study_case(name: str):
    """The shipped case ``models/cases/<name>``; in the quick form with 2N + 1 harmonics."""
    from symrotor.cases import load_case

    case = load_case(CASES / name)
    return replace(case, harmonics=2 * case.rotor.n_blades + 1) if QUICK else case


def march_through_gust(gust_case: str, trim_case: str, dpsi_deg: float | None = None, method: str = "radau",
                       **options):
    """Trim ``trim_case``, then march ``gust_case`` with those controls from the periodic state
    at :data:`GUST_MARCH_START` through the gust and :data:`GUST_TAIL_S` beyond.

    ``gust_case`` and ``trim_case`` name files in ``models/cases/`` (same rotor and flight,
    the second with ``[trim]``); ``method`` (the fast Radau route by default; output every
    ``dpsi_deg``, default :data:`GUST_DPSI_DEG`) and ``options`` go to :func:`symrotor.simulation.simulate`.
    Returns ``(case, result)``; the result's times start at 0, i.e. at the start time.
    """
    from symrotor.simulation import simulate

    dpsi_deg = GUST_DPSI_DEG if dpsi_deg is None else dpsi_deg
    case = study_case(gust_case)
    duration = (case.gust.onset - GUST_MARCH_START) + case.gust.duration(case.flight_speed) + GUST_TAIL_S
    revs = duration * case.rotor.omega / (2 * math.pi)
    sim = simulate(case, revs, dpsi_deg, start="trim", trim_case=study_case(trim_case),
                   gust_time_offset=GUST_MARCH_START, method=method, **options)
    return sim.start.case, sim.result


def radau_options(spec: str):
    """The Radau route's options from ``"STEP"`` or ``"STEP:J"`` (deg of azimuth; steps that share
    a Newton matrix), the rest default: the ``--radau-steps`` of the studies that compare steps."""
    from symrotor.radau import RadauOptions

    step, _, every = spec.partition(":")
    return RadauOptions(step_deg=float(step), jacobian_every=int(every or RadauOptions().jacobian_every))


def out_directory(text: str) -> Path:
    """The argparse ``type`` of a study's ``--out``: the directory, checked before the study
    computes anything (:func:`symrotor.io.check_output`), so that a bad path is one line and
    exit status 2 at once rather than a traceback after the work."""
    try:
        return check_output(text, Output("directory"), "--out")
    except InputError as exc:
        raise argparse.ArgumentTypeError(exc.problem) from None


def write_csv(path: Path, header: list[str], rows: list[list]) -> None:
    """Write a CSV file atomically."""
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(header)
    w.writerows(rows)
    write_text(path, buf.getvalue())


def markdown_table(header: list[str], rows: list[list], fmt: str = "{:.4g}") -> str:
    """A Markdown table; floats formatted with ``fmt``."""
    def cell(v):
        return fmt.format(v) if isinstance(v, float) else str(v)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)


def run_study_sweep(sweep, out: Path, workers: int = 1, scheduler: str | None = None, report=None):
    """Run a study's sweep (:func:`symrotor.sweeprun.run_sweep`, compiled code) into ``out``, in
    ``workers`` local processes or on the Dask cluster ``scheduler``. Returns the SweepRun,
    or None after Ctrl-C or SIGTERM (one line on stderr: the finished cases are kept and the
    same command resumes)."""
    import sys

    from symrotor import interrupts
    from symrotor.errors import SymrotorError
    from symrotor.sweeprun import run_sweep

    try:
        with interrupts.recorded():
            if scheduler:
                from symrotor.sweepdask import cluster
                with cluster(scheduler) as client:
                    return run_sweep(sweep, out, compiled=True, report=report, client=client)
            return run_sweep(sweep, out, workers, compiled=True, report=report)
    except KeyboardInterrupt:
        print(f"\ninterrupted: the finished cases are kept in {out}; the same command resumes", file=sys.stderr)
        return None
    except SymrotorError as exc:
        raise SystemExit(f"error: {exc}") from None


def read_table(path) -> list[dict]:
    """The rows of a sweep's results.csv as dicts of strings, ``converged`` a bool."""
    with open(path, newline="") as f:
        return [{**r, "converged": r["converged"] == "True"} for r in csv.DictReader(f)]
