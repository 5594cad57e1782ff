"""The nondimensional parameter vector of one blade.

Every property that may differ between blades, or that a design study may vary, is a
symbolic parameter of the blade Functions rather than a number baked into them, so one
compiled Function serves all blades of a dissimilar rotor. Only the discretisation (mode
counts, quadrature, root offset, ordering) is fixed at build time.

Scaling (see :mod:`symrotor.conventions`): mass per length by the reference blade's
``m_ref``, lengths by ``R``, time by ``1/Omega_ref``.
"""

from __future__ import annotations

from dataclasses import astuple, dataclass, fields

import numpy as np


@dataclass(frozen=True)
class BladeParameters:
    """Nondimensional properties of one blade (the entries of the vector ``p``).

    Attributes
    ----------
    mass : float
        Mass per length over ``m_ref``.
    flap_stiffness, lag_stiffness, torsion_stiffness : float
        ``EI_flap``, ``EI_lag``, ``GJ`` over ``m_ref Omega_ref^2 R^4``.
    km1_sq, km2_sq : float
        Squared mass radii of gyration over ``R^2``: about the chord line (thickness-wise
        mass spread) and about the normal to it (chord-wise mass spread);
        ``km^2 = km1^2 + km2^2``.
    structural_coupling : float
        Hodges-Ormiston's R in [0, 1]: the share of the pitch angle that rotates the
        principal bending axes.
    precone : float
        Precone angle, rad, flap up.
    omega : float
        Rotor speed over ``Omega_ref`` (1 in normal operation; varied for fan diagrams).
    pitch_offset : float
        Pitch added to the swash-plate pitch of this blade, rad, nose up.
    chord : float
        Chord over ``R``.
    lift_slope : float
        Section lift-curve slope, 1/rad.
    cd0 : float
        Section profile-drag coefficient.
    air_density : float
        ``rho R^2 / m_ref``.
    noncirculatory : float
        1 to include the non-circulatory (apparent-mass) airloads, 0 to drop them.
    """

    mass: float
    flap_stiffness: float
    lag_stiffness: float
    torsion_stiffness: float
    km1_sq: float
    km2_sq: float
    structural_coupling: float
    precone: float
    omega: float
    pitch_offset: float
    chord: float
    lift_slope: float
    cd0: float
    air_density: float
    noncirculatory: float = 1.0

    def vector(self) -> np.ndarray:
        """Return the parameters as the vector ``p`` the blade Functions take."""
        return np.array(astuple(self), dtype=float)

    def replace(self, **changes: float) -> "BladeParameters":
        """Return a copy with some entries changed."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return BladeParameters(**values)


#: Names of the entries of ``p``, in order.
PARAMETER_NAMES: tuple[str, ...] = tuple(f.name for f in fields(BladeParameters))


def unpack(p) -> dict:
    """Map each parameter name to its entry of a (symbolic or numeric) vector ``p``."""
    return {name: p[i] for i, name in enumerate(PARAMETER_NAMES)}
