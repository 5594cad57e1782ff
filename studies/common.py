"""Shared helpers of the study scripts: paths, the checked ``--out``, CSV and Markdown output."""

from __future__ import annotations

import argparse
import csv
import io
import math
from pathlib import Path

from symrotor.errors import InputError
from symrotor.io import Output, check_output, write_text

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
CASES = MODELS / "cases"


#: Where the gust marches start on the gust clock, s: the paper's gust arrives 100 s after
#: the sudden start, long after the start transient has died (docs/theory.md, section 13).
GUST_MARCH_START = 99.0


def march_through_gust(gust_case: str, trim_case: str, dpsi_deg: float = 2.0, method: str = "radau", **options):
    """Trim ``trim_case``, then march ``gust_case`` with those controls from the periodic state
    at :data:`GUST_MARCH_START` through the gust and 2 s beyond.

    ``gust_case`` and ``trim_case`` name files in ``models/cases/`` (same rotor and flight,
    the second with ``[trim]``); ``method`` (the fast Radau route by default; output every
    ``dpsi_deg``) and ``options`` go to :func:`symrotor.simulation.simulate`.
    Returns ``(case, result)``; the result's times start at 0, i.e. at the start time.
    """
    from symrotor.cases import load_case
    from symrotor.simulation import simulate

    case = load_case(CASES / gust_case)
    duration = (case.gust.onset - GUST_MARCH_START) + case.gust.duration(case.flight_speed) + 2.0
    revs = duration * case.rotor.omega / (2 * math.pi)
    sim = simulate(case, revs, dpsi_deg, start="trim", trim_case=load_case(CASES / trim_case),
                   gust_time_offset=GUST_MARCH_START, method=method, **options)
    return sim.start.case, sim.result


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
