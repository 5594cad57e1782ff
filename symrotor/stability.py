"""Floquet stability of a blade about its periodic orbit, and of every distinct blade of a rotor.

The perturbation equations ``M(psi) dq'' + C(psi) dq' + K(psi) dq = 0`` come from the exact
Jacobians along the periodic solution. Their monodromy matrix (the state transition over
one revolution) is built with the midpoint exponential (second-order Magnus) rule on a fine
azimuth grid, which stays accurate for modes well above the step frequency. A Floquet
multiplier ``rho = exp(lambda T)`` gives the decay rate ``Re(lambda) = ln|rho| / T``
exactly, but the frequency only up to whole multiples of 1/rev: each multiplier's
eigenvector is matched with an eigenvector of the azimuth-averaged system (the exact
system in hover) and the multiple is chosen that brings its frequency closest to that
mode's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from .models import build_blade_model
from .blade_functions import BladeFunctions
from .cases import Case, Controls
from .codegen import compile_default
from .gust import steady_flight
from .harmonics import interpolate
from .io import Progress
from .modes import dominant_field, field_shares
from .response import PERIODIC_FUNCTIONS, solve_periodic
from .trim import solve_trim


@dataclass(frozen=True)
class FloquetMode:
    """One mode of the periodic system.

    Attributes
    ----------
    field : str
        Dominant field of the eigenvector (largest share of the modal kinetic energy).
    frequency : float
        Frequency over the rotor speed (per rev).
    decay : float
        ``-Re(lambda)`` over the rotor speed (positive = damped).
    damping_ratio : float
        ``-Re(lambda) / |lambda|``.
    multiplier : complex
        The Floquet multiplier.
    """

    field: str
    frequency: float
    decay: float
    damping_ratio: float
    multiplier: complex


def _first_order(m, c, k):
    n = m.shape[0]
    minv = np.linalg.inv(m)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])


def system_matrices(model: BladeFunctions, p, q_samples: np.ndarray, pitch_fn, flight: np.ndarray,
                    psi: np.ndarray, spin: float = 1.0) -> list[np.ndarray]:
    """First-order system matrices ``A(psi)`` along a periodic solution.

    Parameters
    ----------
    q_samples : numpy.ndarray
        The periodic solution at its K collocation azimuths, (K, n).
    pitch_fn : callable
        ``psi -> (len(psi), 3)`` pitch and rates.
    flight : numpy.ndarray
        Air velocity input (6,), constant over the revolution.
    psi : numpy.ndarray
        Azimuths at which to evaluate ``A``.
    """
    q, qd, qdd = interpolate(q_samples, psi, spin)
    jac = model.fast(PERIODIC_FUNCTIONS, compile_default())["sensitivities"].map(len(psi))
    flights = np.tile(flight, (len(psi), 1))
    _, a, b, c = (np.asarray(x) for x in jac(q.T, qd.T, qdd.T, pitch_fn(psi).T, psi.reshape(1, -1), flights.T, p)[:4])
    n = q.shape[1]
    return [_first_order(c[:, i * n:(i + 1) * n], b[:, i * n:(i + 1) * n], a[:, i * n:(i + 1) * n])
            for i in range(len(psi))]


def monodromy(mats: list[np.ndarray], period: float) -> np.ndarray:
    """State transition over one period from ``A`` at the midpoints of equal steps."""
    h = period / len(mats)
    phi = np.eye(mats[0].shape[0])
    for a in mats:
        phi = expm(a * h) @ phi
    return phi


def floquet_modes(model: BladeFunctions, p, q_samples: np.ndarray, pitch_fn, flight: np.ndarray,
                  steps: int = 720, spin: float = 1.0) -> list[FloquetMode]:
    """Floquet modes of a blade about its periodic orbit, sorted by frequency.

    Parameters
    ----------
    model : BladeFunctions
    p : numpy.ndarray
        Blade parameters.
    q_samples : numpy.ndarray
        Periodic solution at its collocation azimuths (K, n).
    pitch_fn : callable
        ``psi -> (len(psi), 3)`` pitch and its rates per tau.
    flight : numpy.ndarray
        Constant air-velocity input (6,).
    steps : int
        Steps per revolution of the monodromy integration.
    spin : float
        Rotor speed over Omega_ref (the period is ``2 pi / spin`` in tau).
    """
    period = 2 * np.pi / spin
    psi_mid = (np.arange(steps) + 0.5) * 2 * np.pi / steps
    mats = system_matrices(model, p, q_samples, pitch_fn, flight, psi_mid, spin)
    rho, vecs = np.linalg.eig(monodromy(mats, period))
    lam_avg, vec_avg = np.linalg.eig(np.mean(mats, axis=0))
    mass = np.asarray(model.jacobians(q_samples.mean(0), 0 * q_samples[0], 0 * q_samples[0],
                                      pitch_fn(np.array([0.0]))[0], 0.0, flight, p)[3])
    modes = []
    for j in range(len(rho)):
        v = vecs[:, j] / np.linalg.norm(vecs[:, j])
        overlap = np.abs(vec_avg.conj().T @ v) / np.linalg.norm(vec_avg, axis=0)
        ref = lam_avg[int(np.argmax(overlap))]
        base = np.log(rho[j]) / period
        m = np.round((ref.imag - base.imag) * period / (2 * np.pi))
        lam = base + 1j * 2 * np.pi * m / period
        if lam.imag < 0:  # keep one of each conjugate pair
            continue
        if abs(lam.imag) < 1e-9 and any(abs(md.multiplier - rho[j]) < 1e-12 for md in modes):
            continue
        shares = field_shares(model.disc, mass, v[:model.disc.n_dof])
        modes.append(FloquetMode(dominant_field(shares), lam.imag / spin, -lam.real / spin,
                                 float(-lam.real / abs(lam)) if abs(lam) else 0.0, complex(rho[j])))
    return sorted(modes, key=lambda md: md.frequency)


@dataclass(frozen=True)
class BladeFloquet:
    """The Floquet modes of one distinct blade.

    Attributes
    ----------
    blade : int
        Blade index, 0-based.
    same_as : list of int
        The blades (0-based, this one included) that share its solution.
    modes : list of FloquetMode
    """

    blade: int
    same_as: list
    modes: list


@dataclass(frozen=True)
class RotorFloquet:
    """Floquet stability of a rotor about its periodic orbit.

    Attributes
    ----------
    case : Case
    trimmed : bool
        Whether the orbit is the trimmed one (the case has ``[trim]``).
    controls : Controls
        The controls of the orbit.
    inflow : float
    steps : int
        Steps per revolution of the monodromy integration.
    blades : list of BladeFloquet
        One per distinct blade.
    """

    case: Case
    trimmed: bool
    controls: Controls
    inflow: float
    steps: int
    blades: list


def rotor_floquet(case: Case, steps: int = 720, progress: Progress | None = None) -> RotorFloquet:
    """Floquet modes of every distinct blade about the periodic orbit of ``case``.

    The orbit is trimmed first when the case has ``[trim]`` targets, else it is the periodic
    response at the case's controls.
    """
    progress = progress or Progress(False)
    if case.trim is not None:
        trimmed = solve_trim(case, case.trim, progress)
        res, controls, lam = trimmed.response, trimmed.controls, trimmed.inflow
    else:
        res = solve_periodic(case, progress=progress)
        controls, lam = case.controls, res.inflow
    rotor = case.rotor
    model = build_blade_model(rotor.discretisation)
    flight = np.array(steady_flight(case.mu, lam))
    first = rotor.distinct_blades()
    blades = []
    for i in sorted(set(first)):
        progress.stage(f"Floquet analysis of blade {i + 1}")
        modes = floquet_modes(model, rotor.parameters(i).vector(), res.blades[i].q, controls.pitch, flight, steps)
        blades.append(BladeFloquet(i, [j for j, f in enumerate(first) if f == i], modes))
    return RotorFloquet(case, case.trim is not None, controls, lam, steps, blades)
