"""Quasi-steady Greenberg strip aerodynamics of a deformed blade section (CasADi SX).

Thin airfoil in a pulsating free stream (Greenberg 1947, NACA TN 1326) with the wake
lift deficiency set to one (C(k) = 1), the elastic axis and aerodynamic centre at the
quarter chord (Theodorsen's a = -1/2). No small-angle algebra: the relative air velocity
``V = V_air - V_section`` is projected on the deformed, pitched section axes, so pitch,
elastic twist, flap slope, lag velocity, advance ratio and gusts all enter through the
exact kinematics.

With ``V2 = V.e2`` (along the chord, towards the leading edge), ``V3 = V.e3`` (normal),
``U_T = -V2`` (the usual tangential velocity), ``b = c/2`` and ``omega1`` the section's
nose-up angular velocity:

* circulatory lift, perpendicular to the in-plane relative velocity, from the normal
  velocity at the three-quarter chord ``W34 = V3 + b omega1``:
  ``F_c = 1/2 rho c a W34 (V3 e2 + U_T e3)``; its moment about the quarter chord is zero;
* non-circulatory (apparent-mass) normal force at mid-chord, from the rate of the
  mid-chord normal velocity ``W12 = V3 + b omega1 / 2``: ``F_nc = pi rho b^2 dW12/dt e3``,
  and the moment about the elastic axis
  ``M_nc = -(b/2) F_nc - pi rho b^3 U_T omega1 / 2 - pi rho b^4 domega1/dt / 8``;
* profile drag along the in-plane relative velocity: ``F_d = 1/2 rho c cd0 |V| V``;
* the section's own pitching moment (camber, or a trim tab's deflection) about the quarter
  chord, nose up: ``M_0 = 1/2 rho c^2 cm0 |V|^2`` with ``|V|^2 = V2^2 + V3^2``.

For a rigid airfoil in a steady stream these reduce to Theodorsen's quasi-steady lift
``pi rho b^2 (h'' + U alpha' - b a alpha'') + 2 pi rho U b (h' + U alpha + b (1/2 - a) alpha')``
and its moment, and the ``U' alpha`` term of the apparent mass is Greenberg's
pulsating-stream addition. Reverse flow (``U_T < 0``) is not treated specially.
"""

from __future__ import annotations

import casadi as ca


def section_flow() -> ca.Function:
    """Relative flow at one section.

    Inputs: ``rot`` (3x3), ``vel`` (absolute velocity of the elastic axis, B), ``omega``
    (absolute angular velocity, section components), ``air`` (air velocity at the
    section, B), ``b`` (semichord over R).

    Outputs: ``V2``, ``V3`` (relative air velocity along the chord and normal to it),
    ``W34`` and ``W12`` (normal relative velocity at three-quarter and mid chord).
    """
    rot = ca.SX.sym("rot", 3, 3)
    vel, omega, air = ca.SX.sym("vel", 3), ca.SX.sym("omega", 3), ca.SX.sym("air", 3)
    b = ca.SX.sym("b")
    rel = ca.mtimes(rot, air - vel)
    v2, v3 = rel[1], rel[2]
    return ca.Function(
        "section_flow",
        [rot, vel, omega, air, b],
        [v2, v3, v3 + b * omega[0], v3 + 0.5 * b * omega[0]],
        ["rot", "vel", "omega", "air", "b"],
        ["V2", "V3", "W34", "W12"],
    )


def section_airloads() -> ca.Function:
    """Aerodynamic force and moment per length at one section, in section components.

    Inputs: ``V2``, ``V3``, ``W34`` (from :func:`section_flow`), ``W12dot`` (rate of the
    mid-chord normal velocity), ``omega1`` and ``omega1dot`` (nose-up angular velocity of
    the section and its rate), ``rho`` (air density over m_ref/R^2), ``chord`` (over R),
    ``a`` (lift slope, 1/rad), ``cd0``, ``nc`` (1 to include the non-circulatory terms,
    0 to drop them), ``cm0`` (pitching-moment coefficient about the quarter chord, nose up).

    Outputs: ``force`` (3, section components), ``moment`` (nose-up moment about e1).
    """
    v2, v3, w34, w12d, om1, om1d = (ca.SX.sym(n) for n in ("V2", "V3", "W34", "W12dot", "omega1", "omega1dot"))
    rho, chord, a, cd0, nc, cm0 = (ca.SX.sym(n) for n in ("rho", "chord", "a", "cd0", "nc", "cm0"))
    b = 0.5 * chord
    ut = -v2
    lift = 0.5 * rho * chord * a * w34 * ca.vertcat(0, v3, ut)
    speed = ca.sqrt(v2**2 + v3**2 + 1e-12)
    drag = 0.5 * rho * chord * cd0 * speed * ca.vertcat(0, v2, v3)
    apparent = nc * ca.pi * rho * b**2 * w12d
    force = lift + drag + ca.vertcat(0, 0, apparent)
    moment = nc * (-0.5 * b * apparent - 0.5 * ca.pi * rho * b**3 * ut * om1
                   - ca.pi * rho * b**4 * om1d / 8) + 0.5 * rho * chord**2 * cm0 * (v2**2 + v3**2)
    return ca.Function(
        "section_airloads",
        [v2, v3, w34, w12d, om1, om1d, rho, chord, a, cd0, nc, cm0],
        [force, moment],
        ["V2", "V3", "W34", "W12dot", "omega1", "omega1dot", "rho", "chord", "a", "cd0", "nc", "cm0"],
        ["force", "moment"],
    )
