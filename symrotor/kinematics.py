"""Symbolic kinematics of a deformed blade section (CasADi SX).

Frames are those of :mod:`symrotor.conventions`: the preconed blade frame B and the
deformed section frame (e1 tangent, e2 chord towards the leading edge, e3 up). All
quantities are nondimensional (lengths by R, time by 1/Omega_ref).

A rotation matrix ``C`` here has the deformed triad as rows in B components,
``e_i = C_ij b_j``; vector components transform as ``a_e = C a_B``.
"""

from __future__ import annotations

import casadi as ca


def _rot_x(c: ca.SX, s: ca.SX) -> ca.SX:
    """Frame rotation about the first axis by the angle with cosine c and sine s."""
    return ca.vertcat(
        ca.horzcat(1, 0, 0), ca.horzcat(0, c, s), ca.horzcat(0, -s, c)
    )


def section_rotation(vp: ca.SX, wp: ca.SX, alpha: ca.SX) -> ca.SX:
    """Rotation from the blade frame B to the deformed section frame.

    Hodges-Dowell sequence: lag angle ``zeta`` about b3, flap angle ``beta`` about the
    new -y axis, then ``alpha = theta + phi`` about the tangent. For an inextensible axis
    the tangent is ``(sqrt(1 - v'^2 - w'^2), v', w')``, which fixes
    ``sin(beta) = w'`` and ``cos(beta) sin(zeta) = v'`` without trigonometric functions.

    Parameters
    ----------
    vp, wp : casadi.SX
        Lead and flap slopes ``dv/dx``, ``dw/dx`` (B frame).
    alpha : casadi.SX
        Pitch plus elastic twist, rad, nose up.

    Returns
    -------
    casadi.SX
        3x3 matrix ``C`` (rows: e1, e2, e3 in B components).
    """
    cb = ca.sqrt(1 - wp**2)
    sb = wp
    cz = ca.sqrt(1 - vp**2 - wp**2) / cb
    sz = vp / cb
    t_lag = ca.vertcat(ca.horzcat(cz, sz, 0), ca.horzcat(-sz, cz, 0), ca.horzcat(0, 0, 1))
    t_flap = ca.vertcat(ca.horzcat(cb, 0, sb), ca.horzcat(0, 1, 0), ca.horzcat(-sb, 0, cb))
    t_twist = _rot_x(ca.cos(alpha), ca.sin(alpha))
    return ca.mtimes([t_twist, t_flap, t_lag])


def axial_vector(rot: ca.SX, drot: ca.SX) -> ca.SX:
    """Axial vector of ``drot C^T`` in the rotated frame.

    With ``drot`` the derivative of ``C`` along the span this is the curvature vector
    ``(kappa1, kappa2, kappa3)`` (twist rate, flap-wise, lag-wise); with the time
    derivative it is the angular velocity relative to B. Both in deformed-frame
    components.
    """
    k = ca.mtimes(drot, rot.T)
    return ca.vertcat(k[1, 2], k[2, 0], k[0, 1])


def cross(a: ca.SX, b: ca.SX) -> ca.SX:
    """Cross product of two 3-vectors."""
    return ca.cross(a, b)
