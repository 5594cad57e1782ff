"""Case files: the shipped paper cases and the errors of bad ones."""

import json
import math

import pytest

from symrotor.cases import load_case
from symrotor.errors import InputError

# The paper's Table 4 controls (deg) and Table 3 shaft angle, carried by the shipped cases.
TABLE4 = {
    ("rotor2", 0.05): (15.0, 0.26, -1.32), ("rotor2", 0.10): (15.0, 0.54, -2.70),
    ("rotor2", 0.15): (15.0, 0.87, -4.70), ("rotor4", 0.05): (9.70, 0.26, -1.32),
    ("rotor4", 0.10): (10.2, 0.54, -2.70), ("rotor4", 0.15): (10.8, 0.85, -4.17),
}


def shipped(models_dir):
    return sorted((models_dir / "cases").glob("*.toml"))


def test_shipped_cases_load_and_carry_table4(models_dir):
    files = shipped(models_dir)
    assert len(files) == 14  # the paper's 12 and two design cases on its rotor (docs/optimisation.md)
    for f in files:
        case = load_case(f)
        key = (f.stem.split("_")[0], round(case.mu, 2))
        expected = TABLE4[key]
        got = tuple(math.degrees(getattr(case.controls, k)) for k in ("theta0", "theta1c", "theta1s"))
        assert got == pytest.approx(expected), f
        assert math.degrees(case.shaft_angle) == pytest.approx(3.0)
        if "asym" in f.stem:
            assert case.rotor.blades[0].lift_slope == pytest.approx(1.025 * case.rotor.blades[1].lift_slope)
        if "gust" in f.stem:
            assert case.gust.direction in f.stem and case.gust.length == pytest.approx(25 * 4.5)
        # The four-bladed cases name the airframe of their cabin vibration; the truss carries
        # the four-bladed rotor's mass at its hub, so the two-bladed ones name none.
        assert case.fuselage == (str(models_dir / "fuselage_truss_placed.toml") if key[0] == "rotor4" else None)


def _case_text(models_dir):
    return (models_dir / "cases" / "rotor4_mu010.toml").read_text()


@pytest.mark.parametrize("edit, field, words", [
    (("\nmu = 0.10", "\nmu = 0.9"), "flight.mu", "[0, 0.5]"),
    (("\nmu = 0.10", "\nspeed = 0.1"), "flight.speed", "unknown key"),
    (('model = "momentum"', 'model = "fixed"'), "inflow.lambda", "missing"),
    (('model = "momentum"', 'model = "vortex"'), "inflow.model", "'momentum', 'fixed'"),
    (('rotor = "../rotor_4blade.toml"', 'rotor = "../nope.toml"'), "rotor", "not found"),
    (('fuselage = "../fuselage_truss_placed.toml"', "fuselage = 3"), "fuselage", "must be a string"),
    (("[controls]", "[controls]\ntheta2c_deg = 1.0"), "controls.theta2c_deg", "unknown key"),
    (("[inflow]", '[gust]\ndirection = "sideways"\namplitude = 1.0\nonset = 0.0\nlength = 10.0\n[inflow]'),
     "gust.direction", "'vertical', 'horizontal'"),
    (("[inflow]", "[[overrides]]\nblade = 7\n[inflow]"), "overrides[0].blade", "[1, 4]"),
    (('fix = ["theta0"]', 'fix = ["theta2"]'), "trim.fix", "control names"),
    (('attitude = "zero_hub_moments"', 'thrust = "CT"'), "trim.CT", "missing"),
    (('fix = ["theta0"]', 'fix = ["theta0"]\nthrust = "thrust"\nthrust_N = 2e4'), "trim", "over-determined"),
])
def test_bad_case_files(models_dir, tmp_path, edit, field, words):
    text = _case_text(models_dir)
    assert edit[0] in text
    path = tmp_path / "case.toml"
    text = text.replace(*edit, 1)
    for name in ("rotor_4blade", "fuselage_truss"):  # the paths are relative to the case file
        text = text.replace(f"../{name}.toml", str(models_dir / f"{name}.toml"))
    path.write_text(text)
    with pytest.raises(InputError) as info:
        load_case(path)
    assert str(info.value).startswith(f"{path}: field '{field}': ")
    assert words in str(info.value)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["rotor2_mu010", "rotor4_asym_mu015", "rotor4_gust_vertical_mu005"])
def test_response_cli_on_shipped_cases(models_dir, name, cli):
    res = cli("response", models_dir / "cases" / f"{name}.toml", "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    n = 2 if name.startswith("rotor2") else 4
    assert set(out["hub_loads"]) == {"T", "H", "Y", "Mx", "My", "Q"}
    assert len(out["hub_loads"]["T"]) == 2 * n + 2  # harmonics 0 .. 2N+1
    assert len(out["blades"]) == n
    assert out["harmonic_check"]["max_relative_change"] < 1e-3
    assert out["gust_ignored"] == ("gust" in name)
    # Glauert's momentum theory for the uniform inflow, lambda = mu tan(a) + C_T / (2 sqrt(mu^2
    # + lambda^2)) (Johnson, Helicopter Theory, 1980, ch. 4; Leishman, Principles of
    # Helicopter Aerodynamics, 2006, ch. 2), with C_T = T / (rho pi R^2 (Omega R)^2)
    # from the mean hub thrust and the rotor file's rho = 1.2366 kg/m^3, R = 4.5 m,
    # Omega = 44.4 rad/s (the paper's Tables 2-3).
    ct = out["hub_loads"]["T"][0]["amplitude"] / (1.2365618623765364 * math.pi * 4.5**2 * (44.4 * 4.5) ** 2)
    lam, mu = out["inflow"], out["mu"]
    assert lam == pytest.approx(mu * math.tan(math.radians(out["shaft_angle_deg"])) + ct / (2 * math.hypot(mu, lam)),
                                rel=1e-8)
