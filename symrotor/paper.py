"""The paper reproduced in one call: every study script, the checked statements, the report.

:func:`reproduce` runs the study scripts of a source checkout (``studies/<name>.py --out
DIR``, each in its own Python process, one after the other) into one directory, decides the
paper's qualitative statements from the CSV files they wrote
(:mod:`symrotor.paper_statements`), and writes ``REPORT.md`` (Markdown) and ``index.html``
(one self-contained page: the figures embedded, the tables as HTML tables,
:mod:`symrotor.paper_html`) there. A study that fails is recorded with the end of its
error output and does not stop the others.

``quick=True`` sets ``$SYMROTOR_PAPER_QUICK=1`` for the studies: those that honour it solve
with fewer harmonics and march the gusts with coarser output and a shorter tail
(``studies/common.py``); the numbers are then a smoke test, not the reproduction.

``symrotor paper`` (:mod:`symrotor.cli.paper`) and ``studies/reproduce_all.py`` both call
:func:`reproduce`.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import time
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import Callable, Sequence

from . import __version__
from .errors import InputError
from .io import write_text
from .paper_html import render_html
from .paper_statements import NOT_CHECKED, NOT_REPRODUCED, REPRODUCED, check_statements

__all__ = ["QUICK_ENV", "STUDIES", "PaperRun", "StudyRecord", "reproduce", "report_markdown", "studies_directory"]

#: The studies in the paper's order: script name and what of the paper it reproduces.
STUDIES = (
    ("blade_frequencies", "blade data (Tables 2-3): rotating frequencies at the Table 4 collectives"),
    ("fig02_frf", "Fig. 2: port vertical accelerance per hub vertical force"),
    ("fig03_06_hub_harmonics", "Figs 3-6: root vertical-shear and thrust harmonics, symmetric and asymmetric"),
    ("table04_trim", "Table 4: trim controls under five trim definitions"),
    ("fig07_10_argand", "Figs 7-10: Argand diagrams of the cabin vertical acceleration"),
    ("table05_06_cabin", "Tables 5-6: 1/rev and 4/rev cabin vertical acceleration"),
    ("fig11_gust_tip", "Fig. 11: tip flap through a vertical gust"),
    ("fig12_15_gust_spectra", "Figs 12-15: cabin acceleration spectra through gusts"),
    ("root_load_methods", "root loads: force summation against the modal method"),
)
#: The environment variable naming the studies' directory (for an installed package).
STUDIES_VARIABLE = "SYMROTOR_STUDIES"
#: The environment variable that asks the studies for their quick form.
QUICK_ENV = "SYMROTOR_PAPER_QUICK"
#: The files of a run that are not a study's.
RUN_FILES = ("REPORT.md", "index.html")


@dataclass(frozen=True)
class StudyRecord:
    """One study script's run.

    Attributes
    ----------
    name, reproduces : str
        The script (``studies/<name>.py``) and what of the paper it reproduces.
    ok : bool
        Whether it exited with status 0.
    seconds : float
        Wall time, s.
    stdout : str
        What it printed (our numbers beside the paper's).
    stderr : str
        The last lines of its error output when it failed, else empty.
    files : list
        The files it wrote (names in the run directory), sorted.
    """

    name: str
    reproduces: str
    ok: bool
    seconds: float
    stdout: str
    stderr: str
    files: list

    def to_json(self) -> dict:
        return {"name": self.name, "reproduces": self.reproduces, "ok": self.ok, "seconds": self.seconds,
                "files": self.files, "error": self.stderr}


@dataclass(frozen=True)
class PaperRun:
    """A run of :func:`reproduce` (JSON keys in ``docs/cli.md``)."""

    out: str
    quick: bool
    seconds: float
    studies: list
    statements: list
    report: str
    html: str
    failed: list = field(default_factory=list)

    def counts(self) -> dict[str, int]:
        """How many statements got each verdict."""
        return {v: sum(s.verdict == v for s in self.statements) for v in (REPRODUCED, NOT_REPRODUCED, NOT_CHECKED)}

    def to_json(self) -> dict:
        return {"out": self.out, "quick": self.quick, "seconds": self.seconds, "report": self.report,
                "html": self.html, "failed": self.failed, "counts": self.counts(),
                "studies": [r.to_json() for r in self.studies], "statements": [s.to_json() for s in self.statements]}


def studies_directory() -> Path:
    """The ``studies/`` directory: ``$SYMROTOR_STUDIES`` (``studies/reproduce_all.py`` sets it
    to its own), else that of the source checkout this package runs from, else the working
    directory's (a package installed from a checkout, run from its root).

    Raises
    ------
    InputError
        If there is none (an installed package without its source tree).
    """
    beside = Path(__file__).resolve().parents[1] / "studies"
    given = [Path(os.environ[STUDIES_VARIABLE])] if os.environ.get(STUDIES_VARIABLE) else []
    for path in (*given, beside, Path.cwd() / "studies"):
        if (path / "common.py").is_file() and (path / "reproduce_all.py").is_file():
            return path
    raise InputError("argument", "paper", f"the study scripts are not here ({beside}) nor in ./studies: run in "
                                          "a source checkout of symrotor")


def _stamps(out: Path) -> dict[str, int]:
    """Modification times (ns) of the files in ``out``, the run's own files excepted."""
    return {p.name: p.stat().st_mtime_ns for p in out.iterdir() if p.is_file() and p.name not in RUN_FILES}


def _last_lines(text: str, n: int) -> str:
    lines = [ln for ln in text.replace("\r", "\n").splitlines() if ln.strip()]
    return "\n".join(lines[-n:])


def _environment(quick: bool) -> dict[str, str]:
    """The studies' environment: their checkout's package first on the path, the quick flag as asked."""
    env = dict(os.environ)
    root = str(studies_directory().parent)
    env["PYTHONPATH"] = os.pathsep.join([root] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env.pop(QUICK_ENV, None)
    if quick:
        env[QUICK_ENV] = "1"
    return env


def run_study(name: str, out: Path, quick: bool = False) -> StudyRecord:
    """Run ``studies/<name>.py --out out`` in its own process; return its record.

    An interrupt (Ctrl-C, SIGTERM) stops the study's process too and is raised again.
    """
    script = studies_directory() / f"{name}.py"
    before = _stamps(out)
    started = time.perf_counter()
    proc = subprocess.Popen([sys.executable, str(script), "--out", str(out)], cwd=script.parents[1],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_environment(quick))
    try:
        stdout, stderr = proc.communicate()
    except KeyboardInterrupt:
        proc.terminate()
        proc.wait()
        raise
    seconds = time.perf_counter() - started
    written = sorted(n for n, stamp in _stamps(out).items() if before.get(n) != stamp)
    ok = proc.returncode == 0
    return StudyRecord(name, dict(STUDIES)[name], ok, round(seconds, 1), stdout.strip(),
                       "" if ok else _last_lines(stderr, 15), written)


def chosen_studies(only: Sequence[str] | None) -> list[str]:
    """The study names to run, in the paper's order.

    Raises
    ------
    InputError
        For a name that is not a study.
    """
    names = [n for n, _ in STUDIES]
    unknown = sorted(set(only or ()) - set(names))
    if unknown:
        raise InputError("argument", "--only", f"no study {', '.join(unknown)}; the studies are {', '.join(names)}")
    return [n for n in names if not only or n in only]


def reproduce(out: str | Path, only: Sequence[str] | None = None, quick: bool = False,
              stage: Callable[[str], None] | None = None) -> PaperRun:
    """Run the studies into ``out``, check the statements and write ``REPORT.md`` and ``index.html``.

    Parameters
    ----------
    out : str or Path
        The directory (created if needed; files of earlier runs are replaced).
    only : sequence of str, optional
        Run only these studies (names of :data:`STUDIES`); the statements whose files they
        do not write are *not checked*.
    quick : bool
        The studies' quick form (:data:`QUICK_ENV`).
    stage : callable, optional
        Called with a line before each study (e.g. :meth:`symrotor.io.Progress.stage`).

    Returns
    -------
    PaperRun
    """
    names = chosen_studies(only)
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    records = []
    for k, name in enumerate(names, 1):
        if stage:
            stage(f"study {k}/{len(names)}: {name}")
        records.append(run_study(name, out, quick))
    fresh = {f for r in records for f in r.files}
    statements = check_statements(out, fresh)
    run = PaperRun(str(out), quick, round(time.perf_counter() - started, 1), records, statements,
                   str(out / "REPORT.md"), str(out / "index.html"), [r.name for r in records if not r.ok])
    write_text(out / "REPORT.md", report_markdown(run))
    write_text(out / "index.html", render_html(run, out))
    return run


def _demoted(markdown: str) -> str:
    """``markdown`` with its headings two levels down, to sit under a study's section."""
    return "\n".join("##" + ln if ln.startswith("#") else ln for ln in markdown.splitlines())


def _statements_markdown(run: PaperRun) -> list[str]:
    counts = run.counts()
    lines = ["## The paper's statements, checked", "",
             f"{counts[REPRODUCED]} reproduced, {counts[NOT_REPRODUCED]} not reproduced, {counts[NOT_CHECKED]} "
             "not checked. Each verdict is a rule applied to the CSV files of this run "
             "(`symrotor/paper_statements.py`).", "",
             "| # | source | statement | rule | verdict | numbers |", "|---|---|---|---|---|---|"]
    for k, s in enumerate(run.statements, 1):
        verdict = s.verdict if s.verdict == REPRODUCED else f"**{s.verdict}**"
        lines.append(f"| {k} | {s.source} | {s.claim} | {s.rule} | {verdict} | {s.numbers_text()} |")
    return lines


def _study_markdown(r: StudyRecord, out: Path) -> list[str]:
    lines = ["", f"## {r.reproduces}", "", f"`python studies/{r.name}.py --out {out}`: "
             f"{'ok' if r.ok else 'failed'} in {r.seconds:.0f} s.", ""]
    tables = [n for n in r.files if n.endswith(".md")]
    if r.stdout and not tables:  # a study that writes its tables prints the same
        lines += ["```", r.stdout, "```", ""]
    if r.stderr:
        lines += ["Error:", "", "```", r.stderr, "```", ""]
    for name in tables:
        lines += [f"From [{name}]({name}):", "", _demoted((out / name).read_text().strip()), ""]
    lines += [f"![{n}]({n})" for n in r.files if n.endswith(".png")]
    data = [n for n in r.files if n.endswith(".csv")]
    if data:
        lines += ["", "Data: " + ", ".join(f"[{n}]({n})" for n in data), ""]
    return lines


def report_markdown(run: PaperRun) -> str:
    """The Markdown report of a run: the studies' table, the checked statements, each study's section."""
    out = Path(run.out)
    lines = ["# symrotor: the paper's figures and tables", "",
             f"symrotor {__version__}, Python {platform.python_version()}, "
             f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC{', quick form (a smoke test)' if run.quick else ''}. "
             "Each section is one study script (`studies/<name>.py`); what it printed is our result beside the "
             "paper's. The docs (theory.md, fuselage.md) discuss where the two differ and why. The page "
             "[index.html](index.html) shows the same with the figures inline.", "",
             "| study | reproduces | status | wall s |", "|---|---|---|---|"]
    lines += [f"| `{r.name}` | {r.reproduces} | {'ok' if r.ok else '**failed**'} | {r.seconds:.0f} |"
              for r in run.studies]
    lines += [""] + _statements_markdown(run)
    for r in run.studies:
        lines += _study_markdown(r, out)
    return "\n".join(lines) + "\n"
