"""Steady periodic response of every blade for prescribed controls (time-spectral collocation).

Each blade's coordinates are sampled at ``K = 2H + 1`` equally spaced azimuths of its own
revolution; rates come from the spectral differentiation matrix ``D``
(``q' = Omega D q``, ``q'' = Omega^2 D^2 q``), and the blade residual must vanish at every
sample. Newton's method with the exact CasADi Jacobians solves the ``K n`` equations of
each blade; the blades are coupled only through the uniform inflow, which a secant
iteration on the momentum equation (:func:`symrotor.inflow.solve_momentum`)

    lambda = mu tan(alpha_s) + C_T / (2 sqrt(mu^2 + lambda^2))

settles. A symmetric rotor's blades are identical functions of their own azimuth, so only
distinct blades are solved. The number of harmonics is checked by re-solving with two more.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import casadi as ca
import numpy as np

from .models import build_blade_model
from .blade_functions import BladeFunctions
from .cases import Case
from .codegen import compile_default
from .errors import ConvergenceError, iteration_failure
from .gust import steady_flight
from .harmonics import collocation_points, differentiation_matrix, padded_harmonics
from .hubloads import contributions, hub_harmonics, mean_hub_loads, paper_components
from .inflow import hover_estimate, solve_momentum
from .io import Progress


@dataclass(frozen=True)
class BladeResponse:
    """Periodic response of one blade, sampled at its own collocation azimuths.

    Attributes
    ----------
    psi : numpy.ndarray
        The blade's azimuths, rad, shape (K,).
    q, qd, qdd : numpy.ndarray
        Coordinates and their rates per tau, shape (K, n).
    force, moment : numpy.ndarray
        Root loads on the hub by force summation, rotating frame, N and N m, (K, 3).
    modal_moment, modal_shear : numpy.ndarray
        Root moment and transverse shear from the elastic curvatures, N m and N, (K, 3).
    iterations : int
        Newton iterations of the last solve.
    residual : float
        Infinity norm of the residual reached (nondimensional).
    """

    psi: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    modal_moment: np.ndarray
    modal_shear: np.ndarray
    iterations: int
    residual: float

    def root_harmonics(self, n_max: int, method: str = "summation") -> dict[str, np.ndarray]:
        """Complex harmonics of the paper's root loads (:mod:`symrotor.hubloads`)."""
        if method == "summation":
            comps = paper_components(self.force, self.moment)
        else:
            force = self.force.copy()
            force[:, 1:] = self.modal_shear[:, 1:]  # tension stays from force summation
            comps = paper_components(force, self.modal_moment)
        return {c: padded_harmonics(v, n_max) for c, v in comps.items()}


@dataclass(frozen=True)
class RotorResponse:
    """Periodic response of the rotor.

    Attributes
    ----------
    case : Case
    harmonics : int
        Harmonics of the collocation.
    inflow : float
        Total inflow ratio lambda.
    ct : float
        Thrust coefficient ``T / (rho pi R^2 (Omega R)^2)``.
    blades : list of BladeResponse
        One per blade (identical blades share one object).
    harmonic_change : float or None
        Largest relative change of the hub-load harmonics (up to 2N+1) and C_T when two
        harmonics are added; None when not checked.
    """

    case: Case
    harmonics: int
    inflow: float
    ct: float
    blades: list
    harmonic_change: float | None = None

    @property
    def n_max(self) -> int:
        """Highest harmonic reported: 2N + 1 (harmonics above H are zero)."""
        return 2 * self.case.rotor.n_blades + 1

    def hub_harmonics(self, with_torsion: bool = True, method: str = "summation") -> dict[str, np.ndarray]:
        """Complex harmonics of T, H, Y (N) and Mx, My, Q (N m), 0..2N+1.

        Hub frame H (x aft, y advancing side, z up), loads the rotor exerts on the hub,
        moments about the hub centre, ``Q`` the torque the shaft supplies
        (:mod:`symrotor.hubloads`); phases as in :mod:`symrotor.harmonics`, blade 1's azimuth.
        """
        roots = [b.root_harmonics(max(self.harmonics, self.n_max + 1), method) for b in self.blades]
        return hub_harmonics(roots, self.case.rotor.root_offset, self.n_max, with_torsion)

    def hub_contributions(self, with_torsion: bool = True) -> dict:
        """Each hub-load harmonic split into blade-root-load harmonics (:func:`contributions`)."""
        roots = [b.root_harmonics(max(self.harmonics, self.n_max + 1)) for b in self.blades]
        return contributions(roots, self.case.rotor.root_offset, self.n_max, with_torsion)


#: The blade Functions of the periodic solver, the trim and Floquet: one compiled set serves
#: all three (the sensitivities carry the Jacobians the solver needs and those of the trim).
PERIODIC_FUNCTIONS = ("sensitivities", "root_loads", "root_loads_modal")


@lru_cache(maxsize=8)
def _mapped(model: BladeFunctions, k: int, compiled: bool) -> tuple[ca.Function, ca.Function, ca.Function]:
    """The blade Functions mapped over K collocation points (the fast path: :meth:`BladeFunctions.fast`)."""
    fast = model.fast(PERIODIC_FUNCTIONS, compiled)
    return fast["sensitivities"].map(k), fast["root_loads"].map(k), fast["root_loads_modal"].map(k)


@lru_cache(maxsize=16)
def collocation_jacobian(n: int, n_harmonics: int, spin: float = 1.0) -> ca.Function:
    """The exact Jacobian of one blade's stacked collocation residual, as an SX Function.

    ``collocation_jacobian(a, b, c) -> dR/dvec(q)`` with ``a, b, c`` the per-sample
    Jacobians ``dR/dq, dR/dq', dR/dq''`` side by side, (n, n K) each, and the Jacobian
    ``A_k delta_kj + spin D_kj B_k + spin^2 D2_kj C_k`` (K n, K n) of the residuals at the
    ``K = 2H + 1`` samples with respect to the samples' coordinates. The periodic solver
    evaluates it with numbers; the trim embeds it in its NLP.
    """
    d = differentiation_matrix(n_harmonics)
    k = len(d)
    d1, d2 = spin * d, spin**2 * (d @ d)
    a, b, c = (ca.SX.sym(nm, n, n * k) for nm in "abc")
    rows = []
    for i in range(k):
        blk = slice(i * n, (i + 1) * n)
        row = ca.kron(ca.DM(d1[i:i + 1, :]), b[:, blk]) + ca.kron(ca.DM(d2[i:i + 1, :]), c[:, blk])
        row[:, blk] += a[:, blk]
        rows.append(row)
    return ca.Function("collocation_jacobian", [a, b, c], [ca.vertcat(*rows)], ["a", "b", "c"], ["dR_dq"])


def solve_blade(model: BladeFunctions, p: np.ndarray, pitch: np.ndarray, flight: np.ndarray,
                n_harmonics: int, q0: np.ndarray | None = None, tol: float = 1e-10,
                max_iter: int = 30, spin: float = 1.0) -> tuple[np.ndarray, int, float]:
    """Periodic response of one blade by Newton's method on the collocation equations.

    Parameters
    ----------
    model : BladeFunctions
    p : numpy.ndarray
        Blade parameters.
    pitch : numpy.ndarray
        ``(K, 3)`` pitch and its rates at the collocation azimuths.
    flight : numpy.ndarray
        ``(K, 6)`` air velocity at the hub and its rate (:mod:`symrotor.blade_functions`).
    n_harmonics : int
        H, so K = 2H + 1.
    q0 : numpy.ndarray, optional
        Starting guess (K, n); zero by default.
    tol : float
        Tolerance on the residual's infinity norm.
    spin : float
        Rotor speed over Omega_ref.

    Returns
    -------
    q : numpy.ndarray
        (K, n) coordinates.
    iterations : int
    residual : float

    Raises
    ------
    ConvergenceError
        With the residual reached.
    """
    k = 2 * n_harmonics + 1
    n = model.disc.n_dof
    psi = collocation_points(n_harmonics)
    d = differentiation_matrix(n_harmonics)
    d2 = d @ d
    jac_fun = _mapped(model, k, compile_default())[0]
    assemble = collocation_jacobian(n, n_harmonics, spin)
    q = np.zeros((k, n)) if q0 is None else np.array(q0, dtype=float)
    residuals = []
    for it in range(max_iter + 1):
        qd, qdd = spin * d @ q, spin**2 * d2 @ q
        r, a, b, c = (np.asarray(x) for x in jac_fun(q.T, qd.T, qdd.T, pitch.T, psi, flight.T, p)[:4])
        r = r.T.ravel()
        residuals.append(float(np.max(np.abs(r))))
        if not np.isfinite(residuals[-1]):
            break
        if residuals[-1] < tol:
            return q, it, residuals[-1]
        if it == max_iter:
            break
        step = _solve(np.asarray(assemble(a, b, c)), r)
        if step is None:
            raise ConvergenceError("periodic blade response", residuals[-1], f"singular Jacobian at Newton iteration {it}")
        q = q - step.reshape(k, n)
    raise iteration_failure("periodic blade response", residuals, f"{max_iter} Newton iterations, H = {n_harmonics}")


def _solve(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray | None:
    """``matrix^-1 rhs``, or None for a singular matrix."""
    try:
        return np.linalg.solve(matrix, rhs)
    except np.linalg.LinAlgError:
        return None


def _blade_response(model, p, pitch, flight, h, q, it, res, rotor) -> BladeResponse:
    k = 2 * h + 1
    psi = collocation_points(h)
    d = differentiation_matrix(h)
    qd, qdd = d @ q, d @ d @ q
    _, loads, modal = _mapped(model, k, compile_default())
    f, m = (np.asarray(x).T for x in loads(q.T, qd.T, qdd.T, pitch.T, psi, flight.T, p))
    mm, ms = (np.asarray(x).T for x in modal(q.T, pitch.T, p))
    fs, ms_ = rotor.force_scale(), rotor.moment_scale()
    return BladeResponse(psi, q, qd, qdd, f * fs, m * ms_, mm * ms_, ms * fs, it, res)


def _steady_flight(case: Case, lam: float, k: int) -> np.ndarray:
    """The air-velocity input at ``k`` azimuths of steady flight at inflow ``lam``, (k, 6)."""
    return np.tile(np.array(steady_flight(case.mu, lam)), (k, 1))


def rotor_thrust_coefficient(case: Case, blades: list) -> float:
    """C_T of the mean thrust of every blade's periodic response."""
    shares = [(1, paper_components(b.force, b.moment), b.psi) for b in blades]
    return case.rotor.thrust_coefficient(float(mean_hub_loads(shares, case.rotor.root_offset)["T"]))


def _solve_all(case: Case, h: int, lam: float, guesses: dict) -> tuple[float, list]:
    """Solve every distinct blade at inflow ``lam``; return C_T and the blade responses."""
    rotor = case.rotor
    model = build_blade_model(rotor.discretisation)
    psi = collocation_points(h)
    pitch = case.controls.pitch(psi)
    flight = _steady_flight(case, lam, len(psi))
    first = rotor.distinct_blades()
    solved = {}
    for i, j in enumerate(first):
        if j != i:
            continue
        p = rotor.parameters(i).vector()
        q, it, res = solve_blade(model, p, pitch, flight, h, guesses.get(i), case.tolerance)
        guesses[i] = q
        solved[i] = _blade_response(model, p, pitch, flight, h, q, it, res, rotor)
    blades = [solved[j] for j in first]
    return rotor_thrust_coefficient(case, blades), blades


def is_steady(case: Case) -> bool:
    """Hover without cyclic pitch: every blade's response is constant (one sample, H = 0)."""
    return case.mu == 0 and case.controls.theta1c == 0 and case.controls.theta1s == 0


def solve_periodic(case: Case, harmonics: int | None = None, progress: Progress | None = None,
                   tol_inflow: float = 1e-10, max_inflow_iter: int = 30,
                   guesses: dict | None = None) -> RotorResponse:
    """Periodic response of the rotor for the case's controls, with its inflow.

    Parameters
    ----------
    case : Case
    harmonics : int, optional
        H; default the case's.
    progress : Progress, optional
    tol_inflow : float
        Tolerance on the momentum-equation residual.
    guesses : dict, optional
        Starting coordinates (K, n) by blade index.

    Raises
    ------
    ConvergenceError
        If a blade or the inflow iteration does not converge.
    """
    h = (0 if is_steady(case) else case.harmonics) if harmonics is None else harmonics
    progress = progress or Progress(False)
    # Starting guesses only where they sample the same number of azimuths.
    guesses = {i: g for i, g in (guesses or {}).items() if np.shape(g)[0] == 2 * h + 1}
    if case.inflow_model == "fixed":
        lam = case.fixed_inflow
        ct, blades = _solve_all(case, h, lam, guesses)
        return RotorResponse(case, h, lam, ct, blades)
    rotor = case.rotor
    lam0 = hover_estimate(case.mu, case.shaft_angle, rotor.solidity * rotor.base_blade.lift_slope, case.controls.theta0)
    lam, ct, blades = solve_momentum(lambda x: _solve_all(case, h, x, guesses), case.mu, case.shaft_angle,
                                     lam0, tol_inflow, max_inflow_iter, progress.stage)
    return RotorResponse(case, h, lam, ct, blades)


def harmonic_change(coarse: RotorResponse, fine: RotorResponse) -> float:
    """Largest relative change of the hub-load harmonics (up to 2N+1) and of C_T."""
    a, b = coarse.hub_harmonics(), fine.hub_harmonics()
    worst = abs(coarse.ct - fine.ct) / abs(fine.ct) if fine.ct else 0.0
    for key in a:
        n = min(len(a[key]), len(b[key]))
        ref = max(np.max(np.abs(b[key][:n])), 1e-12)
        worst = max(worst, float(np.max(np.abs(a[key][:n] - b[key][:n])) / ref))
    return worst


def solve_checked(case: Case, progress: Progress | None = None, guesses: dict | None = None) -> RotorResponse:
    """:func:`solve_periodic` with the harmonic count checked against H + 2."""
    progress = progress or Progress(False)
    progress.stage(f"periodic response, H = {case.harmonics}")
    base = solve_periodic(case, progress=progress, guesses=guesses)
    progress.stage(f"harmonic check, H = {case.harmonics + 2}")
    finer = solve_periodic(case, harmonics=case.harmonics + 2, progress=progress)
    return replace(base, harmonic_change=harmonic_change(base, finer))
