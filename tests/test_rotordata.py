"""Rotor files: the shipped paper data, per-blade overrides, and every kind of bad file.

Paper data: Table 2 (R = 4.5 m, c = 0.27 m, m = 5.9 kg/m, non-rotating frequencies 0.5,
1.5, 8 per rev, Omega = 44.4 rad/s, sigma = 0.0382 / 0.0764) and Table 3 (Lock number 4.8).
"""

import math
import re

import pytest

from symrotor.errors import InputError
from symrotor.rotordata import load_rotor


@pytest.mark.parametrize("name, n, sigma", [("rotor_2blade", 2, 0.0382), ("rotor_4blade", 4, 0.0764)])
def test_paper_rotors(models_dir, name, n, sigma):
    rotor = load_rotor(models_dir / f"{name}.toml")
    assert rotor.n_blades == n
    assert rotor.solidity == pytest.approx(sigma, rel=2e-3)
    assert rotor.lock_number() == pytest.approx(4.8, rel=1e-9)
    freqs = rotor.nonrotating_frequencies()
    assert freqs == pytest.approx({"flap": 0.5, "lag": 1.5, "torsion": 8.0}, rel=1e-12)
    assert rotor.radius == 4.5 and rotor.omega == 44.4
    assert rotor.base_blade.chord == 0.27 and rotor.base_blade.mass_per_length == 5.9


def _write(tmp_path, text, name="rotor.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def _base_text(models_dir):
    return (models_dir / "rotor_4blade.toml").read_text()


def test_overrides_change_only_their_blade(models_dir, tmp_path):
    text = _base_text(models_dir) + """
[[overrides]]
blade = 1
scale = { lift_slope = 1.025 }

[[overrides]]
blade = 3
mass_per_length = 6.5
pitch_offset_deg = 0.5
"""
    rotor = load_rotor(_write(tmp_path, text))
    base = rotor.base_blade
    b1, b2, b3 = rotor.blades[0], rotor.blades[1], rotor.blades[2]
    assert b1.lift_slope == pytest.approx(1.025 * 2 * math.pi)
    assert b2 == base
    # A mass change keeps the base stiffness, so the non-rotating frequency drops.
    assert b3.flap_stiffness == base.flap_stiffness
    assert rotor.nonrotating_frequencies(2)["flap"] == pytest.approx(0.5 * math.sqrt(5.9 / 6.5))
    assert b3.pitch_offset == pytest.approx(math.radians(0.5))
    assert rotor.parameters(2).mass == pytest.approx(6.5 / 5.9)


def test_stiffness_given_directly(models_dir, tmp_path):
    rotor = load_rotor(models_dir / "rotor_4blade.toml")
    ei = rotor.base_blade.flap_stiffness
    text = _base_text(models_dir).replace("flap_frequency_nonrotating = 0.5", f"flap_stiffness = {ei!r}")
    assert load_rotor(_write(tmp_path, text)).nonrotating_frequencies()["flap"] == pytest.approx(0.5)


# Each bad file: (edit of the paper file, field the message must name, words it must hold)
BAD = {
    "unknown key": (("chord = 0.27", "chord = 0.27\ncord = 0.3"), "blade.cord", "unknown key"),
    "unknown table": (("[air]", "[aerodynamics]\nx = 1\n[air]"), "aerodynamics", "unknown table"),
    "missing key": (("mass_per_length = 5.9", ""), "blade.mass_per_length", "missing"),
    "missing table": (None, "air", "missing table"),
    "wrong type": (("n_blades = 4", 'n_blades = "four"'), "rotor.n_blades", "must be an integer"),
    "float for int": (("n_blades = 4", "n_blades = 4.0"), "rotor.n_blades", "must be an integer"),
    "negative radius": (("radius = 4.5 ", "radius = -4.5 "), "rotor.radius", "[0.1, 100] m"),
    "zero mass": (("mass_per_length = 5.9", "mass_per_length = 0.0"), "blade.mass_per_length", "[0.001, 10000] kg/m"),
    "zero chord": (("chord = 0.27", "chord = 0"), "blade.chord", "[0.001, 10] m"),
    "negative frequency": (("flap_frequency_nonrotating = 0.5", "flap_frequency_nonrotating = -0.5"),
                           "blade.flap_frequency_nonrotating", "(0, 100] per rev"),
    "zero stiffness": (("flap_frequency_nonrotating = 0.5", "flap_stiffness = 0.0"),
                       "blade.flap_stiffness", "(0, 1e+12] N m^2"),
    "both stiffness forms": (("flap_frequency_nonrotating = 0.5", "flap_frequency_nonrotating = 0.5\nflap_stiffness = 1e4"),
                             "blade.flap_frequency_nonrotating", "not both"),
    "no stiffness": (("flap_frequency_nonrotating = 0.5", ""), "blade.flap_frequency_nonrotating", "missing"),
    "km1 above km": (("km1 = 0.0 ", "km1 = 0.03 "), "blade.km1", "<= km"),
    "coupling range": (("structural_coupling = 1.0", "structural_coupling = 1.5"),
                       "blade.structural_coupling", "[0, 1]"),
    "bad ordering": (('ordering = "second_order"', 'ordering = "third"'), "model.ordering", "'full', 'second_order'"),
    "no modes": (("flap_modes = 3\nlag_modes = 3", "flap_modes = 0\nlag_modes = 0"), None, None),
    "reference mismatch": (("lock_number = 4.8 ", "lock_number = 6.0 "), "reference.lock_number", "imply"),
    "syntax": (("[rotor]", "[rotor"), None, "not valid TOML"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_files(models_dir, tmp_path, case):
    edit, field, words = BAD[case]
    text = _base_text(models_dir)
    if case == "missing table":
        text = re.sub(r"\[air\].*?(?=\[model\])", "", text, flags=re.S)
    elif case == "no modes":
        text = re.sub(r"torsion_modes = \d", "torsion_modes = 0", re.sub(r"flap_modes = \d", "flap_modes = 0",
                      re.sub(r"lag_modes = \d", "lag_modes = 0", text)))
        field, words = "model.flap_modes", "at least one mode"
    else:
        old, new = edit
        assert old in text, f"test edit '{old}' not found in the paper file"
        text = text.replace(old, new, 1)
    path = _write(tmp_path, text)
    with pytest.raises(InputError) as info:
        load_rotor(path)
    msg = str(info.value)
    assert str(path) in msg
    if field:
        assert msg.startswith(f"{path}: field '{field}': ")
    assert words in msg


@pytest.mark.parametrize("override, field, words", [
    ("blade = 5", "overrides[0].blade", "[1, 4]"),
    ("blade = 0", "overrides[0].blade", "[1, 4]"),
    ("blade = 1\nchord = -1.0", "overrides[0].chord", "[0.001, 10] m"),
    ("blade = 1\nscale = { lift_slope = -1.0 }", "overrides[0].scale.lift_slope", "(0, 100]"),
    ("blade = 1\nscale = { colour = 2.0 }", "overrides[0].scale.colour", "unknown key"),
    ("blade = 1\nwingspan = 2.0", "overrides[0].wingspan", "unknown key"),
    ("chord = 0.3", "overrides[0].blade", "missing"),
    ("blade = 2\nkm1 = 0.05", "overrides[0].km1", "<= km"),
])
def test_bad_overrides(models_dir, tmp_path, override, field, words):
    path = _write(tmp_path, _base_text(models_dir) + f"\n[[overrides]]\n{override}\n")
    with pytest.raises(InputError) as info:
        load_rotor(path)
    assert f"field '{field}'" in str(info.value)
    assert words in str(info.value)


def test_blade_overridden_twice(models_dir, tmp_path):
    extra = "\n[[overrides]]\nblade = 2\ncd0 = 0.02\n[[overrides]]\nblade = 2\ncd0 = 0.03\n"
    with pytest.raises(InputError, match="overridden twice"):
        load_rotor(_write(tmp_path, _base_text(models_dir) + extra))


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        load_rotor(tmp_path / "nope.toml")
