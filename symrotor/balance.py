"""Rotor track and balance: per-blade adjustments that cancel the 1/rev cabin vibration of a
rotor whose blades differ, and the identification of the blade that is off.

The 1/rev seat accelerations ``a_c`` (complex, at chosen points and directions) of each
flight condition c are functions of the blades' adjustments ``u`` with the trim held.
The influence-coefficient method linearises them about the rotor as it is,
``a_c(u) = a_c0 + C_c u``, and takes the least-squares adjustment over all conditions
together (the smallest one: adjusting every blade alike changes no 1/rev load, so that
part is left out). Here ``C_c`` is exact: the derivative of the trimmed periodic solution
(:class:`symrotor.trim.TrimmedOutputs`), not a difference of flight tests or of solves.
A full nonlinear trim of the adjusted rotor at each condition confirms the result.

The adjustments a mechanic can make (:data:`ADJUSTMENTS`): the pitch-link length, as a
pitch offset of the blade (deg); the trim tab, as the section pitching-moment coefficient
over the tab's span; a balance weight (kg) at the rotor's first ``[[masses]]`` station. The inverse problem (:func:`identify`) fits one blade's
error of one kind (lift slope, pitch, mass) to measured 1/rev accelerations by
Gauss-Newton on the same exact derivatives, for every blade and kind, and ranks the
hypotheses by their residual.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np
import scipy.optimize

from .cabin import CabinTransfer
from .cases import Case
from .design import DesignSpace, design_field, parse_variables
from .errors import InputError
from .targets import TrimSpec
from .optimize import DESIGN_TIME_LIMIT
from .trim import TrimmedOutputs, TrimProblem
from .vibration_objective import hub_harmonic, output_rows, seat_accelerations

#: Mechanic's adjustments: the design field each is, its range and whether that is a factor
#: of the blade's value (else a change, in the field's unit).
ADJUSTMENTS = {"pitch": ("pitch_offset_deg", -2.0, 2.0, False), "tab": ("tab_cm0", -0.02, 0.02, False),
               "weight": ("masses[0].mass", -1.0, 1.0, False)}
#: Blade errors the identification can fit (and that :func:`balance` can undo, to check it).
ERRORS = {"lift_slope": ("lift_slope", 0.8, 1.2, True), "pitch": ("pitch_offset_deg", -3.0, 3.0, False),
          "mass": ("mass_per_length", 0.8, 1.2, True)}
#: Every kind :func:`balance` accepts (a mechanic's adjustment where the names coincide).
KINDS = {**ERRORS, **ADJUSTMENTS}
#: Gauss-Newton of the identification: largest iterations and the step that ends it.
GN_MAX_ITER = 12
GN_STEP_TOL = 1e-10
#: Weight of the smallest-adjustment term of the least squares, relative to the largest
#: singular value of the influence coefficients (:func:`_least_squares`).
TIKHONOV = 0.05


def _per_blade(case: Case, field: str, low: float, high: float, relative: bool) -> list[dict]:
    """A ``[[design.variables]]`` table per blade for ``field``; ``relative`` bounds are factors."""
    tables = []
    ref = design_field(case.source, "--adjust", field, case.rotor)
    for b, blade in enumerate(case.rotor.blades):
        init = ref.value(blade)
        lo, hi = (init * low, init * high) if relative else (init + low, init + high)
        if field.startswith("masses"):  # a weight can be taken off only down to none
            lo = max(lo, 0.0)
        tables.append({"field": field, "blades": [b + 1], "lower": min(lo, hi), "upper": max(lo, hi)})
    return tables


class Condition:
    """One flight condition of a balance: the trimmed 1/rev seat accelerations and their
    exact derivatives in the adjustments.

    Parameters
    ----------
    case : Case
    spec : TrimSpec
    space : DesignSpace
        The adjustments (per blade).
    transfer : CabinTransfer
        x, y, z of each of ``points`` in turn (:func:`symrotor.vibration.transfer_for`).
    points, directions : tuple of str
    compiled : bool, optional
    """

    def __init__(self, case: Case, spec: TrimSpec, space: DesignSpace, transfer: CabinTransfer, points: tuple,
                 directions: tuple, compiled: bool | None = None) -> None:
        self.case = case
        self.trim = TrimProblem(case, spec, compiled=compiled, design=space, time_limit=DESIGN_TIME_LIMIT)
        re, im = seat_accelerations(transfer, case.rotor.omega, 1, hub_harmonic(self.trim, 1))
        rows = output_rows(points, [(p, d) for p in points for d in directions])
        self.outputs = TrimmedOutputs(self.trim, ca.vertcat(re[rows], im[rows]))
        self.n_out = len(rows)
        self._x = None

    def at(self, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Complex 1/rev accelerations (m/s^2, fuselage axes x aft, y to the advancing side, z up;
        phase of blade 1's azimuth) at the design ``d`` and their derivative (n_out, n_d)."""
        self._x = self.outputs.solve(self.case.mu, d, self._x)
        y, dy = self.outputs.at(self._x, self.case.mu, d)
        k = self.n_out
        return y[:k] + 1j * y[k:], dy[:k] + 1j * dy[k:]


def _realified(blocks: list[np.ndarray]) -> np.ndarray:
    stacked = np.concatenate(blocks)
    return np.concatenate([stacked.real, stacked.imag])


def _least_squares(a0: list, jac: list, columns: np.ndarray, bounds: tuple) -> np.ndarray:
    """The adjustment (in ``columns`` only, within ``bounds``) minimising ``sum |a0 + C u|^2``.

    Adjusting every blade alike changes no 1/rev load, and an adjustment pattern with no
    first cyclic component (on four blades: 1 and 3 against 2 and 4) changes it only through
    the blades' own dissimilarity, a second-order effect that a linear step misjudges: the
    least-squares problem is ill-conditioned. A Tikhonov term of weight lambda =
    :data:`TIKHONOV` times the largest singular value shrinks each direction of singular value
    sigma by sigma^2 / (sigma^2 + lambda^2): the strongest by 0.25 %, one at a fifth of it by
    6 %, the weak ones above to nothing. ``refine`` steps remove the shrinkage that matters.
    """
    u = np.zeros(jac[0].shape[1])
    a = np.concatenate([np.vstack([j.real for j in jac]), np.vstack([j.imag for j in jac])])[:, columns]
    b = -_realified(a0)
    weight = TIKHONOV * np.linalg.norm(a, 2)
    a = np.vstack([a, weight * np.eye(len(columns))])
    b = np.concatenate([b, np.zeros(len(columns))])
    u[columns] = scipy.optimize.lsq_linear(a, b, bounds=(bounds[0][columns], bounds[1][columns]),
                                           method="bvls", tol=1e-14).x
    return u


@dataclass(frozen=True)
class BalanceResult:
    """The outcome of :func:`balance`.

    Attributes
    ----------
    conditions : list of str
        E.g. ``"mu 0.15"``.
    outputs : list of str
        ``point.direction`` of the accelerations.
    adjustments : dict
        By adjustment kind, the per-blade change (its field's unit; pitch in deg).
    before, predicted, after : list of list of complex
        Per condition, the 1/rev accelerations (m/s^2): as the rotor is, the linear
        prediction with every adjustment, and the nonlinear trim of the adjusted rotor.
    by_kind : dict
        Per adjustment kind alone: ``{"adjustment": [...], "after": [[...]]}`` (confirmed).
    space : DesignSpace
        The adjustments as design variables, and ``d`` the balanced rotor's design vector.
    controls_deg : list of dict
        Per condition, the controls the adjusted rotor is trimmed to (theta0, theta1c, theta1s).
    """

    conditions: list
    outputs: list
    adjustments: dict
    before: list
    predicted: list
    after: list
    by_kind: dict
    space: DesignSpace
    d: np.ndarray
    controls_deg: list

    def removed(self, after: list) -> list[float]:
        """Per condition, the share of the r.m.s. 1/rev acceleration removed (1 = all)."""
        return [1 - float(np.linalg.norm(a) / np.linalg.norm(b)) if np.linalg.norm(b) else 0.0
                for a, b in zip(after, self.before)]


def conditions_at(case: Case, mus: list[float]) -> list[Case]:
    """The case at each advance ratio of ``mus`` (everything else as in the case)."""
    return [replace(case, mu=float(mu)) for mu in mus]


def balance(case: Case, spec: TrimSpec, mus: list[float], kinds: list[str], transfer: CabinTransfer,
            points: tuple, directions: tuple = ("z",), refine: int = 0, compiled: bool | None = None,
            progress=None) -> BalanceResult:
    """Per-blade adjustments that minimise the 1/rev seat accelerations over several advance ratios.

    Parameters
    ----------
    case : Case
        The rotor as it is (its blades may differ).
    spec : TrimSpec
        The trim held at every condition.
    mus : list of float
        Advance ratios of the conditions.
    kinds : list of str
        Adjustments allowed, from :data:`ADJUSTMENTS` (or :data:`ERRORS`, to undo an error).
    transfer, points, directions
        As :class:`Condition`.
    refine : int
        Gauss-Newton steps after the influence-coefficient step, each with the exact
        influence coefficients of the adjusted rotor (0: the standard one-step method).

    Raises
    ------
    InputError
        For an adjustment that is not in :data:`ADJUSTMENTS`.
    """
    say = progress.stage if progress is not None else (lambda _t: None)
    for kind in kinds:
        if kind not in KINDS:
            raise InputError("argument", "--adjust", f"unknown adjustment '{kind}'; allowed: {', '.join(ADJUSTMENTS)}")
    tables = [t for kind in kinds for t in _per_blade(case, *KINDS[kind])]
    space = DesignSpace(case.rotor, parse_variables("balance", tables, case.rotor))
    conds = [Condition(c, spec, space, transfer, points, directions, compiled) for c in conditions_at(case, mus)]
    d0 = space.initial
    a0, jac = [], []
    for c in conds:
        say(f"influence coefficients at mu = {c.case.mu:g}")
        a, da = c.at(d0)
        a0.append(a)
        jac.append(da)
    n = case.rotor.n_blades
    everything = np.arange(space.size)
    lo, hi = space.bounds()
    limits = (lo - d0, hi - d0)
    u = _least_squares(a0, jac, everything, limits)
    predicted = [a + j @ u for a, j in zip(a0, jac)]
    say("confirming with the adjusted rotor")
    pairs = [c.at(d0 + u) for c in conds]
    for _ in range(refine):
        u = u + _least_squares([p[0] for p in pairs], [p[1] for p in pairs], everything,
                               (limits[0] - u, limits[1] - u))
        pairs = [c.at(d0 + u) for c in conds]
    after = [p[0] for p in pairs]
    controls = [{k: math.degrees(v) for k, v in vars(c.trim.controls(c._x)).items()} for c in conds]
    by_kind = {}
    for k, kind in enumerate(kinds):
        cols = everything[k * n:(k + 1) * n]
        if len(kinds) == 1:  # the one kind alone is the whole result
            uk, after_k = u, after
        else:
            uk = _least_squares(a0, jac, cols, limits)
            after_k = [c.at(d0 + uk)[0] for c in conds]
        by_kind[kind] = {"adjustment": (uk[cols] * space.scales()[cols]).tolist(), "after": [a.tolist() for a in after_k]}
    scale = space.scales()
    adjustments = {kind: (u[k * n:(k + 1) * n] * scale[k * n:(k + 1) * n]).tolist() for k, kind in enumerate(kinds)}
    return BalanceResult([f"mu {m:g}" for m in mus], [f"{p}.{d}" for p in points for d in directions], adjustments,
                         [a.tolist() for a in a0], [a.tolist() for a in predicted], [a.tolist() for a in after],
                         by_kind, space, d0 + u, controls)


@dataclass(frozen=True)
class Hypothesis:
    """One blade with one kind of error that explains the measurements.

    Attributes
    ----------
    blade : int
        1-based.
    kind : str
        From :data:`ERRORS`.
    value : float
        The fitted value of the field (its unit), and ``nominal`` the others' value.
    residual : float
        r.m.s. misfit over r.m.s. measurement.
    iterations : int
        Gauss-Newton steps (0: the linear fit only).
    converged : bool
        Whether the Gauss-Newton fit met its step tolerance inside the range searched.
    """

    blade: int
    kind: str
    value: float
    nominal: float
    residual: float
    iterations: int
    converged: bool = False

    @property
    def error(self) -> float:
        """The blade's deviation: relative for lift slope and mass, deg for pitch."""
        return self.value - self.nominal if self.kind == "pitch" else self.value / self.nominal - 1


def identify(case: Case, spec: TrimSpec, mus: list[float], measured: list[np.ndarray], transfer: CabinTransfer,
             points: tuple, directions: tuple = ("z",), kinds: tuple = tuple(ERRORS), fits: int = 2,
             compiled: bool | None = None, progress=None) -> list[Hypothesis]:
    """Which blade is off, by how much: a one-parameter fit per blade and kind of error.

    Every hypothesis (one blade, one kind) is first fitted linearly with the exact influence
    coefficients of the nominal rotor; the ``fits`` best are then fitted by Gauss-Newton on
    the nonlinear trimmed model (each step with the exact derivatives at its point), which
    recovers a planted error to the trim's tolerance.

    Parameters
    ----------
    case : Case
        The nominal rotor (identical blades).
    measured : list of numpy.ndarray
        Per advance ratio of ``mus``, the complex 1/rev accelerations (m/s^2) at the points
        and directions, in the order of :class:`Condition`.

    Returns
    -------
    list of Hypothesis
        Best first: the nonlinear fits, then the others by their linear residual.
    """
    say = progress.stage if progress is not None else (lambda _t: None)
    if len(set(case.rotor.blades)) != 1:
        raise InputError(case.source, "overrides", "the identification needs the nominal rotor, all blades alike "
                                                   "(the measured rotor's difference is what it finds)")
    target = np.concatenate([np.asarray(m) for m in measured])
    norm = float(np.linalg.norm(target)) or 1.0
    tables = [t for kind in kinds for t in _per_blade(case, *ERRORS[kind])]
    space = DesignSpace(case.rotor, parse_variables("identify", tables, case.rotor))
    conds = [Condition(c, spec, space, transfer, points, directions, compiled) for c in conditions_at(case, mus)]
    d0, (lo, hi) = space.initial, space.bounds()

    def evaluate(d):
        pairs = [c.at(d) for c in conds]
        return np.concatenate([p[0] for p in pairs]) - target, np.concatenate([p[1] for p in pairs])

    say("influence coefficients of the nominal rotor")
    r0, jac0 = evaluate(d0)
    linear = []
    for j in range(space.size):
        col = np.concatenate([jac0[:, j].real, jac0[:, j].imag])
        res = np.concatenate([r0.real, r0.imag])
        step = -float(col @ res / (col @ col)) if col @ col else 0.0
        dj = float(np.clip(d0[j] + step, lo[j], hi[j]))  # ranked by the fit it can reach
        linear.append((float(np.linalg.norm(res + (dj - d0[j]) * col)) / norm, j, dj))
    linear.sort()
    out = []
    for rank, (resid, j, dj) in enumerate(linear):
        var = space.variables[j]
        kind = kinds[j // case.rotor.n_blades]
        it, converged = 0, False
        if rank < fits:
            say(f"fitting a {kind} error of blade {var.blades[0] + 1}")
            d = d0.copy()
            d[j] = dj
            for it in range(1, GN_MAX_ITER + 1):
                r, jac = evaluate(d)
                col = np.concatenate([jac[:, j].real, jac[:, j].imag])
                step = -float(col @ np.concatenate([r.real, r.imag]) / (col @ col))
                d[j] = float(np.clip(d[j] + step, lo[j], hi[j]))
                if abs(step) < GN_STEP_TOL * max(1.0, abs(d[j])):
                    converged = lo[j] < d[j] < hi[j]  # a fit stopped on a bound is not converged
                    break
            resid = float(np.linalg.norm(evaluate(d)[0])) / norm
            dj = d[j]
        out.append(Hypothesis(var.blades[0] + 1, kind, float(var.scale * dj), var.initial, resid, it, converged))
    fitted = sorted(out[:fits], key=lambda h: h.residual)
    return fitted + out[fits:]
