"""Shared helpers of the study scripts: paths, CSV and Markdown output."""

from __future__ import annotations

import csv
import io
from pathlib import Path

from symrotor.io import write_text

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
CASES = MODELS / "cases"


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
