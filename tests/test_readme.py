"""The README's Quick start is what CI runs, and its main job answers."""

import contextlib
import io

from symrotor.cli import main
from symrotor.comfort import comfort_labels

from conftest import ROOT


def _quick_start() -> list[str]:
    readme = (ROOT / "README.md").read_text()
    return readme.split("## Quick start", 1)[1].split("```", 2)[1].strip().splitlines()


def test_ci_runs_the_readme_test_command():
    quick = _quick_start()
    assert len(quick) == 2
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()[-1]
    assert ci == quick[1]
    assert quick[0].startswith("python -m pip install . && symrotor vibration ")


def test_the_main_job_prints_seat_accelerations_in_g_and_the_comfort_band(monkeypatch):
    # The Quick start's first command, as a user on a fresh clone runs it (from the
    # repository, the case's relative paths as shipped).
    monkeypatch.chdir(ROOT)
    args = _quick_start()[0].split("&& symrotor ", 1)[1].split()
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(args) == 0
    text = buf.getvalue()
    assert "acceleration amplitude (peak), g" in text and "port z" in text and "starboard z" in text
    comfort = text.split("ISO 2631-1", 1)[1].splitlines()[2:4]  # after the title and the header
    for line, seat in zip(comfort, ("port", "starboard")):
        name, _, _, _, a_v, labels = line.split(maxsplit=5)
        assert name == seat and labels == " / ".join(comfort_labels(float(a_v)))
