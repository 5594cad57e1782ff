"""Ctrl-C (SIGINT) and SIGTERM stop a command at every stage: one line, exit 130 or 143.

Each test runs ``python -m symrotor`` as a child process on a small rotor (2 flap, 2 lag and
1 torsion modes) with ``$SYMROTOR_PROGRESS=1``, waits on its stderr until it announces the
stage, sends the signal to the child's PID and checks the exit status, the one line on
stderr and the files: an interrupted trim writes nothing; an interrupted march writes the
steps it finished, as one consistent set of files (:func:`symrotor.simio.read_march_set`).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from symrotor.io import read_manifest
from symrotor.simio import read_march_set

from conftest import SMALL_MODEL, rotor_raw, write_toml

ROOT = Path(__file__).resolve().parents[1]
#: How long a stopped child may take to exit, s (a step, an IPOPT iteration).
PROMPT = 10.0


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """A small rotor and three cases on it: a trim that converges, one that cannot (it runs
    IPOPT for seconds), and a forward-flight case to march."""
    d = tmp_path_factory.mktemp("signals")
    rotor = d / "rotor.toml"
    write_toml(rotor, rotor_raw(model=SMALL_MODEL))
    flight = {"mu": 0.1, "shaft_angle_deg": 3.0}
    cases = {
        "trim": {"trim": {"thrust": "CT", "CT": 0.006, "attitude": "zero_flapping"}},
        "hard": {"trim": {"thrust": "CT", "CT": 0.05, "attitude": "zero_hub_moments"}},
        "fly": {"controls": {"theta0_deg": 8.0, "theta1c_deg": 0.0, "theta1s_deg": -2.0}},
    }
    paths = {}
    for name, tables in cases.items():
        paths[name] = d / f"{name}.toml"
        write_toml(paths[name], {"rotor": str(rotor), "flight": flight, "inflow": {"model": "momentum"}, **tables})
    return paths


class Child:
    """``python -m symrotor ARGS`` with its stderr read line by line in a thread."""

    def __init__(self, *args, compiled: bool = False, env: dict | None = None) -> None:
        full = {**os.environ, "SYMROTOR_PROGRESS": "1", "SYMROTOR_COMPILE": "1" if compiled else "0", **(env or {})}
        full["PYTHONPATH"] = os.pathsep.join([str(ROOT), full.get("PYTHONPATH", "")])
        self.proc = subprocess.Popen([sys.executable, "-m", "symrotor", *map(str, args)], stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, env=full, cwd=ROOT)
        self.lines: list[str] = []
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self) -> None:
        for line in self.proc.stderr:
            self.lines.append(line)

    def wait_for(self, words: str, timeout: float = 120.0) -> None:
        """Wait until a stderr line holds ``words``."""
        end = time.monotonic() + timeout
        while not any(words in ln for ln in self.lines):
            assert self.proc.poll() is None, f"exited {self.proc.returncode} before '{words}': {self.lines}"
            assert time.monotonic() < end, f"no '{words}' within {timeout} s: {self.lines}"
            time.sleep(0.02)

    def stop(self, sig: int, after: float = 0.0) -> tuple[int, str, list[str], float]:
        """Send ``sig`` after ``after`` s; the exit status, stdout, the stderr lines after the
        progress lines, and the seconds the child took to exit."""
        time.sleep(after)
        assert self.proc.poll() is None, f"finished before the signal: {self.lines}"
        sent = time.monotonic()
        self.proc.send_signal(sig)
        out = self.proc.stdout.read()
        status = self.proc.wait(timeout=60)
        self.reader.join(timeout=10)
        return status, out, [ln for ln in self.lines if not ln.startswith("  ..")], time.monotonic() - sent


EXIT = {signal.SIGINT: 130, signal.SIGTERM: 143}


def _check_stopped(status, err, took, sig, stage_words):
    assert status == EXIT[sig], err
    assert took < PROMPT
    assert len(err) == 1 and err[0].startswith("symrotor: interrupted"), err
    assert any(words in err[0] for words in stage_words), err
    assert ("SIGTERM" in err[0]) == (sig == signal.SIGTERM)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
# The IPOPT stage: from zero controls, or (when that solve has already failed on a loaded
# machine) the continuation in mu, which runs IPOPT again.
@pytest.mark.parametrize("stage, after", [(("building the trim NLP",), 0.0),
                                          (("IPOPT from zero controls", "continuation"), 1.5)])
def test_trim_stops_at_every_stage_and_writes_nothing(small, tmp_path, sig, stage, after):
    # IPOPT runs C++ that swallows Ctrl-C by itself: the trim of a thrust it cannot reach
    # would run on for seconds and then fail; stopped, it exits at once.
    # An older state at --save stays as it was (a trim that swallowed the interrupt would
    # run on and overwrite it).
    save = tmp_path / "state.json"
    save.write_text("the state of an earlier trim\n")
    child = Child("trim", small["hard"], "--save", save, "--json")
    child.wait_for(stage[0])
    status, out, err, took = child.stop(sig, after)
    _check_stopped(status, err, took, sig, stage)
    assert out == "" and list(tmp_path.iterdir()) == [save]  # no temporary file left either
    assert save.read_text() == "the state of an earlier trim\n"


def test_trim_interrupted_while_compiling_leaves_no_library_and_no_compiler(small, tmp_path):
    cache = tmp_path / "cache"
    child = Child("trim", small["trim"], "--json", compiled=True, env={"SYMROTOR_CACHE": str(cache)})
    child.wait_for("compiling")
    status, out, err, took = child.stop(signal.SIGINT, 1.0)
    _check_stopped(status, err, took, signal.SIGINT, ("compiling",))
    assert not list(cache.glob("*.so")) and not [p for p in cache.iterdir() if p.is_dir()]  # no library, no sources
    time.sleep(0.5)
    assert not _processes_mentioning(str(cache))  # every compiler process was killed


def _processes_mentioning(text: str) -> list[int]:
    """PIDs whose command line holds ``text`` (read from /proc, nothing is sent to them)."""
    pids = []
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and text in (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode():
                pids.append(int(entry.name))
        except OSError:
            pass
    return pids


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_periodic_newton_iterations_stop_and_write_nothing(small, tmp_path, sig):
    # The march's start: the periodic state by Newton's method (before any step).
    out_dir = tmp_path / "march"
    child = Child("simulate", small["fly"], "--scheme", "newmark", "--revs", 100, "--out", out_dir, "--json")
    child.wait_for("inflow iteration 1")
    status, out, err, took = child.stop(sig)
    _check_stopped(status, err, took, sig, ("inflow",))
    assert out == "" and not out_dir.exists() and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("sig, scheme", [(signal.SIGINT, "newmark"), (signal.SIGTERM, "newmark"),
                                         (signal.SIGINT, "radau"), (signal.SIGTERM, "radau")])
def test_march_stops_and_keeps_the_steps_it_finished(small, tmp_path, sig, scheme):
    out_dir = tmp_path / "march"
    child = Child("simulate", small["fly"], "--scheme", scheme, "--revs", 2000,  # long enough to be stepping
                  "--out", out_dir, "--json")
    child.wait_for("march: first steps done")  # set-up can take seconds on a loaded machine
    status, out, err, took = child.stop(sig, 0.5)
    assert status == EXIT[sig] and took < PROMPT, err
    assert len(err) == 1 and err[0].startswith("symrotor: interrupted at t = "), err
    assert f"samples up to there are in {out_dir}" in err[0]
    result = json.loads(out)  # the one JSON object, of the part marched
    assert result["completed"] is False and result["stopped"].startswith("interrupted at t = ")
    arrays, manifest = read_march_set(out_dir)  # one consistent set
    assert manifest["completed"] is False and manifest["stopped"] == result["stopped"]
    steps = len(arrays["t"]) - 1
    assert 0 < steps == result["steps"] == manifest["steps"]
    assert np.all(np.isfinite(arrays["q"])) and arrays["q"].shape[0] == steps + 1
    assert f"after step {steps} of" in result["stopped"] or scheme == "radau"
    assert result["final"]["t_s"] == pytest.approx(float(arrays["t"][-1]))
    assert [p.name for p in tmp_path.iterdir()] == ["march"]  # no temporary directory left


def test_interrupted_march_replaces_an_old_set_whole(small, tmp_path):
    out_dir = tmp_path / "march"
    done = subprocess.run([sys.executable, "-m", "symrotor", "simulate", str(small["fly"]), "--scheme", "newmark",
                           "--revs", "0.1", "--out", str(out_dir), "--json"], capture_output=True, text=True,
                          env={**os.environ, "SYMROTOR_COMPILE": "0", "PYTHONPATH": str(ROOT)})
    assert done.returncode == 0, done.stderr
    old_steps = read_march_set(out_dir)[1]["steps"]
    child = Child("simulate", small["fly"], "--scheme", "newmark", "--revs", 2000, "--out", out_dir, "--json")
    child.wait_for("march: first steps done")
    status, out, err, _ = child.stop(signal.SIGINT, 0.5)
    assert status == 130 and out, err
    _, manifest = read_march_set(out_dir)
    assert manifest["steps"] == json.loads(out)["steps"] != old_steps and not manifest["completed"]


KILL_WRITER = """
import sys, numpy as np
from symrotor.io import write_file_set
target, n = sys.argv[1], 0
while True:  # alternate two sets of three files, each file holding its generation
    n += 1
    data = np.full(200_000, float(n))
    write_file_set(target, {name: (lambda p, k=k: np.save(p, data + k)) for k, name in
                            enumerate(("a.npy", "b.npy", "c.npy"))}, {"generation": n})
    print(n, flush=True)
"""


def test_a_kill_at_any_instant_leaves_a_complete_set(tmp_path):
    # SIGKILL (no cleanup at all) at random instants of a writer that replaces a set of
    # three files again and again: the directory always holds one complete generation.
    target = tmp_path / "set"
    rng = np.random.default_rng(12)
    generations = set()
    for _ in range(8):
        proc = subprocess.Popen([sys.executable, "-c", KILL_WRITER, str(target)], stdout=subprocess.PIPE, text=True,
                                env={**os.environ, "PYTHONPATH": str(ROOT)})
        assert proc.stdout.readline().strip()  # it has written once
        time.sleep(rng.uniform(0.0, 0.3))
        proc.kill()
        proc.wait()
        n = read_manifest(target)["generation"]
        for k, name in enumerate(("a.npy", "b.npy", "c.npy")):
            assert np.all(np.load(target / name) == n + k)  # all three from the same generation
        generations.add(n)
    assert len(generations) > 1


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_while_the_command_line_loads_is_one_line(sig):
    # Before the command line installs its handlers it imports CasADi, NumPy and SciPy (a
    # few tenths of a second); a signal then exits at once with one line, no traceback.
    proc = subprocess.Popen([sys.executable, "-m", "symrotor", "modes", str(ROOT / "models" / "rotor_4blade.toml")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    time.sleep(0.2)  # the interpreter is up; the imports are likely not done (if done, the same line follows)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == EXIT[sig], err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("symrotor: interrupted"), err
    assert out == ""
