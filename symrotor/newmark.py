"""Implicit Newmark-beta and HHT-alpha steps with exact-Jacobian Newton, for any residual.

The equations are ``R(q, q', q''; t) = 0``. With step ``h`` the Newmark relations

    q_{n+1} = q_n + h q'_n + h^2 ((1/2 - beta) q''_n + beta q''_{n+1}),
    q'_{n+1} = q'_n + h ((1 - gamma) q''_n + gamma q''_{n+1}),

make ``q'`` and ``q''`` functions of ``q_{n+1}``, and Newton's method solves
``R = 0`` for it with the effective Jacobian
``dR/dq + gamma/(beta h) dR/dq' + 1/(beta h^2) dR/dq''``. The trapezoidal rule
``gamma = 1/2, beta = 1/4`` (default) is second-order accurate and unconditionally stable
for linear systems, without numerical damping. HHT-alpha (``-1/3 <= alpha <= 0``) evaluates
the residual at ``q_{n+1+alpha} = (1 + alpha) q_{n+1} - alpha q_n`` (and likewise q', t)
with ``beta = (1 - alpha)^2 / 4``, ``gamma = 1/2 - alpha``: second order with damping of the
high frequencies.

References
----------
Newmark, N. M., J. Eng. Mech. Div. ASCE 85 (1959) 67-94; Hilber, Hughes & Taylor,
Earthquake Eng. Struct. Dyn. 5 (1977) 283-292; Geradin & Rixen, Mechanical Vibrations
(2015), sec. 7.3.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .errors import ConvergenceError


@dataclass(frozen=True)
class Scheme:
    """Newmark parameters.

    Attributes
    ----------
    beta, gamma : float
    alpha : float
        HHT parameter (0 for plain Newmark).
    """

    beta: float = 0.25
    gamma: float = 0.5
    alpha: float = 0.0

    @staticmethod
    def hht(alpha: float) -> "Scheme":
        """The HHT-alpha scheme, ``-1/3 <= alpha <= 0``."""
        if not -1 / 3 <= alpha <= 0:
            raise ValueError("HHT alpha must be in [-1/3, 0]")
        return Scheme((1 - alpha) ** 2 / 4, 0.5 - alpha, alpha)


@dataclass
class StepInfo:
    """What one step took: Newton iterations and the residual norms seen."""

    iterations: int
    residuals: list


def newmark_step(fun: Callable, q: np.ndarray, v: np.ndarray, a: np.ndarray, t: float, h: float,
                 scheme: Scheme = Scheme(), tol: float = 1e-10, max_iter: int = 20) -> tuple:
    """Advance ``(q, q', q'')`` by one step ``h`` from time ``t``.

    Parameters
    ----------
    fun : callable
        ``fun(q, v, a, t) -> (R, dR/dq, dR/dv, dR/da)``; arrays may carry a leading batch
        axis (independent systems, e.g. blades), Jacobians then (batch, n, n).
    q, v, a : numpy.ndarray
        State at time ``t``.
    tol : float
        Tolerance on the residual's infinity norm.

    Returns
    -------
    q, v, a : numpy.ndarray
        State at ``t + h``.
    info : StepInfo

    Raises
    ------
    ConvergenceError
        If Newton does not reach ``tol`` or the state turns non-finite.
    """
    b, g, al = scheme.beta, scheme.gamma, scheme.alpha
    q_pred = q + h * v + h * h * (0.5 - b) * a
    v_pred = v + h * (1 - g) * a
    q_new = q_pred + h * h * b * a  # start from constant acceleration
    residuals = []
    for it in range(max_iter + 1):
        a_new = (q_new - q_pred) / (b * h * h)
        v_new = v_pred + g * h * a_new
        qa, va = (1 + al) * q_new - al * q, (1 + al) * v_new - al * v
        r, dq, dv, da = fun(qa, va, a_new, t + (1 + al) * h)
        res = float(np.max(np.abs(r)))
        residuals.append(res)
        if not np.isfinite(res):
            break
        if res < tol:
            return q_new, v_new, a_new, StepInfo(it, residuals)
        if it == max_iter:
            break
        jac = (1 + al) * (dq + g / (b * h) * dv) + da / (b * h * h)
        q_new = q_new - np.linalg.solve(jac, r[..., None])[..., 0]
    raise ConvergenceError(f"Newmark step at t = {t + h:.6g}", residuals[-1],
                           f"{len(residuals) - 1} Newton iterations")
