"""Span quadrature: Gauss-Legendre points and the matching cumulative-integration matrix."""

from __future__ import annotations

import numpy as np
from numpy.polynomial import legendre as leg


def gauss_legendre(n: int, a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre points and weights on [a, b].

    Parameters
    ----------
    n : int
        Number of points (exact for polynomials of degree ``2n - 1``).
    a, b : float
        Interval ends.

    Returns
    -------
    x, w : numpy.ndarray
        Points and weights.
    """
    t, w = leg.leggauss(n)
    half = 0.5 * (b - a)
    return a + half * (t + 1.0), half * w


def cumulative_matrix(n: int, a: float, b: float) -> np.ndarray:
    """Matrix ``S`` with ``(S f)_i = integral from a to x_i of f`` at the Gauss points.

    ``f`` is given by its values at the ``n`` Gauss-Legendre points ``x_i`` of [a, b]; the
    integral is that of its degree ``n - 1`` interpolating polynomial, so it is exact for
    such polynomials and spectrally accurate for smooth ``f``.

    Parameters
    ----------
    n : int
        Number of Gauss points.
    a, b : float
        Interval ends.

    Returns
    -------
    numpy.ndarray
        The ``(n, n)`` integration matrix.
    """
    t, _ = leg.leggauss(n)
    vander = leg.legvander(t, n - 1)  # values of P_0..P_{n-1} at the points
    integ = np.empty_like(vander)
    for k in range(n):
        coef = np.zeros(n)
        coef[k] = 1.0
        integ[:, k] = leg.legval(t, leg.legint(coef, lbnd=-1.0))
    half = 0.5 * (b - a)
    return half * integ @ np.linalg.inv(vander)
