"""The sweep studies' analysis (studies/tolerance_montecarlo.py): the variance shares of a
1/rev that is known, and the sweep file the study writes."""

from __future__ import annotations

import sys

import numpy as np

from conftest import ROOT

sys.path.insert(0, str(ROOT / "studies"))
import tolerance_montecarlo as mc  # noqa: E402

from symrotor.sweep import load_sweep  # noqa: E402


def test_variance_shares_of_a_known_linear_1_per_rev():
    # a = sum_j g_j x_j with one sensitivity per tolerance (blade k's rotated by 90 deg k):
    # a tolerance's share is (|g|^2 var) / total exactly, up to the sample's covariances.
    rng = np.random.default_rng(1)
    n = 20000
    std = {"lift_slope": 0.01, "mass_per_length": 0.001, "pitch_offset": 0.05}
    size = {"lift_slope": 8.0, "mass_per_length": 160.0, "pitch_offset": 1.5}
    names = mc.deviation_names()
    x = np.column_stack([rng.normal(0, std[t], n) for t, _, _ in names])
    g = np.array([size[t] * 1j ** (k - 1) for t, k, _ in names])
    a = 0.3 + x @ g
    got = mc.variance_shares(x, a)
    expect = {t: 4 * (size[t] * std[t]) ** 2 for t in std}
    total = sum(expect.values())
    for t in std:
        assert abs(got["shares"][t] - expect[t] / total) < 0.02, (t, got["shares"][t], expect[t] / total)
        assert np.allclose(got["sensitivity"][t], size[t], rtol=1e-9)
    assert got["r2"] > 1 - 1e-12
    # Noise that the deviations do not explain (variance 2 x 0.15^2) lowers R^2 to
    # total / (total + noise) and every share in the same proportion.
    noisy = mc.variance_shares(x, a + rng.normal(0, 0.15, n) + 1j * rng.normal(0, 0.15, n))
    r2 = total / (total + 2 * 0.15**2)
    assert abs(noisy["r2"] - r2) < 0.02 and abs(sum(noisy["shares"].values()) - r2) < 0.02, (noisy, r2)


def test_the_study_sweep_draws_every_blade_within_its_band(tmp_path):
    path = tmp_path / "tolerance.toml"
    path.write_text(mc.sweep_text(50))
    sweep = load_sweep(path)
    assert len(sweep.cases) == 100  # 50 rotors at the two advance ratios
    assert {c.values["flight.mu"] for c in sweep.cases} == {0.05, 0.15}
    for tol, (param, mean, _, band, _) in mc.TOLERANCES.items():
        for k in mc.BLADES:
            v = np.array([c.values[param.format(k=k)] for c in sweep.cases])
            assert np.all(np.abs(v - mean) <= band) and v.std() > band / 6
    # The same rotor at both advance ratios (common random numbers).
    by_index = {}
    for c in sweep.cases:
        by_index.setdefault(tuple(sorted((k, v) for k, v in c.values.items() if k.startswith("blades"))), set()).add(
            c.values["flight.mu"])
    assert len(by_index) == 50 and all(v == {0.05, 0.15} for v in by_index.values())
