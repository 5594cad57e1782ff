"""Newmark-beta and HHT-alpha marches of the rotor with their step loop in generated code.

The same scheme as :mod:`symrotor.newmark` (the Newmark relations make ``q'`` and ``q''``
functions of ``q_{n+1}``, and ``R = 0`` is solved for it), solved by modified Newton: the
effective Jacobian ``(1 + alpha) (dR/dq + gamma/(beta h) dR/dq') + dR/dq''/(beta h^2)`` is
built from the exact Jacobians at the first step's predicted state and shared by
``jacobian_every`` steps. The predictor extrapolates the accelerations of the last steps
(a polynomial of degree ``predictor``), so that near the periodic orbit one correction per
step meets the tolerance: each step costs the predictor's residual and one residual per
correction, where the Python loop of :mod:`symrotor.march` pays a whole exact Newton update
(residual, Jacobian, solve: four times the operations) and a Python call per step. A step
corrects only while its residual is above the tolerance (a branch in the generated code);
a step still above it after ``corrections`` stops the march, which keeps what it computed
and names the step (:class:`symrotor.stepblocks.BlockIntegrator`).

The residual is evaluated at ``t_{n+1+alpha}`` with the pitch and the air velocity (steady
flight and a 1 - cos gust, :func:`symrotor.stepblocks.air_velocity`) computed inside the
generated code. The inflow is therefore held fixed: a quasi-static inflow needs the thrust
after every step, which the Python loop provides.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .codegen import shared_subexpressions
from .newmark import Scheme, newmark_relations
from .stepblocks import (N_AIR, BlockIntegrator, air_velocity, chained, corrected, nan_norm, pitch_law, state_size,
                         unpack)

#: Largest degree of the predictor's polynomial through the last accelerations.
MAX_PREDICTOR = 4
#: Steps of acceleration history in the state.
HISTORY = MAX_PREDICTOR + 1


@dataclass(frozen=True)
class NewmarkBlockOptions:
    """Settings of the generated Newmark route.

    Attributes
    ----------
    step_deg : float
        Step, deg of azimuth (the march passes its output spacing).
    corrections : int
        Modified-Newton corrections a step may make.
    jacobian_every : int
        Steps that share one effective Jacobian.
    tol : float
        Largest residual (infinity norm, nondimensional) accepted after the corrections;
        a step above it stops the march.
    steps_per_call : int
        Steps of every blade in one call of the generated code (a multiple of
        ``jacobian_every``).
    predictor : int
        Degree of the polynomial through the last accelerations that predicts the next
        (0: constant acceleration, the Python loop's start; at most :data:`MAX_PREDICTOR`).
        Each degree divides the predictor's residual by about 15 at 2 deg on the
        periodic orbit of the paper's rotor at mu = 0.15 (1.2e-4 at degree 0, 4.7e-9 at
        degree 4): one correction with an effective Jacobian up to 30 steps old (it
        divides the residual by 700 or more) then meets 1e-10.
    """

    step_deg: float = 2.0
    corrections: int = 6
    jacobian_every: int = 30
    tol: float = 1e-10
    steps_per_call: int = 90
    predictor: int = MAX_PREDICTOR

    def __post_init__(self) -> None:
        if self.steps_per_call % self.jacobian_every:
            raise ValueError("steps_per_call must be a multiple of jacobian_every")
        if self.predictor not in range(MAX_PREDICTOR + 1):
            raise ValueError(f"predictor must be an integer from 0 to {MAX_PREDICTOR}")


def extrapolation(degree: int) -> np.ndarray:
    """Weights of ``[a_n, a_{n-1}, ...]`` (HISTORY) that extrapolate ``a_{n+1}`` at equal steps
    with the polynomial of ``degree`` through the last ``degree + 1``: the ``degree + 1``-th
    difference of the sequence set to zero, ``w_i = (-1)^i C(degree + 1, i + 1)``."""
    w = np.zeros(HISTORY)
    w[:degree + 1] = [(-1) ** i * math.comb(degree + 1, i + 1) for i in range(degree + 1)]
    return w


def _inputs(tau, h, phase, controls, air, scheme: Scheme) -> tuple:
    """Pitch, azimuth and air velocity of the blade at ``t_{n+1+alpha}``."""
    t = tau + (1 + scheme.alpha) * h
    return pitch_law(controls, t + phase), t + phase, air_velocity(t, air)


def step_residual_function(residual: ca.Function, scheme: Scheme) -> ca.Function:
    """``newmark_step_residual(q_new, q, v, a, tau, h, phase, controls, air, p) -> R`` of one blade:
    the residual at ``t_{n+1+alpha}`` of the step from ``(q, v, a)`` at ``tau`` to ``q_new``."""
    n, n_p = residual.size1_in(0), residual.size1_in(6)
    q_new, q, v, a = (ca.SX.sym(k, n) for k in ("q_new", "q", "v", "a"))
    tau, h, phase = ca.SX.sym("tau"), ca.SX.sym("h"), ca.SX.sym("phase")
    controls, air, p = ca.SX.sym("controls", 3), ca.SX.sym("air", N_AIR), ca.SX.sym("p", n_p)
    _, a_new, q_eval, v_eval = newmark_relations(q_new, q, v, a, (h, scheme.beta, scheme.gamma, scheme.alpha))
    r = residual(q_eval, v_eval, a_new, *_inputs(tau, h, phase, controls, air, scheme), p)
    return ca.Function("newmark_step_residual", [q_new, q, v, a, tau, h, phase, controls, air, p], [r],
                       ["q_new", "q", "v", "a", "tau", "h", "phase", "controls", "air", "p"], ["R"])


def effective_jacobian_function(jacobians: ca.Function, scheme: Scheme) -> ca.Function:
    """``newmark_effective_jacobian(q_new, q, v, a, tau, h, phase, controls, air, p) -> J`` (n x n):
    ``dR/dq_new`` through the Newmark relations, from the blade's exact Jacobians."""
    n, n_p = jacobians.size1_in(0), jacobians.size1_in(6)
    q_new, q, v, a = (ca.SX.sym(k, n) for k in ("q_new", "q", "v", "a"))
    tau, h, phase = ca.SX.sym("tau"), ca.SX.sym("h"), ca.SX.sym("phase")
    controls, air, p = ca.SX.sym("controls", 3), ca.SX.sym("air", N_AIR), ca.SX.sym("p", n_p)
    b, g, al = scheme.beta, scheme.gamma, scheme.alpha
    _, a_new, q_eval, v_eval = newmark_relations(q_new, q, v, a, (h, b, g, al))
    _, dq, dv, da = jacobians(q_eval, v_eval, a_new, *_inputs(tau, h, phase, controls, air, scheme), p)
    jac = (1 + al) * (dq + g / (b * h) * dv) + da / (b * h * h)
    return ca.Function("newmark_effective_jacobian", [q_new, q, v, a, tau, h, phase, controls, air, p], [jac],
                       ["q_new", "q", "v", "a", "tau", "h", "phase", "controls", "air", "p"], ["J"])


def _predicted(x: ca.MX, n: int, n_p: int, scheme: Scheme, degree: int) -> ca.MX:
    """``q_{n+1}`` of the flat state's step with the extrapolated acceleration."""
    q, v, hist, common = unpack(x, n, HISTORY, n_p)
    h, b = common[1], scheme.beta
    a_next = ca.mtimes(hist, ca.DM(extrapolation(degree)))
    return q + h * v + h * h * ((0.5 - b) * hist[:, 0] + b * a_next)


def _one_step(residual: ca.Function, x: ca.MX, inverse: ca.MX, options: NewmarkBlockOptions, scheme: Scheme,
              n: int, n_p: int) -> tuple:
    """Advance the flat state by one step with a given inverse effective Jacobian."""
    q, v, hist, common = unpack(x, n, HISTORY, n_p)
    q_new = _predicted(x, n, n_p, scheme, options.predictor)
    res = residual(q_new, q, v, hist[:, 0], *common)

    def correction(u, r, inv, xs):
        xq, xv, xh, xc = unpack(xs, n, HISTORY, n_p)
        new = u - ca.mtimes(inv, r)
        return new, residual(new, xq, xv, xh[:, 0], *xc)

    q_new, res, count = corrected("newmark", correction, q_new, res, inverse, x, options.corrections, options.tol)
    v_new, a_new, _, _ = newmark_relations(q_new, q, v, hist[:, 0], (common[1], scheme.beta, scheme.gamma,
                                                                         scheme.alpha))
    x_next = ca.vertcat(q_new, v_new, a_new, ca.vec(hist[:, :-1]), common[0] + common[1], x[(2 + HISTORY) * n + 1:])
    return x_next, ca.vertcat(nan_norm(res), count, q_new, v_new)


def step_function(residual: ca.Function, matrix: ca.Function, options: NewmarkBlockOptions,
                  scheme: Scheme) -> ca.Function:
    """``jacobian_every`` Newmark steps of one blade as an MX Function of a flat state (for ``mapaccum``).

    State ``X = [q, v, a_n, ..., a_{n-4}, tau, h, phase, controls, air, p]``
    (:func:`symrotor.stepblocks.unpack`); the effective Jacobian is built at the first
    step's predicted state, factorised and used for all ``jacobian_every`` steps; ``info``
    has one column per step: residual after the corrections, corrections, ``q`` and ``v``
    at the step's end.
    """
    n, n_p = residual.size1_in(0), residual.size1_in(9)
    x0 = ca.MX.sym("X", state_size(n, HISTORY, n_p))
    q, v, hist, common = unpack(x0, n, HISTORY, n_p)
    lu = ca.Linsol("newmark_effective", "qr", ca.Sparsity.dense(n, n))
    jac = matrix(_predicted(x0, n, n_p, scheme, options.predictor), q, v, hist[:, 0], *common)
    inverse = lu.solve(jac, ca.DM.eye(n))
    return chained("newmark_block_step", x0, lambda x: _one_step(residual, x, inverse, options, scheme, n, n_p),
                   options.jacobian_every)


class NewmarkIntegrator(BlockIntegrator):
    """The generated block of Newmark (or HHT) steps for all blades of one blade model
    (:class:`symrotor.stepblocks.BlockIntegrator` runs it).

    Parameters
    ----------
    model : blade model
        Provides ``residual`` and ``jacobians`` (:mod:`symrotor.blade`).
    n_blades : int
    scheme : Scheme
        Newmark or HHT parameters (they are constants of the generated code).
    options : NewmarkBlockOptions
    compiled : bool
        Generate and compile C code (cached on disk by :mod:`symrotor.codegen`).
    announce : callable, optional
        Receives one-line progress messages (code generation).
    """

    label, measure, history, stages = "Newmark", "residual", HISTORY, 1

    def __init__(self, model, n_blades: int, scheme: Scheme = Scheme(),
                 options: NewmarkBlockOptions = NewmarkBlockOptions(), compiled: bool = True, announce=None) -> None:
        self.options, self.nb, self.n = options, n_blades, model.disc.n_dof
        residual = step_residual_function(shared_subexpressions(model.residual), scheme)
        matrix = effective_jacobian_function(shared_subexpressions(model.jacobians), scheme)
        # The step enters the code as an input: a new step size needs no new code.
        self.generate(step_function(residual, matrix, options, scheme), "newmark_block", compiled, announce, model,
                      scheme, options.corrections, options.tol, options.predictor)

