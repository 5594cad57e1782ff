"""Every figure and table of the paper in one command.

Runs each study script into one directory, then writes ``REPORT.md`` there. For each study
the report records what it reproduces, whether it succeeded, its wall time, what it printed
(our numbers beside the paper's) and the Markdown tables it wrote, and it lists the PNG and
CSV files. A study that fails is reported with its error and does not stop the others. The
exit status is 0 only if every study succeeded.

Run: ``python studies/reproduce_all.py [--out DIR] [--only NAME ...] [--json]``. It takes
about ten minutes on two cores. The gust spectra run compiled code, which the first run
builds (a few minutes more; without a C compiler CasADi's virtual machine is used).
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import ROOT, out_directory  # noqa: E402
from symrotor import __version__  # noqa: E402
from symrotor.io import write_text  # noqa: E402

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


def run_study(name: str, out: Path) -> dict:
    """Run one study script into ``out``; return its record for the report."""
    before = _stamps(out)
    started = time.perf_counter()
    proc = subprocess.run([sys.executable, str(ROOT / "studies" / f"{name}.py"), "--out", str(out)],
                          cwd=ROOT, capture_output=True, text=True)
    seconds = time.perf_counter() - started
    written = sorted(name for name, stamp in _stamps(out).items() if before.get(name) != stamp)
    return {"name": name, "ok": proc.returncode == 0, "seconds": round(seconds, 1),
            "stdout": proc.stdout.strip(), "stderr": _last_lines(proc.stderr, 15) if proc.returncode else "",
            "files": written}


def _stamps(out: Path) -> dict[str, int]:
    """Modification times (ns) of the files in ``out``, the report excepted."""
    return {p.name: p.stat().st_mtime_ns for p in out.iterdir() if p.is_file() and p.name != "REPORT.md"}


def _demoted(markdown: str) -> str:
    """``markdown`` with its headings two levels down, to sit under a study's section."""
    return "\n".join("##" + ln if ln.startswith("#") else ln for ln in markdown.splitlines())


def _last_lines(text: str, n: int) -> str:
    lines = [ln for ln in text.replace("\r", "\n").splitlines() if ln.strip()]
    return "\n".join(lines[-n:])


def report(records: list[dict], out: Path) -> str:
    """The Markdown report of a run."""
    what = dict(STUDIES)
    lines = ["# symrotor: the paper's figures and tables", "",
             f"symrotor {__version__}, Python {platform.python_version()}, "
             f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC. Each section is one study script "
             "(`studies/<name>.py`); what it printed is our result beside the paper's. The docs "
             "(theory.md, fuselage.md) discuss where the two differ and why.", "",
             "| study | reproduces | status | wall s |", "|---|---|---|---|"]
    lines += [f"| `{r['name']}` | {what[r['name']]} | {'ok' if r['ok'] else '**failed**'} | {r['seconds']:.0f} |"
              for r in records]
    for r in records:
        lines += ["", f"## {what[r['name']]}", "", f"`python studies/{r['name']}.py --out {out}`: "
                  f"{'ok' if r['ok'] else 'failed'} in {r['seconds']:.0f} s.", ""]
        tables = [n for n in r["files"] if n.endswith(".md")]
        if r["stdout"] and not tables:  # a study that writes its tables prints the same
            lines += ["```", r["stdout"], "```", ""]
        if r["stderr"]:
            lines += ["Error:", "", "```", r["stderr"], "```", ""]
        for name in tables:
            lines += [f"From [{name}]({name}):", "", _demoted((out / name).read_text().strip()), ""]
        lines += [f"![{n}]({n})" for n in r["files"] if n.endswith(".png")]
        data = [n for n in r["files"] if n.endswith(".csv")]
        if data:
            lines += ["", "Data: " + ", ".join(f"[{n}]({n})" for n in data), ""]
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/paper", type=out_directory, help="directory for every study's files and REPORT.md")
    ap.add_argument("--only", nargs="+", choices=[n for n, _ in STUDIES], help="run only these studies")
    ap.add_argument("--json", action="store_true", help="print one JSON summary, no progress lines")
    args = ap.parse_args()
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    chosen = [n for n, _ in STUDIES if not args.only or n in args.only]
    records = []
    for k, name in enumerate(chosen, 1):
        if not args.json:
            print(f"[{k}/{len(chosen)}] {name} ...", end=" ", file=sys.stderr, flush=True)
        records.append(run_study(name, out))
        if not args.json:
            r = records[-1]
            print(f"{'ok' if r['ok'] else 'FAILED'} ({r['seconds']:.0f} s)", file=sys.stderr, flush=True)
    write_text(out / "REPORT.md", report(records, out))
    failed = [r["name"] for r in records if not r["ok"]]
    if args.json:
        print(json.dumps({"report": str(out / "REPORT.md"), "failed": failed,
                          "studies": [{k: r[k] for k in ("name", "ok", "seconds", "files")} for r in records]}))
    else:
        print(f"report: {out / 'REPORT.md'}" + (f"; failed: {', '.join(failed)}" if failed else ""), file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
