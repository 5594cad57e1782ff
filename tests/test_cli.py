"""The ``symrotor`` command: JSON contract, plots and clean failures."""

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from symrotor.cases import load_case
from symrotor.cli import COMMANDS, main
from symrotor.fe.assembly import assemble
from symrotor.fe.model import load_fuselage

from conftest import (MODELS, SMALL_MODEL, SOFT_BLADE, SOFT_MODEL, STIFF_BLADE, hover_thrust_coefficient,
                      rigid_body_accelerance, rotor_raw, write_toml)


def run(*args):
    return subprocess.run([sys.executable, "-m", "symrotor", *map(str, args)],
                          capture_output=True, text=True, timeout=300)


def test_modes_json_contract(models_dir):
    # Through ``python -m symrotor``, the way a user runs it; the other tests run in-process.
    res = run("modes", models_dir / "rotor_4blade.toml", "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)  # exactly one JSON object and nothing else
    assert res.stdout.strip().count("\n") == 0
    assert out["omega"] == 44.4
    freqs = [m["frequency_per_rev"] for m in out["modes"]]
    assert freqs == sorted(freqs)
    assert {m["field"] for m in out["modes"]} == {"flap", "lag", "torsion"}
    # Torsion of the uniform blade at zero pitch (undeflected, decoupled from bending), with
    # the propeller moment: w^2 = w0^2 + Omega^2 (k_m2^2 - k_m1^2) / k_m^2 (docs/theory.md
    # sec. 6; Hodges & Ormiston, NASA TN D-8192, 1976), w0 = (2n - 1) 8/rev: sqrt(65) and
    # sqrt(577) per rev, exact for the sine modes.
    torsion = [m for m in out["modes"] if m["field"] == "torsion"]
    assert [m["frequency_per_rev"] for m in torsion] == pytest.approx([math.sqrt(65), math.sqrt(577)], rel=1e-10)
    assert torsion[0]["frequency_hz"] == pytest.approx(math.sqrt(65) * 44.4 / (2 * math.pi), rel=1e-10)
    # First flap of the paper blade: rotating uniform cantilever at lambda = 3.516/0.5
    # = 7.03, between Wright's (1982) rows lambda = 7 (8.2996) and 8 (9.2568): per rev
    # 8.2996/7 = 1.1857 and 9.2568/8 = 1.1571; rotary inertia lowers it slightly.
    first = out["modes"][0]
    assert first["field"] == "flap"
    assert 1.1571 < first["frequency_per_rev"] < 1.1857


def test_modes_other_speed_and_collective(models_dir, cli):
    res = cli("modes", models_dir / "rotor_2blade.toml", "--omega", 30, "--collective-deg", 10, "--json")
    out = json.loads(res.stdout)
    assert out["omega"] == 30 and out["collective_deg"] == 10
    assert out["steady_tip"]["phi_tip_deg"] < 0  # the propeller moment twists nose down
    # Torsion at 30 rad/s and 10 deg: the stiffness keeps w0 = 8 x 44.4 rad/s and the
    # propeller moment's stiffness goes with Omega^2 cos(2 theta) (its derivative in pitch),
    # so w^2 = w0^2 + Omega^2 cos(2 theta). The steady twist (-0.09 deg) and the bending
    # coupling move cos(2 theta) by about 1e-3, i.e. w by about 1e-5.
    torsion = next(m for m in out["modes"] if m["field"] == "torsion")
    expected = math.sqrt((8 * 44.4) ** 2 + 30**2 * math.cos(math.radians(20)))
    assert torsion["frequency_per_rev"] == pytest.approx(expected / 30, rel=1e-4)
    assert torsion["frequency_hz"] == pytest.approx(expected / (2 * math.pi), rel=1e-4)


def test_modes_plot(models_dir, tmp_path, cli):
    target = tmp_path / "fan.png"
    res = cli("modes", models_dir / "rotor_4blade.toml", "--plot", target, "--json")
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["plot"] == str(target)
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.glob(".fan*"))  # no temporary file left behind


@pytest.mark.parametrize("args, words", [
    (["modes", "missing.toml"], "missing.toml: file not found"),
    (["modes", "ROTOR", "--collective-deg", "45"], "field '--collective-deg': must be in [-30, 30] deg"),
    (["modes", "ROTOR", "--blade", "9"], "field '--blade': must be in [1, 4]"),
])
def test_errors_exit_cleanly(models_dir, args, words, cli):
    args = [str(models_dir / "rotor_4blade.toml") if a == "ROTOR" else a for a in args]
    res = cli(*args, "--json")
    assert res.returncode == 2
    assert res.stdout == ""
    assert "Traceback" not in res.stderr
    assert words in res.stderr
    assert res.stderr.count("\n") == 1


def test_bad_rotor_file_exits_cleanly(models_dir, tmp_path, cli):
    bad = tmp_path / "bad.toml"
    bad.write_text((models_dir / "rotor_4blade.toml").read_text().replace("radius = 4.5 ", "radius = 0 "))
    res = cli("modes", bad)
    assert res.returncode == 2
    assert "Traceback" not in res.stderr
    assert f"{bad}: field 'rotor.radius': must be in [0.1, 100] m (got 0.0)" in res.stderr


def _small_case(tmp_path, blade=None, model=None, **tables):
    """A rotor file (the shipped 4-bladed rotor with edits) and a case file on it."""
    rotor = tmp_path / "rotor.toml"
    write_toml(rotor, rotor_raw(blade=blade, model=model or SMALL_MODEL))
    case = tmp_path / "case.toml"
    write_toml(case, {"rotor": str(rotor), **tables})
    return rotor, case


HOVER_8_DEG = {"flight": {"mu": 0.0, "shaft_angle_deg": 0.0}, "controls": {"theta0_deg": 8.0, "theta1c_deg": 0.0, "theta1s_deg": 0.0},
               "inflow": {"model": "momentum"}}


def _modes(tmp_path):
    rotor, _ = _small_case(tmp_path)

    def check(out):
        # sqrt(65) per rev: see test_modes_json_contract (one torsion mode, exact).
        torsion = next(m for m in out["modes"] if m["field"] == "torsion")
        assert torsion["frequency_per_rev"] == pytest.approx(math.sqrt(65), rel=1e-10)
    return [rotor], check


def _response(tmp_path):
    _, case = _small_case(tmp_path, blade=STIFF_BLADE, **HOVER_8_DEG)

    def check(out):
        # Blade-element momentum theory in hover (rigid blade, uniform inflow), 1 %.
        rotor = load_case(case).rotor
        assert out["CT"] == pytest.approx(hover_thrust_coefficient(rotor, math.radians(8.0), out["inflow"]), rel=0.01)
    return [case, "--no-check"], check


def _trim(tmp_path):
    _, case = _small_case(tmp_path, flight={"mu": 0.1, "shaft_angle_deg": 3.0}, inflow={"model": "momentum"},
                          solver={"harmonics": 9}, trim={"thrust": "CT", "CT": 0.006, "attitude": "zero_flapping"})

    def check(out):
        # Glauert's momentum theory for the C_T asked: lambda = mu tan(a) + C_T / (2 sqrt(mu^2 + lambda^2)).
        lam = out["inflow"]
        assert lam == pytest.approx(0.1 * math.tan(math.radians(3.0)) + 0.006 / (2 * math.hypot(0.1, lam)), rel=1e-8)
        for blade in out["blades"]:  # and a tip path plane square to the shaft
            assert blade["tip"]["w_tip_over_R"][1]["amplitude"] < 1e-8
    return [case], check


def _stability(tmp_path):
    _, case = _small_case(tmp_path, blade=SOFT_BLADE, model=SOFT_MODEL, flight={"mu": 0.0, "shaft_angle_deg": 0.0},
                          controls={"theta0_deg": 2.0, "theta1c_deg": 0.0, "theta1s_deg": 0.0}, inflow={"model": "fixed", "lambda": 0.0})

    def check(out):
        # The string-like blade flaps like a rigid one: damping ratio gamma/16, gamma = 4.8
        # (the paper's Table 3; Johnson, Helicopter Theory, 1980, sec. 9.2), 1 % (test_trim.py).
        flap = min((m for m in out["blades"][0]["modes"] if m["field"] == "flap"), key=lambda m: m["frequency_per_rev"])
        assert flap["damping_ratio"] == pytest.approx(4.8 / 16, rel=0.01)
    return [case, "--steps", 90], check


def _simulate(tmp_path):
    _, case = _small_case(tmp_path, blade=STIFF_BLADE, **HOVER_8_DEG)

    def check(out):
        # Started on the hover state, the march stays there: the thrust of blade-element
        # momentum theory at the march's inflow, 1 %.
        rotor = load_case(case).rotor
        ct = hover_thrust_coefficient(rotor, math.radians(8.0), out["final"]["inflow"])
        assert out["completed"] and out["final"]["thrust_N"] == pytest.approx(ct * rotor.thrust_reference(), rel=0.01)
    return [case, "--start", "trim", "--revs", 0.25, "--out", tmp_path / "march"], check


def _fuselage(tmp_path, models_dir):
    model_file = models_dir / "fuselage_truss.toml"

    def check(out):
        # At 0 Hz the free airframe responds as a rigid body (Newton-Euler).
        model = load_fuselage(model_file)
        rigid = rigid_body_accelerance(model, assemble(model)[1], [("port", "z")], [("hub", "z")])[0, 0]
        assert out["frf"]["frequency_hz"][0] == 0.0
        assert out["frf"]["magnitude"][0] == pytest.approx(abs(rigid), rel=1e-9)
    return [model_file, "--modes", 7, "--frf", "port:z,hub:z"], check


def _vibration(tmp_path):
    _, case = _small_case(tmp_path, blade=STIFF_BLADE, **HOVER_8_DEG)

    def check(out):
        # A symmetric rotor in hover loads the hub steadily (axial symmetry): no harmonic, so
        # the cabin does not vibrate and the ride is "not uncomfortable".
        for p in out["points"]:
            assert max(h["amplitude_ms2"] for d in "xyz" for h in p["harmonics"][d]) < 1e-12
            assert p["total_value_ms2"] < 1e-12 and p["comfort"] == ["not uncomfortable"]
    return [case, "--fuselage", MODELS / "fuselage_truss.toml"], check


def _paper(tmp_path):
    def check(out):
        # One study: its statement is decided from the FRF it wrote (the truss has many more
        # modes below 60 Hz than one per 1/rev), the others are not checked.
        assert [s["name"] for s in out["studies"]] == ["fig02_frf"] and out["failed"] == []
        verdicts = {s["key"]: s for s in out["statements"]}
        assert verdicts["frf_modal_density"]["verdict"] == "reproduced"
        assert verdicts["frf_modal_density"]["numbers"]["resonances_0_60_hz"] >= 8
        assert out["counts"]["not checked"] == len(verdicts) - 1
        assert all(Path(out[k]).is_file() for k in ("report", "html"))
    return ["--out", tmp_path / "paper", "--only", "fig02_frf"], check


def _sweep(tmp_path):
    _, case = _small_case(tmp_path, blade=STIFF_BLADE, **HOVER_8_DEG)
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(f'case = "{case.name}"\n[vary.grid]\ncontrols.theta0_deg = [6.0, 8.0]\n')

    def check(out):
        # Each row in hover against blade-element momentum theory at its collective and inflow, 1 %.
        assert (out["cases"], out["ran"], out["failed"]) == (2, 2, 0)
        rotor = load_case(case).rotor
        with open(out["table"]) as fh:
            rows = list(csv.DictReader(fh))
        for row in rows:
            theta0 = math.radians(float(row["controls.theta0_deg"]))
            ct = hover_thrust_coefficient(rotor, theta0, float(row["inflow"]))
            assert float(row["CT"]) == pytest.approx(ct, rel=0.01)
        assert float(rows[1]["CT"]) > float(rows[0]["CT"])
    return [sweep, "--out", tmp_path / "sweep", "--no-compiled"], check


#: The paper's dissimilar rotor at mu = 0.1 on the small model, trimmed to a thrust and zero hub moments.
ODD_BLADE_CASE = {"flight": {"mu": 0.1, "shaft_angle_deg": 3.0},
                  "controls": {"theta0_deg": 9.0, "theta1c_deg": 0.5, "theta1s_deg": -3.0},
                  "inflow": {"model": "momentum"}, "solver": {"harmonics": 9},
                  "trim": {"thrust": "thrust", "thrust_N": 20000.0, "attitude": "zero_hub_moments"},
                  "overrides": [{"blade": 1, "scale": {"lift_slope": 1.025}}]}


def _optimize(tmp_path):
    design = {"objective": "hub", "harmonic": 1, "frequency_margin": 0.0, "root_load_factor": 100.0,
              "variables": [{"field": "lift_slope", "blades": [1], "lower": 6.0, "upper": 6.6}]}
    _, case = _small_case(tmp_path, **ODD_BLADE_CASE, design=design)

    def check(out):
        # The known optimum: the odd blade's lift slope back to the others' 2 pi, and no 1/rev left.
        assert out["success"] and out["final"]["values"]["lift_slope[blade 1]"] == pytest.approx(2 * math.pi, rel=1e-6)
        assert out["objective_ratio"] < 1e-9
        again = load_case(out["files"]["case.toml"])
        assert [b.lift_slope for b in again.rotor.blades] == pytest.approx([2 * math.pi] * 4, rel=1e-6)
    return [case, "--no-compiled", "--out", tmp_path / "design"], check


def _balance(tmp_path):
    _, case = _small_case(tmp_path, **ODD_BLADE_CASE)

    def check(out):
        # Exact influence coefficients: the linear prediction is what the adjusted rotor's trim gives.
        before, predicted, after = (np.array([[v["amplitude_ms2"] for v in c] for c in out[k]])
                                    for k in ("before", "predicted", "after"))
        assert np.max(np.abs(after - predicted)) < 0.01 * np.max(before)
        assert out["removed"][0] > 0.2 and out["adjustments"]["pitch_deg"][0] < 0  # the lifting blade is pitched down
    return [case, "--no-compiled", "--fuselage", MODELS / "fuselage_truss_placed.toml"], check


IN_PROCESS = {"optimize": _optimize, "balance": _balance, "sweep": _sweep, "modes": _modes, "response": _response, "trim": _trim, "stability": _stability,
              "simulate": _simulate, "fuselage": _fuselage, "vibration": _vibration, "paper": _paper}


def test_every_subcommand_is_run_in_process():
    assert set(IN_PROCESS) == set(COMMANDS)


@pytest.mark.parametrize("command", sorted(IN_PROCESS))
def test_json_output_is_one_object_with_a_checked_value(command, tmp_path, models_dir, capsys):
    make = IN_PROCESS[command]
    args, check = make(tmp_path, models_dir) if command == "fuselage" else make(tmp_path)
    status = main([command, *map(str, args), "--json"])
    captured = capsys.readouterr()
    assert status == 0, captured.err
    assert captured.err == ""
    assert captured.out.endswith("\n") and captured.out.count("\n") == 1  # one line: one JSON object
    out = json.loads(captured.out)
    assert isinstance(out, dict)
    check(out)
