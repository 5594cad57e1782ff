"""Section airloads against Theodorsen's and Greenberg's quasi-steady closed forms."""

import casadi as ca
import numpy as np
import pytest

from symrotor import aero

RHO, B, U = 1.3, 0.05, 0.8  # any density, semichord and free stream (consistent units)
A = -0.5  # Theodorsen's a: elastic axis at the quarter chord, b a from mid-chord


def _rigid_section(nc):
    """Lift (up) and nose-up moment about the elastic axis of a rigid section in a stream.

    The section moves in heave h (positive down, as in Theodorsen) and pitch alpha (nose up)
    about its elastic axis in a free stream U (which may pulsate, U'), all as functions of
    ``x = (h, h', h'', alpha, alpha', alpha'', U')`` about x = 0. Frame: y along the flight
    path (the leading edge points to +y, the air comes at -U y), z up; section axes by the
    pitch alpha about the span.
    """
    h, hd, hdd, al, ald, aldd, u, ud = (ca.SX.sym(n) for n in ("h", "hd", "hdd", "al", "ald", "aldd", "U", "Ud"))
    rot = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(al), ca.sin(al)), ca.horzcat(0, -ca.sin(al), ca.cos(al)))
    v2, v3, w34, w12 = aero.section_flow()(rot, ca.vertcat(0, 0, -hd), ca.vertcat(ald, 0, 0), ca.vertcat(0, -u, 0), B)
    # The rate of the mid-chord normal velocity along the motion.
    w12dot = ca.jtimes(w12, ca.vertcat(h, hd, al, ald, u), ca.vertcat(hd, hdd, ald, aldd, ud))
    force, moment = aero.section_airloads()(v2, v3, w34, w12dot, ald, aldd, RHO, 2 * B, 2 * np.pi, 0.0, nc, 0.0)
    lift = ca.mtimes(rot.T, force)[2]
    x = ca.vertcat(h, hd, hdd, al, ald, aldd, ud)
    return ca.Function("rigid_section", [x, u], [ca.jacobian(ca.vertcat(lift, moment), x),
                                                  ca.jacobian(ca.jacobian(lift, ud), al)])


@pytest.mark.parametrize("nc", [1.0, 0.0])
def test_quasi_steady_theodorsen_lift_and_moment(nc):
    # Theodorsen (NACA Report 496, 1935; Bisplinghoff, Ashley & Halfman, Aeroelasticity,
    # 1955, ch. 5) with C(k) = 1 and lift slope 2 pi:
    #   L = pi rho b^2 (h'' + U alpha' - b a alpha'') + 2 pi rho U b (h' + U alpha + b (1/2 - a) alpha')
    #   M = pi rho b^2 (b a h'' - U b (1/2 - a) alpha' - b^2 (1/8 + a^2) alpha'')
    #       + 2 pi rho U b^2 (a + 1/2) (h' + U alpha + b (1/2 - a) alpha')
    # the pi rho b^2 terms being the non-circulatory (apparent-mass) part, nc.
    jac, _ = (np.asarray(v) for v in _rigid_section(nc)(np.zeros(7), U))
    circ = 2 * np.pi * RHO * U * B
    nonc = nc * np.pi * RHO * B**2
    #            h   h'                 h''           alpha       alpha'
    lift = [0.0, circ, nonc, circ * U, nonc * U + circ * B * (0.5 - A), -nonc * B * A, 0.0]
    moment = [0.0, circ * B * (A + 0.5), nonc * B * A, circ * U * B * (A + 0.5),
              -nonc * U * B * (0.5 - A) + circ * B**2 * (A + 0.5) * (0.5 - A), -nonc * B**2 * (1 / 8 + A**2), 0.0]
    assert jac[0] == pytest.approx(lift, rel=1e-12, abs=1e-15)
    assert jac[1] == pytest.approx(moment, rel=1e-12, abs=1e-15)


def test_greenberg_pulsating_stream_term():
    # Greenberg (NACA TN 1326, 1947): in a pulsating stream the apparent-mass lift gains
    # pi rho b^2 U' alpha.
    _, mixed = _rigid_section(1.0)(np.zeros(7), U)
    assert float(mixed) == pytest.approx(np.pi * RHO * B**2, rel=1e-12)


def test_profile_drag_along_the_stream():
    # A section at zero incidence: the drag 1/2 rho U^2 c c_d0 acts along the stream (-y).
    v2, v3 = -U, 0.0
    force, moment = aero.section_airloads()(v2, v3, v3, 0.0, 0.0, 0.0, RHO, 2 * B, 2 * np.pi, 0.012, 1.0, 0.0)
    assert np.asarray(force).ravel() == pytest.approx([0.0, -0.5 * RHO * U**2 * 2 * B * 0.012, 0.0], rel=1e-9)
    assert float(moment) == 0.0
