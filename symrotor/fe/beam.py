"""The 3D frame (beam) element: 12 DOFs, Euler-Bernoulli or Timoshenko, consistent mass.

Local axes: x along the element from node a to node b, y in the plane of x and the
orientation vector, z = x * y. DOF order per node: u, v, w, theta_x, theta_y, theta_z.

References
----------
Przemieniecki, J. S., *Theory of Matrix Structural Analysis*, McGraw-Hill, 1968, ch. 5
and 11 (stiffness with shear deformation, consistent mass of the uniform beam).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Section:
    """Section and material of a beam.

    Attributes
    ----------
    area : float
        m^2.
    iy, iz : float
        Second moments about local y and z, m^4.
    j : float
        Torsion constant, m^4.
    e, g : float
        Young's and shear moduli, Pa.
    density : float
        kg/m^3.
    shear_factor : float or None
        Timoshenko shear coefficient (0.5 for a thin tube); None for Euler-Bernoulli.
    """

    area: float
    iy: float
    iz: float
    j: float
    e: float
    g: float
    density: float
    shear_factor: float | None = None

    @staticmethod
    def tube(outer_diameter: float, wall: float, e: float, g: float, density: float,
             timoshenko: bool = False) -> "Section":
        """Circular tube of outer diameter and wall thickness (m)."""
        d, di = outer_diameter, outer_diameter - 2 * wall
        area = np.pi * (d**2 - di**2) / 4
        i = np.pi * (d**4 - di**4) / 64
        return Section(area, i, i, 2 * i, e, g, density, 0.5 if timoshenko else None)


def local_axes(xa: np.ndarray, xb: np.ndarray, orientation: np.ndarray) -> tuple[np.ndarray, float]:
    """Rotation matrix (rows: local x, y, z in global components) and length."""
    ex = np.asarray(xb, float) - np.asarray(xa, float)
    length = float(np.linalg.norm(ex))
    ex /= length
    v = np.asarray(orientation, float)
    ez = np.cross(ex, v)
    nz = np.linalg.norm(ez)
    if nz < 1e-8 * np.linalg.norm(v):
        raise ValueError("orientation vector parallel to the element")
    ez /= nz
    return np.vstack([ex, np.cross(ez, ex), ez]), length


def _bending(ei: float, length: float, phi: float) -> np.ndarray:
    """4x4 bending stiffness (w1, t1, w2, t2) with shear parameter phi (0: Euler-Bernoulli)."""
    l = length
    c = ei / (l**3 * (1 + phi))
    return c * np.array([
        [12, 6 * l, -12, 6 * l],
        [6 * l, (4 + phi) * l**2, -6 * l, (2 - phi) * l**2],
        [-12, -6 * l, 12, -6 * l],
        [6 * l, (2 - phi) * l**2, -6 * l, (4 + phi) * l**2],
    ])


def local_stiffness(sec: Section, length: float) -> np.ndarray:
    """12x12 element stiffness in local axes."""
    l = length
    k = np.zeros((12, 12))
    ea, gj = sec.e * sec.area / l, sec.g * sec.j / l
    k[np.ix_([0, 6], [0, 6])] = ea * np.array([[1, -1], [-1, 1]])
    k[np.ix_([3, 9], [3, 9])] = gj * np.array([[1, -1], [-1, 1]])

    def phi(i):
        if sec.shear_factor is None:
            return 0.0
        return 12 * sec.e * i / (sec.shear_factor * sec.g * sec.area * l**2)

    # Bending in the x-y plane (v, theta_z) about z; in x-z (w, theta_y) about y, where a
    # positive theta_y turns +z towards -x, so the w-theta coupling changes sign.
    k[np.ix_([1, 5, 7, 11], [1, 5, 7, 11])] = _bending(sec.e * sec.iz, l, phi(sec.iz))
    s = np.diag([1, -1, 1, -1])
    k[np.ix_([2, 4, 8, 10], [2, 4, 8, 10])] = s @ _bending(sec.e * sec.iy, l, phi(sec.iy)) @ s
    return k


def local_mass(sec: Section, length: float) -> np.ndarray:
    """12x12 consistent mass in local axes (translation and torsional inertia)."""
    l = length
    m = sec.density * sec.area * l
    mm = np.zeros((12, 12))
    mm[np.ix_([0, 6], [0, 6])] = m / 6 * np.array([[2, 1], [1, 2]])
    jx = sec.density * (sec.iy + sec.iz) * l
    mm[np.ix_([3, 9], [3, 9])] = jx / 6 * np.array([[2, 1], [1, 2]])
    b = m / 420 * np.array([
        [156, 22 * l, 54, -13 * l],
        [22 * l, 4 * l**2, 13 * l, -3 * l**2],
        [54, 13 * l, 156, -22 * l],
        [-13 * l, -3 * l**2, -22 * l, 4 * l**2],
    ])
    mm[np.ix_([1, 5, 7, 11], [1, 5, 7, 11])] = b
    s = np.diag([1, -1, 1, -1])
    mm[np.ix_([2, 4, 8, 10], [2, 4, 8, 10])] = s @ b @ s
    return mm


def element_matrices(sec: Section, xa, xb, orientation) -> tuple[np.ndarray, np.ndarray]:
    """Global 12x12 stiffness and mass of one element."""
    lam, length = local_axes(xa, xb, orientation)
    t = np.kron(np.eye(4), lam)
    return t.T @ local_stiffness(sec, length) @ t, t.T @ local_mass(sec, length) @ t
