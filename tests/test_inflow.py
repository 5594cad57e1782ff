"""Momentum inflow: the closed forms of hover and of the edgewise limit."""

import math

import casadi as ca
import pytest

from symrotor.inflow import momentum_residual


def test_hover_inflow_is_the_square_root_of_half_the_thrust_coefficient():
    ct = 0.006
    assert momentum_residual(math.sqrt(ct / 2), 0.0, 0.0, ct) == pytest.approx(0.0, abs=1e-15)
    assert momentum_residual(1.1 * math.sqrt(ct / 2), 0.0, 0.0, ct) > 0


def test_edgewise_flight_tends_to_glauerts_high_speed_limit():
    # mu >> lambda: lambda = mu tan(alpha_s) + C_T / (2 mu); the law's residual there is the
    # next term of sqrt(mu^2 + lambda^2) = mu (1 + lambda^2 / (2 mu^2) + ...).
    ct, mu, alpha = 0.006, 0.4, math.radians(3.0)
    lam = mu * math.tan(alpha) + ct / (2 * mu)
    next_term = ct / (2 * mu) * lam**2 / (2 * mu**2)
    assert momentum_residual(lam, mu, alpha, ct) == pytest.approx(next_term, rel=0.01)


def test_symbolic_and_numeric_agree():
    lam, mu = ca.SX.sym("lam"), ca.SX.sym("mu")
    fun = ca.Function("g", [lam, mu], [momentum_residual(lam, mu, 0.05, 0.007)])
    assert float(fun(0.04, 0.15)) == pytest.approx(momentum_residual(0.04, 0.15, 0.05, 0.007), rel=1e-15)
