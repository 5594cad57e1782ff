"""Fixed-step Radau IIA march of the rotor with its step loop in generated code.

The three-stage Radau IIA collocation method (order 5, stiffly accurate, L-stable) is
applied to the blade equations in their second-order form ``R(q, q', q''; tau) = 0``: the
unknowns of a step are the stage accelerations ``A_i`` at ``tau_n + c_i h``, with

    V_i = v_n + h sum_j a_ij A_j,    Q_i = q_n + c_i h v_n + h^2 sum_j (a^2)_ij A_j,

and the step ends on the last stage (``c_3 = 1``). The stage equations are solved by
simplified Newton: the Newton matrix ``M delta_ij + h a_ij C + h^2 (a^2)_ij K`` is built
from the exact Jacobians at the predicted middle stage and shared by ``jacobian_every``
steps; the starting guess extrapolates the previous step's collocation polynomial. Each
step makes up to ``corrections`` corrections, stopping as soon as every stage residual is
below the tolerance (a branch in the generated code); a step still above it after them
stops the march, which keeps what it computed and names the step.

Why this and not a 2 deg Newmark step: the periodic and gust responses are smooth, and
Radau's fifth order gives the tip flap to about 1e-6 R with 24 deg steps: 15 steps per
revolution, each about 3.5 corrections of three stage residuals and half a Newton matrix,
a fraction of the arithmetic of 180 Newton updates of Newmark at 2 deg (docs/theory.md,
section 13). Steps end on the gust's onset and end, where the forcing's second derivative
jumps (:meth:`RadauIntegrator.integrate_to`). Uniform output samples come from a quintic
Hermite interpolation of ``q, q', q''`` between step points (:func:`dense_output`), fifth
order like the steps, so spectra still get their 2 deg samples.

The whole step loop runs as one generated Function per block of steps (``mapaccum``),
mapped over the blades and compiled once per discretisation, so there is no Python in the
loop. The inflow is held constant (quasi-static inflow needs the thrust every step: use
Newmark for it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .codegen import shared_subexpressions
from .stepblocks import (N_AIR, BlockIntegrator, BlockRecord, air_velocity, chained, corrected, nan_norm, pitch_law,
                         state_size, unpack)

#: Radau IIA (s = 3) nodes and coefficients (Hairer & Wanner, Solving ODEs II, table 5.6).
_S6 = math.sqrt(6.0)
NODES = np.array([(4 - _S6) / 10, (4 + _S6) / 10, 1.0])
COEF = np.array([[(88 - 7 * _S6) / 360, (296 - 169 * _S6) / 1800, (-2 + 3 * _S6) / 225],
                 [(296 + 169 * _S6) / 1800, (88 + 7 * _S6) / 360, (-2 - 3 * _S6) / 225],
                 [(16 - _S6) / 36, (16 + _S6) / 36, 1 / 9]])
COEF2 = COEF @ COEF


def lagrange_weights(nodes: np.ndarray, x: float) -> np.ndarray:
    """Weights of the Lagrange interpolation through ``nodes`` at ``x``."""
    return np.array([np.prod([(x - nodes[m]) / (nodes[k] - nodes[m]) for m in range(len(nodes)) if m != k])
                     for k in range(len(nodes))])


#: The next step's stage accelerations from ``[a_n, A_1, A_2, A_3]`` of the last step.
EXTRAPOLATION = np.array([lagrange_weights(np.r_[0.0, NODES], 1 + c) for c in NODES])


def stage_residual_function(residual: ca.Function) -> ca.Function:
    """``radau_stage_residual(q, v, A, tau, h, phase, controls, air, p) -> r`` (3n) of one blade."""
    n = residual.size1_in(0)
    q, v, acc = ca.SX.sym("q", n), ca.SX.sym("v", n), ca.SX.sym("A", n, 3)
    tau, h, phase = ca.SX.sym("tau"), ca.SX.sym("h"), ca.SX.sym("phase")
    controls, air, p = ca.SX.sym("controls", 3), ca.SX.sym("air", N_AIR), ca.SX.sym("p", residual.size1_in(6))
    out = []
    for i in range(3):
        vi = v + h * ca.mtimes(acc, ca.DM(COEF[i]))
        qi = q + NODES[i] * h * v + h * h * ca.mtimes(acc, ca.DM(COEF2[i]))
        t = tau + NODES[i] * h
        out.append(residual(qi, vi, acc[:, i], pitch_law(controls, t + phase), t + phase, air_velocity(t, air), p))
    return ca.Function("radau_stage_residual", [q, v, acc, tau, h, phase, controls, air, p], [ca.vertcat(*out)],
                       ["q", "v", "A", "tau", "h", "phase", "controls", "air", "p"], ["r"])


def newton_matrix_function(jacobians: ca.Function) -> ca.Function:
    """``radau_newton_matrix(q, v, a, tau, h, phase, controls, air, p) -> B`` (3n x 3n).

    ``B_ij = dR/dq'' delta_ij + h a_ij dR/dq' + h^2 (a^2)_ij dR/dq`` with the Jacobians at the
    given state and time.
    """
    n = jacobians.size1_in(0)
    q, v, a = ca.SX.sym("q", n), ca.SX.sym("v", n), ca.SX.sym("a", n)
    tau, h, phase = ca.SX.sym("tau"), ca.SX.sym("h"), ca.SX.sym("phase")
    controls, air, p = ca.SX.sym("controls", 3), ca.SX.sym("air", N_AIR), ca.SX.sym("p", jacobians.size1_in(6))
    _, dq, dv, da = jacobians(q, v, a, pitch_law(controls, tau + phase), tau + phase, air_velocity(tau, air), p)
    rows = [ca.horzcat(*[(da if i == j else 0) + h * COEF[i, j] * dv + h * h * COEF2[i, j] * dq
                         for j in range(3)]) for i in range(3)]
    return ca.Function("radau_newton_matrix", [q, v, a, tau, h, phase, controls, air, p], [ca.vertcat(*rows)],
                       ["q", "v", "a", "tau", "h", "phase", "controls", "air", "p"], ["B"])


def _one_step(stage: ca.Function, x: ca.MX, inverse: ca.MX, options: "RadauOptions", n: int, n_p: int) -> tuple:
    """Advance the flat state by one step with a given inverse Newton matrix.

    Up to ``options.corrections`` simplified-Newton corrections, each only while the stage
    residual is above the tolerance: in generated code the test is a branch, so a
    converged step costs no more residuals.
    """
    q, v, hist, common = unpack(x, n, 4, n_p)
    tau, h = common[0], common[1]
    acc = ca.mtimes(hist, ca.DM(EXTRAPOLATION.T))
    res = stage(q, v, acc, *common)

    def correction(a_sym, r_sym, inv_sym, x_sym):
        xq, xv, _, xc = unpack(x_sym, n, 4, n_p)
        new = a_sym - ca.reshape(ca.mtimes(inv_sym, r_sym), n, 3)
        return new, stage(xq, xv, new, *xc)

    acc, res, count = corrected("radau", correction, acc, res, inverse, x, options.corrections, options.tol)
    vs = ca.horzcat(*[v + h * ca.mtimes(acc, ca.DM(COEF[i])) for i in range(3)])
    qs = ca.horzcat(*[q + NODES[i] * h * v + h * h * ca.mtimes(acc, ca.DM(COEF2[i])) for i in range(3)])
    x_next = ca.vertcat(qs[:, 2], vs[:, 2], ca.vec(ca.horzcat(acc[:, 2], acc)), tau + h, x[6 * n + 1:])
    return x_next, ca.vertcat(nan_norm(res), count, ca.vec(qs), ca.vec(vs))


def step_function(stage: ca.Function, newton: ca.Function, options: "RadauOptions") -> ca.Function:
    """``jacobian_every`` Radau steps of one blade as an MX Function of a flat state (for ``mapaccum``).

    State ``X = [q, v, vec([a_n, A_1, A_2, A_3]), tau, h, phase, controls, air, p]``: the
    constants ride along so that a block of steps is one ``mapaccum``. The Newton matrix is
    built at the predicted middle stage of the first step, factorised, and used for all
    ``jacobian_every`` steps; each step makes up to ``corrections`` corrections
    (:func:`_one_step`) and reports the stage residual's infinity norm after them, the
    corrections it made, and its stage positions and velocities: ``info`` has one column
    per step.
    """
    n, n_p = stage.size1_in(0), stage.size1_in(8)
    x0 = ca.MX.sym("X", state_size(n, 4, n_p))
    q, v, hist, common = unpack(x0, n, 4, n_p)
    lu = ca.Linsol("radau_newton", "qr", ca.Sparsity.dense(3 * n, 3 * n))
    # The Newton matrix at the predicted middle stage (c2 = 0.64): the stage equations span
    # the step, and their Jacobian at its middle converges the corrections faster than at its start.
    tau, h = common[0], common[1]
    acc0 = ca.mtimes(hist, ca.DM(EXTRAPOLATION.T))
    mid = 1
    v_mid = v + h * ca.mtimes(acc0, ca.DM(COEF[mid]))
    q_mid = q + NODES[mid] * h * v + h * h * ca.mtimes(acc0, ca.DM(COEF2[mid]))
    inverse = lu.solve(newton(q_mid, v_mid, acc0[:, mid], tau + NODES[mid] * h, *common[1:]), ca.DM.eye(3 * n))
    return chained("radau_step", x0, lambda x: _one_step(stage, x, inverse, options, n, n_p), options.jacobian_every)


@dataclass(frozen=True)
class RadauOptions:
    """Settings of the Radau route.

    Attributes
    ----------
    step_deg : float
        Step, deg of azimuth.
    corrections : int
        Simplified-Newton corrections per step.
    jacobian_every : int
        Steps that share one Newton matrix.
    tol : float
        Largest stage residual (infinity norm, nondimensional) accepted after the
        corrections; a step above it stops the march. 1e-8 rather than a looser
        value because the residual a step leaves is step-to-step broadband noise in
        the hub loads, and the lightly damped airframe modes amplify it: at 1e-6
        the weak lines of the gust cabin spectra (Fig. 14) came out up to 1.8 times
        too large, at 1e-8 they agree with a 0.5 deg Newmark reference to 0.002
        decades (docs/theory.md section 13).
    steps_per_call : int
        Steps of every blade in one call of the generated code (a multiple of
        ``jacobian_every``).
    """

    step_deg: float = 24.0
    corrections: int = 8
    jacobian_every: int = 2
    tol: float = 1e-8
    steps_per_call: int = 30

    def __post_init__(self) -> None:
        if self.steps_per_call % self.jacobian_every:
            raise ValueError("steps_per_call must be a multiple of jacobian_every")


class RadauIntegrator(BlockIntegrator):
    """The generated block of Radau steps for all blades of one blade model
    (:class:`symrotor.stepblocks.BlockIntegrator` runs it).

    Parameters
    ----------
    model : blade model
        Provides ``residual`` and ``jacobians`` (:mod:`symrotor.blade`).
    n_blades : int
    options : RadauOptions
    compiled : bool
        Generate and compile C code (cached on disk by :mod:`symrotor.codegen`).
    announce : callable, optional
        Receives one-line progress messages (code generation).
    """

    label, measure, history, stages = "Radau", "stage residual", 4, 3

    def __init__(self, model, n_blades: int, options: RadauOptions = RadauOptions(), compiled: bool = True,
                 announce=None) -> None:
        self.options, self.nb, self.n = options, n_blades, model.disc.n_dof
        stage = stage_residual_function(shared_subexpressions(model.residual))
        newton = newton_matrix_function(shared_subexpressions(model.jacobians))
        # The step enters the code as an input: a new step size needs no new code.
        self.generate(step_function(stage, newton, options), "radau_block", compiled, announce, model,
                      options.corrections, options.tol)


def hermite_weights(s: float) -> np.ndarray:
    """Quintic Hermite basis at ``s`` in [0, 1] and its derivative, weights of
    ``(q0, h v0, h^2 a0, q1, h v1, h^2 a1)``: rows value, derivative (per unit ``s``)."""
    value = [1 - 10 * s**3 + 15 * s**4 - 6 * s**5, s - 6 * s**3 + 8 * s**4 - 3 * s**5,
             0.5 * (s**2 - 3 * s**3 + 3 * s**4 - s**5), 10 * s**3 - 15 * s**4 + 6 * s**5,
             -4 * s**3 + 7 * s**4 - 3 * s**5, 0.5 * (s**3 - 2 * s**4 + s**5)]
    slope = [-30 * s**2 + 60 * s**3 - 30 * s**4, 1 - 18 * s**2 + 32 * s**3 - 15 * s**4,
             0.5 * (2 * s - 9 * s**2 + 12 * s**3 - 5 * s**4), 30 * s**2 - 60 * s**3 + 30 * s**4,
             -12 * s**2 + 28 * s**3 - 15 * s**4, 0.5 * (3 * s**2 - 8 * s**3 + 5 * s**4)]
    return np.array([value, slope])


def dense_output(record: BlockRecord, a: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Coordinates and rates at the times ``tau`` (within the record's span).

    In each step the output is the quintic Hermite interpolant of the coordinates, rates
    and accelerations ``a`` (n_steps + 1, n_blades, n) at the step's two ends. The step
    points carry the method's fifth order, its stages only the third (Radau IIA's stage
    order), so this is more accurate than the collocation cubic through the stages.
    Returns ``q, v``, shapes (m, n_blades, n).
    """
    steps = record.tau
    if len(steps) < 2:  # stopped in its first step: only the start is known
        return np.repeat(record.q[:1], len(tau), axis=0), np.repeat(record.v[:1], len(tau), axis=0)
    k = np.clip(np.searchsorted(steps, tau, side="right") - 1, 0, len(steps) - 2)
    h = steps[k + 1] - steps[k]
    w = np.array([hermite_weights(s) for s in (tau - steps[k]) / h])  # (m, 2, 6)
    hh = h[:, None, None]
    ends = (record.q[k], hh * record.v[k], hh**2 * a[k], record.q[k + 1], hh * record.v[k + 1], hh**2 * a[k + 1])
    q = sum(w[:, 0, j, None, None] * e for j, e in enumerate(ends))
    v = sum(w[:, 1, j, None, None] * e for j, e in enumerate(ends)) / hh
    return q, v
