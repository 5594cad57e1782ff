"""Symbolic flap-lag-torsion model of a hingeless blade (Hodges-Ormiston), in CasADi.

The blade is a uniform, untwisted, inextensible beam with coincident elastic, mass and
tension axes, clamped at the root offset ``e`` and pitched at the root. Its lead, flap
and twist deflections are expanded in non-rotating clamped-free modes (Ritz/Galerkin):

``v = sum V_i(xi) q_v,i``, ``w = sum W_i(xi) q_w,i``, ``phi = sum P_i(xi) q_phi,i``,

with every shape of tip value 1 (:mod:`symrotor.shapes`), so each coordinate is its mode's
contribution to the tip deflection over R (or tip twist in rad). The coordinates are
ordered ``q = [q_w (flap), q_v (lag), q_phi (torsion)]``.

The equations come from Lagrange's equations of the exact section kinematics
(:mod:`symrotor.kinematics`), not from typed-in PDE terms:

* kinetic energy: translation of the elastic axis in the rotating frame (which carries the
  centrifugal tension through the foreshortening ``u = int (sqrt(1 - v'^2 - w'^2) - 1)``
  and the Coriolis couplings) plus the rotary inertia of the section (which carries the
  propeller moment);
* strain energy: ``1/2 (EI_flap k2^2 + EI_lag k3^2 + GJ k1^2)`` with the curvatures
  resolved in the principal bending axes, rotated from the section axes by
  ``-(1 - R) theta`` (Hodges-Ormiston's structural-coupling parameter R).

``ordering="second_order"`` keeps the Lagrangian up to third degree in the elastic
coordinates, which is exactly the residual up to second degree: the paper's ordering
scheme, with the Lagrangian structure (and the energy integral) preserved.

All quantities are nondimensional (:mod:`symrotor.conventions`); the residual is a
generalised force over ``m_ref Omega_ref^2 R^3``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import casadi as ca
import numpy as np

from . import kinematics as kin
from .parameters import PARAMETER_NAMES, unpack
from .quadrature import cumulative_matrix, gauss_legendre
from .shapes import bending_shape, torsion_shape

ORDERINGS = ("full", "second_order")


@dataclass(frozen=True)
class BladeDiscretisation:
    """What is fixed when a blade model is built.

    Attributes
    ----------
    flap_modes, lag_modes, torsion_modes : int
        Number of Ritz functions per field (each >= 0, at least one in all).
    root_offset : float
        Clamp position over R, in [0, 1).
    ordering : str
        ``"full"`` (exact kinematics) or ``"second_order"`` (the paper's ordering).
    n_gauss : int
        Gauss-Legendre points along the span.
    """

    flap_modes: int = 3
    lag_modes: int = 2
    torsion_modes: int = 2
    root_offset: float = 0.0
    ordering: str = "full"
    n_gauss: int = 24

    def __post_init__(self) -> None:
        counts = (self.flap_modes, self.lag_modes, self.torsion_modes)
        if min(counts) < 0 or sum(counts) == 0:
            raise ValueError("mode counts must be >= 0 with at least one mode")
        if self.ordering not in ORDERINGS:
            raise ValueError(f"ordering must be one of {ORDERINGS}")
        if not 0.0 <= self.root_offset < 1.0:
            raise ValueError("root_offset must be in [0, 1)")

    @property
    def n_dof(self) -> int:
        """Number of generalised coordinates."""
        return self.flap_modes + self.lag_modes + self.torsion_modes

    def slices(self) -> dict[str, slice]:
        """Index ranges of the flap, lag and torsion coordinates in ``q``."""
        nw, nv = self.flap_modes, self.lag_modes
        return {
            "flap": slice(0, nw),
            "lag": slice(nw, nw + nv),
            "torsion": slice(nw + nv, self.n_dof),
        }


def _shape_matrices(disc: BladeDiscretisation, x_b: np.ndarray) -> dict[str, np.ndarray]:
    """Shape-function values and span derivatives (per unit x/R) at stations ``x_b``."""
    length = 1.0 - disc.root_offset
    xi = x_b / length

    def stack(fun, count, order):
        if count == 0:
            return np.zeros((len(xi), 0))
        cols = [fun(n, xi, order) / length**order for n in range(1, count + 1)]
        return np.column_stack(cols)

    return {
        "W": stack(bending_shape, disc.flap_modes, 0),
        "W1": stack(bending_shape, disc.flap_modes, 1),
        "W2": stack(bending_shape, disc.flap_modes, 2),
        "V": stack(bending_shape, disc.lag_modes, 0),
        "V1": stack(bending_shape, disc.lag_modes, 1),
        "V2": stack(bending_shape, disc.lag_modes, 2),
        "P": stack(torsion_shape, disc.torsion_modes, 0),
        "P1": stack(torsion_shape, disc.torsion_modes, 1),
    }


def _section_density(ordering: str) -> ca.Function:
    """Lagrangian density ``T - U`` at one span station, as a small Function.

    Inputs (all nondimensional, B frame): ``x`` station from the clamp; ``defl`` =
    [v, w, v', w', v'', w'', phi, phi', u]; ``rate`` = time derivatives [v, w, v', w',
    phi, u]; ``pitch`` = [theta, theta_dot]; ``e`` root offset; ``p`` blade parameters.

    With ``ordering="second_order"`` the density is truncated at third order in the
    elastic deflections, counting ``u`` (and its rate) as second order since it is
    quadratic in the slopes.
    """
    x = ca.SX.sym("x")
    e = ca.SX.sym("e")
    d = ca.SX.sym("defl", 9)
    r = ca.SX.sym("rate", 6)
    pitch = ca.SX.sym("pitch", 2)
    p = ca.SX.sym("p", len(PARAMETER_NAMES))
    v, w, vp, wp, vpp, wpp, phi, phip, u = ca.vertsplit(d)
    vd, wd, vpd, wpd, phid, ud = ca.vertsplit(r)
    par = unpack(p)
    theta = pitch[0] + par["pitch_offset"]
    thetad = pitch[1]

    # Rotation and its span and time derivatives: alpha = theta + phi, theta' = 0.
    s_vp, s_wp, s_al = ca.SX.sym("vp"), ca.SX.sym("wp"), ca.SX.sym("al")
    rot_s = kin.section_rotation(s_vp, s_wp, s_al)
    args = ca.vertcat(s_vp, s_wp, s_al)
    drot_dargs = ca.jacobian(ca.vec(rot_s), args)
    jac_fun = ca.Function("rot", [args], [rot_s, drot_dargs])
    rot, drot = jac_fun(ca.vertcat(vp, wp, theta + phi))
    rot_x = ca.reshape(ca.mtimes(drot, ca.vertcat(vpp, wpp, phip)), 3, 3)
    rot_t = ca.reshape(ca.mtimes(drot, ca.vertcat(vpd, wpd, thetad + phid)), 3, 3)
    kappa = kin.axial_vector(rot, rot_x)
    omega_rel = kin.axial_vector(rot, rot_t)

    # Translation of the elastic axis: position and absolute velocity in B.
    cp, sp = ca.cos(par["precone"]), ca.sin(par["precone"])
    pos = ca.vertcat(e * cp + x + u, v, w - e * sp)
    omega_b = par["omega"] * ca.vertcat(sp, 0, cp)
    vel = ca.vertcat(ud, vd, wd) + kin.cross(omega_b, pos)
    omega_abs = omega_rel + ca.mtimes(rot, omega_b)

    m = par["mass"]
    km1, km2 = par["km1_sq"], par["km2_sq"]
    t_trans = 0.5 * m * ca.sumsqr(vel)
    t_rot = 0.5 * m * (
        (km1 + km2) * omega_abs[0] ** 2 + km1 * omega_abs[1] ** 2 + km2 * omega_abs[2] ** 2
    )

    # Principal bending axes lag the section axes by (1 - R) theta.
    delta = -(1 - par["structural_coupling"]) * theta
    k2 = ca.cos(delta) * kappa[1] + ca.sin(delta) * kappa[2]
    k3 = -ca.sin(delta) * kappa[1] + ca.cos(delta) * kappa[2]
    strain = 0.5 * (
        par["flap_stiffness"] * k2**2
        + par["lag_stiffness"] * k3**2
        + par["torsion_stiffness"] * kappa[0] ** 2
    )
    density = t_trans + t_rot - strain
    if ordering == "second_order":
        eps = ca.SX.sym("eps")
        order = ca.DM([1] * 8 + [2])
        rate_order = ca.DM([1] * 5 + [2])
        scaled = ca.substitute(
            density,
            ca.vertcat(d, r),
            ca.vertcat(d * eps**order, r * eps**rate_order),
        )
        density = ca.substitute(ca.taylor(scaled, eps, 0, 3), eps, 1)
    return ca.Function(
        "section_lagrangian",
        [x, d, r, pitch, e, p],
        [density],
        ["x", "defl", "rate", "pitch", "e", "p"],
        ["lagrangian"],
    )


class BladeModel:
    """The symbolic blade: its Lagrangian, residual, Jacobians and energy as Functions.

    Build through :func:`build_blade_model` (cached per discretisation). All Functions
    take and return nondimensional quantities; time derivatives are with respect to
    ``tau = Omega_ref t``.

    Parameters
    ----------
    disc : BladeDiscretisation
        Mode counts, quadrature, root offset and ordering.
    """

    def __init__(self, disc: BladeDiscretisation) -> None:
        self.disc = disc
        n = disc.n_dof
        self.q = ca.SX.sym("q", n)
        self.qd = ca.SX.sym("qd", n)
        self.qdd = ca.SX.sym("qdd", n)
        self.pitch = ca.SX.sym("pitch", 3)  # theta, theta', theta'' (per tau)
        self.psi = ca.SX.sym("psi")
        self.p = ca.SX.sym("p", len(PARAMETER_NAMES))
        self.lagrangian_expr = self._lagrangian(self.q, self.qd)

    # -- construction -------------------------------------------------------------
    def _fields(self, q: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
        sl = self.disc.slices()
        return q[sl["flap"]], q[sl["lag"]], q[sl["torsion"]]

    def _lagrangian(self, q: ca.SX, qd: ca.SX) -> ca.SX:
        disc = self.disc
        length = 1.0 - disc.root_offset
        x_b, wts = gauss_legendre(disc.n_gauss, 0.0, length)
        sh = _shape_matrices(disc, x_b)
        cum = cumulative_matrix(disc.n_gauss, 0.0, length)
        qw, qv, qp = self._fields(q)
        qwd, qvd, qpd = self._fields(qd)

        def field(mat, coords):
            return ca.mtimes(ca.DM(mat), coords) if mat.shape[1] else ca.SX.zeros(len(x_b))

        v, vp, vpp = field(sh["V"], qv), field(sh["V1"], qv), field(sh["V2"], qv)
        w, wp, wpp = field(sh["W"], qw), field(sh["W1"], qw), field(sh["W2"], qw)
        phi, phip = field(sh["P"], qp), field(sh["P1"], qp)
        vd, vpd = field(sh["V"], qvd), field(sh["V1"], qvd)
        wd, wpd = field(sh["W"], qwd), field(sh["W1"], qwd)
        phid = field(sh["P"], qpd)

        # Inextensible axis: u(x) = int_0^x (cos of the slope angle - 1) d xi; to second
        # order, -1/2 int (v'^2 + w'^2) (its higher terms reach L only at fourth order).
        if disc.ordering == "full":
            root = ca.sqrt(1 - vp**2 - wp**2)
            u_slope, ud_slope = root - 1, -(vp * vpd + wp * wpd) / root
        else:
            u_slope, ud_slope = -0.5 * (vp**2 + wp**2), -(vp * vpd + wp * wpd)
        u = ca.mtimes(ca.DM(cum), u_slope)
        ud = ca.mtimes(ca.DM(cum), ud_slope)

        density = _section_density(disc.ordering)
        pitch2 = self.pitch[:2]
        lag = 0
        for g in range(len(x_b)):
            defl = ca.vertcat(v[g], w[g], vp[g], wp[g], vpp[g], wpp[g], phi[g], phip[g], u[g])
            rate = ca.vertcat(vd[g], wd[g], vpd[g], wpd[g], phid[g], ud[g])
            lag += wts[g] * density(x_b[g], defl, rate, pitch2, disc.root_offset, self.p)
        return lag

    # -- public Functions ---------------------------------------------------------
    @cached_property
    def residual_expr(self) -> ca.SX:
        """``R = d/dt (dL/dqd) - dL/dq`` as an SX expression."""
        lag = self.lagrangian_expr
        dl_dqd = ca.gradient(lag, self.qd)
        dl_dq = ca.gradient(lag, self.q)
        states = ca.vertcat(self.q, self.qd, self.pitch[:2])
        rates = ca.vertcat(self.qd, self.qdd, self.pitch[1:])
        return ca.jtimes(dl_dqd, states, rates) - dl_dq

    def _inputs(self, *names: str) -> tuple[list, list]:
        table = {"q": self.q, "qd": self.qd, "qdd": self.qdd, "pitch": self.pitch,
                 "psi": self.psi, "p": self.p}
        return [table[n] for n in names], list(names)

    @cached_property
    def residual(self) -> ca.Function:
        """``blade_residual(q, qd, qdd, pitch, psi, p) -> R``.

        ``pitch = [theta, dtheta/dtau, d2theta/dtau2]`` (rad, nose up); ``psi`` the
        blade's azimuth (unused by the structure, used by aerodynamic forces);
        ``R`` the nondimensional generalised-force residual (zero on a solution).
        """
        ins, names = self._inputs("q", "qd", "qdd", "pitch", "psi", "p")
        return ca.Function("blade_residual", ins, [self.residual_expr], names, ["R"])

    @cached_property
    def jacobians(self) -> ca.Function:
        """``blade_residual_jac(q, qd, qdd, pitch, psi, p) -> (R, dR_dq, dR_dqd, dR_dqdd)``."""
        ins, names = self._inputs("q", "qd", "qdd", "pitch", "psi", "p")
        r = self.residual_expr
        outs = [r, ca.jacobian(r, self.q), ca.jacobian(r, self.qd), ca.jacobian(r, self.qdd)]
        return ca.Function(
            "blade_residual_jac", ins, outs, names, ["R", "dR_dq", "dR_dqd", "dR_dqdd"]
        )

    @cached_property
    def mass(self) -> ca.Function:
        """``blade_mass(q, pitch, p) -> M``: the mass matrix ``dR/dqdd`` (R is linear in qdd)."""
        ins, names = self._inputs("q", "pitch", "p")
        m = ca.jacobian(self.residual_expr, self.qdd)
        return ca.Function("blade_mass", ins, [m], names, ["M"])

    @cached_property
    def energy(self) -> ca.Function:
        """``blade_energy(q, qd, pitch, p) -> h``: the Jacobi integral ``qd.dL/dqd - L``.

        With the pitch held constant and no aerodynamics ``h`` is conserved: it is the
        energy of the blade in the rotating frame (kinetic energy of the relative motion
        plus strain energy minus the centrifugal potential).
        """
        lag = self.lagrangian_expr
        h = ca.dot(self.qd, ca.gradient(lag, self.qd)) - lag
        ins, names = self._inputs("q", "qd", "pitch", "p")
        return ca.Function("blade_energy", ins, [h], names, ["h"])

    # -- numeric helpers ----------------------------------------------------------
    def tip_deflection(self, q: np.ndarray) -> dict[str, float]:
        """Tip deflections of coordinates ``q``: ``w/R``, ``v/R`` and ``phi`` (rad)."""
        q = np.asarray(q, dtype=float).ravel()
        sl = self.disc.slices()
        return {
            "w_tip_over_R": float(q[sl["flap"]].sum()),
            "v_tip_over_R": float(q[sl["lag"]].sum()),
            "phi_tip": float(q[sl["torsion"]].sum()),
        }


@lru_cache(maxsize=16)
def build_blade_model(disc: BladeDiscretisation) -> BladeModel:
    """Build (once per discretisation, per process) the symbolic blade model."""
    return BladeModel(disc)
