"""The generated Newmark route: the same steps as the Python loop, the periodic orbit, failures."""

import numpy as np
import pytest

from symrotor.gust import Gust
from symrotor.march import march, periodic_start
from symrotor.newmark import Scheme
from symrotor.newmark_block import NewmarkBlockOptions
from symrotor.response import solve_periodic

from conftest import SMALL_MODEL, assert_on_the_periodic_orbit, make_case, rotor_raw


@pytest.fixture(scope="module")
def periodic_small():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.15, shaft_deg=3.0, controls_deg=(10.8, 0.85, -4.17),
                     harmonics=10)
    return case, solve_periodic(case)


@pytest.mark.parametrize("scheme", [Scheme(), Scheme.hht(-0.2)])
def test_generated_steps_are_the_python_loop_steps(periodic_small, scheme):
    # Both routes solve the same step equations, to the same residual tolerance (1e-10): the
    # Python loop by exact Newton from constant acceleration, the generated loop by modified
    # Newton from extrapolated accelerations. Their states agree to the solution's
    # sensitivity to that residual, measured 1.4e-10 over two revolutions (1e-8 allowed: a
    # wrong pitch, air velocity or time in the generated residual gives 1e-4 and more).
    case, per = periodic_small
    start = periodic_start(per)
    ref = march(case, 1, 2.0, start=start, inflow=per.inflow, scheme=scheme)
    res = march(case, 1, 2.0, start=start, inflow=per.inflow, scheme=scheme, method="implicit_block")
    assert res.stopped is None and ref.stopped is None and len(res.t) == len(ref.t) == 181
    assert np.max(np.abs(res.q - ref.q)) < 1e-8
    assert np.max(np.abs(res.v - ref.v)) < 1e-7
    assert np.max(np.abs(res.hub["H"] - ref.hub["H"])) < 1e-6 * np.max(np.abs(ref.hub["H"]))


def test_a_gust_enters_the_generated_steps_as_the_python_loop(periodic_small):
    # The generated residual computes the air velocity of the gust itself (steady flight
    # plus 1 - cos gust and its rate): through a gust the two routes still agree.
    case, per = periodic_small
    speed = case.flight_speed
    gusty = case.__class__(**{**case.__dict__, "gust": Gust("vertical", 2.0, 0.02, 0.05 * speed)})
    start = periodic_start(per)
    ref = march(gusty, 1, 2.0, start=start, inflow=per.inflow)
    res = march(gusty, 1, 2.0, start=start, inflow=per.inflow, method="implicit_block")
    calm = march(case, 1, 2.0, start=start, inflow=per.inflow, method="implicit_block")
    assert np.max(np.abs(calm.q - ref.q)) > 1e-4  # the gust moved the blades
    assert np.max(np.abs(res.q - ref.q)) < 1e-8


def test_one_correction_per_step_on_the_periodic_orbit(periodic_small):
    # The predictor extrapolates the last five accelerations (degree 4): on the orbit the
    # step starts a few 1e-9 from the solution and one correction meets 1e-10 (measured
    # 1.008 per step over two revolutions, the three above it at the start, where the history
    # is the start's acceleration repeated); constant acceleration needs 2.3.
    case, per = periodic_small
    start = periodic_start(per)
    runs = {d: march(case, 2, 2.0, start=start, inflow=per.inflow, method="implicit_block",
                     newmark_block=NewmarkBlockOptions(predictor=d)) for d in (0, 4)}
    assert np.mean(runs[4].newton_iterations) < 1.05 and np.all(runs[4].newton_iterations[10:] == 1)
    assert np.mean(runs[0].newton_iterations) > 2.0


def test_periodic_start_stays_on_the_periodic_orbit(periodic_small):
    # Started on the time-spectral orbit, the mean and 4/rev hub loads after ten revolutions
    # equal the periodic solution's to 0.5 %, as the Python loop's at the same 1 deg step.
    case, per = periodic_small
    res = march(case, 11, 1.0, start=periodic_start(per), inflow=per.inflow, method="implicit_block")
    assert res.stopped is None and len(res.t) == 11 * 360 + 1
    assert_on_the_periodic_orbit(res, per, 360)


def test_a_step_that_fails_stops_the_march_and_says_when():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, harmonics=2)
    res = march(case, 1, 2.0, inflow=0.04, method="implicit_block", newmark_block=NewmarkBlockOptions(tol=1e-30))
    assert res.stopped.startswith("Newmark step 1 of 180 (t = ")
    assert "did not converge: residual" in res.stopped and "after 6 corrections (accepted: 1e-30)" in res.stopped
    assert len(res.t) == 1  # the start, and nothing made up


def test_a_step_that_fails_later_keeps_the_steps_before():
    # From rest the blades accelerate fast: with one effective Jacobian frozen over 90 steps
    # and two corrections per step, the first steps converge and a later one (measured:
    # step 62) cannot. The march stops there, keeps the steps before it and names its time.
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, harmonics=2)
    res = march(case, 1, 2.0, inflow=0.04, method="implicit_block",
                newmark_block=NewmarkBlockOptions(corrections=2, jacobian_every=90))
    assert res.stopped is not None and res.stopped.startswith("Newmark step ")
    step = int(res.stopped.split()[2])
    assert step > 5 and len(res.t) == step  # the start and the steps before the failed one
    assert f"(t = {step * np.radians(2.0) / case.rotor.omega:.4f} s)" in res.stopped
    assert np.all(np.isfinite(res.q)) and np.all(res.newton_iterations == 2)


def test_a_non_finite_state_stops_the_march():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, harmonics=2)
    start = (np.full((4, 5), np.nan), np.zeros((4, 5)))
    res = march(case, 1, 2.0, start=start, inflow=0.04, method="implicit_block")
    assert res.stopped.startswith("Newmark step 1 of 180 (t = ") and "non-finite state of blade 1" in res.stopped
    assert len(res.t) == 1


def test_quasi_static_inflow_is_refused():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, harmonics=2)
    with pytest.raises(ValueError, match="quasi-static inflow needs Newmark or HHT"):
        march(case, 1, 2.0, inflow=0.04, method="implicit_block", inflow_mode="quasi_static")
