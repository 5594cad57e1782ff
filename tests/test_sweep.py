"""``symrotor sweep``: the sweep file's checks, the expansion of its cases, the runner.

The runs use the small blade model on CasADi's virtual machine (a few tenths of a second a
case after the model is built). The kill test runs the command as a child process, stops it
by its PID after some cases are on disk and resumes it: the finished cases' files must be
the very files of the first run (same inode and time: not written again) and the table the
same as an uninterrupted run's.
"""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from symrotor.errors import InputError
from symrotor.sweep import load_sweep
from symrotor.sweeprun import CASES

from conftest import ROOT, SMALL_MODEL, rotor_raw

CASE = """rotor = "rotor.toml"
fuselage = "{fuselage}"
[flight]
mu = 0.1
shaft_angle_deg = 3.0
[controls]
theta0_deg = 9.7
theta1c_deg = 0.26
theta1s_deg = -1.32
[inflow]
model = "momentum"
[solver]
harmonics = 9
"""

SWEEP = """case = "case.toml"
run = "response"
seed = 3
samples = 2
[vary.grid]
flight.mu = [0.05, 0.15]
[vary.random]
blades.1.scale.lift_slope = { distribution = "normal", mean = 1.0, std = 0.02 }
"""


def _dump(raw: dict) -> str:
    lines = []
    for table, entries in raw.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {str(v).lower() if isinstance(v, bool) else json.dumps(v)}" for k, v in entries.items()]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> Path:
    """A directory with a small 4-bladed rotor and a case on it."""
    d = tmp_path_factory.mktemp("sweep")
    (d / "rotor.toml").write_text(_dump(rotor_raw(model=SMALL_MODEL)))
    (d / "case.toml").write_text(CASE.format(fuselage=ROOT / "models" / "fuselage_truss_placed.toml"))
    return d


def _sweep(files: Path, text: str, name: str = "sweep.toml") -> Path:
    path = files / name
    path.write_text(text)
    return path


def _table(path: Path) -> list[dict]:
    """The rows of a results.csv without the wall times (they differ between runs)."""
    rows = list(csv.DictReader(path.open()))
    for row in rows:
        row.pop("wall_time_s")
    return rows


#: Round-off of a case run in another process (one worker, two, a Dask worker): seen on CI
#: under load, the last bits of every number differ (the inflow by 1e-16, the mean torque by
#: 1e-15, a 0.13 N 4/rev thrust of a 2e4 N rotor by 8e-12 N); relative to the row's largest
#: hub load for the harmonics, to the value itself for the rest.
ROUNDOFF = 1e-12


def _same_rows(a: list[dict], b: list[dict]) -> bool:
    """Tables of the same cases computed in different processes: every cell equal to the
    round-off of its row (:data:`ROUNDOFF`); a phase to the round-off of its harmonic."""
    if len(a) != len(b) or any(ra.keys() != rb.keys() for ra, rb in zip(a, b)):
        return False
    for ra, rb in zip(a, b):
        scale = max((abs(float(v)) for k, v in ra.items() if k.startswith("hub_") and k.endswith("_amp") and v),
                    default=0.0)
        for key in ra:
            if ra[key] == rb[key]:
                continue
            try:
                x, y = float(ra[key]), float(rb[key])
            except ValueError:
                return False
            if key.startswith("hub_") and key.endswith("_amp"):
                ok = abs(x - y) <= ROUNDOFF * scale
            elif key.startswith("hub_") and key.endswith("_phase_deg"):
                amp = float(ra[key[:-len("_phase_deg")] + "_amp"])
                ok = abs((x - y + 180) % 360 - 180) <= math.degrees(ROUNDOFF * scale / max(amp, 1e-300))
            else:
                ok = abs(x - y) <= ROUNDOFF * max(abs(x), abs(y))
            if not ok:
                return False
    return True


# -- the sweep file ----------------------------------------------------------------------------

@pytest.mark.parametrize("edit, field", [
    ('[vary.grid]\nflight.mux = [0.1]', "vary.grid.flight.mux"),
    ('[vary.grid]\nblade.colour = [0.1]', "vary.grid.blade.colour"),
    ('[vary.grid]\nblades.5.lift_slope = [6.0]', "vary.grid.blades.5.lift_slope"),
    ('[vary.grid]\nflight.mu = []', "vary.grid.flight.mu"),
    ('[vary.grid]\nflight.mu = { from = 0.0, to = 0.1, count = 0 }', "vary.grid.flight.mu.count"),
    ('[vary.grid]\nflight.mu = [0.1, 0.9]', "vary.grid.flight.mu[1]"),
    ('[vary.zip]\nflight.mu = [0.1, 0.2]\ncontrols.theta0_deg = [8.0]', "vary.zip"),
    ('seed = 1\nsamples = 3\n[vary.random]\nflight.mu = { distribution = "lognormal", mean = 0.1 }',
     "vary.random.flight.mu"),
    ('seed = 1\nsamples = 3\n[vary.random]\nflight.mu = { distribution = "normal", mean = 0.1, std = 0.0 }',
     "vary.random.flight.mu.std"),
    ('seed = 1\nsamples = 3\n[vary.random]\nflight.mu = { distribution = "uniform", low = 0.2, high = 0.1 }',
     "vary.random.flight.mu.high"),
    ('seed = 1\nsamples = 3\n[vary.random]\nflight.mu = { distribution = "uniform", low = 0.0, high = 0.7 }',
     "vary.random.flight.mu.high"),
    ('seed = 1\nsamples = 3\n[vary.random]\nsolver.harmonics = { distribution = "uniform", low = 9, high = 12 }',
     "vary.random.solver.harmonics"),
    ('[vary.random]\nflight.mu = { distribution = "normal", mean = 0.1, std = 0.01 }', "seed"),
    ('[vary.grid]\nflight.mu = [0.1]\n[vary.zip]\nflight.mu = [0.2]', "vary.zip.flight.mu"),
    ('[vary.sobol]\nflight.mu = [0.1]', "vary.sobol"),
    ('colour = 1\n[vary.grid]\nflight.mu = [0.1]', "colour"),
    ('run = "trim"\n[vary.grid]\nflight.mu = [0.1]', "run"),
    ('[vibration]\npoints = []\n[vary.grid]\nflight.mu = [0.1]', "vibration.points"),
    ('[vary]', "vary"),
    ('run = "gust"\n[vary.grid]\nflight.mu = [0.1]', "run"),  # the case has no [gust]
    ('[march]\nlead_s = 1.0\n[vary.grid]\nflight.mu = [0.1]', "march"),  # a march table for a response
    ('[vary.grid]\nfuselage.sections.boom.wall = [0.002]', "vary.grid.fuselage.sections.boom.wall"),  # no [vibration]
    ('[vibration]\n[vary.grid]\nfuselage.sections.boom.colour = [1.0]', "vary.grid.fuselage.sections.boom.colour"),
    ('[vibration]\n[vary.grid]\nfuselage.sections.boom.wall = [0.002, -0.001]', "vary.grid.fuselage.sections.boom.wall"),
    ('seed = 1\nsamples = 2\n[vibration]\n[vary.random]\nfuselage.modal.damping = '
     '{ distribution = "uniform", low = 0.5, high = 1.5 }', "vary.random.fuselage.modal.damping"),
])
def test_a_bad_sweep_file_is_one_line_naming_the_file_and_field(files, cli, edit, field):
    path = _sweep(files, f'case = "case.toml"\n{edit}\n', "bad.toml")
    out = files / "bad_out"
    r = cli("sweep", path, "--out", out, "--json")
    lines = r.stderr.splitlines()
    assert r.returncode == 2 and r.stdout == "" and len(lines) == 1, r.stderr
    assert str(path) in lines[0] and field in lines[0], lines[0]
    assert not out.exists()  # nothing ran


def test_every_field_a_sweep_can_vary_keeps_the_range_of_its_file(files):
    from symrotor.sweep import BLADE_OVERRIDE_FIELDS, CASE_TABLES, ROTOR_TABLES
    from symrotor.validation import check_value
    names = {f"{t}.{k}": spec for tables in (CASE_TABLES, ROTOR_TABLES) for t, specs in tables.items()
             for k, spec in specs.items()}
    names.update({f"blades.3.{k}": spec for k, spec in BLADE_OVERRIDE_FIELDS.items()})
    checked = 0
    for name, spec in names.items():
        if spec.kind not in (int, float) or spec.high is None:
            continue
        bad = spec.high + (1 if spec.kind is int else max(abs(spec.high) * 1e-6, 1e-9))
        path = _sweep(files, f'case = "case.toml"\n[vary.grid]\n{name} = [{bad!r}]\n', "range.toml")
        with pytest.raises(InputError) as info:
            load_sweep(path)
        assert f"vary.grid.{name}[0]" in str(info.value) and str(path) in str(info.value)
        check_value("x", name, spec.high, spec)  # the end of the range itself is allowed
        checked += 1
    assert checked > 30


def test_a_second_run_in_the_same_directory_at_the_same_time_is_refused(files, cli):
    from symrotor.sweeprun import exclusive
    out = files / "locked"
    with exclusive(out):
        r = cli("sweep", _sweep(files, SWEEP), "--out", out, "--no-compiled", "--json")
    assert r.returncode == 2 and "in use by another sweep" in r.stderr and not list((out / CASES).iterdir())


def test_grid_zip_and_random_expansion_is_the_product_and_reproducible(files):
    text = ('case = "case.toml"\nseed = 7\nsamples = 3\n[vary.grid]\nflight.mu = { from = 0.0, to = 0.2, count = 3 }\n'
            'inflow.model = ["momentum"]\n[vary.zip]\ncontrols.theta0_deg = [8.0, 9.0]\ncontrols.theta1s_deg = [-1.0, -2.0]\n'
            '[vary.random]\nblades.2.pitch_offset_deg = { distribution = "uniform", low = -0.2, high = 0.2 }\n'
            'blade.lift_slope = { distribution = "truncnorm", mean = 6.2, std = 0.5, low = 6.0, high = 6.3 }\n')
    sweep = load_sweep(_sweep(files, text, "expand.toml"))
    assert len(sweep.cases) == 3 * 1 * 2 * 3
    assert sweep.parameters == ["flight.mu", "inflow.model", "controls.theta0_deg", "controls.theta1s_deg",
                                "blades.2.pitch_offset_deg", "blade.lift_slope"]
    mus = [c.values["flight.mu"] for c in sweep.cases]
    assert mus == [0.0] * 6 + [0.1] * 6 + [0.2] * 6
    zipped = {(c.values["controls.theta0_deg"], c.values["controls.theta1s_deg"]) for c in sweep.cases}
    assert zipped == {(8.0, -1.0), (9.0, -2.0)}
    slopes = np.array([c.values["blade.lift_slope"] for c in sweep.cases])
    assert np.all((slopes >= 6.0) & (slopes <= 6.3)) and len(set(slopes)) == 3  # common draws at every point
    offsets = [c.values["blades.2.pitch_offset_deg"] for c in sweep.cases]
    assert all(-0.2 <= x <= 0.2 for x in offsets)
    again = load_sweep(files / "expand.toml")
    assert [c.values for c in again.cases] == [c.values for c in sweep.cases]
    assert [c.key for c in again.cases] == [c.key for c in sweep.cases] and len({c.key for c in sweep.cases}) == 18
    reseeded = load_sweep(_sweep(files, text.replace("seed = 7", "seed = 8"), "expand8.toml"))
    assert [c.values["blade.lift_slope"] for c in reseeded.cases] != list(slopes)
    # The values reach the files' tables: blade 2's override and the rotor's blade table.
    case_raw, rotor_raw = sweep.inputs(sweep.cases[0])
    assert case_raw["overrides"] == [{"blade": 2, "pitch_offset_deg": offsets[0]}]
    assert rotor_raw["blade"]["lift_slope"] == slopes[0] and case_raw["flight"]["mu"] == 0.0
    assert "overrides" not in sweep.base[0]  # the base files' tables are not changed


def test_normal_draws_have_the_asked_moments(files):
    text = ('case = "case.toml"\nseed = 1\nsamples = 4000\n[vary.random]\n'
            'blades.1.scale.mass_per_length = { distribution = "normal", mean = 1.0, std = 0.02 }\n')
    x = np.array([c.values["blades.1.scale.mass_per_length"] for c in load_sweep(_sweep(files, text, "n.toml")).cases])
    assert abs(x.mean() - 1.0) < 4 * 0.02 / np.sqrt(x.size) and abs(x.std() / 0.02 - 1) < 0.05


# -- running -----------------------------------------------------------------------------------

def test_one_and_two_workers_give_the_same_table_and_a_rerun_runs_nothing(files, cli):
    path = _sweep(files, SWEEP)
    one, two = files / "one", files / "two"
    r1 = cli("sweep", path, "--out", one, "--no-compiled", "--json")
    assert r1.returncode == 0, r1.stderr
    s1 = json.loads(r1.stdout)
    assert (s1["cases"], s1["ran"], s1["failed"], s1["skipped"]) == (4, 4, 0, 0)
    r2 = cli("sweep", path, "--out", two, "--no-compiled", "--workers", "2", "--json")
    assert r2.returncode == 0, r2.stderr
    rows = _table(one / "results.csv")
    assert _same_rows(rows, _table(two / "results.csv")) and len(rows) == 4
    assert [float(r["flight.mu"]) for r in rows] == [0.05, 0.05, 0.15, 0.15]
    assert all(r["converged"] == "True" and float(r["CT"]) > 0 for r in rows)
    pids = {json.loads(p.read_text())["pid"] for p in (two / CASES).glob("*.json")}
    assert os.getpid() not in pids and len(pids) == 2  # the two workers ran them
    # The same command again: nothing to do, the same table.
    stamps = {p.name: p.stat().st_mtime_ns for p in (one / CASES).iterdir()}
    r3 = cli("sweep", path, "--out", one, "--no-compiled", "--json")
    assert json.loads(r3.stdout)["ran"] == 0 and json.loads(r3.stdout)["skipped"] == 4
    assert {p.name: p.stat().st_mtime_ns for p in (one / CASES).iterdir()} == stamps
    assert _table(one / "results.csv") == rows


def test_a_failing_case_is_a_row_with_its_reason(files, cli):
    # Blade 1's lift slope 2 pi scaled by 1.3 is out of the rotor file's range (at most 8 1/rad):
    # that case fails when its files are read; the other runs.
    text = ('case = "case.toml"\n[vary.grid]\nblades.1.scale.lift_slope = [1.0, 1.3]\n')
    out = files / "failing"
    r = cli("sweep", _sweep(files, text, "failing.toml"), "--out", out, "--no-compiled", "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["failed"] == 1
    rows = _table(out / "results.csv")
    assert [r["converged"] for r in rows] == ["True", "False"]
    assert "lift_slope" in rows[1]["reason"] and rows[1]["CT"] == "" and rows[0]["reason"] == ""


def test_seat_vibration_columns_when_asked(files, cli):
    text = ('case = "case.toml"\n[vibration]\npoints = ["port"]\n[vary.zip]\nflight.mu = [0.05, 0.15]\n'
            'controls.theta1s_deg = [-1.3, -3.0]\n')
    out = files / "vibration"
    r = cli("sweep", _sweep(files, text, "vib.toml"), "--out", out, "--no-compiled", "--json")
    assert r.returncode == 0, r.stderr
    rows = _table(out / "results.csv")
    assert len(rows) == 2 and all(r["converged"] == "True" for r in rows)
    assert float(rows[1]["port_z_4_g"]) > 0 and float(rows[1]["port_a_v_ms2"]) > 0 and rows[1]["port_comfort"]
    assert "starboard_z_4_g" not in rows[0] and "hub_T_4_amp" in rows[0]


def test_fuselage_fields_are_swept_with_the_rotor_solved_alike(files, cli):
    # The tail-boom tube's wall and the modal damping of the airframe: the rotor's loads are
    # the same in every row (the airframe does not feed back), the seat's 4/rev is not.
    text = ('case = "case.toml"\n[vibration]\npoints = ["port"]\n[vary.grid]\nflight.mu = [0.15]\n'
            'fuselage.sections.boom.wall = [0.0016, 0.0032]\n[vary.zip]\nfuselage.modal.damping = [0.01, 0.04]\n')
    sweep = load_sweep(_sweep(files, text, "fuselage.toml"))
    assert len({c.key for c in sweep.cases}) == 4
    out = files / "fuselage_fields"
    r = cli("sweep", files / "fuselage.toml", "--out", out, "--no-compiled", "--json")
    assert r.returncode == 0, r.stderr
    rows = _table(out / "results.csv")
    assert all(row["converged"] == "True" for row in rows) and len(rows) == 4
    assert len({row["hub_Mx_4_amp"] for row in rows}) == 1
    assert len({row["port_z_4_g"] for row in rows}) == 4


GUST = '[gust]\ndirection = "vertical"\namplitude = 1.0\nonset = 0.5\nlength = 4.0\n'


def test_a_gust_march_sweep_gives_the_hub_loads_through_the_gust(files, cli):
    # A 4 m vertical 1 - cos gust at mu = 0.1 (about 0.2 s), amplitude 1 and 3 m/s: the
    # state before the gust is the same periodic one, and the thrust's rise through the gust
    # grows with the amplitude nearly in proportion (measured 2.97 for 3 x; the response's
    # own 4/rev ripple and the inflow keep it from exactly 3).
    (files / "gust_case.toml").write_text(CASE.format(fuselage=ROOT / "models" / "fuselage_truss_placed.toml") + GUST)
    text = 'case = "gust_case.toml"\nrun = "gust"\n[march]\nlead_s = 0.2\ntail_s = 0.1\n' \
           '[vary.grid]\ngust.amplitude = [1.0, 3.0]\n'
    bad = _sweep(files, text.replace("lead_s = 0.2", "lead_s = 0.1"), "gust_bad.toml")
    with pytest.raises(InputError, match="march.lead_s"):
        load_sweep(bad)
    out = files / "gust"
    r = cli("sweep", _sweep(files, text, "gust.toml"), "--out", out, "--no-compiled", "--json")
    assert r.returncode == 0, r.stderr
    rows = _table(out / "results.csv")
    assert [row["converged"] for row in rows] == ["True", "True"], rows
    before = [float(row["gust_T_mean_before"]) for row in rows]
    assert before[0] == before[1] and before[0] > 0
    rise = [float(row["gust_T_max"]) - b for row, b in zip(rows, before)]
    assert rise[0] > 0 and 2.7 < rise[1] / rise[0] < 3.3, rise
    assert float(rows[0]["gust_T_min"]) < before[0] < float(rows[0]["gust_T_max"])
    assert {f"gust_{k}_max" for k in ("T", "H", "Y", "Mx", "My", "Q")} <= set(rows[0])


def _wait_for_cases(proc: subprocess.Popen, directory: Path, count: int, timeout: float = 60.0) -> None:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if directory.is_dir() and len([p for p in directory.glob("*.json") if not p.name.startswith(".")]) >= count:
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.02)
    raise AssertionError(f"fewer than {count} cases in {timeout} s")


def _stamps(directory: Path) -> dict:
    """Inode and modification time of every case file (a file written again has a new inode)."""
    return {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in directory.glob("*.json")
            if not p.name.startswith(".")}


@pytest.mark.parametrize("sig, workers", [(signal.SIGTERM, "1"), (signal.SIGINT, "2")])
def test_killed_by_pid_then_resumed_gives_the_same_table_without_running_a_case_twice(files, sig, workers):
    text = SWEEP.replace("samples = 2", "samples = 5")  # 10 cases
    path = _sweep(files, text, f"kill{workers}.toml")
    out = files / f"killed{workers}"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "SYMROTOR_COMPILE": "0"}
    command = [sys.executable, "-m", "symrotor", "sweep", str(path), "--out", str(out), "--json"]
    proc = subprocess.Popen(command + ["--workers", workers], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    _wait_for_cases(proc, out / CASES, 2)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == {signal.SIGTERM: 143, signal.SIGINT: 130}[sig], err
    kept = _stamps(out / CASES)
    assert 2 <= len(kept) < 10, kept
    resumed = subprocess.run(command, env=env, capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    summary = json.loads(resumed.stdout)
    assert summary["skipped"] == len(kept) and summary["ran"] == 10 - len(kept)
    files_now = _stamps(out / CASES)
    assert len(files_now) == 10 and all(files_now[k] == v for k, v in kept.items())  # none written twice
    whole = files / f"whole{workers}"
    subprocess.run(command[:-3] + ["--out", str(whole)], env=env, check=True, capture_output=True, timeout=120)
    assert _same_rows(_table(out / "results.csv"), _table(whole / "results.csv"))


def test_the_parquet_table_holds_the_csv_rows(files, cli):
    pq = pytest.importorskip("pyarrow.parquet")
    text = 'case = "case.toml"\n[vary.grid]\nblades.1.scale.lift_slope = [1.0, 1.3]\n'
    out = files / "parquet"
    r = cli("sweep", _sweep(files, text, "pq.toml"), "--out", out, "--no-compiled", "--json")
    assert json.loads(r.stdout)["parquet"] == str(out / "results.parquet")
    table = pq.read_table(out / "results.parquet").to_pylist()
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert [t["case"] for t in table] == [r["case"] for r in rows]
    assert table[0]["CT"] == float(rows[0]["CT"]) and table[1]["CT"] is None and table[1]["converged"] is False


def test_a_killed_worker_is_replaced_and_its_case_run_again(files):
    path = _sweep(files, SWEEP.replace("samples = 2", "samples = 5"), "worker.toml")
    out = files / "worker_killed"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "SYMROTOR_COMPILE": "0"}
    proc = subprocess.Popen([sys.executable, "-m", "symrotor", "sweep", str(path), "--out", str(out), "--workers", "2",
                             "--json"], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _wait_for_cases(proc, out / CASES, 2)
    worker = json.loads(next((out / CASES).glob("[!.]*.json")).read_text())["pid"]
    os.kill(worker, signal.SIGKILL)
    stdout, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert "symrotor: warning: a worker process died" in err
    summary = json.loads(stdout)
    assert (summary["ran"], summary["failed"]) == (10, 0) and len(_stamps(out / CASES)) == 10
    assert len(_table(out / "results.csv")) == 10


# -- on a Dask cluster -------------------------------------------------------------------------

def test_a_dask_local_cluster_gives_the_table_of_local_processes_row_for_row(files, cli):
    pytest.importorskip("distributed", reason="the dask extra (dask, distributed) is not installed")
    path = _sweep(files, SWEEP)
    local, dask = files / "dask_local_processes", files / "dask_cluster"
    r1 = cli("sweep", path, "--out", local, "--no-compiled", "--workers", "2", "--json")
    assert r1.returncode == 0, r1.stderr
    r2 = cli("sweep", path, "--out", dask, "--no-compiled", "--scheduler", "local:2", "--json")
    assert r2.returncode == 0, r2.stderr
    s2 = json.loads(r2.stdout)
    assert (s2["cases"], s2["ran"], s2["failed"], s2["workers"], s2["scheduler"]) == (4, 4, 0, 2, "local:2")
    rows = _table(dask / "results.csv")
    assert _same_rows(rows, _table(local / "results.csv")) and len(rows) == 4  # every column, residues to round-off
    assert sorted(p.name for p in (dask / CASES).iterdir()) == sorted(p.name for p in (local / CASES).iterdir())
    pids = {json.loads(p.read_text())["pid"] for p in (dask / CASES).glob("*.json")}
    assert os.getpid() not in pids and len(pids) == 2  # the cluster's two workers ran them
    # The same command again resumes: nothing to run, the same table.
    r3 = cli("sweep", path, "--out", dask, "--no-compiled", "--scheduler", "local:2", "--json")
    assert json.loads(r3.stdout)["ran"] == 0 and _table(dask / "results.csv") == rows


@pytest.mark.parametrize("args, field", [
    (["--scheduler", "nowhere"], "--scheduler"), (["--scheduler", "local:0"], "--scheduler"),
    (["--scheduler", "local:x"], "--scheduler"), (["--workers", "2", "--scheduler", "local:2"], "--workers"),
])
def test_a_bad_scheduler_is_one_line_before_any_case_runs(files, cli, args, field):
    out = files / "bad_scheduler"
    r = cli("sweep", _sweep(files, SWEEP), "--out", out, "--no-compiled", "--json", *args)
    lines = r.stderr.splitlines()
    assert r.returncode == 2 and len(lines) == 1 and field in lines[0], r.stderr
    assert not (out / CASES).exists() or not list((out / CASES).iterdir())
