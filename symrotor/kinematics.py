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


def section_kinematics() -> ca.Function:
    """Kinematics of one span station as a small Function (called at every Gauss point).

    Inputs (nondimensional, B frame): ``x`` station from the clamp; ``defl`` = [v, w, v',
    w', v'', w'', phi, phi', u]; ``rate`` = time derivatives [v, w, v', w', phi, u];
    ``pitch`` = [theta (with the blade's offset), dtheta/dtau]; ``e`` root offset over R;
    ``cone`` = [cos, sin] of the precone; ``spin`` = rotor speed over Omega_ref.

    Outputs: ``rot`` (3x3, rows e1, e2, e3 in B), ``pos`` (position of the elastic axis
    from the shaft axis, B), ``vel`` (its absolute velocity, B), ``omega`` (absolute
    angular velocity of the section, section components), ``kappa`` (curvature vector,
    section components).
    """
    x, e, spin = ca.SX.sym("x"), ca.SX.sym("e"), ca.SX.sym("spin")
    d = ca.SX.sym("defl", 9)
    r = ca.SX.sym("rate", 6)
    pitch = ca.SX.sym("pitch", 2)
    cone = ca.SX.sym("cone", 2)
    v, w, vp, wp, vpp, wpp, phi, phip, u = ca.vertsplit(d)
    vd, wd, vpd, wpd, phid, ud = ca.vertsplit(r)

    # Rotation and its span and time derivatives: alpha = theta + phi with theta' = 0.
    s = ca.SX.sym("s", 3)
    rot_s = section_rotation(s[0], s[1], s[2])
    rot_fun = ca.Function("rot", [s], [rot_s, ca.jacobian(ca.vec(rot_s), s)])
    rot, drot = rot_fun(ca.vertcat(vp, wp, pitch[0] + phi))
    rot_x = ca.reshape(ca.mtimes(drot, ca.vertcat(vpp, wpp, phip)), 3, 3)
    rot_t = ca.reshape(ca.mtimes(drot, ca.vertcat(vpd, wpd, pitch[1] + phid)), 3, 3)

    cp, sp = cone[0], cone[1]
    pos = ca.vertcat(e * cp + x + u, v, w - e * sp)
    omega_b = spin * ca.vertcat(sp, 0, cp)
    vel = ca.vertcat(ud, vd, wd) + cross(omega_b, pos)
    omega = axial_vector(rot, rot_t) + ca.mtimes(rot, omega_b)
    return ca.Function(
        "section_kinematics",
        [x, d, r, pitch, e, cone, spin],
        [rot, pos, vel, omega, axial_vector(rot, rot_x)],
        ["x", "defl", "rate", "pitch", "e", "cone", "spin"],
        ["rot", "pos", "vel", "omega", "kappa"],
    )


def blade_frame_vector(vec_rot: ca.SX, cone: ca.SX) -> ca.SX:
    """Components in B of a vector given in the rotating frame (precone ``cone`` = [c, s])."""
    c, s = cone[0], cone[1]
    return ca.vertcat(c * vec_rot[0] + s * vec_rot[2], vec_rot[1], -s * vec_rot[0] + c * vec_rot[2])


def rotating_frame_vector(vec_b: ca.SX, cone: ca.SX) -> ca.SX:
    """Components in the rotating frame of a vector given in B (inverse of the above)."""
    c, s = cone[0], cone[1]
    return ca.vertcat(c * vec_b[0] - s * vec_b[2], vec_b[1], s * vec_b[0] + c * vec_b[2])


def hub_to_rotating(vec_h: ca.SX, psi: ca.SX) -> ca.SX:
    """Components in the rotating frame of blade azimuth ``psi`` of a hub-frame vector."""
    c, s = ca.cos(psi), ca.sin(psi)
    return ca.vertcat(c * vec_h[0] + s * vec_h[1], -s * vec_h[0] + c * vec_h[1], vec_h[2])
