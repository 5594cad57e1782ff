"""Time marching of the whole rotor: sudden start or trimmed start, gusts, hub-load histories.

Every blade carries its own state; one mapped, generated Function serves all blades in
each Newton iteration: residual, exact effective Jacobian, linear solve and the residual at
the new iterate (:func:`symrotor.newmark.newton_update`), so a converged step is one call.
The schemes:

* ``implicit`` (default): Newmark or HHT on the full nonlinear residual with the exact
  effective Jacobian;
* ``paper``: the paper's scheme, Newmark on a constant linear part ``M, C, K`` (the
  linearisation about the undeflected blade at the mean collective) with the remaining
  nonlinear and time-varying terms evaluated explicitly at the last state: one linear
  solve per step, no iteration;
* ``implicit_block``: the same Newmark or HHT scheme with its step loop in generated code
  (:mod:`symrotor.newmark_block`): modified Newton with the effective Jacobian shared by a
  block of steps and a predictor from the last accelerations; fixed inflow only;
* ``radau``: Radau IIA of order 5 (:mod:`symrotor.radau`) with its step loop in generated
  code, steps of at most ``step_deg`` that end on a gust's onset and end, output at uniform
  azimuths by quintic Hermite interpolation: the fast route, for a fixed inflow.

The inflow is held at its starting value, or follows the momentum law quasi-statically
(``inflow_mode="quasi_static"``: after each step, lambda solves the momentum equation for
the instantaneous thrust, :func:`symrotor.inflow.momentum_inflow`; if it does not converge
the march stops there, as on a failed step). Gusts enter the air velocity at the hub with
their rate. Where a march starts (rest, periodic or trimmed state) is
:mod:`symrotor.simulation`.
Root loads (force summation) and hub loads are evaluated after the march, in one mapped
call per blade.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import cached_property
from typing import Callable

import numpy as np

from . import interrupts
from .models import build_blade_model
from .cases import Case
from .codegen import cache_key, compile_default, compiled_function, shared_subexpressions
from .conventions import MAX_COORDINATE
from .errors import ConvergenceError, InputError
from .gust import gust_components, hub_air_velocity, steady_flight
from .harmonics import interpolate
from .hubloads import fixed_frame, paper_components
from .inflow import momentum_inflow
from .newmark import Scheme, newmark_step_update, newton_update
from .newmark_block import NewmarkBlockOptions, NewmarkIntegrator
from .radau import RadauIntegrator, RadauOptions, dense_output

#: The integrators of :func:`march`.
METHODS = ("implicit", "implicit_block", "paper", "radau")
#: The integrators that hold the inflow fixed (their step loop is generated code).
FIXED_INFLOW_METHODS = ("implicit_block", "radau")
#: The inflow during a march: held at its start value, or quasi-static momentum theory.
INFLOW_MODES = ("fixed", "quasi_static")


def check_march_case(case: Case) -> None:
    """Refuse a case a march cannot run: a gust in hover, which moves with the air and never
    reaches the rotor (its duration, length over flight speed, is infinite).

    Raises
    ------
    InputError
        Naming the case file's ``gust`` table.
    """
    if case.gust is not None and case.flight_speed == 0:
        raise InputError(case.source, "gust", "a gust moves with the air and never reaches a hovering rotor "
                                              "(flight.mu = 0); give mu > 0 or remove the gust")


@dataclass(frozen=True)
class MarchResult:
    """Time histories of a march.

    Attributes
    ----------
    t : numpy.ndarray
        Time, s (0 at the start of the march).
    psi : numpy.ndarray
        Azimuth of blade 1, rad.
    q, v, a : numpy.ndarray
        (n_steps + 1, n_blades, n) generalised coordinates and their rates per tau; the
        accelerations of an HHT or paper-scheme march are those in equilibrium at each time.
    inflow : numpy.ndarray
        lambda at each time.
    force, moment : numpy.ndarray
        Root loads of each blade on the hub, rotating frame, N and N m, (n_steps+1, n_blades, 3).
    hub : dict
        Hub loads T, H, Y (N), Mx, My, Q (N m) at each time.
    newton_iterations : numpy.ndarray
        Iterations of each step.
    wall_time : float
        s, the march alone.
    stopped : str or None
        Why the march stopped early (the message of the failure, or ``"interrupted at t =
        ..."``), None if it completed.
    interrupted : bool
        Whether it stopped on Ctrl-C or SIGTERM (it keeps the steps finished before).
    """

    t: np.ndarray
    psi: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    inflow: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    hub: dict
    newton_iterations: np.ndarray
    wall_time: float
    stopped: str | None
    interrupted: bool = False


class RotorMarch:
    """The march of one case: blade models, parameters and the air velocity in time.

    Parameters
    ----------
    case : Case
    inflow : float
        Starting (and, with ``inflow_mode="fixed"``, constant) inflow ratio.
    inflow_mode : str
        ``"fixed"`` or ``"quasi_static"``.
    gust_time_offset : float
        Time of the march start on the gust's clock, s (the paper's gust arrives 100 s after
        the sudden start; a march from the trimmed state may start shortly before it).
    """

    def __init__(self, case: Case, inflow: float, inflow_mode: str = "fixed", gust_time_offset: float = 0.0,
                 compiled: bool | None = None, announce=None) -> None:
        self.case, self.rotor = case, case.rotor
        self.model = build_blade_model(case.rotor.discretisation)
        self.nb, self.n = case.rotor.n_blades, self.model.disc.n_dof
        self.p = np.stack([case.rotor.parameters(i).vector() for i in range(self.nb)], axis=1)
        self.phase = 2 * np.pi * np.arange(self.nb) / self.nb
        self.compiled = compile_default() if compiled is None else compiled
        self.announce, self.codegen = announce, {}
        self.lam = inflow
        self.inflow_mode = inflow_mode
        self.offset = gust_time_offset

    def radau(self, options: RadauOptions) -> RadauIntegrator:
        """The Radau integrator of this rotor's blade model (generated once per process and options)."""
        return _integrator(RadauIntegrator, self.model, self.nb, options, self.compiled, self.announce)

    def newmark_block(self, scheme: Scheme, options: NewmarkBlockOptions) -> NewmarkIntegrator:
        """The generated Newmark integrator of this rotor's blade model (once per process and settings)."""
        return _integrator(NewmarkIntegrator, self.model, self.nb, (scheme, options), self.compiled, self.announce)

    def radau_air(self) -> np.ndarray:
        """The air parameter vector of :func:`symrotor.stepblocks.air_velocity` (the generated
        step loops): steady flight and the gust."""
        case, rotor = self.case, self.rotor
        steady = np.array(steady_flight(case.mu, self.lam)[:3])
        if case.gust is None:
            return np.r_[steady, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0]
        unit, _ = gust_components(case.gust, case.gust.amplitude, 0.0)
        direction = hub_air_velocity(0.0, 0.0, case.shaft_angle, unit, np.zeros(2), rotor.omega, rotor.radius)[:3]
        speed = case.flight_speed
        k = 2 * np.pi * speed / case.gust.length / rotor.omega
        return np.r_[steady, direction, (case.gust.onset - self.offset) * rotor.omega, k,
                     case.gust.duration(speed) * rotor.omega]

    def _batched(self, fun, label: str):
        """``fun`` for all blades at once, subexpressions shared (compiled per blade when asked), mapped."""
        if self.compiled:
            key = cache_key(label, type(self.model).__name__, self.rotor.discretisation)
            fun, self.codegen[label] = compiled_function(fun, key, self.announce, shared_subexpressions)
        else:
            fun = shared_subexpressions(fun)
        return fun.map(self.nb)

    @cached_property
    def update(self):
        """The mapped one-call Newton update of a Newmark step (:func:`symrotor.newmark.newton_update`)."""
        return self._batched(newton_update(self.model.residual), "update")

    @cached_property
    def residual(self):
        """The mapped blade residual (the paper's explicit scheme)."""
        return self._batched(self.model.residual, "residual")

    @cached_property
    def residual_mass(self):
        """The mapped residual and mass matrix (accelerations from a state)."""
        return self.fast("residual_mass").map(self.nb)

    @cached_property
    def loads(self):
        """The mapped root loads of all blades at one time (the quasi-static inflow's thrust)."""
        return self.fast("root_loads").map(self.nb)

    def fast(self, name: str):
        """A blade Function on the fast path (:meth:`symrotor.blade_functions.BladeFunctions.fast`)."""
        return self.model.fast((name,), self.compiled, self.announce)[name]

    @cached_property
    def jac(self):
        """The mapped blade Jacobians ``(R, dR/dq, dR/dqd, dR/dqdd)`` (for checks and other solvers)."""
        return self._batched(self.model.jacobians, "jacobians")

    def flight(self, t: float, lam: float | None = None) -> np.ndarray:
        """The air-velocity input at time ``t`` (s), same for every blade, at inflow ``lam``
        (default the march's present inflow)."""
        case, rotor = self.case, self.rotor
        vg, rate = (0.0, 0.0)
        if case.gust is not None:
            vg, rate = case.gust.velocity(t + self.offset, case.flight_speed)
        g, gr = gust_components(case.gust, float(vg), float(rate))
        lam = self.lam if lam is None else lam
        return hub_air_velocity(case.mu, lam, case.shaft_angle, g, gr, rotor.omega, rotor.radius)

    def pitch(self, psi_blades: np.ndarray) -> np.ndarray:
        return self.case.controls.pitch(psi_blades)

    def inputs(self, tau: float) -> tuple:
        """The residual's time-dependent inputs of every blade at ``tau``: pitch, psi, flight, p."""
        psi = tau + self.phase
        return self.pitch(psi).T, psi.reshape(1, -1), self.flight(tau / self.rotor.omega), self.p

    def residual_fn(self):
        """``fun(q, v, a, tau)`` for all blades at once (batch axis = blade), with Jacobians."""
        def fun(q, v, a, tau):
            r, dq, dv, da = self.jac(q.T, v.T, a.T, *self.inputs(tau))
            n = self.n
            split = lambda m: np.asarray(m).reshape(n, self.nb, n).transpose(1, 0, 2)  # noqa: E731
            return np.asarray(r).T, split(dq), split(dv), split(da)
        return fun

    def step(self, q, v, a, tau: float, h: float, scheme: Scheme, tol: float, max_iter: int) -> tuple:
        """One Newmark/HHT step of every blade from ``tau`` (exact Newton, one call per iteration)."""
        coef = (h, scheme.beta, scheme.gamma, scheme.alpha)
        rest = self.inputs(tau + (1 + scheme.alpha) * h)

        def update(qi, q0, v0, a0):
            out = self.update(qi.T, q0.T, v0.T, a0.T, coef, *rest)
            return tuple(np.asarray(x).T for x in out)
        return newmark_step_update(update, q, v, a, coef, tol, max_iter)

    def initial_acceleration(self, q, v, tau):
        """Solve ``R(q, v, a) = 0`` for ``a`` (R is linear in the accelerations)."""
        r, da = self.residual_mass(q.T, v.T, np.zeros_like(q).T, *self.inputs(tau))
        return _accelerations(r, da, self.n)


def _accelerations(r, da, n: int) -> np.ndarray:
    """``a = -M^-1 R(q, v, 0)`` from a mapped ``blade_residual_mass`` output, (batch, n)."""
    r, da = np.asarray(r), np.asarray(da)
    mass = da.reshape(n, r.shape[1], n).transpose(1, 0, 2)
    return -np.linalg.solve(mass, r.T[..., None])[..., 0]


def periodic_start(response, tau: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Blade coordinates and rates at blade-1 azimuth ``tau`` from a periodic response."""
    nb = len(response.blades)
    states = [interpolate(b.q, np.array([tau + 2 * np.pi * m / nb])) for m, b in enumerate(response.blades)]
    return np.array([q[0] for q, _, _ in states]), np.array([v[0] for _, v, _ in states])


def march(case: Case, revs: float, dpsi_deg: float = 2.0, start: tuple | None = None,
          inflow: float | None = None, inflow_mode: str = "fixed", scheme: Scheme = Scheme(),
          method: str = "implicit", tol: float = 1e-10, max_iter: int = 20, gust_time_offset: float = 0.0,
          progress: Callable[[int, int], None] | None = None, compiled: bool | None = None,
          radau: RadauOptions = RadauOptions(), newmark_block: NewmarkBlockOptions = NewmarkBlockOptions(),
          announce=None) -> MarchResult:
    """March the rotor for ``revs`` revolutions, with output every ``dpsi_deg`` of azimuth.

    Parameters
    ----------
    case : Case
    revs : float
        Revolutions to march.
    dpsi_deg : float
        Output spacing, deg of azimuth: the step of Newmark and the paper's scheme; Radau
        takes steps of at most ``radau.step_deg`` that end on a gust's onset and end, and
        interpolates them every ``dpsi_deg``.
    start : tuple, optional
        ``(q, v)`` of every blade, (n_blades, n) each; zero (sudden start, rotor at speed,
        blades at rest) by default.
    inflow : float
        Inflow ratio at the start (required).
    inflow_mode : str
        ``"fixed"`` or ``"quasi_static"`` (:data:`INFLOW_MODES`; :func:`symrotor.inflow.momentum_inflow`
        after each step).
    scheme : Scheme
    method : str
        ``"implicit"`` (Newmark or HHT, Python step loop), ``"implicit_block"`` (the same,
        step loop in generated code, fixed inflow), ``"paper"`` or ``"radau"`` (:data:`METHODS`).
    tol, max_iter : float, int
        Newton tolerance (residual infinity norm) and iteration cap (Newmark, HHT in the
        Python loop).
    gust_time_offset : float
        Time of the march start on the gust's clock, s.
    progress : callable, optional
        ``progress(done, total)`` every few steps (e.g. :meth:`symrotor.io.Progress.bar`).
    compiled : bool, optional
        Run the step (Newmark: the Newton update; Radau: the whole step loop) and the loads
        as compiled C code cached on disk (:mod:`symrotor.codegen`; built once per model
        structure); default :func:`symrotor.codegen.compile_default`.
    radau : RadauOptions
        Step, corrections and tolerance of the Radau route.
    newmark_block : NewmarkBlockOptions
        Corrections, tolerance, predictor of ``implicit_block`` (its step is ``dpsi_deg``).
    announce : callable, optional
        Receives one-line messages about code generation.

    Returns
    -------
    MarchResult
        On a failed step (or inflow), or on Ctrl-C or SIGTERM, the march stops, keeps the
        steps it finished and says why in ``stopped`` (``interrupted`` on an interrupt).

    Raises
    ------
    ValueError
        For an unknown ``method`` or ``inflow_mode``, or no ``inflow``.
    InputError
        For a case a march cannot run (:func:`check_march_case`).
    """
    _check_route(inflow, method, inflow_mode)
    check_march_case(case)
    rm = RotorMarch(case, inflow, inflow_mode, gust_time_offset, compiled, announce)
    q = np.zeros((rm.nb, rm.n)) if start is None else np.array(start[0], float)
    v = np.zeros((rm.nb, rm.n)) if start is None else np.array(start[1], float)
    if method == "radau":
        return _march_radau(rm, q, v, revs, dpsi_deg, radau, progress)
    if method == "implicit_block":
        return _march_block(rm, q, v, revs, dpsi_deg, scheme, newmark_block, progress)
    h = math.radians(dpsi_deg)
    steps = int(round(revs * 2 * np.pi / h))
    lin = _linear_part(rm) if method == "paper" else None
    _ = rm.residual if method == "paper" else rm.update  # build (or load) before the clock starts
    t0 = time.perf_counter()
    with interrupts.recorded(terminate=False):  # Ctrl-C ends the march, keeping the steps finished
        histories, stopped, interrupted = _integrate(rm, q, v, h, steps, scheme, lin, tol, max_iter, progress)
    wall = time.perf_counter() - t0
    return _result(rm, histories, h, wall, stopped, equilibrium=scheme.alpha != 0 or method == "paper",
                   interrupted=interrupted)


def _check_route(inflow: float | None, method: str, inflow_mode: str) -> None:
    """Refuse what :func:`march` cannot run (the ValueErrors it documents)."""
    if inflow is None:
        raise ValueError("march needs the starting inflow")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, not {method!r}")
    if inflow_mode not in INFLOW_MODES:
        raise ValueError(f"inflow_mode must be one of {INFLOW_MODES}, not {inflow_mode!r}")
    if method in FIXED_INFLOW_METHODS and inflow_mode != "fixed":
        raise ValueError(f"the {method} route holds the inflow fixed; a quasi-static inflow needs Newmark or HHT "
                         "(method 'implicit')")


_INTEGRATORS: dict = {}


def _integrator(kind, model, n_blades: int, settings, compiled: bool, announce):
    """One generated integrator per kind, model, blade count, settings and code path in a process."""
    key = (kind, model, n_blades, settings, compiled)
    if key not in _INTEGRATORS:
        args = settings if isinstance(settings, tuple) else (settings,)
        _INTEGRATORS[key] = kind(model, n_blades, *args, compiled=compiled, announce=announce)
    return _INTEGRATORS[key]


def _march_radau(rm: RotorMarch, q, v, revs: float, dpsi_deg: float, options: RadauOptions,
                 progress: Callable[[int, int], None] | None) -> MarchResult:
    """The Radau route: steps of at most ``options.step_deg`` that end on the gust's onset and
    end, output every ``dpsi_deg`` from the steps' Hermite interpolants."""
    n_out = int(round(revs * 360.0 / dpsi_deg))
    h_out = math.radians(dpsi_deg)
    integrator = rm.radau(options)
    c = rm.case.controls
    air = rm.radau_air()
    t0 = time.perf_counter()
    with interrupts.recorded(terminate=False):  # Ctrl-C ends the march, keeping the steps finished
        record = integrator.integrate_to(q, v, 0.0, n_out * h_out, (air[6], air[6] + air[8]), rm.initial_acceleration,
                                         (c.theta0, c.theta1c, c.theta1s), air, rm.p, rm.phase, progress,
                                         time_scale=1.0 / rm.rotor.omega)
    wall = time.perf_counter() - t0
    with interrupts.deferred(raise_after=False):  # the steps are done: an interrupt now keeps them
        keep = int(np.floor(record.tau[-1] / h_out + 1e-9)) + 1
        psi_out = np.arange(keep) * h_out
        flights = np.array([rm.flight(tau / rm.rotor.omega, rm.lam) for tau in record.tau]).T
        qs, vs = dense_output(record, _equilibrium_accelerations(rm, record.q, record.v, record.tau, flights), psi_out)
        step_of = np.clip(np.searchsorted(record.tau, psi_out[1:] - 1e-12) - 1, 0, None)
        histories = {"q": list(qs), "v": list(vs), "a": list(np.zeros_like(qs)), "inflow": [rm.lam] * keep,
                     "iterations": list(record.corrections.max(axis=1)[step_of]) if len(record.corrections) else []}
        return _result(rm, histories, h_out, wall, record.stopped, equilibrium=True, interrupted=record.interrupted)


def _march_block(rm: RotorMarch, q, v, revs: float, dpsi_deg: float, scheme: Scheme, options: NewmarkBlockOptions,
                 progress: Callable[[int, int], None] | None) -> MarchResult:
    """The generated Newmark route: steps of ``dpsi_deg`` from the start, as the Python loop."""
    h = math.radians(dpsi_deg)
    steps = int(round(revs * 2 * np.pi / h))
    integrator = rm.newmark_block(scheme, options)
    c = rm.case.controls
    a0 = rm.initial_acceleration(q, v, 0.0)
    t0 = time.perf_counter()
    with interrupts.recorded(terminate=False):  # Ctrl-C ends the march, keeping the steps finished
        record = integrator.integrate(q, v, a0, 0.0, steps, (c.theta0, c.theta1c, c.theta1s), rm.radau_air(), rm.p,
                                      rm.phase, progress, time_scale=1.0 / rm.rotor.omega, h=h)
    wall = time.perf_counter() - t0
    histories = {"q": list(record.q), "v": list(record.v), "a": list(np.zeros_like(record.q)),
                 "inflow": [rm.lam] * len(record.q), "iterations": list(record.corrections.max(axis=1))}
    # The accelerations for the loads are those in equilibrium at each step point (HHT's are not).
    return _result(rm, histories, h, wall, record.stopped, equilibrium=True, interrupted=record.interrupted)


def _step(rm: RotorMarch, state: tuple, tau: float, h: float, scheme: Scheme, lin, tol: float,
          max_iter: int) -> tuple:
    """One step of every blade from ``state = (q, v, a)`` at ``tau``: the new state and its
    Newton iterations; the quasi-static inflow is updated after it.

    Raises
    ------
    ConvergenceError
        For a step (or inflow) that does not converge or a state that turns non-finite.
    """
    q, v, a = state
    if lin is not None:
        q, v, a = _paper_step(rm, lin, q, v, a, tau, h, scheme)
        iterations = 0
    else:
        q, v, a, info = rm.step(q, v, a, tau, h, scheme, tol, max_iter)
        iterations = info.iterations
    if not np.all(np.abs(q) <= MAX_COORDINATE):  # NaN too
        size = float(np.max(np.abs(q))) if np.all(np.isfinite(q)) else float("inf")
        raise ConvergenceError(f"march at t = {(tau + h) / rm.rotor.omega:.4f} s", size,
                               f"diverged: a coordinate beyond {MAX_COORDINATE:g} (the residual shown is its size)")
    if rm.inflow_mode == "quasi_static":
        rm.lam = _momentum_inflow(rm, q, v, a, tau + h)
    return (q, v, a), iterations


def _integrate(rm: RotorMarch, q, v, h: float, steps: int, scheme: Scheme, lin, tol: float, max_iter: int,
               progress: Callable[[int, int], None] | None) -> tuple[dict, str | None, bool]:
    """The steps of a march from ``(q, v)``: the states, inflows and Newton iterations, why it
    stopped early (a failed step, or an interrupt: the steps finished are kept) and whether it
    was interrupted."""
    tau_to_t = 1.0 / rm.rotor.omega
    state = (q, v, rm.initial_acceleration(q, v, 0.0))
    out = {"q": [state[0]], "v": [state[1]], "a": [state[2]], "inflow": [rm.lam], "iterations": []}
    for k in range(steps):
        try:
            new, iterations = _step(rm, state, k * h, h, scheme, lin, tol, max_iter)
            with interrupts.deferred():  # a step is recorded whole or not at all
                state = new
                out["iterations"].append(iterations)
                for key, value in zip(("q", "v", "a", "inflow"), (*state, rm.lam)):
                    out[key].append(value)
            if progress and (k % 45 == 0 or k == steps - 1):
                progress(k + 1, steps)
        except ConvergenceError as exc:
            return out, f"{exc} (step {k + 1} of {steps}, t = {(k + 1) * h * tau_to_t:.4f} s)", False
        except (KeyboardInterrupt, Exception) as exc:  # CasADi's or NumPy's error for a signal in their code
            if not interrupts.caused(exc):
                raise
            done = len(out["iterations"])
            rm.lam = out["inflow"][-1]  # the inflow of the last step finished
            return out, f"interrupted at t = {done * h * tau_to_t:.4f} s (after step {done} of {steps})", True
    return out, None, False


def _result(rm: RotorMarch, histories: dict, h: float, wall: float, stopped: str | None,
            equilibrium: bool, interrupted: bool = False) -> MarchResult:
    """The march's result: the histories with the root and hub loads along them."""
    with interrupts.deferred(raise_after=False):  # the steps are done: an interrupt now keeps them
        n_t = len(histories["q"])
        psi = np.arange(n_t) * h
        t = psi * (1.0 / rm.rotor.omega)
        q, v, a, lams = (np.array(histories[k]) for k in ("q", "v", "a", "inflow"))
        flights = np.array([rm.flight(t[k], lams[k]) for k in range(n_t)]).T
        if equilibrium:
            # HHT satisfies equilibrium at t_{n+1+alpha} and the paper's scheme only approximately:
            # loads from (q, v, a) at t_{n+1} need the acceleration in equilibrium there.
            a = _equilibrium_accelerations(rm, q, v, psi, flights)
        force, moment = _root_loads(rm, q, v, a, psi, flights)
        comps = [paper_components(force[:, m], moment[:, m]) for m in range(rm.nb)]
        hub = fixed_frame(comps, psi, rm.rotor.root_offset)
        return MarchResult(t=t, psi=psi, q=q, v=v, a=a, inflow=lams, force=force, moment=moment, hub=hub,
                           newton_iterations=np.array(histories["iterations"]), wall_time=wall, stopped=stopped,
                           interrupted=interrupted)


def _linear_part(rm: RotorMarch):
    """Constant M, C, K of each blade: Jacobians about q = 0 at the mean collective, averaged in psi."""
    psi = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    jac = rm.model.jacobians.map(len(psi))
    z = np.zeros((rm.n, len(psi)))
    pitch = np.tile([rm.case.controls.theta0, 0.0, 0.0], (len(psi), 1)).T
    flight = np.tile(rm.flight(0.0), (len(psi), 1)).T
    mats = []
    for m in range(rm.nb):
        _, dq, dv, da = (np.asarray(x) for x in jac(z, z, z, pitch, psi.reshape(1, -1), flight, rm.p[:, m]))
        avg = lambda x: x.reshape(rm.n, len(psi), rm.n).mean(axis=1)  # noqa: E731
        mats.append((avg(da), avg(dv), avg(dq)))
    return mats


def _paper_step(rm, lin, q, v, a, tau, h, scheme):
    """Newmark on the linear part with the nonlinear rest explicit at the last state."""
    b, g = scheme.beta, scheme.gamma
    r = np.asarray(rm.residual(q.T, v.T, a.T, *rm.inputs(tau + h))).T  # nonlinear, time-varying terms at t_{n+1}
    q_pred = q + h * v + h * h * (0.5 - b) * a
    v_pred = v + h * (1 - g) * a
    new_a = np.empty_like(a)
    for m, (mm, cc, kk) in enumerate(lin):
        f = mm @ a[m] + cc @ v[m] + kk @ q[m] - r[m]  # f_hat = L(x_n) - R(x_n; t_{n+1})
        lhs = mm + g * h * cc + b * h * h * kk
        new_a[m] = np.linalg.solve(lhs, f - cc @ v_pred[m] - kk @ q_pred[m])
    return q_pred + b * h * h * new_a, v_pred + g * h * new_a, new_a


def _momentum_inflow(rm: RotorMarch, q, v, a, tau) -> float:
    """Inflow ratio for the instantaneous thrust (momentum theory, :func:`symrotor.inflow.momentum_inflow`)."""
    case, rotor = rm.case, rm.rotor
    f, _ = rm.loads(q.T, v.T, a.T, *rm.inputs(tau))
    # T is the sum of the blades' vertical root shears (hubloads: T = sum S_z, S_z = f_z): no
    # transformation to the hub frame is needed for it, on every step of the march.
    thrust = float(np.sum(np.asarray(f)[2])) * rotor.force_scale()
    return momentum_inflow(rotor.thrust_coefficient(thrust), case.mu, case.shaft_angle, rm.lam)


def _history_inputs(rm: RotorMarch, psi: np.ndarray, m: int, flights: np.ndarray) -> tuple:
    """Pitch, azimuth, air velocity and parameters of blade ``m`` at every time of the march."""
    psi_m = psi + rm.phase[m]
    return rm.pitch(psi_m).T, psi_m.reshape(1, -1), flights, rm.p[:, m]


def _equilibrium_accelerations(rm: RotorMarch, q, v, psi, flights: np.ndarray) -> np.ndarray:
    """Accelerations with R(q, v, a; t) = 0 at every stored time (R is linear in a)."""
    nt = len(psi)
    fun = rm.fast("residual_mass").map(nt)
    out = np.empty_like(q)
    zero = np.zeros((rm.n, nt))
    for m in range(rm.nb):
        r, da = fun(q[:, m].T, v[:, m].T, zero, *_history_inputs(rm, psi, m, flights))
        out[:, m] = _accelerations(r, da, rm.n)
    return out


def _root_loads(rm: RotorMarch, q, v, a, psi, flights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Root force and moment of every blade along the march, N and N m, (n_t, n_blades, 3) each:
    the load of the blade on the hub in its rotating frame (x radial, y lead, z up), the
    moment about the clamp (one mapped call per blade)."""
    nt = len(psi)
    loads = rm.fast("root_loads").map(nt)
    rotor = rm.rotor
    force = np.empty((nt, rm.nb, 3))
    moment = np.empty_like(force)
    for m in range(rm.nb):
        f, mo = loads(q[:, m].T, v[:, m].T, a[:, m].T, *_history_inputs(rm, psi, m, flights))
        force[:, m] = np.asarray(f).T * rotor.force_scale()
        moment[:, m] = np.asarray(mo).T * rotor.moment_scale()
    return force, moment
