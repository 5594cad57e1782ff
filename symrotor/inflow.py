"""Uniform inflow from momentum theory (Glauert), and every solve of it, written once.

With the shaft tilted ``alpha_s`` nose down (positive) in forward flight at advance ratio
``mu``, the inflow ratio through the disc (positive down through it, over ``Omega R``) is

``lambda = mu tan(alpha_s) + C_T / (2 sqrt(mu^2 + lambda^2))``,

with ``C_T = T / (rho pi R^2 (Omega R)^2)`` (:meth:`symrotor.rotordata.RotorData.thrust_coefficient`).

Vocabulary shared by the solvers:

* :func:`momentum_residual` -- zero on the law (floats or CasADi expressions);
* :func:`inflow_equation` -- zero on a case's inflow model, ``"momentum"`` or ``"fixed"``
  (what the trim constrains);
* :func:`solve_momentum` -- the inflow of a thrust that itself depends on the inflow (the
  periodic response: a secant iteration, each evaluation a rotor solve);
* :func:`momentum_inflow` -- the inflow of a given thrust (the quasi-static inflow of a
  march: Newton's method on the law, which converges in hover too).
"""

from __future__ import annotations

import math
from typing import Callable

from .errors import iteration_failure

#: Inflow models of a case: momentum theory, or a fixed total inflow ratio.
INFLOW_MODELS = ("momentum", "fixed")

#: Newton iterations allowed for the quasi-static inflow of a march, and the momentum
#: residual (inflow-ratio units) they must reach. The fixed-point iteration
#: ``lambda <- lambda - g(lambda)`` contracts the error only by
#: ``C_T lambda / (2 (mu^2 + lambda^2)^1.5)``, which is 1 in hover (it never converges
#: there); Newton's method converges quadratically from any positive start, in a few steps.
QUASI_STATIC_ITERATIONS = 30
QUASI_STATIC_TOL = 1e-10


def momentum_residual(lam, mu, shaft_angle: float, ct):
    """``lambda - mu tan(alpha_s) - C_T / (2 sqrt(mu^2 + lambda^2))``: zero on the momentum law.

    ``lam``, ``mu`` and ``ct`` may be floats or CasADi expressions; ``shaft_angle`` is in
    rad, nose down positive.
    """
    return lam - mu * math.tan(shaft_angle) - ct / (2 * (mu**2 + lam**2) ** 0.5)


def inflow_equation(lam, mu, shaft_angle: float, ct, model: str, fixed_inflow: float | None = None):
    """Zero on the inflow model: the momentum law, or ``lambda = fixed_inflow`` (floats or CasADi)."""
    if model == "fixed":
        return lam - fixed_inflow
    return momentum_residual(lam, mu, shaft_angle, ct)


def hover_estimate(mu: float, shaft_angle: float, sigma_a: float, theta0: float) -> float:
    """A starting inflow: the shaft's share plus the hover value of a rigid blade at ``theta0``.

    ``sigma_a`` is the solidity times the lift slope; ``C_T ~ sigma a theta0 / 12`` (kept
    above 1e-4 so that the root stays positive), ``lambda_i = sqrt(C_T / 2)``.
    """
    return mu * math.tan(shaft_angle) + math.sqrt(max(sigma_a / 4 * theta0 / 3, 1e-4) / 2)


def solve_momentum(thrust: Callable[[float], tuple], mu: float, shaft_angle: float, lam0: float,
                   tol: float = 1e-10, max_iter: int = 30, announce: Callable[[str], None] | None = None) -> tuple:
    """The inflow on the momentum law when the thrust depends on the inflow (secant iteration).

    Parameters
    ----------
    thrust : callable
        ``thrust(lam) -> (C_T, result)``: the thrust coefficient at inflow ``lam`` and
        whatever else the evaluation produced.
    mu, shaft_angle : float
        Advance ratio and shaft angle (rad, nose down).
    lam0 : float
        Starting inflow; the first step is a fixed-point step, then secant steps.
    tol : float
        Tolerance on the momentum residual.
    announce : callable, optional
        Receives a line per iteration.

    Returns
    -------
    lam, ct, result
        The inflow, its C_T and the evaluation's ``result`` there.

    Raises
    ------
    ConvergenceError
        With the last momentum residual.
    """
    lams, gs = [], []
    lam = lam0
    for it in range(max_iter):
        if announce:
            announce(f"inflow iteration {it + 1}: lambda = {lam:.6f}")
        ct, result = thrust(lam)
        g = momentum_residual(lam, mu, shaft_angle, ct)
        if abs(g) < tol:
            return lam, ct, result
        lams.append(lam)
        gs.append(g)
        if not math.isfinite(g):
            break
        if len(lams) == 1:
            lam = lam - g  # fixed-point step, then secant
        else:
            slope = (gs[-1] - gs[-2]) / (lams[-1] - lams[-2])
            lam = lams[-1] - gs[-1] / slope if slope != 0 else lams[-1] - gs[-1]
    raise iteration_failure("uniform inflow (momentum theory)", [abs(g) for g in gs], f"{max_iter} secant iterations")


def momentum_slope(lam: float, mu: float, ct: float) -> float:
    """``d/dlambda`` of :func:`momentum_residual`: ``1 + C_T lambda / (2 (mu^2 + lambda^2)^1.5)``."""
    return 1.0 + ct * lam / (2.0 * (mu**2 + lam**2) ** 1.5)


def momentum_inflow(ct: float, mu: float, shaft_angle: float, lam0: float, max_iter: int = QUASI_STATIC_ITERATIONS,
                    tol: float = QUASI_STATIC_TOL) -> float:
    """The inflow of a given thrust coefficient: Newton's method on the momentum law from ``lam0``.

    ``g(lambda) = lambda - mu tan(alpha_s) - C_T / (2 sqrt(mu^2 + lambda^2))`` with
    ``g' = 1 + C_T lambda / (2 (mu^2 + lambda^2)^{3/2})`` (:func:`momentum_slope`); in hover
    the root is ``sqrt(C_T / 2)``. In hover a start on the wrong side of zero (where ``g``
    is singular) is moved to the hover root's side; without thrust the root is
    ``mu tan(alpha_s)``.

    Raises
    ------
    ConvergenceError
        If the residual is not below ``tol`` after ``max_iter`` iterations, with the residual.
    """
    if ct == 0:
        return mu * math.tan(shaft_angle)
    lam = lam0 if (mu != 0 or lam0 * ct > 0) else math.copysign(math.sqrt(abs(ct) / 2), ct)
    residuals = []
    for _ in range(max_iter + 1):
        g = momentum_residual(lam, mu, shaft_angle, ct)
        residuals.append(abs(g))
        if not abs(g) >= tol:  # converged (or NaN, reported below)
            break
        lam -= g / momentum_slope(lam, mu, ct)
    if not residuals[-1] < tol:
        raise iteration_failure(f"quasi-static inflow at C_T = {ct:.4g}", residuals,
                                f"{len(residuals) - 1} Newton iterations")
    return lam
