"""Track and balance: influence coefficients from exact derivatives, confirmed by nonlinear
trims; the dissimilar rotor balanced by its own parameter; a planted blade error identified."""

import numpy as np
import pytest

from symrotor.balance import balance, identify
from symrotor.fe.model import load_fuselage
from symrotor.trim import TrimSpec, solve_trim
from symrotor.vibration import periodic_vibration, transfer_for

from conftest import MODELS, SMALL_MODEL, make_case, rotor_raw

SPEC = TrimSpec("thrust", 20000.0, "zero_hub_moments", fixed=())
POINTS = ("port", "starboard")
MUS = [0.05, 0.15]


@pytest.fixture(scope="module")
def transfer():
    return transfer_for(load_fuselage(MODELS / "fuselage_truss_placed.toml"), list(POINTS), 0.02)


def _case(overrides=()):
    return make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, shaft_deg=3.0, controls_deg=(9.0, 0.5, -3.0),
                     harmonics=6, overrides=list(overrides))


ODD_BLADE = [{"blade": 1, "scale": {"lift_slope": 1.025}}]


def test_undoing_the_lift_slope_error_removes_the_one_per_rev(transfer):
    res = balance(_case(ODD_BLADE), SPEC, MUS[1:], ["lift_slope"], transfer, POINTS, refine=3, compiled=False)
    before, after = np.abs(res.before), np.abs(res.after)
    assert np.all(before > 0.1)  # m/s^2: the odd blade shakes the cabin
    assert np.max(after) < 1e-9 * np.max(before)


def test_pitch_links_predicted_by_exact_influence_coefficients(transfer):
    # The linear prediction and the nonlinear trim of the adjusted rotor differ by the
    # second-order terms only (adjustments of a tenth of a degree).
    res = balance(_case(ODD_BLADE), SPEC, MUS, ["pitch"], transfer, POINTS, compiled=False)
    before, predicted, after = (np.array(v) for v in (res.before, res.predicted, res.after))
    assert np.max(np.abs(after - predicted)) < 0.01 * np.max(np.abs(before))
    removed = res.removed(res.after)
    assert min(removed) > 0.2, removed
    assert max(abs(v) for v in res.adjustments["pitch"]) < 0.5  # deg


def _measured(planted, transfer):
    """1/rev seat accelerations of a rotor by the trim and the vibration chain (an independent route)."""
    out = []
    for mu in MUS:
        case = make_case(rotor_raw(model=SMALL_MODEL), mu=mu, shaft_deg=3.0, controls_deg=(9.0, 0.5, -3.0),
                         harmonics=6, overrides=planted)
        hub = solve_trim(case, SPEC, compiled=False).response.hub_harmonics()
        points = periodic_vibration(hub, case.rotor.omega, transfer, list(POINTS), range(1, 2))
        out.append(np.array([p.acceleration["z"][0] for p in points]))
    return out


def test_identification_finds_the_planted_blade(transfer):
    planted = [{"blade": 3, "scale": {"lift_slope": 1.025}}]
    measured = _measured(planted, transfer)
    kinds = ("lift_slope", "pitch")
    best = identify(_case(), SPEC, MUS, measured, transfer, POINTS, kinds=kinds, compiled=False)
    assert (best[0].blade, best[0].kind) == (3, "lift_slope")
    assert best[0].error == pytest.approx(0.025, abs=1e-6)
    assert best[0].residual < 1e-6 < best[1].residual and best[0].converged
    # 5 % noise on every measured amplitude and phase: the blade and the kind are still found,
    # the error within a fifth of itself (the study reports the spread over draws).
    rng = np.random.default_rng(1)
    noisy = [m * (1 + 0.05 * (rng.standard_normal(m.shape) + 1j * rng.standard_normal(m.shape))) for m in measured]
    guess = identify(_case(), SPEC, MUS, noisy, transfer, POINTS, kinds=kinds, compiled=False)[0]
    assert (guess.blade, guess.kind) == (3, "lift_slope")
    assert guess.error == pytest.approx(0.025, rel=0.2)
