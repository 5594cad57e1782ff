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

from . import interrupts
from .cases import swashplate_pitch
from .conventions import MAX_COORDINATE
from .codegen import cache_key, compiled_function, shared_subexpressions
from .gust import one_minus_cos

#: Radau IIA (s = 3) nodes and coefficients (Hairer & Wanner, Solving ODEs II, table 5.6).
_S6 = math.sqrt(6.0)
NODES = np.array([(4 - _S6) / 10, (4 + _S6) / 10, 1.0])
COEF = np.array([[(88 - 7 * _S6) / 360, (296 - 169 * _S6) / 1800, (-2 + 3 * _S6) / 225],
                 [(296 + 169 * _S6) / 1800, (88 + 7 * _S6) / 360, (-2 - 3 * _S6) / 225],
                 [(16 - _S6) / 36, (16 + _S6) / 36, 1 / 9]])
COEF2 = COEF @ COEF

#: Number of entries of the air parameter vector (see :func:`air_velocity`).
N_AIR = 9


def lagrange_weights(nodes: np.ndarray, x: float) -> np.ndarray:
    """Weights of the Lagrange interpolation through ``nodes`` at ``x``."""
    return np.array([np.prod([(x - nodes[m]) / (nodes[k] - nodes[m]) for m in range(len(nodes)) if m != k])
                     for k in range(len(nodes))])


#: The next step's stage accelerations from ``[a_n, A_1, A_2, A_3]`` of the last step.
EXTRAPOLATION = np.array([lagrange_weights(np.r_[0.0, NODES], 1 + c) for c in NODES])


def pitch_law(controls, psi) -> ca.SX:
    """``[theta, dtheta/dtau, d2theta/dtau2]`` of ``controls = (theta0, theta1c, theta1s)`` at ``psi``."""
    return ca.vertcat(*swashplate_pitch(controls[0], controls[1], controls[2], psi))


def air_velocity(tau, air) -> ca.SX:
    """The blade Functions' ``flight`` input at ``tau`` from the air parameter vector.

    ``air = [Vx, Vy, Vz, gx, gy, gz, tau0, k, tau_len]``: the steady air velocity at the
    hub in H over ``Omega R`` (:func:`symrotor.gust.steady_flight`), and a 1 - cos gust
    (:func:`symrotor.gust.one_minus_cos`) starting at ``tau0``, of circular rate ``k`` per
    tau and duration ``tau_len``, whose amplitude along its direction in H over ``Omega R``
    is ``g``. Returns ``[V, dV/dtau]`` (6).
    """
    shape, rate = one_minus_cos(tau - air[6], air[7], air[8])
    return ca.vertcat(air[0:3] + shape * air[3:6], rate * air[3:6])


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


def _unpack(x: ca.MX, n: int, n_p: int) -> tuple:
    """Views of the flat state: q, v, [a_n, A_1..A_3], and (tau, h, phase, controls, air, p)."""
    o = 6 * n
    return (x[:n], x[n:2 * n], ca.reshape(x[2 * n:o], n, 4),
            (x[o], x[o + 1], x[o + 2], x[o + 3:o + 6], x[o + 6:o + 6 + N_AIR], x[o + 6 + N_AIR:o + 6 + N_AIR + n_p]))


def _norm(res: ca.MX) -> ca.MX:
    """Infinity norm that stays NaN for a NaN vector (CasADi's max would drop the NaN)."""
    power = ca.sumsqr(res)
    return ca.if_else(power == power, ca.norm_inf(res), np.nan)


def _one_step(stage: ca.Function, x: ca.MX, inverse: ca.MX, options: "RadauOptions", n: int, n_p: int) -> tuple:
    """Advance the flat state by one step with a given inverse Newton matrix.

    Up to ``options.corrections`` simplified-Newton corrections, each only while the stage
    residual is above the tolerance: in generated code the test is a branch, so a
    converged step costs no more residuals.
    """
    q, v, hist, common = _unpack(x, n, n_p)
    tau, h = common[0], common[1]
    acc = ca.mtimes(hist, ca.DM(EXTRAPOLATION.T))
    res = stage(q, v, acc, *common)
    a_sym, r_sym, x_sym = ca.MX.sym("A", n, 3), ca.MX.sym("r", 3 * n), ca.MX.sym("X", x.shape[0])
    inv_sym = ca.MX.sym("inverse", 3 * n, 3 * n)
    xq, xv, _, xc = _unpack(x_sym, n, n_p)
    new = a_sym - ca.reshape(ca.mtimes(inv_sym, r_sym), n, 3)
    correct = ca.Function("radau_correction", [a_sym, r_sym, inv_sym, x_sym],
                          [ca.vertcat(ca.vec(new), stage(xq, xv, new, *xc)), 1])
    keep = ca.Function("radau_converged", [a_sym, r_sym, inv_sym, x_sym], [ca.vertcat(ca.vec(a_sym), r_sym), 0])
    count = 0
    for _ in range(options.corrections):
        out, used = ca.Function.if_else("radau_iteration", correct, keep)(_norm(res) >= options.tol, acc, res,
                                                                             inverse, x)
        acc, res = ca.reshape(out[:3 * n], n, 3), out[3 * n:]
        count += used
    vs = ca.horzcat(*[v + h * ca.mtimes(acc, ca.DM(COEF[i])) for i in range(3)])
    qs = ca.horzcat(*[q + NODES[i] * h * v + h * h * ca.mtimes(acc, ca.DM(COEF2[i])) for i in range(3)])
    x_next = ca.vertcat(qs[:, 2], vs[:, 2], ca.vec(ca.horzcat(acc[:, 2], acc)), tau + h, x[6 * n + 1:])
    return x_next, ca.vertcat(_norm(res), count, ca.vec(qs), ca.vec(vs))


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
    x0 = ca.MX.sym("X", 6 * n + 6 + N_AIR + n_p)
    q, v, hist, common = _unpack(x0, n, n_p)
    lu = ca.Linsol("radau_newton", "qr", ca.Sparsity.dense(3 * n, 3 * n))
    # The Newton matrix at the predicted middle stage (c2 = 0.64): the stage equations span
    # the step, and their Jacobian at its middle converges the corrections faster than at its start.
    tau, h = common[0], common[1]
    acc0 = ca.mtimes(hist, ca.DM(EXTRAPOLATION.T))
    mid = 1
    v_mid = v + h * ca.mtimes(acc0, ca.DM(COEF[mid]))
    q_mid = q + NODES[mid] * h * v + h * h * ca.mtimes(acc0, ca.DM(COEF2[mid]))
    inverse = lu.solve(newton(q_mid, v_mid, acc0[:, mid], tau + NODES[mid] * h, *common[1:]), ca.DM.eye(3 * n))
    x, infos = x0, []
    for _ in range(options.jacobian_every):
        x, info = _one_step(stage, x, inverse, options, n, n_p)
        infos.append(info)
    return ca.Function("radau_step", [x0], [x, ca.horzcat(*infos)], ["X"], ["X_next", "info"])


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


@dataclass
class RadauRecord:
    """What a Radau integration computed, at its step points.

    Attributes
    ----------
    tau : numpy.ndarray
        Nondimensional time of each step point (n_steps + 1).
    q, v : numpy.ndarray
        (n_steps + 1, n_blades, n) coordinates and rates per tau.
    residual : numpy.ndarray
        (n_steps, n_blades) stage residual after the corrections.
    corrections : numpy.ndarray
        (n_steps, n_blades) simplified-Newton corrections each step took.
    stopped : str or None
        Why the integration stopped early, None if it completed.
    interrupted : bool
        Whether it stopped on Ctrl-C or SIGTERM (the blocks of steps finished are kept).
    """

    tau: np.ndarray
    q: np.ndarray
    v: np.ndarray
    residual: np.ndarray
    corrections: np.ndarray
    stopped: str | None = None
    interrupted: bool = False


class RadauIntegrator:
    """The generated block of Radau steps for all blades of one blade model.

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

    def __init__(self, model, n_blades: int, options: RadauOptions = RadauOptions(), compiled: bool = True,
                 announce=None) -> None:
        self.options, self.nb, self.n = options, n_blades, model.disc.n_dof
        stage = stage_residual_function(shared_subexpressions(model.residual))
        newton = newton_matrix_function(shared_subexpressions(model.jacobians))
        step = step_function(stage, newton, options)
        block = step.mapaccum("radau_block", options.steps_per_call // options.jacobian_every).map(n_blades)
        self.info = {"library": None, "cached": False, "generate_s": 0.0, "compile_s": 0.0}
        if compiled:
            key = cache_key("radau-block", model.disc, type(model).__name__, n_blades, options.corrections,
                            options.jacobian_every, options.steps_per_call, options.tol)
            block, self.info = compiled_function(block, key, announce)
        self.block = block

    def integrate(self, q0: np.ndarray, v0: np.ndarray, a0: np.ndarray, tau0: float, n_steps: int,
                  controls, air: np.ndarray, params: np.ndarray, phases: np.ndarray,
                  progress=None, time_scale: float = 1.0, h: float | None = None,
                  count: tuple[int, int] | None = None) -> RadauRecord:
        """March every blade ``n_steps`` steps from ``tau0``.

        Parameters
        ----------
        q0, v0, a0 : numpy.ndarray
            (n_blades, n) start state and its accelerations.
        controls : sequence
            ``(theta0, theta1c, theta1s)``, rad.
        air : numpy.ndarray
            Air parameter vector (:func:`air_velocity`).
        params : numpy.ndarray
            (n_p, n_blades) blade parameters.
        phases : numpy.ndarray
            Azimuth of each blade at tau = 0 relative to blade 1, rad.
        progress : callable, optional
            ``progress(done, total)`` after every call.
        time_scale : float
            Seconds per unit tau, for the message of a step that fails.
        h : float, optional
            Step in tau; default ``options.step_deg``.
        count : tuple of int, optional
            ``(steps before, steps in all)`` of a march this integration is part of, so that
            a message names the step of the whole march; default ``(0, n_steps)``.

        Returns
        -------
        RadauRecord
            On a step that fails, or on Ctrl-C or SIGTERM (between two generated blocks of
            steps), with the steps finished before and why it stopped.
        """
        opt, nb = self.options, self.nb
        h = math.radians(opt.step_deg) if h is None else h
        per = opt.steps_per_call
        x = np.stack([np.concatenate([q0[m], v0[m], np.tile(a0[m], 4), [tau0, h, phases[m]], controls, air,
                                      params[:, m]]) for m in range(nb)], axis=1)
        before, total = count or (0, n_steps)
        out = {"q": [q0[None]], "v": [v0[None]], "residual": [], "corrections": []}
        stopped, done, interrupted = None, 0, False
        last = [m * (per // opt.jacobian_every) + per // opt.jacobian_every - 1 for m in range(nb)]
        while done < n_steps and stopped is None:
            try:
                xs, info = (np.asarray(o) for o in self.block(x))
                with interrupts.deferred():  # a block of steps is recorded whole or not at all
                    take = min(per, n_steps - done)
                    stopped = self._record(info, take, done, (before, total), (tau0, h, time_scale), out)
                    done += take
                    x = xs[:, last]
                if progress and stopped is None:
                    progress(done, n_steps)
            except (KeyboardInterrupt, Exception) as exc:  # CasADi's or NumPy's error for a signal in their code
                if not interrupts.caused(exc):
                    raise
                finished = sum(len(r) for r in out["residual"])
                stopped = (f"interrupted at t = {(tau0 + finished * h) * time_scale:.4f} s "
                           f"(after step {before + finished} of {total})")
                interrupted = True
        empty = {"residual": (0, nb), "corrections": (0, nb)}
        arrays = {k: np.concatenate(v) if v else np.zeros(empty[k]) for k, v in out.items()}
        nstep = len(arrays["residual"])
        return RadauRecord(tau=tau0 + h * np.arange(nstep + 1), stopped=stopped, interrupted=interrupted, **arrays)

    def _record(self, info: np.ndarray, take: int, first: int, numbering: tuple[int, int], clock: tuple,
                out: dict) -> str | None:
        """Append the first ``take`` steps of a block's ``info`` (its first step is this
        integration's ``first``) to ``out`` up to a step that failed, and say why it failed:
        the step of the march (``numbering = (steps before this integration, steps in all)``)
        and its time (``clock = (tau0, h, seconds per tau)``).

        The steps are checked at once (NumPy over the block) rather than one by one: the
        check runs for every 30 steps of the fastest route."""
        opt, nb, n = self.options, self.nb, self.n
        tau0, h, time_scale = clock
        info = info.reshape(info.shape[0], nb, opt.steps_per_call)[:, :, :take]  # rows, blade, step
        r, used = info[0].T, info[1].T  # (step, blade)
        stq = info[2:2 + 3 * n].reshape(n, 3, nb, take, order="F").transpose(3, 2, 0, 1)
        stv = info[2 + 3 * n:2 + 6 * n].reshape(n, 3, nb, take, order="F").transpose(3, 2, 0, 1)
        finite = np.isfinite(r) & np.all(np.isfinite(stq), axis=(2, 3))
        bounded = finite & np.all(np.abs(stq) <= MAX_COORDINATE, axis=(2, 3))
        bad = ~bounded | (r > opt.tol)
        good = int(np.argmax(bad.any(axis=1))) if bad.any() else take
        for key, value in zip(("residual", "corrections", "q", "v"), (r, used, stq[:, :, :, 2], stv[:, :, :, 2])):
            out[key].append(value[:good])
        if good == take:
            return None
        m = int(np.argmax(bad[good]))
        step = first + good + 1
        before, total = numbering
        where = f"Radau step {before + step} of {total} (t = {(tau0 + step * h) * time_scale:.4f} s)"
        if not finite[good, m]:
            return f"{where}: non-finite state of blade {m + 1}"
        if not bounded[good, m]:
            return f"{where}: diverged state of blade {m + 1} (a coordinate beyond {MAX_COORDINATE:g})"
        return (f"{where} did not converge: stage residual {r[good, m]:.3e} of blade {m + 1} after "
                f"{opt.corrections} corrections (accepted: {opt.tol:g})")


    def integrate_to(self, q0: np.ndarray, v0: np.ndarray, tau0: float, tau_end: float, breakpoints,
                     acceleration, controls, air: np.ndarray, params: np.ndarray, phases: np.ndarray,
                     progress=None, time_scale: float = 1.0) -> RadauRecord:
        """March every blade from ``tau0`` to ``tau_end`` with step points on ``breakpoints``.

        Between consecutive breakpoints (times where the forcing is not smooth: a gust's
        onset and end) the steps are equal and at most ``options.step_deg``. A step across
        a kink of the forcing would lose the method's order there (local error O(h^2) for
        a jump in the forcing's slope), a one-off error that excites every frequency; on
        the breakpoints the steps keep their order.

        Parameters
        ----------
        q0, v0 : numpy.ndarray
            (n_blades, n) start state.
        tau0, tau_end : float
            Start and end, nondimensional time.
        breakpoints : iterable of float
            Times where a step must end; those outside ``(tau0, tau_end)`` are ignored.
        acceleration : callable
            ``acceleration(q, v, tau) -> a`` (n_blades, n), the accelerations in equilibrium.
        controls, air, params, phases, progress, time_scale
            As for :meth:`integrate`.
        """
        h_max = math.radians(self.options.step_deg)
        edges = [tau0, *sorted(b for b in breakpoints if tau0 + 1e-9 < b < tau_end - 1e-9), tau_end]
        counts = [max(1, math.ceil((b - a) / h_max - 1e-9)) for a, b in zip(edges[:-1], edges[1:])]
        total, done, records = sum(counts), 0, []
        q, v = q0, v0
        for (a, b), count in zip(zip(edges[:-1], edges[1:]), counts):
            bar = (lambda k, _, base=done: progress(base + k, total)) if progress else None
            rec = self.integrate(q, v, acceleration(q, v, a), a, count, controls, air, params, phases, bar,
                                 time_scale, h=(b - a) / count, count=(done, total))
            records.append(rec)
            done += count
            if rec.stopped is not None:
                break
            q, v = rec.q[-1], rec.v[-1]
        return join_records(records)


def join_records(records: list[RadauRecord]) -> RadauRecord:
    """One record of consecutive integrations (each starts where the last ended)."""
    first = records[0]
    return RadauRecord(tau=np.concatenate([first.tau[:1]] + [r.tau[1:] for r in records]),
                       q=np.concatenate([first.q[:1]] + [r.q[1:] for r in records]),
                       v=np.concatenate([first.v[:1]] + [r.v[1:] for r in records]),
                       residual=np.concatenate([r.residual for r in records]),
                       corrections=np.concatenate([r.corrections for r in records]),
                       stopped=records[-1].stopped, interrupted=records[-1].interrupted)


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


def dense_output(record: RadauRecord, a: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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
