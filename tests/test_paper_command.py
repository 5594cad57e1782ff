"""``symrotor paper --quick``: every artefact written and well formed, every statement decided.

One quick run (the studies' quick form, about a minute warm) serves the module. The page is
also opened in headless Chromium (the distribution's package), which must load every figure
and lay out every table; without a Chromium that test is skipped, saying so.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

from symrotor.cli import main
from symrotor.paper import STUDIES
from symrotor.paper_statements import NOT_CHECKED, NOT_REPRODUCED, REPRODUCED, RULES, check_statements

pytestmark = pytest.mark.slow

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def run(args: list) -> tuple[int, str, str]:
    """``main(args)`` in-process: exit status, stdout, stderr."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main([str(a) for a in args])
    return status, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    """The JSON object and the directory of one ``symrotor paper --quick --json`` run."""
    out = tmp_path_factory.mktemp("paper") / "run"
    status, stdout, stderr = run(["paper", "--out", out, "--quick", "--json"])
    assert status == 0, stderr
    return json.loads(stdout), out


class _Page(HTMLParser):
    """Collects the images, tables and links of a page, and fails on an unclosed element."""

    VOID = {"meta", "img", "br", "hr", "link", "input"}

    def __init__(self) -> None:
        super().__init__()
        self.images, self.links, self.tables, self.open = [], [], 0, []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "img":
            self.images.append(attrs.get("src", ""))
        if tag in ("a", "link", "script"):
            self.links.append(attrs.get("href") or attrs.get("src") or "")
        self.tables += tag == "table"
        if tag not in self.VOID:
            self.open.append(tag)

    def handle_endtag(self, tag):
        assert self.open and self.open[-1] == tag, f"</{tag}> closes {self.open[-1:]}"
        self.open.pop()


def test_every_study_ran_and_wrote_its_files(quick):
    result, out = quick
    assert [s["name"] for s in result["studies"]] == [n for n, _ in STUDIES]
    assert result["failed"] == [] and result["quick"] is True
    for study in result["studies"]:
        assert study["ok"] and study["files"], study
        assert all((out / f).is_file() for f in study["files"])
    assert Path(result["report"]) == out / "REPORT.md" and Path(result["html"]) == out / "index.html"


def test_every_csv_parses_and_every_png_is_one(quick):
    _, out = quick
    csvs, pngs = sorted(out.glob("*.csv")), sorted(out.glob("*.png"))
    assert len(csvs) >= 14 and len(pngs) >= 14
    for path in csvs:
        rows = list(csv.reader(path.open(newline="")))
        assert len(rows) >= 2 and all(len(r) == len(rows[0]) for r in rows), path.name
    for path in pngs:
        assert path.read_bytes()[:8] == PNG_SIGNATURE, path.name


def test_every_statement_has_a_verdict_and_its_numbers(quick):
    result, _ = quick
    statements = result["statements"]
    assert [s["key"] for s in statements] == [r.key for r in RULES]
    for s in statements:
        assert s["verdict"] in (REPRODUCED, NOT_REPRODUCED), s
        assert s["numbers"] and s["rule"] and s["claim"] and s["source"], s
    counts = result["counts"]
    assert counts[REPRODUCED] + counts[NOT_REPRODUCED] == len(statements) and counts[NOT_CHECKED] == 0


def test_the_report_and_the_page_hold_every_statement(quick):
    result, out = quick
    report = (out / "REPORT.md").read_text()
    page = (out / "index.html").read_text()
    for s in result["statements"]:
        assert s["claim"] in report and s["rule"] in report
    parser = _Page()
    parser.feed(page)
    parser.close()
    assert parser.open == []
    assert len(parser.images) == len(list(out.glob("*.png")))
    assert all(src.startswith("data:image/png;base64,") for src in parser.images)
    assert not [u for u in parser.links if "://" in u]  # no external asset
    assert parser.tables >= 2 + len(list(out.glob("*.md")))  # studies, statements, the studies' tables


def test_the_terminal_shows_the_statements(quick, tmp_path):
    # --only fig02_frf: one study; the statements of the others are not checked (no stale file
    # of another run is read), the FRF statement is decided.
    result, out = quick
    for name in ("hub_harmonics.md", "fig03_root_shear_rotor2.csv"):
        shutil.copy(out / name, tmp_path / name)  # an earlier run's files
    status, stdout, _ = run(["paper", "--out", tmp_path, "--only", "fig02_frf"])
    assert status == 0
    assert "The paper's statements" in stdout and "FRF" in stdout and "NOT CHECKED" in stdout
    decided = {s.key: s.verdict for s in check_statements(tmp_path, {"fig02_frf.csv"})}
    assert decided["frf_modal_density"] != NOT_CHECKED and decided["shear_grows_2blade"] == NOT_CHECKED


def test_a_rule_follows_the_numbers(quick, tmp_path):
    # The verdicts are computed from the files: make the 2-bladed rotor's 1/rev shear rise
    # with mu and the statement follows.
    _, out = quick
    shutil.copy(out / "fig03_root_shear_rotor2.csv", tmp_path)
    path = tmp_path / "fig03_root_shear_rotor2.csv"
    rows = list(csv.reader(path.open(newline="")))
    column = rows[0].index("S_z_1_N")
    for k, row in enumerate(rows[1:], 1):
        row[column] = str(1000.0 * k)
    with path.open("w", newline="") as fh:
        csv.writer(fh).writerows(rows)
    assert {s.key: s.verdict for s in check_statements(tmp_path)}["shear_grows_2blade"] == REPRODUCED
    for row in rows[1:]:
        row[column] = "1000.0"
    with path.open("w", newline="") as fh:
        csv.writer(fh).writerows(rows)
    assert {s.key: s.verdict for s in check_statements(tmp_path)}["shear_grows_2blade"] == NOT_REPRODUCED


@pytest.mark.parametrize("args, name", [(["--only", "fig99"], "--only"), (["--out"], "--out"), ([], "--out")])
def test_bad_arguments_are_one_line(args, name, tmp_path):
    status, stdout, stderr = run(["paper", *args, "--json"])
    assert status == 2 and stdout == "" and len(stderr.splitlines()) == 1 and name in stderr


def test_an_output_that_is_a_file_is_refused_before_any_study(tmp_path):
    target = tmp_path / "a_file"
    target.write_text("x")
    status, stdout, stderr = run(["paper", "--out", target, "--json"])
    assert status == 2 and "--out" in stderr and "not a directory" in stderr


# -- the page as a person sees it ----------------------------------------------------------

CHROMIUM = next((shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome") if shutil.which(n)), None)
#: Appended to a copy of the page: after load, what the browser made of every image and table.
PROBE = """<script>
window.addEventListener('load', () => {
  const imgs = [...document.images].map(i => [i.complete, i.naturalWidth, i.getBoundingClientRect().height]);
  const tables = [...document.querySelectorAll('table')].map(t => [t.rows.length, t.getBoundingClientRect().height]);
  const pre = document.createElement('pre'); pre.id = 'probe';
  pre.textContent = JSON.stringify({imgs, tables}); document.body.appendChild(pre);
});
</script>"""


def _chromium(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files",
                           *args], capture_output=True, text=True, timeout=120)


@pytest.mark.skipif(CHROMIUM is None, reason="no Chromium on this machine (apt-get install chromium); the page's "
                                             "structure is still checked by test_the_report_and_the_page_hold_every_statement")
def test_the_page_in_a_browser_loads_every_figure_and_table(quick, tmp_path):
    _, out = quick
    probe = tmp_path / "probe.html"
    probe.write_text((out / "index.html").read_text().replace("</body>", PROBE + "</body>"))
    dom = _chromium("--virtual-time-budget=10000", "--dump-dom", probe.as_uri()).stdout
    seen = json.loads(dom.split('<pre id="probe">')[1].split("</pre>")[0].replace("&quot;", '"'))
    assert len(seen["imgs"]) == len(list(out.glob("*.png")))
    assert all(complete and width > 0 and height > 0 for complete, width, height in seen["imgs"]), seen["imgs"]
    assert seen["tables"] and all(rows >= 2 and height > 0 for rows, height in seen["tables"]), seen["tables"]
    shot = tmp_path / "screenshot.png"
    _chromium("--window-size=1200,3000", "--hide-scrollbars", f"--screenshot={shot}", (out / "index.html").as_uri())
    assert shot.read_bytes()[:8] == PNG_SIGNATURE
