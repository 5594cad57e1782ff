"""Independent reference: flap frequencies of a rotating uniform cantilever by Chebyshev
collocation of the beam equation (a different method from the Ritz model under test).

``(EI w'')'' - (T w')' + m w_tt = 0`` with ``T(r) = m Omega^2 (R^2 - r^2) / 2``, clamped
at ``r = e``, free at ``r = R``; nondimensional with m = R = Omega = 1.
"""

import numpy as np
from scipy.linalg import eig


def _cheb(n):
    x = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.hstack([2, np.ones(n - 1), 2]) * (-1) ** np.arange(n + 1)
    dx = x[:, None] - x[None, :]
    d = np.outer(c, 1 / c) / (dx + np.eye(n + 1))
    return d - np.diag(d.sum(1)), x


def rotating_flap_frequencies(ei: float, e: float, n: int = 60, count: int = 3) -> np.ndarray:
    """First ``count`` flap frequencies per rev of a blade clamped at ``e`` (over R)."""
    d, t = _cheb(n)
    length = 1.0 - e
    r = e + length * (t + 1) / 2  # r[0] = 1 (tip), r[n] = e (root)
    d = d * 2 / length
    d2, d3 = d @ d, d @ d @ d
    d4 = d3 @ d
    tension = np.diag((1 - r**2) / 2)
    a = ei * d4 - (tension @ d2 + np.diag(-r) @ d)
    b = np.eye(n + 1)
    a[n], b[n] = np.eye(n + 1)[n], 0
    a[n - 1], b[n - 1] = d[n], 0
    a[0], b[0] = d2[0], 0
    a[1], b[1] = d3[0], 0
    ev = eig(a, b, right=False)
    ev = ev[np.isfinite(ev)].real
    return np.sort(np.sqrt(ev[ev > 0]))[:count]


def _hermite(t, length):
    """Cubic Hermite shapes (w1, t1, w2, t2) and their first and second derivatives per unit x
    at points ``t`` in [0, 1] of an element of ``length``."""
    n = np.stack([1 - 3 * t**2 + 2 * t**3, length * (t - 2 * t**2 + t**3), 3 * t**2 - 2 * t**3,
                  length * (t**3 - t**2)], axis=1)
    d1 = np.stack([-6 * t + 6 * t**2, length * (1 - 4 * t + 3 * t**2), 6 * t - 6 * t**2,
                   length * (3 * t**2 - 2 * t)], axis=1) / length
    d2 = np.stack([-6 + 12 * t, length * (-4 + 6 * t), 6 - 12 * t, length * (6 * t - 2)], axis=1) / length**2
    return n, d1, d2


def fe_flap_frequencies(ei, mass, e=0.0, omega=1.0, points=(), breaks=(), n_el=120, count=3):
    """Flap frequencies (per unit time of ``omega``) of a rotating, non-uniform cantilever by
    Hermite-cubic finite elements: an independent method from the Ritz model under test.

    ``(EI w'')'' - (T w')' + m w_tt = 0`` on ``r`` in [e, 1] (R = 1), clamped at ``e``, with
    concentrated masses ``points = ((r_k, M_k), ...)`` on the axis and the centrifugal
    tension ``T(r) = omega^2 (int_r^1 m rho d rho + sum_{r_k > r} M_k r_k)``. ``ei(r)`` and
    ``mass(r)`` are vectorised callables; element edges are placed on ``breaks`` and on the
    masses' stations, so kinks fall on nodes and the element integrals (5-point Gauss) are
    exact for piecewise-polynomial data up to degree 3.
    """
    from scipy.integrate import quad
    from scipy.linalg import eigh

    stations = sorted({e, 1.0, *breaks, *(r for r, _ in points)})
    edges = np.unique(np.concatenate([np.linspace(a, b, max(2, int(np.ceil(n_el * (b - a) / (1 - e)))) + 1)
                                      for a, b in zip(stations[:-1], stations[1:])]))
    kinks = sorted({*breaks, *(r for r, _ in points)})

    def tension(r):
        pieces = [a for a in kinks if a > r] + [1.0]
        lo, total = r, 0.0
        for b in pieces:
            total += quad(lambda s: mass(np.array([s]))[0] * s, lo, b, epsabs=1e-14, epsrel=1e-13)[0]
            lo = b
        return omega**2 * (total + sum(m * rk for rk, m in points if rk > r))

    ndof = 2 * len(edges)
    k, m = np.zeros((ndof, ndof)), np.zeros((ndof, ndof))
    tg, wg = np.polynomial.legendre.leggauss(5)
    for i, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        le, t = b - a, (tg + 1) / 2
        r, w = a + le * t, wg * le / 2
        n, d1, d2 = _hermite(t, le)
        tens = np.array([tension(x) for x in r])
        ke = (d2.T * (w * ei(r))) @ d2 + (d1.T * (w * tens)) @ d1
        me = (n.T * (w * mass(r))) @ n
        idx = slice(2 * i, 2 * i + 4)
        k[idx, idx] += ke
        m[idx, idx] += me
    for rk, mk in points:
        node = int(np.argmin(np.abs(edges - rk)))
        m[2 * node, 2 * node] += mk
    free = slice(2, ndof)  # clamped: w and w' of the root node
    # The lowest eigenvalues of (K, M) lose digits to K's condition (~n_el^4); the highest of
    # (M, K), their inverses, are as accurate as the largest entries.
    mu = eigh(m[free, free], k[free, free], eigvals_only=True)
    return 1.0 / np.sqrt(mu[::-1][:count])
