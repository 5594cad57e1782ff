"""Rotor files with blade features (issue 14): trim tab, concentrated masses, spanwise
distributions, their per-blade overrides and their bad values."""

import math

import numpy as np
import pytest

from symrotor.errors import InputError
from symrotor.parameters import parameter_names
from symrotor.rotordata import load_rotor

FEATURES = """
[[masses]]
station = 0.9
mass = 0.8
offset = 0.02

[[masses]]
station = 1.0
mass = 0.2

[distribution]
stations = [0.0, 0.5, 1.0]
mass_per_length = [1.2, 1.0, 0.9]
flap_stiffness = [1.5, 1.0, 0.7]
"""


def _rotor(models_dir, tmp_path, extra, blade_extra=""):
    # The shipped 4-bladed rotor without its [reference] table (its last): the Lock number
    # there is of the uniform blade.
    text = (models_dir / "rotor_4blade.toml").read_text().split("[reference]")[0]
    text = text.replace("[blade]\n", "[blade]\n" + blade_extra, 1)
    path = tmp_path / "rotor.toml"
    path.write_text(text + "\n" + extra)
    return load_rotor(path)


def test_features_reach_the_parameters(models_dir, tmp_path):
    rotor = _rotor(models_dir, tmp_path, FEATURES + """
[[overrides]]
blade = 2
tab_cm0 = -0.01
masses = [0.5, 0.0]
mass_offsets = [-0.01, 0.0]
distribution = { torsion_stiffness = [1.1, 1.0, 0.9] }
""", blade_extra="tab_start = 0.75\ntab_end = 0.9\ntab_cm0 = 0.004\n")
    disc = rotor.discretisation
    assert disc.tab_span == (0.75, 0.9) and disc.point_masses == (0.9, 1.0)
    assert disc.distribution_stations == (0.0, 0.5, 1.0)
    names = parameter_names(disc)
    m_ref, radius = 5.9, 4.5
    p1, p2 = (dict(zip(names, rotor.parameters(i).vector())) for i in (0, 1))
    assert p1["cm0"] == 0.004 and p2["cm0"] == -0.01
    assert p1["point_mass[0]"] == pytest.approx(0.8 / (m_ref * radius))
    assert p1["point_offset[0]"] == pytest.approx(0.02 / radius) and p1["point_offset[1]"] == 0.0
    assert p2["point_mass[0]"] == pytest.approx(0.5 / (m_ref * radius)) and p2["point_mass[1]"] == 0.0
    assert p2["point_offset[0]"] == pytest.approx(-0.01 / radius)
    assert [p1[f"mass_factors[{k}]"] for k in range(3)] == [1.2, 1.0, 0.9]
    assert [p1[f"lag_stiffness_factors[{k}]"] for k in range(3)] == [1.0, 1.0, 1.0]  # not given: uniform
    # An override changes only what it names: blade 2 keeps the file's mass and flap factors.
    assert [p2[f"torsion_stiffness_factors[{k}]"] for k in range(3)] == [1.1, 1.0, 0.9]
    assert [p2[f"flap_stiffness_factors[{k}]"] for k in range(3)] == [1.5, 1.0, 0.7]
    assert rotor.distinct_blades() == [0, 1, 0, 0]


def test_a_file_without_features_has_the_old_layout(models_dir):
    rotor = load_rotor(models_dir / "rotor_4blade.toml")
    disc = rotor.discretisation
    assert disc.tab_span == (0.0, 1.0) and disc.point_masses == () and disc.distribution_stations == ()
    assert len(rotor.parameters(0).vector()) == len(parameter_names(disc)) == 16
    assert parameter_names(disc)[-1] == "cm0" and rotor.parameters(0).cm0 == 0.0


@pytest.mark.parametrize("extra, blade_extra, field, words", [
    ("", "tab_start = 0.9\ntab_end = 0.8\n", "blade.tab_end", "must be > blade.tab_start"),
    ("", "tab_cm0 = 0.5\n", "blade.tab_cm0", "in [-0.2, 0.2]"),
    ("[[masses]]\nstation = 1.2\nmass = 1.0\n", "", "masses[0].station", "in (0, 1]"),
    ("[[masses]]\nstation = 0.5\nmass = -1.0\n", "", "masses[0].mass", "in [0, 10000] kg"),
    ("[[masses]]\nstation = 0.5\n", "", "masses[0].mass", "missing"),
    ("[distribution]\nstations = [0.0, 0.6, 0.5]\n", "", "distribution.stations", "must increase strictly"),
    ("[distribution]\nstations = [0.0, 1.0]\nmass_per_length = [1.0]\n", "", "distribution.mass_per_length",
     "a list of 2 entries"),
    ("[distribution]\nstations = [0.0, 1.0]\nflap_stiffness = [1.0, 0.0]\n", "", "distribution.flap_stiffness[1]",
     "in (0, 100]"),
    ("[distribution]\nstations = [0.0, 1.0]\nchord = [1.0, 1.0]\n", "", "distribution.chord", "unknown key"),
    ("[[overrides]]\nblade = 1\nmasses = [1.0]\n", "", "overrides[0].masses", "no [[masses]] stations"),
    ("[[masses]]\nstation = 0.5\nmass = 1.0\n[[overrides]]\nblade = 1\nmasses = [1.0, 2.0]\n", "",
     "overrides[0].masses", "a list of 1 entry"),
    ("[[overrides]]\nblade = 1\ntab_start = 0.5\n", "", "overrides[0].tab_start", "same for every blade"),
    ("[distribution]\nstations = [0.0, 1.0]\n[[overrides]]\nblade = 1\ndistribution = { stations = [0.0, 1.0] }\n",
     "", "overrides[0].distribution.stations", "unknown key"),
])
def test_bad_feature_values_name_file_field_and_range(models_dir, tmp_path, extra, blade_extra, field, words):
    with pytest.raises(InputError) as err:
        _rotor(models_dir, tmp_path, extra, blade_extra)
    message = str(err.value)
    assert "rotor.toml" in message and field in message and words in message
    assert "\n" not in message


def test_shipped_rotor_is_unchanged_by_unit_features(models_dir, tmp_path):
    # A tab of cm0 = 0, a zero mass and all-1 factors give the shipped blade's numbers.
    from symrotor.models import build_blade_model

    plain = load_rotor(models_dir / "rotor_4blade.toml")
    neutral = _rotor(models_dir, tmp_path, "[[masses]]\nstation = 0.8\nmass = 0.0\n"
                     "[distribution]\nstations = [0.0, 1.0]\n", blade_extra="tab_start = 0.7\n")
    rng = np.random.default_rng(2)
    n = plain.discretisation.n_dof
    args = [0.02 * rng.standard_normal(n) for _ in range(3)] + [[0.15, 0.01, 0.0], 0.3, [0.2, 0, -0.03, 0, 0, 0]]
    a = build_blade_model(plain.discretisation).jacobians(*args, plain.parameters(0).vector())
    b = build_blade_model(neutral.discretisation).jacobians(*args, neutral.parameters(0).vector())
    gap = max(float(np.max(np.abs(np.asarray(x) - np.asarray(y))) / np.max(np.abs(np.asarray(x))))
              for x, y in zip(a, b))
    assert gap < 1e-11  # measured 5e-13: the quadratures (one segment, or split at the tab) differ
    assert math.isclose(neutral.parameters(0).cm0, 0.0)


def test_flap_inertia_counts_the_distribution_and_the_masses(models_dir, tmp_path):
    # m(r) = 5.9 (1.2 - 0.4 r/R) on [0, 0.5 R], 5.9 (1.1 - 0.2 r/R) on [0.5 R, R]:
    # int m r^2 dr in closed form, plus 0.8 (0.9 R)^2 + 0.2 R^2.
    rotor = _rotor(models_dir, tmp_path, FEATURES)
    r = 4.5
    inner = 5.9 * r**3 * (1.2 * 0.5**3 / 3 - 0.4 * 0.5**4 / 4)
    outer = 5.9 * r**3 * (1.1 * (1 - 0.5**3) / 3 - 0.2 * (1 - 0.5**4) / 4)
    assert rotor.flap_inertia() == pytest.approx(inner + outer + 0.8 * (0.9 * r) ** 2 + 0.2 * r**2, rel=1e-13)
    plain = load_rotor(models_dir / "rotor_4blade.toml")
    assert plain.flap_inertia() == pytest.approx(5.9 * r**3 / 3, rel=1e-15)


def test_design_rotor_is_the_paper_rotor_at_neutral_values(models_dir):
    # models/rotor_4blade_design.toml: the paper's rotor with a tab, a tip weight station and
    # a 3-node distribution at neutral values; its [reference] Lock number still holds.
    design, plain = load_rotor(models_dir / "rotor_4blade_design.toml"), load_rotor(models_dir / "rotor_4blade.toml")
    names = parameter_names(design.discretisation)
    p = dict(zip(names, design.parameters(0).vector()))
    assert {k: v for k, v in p.items() if k in parameter_names()} == dict(zip(parameter_names(),
                                                                               plain.parameters(0).vector()))
    assert p["point_mass[0]"] == 0.0 and all(p[n] == 1.0 for n in names if "_factors[" in n)
    assert design.lock_number() == pytest.approx(plain.lock_number(), rel=1e-14)
