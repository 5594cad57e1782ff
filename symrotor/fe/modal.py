"""Natural modes of the free-free fuselage, rigid-body modes recognised and made exact."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh
from scipy.sparse import csc_matrix
from scipy.sparse.linalg import eigsh

#: Below this many DOFs the dense symmetric solver is used (it is faster there and gives
#: every mode); above, sparse shift-invert Lanczos.
DENSE_LIMIT = 3000


@dataclass
class Modes:
    """Mass-normalised modes (``Phi^T M Phi = I``).

    Attributes
    ----------
    omega : numpy.ndarray
        Circular frequencies, rad/s (exactly 0 for the rigid-body modes).
    shapes : numpy.ndarray
        (n_dof, n_modes).
    n_rigid : int
        Number of rigid-body modes (first in the list).
    """

    omega: np.ndarray
    shapes: np.ndarray
    n_rigid: int

    @property
    def frequencies_hz(self) -> np.ndarray:
        return self.omega / (2 * np.pi)


def rigid_body_shapes(xyz: np.ndarray) -> np.ndarray:
    """Six rigid-body displacement fields (translations, rotations about the origin)."""
    n = len(xyz)
    r = np.zeros((6 * n, 6))
    for i, (x, y, z) in enumerate(xyz):
        b = 6 * i
        r[b:b + 3, :3] = np.eye(3)
        # Small rotation (rx, ry, rz) moves the point by omega x r.
        r[b:b + 3, 3:] = np.array([[0, z, -y], [-z, 0, x], [y, -x, 0]])
        r[b + 3:b + 6, 3:] = np.eye(3)
    return r


def natural_modes(stiff: csc_matrix, mass: csc_matrix, xyz: np.ndarray, count: int,
                  free: bool = True) -> Modes:
    """The lowest ``count`` modes (rigid-body modes included when ``free``).

    The rigid-body subspace is taken from the geometry (exact), mass-orthonormalised, and
    the elastic modes are made M-orthogonal to it.
    """
    n = stiff.shape[0]
    count = min(count, n)
    if n <= DENSE_LIMIT:
        lam, vec = eigh(stiff.toarray(), mass.toarray(), subset_by_index=[0, count - 1])
    else:
        # Shift-invert about a small negative shift: the free-free K is singular.
        lam, vec = eigsh(stiff, k=count, M=mass, sigma=-1.0, which="LM")
        order = np.argsort(lam)
        lam, vec = lam[order], vec[:, order]
    n_rigid = 0
    if free:
        r = rigid_body_shapes(xyz)
        mr = r.T @ (mass @ r)
        chol = np.linalg.cholesky(mr)
        r = r @ np.linalg.inv(chol).T  # mass-orthonormal rigid modes
        n_rigid = 6
        elastic = vec[:, 6:] - r @ (r.T @ (mass @ vec[:, 6:]))
        norms = np.sqrt(np.einsum("ij,ij->j", elastic, mass @ elastic))
        vec = np.hstack([r, elastic / norms])
        lam = np.concatenate([np.zeros(6), lam[6:]])
    return Modes(np.sqrt(np.maximum(lam, 0.0)), vec, n_rigid)
