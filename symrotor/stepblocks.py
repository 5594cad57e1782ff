"""Step loops in generated code: what the Radau and the generated Newmark routes share.

A route of this kind generates one Function that advances the flat state of one blade by
``jacobian_every`` steps with one Newton matrix, repeats it ``steps_per_call /
jacobian_every`` times (``mapaccum``) and maps that over the blades; one call of it is a
block of ``steps_per_call`` steps of every blade, with no Python between steps. The flat
state carries everything a step needs, the constants riding along:

    X = [q, v, accelerations (``history`` columns), tau, h, phase, controls, air, p]

and each step reports ``[r, corrections, vec(Q), vec(V)]``: the residual's infinity norm
after its corrections, the corrections it made, and the positions and rates at its
``stages`` points, the last of them the step's end. :class:`BlockIntegrator` is the Python
side: it packs the start, calls the blocks, checks every step of a block at once, and stops
at a step that failed, keeping the steps before it and naming the step and its time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from . import interrupts
from .cases import swashplate_pitch
from .codegen import cache_key, compiled_function
from .conventions import MAX_COORDINATE
from .gust import one_minus_cos

#: Number of entries of the air parameter vector (see :func:`air_velocity`).
N_AIR = 9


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


def nan_norm(res: ca.MX) -> ca.MX:
    """Infinity norm that stays NaN for a NaN vector (CasADi's max would drop the NaN)."""
    power = ca.sumsqr(res)
    return ca.if_else(power == power, ca.norm_inf(res), np.nan)


def corrected(name: str, correction, unknown: ca.MX, res: ca.MX, inverse: ca.MX, x: ca.MX, corrections: int,
              tol: float) -> tuple[ca.MX, ca.MX, ca.MX]:
    """Up to ``corrections`` Newton corrections ``(unknown, res) = correction(unknown, res,
    inverse, x)``, each only while ``nan_norm(res) >= tol``.

    The test is a branch in the generated code (``Function.if_else``), so a converged step
    costs no more residuals. Returns the unknown, its residual and the corrections made.
    """
    u, r = ca.MX.sym("unknown", *unknown.shape), ca.MX.sym("r", res.shape[0])
    inv, xs = ca.MX.sym("inverse", *inverse.shape), ca.MX.sym("X", x.shape[0])
    new_u, new_r = correction(u, r, inv, xs)
    correct = ca.Function(f"{name}_correction", [u, r, inv, xs], [ca.vertcat(ca.vec(new_u), new_r), 1])
    keep = ca.Function(f"{name}_converged", [u, r, inv, xs], [ca.vertcat(ca.vec(u), r), 0])
    branch = ca.Function.if_else(f"{name}_iteration", correct, keep)
    count, size = 0, unknown.numel()
    for _ in range(corrections):
        out, used = branch(nan_norm(res) >= tol, unknown, res, inverse, x)
        unknown, res = ca.reshape(out[:size], *unknown.shape), out[size:]
        count += used
    return unknown, res, count


def chained(name: str, x0: ca.MX, advance, count: int) -> ca.Function:
    """``name(X) -> (X_next, info)``: ``count`` steps ``x, info = advance(x)`` from ``x0``,
    one ``info`` column per step (the Function a block accumulates)."""
    x, infos = x0, []
    for _ in range(count):
        x, info = advance(x)
        infos.append(info)
    return ca.Function(name, [x0], [x, ca.horzcat(*infos)], ["X"], ["X_next", "info"])


def unpack(x: ca.MX, n: int, history: int, n_p: int) -> tuple:
    """Views of the flat state: q, v, the (n, history) accelerations, and
    ``(tau, h, phase, controls, air, p)``."""
    o = (2 + history) * n
    return (x[:n], x[n:2 * n], ca.reshape(x[2 * n:o], n, history),
            (x[o], x[o + 1], x[o + 2], x[o + 3:o + 6], x[o + 6:o + 6 + N_AIR], x[o + 6 + N_AIR:o + 6 + N_AIR + n_p]))


def state_size(n: int, history: int, n_p: int) -> int:
    """Length of the flat state of :func:`unpack`."""
    return (2 + history) * n + 6 + N_AIR + n_p


@dataclass
class BlockRecord:
    """What an integration of generated blocks of steps computed, at its step points.

    Attributes
    ----------
    tau : numpy.ndarray
        Nondimensional time of each step point (n_steps + 1).
    q, v : numpy.ndarray
        (n_steps + 1, n_blades, n) coordinates and rates per tau.
    residual : numpy.ndarray
        (n_steps, n_blades) residual after the corrections.
    corrections : numpy.ndarray
        (n_steps, n_blades) Newton corrections each step took.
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


class BlockIntegrator:
    """The Python side of a generated block of steps for all blades (see the module docstring).

    A route sets ``self.block`` (the generated Function), ``self.options`` (with
    ``step_deg``, ``corrections``, ``jacobian_every``, ``tol`` and ``steps_per_call``),
    ``self.nb``, ``self.n`` and ``self.info``; ``label`` names its steps in messages,
    ``measure`` what its convergence test measures, ``history`` the number of acceleration
    columns of its state and ``stages`` the number of points a step reports.
    """

    label = "step"
    measure = "residual"
    history = 1
    stages = 1

    def generate(self, step: ca.Function, name: str, compiled: bool, announce, model, *key) -> None:
        """Set ``self.block``: ``step`` (``jacobian_every`` steps of one blade) accumulated over a
        block and mapped over the blades, compiled once per model structure, blade count and
        the settings ``key`` that shape the code, when ``compiled``
        (:func:`symrotor.codegen.compiled_function`)."""
        opt = self.options
        block = step.mapaccum(name, opt.steps_per_call // opt.jacobian_every).map(self.nb)
        self.info = {"library": None, "cached": False, "generate_s": 0.0, "compile_s": 0.0}
        if compiled:
            key = cache_key(name, model.disc, type(model).__name__, self.nb, opt.steps_per_call, opt.jacobian_every, *key)
            block, self.info = compiled_function(block, key, announce)
        self.block = block

    def integrate(self, q0: np.ndarray, v0: np.ndarray, a0: np.ndarray, tau0: float, n_steps: int,
                  controls, air: np.ndarray, params: np.ndarray, phases: np.ndarray,
                  progress=None, time_scale: float = 1.0, h: float | None = None,
                  count: tuple[int, int] | None = None) -> BlockRecord:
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
        BlockRecord
            On a step that fails, or on Ctrl-C or SIGTERM (between two generated blocks of
            steps), with the steps finished before and why it stopped.
        """
        opt, nb = self.options, self.nb
        h = math.radians(opt.step_deg) if h is None else h
        per = opt.steps_per_call
        x = np.stack([np.concatenate([q0[m], v0[m], np.tile(a0[m], self.history), [tau0, h, phases[m]], controls,
                                      air, params[:, m]]) for m in range(nb)], axis=1)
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
        return BlockRecord(tau=tau0 + h * np.arange(nstep + 1), stopped=stopped, interrupted=interrupted, **arrays)

    def _record(self, info: np.ndarray, take: int, first: int, numbering: tuple[int, int], clock: tuple,
                out: dict) -> str | None:
        """Append the first ``take`` steps of a block's ``info`` (its first step is this
        integration's ``first``) to ``out`` up to a step that failed, and say why it failed:
        the step of the march (``numbering = (steps before this integration, steps in all)``)
        and its time (``clock = (tau0, h, seconds per tau)``).

        The steps are checked at once (NumPy over the block) rather than one by one: the
        check runs for every block of the fastest route."""
        opt, nb, n, k = self.options, self.nb, self.n, self.stages
        tau0, h, time_scale = clock
        info = info.reshape(info.shape[0], nb, opt.steps_per_call)[:, :, :take]  # rows, blade, step
        r, used = info[0].T, info[1].T  # (step, blade)
        stq = info[2:2 + k * n].reshape(n, k, nb, take, order="F").transpose(3, 2, 0, 1)
        stv = info[2 + k * n:2 + 2 * k * n].reshape(n, k, nb, take, order="F").transpose(3, 2, 0, 1)
        finite = np.isfinite(r) & np.all(np.isfinite(stq), axis=(2, 3))
        bounded = finite & np.all(np.abs(stq) <= MAX_COORDINATE, axis=(2, 3))
        bad = ~bounded | (r > opt.tol)
        good = int(np.argmax(bad.any(axis=1))) if bad.any() else take
        for key, value in zip(("residual", "corrections", "q", "v"), (r, used, stq[:, :, :, -1], stv[:, :, :, -1])):
            out[key].append(value[:good])
        if good == take:
            return None
        m = int(np.argmax(bad[good]))
        step = first + good + 1
        before, total = numbering
        where = f"{self.label} step {before + step} of {total} (t = {(tau0 + step * h) * time_scale:.4f} s)"
        if not finite[good, m]:
            return f"{where}: non-finite state of blade {m + 1}"
        if not bounded[good, m]:
            return f"{where}: diverged state of blade {m + 1} (a coordinate beyond {MAX_COORDINATE:g})"
        return (f"{where} did not converge: {self.measure} {r[good, m]:.3e} of blade {m + 1} after "
                f"{opt.corrections} corrections (accepted: {opt.tol:g})")

    def integrate_to(self, q0: np.ndarray, v0: np.ndarray, tau0: float, tau_end: float, breakpoints,
                     acceleration, controls, air: np.ndarray, params: np.ndarray, phases: np.ndarray,
                     progress=None, time_scale: float = 1.0) -> BlockRecord:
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


def join_records(records: list[BlockRecord]) -> BlockRecord:
    """One record of consecutive integrations (each starts where the last ended)."""
    first = records[0]
    return BlockRecord(tau=np.concatenate([first.tau[:1]] + [r.tau[1:] for r in records]),
                       q=np.concatenate([first.q[:1]] + [r.q[1:] for r in records]),
                       v=np.concatenate([first.v[:1]] + [r.v[1:] for r in records]),
                       residual=np.concatenate([r.residual for r in records]),
                       corrections=np.concatenate([r.corrections for r in records]),
                       stopped=records[-1].stopped, interrupted=records[-1].interrupted)
