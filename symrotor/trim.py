"""Periodic trim: controls, inflow and the periodic response of every blade in one NLP (IPOPT).

Unknowns (:class:`TrimUnknowns`): each distinct blade's coordinates at the ``K = 2H + 1``
collocation azimuths, the controls ``theta0, theta1c, theta1s`` (those not fixed) and the
inflow ratio lambda. Equality constraints: the blade residual at every collocation azimuth,
the inflow law and the trim targets. The objective only matters where the targets leave
freedom: ``least_control`` minimises ``theta0^2 + theta1c^2 + theta1s^2``, ``least_power``
the torque coefficient. CasADi supplies the exact constraint Jacobian, assembled from the
blade's per-sample Jacobians (:func:`symrotor.response.collocation_jacobian`); with that
structured Jacobian there is no exact Hessian, so IPOPT approximates the Hessian of the
Lagrangian by limited-memory BFGS (``docs/theory.md`` section 11).

Targets (case table ``[trim]``, :mod:`symrotor.targets`, ``docs/data.md``):

* thrust: a gross mass (kg, thrust = weight), a thrust (N) or a ``C_T``;
* attitude: zero first-harmonic tip flapping (``beta1c = beta1s = 0`` of the tip flap
  against the blade's azimuth, averaged over the blades), zero hub roll and pitch
  moments, or given moments;
* propulsive trim (``flat_plate_area_m2``): the rotor force balances the weight and the
  drag ``1/2 rho V^2 f`` of the airframe at the given shaft angle; the attitude target
  keeps only its lateral part (``beta1s = 0`` or ``Mx = M_x,given``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np
import scipy.linalg

from . import interrupts
from .models import build_blade_model
from .cases import CONTROL_FIELDS, INFLOW_FIELDS, Case, Controls, pitch_jacobian, swashplate_pitch
from .codegen import compile_default, compiling
from .conventions import G0
from .errors import ConvergenceError
from .gust import flight_speed, steady_flight, steady_flight_derivatives
from .harmonics import collocation_points, differentiation_matrix
from .hubloads import mean_hub_loads, root_components
from .inflow import inflow_equation
from .io import Progress
from .response import PERIODIC_FUNCTIONS, RotorResponse, collocation_jacobian, solve_periodic
from .targets import ATTITUDES, CONTROL_NAMES, OBJECTIVES, THRUST_KINDS, TrimSpec

__all__ = ["ATTITUDES", "CONTROL_NAMES", "OBJECTIVES", "THRUST_KINDS", "TrimProblem", "TrimResult", "TrimSpec",
           "TrimUnknowns", "solve_trim"]

#: Scales that make the constraints of order one (IPOPT's tolerances are absolute): a force
#: target is divided by the thrust of this C_T (and at least by 1 N), ...
FORCE_SCALE_CT = 0.005
#: ... a moment target by that force at this arm over R, ...
MOMENT_ARM_OVER_R = 0.1
#: ... and C_T and tip-flapping (rad) targets are multiplied by these.
CT_TARGET_FACTOR = 100.0
FLAPPING_TARGET_FACTOR = 10.0
#: The least-power objective is the torque coefficient ``Q / (rho pi R^3 (Omega R)^2)``
#: times this; IPOPT minimises either objective times :data:`OBJECTIVE_FACTOR`.
TORQUE_OBJECTIVE_FACTOR = 1e3
OBJECTIVE_FACTOR = 1e-3
#: Inflow ratio of a start from zero: positive, so that sqrt(mu^2 + lambda^2) stays away from zero.
START_INFLOW = 0.05
#: Tolerances: IPOPT's, and the constraint violation a trim must reach to count as converged.
IPOPT_TOL = 1e-10
SUCCESS_VIOLATION = 1e-8
#: Wall time the solves of one trim may take, s (continuation included): a trim of the
#: shipped rotor takes about 1 s on CasADi's virtual machine, an impossible target would
#: run on for minutes.
TIME_LIMIT = 45.0
#: Bounds of the unknowns: the controls and the inflow within the ranges a case file
#: accepts (a trim beyond them is a wrong answer), rad and inflow ratio.
CONTROL_BOUNDS = {name: tuple(math.radians(getattr(CONTROL_FIELDS[f"{name}_deg"], end)) for end in ("low", "high"))
                  for name in CONTROL_NAMES}
INFLOW_BOUNDS = (INFLOW_FIELDS["lambda"].low, INFLOW_FIELDS["lambda"].high)
#: Chord steps a trimmed sensitivity tries from a nearby solution before it calls IPOPT,
#: and the residual they must reach (tighter than IPOPT's success, the same equations).
NEWTON_STEPS = 50
NEWTON_TOL = 1e-12
#: A control closer than this to its bound (rad) is at the bound: the targets need more.
BOUND_TOLERANCE = 1e-6


class IterationWatch(ca.Callback):
    """IPOPT's iteration callback: stop IPOPT (status ``User_Requested_Stop``) on an interrupt
    or past a deadline.

    CasADi's own Ctrl-C check inside IPOPT's function evaluations swallows the interrupt
    (:mod:`symrotor.interrupts`); this callback runs Python once per iteration, where the
    pending signal is delivered or found recorded. ``reason`` says why it stopped.
    """

    def __init__(self, n_x: int, n_g: int, n_p: int) -> None:
        ca.Callback.__init__(self)
        self.sizes = {"x": n_x, "lam_x": n_x, "g": n_g, "lam_g": n_g, "f": 1, "lam_p": n_p}
        self.deadline = math.inf
        self.reason: str | None = None
        self.construct("trim_iteration_watch", {})

    def get_n_in(self) -> int:
        return ca.nlpsol_n_out()

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return ca.nlpsol_out(i)

    def get_name_out(self, i: int) -> str:
        return "stop"

    def get_sparsity_in(self, i: int):
        return ca.Sparsity.dense(self.sizes.get(ca.nlpsol_out(i), 0), 1)

    def eval(self, arg):
        try:
            if interrupts.pending() is not None:
                self.reason = "interrupted"
            elif time.perf_counter() > self.deadline:
                self.reason = "time limit"
            return [1 if self.reason else 0]
        except KeyboardInterrupt:  # delivered here: recorded by the handler of symrotor.interrupts
            self.reason = "interrupted"
            return [1]


@dataclass(frozen=True)
class TrimResult:
    """A converged trim.

    Attributes
    ----------
    controls : Controls
    inflow : float
    response : RotorResponse
        The periodic response at the trimmed controls (its case the trimmed case, with the
        case's own inflow model).
    targets : dict
        Achieved target quantities (SI).
    iterations : int
        IPOPT iterations (summed over continuation steps).
    constraint_violation : float
    solve_time : float
        Wall time of the solves, s (model building excluded).
    build_time : float
        Wall time of building the NLP, s.
    status : str
        IPOPT's return status.
    """

    controls: Controls
    inflow: float
    response: RotorResponse
    targets: dict
    iterations: int
    constraint_violation: float
    solve_time: float
    build_time: float
    status: str


@dataclass(frozen=True)
class TrimUnknowns:
    """Layout of the trim's unknown vector ``x``.

    ``x = [vec(q_1), ..., vec(q_B), theta0, theta1c, theta1s, lambda]`` with ``q_b`` the
    ``(n, K)`` coordinates of distinct blade ``b`` at its collocation azimuths, stored
    column by column (so a blade's segment is ``K`` rows of ``n`` coordinates).
    """

    n_dof: int
    n_samples: int
    n_blades: int

    @property
    def per_blade(self) -> int:
        """Unknowns of one blade, ``n K``."""
        return self.n_dof * self.n_samples

    @property
    def size(self) -> int:
        """Length of ``x``."""
        return self.n_blades * self.per_blade + len(CONTROL_NAMES) + 1

    def blade(self, i: int) -> slice:
        """Segment of distinct blade ``i`` (0-based among the distinct blades)."""
        return slice(i * self.per_blade, (i + 1) * self.per_blade)

    @property
    def controls(self) -> slice:
        """The controls, in the order of :data:`CONTROL_NAMES`."""
        start = self.n_blades * self.per_blade
        return slice(start, start + len(CONTROL_NAMES))

    @property
    def inflow(self) -> int:
        """Index of lambda."""
        return self.size - 1

    def blade_matrix(self, x, i: int):
        """Coordinates of distinct blade ``i`` from symbolic ``x``, ``(n, K)``."""
        return ca.reshape(x[self.blade(i)], self.n_dof, self.n_samples)

    def blade_samples(self, x: np.ndarray, i: int) -> np.ndarray:
        """Coordinates of distinct blade ``i`` from numeric ``x``, ``(K, n)``."""
        return x[self.blade(i)].reshape(self.n_samples, -1)


def _collocation_sensitivities(n: int, n_harmonics: int) -> ca.Function:
    """SX Function: per-sample Jacobians to the Jacobian of one blade's collocation residual.

    Inputs ``a, b, c`` (``dR/dq, dq', dq''``), ``dp`` (pitch) and ``df`` (air velocity) at
    the K samples, side by side; outputs ``dR/dvec(q)`` (:func:`collocation_jacobian`),
    ``dR/d(controls)`` (chain rule through the pitch law), ``dR/dlambda`` and ``dR/dmu``
    (through the steady flight vector).
    """
    psi = collocation_points(n_harmonics)
    k = len(psi)
    a, b, c = (ca.SX.sym(nm, n, n * k) for nm in "abc")
    dp, df = ca.SX.sym("dp", n, 3 * k), ca.SX.sym("df", n, 6 * k)
    dq = collocation_jacobian(n, n_harmonics)(a, b, c)
    dctrl = ca.vertcat(*[ca.mtimes(dp[:, 3 * i:3 * i + 3], ca.DM(pitch_jacobian(t))) for i, t in enumerate(psi)])
    per_mu, per_lam = (ca.sparsify(ca.DM(v)) for v in steady_flight_derivatives())
    dlam = ca.vertcat(*[ca.mtimes(df[:, 6 * i:6 * i + 6], per_lam) for i in range(k)])
    dmu = ca.vertcat(*[ca.mtimes(df[:, 6 * i:6 * i + 6], per_mu) for i in range(k)])
    return ca.Function("collocation_jacobian", [a, b, c, dp, df], [dq, dctrl, dlam, dmu])


class TrimProblem:
    """The trim NLP of one case, built once and solvable for other starts or advance ratios.

    Parameters
    ----------
    case : Case
    spec : TrimSpec
    harmonics : int, optional
        H; default the case's.
    compiled : bool, optional
        Evaluate the blade Functions as compiled C code, built once per model structure and
        cached on disk (:meth:`symrotor.blade_functions.BladeFunctions.fast`); default
        :func:`symrotor.codegen.compile_default`.
    announce : callable, optional
        Receives one-line progress messages of code generation.
    max_iter : int
        IPOPT iteration cap.
    time_limit : float
        Wall time the solves may take in all, s (from :meth:`start_clock`).
    design : symrotor.design.DesignSpace, optional
        Makes the blade parameter vectors affine functions of a design vector ``d`` (an
        input of every Function of the problem, with exact derivatives): the trim solves at
        ``design.initial`` (or the ``d`` given to :meth:`solve`); a design optimisation adds
        ``d`` to the unknowns (:mod:`symrotor.optimize`). Default: the case's blades, no ``d``.
    """

    def __init__(self, case: Case, spec: TrimSpec, harmonics: int | None = None,
                 compiled: bool | None = None, announce=None, max_iter: int = 200,
                 time_limit: float = TIME_LIMIT, design=None) -> None:
        spec.check(case.source)
        self.case, self.spec, self.design = case, spec, design
        self.max_iter, self.time_limit = max_iter, time_limit
        self.h = case.harmonics if harmonics is None else harmonics
        self.compiled = compile_default() if compiled is None else compiled
        self.announce = announce
        t0 = time.perf_counter()
        self._build()
        self.build_time = time.perf_counter() - t0

    # -- construction --------------------------------------------------------------
    def _build(self) -> None:
        rotor = self.case.rotor
        model = build_blade_model(rotor.discretisation)
        first = rotor.distinct_blades() if self.design is None else self.design.distinct_blades()
        self._first = first
        self.blades = sorted(set(first))
        self.weights = {b: first.count(b) for b in self.blades}
        self.unknowns = TrimUnknowns(model.disc.n_dof, 2 * self.h + 1, len(self.blades))
        n_d = 0 if self.design is None else self.design.size
        mu, x, d = ca.MX.sym("mu"), ca.MX.sym("x", self.unknowns.size), ca.MX.sym("d", n_d)
        self.symbols = {"x": x, "mu": mu, "d": d}
        params = [self._blade_parameters(b, d) for b in self.blades]
        qs = [self.unknowns.blade_matrix(x, i) for i in range(len(self.blades))]
        ctrl, lam = x[self.unknowns.controls], x[self.unknowns.inflow]
        self.colloc, self.loads = self._collocation(model, x, d, qs, params, mu, ctrl, lam)
        self.totals = self._rotor_totals(model, qs, self.loads)
        self.small = ca.Function("trim_targets", [x, mu, d],
                                 [ca.vertcat(*self._equations(self.totals, mu, ctrl, lam))], ["x", "mu", "d"], ["g"])
        self.objective = ca.Function("trim_objective", [x, mu, d], [self._objective(self.totals, ctrl)],
                                     ["x", "mu", "d"], ["f"])
        self.outputs = self._output_function(self.totals, x, mu, d)
        # Fresh symbols: called on its own input symbols, colloc_R would hand back its body,
        # whose blade Functions have no derivatives, instead of a call with its custom Jacobian.
        xs, mus, ds = ca.MX.sym("xs", x.shape[0]), ca.MX.sym("mus"), ca.MX.sym("ds", n_d)
        self.equations = ca.Function("trim_equations", [xs, mus, ds],
                                     [ca.vertcat(self.colloc(xs, mus, ds), self.small(xs, mus, ds))],
                                     ["x", "mu", "d"], ["g"])
        ps = ca.MX.sym("ps", 1 + n_d)
        g = self.equations(xs, ps[0], ps[1:])
        obj = self.objective(xs, ps[0], ps[1:])
        self.n_g, self.n_x = g.shape[0], x.shape[0]
        self.watch = IterationWatch(self.n_x, self.n_g, 1 + n_d)
        self.solver = ca.nlpsol("trim", "ipopt", {"x": xs, "p": ps, "f": obj * OBJECTIVE_FACTOR, "g": g},
                                self.nlp_options(self.watch))
        self.lbx, self.ubx = self._bounds()

    def blade_map(self) -> list[int]:
        """For each blade (0-based), the distinct blade whose solution it shares."""
        return list(self._first)

    def nlp_options(self, watch: "IterationWatch") -> dict:
        """IPOPT's options for an NLP of this problem's size, stopped by ``watch``."""
        return {"ipopt.print_level": 0, "print_time": False, "ipopt.tol": IPOPT_TOL, "show_eval_warnings": False,
                "ipopt.constr_viol_tol": IPOPT_TOL, "ipopt.max_iter": self.max_iter,
                "ipopt.hessian_approximation": "limited-memory", "ipopt.sb": "yes",
                "iteration_callback": watch,
                # The constraint Jacobian is dense in the unknowns, so CasADi's AD takes
                # one forward direction per unknown; in its default batches of 64 the
                # collocation Jacobian (custom, evaluated whole) was built once per batch:
                # one batch makes the NLP Jacobian seven times cheaper (41 -> 6 ms).
                "oracle_options": {"max_num_dir": max(64, watch.sizes["x"])}}

    def _blade_parameters(self, b: int, d: ca.MX):
        """Parameter vector of distinct blade ``b``: the case's, or the design's at ``d``."""
        if self.design is None:
            return ca.DM(self.case.rotor.parameters(b).vector())
        return self.design.parameters(b, d)

    def _bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of ``x``: the controls and the inflow (:data:`CONTROL_BOUNDS`)."""
        low, high = np.full(self.n_x, -np.inf), np.full(self.n_x, np.inf)
        c = self.unknowns.controls
        low[c], high[c] = np.array([CONTROL_BOUNDS[name] for name in CONTROL_NAMES]).T
        low[self.unknowns.inflow], high[self.unknowns.inflow] = INFLOW_BOUNDS
        return low, high

    def _collocation(self, model, x, d, qs: list, params: list, mu, ctrl, lam) -> tuple[ca.Function, list]:
        """The blade residuals at every collocation azimuth as a Function of ``(x, mu, d)`` with
        its exact Jacobian, and each distinct blade's root loads ``(f, m)`` (nondimensional, (3, K))."""
        u, h = self.unknowns, self.h
        psi_row = collocation_points(h).reshape(1, -1)
        dmat = differentiation_matrix(h)
        pitch = ca.vertcat(*swashplate_pitch(ctrl[0], ctrl[1], ctrl[2], psi_row))
        flight = ca.repmat(ca.vertcat(*steady_flight(mu, lam)), 1, u.n_samples)
        fast = dict(model.fast(PERIODIC_FUNCTIONS, self.compiled, self.announce))
        if d.shape[0]:
            # On CasADi's virtual machine: dR/dp of every entry of p is larger C code than the
            # trim's own Functions (19 MB, minutes of compiling on a blade with distributions),
            # and it is evaluated once per IPOPT iteration, not per Newton step.
            fast.update(model.fast(("parameter_sensitivity",), compiled=False))
        loads_map, sens_map = fast["root_loads"].map(u.n_samples), fast["sensitivities"].map(u.n_samples)
        assemble = _collocation_sensitivities(u.n_dof, h)
        residuals, jac_rows, loads = [], [], []
        for i, (b, q, p) in enumerate(zip(self.blades, qs, params)):
            args = (q, ca.mtimes(q, dmat.T), ca.mtimes(q, (dmat @ dmat).T), pitch, psi_row, flight, p)
            r, a, bq, c, dp, df = sens_map(*args)
            residuals.append(ca.vec(r))
            dq, dctrl, dlam, dmu = assemble(a, bq, c, dp, df)
            row = [ca.MX(u.per_blade, u.per_blade) if jj != i else dq for jj in range(u.n_blades)]
            jac_rows.append((ca.horzcat(*row, dctrl, dlam), dmu, self._design_jacobian(fast, args, p, d)))
            loads.append(loads_map(*args))
        res_all = ca.vertcat(*residuals)
        out_r = ca.MX.sym("out_R", res_all.shape[0])
        jac_fun = ca.Function("jac_colloc_R", [x, mu, d, out_r],
                              [ca.vertcat(*[jr[k] for jr in jac_rows]) for k in range(3)],
                              ["x", "mu", "d", "out_R"], ["jac_R_x", "jac_R_mu", "jac_R_d"])
        colloc = ca.Function("colloc_R", [x, mu, d], [res_all], ["x", "mu", "d"], ["R"],
                             {"custom_jacobian": jac_fun, "jac_penalty": 0})
        return colloc, loads

    def _design_jacobian(self, fast: dict, args: tuple, p, d):
        """``dR/dd`` of one blade's collocation residual (K n, n_d): per sample ``dR/dp dp/dd``."""
        u = self.unknowns
        if not d.shape[0]:
            return ca.MX(u.per_blade, 0)
        _, dr_dp = fast["parameter_sensitivity"].map(u.n_samples)(*args)  # (n, n_p K)
        dp_dd = ca.jacobian(p, d)  # constant: the design is affine in d
        n_p = p.shape[0]
        return ca.vertcat(*[ca.mtimes(dr_dp[:, k * n_p:(k + 1) * n_p], dp_dd) for k in range(u.n_samples)])

    def _rotor_totals(self, model, qs: list, loads: list) -> dict:
        """Mean hub loads (hub frame: x aft, y advancing side, z up the shaft, moments about the
        hub centre; nondimensional: forces over m_ref Omega^2 R^2, moments over m_ref Omega^2
        R^3) and the first harmonics of the tip deflection w_tip/R averaged over the blades
        (``w_tip/R ~ beta1c cos psi + beta1s sin psi``, up positive: a tip slope, not a hinge
        angle; rad)."""
        rotor, u = self.case.rotor, self.unknowns
        psi_row = collocation_points(self.h).reshape(1, -1)
        shares = [(self.weights[b], root_components(f[0, :], f[1, :], f[2, :], m[0, :], m[1, :], m[2, :]), psi_row)
                  for b, (f, m) in zip(self.blades, loads)]
        totals = mean_hub_loads(shares, rotor.root_offset / rotor.radius)
        totals["beta1c"], totals["beta1s"] = 0, 0
        cs, sn = np.cos(psi_row), np.sin(psi_row)
        for b, q in zip(self.blades, qs):
            tip = model.disc.tip_deflection(q)["w_tip_over_R"]
            totals["beta1c"] += self.weights[b] * 2 * ca.sum2(tip * cs) / u.n_samples / rotor.n_blades
            totals["beta1s"] += self.weights[b] * 2 * ca.sum2(tip * sn) / u.n_samples / rotor.n_blades
        return totals

    def _equations(self, totals: dict, mu, ctrl, lam) -> list:
        """The inflow law, the trim targets and the fixed controls, each of order one."""
        case, rotor = self.case, self.case.rotor
        thrust = totals["T"] * rotor.force_scale()
        out = [inflow_equation(lam, mu, case.shaft_angle, rotor.thrust_coefficient(thrust), case.inflow_model,
                               case.fixed_inflow)]
        out += self._targets(totals, thrust, mu)
        for name in self.spec.fixed:
            j = CONTROL_NAMES.index(name)
            out.append(ctrl[j] - getattr(case.controls, name))
        return out

    def _targets(self, totals: dict, thrust, mu) -> list:
        """Thrust (or propulsive force balance) and attitude targets, scaled."""
        spec, rotor = self.spec, self.case.rotor
        ms = rotor.moment_scale()
        newtons_per_ct = rotor.thrust_reference()
        ref_force = max(newtons_per_ct * FORCE_SCALE_CT, 1.0)
        ref_moment = ref_force * rotor.radius * MOMENT_ARM_OVER_R
        weight = spec.value * G0 if spec.thrust == "gross_mass" else None
        out = []
        lateral_only = spec.flat_plate_area is not None
        if lateral_only:
            out += self._propulsive_balance(totals, mu, weight, ref_force)
        elif spec.thrust == "gross_mass":
            out.append((thrust - weight) / ref_force)
        elif spec.thrust == "thrust":
            out.append((thrust - spec.value) / ref_force)
        elif spec.thrust == "CT":
            out.append((rotor.thrust_coefficient(thrust) - spec.value) * CT_TARGET_FACTOR)
        if spec.attitude == "zero_flapping":
            out += ([] if lateral_only else [totals["beta1c"] * FLAPPING_TARGET_FACTOR])
            out += [totals["beta1s"] * FLAPPING_TARGET_FACTOR]
        elif spec.attitude in ("zero_hub_moments", "given_moments"):
            mx, my = spec.moments if spec.attitude == "given_moments" else (0.0, 0.0)
            out += [] if lateral_only else [(totals["My"] * ms - my) / ref_moment]
            out += [(totals["Mx"] * ms - mx) / ref_moment]
        return out

    def _propulsive_balance(self, totals: dict, mu, weight: float, ref_force: float) -> list:
        """The rotor force against the weight (vertical) and the airframe drag (horizontal)."""
        case, rotor = self.case, self.case.rotor
        a = case.shaft_angle
        drag = 0.5 * rotor.air_density * flight_speed(mu, a, rotor.omega, rotor.radius)**2 * self.spec.flat_plate_area
        f = ca.vertcat(totals["H"], totals["Y"], totals["T"]) * rotor.force_scale()  # hub frame: H aft, Y, T up the shaft
        return [(f[0] * math.sin(a) + f[2] * math.cos(a) - weight) / ref_force,  # vertical
                (f[0] * math.cos(a) - f[2] * math.sin(a) + drag) / ref_force]  # horizontal

    def _objective(self, totals: dict, ctrl):
        """Least control, or least torque coefficient."""
        rotor = self.case.rotor
        if self.spec.objective == "least_power":
            return totals["Q"] * rotor.moment_scale() / (rotor.thrust_reference() * rotor.radius) * TORQUE_OBJECTIVE_FACTOR
        return ca.sumsqr(ctrl)

    def _output_function(self, totals: dict, x, mu, d) -> ca.Function:
        """``trim_outputs(x, mu, d) -> (T, C_T, [H, Y, T], Mx, My, Q, beta1c, beta1s)`` in SI (rad)."""
        rotor = self.case.rotor
        fs, ms = rotor.force_scale(), rotor.moment_scale()
        thrust = totals["T"] * fs
        force = ca.vertcat(totals["H"], totals["Y"], totals["T"]) * fs
        return ca.Function("trim_outputs", [x, mu, d], [thrust, rotor.thrust_coefficient(thrust), force,
                                                         totals["Mx"] * ms, totals["My"] * ms, totals["Q"] * ms,
                                                         totals["beta1c"], totals["beta1s"]])

    def design_vector(self, d: np.ndarray | None = None) -> np.ndarray:
        """The design vector ``d`` to solve at: given, the design's initial one, or empty."""
        if d is not None:
            return np.asarray(d, dtype=float).ravel()
        return np.zeros(0) if self.design is None else np.asarray(self.design.initial, dtype=float)

    # -- solving -------------------------------------------------------------------
    def start_clock(self) -> None:
        """Start the time limit of the solves that follow."""
        self.watch.deadline = time.perf_counter() + self.time_limit

    def solve(self, mu: float, x0: np.ndarray | None = None, d: np.ndarray | None = None) -> tuple[np.ndarray, dict]:
        """Solve at advance ratio ``mu`` from ``x0`` (zero controls and deflection by default),
        for the design ``d`` (:meth:`design_vector`).

        Raises
        ------
        KeyboardInterrupt
            If interrupted (the IPOPT run stops at its next iteration).
        """
        x0 = np.zeros(self.n_x) if x0 is None else x0
        if x0[self.unknowns.inflow] == 0:
            x0 = x0.copy()
            x0[self.unknowns.inflow] = START_INFLOW
        self.watch.reason = None
        # Deferred: a signal inside IPOPT is only recorded (raised inside CasADi's own check it
        # would be swallowed, with a warning); the callback stops IPOPT and it is raised here.
        with interrupts.deferred():
            sol = self.solver(x0=x0, p=np.concatenate([[mu], self.design_vector(d)]), lbg=0, ubg=0,
                              lbx=self.lbx, ubx=self.ubx)
        interrupts.check()
        stats = self.solver.stats()
        x = np.asarray(sol["x"]).ravel()
        viol = float(np.max(np.abs(np.asarray(sol["g"]))))
        status = "time limit" if self.watch.reason == "time limit" else stats["return_status"]
        return x, {"iterations": stats["iter_count"], "status": status, "violation": viol,
                   "success": stats["success"] and viol < SUCCESS_VIOLATION}

    def at_bounds(self, x: np.ndarray) -> list[str]:
        """The free controls of ``x`` at one of their bounds, in words (e.g. ``"theta0 = 30 deg (upper bound)"``)."""
        out = []
        for j, name in enumerate(CONTROL_NAMES):
            value = x[self.unknowns.controls][j]
            for end, bound in zip(("lower", "upper"), CONTROL_BOUNDS[name]):
                if name not in self.spec.fixed and abs(value - bound) < BOUND_TOLERANCE:
                    out.append(f"{name} = {math.degrees(bound):g} deg ({end} bound)")
        return out

    def controls(self, x: np.ndarray) -> Controls:
        """The controls of a solution ``x``."""
        return Controls(*x[self.unknowns.controls])

    def guesses(self, x: np.ndarray) -> dict:
        """Each distinct blade's coordinates ``(K, n)`` in a solution ``x``, by blade index."""
        return {b: self.unknowns.blade_samples(x, i) for i, b in enumerate(self.blades)}

    def targets(self, x: np.ndarray, mu: float, d: np.ndarray | None = None) -> dict:
        """The target quantities a solution ``x`` achieves: thrust (up the shaft) and the mean
        hub loads ``H, Y`` (N, hub frame: x aft, y advancing side), ``Mx, My`` (roll, pitch) and
        ``Q`` (N m, about the hub centre), and the tip deflection's first harmonics as angles
        ``w_tip/R`` (deg, :meth:`_rotor_totals`)."""
        thrust, ct, force, mx, my, torque, b1c, b1s = (np.asarray(v).ravel()
                                                        for v in self.outputs(x, mu, self.design_vector(d)))
        return {"thrust_N": float(thrust[0]), "CT": float(ct[0]), "H_N": float(force[0]), "Y_N": float(force[1]),
                "Mx_Nm": float(mx[0]), "My_Nm": float(my[0]), "Q_Nm": float(torque[0]),
                "beta1c_tip_deg": math.degrees(b1c[0]), "beta1s_tip_deg": math.degrees(b1s[0])}


class TrimmedOutputs:
    """Outputs ``y(x, mu, d)`` of a trim NLP with a design, and their exact derivative in the
    design with the trim held (the implicit function theorem).

    The trim equations ``g(x, mu, d) = 0`` are square (one target per free control), so
    ``dy/dd = y_d - y_x g_x^-1 g_d``.

    Parameters
    ----------
    problem : TrimProblem
        Built with a design.
    outputs : casadi.MX
        A column of expressions of ``problem.symbols`` (x, mu, d).
    """

    def __init__(self, problem: "TrimProblem", outputs: ca.MX) -> None:
        self.problem = problem
        x, mu, d = (problem.symbols[k] for k in ("x", "mu", "d"))
        xs, mus, ds = ca.MX.sym("xs", x.shape[0]), ca.MX.sym("mus"), ca.MX.sym("ds", d.shape[0])
        g = problem.equations(xs, mus, ds)
        if g.shape[0] != x.shape[0]:
            raise ValueError("the trim is not square: its sensitivity needs one target per free control")
        y = ca.Function("trimmed_outputs", [x, mu, d], [outputs])(xs, mus, ds)
        self.jacobians = ca.Function("trimmed_jacobians", [xs, mus, ds],
                                     [ca.jacobian(g, xs), ca.jacobian(g, ds), y, ca.jacobian(y, xs), ca.jacobian(y, ds)])
        self.residual = ca.Function("trim_residual", [xs, mus, ds], [g])
        self._lu = None

    def _newton(self, mu: float, d: np.ndarray, x: np.ndarray) -> np.ndarray | None:
        """The trim from a nearby solution (a design changed a little) by Newton's method with
        the Jacobian of the last :meth:`at` held (chord steps cost one residual each), instead
        of an IPOPT run. None if it does not converge or leaves the bounds."""
        if self._lu is None:
            return None
        for _ in range(NEWTON_STEPS):
            g = np.asarray(self.residual(x, mu, d)).ravel()
            if np.max(np.abs(g)) < NEWTON_TOL:
                inside = np.all(x >= self.problem.lbx) and np.all(x <= self.problem.ubx)
                return x if inside and not self.problem.at_bounds(x) else None
            x = x - scipy.linalg.lu_solve(self._lu, g)
            if not np.all(np.isfinite(x)):
                return None
        return None

    def solve(self, mu: float, d: np.ndarray, x_start: np.ndarray | None = None) -> np.ndarray:
        """The trim solution at ``d``: by Newton from ``x_start`` where that converges, else by IPOPT.

        Raises
        ------
        ConvergenceError
            With IPOPT's status and the constraint violation.
        """
        if x_start is not None:
            x = self._newton(mu, np.asarray(d, dtype=float), np.asarray(x_start, dtype=float))
            if x is not None:
                return x
        self.problem.start_clock()
        x, info = self.problem.solve(mu, x_start, d=d)
        if not info["success"]:
            raise ConvergenceError("trim", info["violation"], f"IPOPT status {info['status']}")
        return x

    def at(self, x: np.ndarray, mu: float, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The outputs at a trim solution ``x`` of ``d`` and their total derivative ``dy/dd``."""
        gx, gd, y, yx, yd = (np.asarray(v) for v in self.jacobians(x, mu, d))
        self._lu = scipy.linalg.lu_factor(gx)
        return y.ravel(), yd - yx @ scipy.linalg.lu_solve(self._lu, gd)


def _solve_with_continuation(problem: TrimProblem, mu: float, progress: Progress) -> tuple[np.ndarray, dict, int]:
    """Solve from zero at ``mu``; on failure continue in mu from a third of it (not after the
    time limit). Returns the last solution, its info and the iterations in all; on failure
    ``x`` is the solution at ``mu`` with the least constraint violation."""
    progress.stage(f"IPOPT from zero controls at mu = {mu:g}")
    problem.start_clock()
    x, info = problem.solve(mu)
    iterations = info["iterations"]
    best = (x, info)
    if not info["success"] and info["status"] != "time limit":
        x = None
        for frac in (1 / 3, 2 / 3, 1.0):
            progress.stage(f"continuation: mu = {frac * mu:.4f}")
            x, info = problem.solve(frac * mu, x)
            iterations += info["iterations"]
            if not info["success"]:
                break
        if frac == 1.0 and info["violation"] < best[1]["violation"]:
            best = (x, info)
    if not info["success"]:
        x, info = best[0], {**best[1], "status": info["status"]}
    return x, info, iterations


def _failure(problem: TrimProblem, x: np.ndarray, info: dict, iterations: int, elapsed: float) -> ConvergenceError:
    """Why a trim failed: IPOPT's status, the residual, the best controls and any control at its bound."""
    status = (f"the time limit of {problem.time_limit:g} s" if info["status"] == "time limit"
              else f"IPOPT status {info['status']}")
    ctrl = problem.controls(x)
    best = ", ".join(f"{name} {math.degrees(getattr(ctrl, name)):.3f}" for name in CONTROL_NAMES)
    bounds = problem.at_bounds(x)
    if info["success"]:  # converged onto a bound: the targets need a control beyond it
        return ConvergenceError("trim", info["violation"],
                                f"IPOPT converged onto a bound of the range a case file accepts: the targets need "
                                f"{' and '.join(bounds)} or beyond; controls {best} deg")
    detail = (f"{status} after {iterations} iterations in {elapsed:.1f} s; best controls {best} deg"
              + (f", at the range a case file accepts: {', '.join(bounds)}" if bounds else ""))
    return ConvergenceError("trim", info["violation"], detail)


def solve_trim(case: Case, spec: TrimSpec, progress: Progress | None = None,
               harmonics: int | None = None, compiled: bool | None = None, max_iter: int = 200,
               time_limit: float = TIME_LIMIT) -> TrimResult:
    """Trim the rotor of ``case`` to ``spec`` from zero controls and zero deflection.

    The blade Functions of the NLP run as compiled C code unless ``compiled`` is False
    (default :func:`symrotor.codegen.compile_default`); the first run of a model structure
    builds it once, in well under a minute, and later runs load it from the cache.

    If IPOPT fails from zero at the case's advance ratio, the trim is continued in mu
    from a third of it. The controls stay within the ranges a case file accepts
    (:data:`CONTROL_BOUNDS`); a solution with a free control at its bound is a failure.

    Raises
    ------
    ConvergenceError
        With the IPOPT status (or the time limit), the constraint violation, the best
        controls found and any control at its bound; within ``time_limit`` seconds of solving.
    KeyboardInterrupt
        On Ctrl-C (or :class:`symrotor.interrupts.Terminated` on SIGTERM), promptly, also
        from inside IPOPT.
    """
    progress = progress or Progress(False)
    with interrupts.recorded(terminate=False):
        progress.stage("building the trim NLP")
        problem = TrimProblem(case, spec, harmonics, compiled, progress.stage, max_iter, time_limit)
        t0 = time.perf_counter()
        x, info, iterations = _solve_with_continuation(problem, case.mu, progress)
    solve_time = time.perf_counter() - t0
    if not info["success"] or problem.at_bounds(x):
        raise _failure(problem, x, info, iterations, solve_time)
    ctrl, lam = problem.controls(x), float(x[problem.unknowns.inflow])
    trimmed = replace(case.replace_controls(ctrl), inflow_model="fixed", fixed_inflow=lam, harmonics=problem.h)
    with compiling(problem.compiled):
        response = solve_periodic(trimmed, guesses=problem.guesses(x))
    # The response as the case was trimmed: its controls, with its own inflow model.
    response = replace(response, case=case.replace_controls(ctrl))
    return TrimResult(ctrl, lam, response, problem.targets(x, case.mu), iterations, info["violation"], solve_time,
                      problem.build_time, info["status"])
