"""Design optimisation of the blades: one IPOPT problem over the trimmed periodic solution.

The unknowns are those of the trim (:class:`symrotor.trim.TrimProblem`: every distinct
blade's coordinates at the collocation azimuths, the controls, the inflow), the design
vector ``d`` (:mod:`symrotor.design`), and for every distinct blade its steady deflection in
vacuum at the trim's collective and its rotating natural modes there: each frequency
``omega_i`` and shape ``phi_i`` with ``(K - omega_i^2 M) phi_i = 0`` and
``phi_i' M phi_i = 1``. The equality constraints are the trim's (blade residuals, inflow
law, targets) and these mode equations; so every derivative the optimiser sees is exact
(CasADi), and keeping a frequency away from the integer harmonics is a bound on an
unknown: each mode stays in the band ``[n + margin, n + 1 - margin]`` per rev it starts in.
The modes are those of ``M q'' + K q = 0`` (the Coriolis coupling of flap and lag left
out, which moves them by under 1 %: the reports give the full gyroscopic frequencies of
:func:`symrotor.modes.natural_modes` beside them). Inequalities: each blade's mass and
first moment within a relative change, each root load's peak within a factor of its
initial peak. The objective (:class:`symrotor.design.DesignGoal`) is the squared amplitude
of one rotor harmonic of the seat accelerations or of the hub loads
(:mod:`symrotor.vibration_objective`), divided by its initial value.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np
import scipy.linalg

from . import interrupts
from .cabin import CabinTransfer
from .cases import Case
from .design import DesignGoal, DesignSpace, blade_mass
from .errors import ConvergenceError
from .hubloads import COMPONENTS, root_components
from .models import build_blade_model
from .modes import in_vacuum, natural_modes, steady_deflection
from .parameters import PARAMETER_NAMES
from .targets import TrimSpec
from .trim import IterationWatch, TrimmedOutputs, TrimProblem
from .vibration_objective import hub_harmonic, output_rows, seat_accelerations

#: IPOPT's tolerance on the scaled objective's optimality and the constraint violation of a success.
OPTIMALITY_TOL = 1e-6
SUCCESS_VIOLATION = 1e-7
#: How far (per rev) a recomputed frequency may lie outside its band at a success: IPOPT's
#: bounds hold to its tolerance.
BAND_SLACK = 1e-6
#: Default iteration cap.
MAX_ITER = 150
#: Wall time a trim of a design may take, s: four distinct blades on a loaded machine take
#: minutes where the shipped rotor's trim takes a second.
DESIGN_TIME_LIMIT = 600.0
_AIR = PARAMETER_NAMES.index("air_density")


@dataclass(frozen=True)
class DesignPoint:
    """One design and what it gives.

    Attributes
    ----------
    values : dict
        Design variables in their fields' units.
    objective : float
        The unscaled objective ((m/s^2)^2 or N^2).
    controls_deg : dict
        theta0, theta1c, theta1s.
    amplitudes : dict
        ``"point.direction"`` (cabin) or hub load name: amplitude of the harmonic, m/s^2 or N (N m).
    frequencies : list of list of float
        Per distinct blade, its rotating frequencies in vacuum per rev (gyroscopic), ascending.
    mass_kg, first_moment_kgm : list of float
        Per distinct blade.
    """

    values: dict
    objective: float
    controls_deg: dict
    amplitudes: dict
    frequencies: list
    mass_kg: list
    first_moment_kgm: list


class OptimizationProblem:
    """The design NLP of a case.

    Parameters
    ----------
    case : Case
    spec : TrimSpec
        The trim targets held.
    space : DesignSpace
    goal : DesignGoal
    transfer : CabinTransfer, optional
        Hub loads to x, y, z of each of the goal's points in turn
        (:func:`symrotor.vibration.transfer_for`; needed for ``goal.objective == "cabin"``).
    compiled : bool, optional
    announce : callable, optional
    max_iter : int
    """

    def __init__(self, case: Case, spec: TrimSpec, space: DesignSpace, goal: DesignGoal,
                 transfer: CabinTransfer | None = None, compiled: bool | None = None, announce=None,
                 max_iter: int = MAX_ITER) -> None:
        self.case, self.space, self.goal = case, space, goal
        self.trim = TrimProblem(case, spec, compiled=compiled, announce=announce, design=space,
                                time_limit=DESIGN_TIME_LIMIT)
        self.model = build_blade_model(case.rotor.discretisation)
        self.max_iter = max_iter
        sym = self.trim.symbols
        self.channels, self.amplitude_sq = self._amplitudes(transfer)
        self.objective = ca.Function("design_objective", [sym["x"], sym["mu"], sym["d"]],
                                     [ca.sum1(self.amplitude_sq)], ["x", "mu", "d"], ["J"])
        self.amplitudes = ca.Function("design_amplitudes", [sym["x"], sym["mu"], sym["d"]],
                                      [ca.sqrt(self.amplitude_sq)], ["x", "mu", "d"], ["amplitude"])
        self.trim_equations = self.trim.equations

    @cached_property
    def trimmed_objective(self) -> TrimmedOutputs:
        """The objective with the trim held, and its exact gradient in ``d`` (built once: its
        Jacobian Functions, and the last Jacobian its chord-Newton re-trims reuse)."""
        sym = self.trim.symbols
        return TrimmedOutputs(self.trim, self.objective(sym["x"], sym["mu"], sym["d"]))

    # -- objective -----------------------------------------------------------------
    def _amplitudes(self, transfer: CabinTransfer | None) -> tuple[list[str], ca.MX]:
        """Names and squared amplitudes of the objective's channels (expressions of x, d)."""
        goal, rotor = self.goal, self.case.rotor
        re, im = hub_harmonic(self.trim, goal.harmonic)
        if goal.objective == "hub":
            names = ["H", "Y", "T", "Mx/R", "My/R", "-Q/R"]
            arm = ca.DM([1, 1, 1, 1 / rotor.radius, 1 / rotor.radius, 1 / rotor.radius])
            return names, (re * arm) ** 2 + (im * arm) ** 2
        if transfer is None:
            raise ValueError("a cabin objective needs the fuselage transfer")
        ar, ai = seat_accelerations(transfer, rotor.omega, goal.harmonic, (re, im))
        wanted = [(p, d) for p in goal.points for d in goal.directions]
        rows = output_rows(goal.points, wanted)
        return [f"{p}.{d}" for p, d in wanted], ar[rows] ** 2 + ai[rows] ** 2

    # -- modes -----------------------------------------------------------------------
    def _vacuum_parameters(self, b: int, d):
        p = self.space.parameters(b, d)
        return ca.vertcat(p[:_AIR], 0, p[_AIR + 1:])

    def _mode_equations(self, x, d, q0s: list, omegas: list, shapes: list) -> list:
        """Steady deflection and mode equations of every distinct blade, at the trim's collective."""
        n = self.model.disc.n_dof
        zero, still = ca.DM.zeros(n), ca.DM.zeros(6)
        theta = x[self.trim.unknowns.controls][0]
        out = []
        for i, b in enumerate(self.trim.blades):
            p = self._vacuum_parameters(b, d)
            r, k, _, m = self.model.jacobians(q0s[i], zero, zero, ca.vertcat(theta, 0, 0), 0, still, p)
            out.append(r)
            for j in range(n):
                phi = shapes[i][:, j]
                out.append(ca.mtimes(k - omegas[i][j] ** 2 * m, phi))
                out.append(ca.mtimes(phi.T, ca.mtimes(m, phi)) - 1)
        return out

    def undamped_modes(self, x: np.ndarray, d: np.ndarray) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Per distinct blade: steady deflection in vacuum, frequencies (per rev) and M-normal shapes."""
        theta = float(x[self.trim.unknowns.controls][0])
        n = self.model.disc.n_dof
        out = []
        for b in self.trim.blades:
            p = in_vacuum(np.asarray(self.space.parameters(b, d)).ravel())
            q0 = steady_deflection(self.model, p, theta)
            _, k, _, m = (np.asarray(v) for v in self.model.jacobians(q0, np.zeros(n), np.zeros(n), [theta, 0, 0], 0,
                                                                       np.zeros(6), p))
            lam, vec = scipy.linalg.eigh(0.5 * (k + k.T), 0.5 * (m + m.T))
            out.append((q0, np.sqrt(np.maximum(lam, 0.0)), vec))
        return out

    def bands(self, frequencies: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The band each frequency (per rev) must stay in: between the integers around it,
        ``margin`` from each."""
        margin = self.goal.frequency_margin
        low = np.floor(frequencies) + margin
        return low, np.floor(frequencies) + 1 - margin

    # -- the NLP -------------------------------------------------------------------------
    def evaluate(self, x: np.ndarray, d: np.ndarray) -> DesignPoint:
        """The design ``d`` with the trim solution ``x``: objective, amplitudes, frequencies, masses."""
        controls = self.trim.controls(x)
        amps = np.asarray(self.amplitudes(x, self.case.mu, d)).ravel()
        freqs, masses, moments = [], [], []
        for b in self.trim.blades:
            p = np.asarray(self.space.parameters(b, d)).ravel()
            freqs.append([float(m.frequency) for m in natural_modes(self.model, p, controls.theta0)])
            mass, moment = blade_mass(self.case.rotor, p)
            masses.append(float(mass))
            moments.append(float(moment))
        return DesignPoint(self.space.values(d), float(self.objective(x, self.case.mu, d)),
                           {k: math.degrees(v) for k, v in vars(controls).items()},
                           dict(zip(self.channels, map(float, amps))), freqs, masses, moments)

    def start(self) -> tuple[np.ndarray, np.ndarray]:
        """The trimmed initial design: ``(x, d)``.

        Raises
        ------
        ConvergenceError
            If the initial design does not trim.
        """
        d0 = self.space.initial
        self.trim.start_clock()
        x, info = self.trim.solve(self.case.mu, d=d0)
        if not info["success"]:
            raise ConvergenceError("trim of the initial design", info["violation"], f"IPOPT status {info['status']}")
        return x, d0

    def _root_load_limits(self, x: np.ndarray, d: np.ndarray) -> tuple[ca.Function, np.ndarray]:
        """Every root load at every sample as a Function of (x, d), and its limit (the factor
        times the component's initial peak over the revolution)."""
        sym = self.trim.symbols
        rows = []
        for f, m in self.trim.loads:
            comps = root_components(f[0, :], f[1, :], f[2, :], m[0, :], m[1, :], m[2, :])
            rows += [comps[c].T for c in COMPONENTS]
        loads = ca.Function("design_root_loads", [sym["x"], sym["mu"], sym["d"]], [ca.vertcat(*rows)])
        values = np.asarray(loads(x, self.case.mu, d)).ravel()
        k = self.trim.unknowns.n_samples
        peaks = np.repeat(np.abs(values.reshape(-1, k)).max(axis=1), k)
        return loads, self.goal.root_load_factor * np.maximum(peaks, 1e-9)

    def build(self, x0: np.ndarray, d0: np.ndarray) -> dict:
        """The NLP about the initial design: its solver, start, bounds and the layout of its unknowns."""
        sym, u, n = self.trim.symbols, self.trim.unknowns, self.model.disc.n_dof
        nb = len(self.trim.blades)
        z_q0, z_om, z_phi = ca.MX.sym("q0", n, nb), ca.MX.sym("omega", n, nb), ca.MX.sym("phi", n * n, nb)
        q0s = [z_q0[:, i] for i in range(nb)]
        omegas = [z_om[:, i] for i in range(nb)]
        shapes = [ca.reshape(z_phi[:, i], n, n) for i in range(nb)]
        modes0 = self.undamped_modes(x0, d0)
        loads, limits = self._root_load_limits(x0, d0)
        j0 = float(self.objective(x0, self.case.mu, d0))
        xs, ds = sym["x"], sym["d"]
        z = ca.vertcat(xs, ds, ca.vec(z_q0), ca.vec(z_om), ca.vec(z_phi))
        mass = [blade_mass(self.case.rotor, self.space.parameters(b, ds)) for b in self.trim.blades]
        mass0 = [blade_mass(self.case.rotor, self.space.parameters(b, d0)) for b in self.trim.blades]
        ratios = ca.vertcat(*[mass[i][k] / float(mass0[i][k]) for i in range(nb) for k in range(2)])
        eq = ca.vertcat(self.trim_equations(xs, sym["mu"], ds), *self._mode_equations(xs, ds, q0s, omegas, shapes))
        g = ca.vertcat(eq, ratios, loads(xs, sym["mu"], ds) / limits)
        n_eq, n_ratio = eq.shape[0], ratios.shape[0]
        change = self.goal.mass_change
        lbg = np.concatenate([np.zeros(n_eq), np.full(n_ratio, 1 - change), -np.ones(g.shape[0] - n_eq - n_ratio)])
        ubg = np.concatenate([np.zeros(n_eq), np.full(n_ratio, 1 + change), np.ones(g.shape[0] - n_eq - n_ratio)])
        f = self.objective(xs, sym["mu"], ds) / max(j0, 1e-300)
        watch = IterationWatch(z.shape[0], g.shape[0], 1)
        opts = self.trim.nlp_options(watch)
        opts.update({"ipopt.tol": OPTIMALITY_TOL, "ipopt.constr_viol_tol": 1e-9, "ipopt.max_iter": self.max_iter})
        solver = ca.nlpsol("design", "ipopt", {"x": z, "p": sym["mu"], "f": f, "g": g}, opts)
        lo_d, hi_d = self.space.bounds()
        om0 = np.column_stack([m[1] for m in modes0])
        lo_w, hi_w = self.bands(om0)
        lbz = np.concatenate([self.trim.lbx, lo_d, np.full(n * nb, -np.inf), lo_w.T.ravel(), np.full(n * n * nb, -np.inf)])
        ubz = np.concatenate([self.trim.ubx, hi_d, np.full(n * nb, np.inf), hi_w.T.ravel(), np.full(n * n * nb, np.inf)])
        z0 = np.concatenate([x0, d0, np.concatenate([m[0] for m in modes0]), om0.T.ravel(),
                             np.concatenate([m[2].ravel(order="F") for m in modes0])])
        return {"solver": solver, "watch": watch, "z0": z0, "lbz": lbz, "ubz": ubz, "lbg": lbg, "ubg": ubg,
                "n_x": u.size, "n_d": self.space.size, "j0": j0, "g": ca.Function("design_g", [z, sym["mu"]], [g]),
                "f": ca.Function("design_f", [z, sym["mu"]], [f]), "z": z, "n_eq": n_eq}


@dataclass(frozen=True)
class OptimizationResult:
    """The outcome of :func:`optimise`.

    Attributes
    ----------
    initial, final : DesignPoint
    status : str
        IPOPT's return status.
    success : bool
    iterations : int
    solve_time_s, build_time_s : float
    violation : float
        Largest violation of the constraints at the final design.
    bands : list
        Per distinct blade, ``(low, high)`` per undamped mode: the band it was kept in, per rev.
    undamped_initial, undamped_final : list
        Per distinct blade, the undamped frequencies the constraint holds, per rev, computed
        at the initial and final designs (a final one outside its band is not a success).
    multipliers : dict
        ``lam_g`` and ``lam_x`` of the final point (for checks of the KKT conditions).
    z : numpy.ndarray
        The final unknowns.
    x, d : numpy.ndarray
        The trim solution and design of the final point.
    """

    initial: DesignPoint
    final: DesignPoint
    status: str
    success: bool
    iterations: int
    solve_time_s: float
    build_time_s: float
    violation: float
    bands: list
    undamped_initial: list
    undamped_final: list
    multipliers: dict
    z: np.ndarray
    x: np.ndarray
    d: np.ndarray


def optimise(problem: OptimizationProblem, progress=None) -> OptimizationResult:
    """Solve the design NLP from the trimmed initial design.

    Raises
    ------
    ConvergenceError
        If the initial design does not trim.
    KeyboardInterrupt
        On Ctrl-C, from inside IPOPT at its next iteration.
    """
    say = progress.stage if progress is not None else (lambda _text: None)
    t0 = time.perf_counter()
    say("trimming the initial design")
    x0, d0 = problem.start()
    say("building the design NLP")
    nlp = problem.build(x0, d0)
    build = time.perf_counter() - t0
    say("IPOPT on the design")
    t1 = time.perf_counter()
    with interrupts.deferred():
        sol = nlp["solver"](x0=nlp["z0"], p=problem.case.mu, lbx=nlp["lbz"], ubx=nlp["ubz"], lbg=nlp["lbg"],
                            ubg=nlp["ubg"])
    interrupts.check()
    solve = time.perf_counter() - t1
    stats = nlp["solver"].stats()
    z = np.asarray(sol["x"]).ravel()
    g = np.asarray(sol["g"]).ravel()
    viol = float(max(np.max(np.maximum(nlp["lbg"] - g, 0)), np.max(np.maximum(g - nlp["ubg"], 0))))
    n_x, n_d = nlp["n_x"], nlp["n_d"]
    x, d = z[:n_x], z[n_x:n_x + n_d]
    nb, n = len(problem.trim.blades), problem.model.disc.n_dof
    om = z[n_x + n_d + n * nb:n_x + n_d + 2 * n * nb].reshape(nb, n)
    lo, hi = nlp["lbz"][n_x + n_d + n * nb:n_x + n_d + 2 * n * nb], nlp["ubz"][n_x + n_d + n * nb:n_x + n_d + 2 * n * nb]
    bands = [[(float(a), float(b)) for a, b in zip(lo[i * n:(i + 1) * n], hi[i * n:(i + 1) * n])] for i in range(nb)]
    initial_modes = problem.undamped_modes(x0, d0)
    # The frequencies recomputed at the final design, not the NLP's unknowns: each in its band,
    # and the unknowns the same eigenvalues (two unknown pairs settled on one eigenpair would
    # leave a real mode untracked, maybe outside its band; orthogonality constraints would make
    # the mode equations redundant, so this is checked after the solve).
    final_modes = [m[1] for m in problem.undamped_modes(x, d)]
    in_bands = all(lo_i - BAND_SLACK <= w <= hi_i + BAND_SLACK for f, band in zip(final_modes, bands)
                   for w, (lo_i, hi_i) in zip(f, band))
    tracked = all(np.allclose(np.sort(o), f, rtol=0, atol=BAND_SLACK) for o, f in zip(om, final_modes))
    in_bands = in_bands and tracked
    return OptimizationResult(
        problem.evaluate(x0, d0), problem.evaluate(x, d), stats["return_status"],
        bool(stats["success"]) and viol < SUCCESS_VIOLATION and in_bands, stats["iter_count"], solve, build, viol,
        bands, [m[1].tolist() for m in initial_modes], [f.tolist() for f in final_modes],
        {"lam_g": np.asarray(sol["lam_g"]).ravel(), "lam_x": np.asarray(sol["lam_x"]).ravel(), "nlp": nlp}, z, x, d)


def reduced_gradient(problem: OptimizationProblem, d: np.ndarray, x_start: np.ndarray | None = None) -> tuple:
    """The trimmed objective ``J(x(d), d)`` and its exact gradient in ``d`` (:class:`TrimmedOutputs`).

    Returns
    -------
    J : float
    gradient : numpy.ndarray
        (n_d,)
    x : numpy.ndarray
        The trim solution at ``d``.
    """
    trimmed = problem.trimmed_objective
    x = trimmed.solve(problem.case.mu, d, x_start)
    j, grad = trimmed.at(x, problem.case.mu, d)
    return float(j.item()), grad.ravel(), x
