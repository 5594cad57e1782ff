"""Vibration of a trim NLP's solution as CasADi expressions: hub-load harmonics and seat
accelerations at one rotor harmonic, with exact derivatives in the NLP's unknowns.

The trim NLP (:class:`symrotor.trim.TrimProblem`) holds each distinct blade's root loads at
the ``K = 2H + 1`` collocation azimuths of its own revolution. Harmonic n of the hub loads
is linear in them: blade m (azimuth ``psi + 2 pi m / N``) contributes its own share of eq. 2
(:func:`symrotor.hubloads.blade_hub_loads`) at its collocation samples, transformed by the
DFT of :func:`symrotor.harmonics.complex_harmonics` and turned by ``exp(i n 2 pi m / N)``.
The shares are products of a root load (harmonics up to H) with ``cos psi`` or ``sin psi``,
so the DFT on K samples is exact for ``n < H``. The seat accelerations are the fuselage
accelerance at ``n Omega`` times that hub-load vector (:mod:`symrotor.cabin`). Complex
numbers appear as (real, imaginary) pairs.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from .cabin import CabinTransfer
from .harmonics import collocation_points
from .hubloads import blade_hub_loads, root_components
from .vibration import DIRECTIONS

#: The six hub-node loads of :func:`symrotor.cabin.hub_load_vector`, with their signs.
HUB_VECTOR = (("H", 1.0), ("Y", 1.0), ("T", 1.0), ("Mx", 1.0), ("My", 1.0), ("Q", -1.0))


def hub_harmonic(problem, n: int) -> tuple[ca.MX, ca.MX]:
    """Harmonic ``n`` of the six hub-node loads (H, Y, T, Mx, My, -Q) of a trim NLP, SI.

    Parameters
    ----------
    problem : TrimProblem
        Its ``loads`` (per distinct blade, nondimensional root force and moment at the
        collocation samples) and the map from blades to distinct blades.
    n : int
        The harmonic, ``1 <= n < H``.

    Returns
    -------
    re, im : casadi.MX
        (6,) each, N and N m: the loads the rotor exerts on the hub, hub frame H (x aft, y to
        the advancing side, z up the shaft), moments about the hub centre, ``-Q`` the moment
        about z (the order of the fuselage hub node's DOFs, :func:`symrotor.cabin.hub_load_vector`);
        in the convention of :mod:`symrotor.harmonics` (blade 1's azimuth over the tail at
        psi = 0, ``F(psi) = sum Re(F_n exp(i n psi))``).
    """
    rotor, h = problem.case.rotor, problem.h
    if not 1 <= n < h:
        raise ValueError(f"harmonic {n} needs 1 <= n < H = {h}")
    psi = collocation_points(h)
    k = len(psi)
    cos_n, sin_n = np.cos(n * psi) * 2 / k, np.sin(n * psi) * 2 / k
    scales = {"H": rotor.force_scale(), "Y": rotor.force_scale(), "T": rotor.force_scale(),
              "Mx": rotor.moment_scale(), "My": rotor.moment_scale(), "Q": rotor.moment_scale()}
    first = problem.blade_map()
    re, im = [0.0] * 6, [0.0] * 6
    for m in range(rotor.n_blades):
        f, mom = problem.loads[problem.blades.index(first[m])]
        comps = root_components(f[0, :], f[1, :], f[2, :], mom[0, :], mom[1, :], mom[2, :])
        share = blade_hub_loads(comps, psi.reshape(1, -1), rotor.root_offset / rotor.radius)
        turn = 2 * math.pi * n * m / rotor.n_blades
        for j, (key, sign) in enumerate(HUB_VECTOR):
            # DFT of the share over its own azimuth, then the blade's azimuth offset.
            a = ca.mtimes(share[key], ca.DM(cos_n)) * sign * scales[key]
            b = -ca.mtimes(share[key], ca.DM(sin_n)) * sign * scales[key]
            re[j] += math.cos(turn) * a - math.sin(turn) * b
            im[j] += math.sin(turn) * a + math.cos(turn) * b
    return ca.vertcat(*re), ca.vertcat(*im)


def seat_accelerations(transfer: CabinTransfer, omega: float, n: int, hub: tuple) -> tuple[ca.MX, ca.MX]:
    """Complex acceleration at the transfer's outputs from harmonic ``n`` of the hub loads.

    Returns
    -------
    re, im : casadi.MX
        One entry per output of ``transfer``: the translation of a fuselage point along the
        fuselage axes x (aft), y (to the advancing side), z (up), m/s^2, in the phase
        convention of the hub loads.
    """
    acc = np.asarray(transfer.accelerance(np.array([n * omega])))[0]  # (n_outputs, 6)
    ar, ai = ca.DM(acc.real), ca.DM(acc.imag)
    fr, fi = hub
    return ca.mtimes(ar, fr) - ca.mtimes(ai, fi), ca.mtimes(ar, fi) + ca.mtimes(ai, fr)


def output_rows(points: tuple, wanted: list[tuple]) -> list[int]:
    """Rows of a :func:`symrotor.vibration.transfer_for` transfer (x, y, z of each of
    ``points`` in turn) for the ``(point, direction)`` pairs ``wanted``."""
    return [3 * points.index(p) + DIRECTIONS.index(d) for p, d in wanted]
