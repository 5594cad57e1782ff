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

import casadi as ca
import numpy as np

from .errors import iteration_failure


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
    coef = (h, b, g, al)
    q_new = q + h * v + 0.5 * h * h * a  # start from constant acceleration
    residuals = []
    for it in range(max_iter + 1):
        v_new, a_new, qa, va = newmark_relations(q_new, q, v, a, coef)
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
    raise iteration_failure(f"Newmark step at t = {t + h:.6g}", residuals, f"{len(residuals) - 1} Newton iterations")


def newmark_relations(q_new, q, v, a, coef):
    """Velocity and acceleration at ``t + h`` implied by ``q_new`` (numpy or CasADi).

    ``coef = [h, beta, gamma, alpha]``. Returns ``(v_new, a_new, q_eval, v_eval)``, the last
    two at ``t_{n+1+alpha}`` where HHT evaluates the residual.
    """
    h, b, g, al = coef[0], coef[1], coef[2], coef[3]
    q_pred = q + h * v + h * h * (0.5 - b) * a
    a_new = (q_new - q_pred) / (b * h * h)
    v_new = v + h * (1 - g) * a + g * h * a_new
    return v_new, a_new, (1 + al) * q_new - al * q, (1 + al) * v_new - al * v


def newton_update(residual: ca.Function) -> ca.Function:
    """One exact-Newton iteration of a Newmark/HHT step, as a Function.

    ``residual(q, v, a, *rest)`` is any CasADi residual (first output ``R``); the result is

    ``newmark_newton_update(q_iter, q, v, a, coef, *rest) -> (q_next, R_iter, R_next)``

    with ``coef = [h, beta, gamma, alpha]``, ``rest`` the residual's other inputs at
    ``t + (1 + alpha) h``, ``q_next = q_iter - J^-1 R(q_iter)`` and ``J`` the exact
    effective Jacobian ``dR/dq_new`` (the chain rule through the Newmark relations gives
    ``(1 + alpha) (dR/dq + gamma/(beta h) dR/dq') + dR/dq''/(beta h^2)``). ``R_next`` is the
    residual at the new iterate, so a converged step costs one call.
    """
    n = residual.size1_in(0)
    qi, q, v, a = (ca.SX.sym(k, n) for k in ("q_iter", "q", "v", "a"))
    coef = ca.SX.sym("coef", 4)
    rest = [ca.SX.sym(residual.name_in(k), residual.sparsity_in(k)) for k in range(3, residual.n_in())]

    def res(q_new):
        _, a_new, q_eval, v_eval = newmark_relations(q_new, q, v, a, coef)
        return residual.call([q_eval, v_eval, a_new, *rest])[0]

    r = res(qi)
    # CasADi solves a symbolic system by a sparse Householder QR factorisation, which is
    # backward stable without pivoting: a symbolic solve loses nothing against LAPACK here.
    q_next = qi - ca.solve(ca.jacobian(r, qi), r)
    names = ["q_iter", "q", "v", "a", "coef"] + [residual.name_in(k) for k in range(3, residual.n_in())]
    return ca.Function("newmark_newton_update", [qi, q, v, a, coef, *rest], [q_next, r, res(q_next)],
                       names, ["q_next", "R_iter", "R_next"])


def newmark_step_update(update: Callable, q: np.ndarray, v: np.ndarray, a: np.ndarray, coef: tuple,
                        tol: float = 1e-10, max_iter: int = 20) -> tuple:
    """Advance one step with an update of :func:`newton_update` (rest already bound).

    Parameters
    ----------
    update : callable
        ``update(q_iter, q, v, a) -> (q_next, R_iter, R_next)`` (numpy arrays; any batch
        layout, as long as the residuals' infinity norm is the convergence measure).
    q, v, a : numpy.ndarray
        State at ``t``.
    coef : tuple
        ``(h, beta, gamma, alpha)``.

    Returns
    -------
    q, v, a, info
        As :func:`newmark_step`.
    """
    h = coef[0]
    q_new = q + h * v + 0.5 * h * h * a  # constant acceleration
    q_next, r_new, r_next = update(q_new, q, v, a)
    residuals = [float(np.max(np.abs(r_new)))]
    while residuals[-1] >= tol and len(residuals) <= max_iter:  # NaN ends it too
        q_new = q_next
        residuals.append(float(np.max(np.abs(r_next))))
        if residuals[-1] < tol or not np.isfinite(residuals[-1]) or len(residuals) > max_iter:
            break
        q_next, _, r_next = update(q_new, q, v, a)
    if not residuals[-1] < tol:
        raise iteration_failure("Newmark step", residuals, f"{len(residuals) - 1} Newton iterations")
    v_new, a_new, _, _ = newmark_relations(q_new, q, v, a, coef)
    return q_new, v_new, a_new, StepInfo(len(residuals) - 1, residuals)
