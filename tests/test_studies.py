"""The one-command reproduction: a study run through it lands in the report."""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_reproduce_all_reports_a_study(tmp_path):
    res = subprocess.run([sys.executable, str(ROOT / "studies" / "reproduce_all.py"), "--out", str(tmp_path),
                          "--only", "fig02_frf", "--json"], capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    summary = json.loads(res.stdout)
    assert summary["failed"] == [] and [s["name"] for s in summary["studies"]] == ["fig02_frf"]
    files = summary["studies"][0]["files"]
    assert any(f.endswith(".png") for f in files) and all((tmp_path / f).exists() for f in files)
    text = (tmp_path / "REPORT.md").read_text()
    assert "Fig. 2" in text and "| `fig02_frf` |" in text and "| ok |" in text
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary files left
