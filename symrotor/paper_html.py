"""The HTML page of a paper run: one self-contained file that opens from disk in a browser.

Every figure is embedded as a base64 ``data:`` URI and the style is inline, so the page
needs no server and no other file; the studies' Markdown tables become HTML tables, the
checked statements a table with their verdicts and numbers.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

__all__ = ["markdown_to_html", "render_html"]

STYLE = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.85em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; }
td.reproduced { background: #d9f2d9; }
td.not-reproduced { background: #f7d4d4; }
td.not-checked { background: #eee; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.5em 0; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 0.8em; }
figure { margin: 1em 0; }
"""


def _is_table_row(line: str) -> bool:
    return line.strip().startswith("|") and line.strip().endswith("|")


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip()[1:-1].split("|")]


def _table(rows: list[str]) -> str:
    """A Markdown pipe table (header, separator, body) as an HTML table."""
    head, body = _cells(rows[0]), [_cells(r) for r in rows[2:]]
    out = ["<table>", "<tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in head) + "</tr>"]
    out += ["<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in body]
    return "\n".join(out + ["</table>"])


def markdown_to_html(text: str) -> str:
    """The Markdown the studies write (headings, pipe tables, paragraphs) as HTML."""
    lines, out, k = text.splitlines(), [], 0
    while k < len(lines):
        line = lines[k]
        if _is_table_row(line):
            j = k
            while j < len(lines) and _is_table_row(lines[j]):
                j += 1
            out.append(_table(lines[k:j]))
            k = j
            continue
        if line.startswith("#"):
            level = min(6, len(line) - len(line.lstrip("#")) + 2)
            out.append(f"<h{level}>{html.escape(line.lstrip('#').strip())}</h{level}>")
        elif line.strip():
            out.append(f"<p>{html.escape(line)}</p>")
        k += 1
    return "\n".join(out)


def _figure(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    name = html.escape(path.name)
    return (f'<figure><img src="data:image/png;base64,{data}" alt="{name}">'
            f"<figcaption>{name}</figcaption></figure>")


def _statements_html(run) -> str:
    rows = ["<table id=\"statements\">", "<tr><th>#</th><th>source</th><th>statement</th><th>rule</th>"
            "<th>verdict</th><th>numbers</th></tr>"]
    for k, s in enumerate(run.statements, 1):
        cls = s.verdict.replace(" ", "-")
        rows.append(f"<tr><td>{k}</td><td>{html.escape(s.source)}</td><td>{html.escape(s.claim)}</td>"
                    f"<td>{html.escape(s.rule)}</td><td class=\"{cls}\">{html.escape(s.verdict)}</td>"
                    f"<td>{html.escape(s.numbers_text())}</td></tr>")
    return "\n".join(rows + ["</table>"])


def _study_html(r, out: Path) -> str:
    parts = [f"<h2>{html.escape(r.reproduces)}</h2>",
             f"<p><code>studies/{html.escape(r.name)}.py</code>: {'ok' if r.ok else 'failed'} in {r.seconds:.0f} s</p>"]
    tables = [n for n in r.files if n.endswith(".md")]
    if r.stdout and not tables:
        parts.append(f"<pre>{html.escape(r.stdout)}</pre>")
    if r.stderr:
        parts.append(f"<p>Error:</p><pre>{html.escape(r.stderr)}</pre>")
    parts += [markdown_to_html((out / n).read_text(encoding="utf-8")) for n in tables]
    parts += [_figure(out / n) for n in r.files if n.endswith(".png")]
    data = [n for n in r.files if n.endswith(".csv")]
    if data:
        parts.append("<p>Data: " + ", ".join(f'<a href="{html.escape(n)}">{html.escape(n)}</a>' for n in data) + "</p>")
    return "\n".join(parts)


def render_html(run, out: Path) -> str:
    """The page of ``run`` (a :class:`symrotor.paper.PaperRun`) whose files are in ``out``."""
    counts = run.counts()
    summary = (f"{counts['reproduced']} of {len(run.statements)} statements reproduced, "
               f"{counts['not reproduced']} not reproduced, {counts['not checked']} not checked"
               + ("; quick form (a smoke test, not the reproduction)" if run.quick else ""))
    studies = "".join(f"<tr><td><code>{html.escape(r.name)}</code></td><td>{html.escape(r.reproduces)}</td>"
                      f"<td>{'ok' if r.ok else 'failed'}</td><td>{r.seconds:.0f}</td></tr>" for r in run.studies)
    body = [f"<h1>symrotor: the paper's figures and tables</h1><p>{html.escape(summary)}.</p>",
            "<table id=\"studies\"><tr><th>study</th><th>reproduces</th><th>status</th><th>wall s</th></tr>"
            + studies + "</table>",
            "<h2>The paper's statements, checked</h2>", _statements_html(run)]
    body += [_study_html(r, out) for r in run.studies]
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>symrotor: the paper reproduced</title>"
            f"<style>{STYLE}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")
