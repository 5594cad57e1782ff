"""Frequency response of the fuselage: accelerance ``H_A(w) = -w^2 (K - w^2 M)^-1`` (eq. 3).

Two ways, which the tests compare:

* modal superposition over mass-normalised modes,
  ``H_A = sum_r -w^2 phi_r phi_r^T / (w_r^2 - w^2 + 2 i zeta w_r w)``; the rigid-body
  modes (``w_r = 0``) give the exact mass line ``phi_r phi_r^T``; an optional residual
  flexibility adds the static contribution of the modes left out;
* direct sparse solves, one factorisation of ``(1 + i eta) K - w^2 M`` per frequency for
  all inputs.

Damping: a modal damping ratio ``zeta`` (modal method) or a structural loss factor ``eta``
(both); zero reproduces the paper.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csc_matrix
from scipy.sparse.linalg import splu

from .modal import Modes


def modal_frf(modes: Modes, out_dofs, in_dofs, omega: np.ndarray, zeta: float = 0.0,
              eta: float = 0.0, residual: np.ndarray | None = None) -> np.ndarray:
    """Accelerance by modal superposition, shape (n_freq, n_out, n_in), (m/s^2)/N.

    Parameters
    ----------
    modes : Modes
    out_dofs, in_dofs : sequence of int
        Output and input DOFs.
    omega : numpy.ndarray
        Circular frequencies, rad/s.
    zeta : float
        Modal damping ratio of the elastic modes.
    eta : float
        Structural loss factor (``w_r^2 (1 + i eta)``).
    residual : numpy.ndarray, optional
        (n_out, n_in) residual flexibility of the truncated modes, m/N
        (:func:`residual_flexibility`).
    """
    phi_o = modes.shapes[list(out_dofs), :]
    phi_i = modes.shapes[list(in_dofs), :]
    wr = modes.omega
    w = np.asarray(omega, dtype=float)[:, None]
    denom = wr[None, :] ** 2 * (1 + 1j * eta) - w**2 + 2j * zeta * wr[None, :] * w
    rigid = np.arange(len(wr)) < modes.n_rigid
    with np.errstate(divide="ignore", invalid="ignore"):
        factor = np.where(rigid[None, :], 1.0 + 0j, -(w**2) / denom)
    h = np.einsum("or,fr,ir->foi", phi_o, factor, phi_i)
    if residual is not None:
        h = h - (w**2)[:, :, None] * residual[None, :, :]
    return h


def residual_flexibility(stiff: csc_matrix, mass: csc_matrix, modes: Modes, out_dofs, in_dofs,
                         support_node: int = 0) -> np.ndarray:
    """Static flexibility of the elastic modes not kept, between outputs and inputs, m/N.

    The elastic flexibility of the free structure is that of the structure held at one
    node (a statically determinate support) projected on loads in self-equilibrium
    (inertia relief); the kept elastic modes' ``phi phi^T / w^2`` is subtracted.
    """
    n = stiff.shape[0]
    rigid = modes.shapes[:, : modes.n_rigid]
    held = np.setdiff1d(np.arange(n), 6 * support_node + np.arange(6))
    lu = splu(stiff[held][:, held].tocsc())
    loads = np.zeros((n, len(in_dofs)))
    loads[list(in_dofs), np.arange(len(in_dofs))] = 1.0
    loads -= mass @ (rigid @ (rigid.T @ loads))  # inertia relief: remove the rigid-body part
    x = np.zeros((n, len(in_dofs)))
    x[held] = lu.solve(loads[held])
    x -= rigid @ (rigid.T @ (mass @ x))  # remove the rigid-body motion of the support choice
    g = x[list(out_dofs)]
    el = modes.shapes[:, modes.n_rigid:]
    wr = modes.omega[modes.n_rigid:]
    kept = (el[list(out_dofs)] / wr**2) @ el[list(in_dofs)].T
    return g - kept


def direct_frf(stiff: csc_matrix, mass: csc_matrix, out_dofs, in_dofs, omega: np.ndarray,
               eta: float = 0.0) -> np.ndarray:
    """Accelerance by direct sparse solves, shape (n_freq, n_out, n_in), (m/s^2)/N."""
    n = stiff.shape[0]
    rhs = np.zeros((n, len(in_dofs)), dtype=complex)
    rhs[list(in_dofs), np.arange(len(in_dofs))] = 1.0
    out = np.empty((len(omega), len(out_dofs), len(in_dofs)), dtype=complex)
    k = stiff.astype(complex) * (1 + 1j * eta)
    for i, w in enumerate(omega):
        lu = splu((k - w**2 * mass).tocsc())
        out[i] = -(w**2) * lu.solve(rhs)[list(out_dofs)]
    return out
