"""The Radau IIA route: its coefficients, its order on closed forms, and the rotor march on it."""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from symrotor.march import march, periodic_start
from symrotor.radau import COEF, NODES, RadauIntegrator, RadauOptions, dense_output, hermite_weights
from symrotor.response import solve_periodic

from conftest import SMALL_MODEL, assert_on_the_periodic_orbit, make_case, rotor_raw


class _Oscillator:
    """x'' + w^2 x + c x^3 = f in the blade Functions' signature; the forcing ``f`` is the
    vertical air velocity and its rate when ``forced`` (the other inputs unused)."""

    def __init__(self, w=2.0, cubic=0.0, forced=False):
        q, qd, qdd = (ca.SX.sym(k, 1) for k in ("q", "qd", "qdd"))
        rest = [ca.SX.sym("pitch", 3), ca.SX.sym("psi"), ca.SX.sym("flight", 6), ca.SX.sym("p", 15)]
        r = qdd + w**2 * q + cubic * q**3 - (rest[2][2] + rest[2][5] if forced else 0)
        ins, names = [q, qd, qdd, *rest], ["q", "qd", "qdd", "pitch", "psi", "flight", "p"]
        self.residual = ca.Function("blade_residual", ins, [r], names, ["R"])
        self.jacobians = ca.Function("blade_residual_jac", ins, [r, ca.jacobian(r, q), ca.jacobian(r, qd),
                                                                 ca.jacobian(r, qdd)], names,
                                     ["R", "dR_dq", "dR_dqd", "dR_dqdd"])
        self.disc = type("Disc", (), {"n_dof": 1})()


def _integrate(model, step_deg, steps, x0=1.0, w=2.0, corrections=20):
    opts = RadauOptions(step_deg=step_deg, corrections=corrections, jacobian_every=1, tol=1e-12, steps_per_call=1)
    integ = RadauIntegrator(model, 1, opts, compiled=False)
    q0, v0 = np.array([[x0]]), np.array([[0.0]])
    rec = integ.integrate(q0, v0, -(w**2) * q0, 0.0, steps, (0, 0, 0), np.r_[0, 0, 0, 0, 0, 0, 0, 1, -1],
                          np.zeros((15, 1)), np.zeros(1))
    assert rec.stopped is None, rec.stopped
    return rec


def test_coefficients_are_radau_iia():
    # Collocation at the Radau right points: c = roots of P3 - P2 shifted to [0, 1] (Hairer &
    # Wanner, Solving ODEs II, sec. IV.5); a_ij integrates the Lagrange basis, so sum_j a_ij = c_i
    # and the last row is the quadrature weights, exact for polynomials of degree 2s - 2 = 4.
    legendre = np.polynomial.legendre
    shifted = legendre.Legendre([0, 0, -1, 1], domain=[0, 1])  # P3 - P2 on [0, 1]
    assert np.sort(NODES) == pytest.approx(np.sort(shifted.roots()), abs=1e-14)
    assert COEF.sum(axis=1) == pytest.approx(NODES, abs=1e-15)
    for k in range(5):
        assert COEF[2] @ NODES**k == pytest.approx(1 / (k + 1), abs=1e-15)
    for k in range(3):  # stage order 3: each row integrates polynomials of degree 2 exactly
        assert COEF @ NODES**k == pytest.approx(NODES ** (k + 1) / (k + 1), abs=1e-15)


def test_one_step_is_the_radau_stability_function():
    # On x'' + w^2 x = 0 a Radau IIA step multiplies the state by R(z), z = i w h, with
    # R(z) = (1 + 2z/5 + z^2/20) / (1 - 3z/5 + 3z^2/20 - z^3/60) (Hairer & Wanner II, table
    # IV.5.2, the (2, 3) Pade approximant of exp): |R| < 1 (L-stable) and arg R ~ w h.
    w, step_deg = 2.0, 40.0
    h = math.radians(step_deg)
    rec = _integrate(_Oscillator(w), step_deg, 1)
    z = 1j * w * h
    rz = (1 + 2 * z / 5 + z**2 / 20) / (1 - 3 * z / 5 + 3 * z**2 / 20 - z**3 / 60)
    # First-order form y = (x, x'/(i w)): x(t) = Re(y0 R), from x0 = 1, x0' = 0.
    eig = np.array([[1, 1], [1j * w, -1j * w]])
    coeff = np.linalg.solve(eig, [1.0, 0.0])
    expected = eig @ (coeff * np.array([rz, np.conj(rz)]))
    assert rec.q[-1, 0, 0] == pytest.approx(expected[0].real, rel=1e-12)
    assert rec.v[-1, 0, 0] == pytest.approx(expected[1].real, rel=1e-12)


def test_fifth_order_on_a_duffing_oscillator():
    # Halving the step divides the error at a fixed time by 2^5 = 32 (order 2s - 1 = 5).
    model = _Oscillator(2.0, cubic=1.0)
    ref = _integrate(model, 1.0, 360).q[-1, 0, 0]  # 2 pi of tau
    errors = [abs(_integrate(model, d, int(round(360 / d))).q[-1, 0, 0] - ref) for d in (30.0, 15.0)]
    assert math.log2(errors[0] / errors[1]) == pytest.approx(5.0, abs=0.3)


def test_hermite_weights_reproduce_quintics():
    # The quintic Hermite interpolant of (p, p', p'') at 0 and h is p itself for every
    # polynomial of degree 5, and its derivative is p'.
    rng = np.random.default_rng(3)
    c = rng.normal(size=6)
    p = np.polynomial.Polynomial(c)
    d1, d2 = p.deriv(1), p.deriv(2)
    h = 0.7
    ends = np.array([p(0), h * d1(0), h * h * d2(0), p(h), h * d1(h), h * h * d2(h)])
    for s in np.linspace(0, 1, 7):
        w = hermite_weights(s)
        assert w[0] @ ends == pytest.approx(p(s * h), abs=1e-13)
        assert w[1] @ ends / h == pytest.approx(d1(s * h), abs=1e-12)


def test_dense_output_keeps_the_fifth_order():
    # Between step points the output interpolates the step points' coordinates, rates and
    # accelerations (quintic Hermite, error O(h^6)); the step points carry the method's fifth
    # order, so halving the step divides the output error by 2^5, where the collocation cubic
    # through the stages (stage order 3) would give only 2^4.
    w = 2.0
    errors = []
    for step_deg, sub in ((10.0, 8), (5.0, 16)):
        steps = int(round(360 / step_deg))
        rec = _integrate(_Oscillator(w), step_deg, steps)
        tau = np.linspace(0, rec.tau[-1], steps * sub + 1)
        q, v = dense_output(rec, -(w**2) * rec.q, tau)
        assert np.max(np.abs(q[::sub] - rec.q)) < 1e-14  # the step points themselves
        errors.append(np.max(np.abs(q[:, 0, 0] - np.cos(w * tau))))
        assert np.max(np.abs(v[:, 0, 0] + w * np.sin(w * tau))) < 10 * w * errors[-1]
    assert math.log2(errors[0] / errors[1]) == pytest.approx(5.0, abs=0.3)


def test_steps_end_on_the_gust_edges():
    # A 1 - cos gust's rate has a kink at its onset and end. Steps that end there keep the
    # fifth order through the gust (against SciPy's DOP853 at 1e-13, integrated piecewise);
    # steps across the kinks fall to about second order, a one-off error of every frequency.
    w, onset, length = 2.0, 1.234, 2.5
    k, end = 2 * math.pi / length, 2 * math.pi
    air = np.r_[0, 0, 0, 0, 0, 1.0, onset, k, length]

    def force(t):
        inside = (t >= onset) & (t <= onset + length)
        return np.where(inside, 1 - np.cos(k * (t - onset)) + k * np.sin(k * (t - onset)), 0.0)

    y = [1.0, 0.0]
    for a, b in ((0, onset), (onset, onset + length), (onset + length, end)):
        y = solve_ivp(lambda t, z: [z[1], force(t) - w**2 * z[0]], (a, b), y, method="DOP853", rtol=1e-13,
                      atol=1e-13).y[:, -1]
    errors = {}
    for step_deg in (10.0, 5.0):
        opts = RadauOptions(step_deg=step_deg, corrections=20, jacobian_every=1, tol=1e-12, steps_per_call=1)
        integ = RadauIntegrator(_Oscillator(w, forced=True), 1, opts, compiled=False)
        for edges in ((onset, onset + length), ()):
            rec = integ.integrate_to(np.array([[1.0]]), np.array([[0.0]]), 0.0, end, edges,
                                     lambda q, v, t: force(t) - w**2 * q, (0, 0, 0), air, np.zeros((15, 1)),
                                     np.zeros(1))
            assert rec.tau[-1] == pytest.approx(end, abs=1e-12)
            errors[step_deg, bool(edges)] = abs(rec.q[-1, 0, 0] - y[0])
    assert math.log2(errors[10.0, True] / errors[5.0, True]) > 4.3
    assert errors[10.0, True] < 0.05 * errors[10.0, False]


def test_periodic_start_stays_on_the_periodic_orbit():
    # Started on the time-spectral orbit, the Radau march's mean and 4/rev hub loads after ten
    # revolutions equal the periodic solution's to 0.5 %, like Newmark's at 1 deg.
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.15, shaft_deg=3.0, controls_deg=(10.8, 0.85, -4.17),
                     harmonics=10)
    per = solve_periodic(case)
    res = march(case, 11, 2.0, start=periodic_start(per), inflow=per.inflow, method="radau")
    assert res.stopped is None and len(res.t) == 11 * 180 + 1
    assert_on_the_periodic_orbit(res, per, 180)


def test_a_step_that_fails_stops_the_march_and_says_when():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, harmonics=2)
    res = march(case, 1, 2.0, inflow=0.04, method="radau", radau=RadauOptions(tol=1e-30))
    assert res.stopped.startswith("Radau step 1 of 15 (t = ")
    assert "did not converge: stage residual" in res.stopped and "accepted: 1e-30" in res.stopped
    assert len(res.t) == 1  # the start, and nothing made up


def test_a_non_finite_state_stops_the_march():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, harmonics=2)
    start = (np.full((4, 5), np.nan), np.zeros((4, 5)))
    res = march(case, 1, 2.0, start=start, inflow=0.04, method="radau")
    assert res.stopped.startswith("Radau step 1 of 15 (t = ") and "non-finite state of blade 1" in res.stopped
    assert len(res.t) == 1


def test_quasi_static_inflow_is_refused():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, harmonics=2)
    with pytest.raises(ValueError, match="quasi-static inflow needs Newmark"):
        march(case, 1, 2.0, inflow=0.04, method="radau", inflow_mode="quasi_static")
