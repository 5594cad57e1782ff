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

from . import aero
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
    lag_modes: int = 3
    torsion_modes: int = 2
    root_offset: float = 0.0
    ordering: str = "full"
    n_gauss: int = 16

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


def _shape_matrices(disc: BladeDiscretisation, x_b: np.ndarray, order: int = 2) -> dict[str, np.ndarray]:
    """Shape-function values and span derivatives (per unit x/R) at stations ``x_b``.

    Keys ``W``, ``W1``, ... hold the flap shapes and their derivatives, ``V..`` lag and
    ``P..`` torsion, up to ``order`` for bending and ``order - 1`` for torsion.
    """
    length = 1.0 - disc.root_offset
    xi = x_b / length

    def stack(fun, count, k):
        if count == 0:
            return np.zeros((len(xi), 0))
        return np.column_stack([fun(n, xi, k) / length**k for n in range(1, count + 1)])

    out = {}
    for k in range(order + 1):
        sfx = str(k) if k else ""
        out["W" + sfx] = stack(bending_shape, disc.flap_modes, k)
        out["V" + sfx] = stack(bending_shape, disc.lag_modes, k)
        if k < order:
            out["P" + sfx] = stack(torsion_shape, disc.torsion_modes, k)
    return out


def _principal_curvatures(kappa: ca.SX, theta: ca.SX, par: dict) -> tuple[ca.SX, ca.SX, ca.SX]:
    """Curvatures in the principal bending axes, which lag the section axes by (1 - R) theta."""
    delta = -(1 - par["structural_coupling"]) * theta
    k2 = ca.cos(delta) * kappa[1] + ca.sin(delta) * kappa[2]
    k3 = -ca.sin(delta) * kappa[1] + ca.cos(delta) * kappa[2]
    return k2, k3, delta


def _strain_energy(kappa: ca.SX, theta: ca.SX, par: dict) -> ca.SX:
    """Strain energy per length ``1/2 (EI_flap k2p^2 + EI_lag k3p^2 + GJ k1^2)``."""
    k2, k3, _ = _principal_curvatures(kappa, theta, par)
    return 0.5 * (par["flap_stiffness"] * k2**2 + par["lag_stiffness"] * k3**2
                  + par["torsion_stiffness"] * kappa[0] ** 2)


def _elastic_moment(kappa: ca.SX, theta: ca.SX, par: dict) -> ca.SX:
    """Internal elastic moment (outboard part on inboard part), section components.

    The gradient of the strain energy with respect to the curvatures.
    """
    k2, k3, delta = _principal_curvatures(kappa, theta, par)
    m2p, m3p = par["flap_stiffness"] * k2, par["lag_stiffness"] * k3
    c, s = ca.cos(delta), ca.sin(delta)
    return ca.vertcat(par["torsion_stiffness"] * kappa[0], c * m2p - s * m3p, s * m2p + c * m3p)


def _section_lagrangian(ordering: str) -> ca.Function:
    """Lagrangian density ``T - U`` at one span station, as a small Function.

    Inputs are those of :func:`symrotor.kinematics.section_kinematics` plus the blade
    parameters ``p``. With ``ordering="second_order"`` the density is truncated at third
    order in the elastic deflections, counting ``u`` (and its rate) as second order since
    it is quadratic in the slopes.
    """
    kin_fun = kin.section_kinematics()
    x, e, spin = ca.SX.sym("x"), ca.SX.sym("e"), ca.SX.sym("spin")
    d, r = ca.SX.sym("defl", 9), ca.SX.sym("rate", 6)
    pitch, cone = ca.SX.sym("pitch", 2), ca.SX.sym("cone", 2)
    p = ca.SX.sym("p", len(PARAMETER_NAMES))
    par = unpack(p)
    _, _, vel, omega, kappa = kin_fun(x, d, r, pitch, e, cone, spin)

    m = par["mass"]
    km1, km2 = par["km1_sq"], par["km2_sq"]
    t_trans = 0.5 * m * ca.sumsqr(vel)
    t_rot = 0.5 * m * ((km1 + km2) * omega[0] ** 2 + km1 * omega[1] ** 2 + km2 * omega[2] ** 2)
    density = t_trans + t_rot - _strain_energy(kappa, pitch[0], par)
    if ordering == "second_order":
        eps = ca.SX.sym("eps")
        order = ca.DM([1] * 8 + [2])
        rate_order = ca.DM([1] * 5 + [2])
        scaled = ca.substitute(density, ca.vertcat(d, r), ca.vertcat(d * eps**order, r * eps**rate_order))
        density = ca.substitute(ca.taylor(scaled, eps, 0, 3), eps, 1)
    return ca.Function(
        "section_lagrangian", [x, d, r, pitch, e, cone, spin, p], [density],
        ["x", "defl", "rate", "pitch", "e", "cone", "spin", "p"], ["lagrangian"],
    )


class BladeModel:
    """The symbolic blade: residual, Jacobians, energy and root loads as Functions.

    Build through :func:`build_blade_model` (cached per discretisation). All Functions
    take and return nondimensional quantities; time derivatives are with respect to
    ``tau = Omega_ref t``. Common inputs:

    ``q, qd, qdd``
        Generalised coordinates ``[flap, lag, torsion]`` and their rates.
    ``pitch``
        ``[theta, dtheta/dtau, d2theta/dtau2]``: swash-plate pitch of this blade, rad,
        nose up (the blade's ``pitch_offset`` parameter is added inside).
    ``psi``
        Azimuth of the blade, rad (0 over the tail).
    ``flight``
        Air velocity at the hub in the hub frame H over ``Omega_ref R`` and its rate:
        ``[Vx, Vy, Vz, dVx/dtau, dVy/dtau, dVz/dtau]``. Steady flight with uniform
        inflow is ``[mu, 0, -lambda, 0, 0, 0]``; gusts add to it.
    ``p``
        Blade parameters (:mod:`symrotor.parameters`).

    Parameters
    ----------
    disc : BladeDiscretisation
        Mode counts, quadrature, root offset and ordering.
    """

    FULL_INPUTS = ("q", "qd", "qdd", "pitch", "psi", "flight", "p")

    def __init__(self, disc: BladeDiscretisation) -> None:
        self.disc = disc
        n = disc.n_dof
        self.q = ca.SX.sym("q", n)
        self.qd = ca.SX.sym("qd", n)
        self.qdd = ca.SX.sym("qdd", n)
        self.pitch = ca.SX.sym("pitch", 3)
        self.psi = ca.SX.sym("psi")
        self.flight = ca.SX.sym("flight", 6)
        self.p = ca.SX.sym("p", len(PARAMETER_NAMES))
        self.par = unpack(self.p)
        self.cone = ca.vertcat(ca.cos(self.par["precone"]), ca.sin(self.par["precone"]))
        self.theta = ca.vertcat(self.pitch[0] + self.par["pitch_offset"], self.pitch[1])
        self._build_stations()

    # -- construction -------------------------------------------------------------
    def _fields(self, q: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
        sl = self.disc.slices()
        return q[sl["flap"]], q[sl["lag"]], q[sl["torsion"]]

    def _time_derivative(self, expr: ca.SX) -> ca.SX:
        """Total derivative along the motion: through q, qd, pitch, psi and the air."""
        states = ca.vertcat(self.q, self.qd, self.pitch[:2], self.psi, self.flight[:3])
        rates = ca.vertcat(self.qd, self.qdd, self.pitch[1:], self.par["omega"], self.flight[3:])
        return ca.jtimes(expr, states, rates)

    def _build_stations(self) -> None:
        """Local deflections at the Gauss points, the Lagrangian and the station kinematics."""
        disc = self.disc
        length = 1.0 - disc.root_offset
        x_b, wts = gauss_legendre(disc.n_gauss, 0.0, length)
        sh = _shape_matrices(disc, x_b)
        cum = cumulative_matrix(disc.n_gauss, 0.0, length)
        qw, qv, qp = self._fields(self.q)
        qwd, qvd, qpd = self._fields(self.qd)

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

        density = _section_lagrangian(disc.ordering)
        kin_fun = kin.section_kinematics()
        common = (disc.root_offset, self.cone, self.par["omega"])
        lag = 0
        self.stations = []
        for g in range(len(x_b)):
            defl = ca.vertcat(v[g], w[g], vp[g], wp[g], vpp[g], wpp[g], phi[g], phip[g], u[g])
            rate = ca.vertcat(vd[g], wd[g], vpd[g], wpd[g], phid[g], ud[g])
            lag += wts[g] * density(x_b[g], defl, rate, self.theta, *common, self.p)
            rot, pos, vel, omega, _ = kin_fun(x_b[g], defl, rate, self.theta, *common)
            self.stations.append({"x": x_b[g], "w": wts[g], "rot": rot, "pos": pos,
                                  "vel": vel, "omega": omega})
        self.lagrangian_expr = lag

    # -- aerodynamics ---------------------------------------------------------------
    @cached_property
    def _flow(self) -> list[tuple]:
        """Relative flow ``(V2, V3, W34, W12)`` at every station."""
        flow = aero.section_flow()
        air_rot = kin.hub_to_rotating(self.flight[:3], self.psi)
        air_b = kin.blade_frame_vector(air_rot, self.cone)
        b = 0.5 * self.par["chord"]
        return [flow(s["rot"], s["vel"], s["omega"], air_b, b) for s in self.stations]

    @cached_property
    def _airloads(self) -> list[tuple[ca.SX, ca.SX]]:
        """Section force (section components) and nose-up moment at every station."""
        loads = aero.section_airloads()
        w12 = ca.vertcat(*[f[3] for f in self._flow])
        om1 = ca.vertcat(*[s["omega"][0] for s in self.stations])
        w12dot, om1dot = self._time_derivative(w12), self._time_derivative(om1)
        par = self.par
        return [
            loads(v2, v3, w34, w12dot[g], om1[g], om1dot[g], par["air_density"], par["chord"],
                  par["lift_slope"], par["cd0"], par["noncirculatory"])
            for g, (v2, v3, w34, _) in enumerate(self._flow)
        ]

    @cached_property
    def aero_force_expr(self) -> ca.SX:
        """Generalised aerodynamic forces by Kane's method: sum of F . dV/dqd + M . domega/dqd.

        The loads are frozen while the virtual power is differentiated with respect to the
        rates, which gives exactly the partial velocities of each station.
        """
        ns = len(self.stations)
        f_sym, m_sym = ca.SX.sym("F", 3, ns), ca.SX.sym("M", ns)
        power = 0
        for g, s in enumerate(self.stations):
            power += s["w"] * (ca.dot(f_sym[:, g], ca.mtimes(s["rot"], s["vel"])) + m_sym[g] * s["omega"][0])
        q_frozen = ca.gradient(power, self.qd)
        forces = ca.horzcat(*[f for f, _ in self._airloads])
        moments = ca.vertcat(*[m for _, m in self._airloads])
        q_aero = ca.substitute(q_frozen, ca.vertcat(ca.vec(f_sym), m_sym),
                               ca.vertcat(ca.vec(forces), moments))
        if self.disc.ordering == "second_order":
            eps = ca.SX.sym("eps")
            z = ca.vertcat(self.q, self.qd, self.qdd)
            q_aero = ca.substitute(ca.taylor(ca.substitute(q_aero, z, eps * z), eps, 0, 2), eps, 1)
        return q_aero

    # -- residual -----------------------------------------------------------------
    @cached_property
    def structural_residual_expr(self) -> ca.SX:
        """``d/dt (dL/dqd) - dL/dq`` (structure and inertia, no air)."""
        lag = self.lagrangian_expr
        dl_dqd = ca.gradient(lag, self.qd)
        dl_dq = ca.gradient(lag, self.q)
        states = ca.vertcat(self.q, self.qd, self.pitch[:2])
        rates = ca.vertcat(self.qd, self.qdd, self.pitch[1:])
        return ca.jtimes(dl_dqd, states, rates) - dl_dq

    @cached_property
    def residual_expr(self) -> ca.SX:
        """The blade residual ``d/dt (dL/dqd) - dL/dq - Q_aero``."""
        return self.structural_residual_expr - self.aero_force_expr

    def _inputs(self, *names: str) -> tuple[list, list]:
        table = {"q": self.q, "qd": self.qd, "qdd": self.qdd, "pitch": self.pitch,
                 "psi": self.psi, "flight": self.flight, "p": self.p}
        return [table[n] for n in names], list(names)

    def _function(self, name: str, inputs: tuple, outputs: dict) -> ca.Function:
        ins, names = self._inputs(*inputs)
        return ca.Function(name, ins, list(outputs.values()), names, list(outputs))

    # -- public Functions ---------------------------------------------------------
    @cached_property
    def residual(self) -> ca.Function:
        """``blade_residual(q, qd, qdd, pitch, psi, flight, p) -> R`` (zero on a solution)."""
        return self._function("blade_residual", self.FULL_INPUTS, {"R": self.residual_expr})

    @cached_property
    def jacobians(self) -> ca.Function:
        """``blade_residual_jac(...) -> (R, dR_dq, dR_dqd, dR_dqdd)``, inputs as the residual."""
        r = self.residual_expr
        return self._function("blade_residual_jac", self.FULL_INPUTS, {
            "R": r, "dR_dq": ca.jacobian(r, self.q), "dR_dqd": ca.jacobian(r, self.qd),
            "dR_dqdd": ca.jacobian(r, self.qdd)})

    @cached_property
    def residual_mass(self) -> ca.Function:
        """``blade_residual_mass(...) -> (R, dR_dqdd)``, inputs as the residual.

        ``R`` is linear in ``qdd``, so this is what an explicit acceleration needs:
        ``qdd = qdd_0 - dR_dqdd^-1 R(q, qd, qdd_0)``.
        """
        r = self.residual_expr
        return self._function("blade_residual_mass", self.FULL_INPUTS, {
            "R": r, "dR_dqdd": ca.jacobian(r, self.qdd)})

    @cached_property
    def sensitivities(self) -> ca.Function:
        """``blade_residual_sens(...) -> (R, dR_dq, dR_dqd, dR_dqdd, dR_dpitch, dR_dflight)``.

        The Jacobians a trim needs: also with respect to the pitch and the air velocity.
        """
        r = self.residual_expr
        return self._function("blade_residual_sens", self.FULL_INPUTS, {
            "R": r, "dR_dq": ca.jacobian(r, self.q), "dR_dqd": ca.jacobian(r, self.qd),
            "dR_dqdd": ca.jacobian(r, self.qdd), "dR_dpitch": ca.jacobian(r, self.pitch),
            "dR_dflight": ca.jacobian(r, self.flight)})

    @cached_property
    def mass(self) -> ca.Function:
        """``blade_mass(q, pitch, p) -> M``: ``dR/dqdd`` of the structure in vacuum."""
        m = ca.jacobian(self.structural_residual_expr, self.qdd)
        return self._function("blade_mass", ("q", "pitch", "p"), {"M": m})

    @cached_property
    def energy(self) -> ca.Function:
        """``blade_energy(q, qd, pitch, p) -> h``: the Jacobi integral ``qd.dL/dqd - L``.

        With the pitch held constant and no aerodynamics ``h`` is conserved: it is the
        energy of the blade in the rotating frame (kinetic energy of the relative motion
        plus strain energy minus the centrifugal potential).
        """
        lag = self.lagrangian_expr
        h = ca.dot(self.qd, ca.gradient(lag, self.qd)) - lag
        return self._function("blade_energy", ("q", "qd", "pitch", "p"), {"h": h})

    @cached_property
    def section_flow(self) -> ca.Function:
        """``blade_section_flow(q, qd, pitch, psi, flight, p) -> (x, U_T, U_P)`` at the Gauss points.

        ``x`` is the station from the clamp over R; ``U_T = -V.e2`` and ``U_P = -V.e3`` are
        the relative air velocity along and normal to the deformed, pitched chord (over
        Omega_ref R), so the section's angle of attack is ``atan2(-U_P, U_T)``.
        """
        return self._function("blade_section_flow", ("q", "qd", "pitch", "psi", "flight", "p"), {
            "x": ca.DM([s["x"] for s in self.stations]),
            "U_T": ca.vertcat(*[-f[0] for f in self._flow]),
            "U_P": ca.vertcat(*[-f[1] for f in self._flow])})

    @cached_property
    def root_loads(self) -> ca.Function:
        """``blade_root_loads(...) -> (F, M)`` by force summation, inputs as the residual.

        The force and moment the blade exerts on the hub at its clamp, in the rotating
        frame (x radial, y lead, z up; moment about the clamp point): the span integral of
        the aerodynamic minus the inertial loads (translation and section rotary inertia).
        Nondimensional: ``F`` over ``m_ref Omega_ref^2 R^2``, ``M`` over ``m_ref Omega_ref^2 R^3``.
        """
        par, cone = self.par, self.cone
        omega_b = par["omega"] * ca.vertcat(cone[1], 0, cone[0])
        inertia = par["mass"] * ca.vertcat(par["km1_sq"] + par["km2_sq"], par["km1_sq"], par["km2_sq"])
        clamp = ca.vertcat(self.disc.root_offset * cone[0], 0, -self.disc.root_offset * cone[1])
        force, moment = 0, 0
        for s, (f_e, m_e) in zip(self.stations, self._airloads):
            acc = self._time_derivative(s["vel"]) + kin.cross(omega_b, s["vel"])
            f = ca.mtimes(s["rot"].T, f_e) - par["mass"] * acc
            h = ca.mtimes(s["rot"].T, inertia * s["omega"])
            hdot = self._time_derivative(h) + kin.cross(omega_b, h)
            force += s["w"] * f
            moment += s["w"] * (kin.cross(s["pos"] - clamp, f) + s["rot"][0, :].T * m_e - hdot)
        return self._function("blade_root_loads", self.FULL_INPUTS, {
            "F": kin.rotating_frame_vector(force, cone), "M": kin.rotating_frame_vector(moment, cone)})

    @cached_property
    def root_loads_modal(self) -> ca.Function:
        """``blade_root_loads_modal(q, pitch, p) -> (M, S)`` from the elastic curvatures at the clamp.

        ``M`` is the elastic moment the blade exerts on the hub (rotating frame, about the
        clamp); ``S`` the transverse shear ``b1 x dM/dx`` it implies (the radial tension of
        an inextensible blade has no elastic counterpart, so ``S[0]`` is zero).
        """
        sh = _shape_matrices(self.disc, np.array([0.0]), order=3)
        qw, qv, qp = self._fields(self.q)

        def at_root(key, coords):
            return ca.mtimes(ca.DM(sh[key]), coords)[0] if sh[key].shape[1] else ca.SX(0)

        # Root quantities: s = (v', w', phi) vanish at the clamp; ds is their span
        # derivative and dds the next one (third derivatives of the bending shapes).
        s, ds = ca.SX.sym("s", 3), ca.SX.sym("ds", 3)
        rot_s = kin.section_rotation(s[0], s[1], self.theta[0] + s[2])
        kappa = kin.axial_vector(rot_s, ca.reshape(ca.jtimes(ca.vec(rot_s), s, ds), 3, 3))
        m_b = ca.mtimes(rot_s.T, _elastic_moment(kappa, self.theta[0], self.par))
        d1 = ca.vertcat(at_root("V2", qv), at_root("W2", qw), at_root("P1", qp))
        d2 = ca.vertcat(at_root("V3", qv), at_root("W3", qw), at_root("P2", qp))
        dm_b = ca.jtimes(m_b, ca.vertcat(s, ds), ca.vertcat(ds, d2))
        at_clamp = (ca.vertcat(s, ds), ca.vertcat(ca.DM.zeros(3), d1))
        m_root, dm_root = ca.substitute(m_b, *at_clamp), ca.substitute(dm_b, *at_clamp)
        shear = kin.cross(ca.DM([1, 0, 0]), dm_root)
        return self._function("blade_root_loads_modal", ("q", "pitch", "p"), {
            "M": kin.rotating_frame_vector(m_root, self.cone),
            "S": kin.rotating_frame_vector(shear, self.cone)})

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
