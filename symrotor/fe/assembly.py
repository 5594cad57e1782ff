"""Sparse assembly of the fuselage stiffness and mass matrices (no dense global matrix)."""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix, csc_matrix

from .beam import element_matrices
from .model import FuselageModel


def assemble(model: FuselageModel) -> tuple[csc_matrix, csc_matrix]:
    """Global stiffness ``K`` (N/m, N m/rad) and mass ``M`` (kg, kg m^2) as sparse matrices.

    Element matrices go straight into COO triplets; lumped masses add to the diagonal
    (translation) and the rotational diagonal (rotary inertia about global axes).
    """
    n_el = len(model.elements)
    rows = np.empty((n_el, 144), dtype=np.int64)
    cols = np.empty_like(rows)
    kval = np.empty((n_el, 144))
    mval = np.empty((n_el, 144))
    for i, el in enumerate(model.elements):
        k, m = element_matrices(model.sections[el.section], model.xyz[el.a], model.xyz[el.b], el.orientation)
        dofs = np.concatenate([6 * el.a + np.arange(6), 6 * el.b + np.arange(6)])
        rows[i] = np.repeat(dofs, 12)
        cols[i] = np.tile(dofs, 12)
        kval[i], mval[i] = k.ravel(), m.ravel()
    n = model.n_dof
    stiff = coo_matrix((kval.ravel(), (rows.ravel(), cols.ravel())), shape=(n, n)).tocsc()
    lump_r, lump_v = [], []
    for lm in model.masses:
        base = 6 * lm.node
        lump_r += [base, base + 1, base + 2, base + 3, base + 4, base + 5]
        lump_v += [lm.mass] * 3 + list(lm.inertia)
    lump = coo_matrix((lump_v, (lump_r, lump_r)), shape=(n, n))
    mass = (coo_matrix((mval.ravel(), (rows.ravel(), cols.ravel())), shape=(n, n)) + lump).tocsc()
    return stiff, mass


def reduce_to_active(model: FuselageModel, stiff: csc_matrix, mass: csc_matrix) -> tuple[csc_matrix, csc_matrix, np.ndarray]:
    """Remove the supported DOFs; return K, M and the global index of each kept DOF."""
    keep = model.active_dofs()
    return stiff[keep][:, keep].tocsc(), mass[keep][:, keep].tocsc(), keep
