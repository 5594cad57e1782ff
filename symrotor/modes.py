"""Rotating natural frequencies of a blade in vacuum and fan (Campbell) diagrams.

The blade is linearised about its steady deflected state at a constant collective (the
propeller moment twists it even in vacuum): ``M dq'' + G dq' + K dq = 0`` with the exact
CasADi Jacobians, and the frequencies are those of the first-order system. "In vacuum"
means the air density parameter is set to zero, whatever the blade's own value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .models import build_blade_model
from .blade_functions import BladeFunctions
from .conventions import FIELDS
from .discretisation import BladeDiscretisation
from .errors import ConvergenceError, iteration_failure
from .parameters import PARAMETER_NAMES
from .rotordata import RotorData

STILL_AIR = np.zeros(6)
#: Real part of an eigenvalue (over Omega_ref) above which a mode grows: far above the
#: round-off of the neutral modes in vacuum (about 1e-14).
GROWTH_TOLERANCE = 1e-9


def in_vacuum(p: np.ndarray) -> np.ndarray:
    """A copy of the parameter vector ``p`` with zero air density."""
    out = np.array(p, dtype=float)
    out[PARAMETER_NAMES.index("air_density")] = 0.0
    return out


@dataclass(frozen=True)
class Mode:
    """One natural mode of the rotating blade.

    Attributes
    ----------
    field : str
        Dominant field of the shape: ``"flap"``, ``"lag"`` or ``"torsion"`` (largest share of
        the modal kinetic energy).
    frequency : float
        Frequency over ``Omega_ref`` (rad/s over rad/s).
    decay : float
        Real part of the eigenvalue over ``Omega_ref`` (negative = damped; 0 in vacuum).
    shares : dict
        Kinetic-energy share of each field, summing to 1.
    """

    field: str
    frequency: float
    decay: float
    shares: dict

    @property
    def stability(self) -> str:
        """``"stable"``; ``"divergent"``: a real eigenvalue > 0 (a negative stiffness, the
        mode grows without oscillating, its frequency 0 means nothing); ``"unstable"``: an
        oscillation that grows."""
        if self.decay <= GROWTH_TOLERANCE:
            return "stable"
        return "divergent" if self.frequency == 0 else "unstable"


def steady_deflection(
    model: BladeFunctions, p: np.ndarray, theta: float, tol: float = 1e-12, max_iter: int = 30
) -> np.ndarray:
    """Steady deflection in vacuum, ``R(q, 0, 0; theta) = 0``, by Newton's method.

    Parameters
    ----------
    model : BladeFunctions
    p : numpy.ndarray
        Blade parameter vector.
    theta : float
        Constant pitch, rad.
    tol : float
        Tolerance on the residual's infinity norm.
    max_iter : int
        Iteration cap.

    Returns
    -------
    numpy.ndarray
        Generalised coordinates of the steady state.

    Raises
    ------
    ConvergenceError
        If the residual is not below ``tol`` after ``max_iter`` iterations.
    """
    n = model.disc.n_dof
    q = np.zeros(n)
    zero = np.zeros(n)
    pitch = [theta, 0.0, 0.0]
    p = in_vacuum(p)
    what = f"steady deflection at pitch {np.degrees(theta):.3g} deg"
    residuals = []
    for it in range(max_iter):
        r, k, _, _ = model.jacobians(q, zero, zero, pitch, 0.0, STILL_AIR, p)
        r = np.asarray(r).ravel()
        residuals.append(float(np.max(np.abs(r))))
        if residuals[-1] < tol:
            return q
        if not np.isfinite(residuals[-1]):
            break
        try:
            q = q - np.linalg.solve(np.asarray(k), r)
        except np.linalg.LinAlgError:
            raise ConvergenceError(what, residuals[-1], f"singular stiffness at Newton iteration {it}") from None
    raise iteration_failure(what, residuals, f"{max_iter} Newton iterations")


def linearise(model: BladeFunctions, p: np.ndarray, theta: float, q0: np.ndarray):
    """Mass, gyroscopic and stiffness matrices in vacuum about the steady state ``q0``.

    Returns
    -------
    M, G, K : numpy.ndarray
        ``dR/dq''``, ``dR/dq'`` and ``dR/dq`` (nondimensional).
    """
    n = model.disc.n_dof
    zero = np.zeros(n)
    _, k, g, m = model.jacobians(q0, zero, zero, [theta, 0.0, 0.0], 0.0, STILL_AIR, in_vacuum(p))
    return np.asarray(m), np.asarray(g), np.asarray(k)


def field_shares(disc: BladeDiscretisation, mass: np.ndarray, shape: np.ndarray) -> dict[str, float]:
    """Share of a mode's kinetic energy ``x^H M x`` carried by each field's block of ``M``.

    Parameters
    ----------
    disc : BladeDiscretisation
    mass : numpy.ndarray
        (n, n) mass matrix ``dR/dq''``.
    shape : numpy.ndarray
        The mode's coordinates (its first n entries; complex allowed).

    Returns
    -------
    dict
        By field name (:data:`symrotor.conventions.FIELDS`), summing to 1.
    """
    sl = disc.slices()
    parts = {}
    for f in FIELDS:
        xs = shape[sl[f]]
        parts[f] = float(np.real(np.conj(xs) @ mass[sl[f], sl[f]] @ xs)) if xs.size else 0.0
    total = sum(parts.values()) or 1.0
    return {f: v / total for f, v in parts.items()}


def dominant_field(shares: dict[str, float]) -> str:
    """The field holding the largest share of a mode's kinetic energy."""
    return max(shares, key=shares.get)


def natural_modes(model: BladeFunctions, p: np.ndarray, theta: float = 0.0) -> list[Mode]:
    """Natural modes of the rotating blade in vacuum, sorted by frequency.

    Parameters
    ----------
    model : BladeFunctions
    p : numpy.ndarray
        Blade parameter vector (its ``omega`` entry sets the rotor speed).
    theta : float
        Collective pitch, rad.

    Returns
    -------
    list of Mode
        One per generalised coordinate.
    """
    q0 = steady_deflection(model, p, theta)
    mass, gyro, stiff = linearise(model, p, theta, q0)
    n = model.disc.n_dof
    a = np.block(
        [[np.zeros((n, n)), np.eye(n)],
         [-np.linalg.solve(mass, stiff), -np.linalg.solve(mass, gyro)]]
    )
    lam, vec = np.linalg.eig(a)
    # Each oscillatory mode is a conjugate pair: keep Im > 0. A statically unstable mode
    # gives a real pair +-a: keep +a (frequency 0, growth a).
    tol = 1e-10 * max(1.0, np.max(np.abs(lam)))
    real = [i for i in range(2 * n) if abs(lam[i].imag) <= tol]
    keep = [i for i in range(2 * n) if lam[i].imag > tol]
    keep += sorted(real, key=lambda i: -lam[i].real)[: len(real) // 2]
    modes = []
    for k in keep:
        shares = field_shares(model.disc, mass, vec[:n, k])
        frequency = abs(lam[k].imag) if k not in real else 0.0
        modes.append(Mode(dominant_field(shares), frequency, lam[k].real, shares))
    return sorted(modes, key=lambda m: m.frequency)


def fan_diagram(model: BladeFunctions, p: np.ndarray, theta: float, speeds: np.ndarray) -> list[list[Mode]]:
    """Natural modes at each rotor speed in ``speeds`` (over ``Omega_ref``).

    Returns
    -------
    list of list of Mode
        For each speed, its modes sorted by frequency (frequencies over ``Omega_ref``).
    """
    pvec = np.array(p, dtype=float)
    i_omega = PARAMETER_NAMES.index("omega")
    out = []
    for s in speeds:
        pvec[i_omega] = s
        out.append(natural_modes(model, pvec, theta))
    return out


#: Rotor speeds of a fan diagram, over the blade's rotor speed.
FAN_SPEEDS = np.linspace(0.0, 1.2, 25)


@dataclass(frozen=True)
class BladeModes:
    """Rotating modes of one blade in vacuum, linearised about its steady deflection.

    Attributes
    ----------
    blade : int
        Blade index, 0-based.
    omega : float
        Rotor speed, rad/s.
    collective : float
        Collective pitch, rad.
    steady_tip : dict
        Tip deflection of the steady state (:meth:`BladeDiscretisation.tip_deflection`).
    modes : list of Mode
        Sorted by frequency (frequencies over the rotor's reference speed).
    fan_speeds : numpy.ndarray or None
        Rotor speeds of the fan diagram over the reference speed, if asked for.
    fan : list of list of Mode or None
        The modes at each of ``fan_speeds``.
    """

    blade: int
    omega: float
    collective: float
    steady_tip: dict
    modes: list
    fan_speeds: np.ndarray | None = None
    fan: list | None = None


def rotating_modes(rotor: RotorData, blade: int = 0, omega: float | None = None, collective: float = 0.0,
                   fan: bool = False) -> BladeModes:
    """The rotating modes of blade ``blade`` (0-based) of ``rotor`` in vacuum.

    Parameters
    ----------
    rotor : RotorData
    blade : int
    omega : float, optional
        Rotor speed, rad/s; default the rotor's.
    collective : float
        Constant pitch, rad.
    fan : bool
        Also the modes from 0 to 1.2 times ``omega`` (:data:`FAN_SPEEDS`), for a fan diagram.
    """
    omega = rotor.omega if omega is None else omega
    model = build_blade_model(rotor.discretisation)
    p = rotor.parameters(blade, omega=omega).vector()
    modes = natural_modes(model, p, collective)
    tip = model.tip_deflection(steady_deflection(model, p, collective))
    if not fan:
        return BladeModes(blade, omega, collective, tip, modes)
    speeds = FAN_SPEEDS * (omega / rotor.omega)
    return BladeModes(blade, omega, collective, tip, modes, speeds, fan_diagram(model, p, collective, speeds))
