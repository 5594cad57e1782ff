"""Frames, signs and units used everywhere in symrotor.

This module is the one place in the code where the conventions are stated; ``docs/theory.md``
states the same in prose with figures of the derivation.

Units
-----
Every public interface (input files, CLI output, function arguments named without a
``_nd`` suffix) is in SI: m, kg, s, N, N m, rad, rad/s, Hz. Degrees appear only in fields
whose names end in ``_deg``.

Inside the blade model everything is nondimensional with the rotor's reference values:
lengths by the radius ``R``, time by ``1/Omega_ref`` (so the azimuth is ``psi = Omega t``),
mass per length by the reference blade's ``m_ref``. Hence forces per length scale with
``m_ref Omega^2 R``, moments with ``m_ref Omega^2 R^3``, stiffnesses ``EI, GJ`` with
``m_ref Omega^2 R^4`` and energies with ``m_ref Omega^2 R^3``. Frequencies come out per
rev of ``Omega_ref``.

Frames
------
Hub frame H (non-rotating)
    x aft (towards the tail), y to the advancing side (starboard for a rotor turning
    counter-clockwise seen from above), z up along the shaft. Azimuth ``psi = 0`` with the
    blade over the tail; blade ``m`` (1-based) sits at ``psi_m = Omega t + 2 pi (m-1)/N``.
Rotating blade frame
    Rotates with the blade about z_H at ``Omega``: x radial outboard, y in the direction of
    rotation (lead), z up.
Preconed blade frame B
    The rotating frame tilted up by the precone ``beta_p`` about the lag-direction axis at
    the root offset ``e``: ``b1 = cos(beta_p) x + sin(beta_p) z``, ``b2 = y``,
    ``b3 = -sin(beta_p) x + cos(beta_p) z``. The elastic displacements are measured in B:
    ``u`` radial (foreshortening), ``v`` lead, ``w`` flap up; ``phi`` is the elastic twist,
    nose up, about the deformed elastic axis.
Deformed section frame
    ``e1`` the unit tangent of the deformed elastic axis, ``e2`` along the chord towards
    the leading edge, ``e3`` normal to the chord, up. Reached from B by the Hodges-Dowell
    sequence: lag slope angle about b3, flap slope angle about -b2, then pitch plus twist
    ``theta + phi`` about e1.

Signs
-----
Pitch ``theta = theta_0 + theta_1c cos(psi) + theta_1s sin(psi)`` is nose up positive.
"""

from __future__ import annotations

#: Standard acceleration of gravity, m/s^2 (used only to express accelerations in g).
G0 = 9.80665

#: The field names of a blade, in the order of the generalised coordinates.
FIELDS = ("flap", "lag", "torsion")

#: Largest magnitude of a generalised coordinate (a tip deflection over R, a tip twist in
#: rad) a blade can have: beyond it a solution has diverged (a march stops there rather
#: than run on to overflow), and a saved state holding more is refused.
MAX_COORDINATE = 10.0
