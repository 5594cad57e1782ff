"""The nondimensional parameter vector of one blade.

Every property that may differ between blades, or that a design study may vary, is a
symbolic parameter of the blade Functions rather than a number baked into them, so one
compiled Function serves all blades of a dissimilar rotor. Only the discretisation (mode
counts, quadrature, root offset, ordering) is fixed at build time.

Scaling (see :mod:`symrotor.conventions`): mass per length by the reference blade's
``m_ref``, lengths by ``R``, time by ``1/Omega_ref``.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np


@dataclass(frozen=True, kw_only=True)
class BladeFeatures:
    """Per-blade values of the concentrated masses and spanwise distributions, one entry per
    mass or node of the discretisation (empty without them); the units are those of the
    class that holds them (:class:`BladeParameters`: nondimensional, rotor data: SI).
    """

    point_mass: tuple = ()
    point_offset: tuple = ()
    mass_factors: tuple = ()
    flap_stiffness_factors: tuple = ()
    lag_stiffness_factors: tuple = ()
    torsion_stiffness_factors: tuple = ()


@dataclass(frozen=True)
class BladeParameters(BladeFeatures):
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
    cm0 : float
        Section pitching-moment coefficient about the quarter chord (the elastic axis),
        nose up, on the trim tab's stations.
    point_mass : tuple of float
        Concentrated masses over ``m_ref R``, one per station of the discretisation.
    point_offset : tuple of float
        Their chordwise offsets from the elastic axis over R, towards the leading edge.
    mass_factors, flap_stiffness_factors, lag_stiffness_factors, torsion_stiffness_factors : tuple of float
        Nodal values of the piecewise-linear distributions, as factors of ``mass``,
        ``flap_stiffness``, ``lag_stiffness`` and ``torsion_stiffness``: the local value is
        the entry times the interpolated factor. The mass factor scales the section's
        rotary inertia too (the radii of gyration stay). Empty for a uniform blade.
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
    cm0: float = 0.0

    def vector(self) -> np.ndarray:
        """Return the parameters as the vector ``p`` the blade Functions take (:func:`parameter_names`)."""
        scalars = [getattr(self, name) for name in PARAMETER_NAMES]
        return np.array(scalars + [v for group in VECTOR_GROUPS for v in getattr(self, group)], dtype=float)

    @classmethod
    def from_vector(cls, p, disc=None) -> "BladeParameters":
        """The parameters of a vector ``p`` laid out for discretisation ``disc``
        (:func:`parameter_names`; the inverse of :meth:`vector`)."""
        p = np.asarray(p, dtype=float).ravel()
        if len(p) != len(parameter_names(disc)):
            raise ValueError(f"p has {len(p)} entries; the discretisation needs {len(parameter_names(disc))}")
        values = unpack(p, disc)
        return cls(**{k: float(v) if k in PARAMETER_NAMES else tuple(float(x) for x in v) for k, v in values.items()})

    def replace(self, **changes) -> "BladeParameters":
        """Return a copy with some entries changed."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return BladeParameters(**values)


#: The entries of ``p`` per concentrated mass and per node of the distributions, in order.
POINT_GROUPS = ("point_mass", "point_offset")
DISTRIBUTED = ("mass", "flap_stiffness", "lag_stiffness", "torsion_stiffness")
FACTOR_GROUPS = tuple(f"{name}_factors" for name in DISTRIBUTED)
VECTOR_GROUPS = POINT_GROUPS + FACTOR_GROUPS

#: Names of the scalar entries of ``p``, in order: the first entries of every blade's ``p``.
PARAMETER_NAMES: tuple[str, ...] = tuple(f.name for f in fields(BladeParameters) if f.name not in VECTOR_GROUPS)


def group_sizes(disc) -> dict[str, int]:
    """Number of entries of each vector group for a discretisation ``disc``."""
    n_points, n_nodes = len(disc.point_masses), disc.n_nodes
    return {g: n_points if g in POINT_GROUPS else n_nodes for g in VECTOR_GROUPS}


def parameter_names(disc=None) -> tuple[str, ...]:
    """Names of every entry of ``p`` for discretisation ``disc`` (a
    :class:`symrotor.discretisation.BladeDiscretisation`), in order.

    The scalar entries (:data:`PARAMETER_NAMES`), then ``point_mass[k]``,
    ``point_offset[k]`` per concentrated mass and ``mass_factors[k]``,
    ``flap_stiffness_factors[k]``, ... per node. Without ``disc``, the scalar entries.
    """
    if disc is None:
        return PARAMETER_NAMES
    sizes = group_sizes(disc)
    return PARAMETER_NAMES + tuple(f"{g}[{k}]" for g in VECTOR_GROUPS for k in range(sizes[g]))


def unpack(p, disc=None) -> dict:
    """Map each scalar parameter name to its entry of a (symbolic or numeric) vector ``p``
    and, given the discretisation ``disc``, each vector group to the list of its entries."""
    out = {name: p[i] for i, name in enumerate(PARAMETER_NAMES)}
    if disc is not None:
        start = len(PARAMETER_NAMES)
        for group, size in group_sizes(disc).items():
            out[group] = [p[start + k] for k in range(size)]
            start += size
    return out


def check_layout(params: BladeParameters, disc) -> None:
    """Raise ValueError unless the vector groups of ``params`` have the sizes ``disc`` needs."""
    for group, size in group_sizes(disc).items():
        if len(getattr(params, group)) != size:
            raise ValueError(f"{group} has {len(getattr(params, group))} entries; the discretisation needs {size}")
