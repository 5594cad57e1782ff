"""``symrotor paper --out DIR``: every figure and table of the paper, and its statements checked."""

from __future__ import annotations

from dataclasses import dataclass

from ..io import Output
from ..paper import STUDIES, PaperRun, reproduce
from ..paper_statements import NOT_CHECKED, REPRODUCED
from .harness import EXIT_SOLVER, Progress

NAME = "paper"
HELP = "reproduce the paper: every study's figures and tables, its statements checked, REPORT.md and index.html"

#: The output options, checked before the work starts (a directory written into).
OUTPUTS = {"out": Output("directory")}


def add_arguments(p) -> None:
    p.add_argument("--out", required=True, help="directory for every study's CSV, PNG and tables, REPORT.md and "
                                                "index.html (created; files of an earlier run replaced)")
    p.add_argument("--only", nargs="+", choices=[n for n, _ in STUDIES], metavar="STUDY", default=None,
                   help="run only these studies: " + ", ".join(n for n, _ in STUDIES))
    p.add_argument("--quick", action="store_true",
                   help="the studies' quick form (fewer harmonics, coarser and shorter gust marches): a smoke "
                        "test in about a minute, not the reproduction")


@dataclass(frozen=True)
class PaperOutput:
    """The result of ``symrotor paper`` (keys in ``docs/cli.md``)."""

    run: PaperRun

    def to_json(self) -> dict:
        return self.run.to_json()

    def outcome(self) -> tuple[int, str] | None:
        """Status 3 and a line when a study failed (the others' files and the report are written)."""
        if not self.run.failed:
            return None
        return EXIT_SOLVER, f"studies failed: {', '.join(self.run.failed)}; see {self.run.report}"


def run(args, progress: Progress) -> PaperOutput:
    return PaperOutput(reproduce(args.out, args.only, args.quick, stage=progress.stage))


def show(out: PaperOutput) -> None:
    r = out.run
    for s in r.studies:
        print(f"{s.name:24s} {'ok' if s.ok else 'FAILED':6s} {s.seconds:6.1f} s  {len(s.files)} files")
    counts = r.counts()
    print(f"\nThe paper's statements{' (quick form)' if r.quick else ''}: {counts[REPRODUCED]} of "
          f"{len(r.statements)} reproduced")
    for k, s in enumerate(r.statements, 1):
        mark = {REPRODUCED: "[x]", NOT_CHECKED: "[-]"}.get(s.verdict, "[ ]")
        print(f"{mark} {k:2d}. {s.source}: {s.claim}")
        print(f"        {s.verdict.upper()}; rule: {s.rule}")
        print(f"        {s.numbers_text()}")
    print(f"\nreport: {r.report}\npage:   {r.html}\n{r.seconds:.0f} s")
