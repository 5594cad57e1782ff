"""How a blade is discretised: Ritz functions per field, span quadrature, root offset, ordering.

This is what is fixed when a blade model is built (everything else is a parameter of its
Functions, :mod:`symrotor.parameters`). It is a leaf of the package: the rotor data hold a
:class:`BladeDiscretisation` without importing the symbolic blade.

The generalised coordinates are ordered ``q = [q_w (flap), q_v (lag), q_phi (torsion)]``.
Every Ritz function is 1 at the tip (:mod:`symrotor.shapes`), so a field's tip deflection
is the sum of its coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .conventions import FIELDS
from .quadrature import cumulative_matrix, gauss_legendre
from .shapes import bending_shape, torsion_shape

ORDERINGS = ("full", "second_order")

#: Names of the tip deflections, field by field: w/R, v/R and the twist in rad.
TIP_NAMES = ("w_tip_over_R", "v_tip_over_R", "phi_tip")


@dataclass(frozen=True)
class BladeDiscretisation:
    """What is fixed when a blade model is built.

    Attributes
    ----------
    flap_modes, lag_modes, torsion_modes : int
        Number of Ritz functions per field (each >= 0, at least one in all).
    root_offset : float
        Clamp position over R, in [0, 1).
    ordering : str
        ``"full"`` (exact kinematics) or ``"second_order"`` (the paper's ordering).
    n_gauss : int
        Gauss-Legendre points along the span, per segment of the span quadrature (see
        :meth:`quadrature`; a blade without breakpoints has one segment).
    tab_span : tuple of float
        ``(start, end)`` of the trim tab, r/R from the shaft axis: the stations where the
        section pitching moment ``cm0`` acts. Default the whole blade.
    point_masses : tuple of float
        Stations r/R of the concentrated masses, each in ``(e, 1]``; their masses and
        chordwise offsets are parameters.
    distribution_stations : tuple of float
        Nodes r/R of the piecewise-linear spanwise distributions of mass and stiffness,
        strictly increasing in ``[e, 1]`` (at least two, or none for a uniform blade);
        the nodal factors are parameters. Constant beyond the first and last node.
    """

    flap_modes: int = 3
    lag_modes: int = 3
    torsion_modes: int = 2
    root_offset: float = 0.0
    ordering: str = "full"
    n_gauss: int = 16
    tab_span: tuple = (0.0, 1.0)
    point_masses: tuple = ()
    distribution_stations: tuple = ()

    def __post_init__(self) -> None:
        counts = (self.flap_modes, self.lag_modes, self.torsion_modes)
        if min(counts) < 0 or sum(counts) == 0:
            raise ValueError("mode counts must be >= 0 with at least one mode")
        if self.ordering not in ORDERINGS:
            raise ValueError(f"ordering must be one of {ORDERINGS}")
        if not 0.0 <= self.root_offset < 1.0:
            raise ValueError("root_offset must be in [0, 1)")
        start, end = self.tab_span
        if not 0.0 <= start < end <= 1.0:
            raise ValueError("tab_span must be (start, end) with 0 <= start < end <= 1")
        if any(not self.root_offset < r <= 1.0 for r in self.point_masses):
            raise ValueError("point-mass stations must be in (root_offset, 1]")
        nodes = self.distribution_stations
        if nodes and (len(nodes) < 2 or any(b <= a for a, b in zip(nodes, nodes[1:]))
                      or nodes[0] < self.root_offset or nodes[-1] > 1.0):
            raise ValueError("distribution_stations must be >= 2 strictly increasing values in [root_offset, 1]")

    @property
    def n_nodes(self) -> int:
        """Number of nodes of the spanwise distributions (0 for a uniform blade)."""
        return len(self.distribution_stations)

    def segment_ends(self) -> np.ndarray:
        """Ends of the quadrature segments, x/R from the clamp: the clamp, the tip and every
        distribution node and tab edge strictly between them (where an integrand has a kink
        or a jump)."""
        e, length = self.root_offset, 1.0 - self.root_offset
        inner = {r - e for r in (*self.distribution_stations, *self.tab_span) if e < r < 1.0}
        return np.array([0.0, *sorted(inner), length])

    def quadrature(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The span quadrature: composite Gauss-Legendre, ``n_gauss`` points per segment.

        Returns
        -------
        x, w : numpy.ndarray
            Stations (from the clamp, over R) and weights.
        cum : numpy.ndarray
            ``(cum f)_i = integral from the clamp to x_i of f`` for ``f`` given at the
            stations: whole earlier segments by their weights, the own segment by its
            interpolating polynomial (:func:`symrotor.quadrature.cumulative_matrix`).
            With one segment these are exactly the single Gauss rule and its matrix.
        """
        ends, n = self.segment_ends(), self.n_gauss
        parts = [gauss_legendre(n, a, b) for a, b in zip(ends[:-1], ends[1:])]
        x, w = np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])
        cum = np.zeros((len(x), len(x)))
        for k, (a, b) in enumerate(zip(ends[:-1], ends[1:])):
            rows = slice(k * n, (k + 1) * n)
            cum[rows, :k * n] = w[:k * n]
            cum[rows, rows] = cumulative_matrix(n, a, b)
        return x, w, cum

    def tab_weights(self, x_b: np.ndarray) -> np.ndarray:
        """1 at the stations ``x_b`` (from the clamp, over R) on the trim tab, 0 elsewhere."""
        r = self.root_offset + np.asarray(x_b, dtype=float)
        start, end = self.tab_span
        return ((r >= start) & (r <= end)).astype(float)

    def hat_functions(self, x_b: np.ndarray) -> np.ndarray:
        """Weights ``(len(x_b), n_nodes)`` of the nodal values of a piecewise-linear distribution
        at the stations ``x_b`` (from the clamp, over R); a uniform blade has one node of weight 1."""
        r = self.root_offset + np.asarray(x_b, dtype=float)
        if not self.distribution_stations:
            return np.ones((len(r), 1))
        nodes = np.asarray(self.distribution_stations)
        return np.column_stack([np.interp(r, nodes, np.eye(len(nodes))[k]) for k in range(len(nodes))])

    @property
    def n_dof(self) -> int:
        """Number of generalised coordinates."""
        return self.flap_modes + self.lag_modes + self.torsion_modes

    def slices(self) -> dict[str, slice]:
        """Index ranges of the flap, lag and torsion coordinates in ``q``."""
        nw, nv = self.flap_modes, self.lag_modes
        return {
            "flap": slice(0, nw),
            "lag": slice(nw, nw + nv),
            "torsion": slice(nw + nv, self.n_dof),
        }

    def tip_deflection(self, q) -> dict:
        """Tip deflections ``w/R``, ``v/R`` and ``phi`` (rad) of coordinates ``q``, by :data:`TIP_NAMES`.

        Parameters
        ----------
        q : numpy.ndarray or casadi matrix
            NumPy: coordinates along the last axis, shape ``(..., n)``; the values have
            shape ``(...)``. CasADi: one column per sample, shape ``(n, k)``; the values
            are ``(1, k)`` rows.
        """
        rows = self.slices()
        if isinstance(q, (ca.SX, ca.MX, ca.DM)):
            return {name: ca.sum1(q[rows[f], :]) for name, f in zip(TIP_NAMES, FIELDS)}
        q = np.asarray(q, dtype=float)
        return {name: q[..., rows[f]].sum(axis=-1) for name, f in zip(TIP_NAMES, FIELDS)}

    def shape_matrices(self, x_b: np.ndarray, order: int = 2) -> dict[str, np.ndarray]:
        """Ritz-function values and span derivatives (per unit x/R) at stations ``x_b``.

        ``x_b`` is measured from the clamp, over R. Keys ``W``, ``W1``, ... hold the flap
        shapes and their derivatives, ``V..`` lag and ``P..`` torsion, up to ``order`` for
        bending and ``order - 1`` for torsion; each is ``(len(x_b), count)``.
        """
        length = 1.0 - self.root_offset
        xi = x_b / length

        def stack(fun, count, k):
            if count == 0:
                return np.zeros((len(xi), 0))
            return np.column_stack([fun(n, xi, k) / length**k for n in range(1, count + 1)])

        out = {}
        for k in range(order + 1):
            sfx = str(k) if k else ""
            out["W" + sfx] = stack(bending_shape, self.flap_modes, k)
            out["V" + sfx] = stack(bending_shape, self.lag_modes, k)
            if k < order:
                out["P" + sfx] = stack(torsion_shape, self.torsion_modes, k)
        return out
