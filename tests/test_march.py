"""Newmark time marching: closed forms on an oscillator, Newton convergence, the
conservative blade, and consistency with the periodic solution."""

import math

import numpy as np
import pytest

from symrotor.harmonics import complex_harmonics
from symrotor.march import RotorMarch, march, periodic_start
from symrotor.newmark import Scheme, newmark_step
from symrotor.response import solve_periodic

from conftest import SMALL_MODEL, assert_on_the_periodic_orbit, make_case, rotor_raw


def _oscillator(w=2.0, nonlinear=0.0):
    """x'' + w^2 x + nonlinear x^3 = 0 as R(q, v, a, t) with exact Jacobians (batch of 1)."""
    def fun(q, v, a, t):
        r = a + w**2 * q + nonlinear * q**3
        one = np.ones_like(q)[..., None]
        return r, (w**2 + 3 * nonlinear * q**2)[..., None], 0 * one, one
    return fun


def _run(fun, h, t_end, scheme=Scheme(), x0=1.0, w=2.0):
    q, v = np.array([[x0]]), np.array([[0.0]])
    a = -(w**2) * q
    t = 0.0
    for _ in range(int(round(t_end / h))):
        q, v, a, _ = newmark_step(fun, q, v, a, t, h, scheme, tol=1e-9)  # a = dq/(beta h^2) amplifies round-off
        t += h
    return q[0, 0], v[0, 0]


def test_newmark_is_second_order_on_the_oscillator():
    # x'' + w^2 x = 0, x(0) = 1: x = cos(w t). Halving the step quarters the error.
    w, t_end = 2.0, 5.0
    errors = [abs(_run(_oscillator(w), h, t_end)[0] - math.cos(w * t_end)) for h in (0.05, 0.025, 0.0125)]
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert rates == pytest.approx([2.0, 2.0], abs=0.05)
    hht = [abs(_run(_oscillator(w), h, t_end, Scheme.hht(-0.1))[0] - math.cos(w * t_end)) for h in (0.05, 0.025)]
    assert math.log2(hht[0] / hht[1]) == pytest.approx(2.0, abs=0.1)


def test_unconditional_stability_at_large_steps():
    # The trapezoidal rule keeps the energy of a linear oscillator exactly at any step; HHT
    # damps what the step cannot resolve.
    w = 2.0
    period = 2 * math.pi / w
    x, v = _run(_oscillator(w), 10 * period, 2000 * period)
    assert 0.5 * v**2 + 0.5 * w**2 * x**2 == pytest.approx(0.5 * w**2, rel=1e-10)
    x, v = _run(_oscillator(w), 10 * period, 200 * period, Scheme.hht(-0.3))
    assert 0.5 * v**2 + 0.5 * w**2 * x**2 < 1e-3 * 0.5 * w**2


def test_exact_newton_converges_quadratically():
    # Duffing step with a large amplitude: each residual about the square of the last.
    fun = _oscillator(2.0, nonlinear=5.0)
    q, v = np.array([[1.5]]), np.array([[0.0]])
    a = -(4.0 * q + 5.0 * q**3)
    *_, info = newmark_step(fun, q, v, a, 0.0, 0.3, tol=1e-14)
    r = np.array(info.residuals)
    r = r[r > 1e-13]
    assert len(r) >= 4
    ratios = np.log(r[2:]) / np.log(r[1:-1])  # ~2 for quadratic convergence once r < 1
    assert np.all(ratios[r[1:-1] < 1e-2] > 1.8)


def test_blade_newton_converges_quadratically():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.15, controls_deg=(10.0, 1.0, -4.0), harmonics=2)
    rm = RotorMarch(case, inflow=0.04)
    fun = rm.residual_fn()
    q = np.zeros((rm.nb, rm.n))
    a = rm.initial_acceleration(q, q, 0.0)
    *_, info = newmark_step(fun, q, q, a, 0.0, math.radians(20.0), tol=1e-14)
    r = np.array(info.residuals)
    small = (r[:-1] < 1e-2) & (r[1:] > 1e-13)
    assert small.any()
    assert np.all(np.log(r[1:][small]) / np.log(r[:-1][small]) > 1.8)


@pytest.mark.parametrize("scheme", [Scheme(), Scheme.hht(-0.2)])
def test_one_call_newton_update_is_the_newmark_step(scheme):
    # The march's update (residual, exact effective Jacobian, solve and the next residual in
    # one generated Function) takes the same steps as the generic Newmark step built on the
    # blade Jacobians, and converges as fast.
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.15, controls_deg=(10.0, 1.0, -4.0), harmonics=2)
    rm = RotorMarch(case, inflow=0.04)
    fun = rm.residual_fn()
    q = np.zeros((rm.nb, rm.n))
    v = np.zeros_like(q)
    a = rm.initial_acceleration(q, v, 0.0)
    state_g, state_u = (q, v, a), (q, v, a)
    h = math.radians(5.0)
    for k in range(6):
        *state_g, info_g = newmark_step(fun, *state_g, k * h, h, scheme, tol=1e-12)
        *state_u, info_u = rm.step(*state_u, k * h, h, scheme, 1e-12, 20)
        assert info_u.iterations == info_g.iterations
    for x_g, x_u in zip(state_g, state_u):
        assert np.max(np.abs(x_u - x_g)) < 1e-10 * max(1.0, np.max(np.abs(x_g)))
    assert np.max(np.abs(state_u[0])) > 1e-4  # the blades moved


def test_conservative_blade_keeps_its_energy():
    # No air (density 1e-12), no cyclic pitch: the blade's Jacobi integral is conserved. In
    # the linear regime (small amplitude) the trapezoidal rule keeps it to the tolerance.
    raw = rotor_raw(model=SMALL_MODEL)
    raw["air"]["density"] = 1e-12
    case = make_case(raw, mu=0.0, controls_deg=(6.0, 0, 0), inflow=0.0, harmonics=1)
    model = RotorMarch(case, 0.0).model
    n = model.disc.n_dof
    q0 = np.tile(1e-4 * np.array([1.0, -0.5, 0.8, 0.2, 0.5]), (case.rotor.n_blades, 1))
    steady = solve_periodic(case).blades[0].q[0]
    res = march(case, 5, 5.0, start=(q0 + steady, np.zeros_like(q0)), inflow=0.0, tol=1e-13)
    p = case.rotor.parameters(0).vector()
    pitch = [math.radians(6.0), 0.0, 0.0]
    h = np.array([float(model.energy(q, v, pitch, p)) for q, v in zip(res.q[:, 0], res.v[:, 0])])
    h_ref = float(model.energy(steady, np.zeros(n), pitch, p))
    swing = np.ptp(res.q[:, 0, 0])
    assert swing > 1e-5
    # Relative to the oscillation energy (h - h_steady), over 5 revolutions.
    excess = h - h_ref
    assert np.ptp(excess) < 1e-3 * np.mean(excess)


@pytest.mark.slow
def test_march_from_the_periodic_state_stays_on_it():
    # Started on the periodic orbit, the march's hub-load harmonics after 10 revolutions
    # agree with the periodic (time-spectral) solution to 0.5 %.
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.15, shaft_deg=3.0, controls_deg=(10.8, 0.85, -4.17), harmonics=10)
    per = solve_periodic(case)
    res = march(case, 11, 1.0, start=periodic_start(per), inflow=per.inflow)
    assert res.stopped is None
    assert_on_the_periodic_orbit(res, per, 360)


def test_failed_step_stops_the_march_and_keeps_what_it_computed():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, harmonics=2)
    res = march(case, 0.2, 2.0, inflow=0.04, tol=1e-30, max_iter=3)  # an unreachable tolerance
    assert res.stopped is not None and "did not converge" in res.stopped and "step 1 of" in res.stopped
    assert len(res.t) == 1 and res.q.shape[0] == 1  # the start, and nothing made up


def test_simulate_command(models_dir, tmp_path, cli):
    import json

    rotor = (models_dir / "rotor_4blade.toml").read_text()
    for key, value in SMALL_MODEL.items():
        rotor = __import__("re").sub(rf"\n{key} = \d+", f"\n{key} = {value}", rotor)
    (tmp_path / "rotor.toml").write_text(rotor)
    case = (models_dir / "cases" / "rotor4_gust_vertical_mu015.toml").read_text()
    case = case.replace('rotor = "../rotor_4blade.toml"', 'rotor = "rotor.toml"').replace("onset = 100.0", "onset = 0.01")
    (tmp_path / "case.toml").write_text(case)
    out = tmp_path / "run"
    res = cli("simulate", tmp_path / "case.toml", "--revs", "0.5", "--start", "trim", "--out", out, "--json")
    assert res.returncode == 0, res.stderr
    summary = json.loads(res.stdout)
    assert summary["completed"] and summary["steps"] == 90 and summary["start"] == "trim"
    data = np.load(out / "march.npz")
    assert data["q"].shape == (91, 4, 5) and data["T_N"].shape == (91,)
    assert json.loads(str(data["meta"]))["case"].endswith("case.toml")
    assert (out / "hub_loads.csv").read_text().startswith("t_s,psi_rad,T_N")
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary files left


@pytest.mark.slow
def test_sudden_start_converges_to_the_periodic_state():
    # From rest the blades settle on the periodic orbit. HHT (alpha = -0.3) damps the
    # almost undamped 2nd and 3rd lag modes (0.03 % and 0.01 %). The thrust and the tip
    # flap settle with the flap damping (26 %) and agree with the periodic solution to 0.5 %
    # after 25 revolutions. The hub moments and the in-plane force are also driven by the
    # first lag mode (1.3 % damping: its transient decays by exp(-0.125) per rev, 0.15 over
    # 15 revs); the lag modes beat, so the gap of one revolution's mean is not monotonic, but
    # its r.m.s. over revolutions 21-25 must be below 0.3 of that over revolutions 6-10.
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.15, shaft_deg=3.0, controls_deg=(10.8, 0.85, -4.17), harmonics=10)
    per = solve_periodic(case)
    res = march(case, 25, 2.0, inflow=per.inflow, scheme=Scheme.hht(-0.3))
    ref = per.hub_harmonics()

    def mean_over(key, rev):
        return complex_harmonics(res.hub[key][(rev - 1) * 180:rev * 180], 4)[0].real

    assert mean_over("T", 25) == pytest.approx(ref["T"][0].real, rel=5e-3)
    for key in ("H", "Mx", "My"):
        gaps = np.array([abs(mean_over(key, r) - ref[key][0].real) for r in range(6, 26)])
        early, late = (np.sqrt(np.mean(g**2)) for g in (gaps[:5], gaps[-5:]))
        assert late < 0.3 * early, key
    last = slice(24 * 180, 25 * 180)
    c_march = complex_harmonics(res.q[last, 0, :2].sum(axis=1), 2)
    c_per = complex_harmonics(per.blades[0].q[:, :2].sum(axis=1), 2)
    assert abs(c_march[1] - c_per[1]) < 5e-3 * abs(c_per[1])
    assert abs(c_march[0] - c_per[0]) < 5e-3 * abs(c_per[0])


@pytest.fixture(scope="module")
def periodic_small():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.15, shaft_deg=3.0, controls_deg=(10.8, 0.85, -4.17), harmonics=8)
    return case, solve_periodic(case)


def test_paper_scheme_is_first_order(periodic_small):
    # The paper's scheme evaluates the nonlinear terms one step late: the error of the mean
    # roll moment halves when the step halves (first order), while the implicit scheme's
    # is second order and far smaller at the same step.
    case, per = periodic_small
    ref = per.hub_harmonics()["Mx"][0].real

    def error(dpsi, method):
        res = march(case, 2, dpsi, start=periodic_start(per), inflow=per.inflow, method=method)
        n = int(round(360 / dpsi))
        return abs(complex_harmonics(res.hub["Mx"][n:2 * n], 2)[0].real / ref - 1)

    e2, e1 = error(2.0, "paper"), error(1.0, "paper")
    assert e2 / e1 == pytest.approx(2.0, abs=0.2)
    assert error(2.0, "implicit") < 0.2 * e2


def test_quasi_static_inflow_follows_the_momentum_law(periodic_small):
    case, per = periodic_small
    res = march(case, 1, 2.0, start=periodic_start(per), inflow=per.inflow, inflow_mode="quasi_static")
    assert res.inflow.mean() == pytest.approx(per.inflow, rel=1e-4)
    assert np.ptp(res.inflow) > 0  # it follows the 4/rev thrust
