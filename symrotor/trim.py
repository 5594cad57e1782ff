"""Periodic trim: controls, inflow and the periodic response of every blade in one NLP (IPOPT).

Unknowns: each distinct blade's coordinates at the ``K = 2H + 1`` collocation azimuths,
the controls ``theta0, theta1c, theta1s`` (those not fixed) and the inflow ratio lambda.
Equality constraints: the blade residual at every collocation azimuth, the inflow law and
the trim targets. The objective only matters where the targets leave freedom:
``least_control`` minimises ``theta0^2 + theta1c^2 + theta1s^2``, ``least_power`` the
torque coefficient. CasADi supplies the exact constraint Jacobian; IPOPT uses a
limited-memory Hessian (the benchmark in ``studies/benchmarks`` compares the exact one).

Targets (case table ``[trim]``, see ``docs/data.md``):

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

from .blade import build_blade_model
from .cases import Case, Controls
from .conventions import G0
from .errors import ConvergenceError, InputError
from .harmonics import collocation_points, differentiation_matrix
from .inflow import momentum_residual
from .io import Progress
from .response import RotorResponse, _distinct, solve_periodic

CONTROL_NAMES = ("theta0", "theta1c", "theta1s")
THRUST_KINDS = ("gross_mass", "thrust", "CT", "none")
ATTITUDES = ("zero_flapping", "zero_hub_moments", "given_moments", "none")
OBJECTIVES = ("least_control", "least_power")


@dataclass(frozen=True)
class TrimSpec:
    """What to trim to.

    Attributes
    ----------
    thrust : str
        ``"gross_mass"``, ``"thrust"``, ``"CT"`` or ``"none"``.
    value : float
        kg, N or C_T according to ``thrust``.
    attitude : str
        ``"zero_flapping"``, ``"zero_hub_moments"``, ``"given_moments"`` or ``"none"``.
    moments : tuple
        ``(Mx, My)`` in N m for ``"given_moments"``.
    flat_plate_area : float or None
        m^2: a propulsive trim against this airframe drag area.
    fixed : tuple of str
        Controls held at the case's values.
    objective : str
    """

    thrust: str = "none"
    value: float = 0.0
    attitude: str = "none"
    moments: tuple = (0.0, 0.0)
    flat_plate_area: float | None = None
    fixed: tuple = ()
    objective: str = "least_control"

    def n_targets(self) -> int:
        """Number of target equations."""
        att = {"none": 0}.get(self.attitude, 2)
        if self.flat_plate_area is not None:
            return 2 + min(att, 1)
        return (self.thrust != "none") + att

    def check(self, source: str) -> None:
        """Refuse a trim with more targets than free controls."""
        free = 3 - len(self.fixed)
        if self.n_targets() > free:
            raise InputError(source, "trim", f"{self.n_targets()} targets for {free} free controls: over-determined")
        if self.flat_plate_area is not None and self.thrust != "gross_mass":
            raise InputError(source, "trim.flat_plate_area_m2", "a propulsive trim needs thrust = \"gross_mass\"")


@dataclass
class TrimResult:
    """A converged trim.

    Attributes
    ----------
    controls : Controls
    inflow : float
    response : RotorResponse
        The periodic response at the trimmed controls.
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


def _collocation_jacobian_function(n: int, d: np.ndarray, psi: np.ndarray) -> ca.Function:
    """SX Function assembling the exact Jacobian of one blade's collocation residual.

    From the per-sample Jacobians (``A, B, C`` of ``q, q', q''``, and those of the pitch
    and of the air velocity) to ``dR/dvec(q) = A_k delta_kj + D_kj B_k + D2_kj C_k``,
    ``dR/d(controls)``, ``dR/dlambda`` and ``dR/dmu``.
    """
    k = len(psi)
    a, b, c = (ca.SX.sym(nm, n, n * k) for nm in "abc")
    dp, df = ca.SX.sym("dp", n, 3 * k), ca.SX.sym("df", n, 6 * k)
    d2 = d @ d
    rows = []
    for i in range(k):
        blk = slice(i * n, (i + 1) * n)
        row = ca.kron(ca.DM(d[i:i + 1, :]), b[:, blk]) + ca.kron(ca.DM(d2[i:i + 1, :]), c[:, blk])
        row[:, blk] += a[:, blk]
        rows.append(row)
    # d(pitch_k)/d(controls): rows theta, theta', theta''; columns theta0, theta1c, theta1s.
    dctrl = ca.vertcat(*[ca.mtimes(dp[:, 3 * i:3 * i + 3], ca.DM([[1, np.cos(t), np.sin(t)],
                                                                    [0, -np.sin(t), np.cos(t)],
                                                                    [0, -np.cos(t), -np.sin(t)]]))
                         for i, t in enumerate(psi)])
    dlam = ca.vertcat(*[-df[:, 6 * i + 2] for i in range(k)])
    dmu = ca.vertcat(*[df[:, 6 * i] for i in range(k)])
    return ca.Function("collocation_jacobian", [a, b, c, dp, df], [ca.vertcat(*rows), dctrl, dlam, dmu])


class TrimProblem:
    """The trim NLP of one case, built once and solvable for other starts or advance ratios.

    Parameters
    ----------
    case : Case
    spec : TrimSpec
    harmonics : int, optional
        H; default the case's.
    """

    def __init__(self, case: Case, spec: TrimSpec, harmonics: int | None = None,
                 compiled: bool = False, announce=None, max_iter: int = 200) -> None:
        spec.check(case.source)
        self.case, self.spec = case, spec
        self.max_iter = max_iter
        self.h = case.harmonics if harmonics is None else harmonics
        t0 = time.perf_counter()
        self._build()
        self.build_time = time.perf_counter() - t0
        self.codegen = None
        if compiled:
            from .codegen import cache_key, compiled_nlpsol

            rotor = case.rotor
            key = cache_key("trim", rotor.discretisation, [rotor.parameters(b).vector().tolist() for b in self.blades],
                            rotor.force_scale(), rotor.air_density, rotor.radius, rotor.omega, rotor.root_offset,
                            rotor.n_blades, spec, self.h, case.shaft_angle, case.inflow_model, case.fixed_inflow,
                            case.controls)
            self.solver, self.codegen = compiled_nlpsol("trim", self.solver, key, self._opts, announce)

    # -- construction --------------------------------------------------------------
    def _build(self) -> None:
        case, spec, rotor = self.case, self.spec, self.case.rotor
        model = build_blade_model(rotor.discretisation)
        n, h = model.disc.n_dof, self.h
        k = 2 * h + 1
        psi = collocation_points(h)
        d = differentiation_matrix(h)
        first = _distinct(rotor)
        self.blades = sorted(set(first))
        weight = {b: first.count(b) for b in self.blades}
        self.n_q = n * k
        nb = len(self.blades)

        mu = ca.MX.sym("mu")
        x = ca.MX.sym("x", nb * self.n_q + 4)
        qs = [ca.reshape(x[i * self.n_q:(i + 1) * self.n_q], n, k) for i in range(nb)]
        ctrl, lam = x[nb * self.n_q:nb * self.n_q + 3], x[-1]

        cs, sn = np.cos(psi).reshape(1, -1), np.sin(psi).reshape(1, -1)
        pitch = ca.vertcat(ctrl[0] + ctrl[1] * cs + ctrl[2] * sn,
                           -ctrl[1] * sn + ctrl[2] * cs,
                           -(ctrl[1] * cs + ctrl[2] * sn))
        flight = ca.repmat(ca.vertcat(mu, 0, -lam, 0, 0, 0), 1, k)
        psi_row = psi.reshape(1, -1)
        loads_map = model.root_loads.map(k)
        sens_map = model.sensitivities.map(k)
        assemble = _collocation_jacobian_function(n, d, psi)

        residuals, jac_rows = [], []
        totals = {"F": 0, "M": 0, "Mx": 0, "My": 0, "beta1c": 0, "beta1s": 0}
        sl = model.disc.slices()
        e = rotor.root_offset / rotor.radius
        for i, (b, q) in enumerate(zip(self.blades, qs)):
            qd, qdd = ca.mtimes(q, d.T), ca.mtimes(q, (d @ d).T)
            p = rotor.parameters(b).vector()
            args = (q, qd, qdd, pitch, psi_row, flight, p)
            r, a, bq, c, dp, df = sens_map(*args)
            residuals.append(ca.vec(r))
            dq, dctrl, dlam, dmu = assemble(a, bq, c, dp, df)
            row = [ca.MX(self.n_q, self.n_q) if jj != i else dq for jj in range(nb)]
            jac_rows.append((ca.horzcat(*row, dctrl, dlam), dmu))

            f, m = loads_map(*args)
            wgt = weight[b]
            # Mean hub loads over a revolution: each blade contributes the average over its
            # own azimuth (hubloads.py): N_F = -M_y, N_T = M_x, with the offset moment e S_z.
            flap, tors = -m[1, :] + e * f[2, :], m[0, :]
            # Rotating-frame force to H: (F_x cos - F_y sin, F_x sin + F_y cos, F_z).
            totals["F"] += wgt * ca.sum2(ca.vertcat(f[0, :] * cs - f[1, :] * sn, f[0, :] * sn + f[1, :] * cs, f[2, :])) / k
            totals["Mx"] += wgt * ca.sum2(flap * sn + tors * cs) / k
            totals["My"] += wgt * ca.sum2(-flap * cs + tors * sn) / k
            totals["M"] += wgt * ca.sum2(-m[2, :] - e * f[1, :]) / k  # Q = sum N_L + e S_x
            tip = ca.sum1(q[sl["flap"], :])
            totals["beta1c"] += wgt * 2 * ca.sum2(tip * cs) / k / rotor.n_blades
            totals["beta1s"] += wgt * 2 * ca.sum2(tip * sn) / k / rotor.n_blades

        res_all = ca.vertcat(*residuals)
        out_r = ca.MX.sym("out_R", res_all.shape[0])
        jac_fun = ca.Function("jac_colloc_R", [x, mu, out_r],
                              [ca.vertcat(*[jr for jr, _ in jac_rows]), ca.vertcat(*[jm for _, jm in jac_rows])],
                              ["x", "mu", "out_R"], ["jac_R_x", "jac_R_mu"])
        colloc = ca.Function("colloc_R", [x, mu], [res_all], ["x", "mu"], ["R"],
                             {"custom_jacobian": jac_fun, "jac_penalty": 0})

        # Nondimensional loads: forces over m_ref Omega^2 R^2, moments over m_ref Omega^2 R^3.
        fs, ms = rotor.force_scale(), rotor.moment_scale()
        rho_ref = rotor.thrust_reference()
        thrust = totals["F"][2] * fs
        ct = thrust / rho_ref
        inflow_eq = momentum_residual(lam, mu, case.shaft_angle, ct)
        if case.inflow_model == "fixed":
            inflow_eq = lam - case.fixed_inflow
        targets = self._targets(totals, thrust, ct, fs, ms, mu, rho_ref)
        for name in spec.fixed:
            j = CONTROL_NAMES.index(name)
            targets.append(ctrl[j] - getattr(case.controls, name))
        xs, mus = ca.MX.sym("xs", x.shape[0]), ca.MX.sym("mus")
        small = ca.Function("trim_targets", [x, mu], [ca.vertcat(inflow_eq, *targets)])
        g = ca.vertcat(colloc(xs, mus), small(xs, mus))
        if spec.objective == "least_power":
            obj = totals["M"] * ms / (rho_ref * rotor.radius) * 1e3
        else:
            obj = ca.sumsqr(ctrl)
        obj = ca.Function("trim_objective", [x, mu], [obj])(xs, mus)
        self.outputs = ca.Function("trim_outputs", [x, mu], [thrust, ct, totals["F"] * fs, totals["Mx"] * ms,
                                                             totals["My"] * ms, totals["M"] * ms,
                                                             totals["beta1c"], totals["beta1s"]])
        self.n_g = g.shape[0]
        self.n_x = x.shape[0]
        self._opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.tol": 1e-10, "show_eval_warnings": False,
                      "ipopt.constr_viol_tol": 1e-10, "ipopt.max_iter": self.max_iter,
                      "ipopt.hessian_approximation": "limited-memory", "ipopt.sb": "yes"}
        self.solver = ca.nlpsol("trim", "ipopt", {"x": xs, "p": mus, "f": obj * 1e-3, "g": g}, self._opts)

    def _targets(self, totals, thrust, ct, fs, ms, mu, rho_ref):
        spec, case, rotor = self.spec, self.case, self.case.rotor
        out = []
        ref_force = max(rho_ref * 0.005, 1.0)
        ref_moment = ref_force * rotor.radius * 0.1
        weight = spec.value * G0 if spec.thrust == "gross_mass" else None
        if spec.flat_plate_area is not None:
            a = case.shaft_angle
            speed = mu * rotor.omega * rotor.radius / math.cos(a)
            drag = 0.5 * rotor.air_density * speed**2 * spec.flat_plate_area
            f = totals["F"] * fs  # hub frame: H aft, Y, T up the shaft
            out.append((f[0] * math.sin(a) + f[2] * math.cos(a) - weight) / ref_force)  # vertical
            out.append((f[0] * math.cos(a) - f[2] * math.sin(a) + drag) / ref_force)  # horizontal
            lateral_only = True
        else:
            lateral_only = False
            if spec.thrust == "gross_mass":
                out.append((thrust - weight) / ref_force)
            elif spec.thrust == "thrust":
                out.append((thrust - spec.value) / ref_force)
            elif spec.thrust == "CT":
                out.append((ct - spec.value) * 100)
        if spec.attitude == "zero_flapping":
            out += ([] if lateral_only else [totals["beta1c"] * 10]) + [totals["beta1s"] * 10]
        elif spec.attitude in ("zero_hub_moments", "given_moments"):
            mx, my = spec.moments if spec.attitude == "given_moments" else (0.0, 0.0)
            out += [] if lateral_only else [(totals["My"] * ms - my) / ref_moment]
            out += [(totals["Mx"] * ms - mx) / ref_moment]
        return out

    # -- solving -------------------------------------------------------------------
    def solve(self, mu: float, x0: np.ndarray | None = None) -> tuple[np.ndarray, dict]:
        """Solve at advance ratio ``mu`` from ``x0`` (zero controls and deflection by default)."""
        x0 = np.zeros(self.n_x) if x0 is None else x0
        if x0[-1] == 0:
            x0 = x0.copy()
            x0[-1] = 0.05  # a positive inflow keeps sqrt(mu^2 + lambda^2) away from zero
        sol = self.solver(x0=x0, p=mu, lbg=0, ubg=0)
        stats = self.solver.stats()
        x = np.asarray(sol["x"]).ravel()
        viol = float(np.max(np.abs(np.asarray(sol["g"]))))
        return x, {"iterations": stats["iter_count"], "status": stats["return_status"], "violation": viol,
                   "success": stats["success"] and viol < 1e-8}


def solve_trim(case: Case, spec: TrimSpec, progress: Progress | None = None,
               harmonics: int | None = None, compiled: bool = False, max_iter: int = 200) -> TrimResult:
    """Trim the rotor of ``case`` to ``spec`` from zero controls and zero deflection.

    With ``compiled=True`` the NLP runs as C code compiled once and cached on disk
    (:mod:`symrotor.codegen`); the first such run compiles for several minutes.

    If IPOPT fails from zero at the case's advance ratio, the trim is continued in mu
    from a third of it.

    Raises
    ------
    ConvergenceError
        With the IPOPT status and the constraint violation.
    """
    progress = progress or Progress(False)
    progress.stage("building the trim NLP")
    problem = TrimProblem(case, spec, harmonics, compiled, progress.stage, max_iter)
    t0 = time.perf_counter()
    progress.stage(f"IPOPT from zero controls at mu = {case.mu:g}")
    x, info = problem.solve(case.mu)
    iterations = info["iterations"]
    if not info["success"]:
        x = None
        for frac in (1 / 3, 2 / 3, 1.0):
            progress.stage(f"continuation: mu = {frac * case.mu:.4f}")
            x, info = problem.solve(frac * case.mu, x)
            iterations += info["iterations"]
            if not info["success"]:
                break
    solve_time = time.perf_counter() - t0
    if not info["success"]:
        raise ConvergenceError("trim", info["violation"], f"IPOPT status {info['status']}")
    ctrl = Controls(*x[-4:-1])
    lam = float(x[-1])
    thrust, ct, force, mx, my, torque, b1c, b1s = (np.asarray(v).ravel() for v in problem.outputs(x, case.mu))
    trimmed = replace(case.replace_controls(ctrl), inflow_model="fixed", fixed_inflow=lam, harmonics=problem.h)
    # x holds vec(q) of each blade: q is (n, K) column-major, so a segment is K rows of n.
    guesses = {b: x[i * problem.n_q:(i + 1) * problem.n_q].reshape(problem.h * 2 + 1, -1)
               for i, b in enumerate(problem.blades)}
    response = solve_periodic(trimmed, guesses=guesses)
    response.case = case.replace_controls(ctrl)  # the case as trimmed, with its own inflow model
    targets = {"thrust_N": float(thrust[0]), "CT": float(ct[0]), "H_N": float(force[0]), "Y_N": float(force[1]),
               "Mx_Nm": float(mx[0]), "My_Nm": float(my[0]), "Q_Nm": float(torque[0]),
               "beta1c_tip_deg": math.degrees(b1c[0]), "beta1s_tip_deg": math.degrees(b1s[0])}
    return TrimResult(ctrl, lam, response, targets, iterations, info["violation"], solve_time,
                      problem.build_time, info["status"])
