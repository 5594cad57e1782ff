"""Every figure and table of the paper in one command (the script form of ``symrotor paper``).

Runs each study script into one directory, checks the paper's statements from the CSV files
they wrote, and writes ``REPORT.md`` and ``index.html`` there (:func:`symrotor.paper.reproduce`).
For each study the report records what it reproduces, whether it succeeded, its wall time,
what it printed (our numbers beside the paper's) and the Markdown tables it wrote, and it
lists the PNG and CSV files. A study that fails is reported with its error and does not stop
the others. The exit status is 0 only if every study succeeded.

Run: ``python studies/reproduce_all.py [--out DIR] [--only NAME ...] [--quick] [--json]``. It
takes one to two minutes on two cores with the compiled code cached, a few minutes more on
the first run (without a C compiler CasADi's virtual machine is used).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import out_directory  # noqa: E402
from symrotor.paper import STUDIES, STUDIES_VARIABLE, reproduce  # noqa: E402

# These scripts, also when symrotor is installed as a package rather than from this checkout.
os.environ.setdefault(STUDIES_VARIABLE, str(Path(__file__).resolve().parent))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/paper", type=out_directory, help="directory for every study's files and REPORT.md")
    ap.add_argument("--only", nargs="+", choices=[n for n, _ in STUDIES], help="run only these studies")
    ap.add_argument("--quick", action="store_true", help="the studies' quick form (a smoke test)")
    ap.add_argument("--json", action="store_true", help="print one JSON summary, no progress lines")
    args = ap.parse_args()

    def stage(text: str) -> None:
        if not args.json:
            print(text, file=sys.stderr, flush=True)

    run = reproduce(args.out, args.only, args.quick, stage)
    if args.json:
        print(json.dumps(run.to_json()))
    else:
        for s in run.statements:
            print(f"{s.verdict:15s} {s.source}: {s.claim}", file=sys.stderr)
        print(f"report: {run.report}" + (f"; failed: {', '.join(run.failed)}" if run.failed else ""), file=sys.stderr)
    return 1 if run.failed else 0


if __name__ == "__main__":
    sys.exit(main())
