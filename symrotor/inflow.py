"""Uniform inflow from momentum theory (Glauert), written once for every solver.

With the shaft tilted ``alpha_s`` nose down (positive) in forward flight at advance ratio
``mu``, the inflow ratio through the disc (positive down through it, over ``Omega R``) is

``lambda = mu tan(alpha_s) + C_T / (2 sqrt(mu^2 + lambda^2))``,

with ``C_T = T / (rho pi R^2 (Omega R)^2)`` (:meth:`symrotor.rotordata.RotorData.thrust_reference`).
"""

from __future__ import annotations

import math


def momentum_residual(lam, mu, shaft_angle: float, ct):
    """``lambda - mu tan(alpha_s) - C_T / (2 sqrt(mu^2 + lambda^2))``: zero on the momentum law.

    ``lam``, ``mu`` and ``ct`` may be floats or CasADi expressions; ``shaft_angle`` is in
    rad, nose down positive.
    """
    return lam - mu * math.tan(shaft_angle) - ct / (2 * (mu**2 + lam**2) ** 0.5)
