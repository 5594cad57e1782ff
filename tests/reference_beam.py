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
