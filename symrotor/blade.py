"""Symbolic flap-lag-torsion model of a hingeless blade (Hodges-Ormiston), in CasADi.

The blade is an untwisted, inextensible beam with coincident elastic, mass and tension
axes, clamped at the root offset ``e`` and pitched at the root; uniform, or with
piecewise-linear mass and stiffness, concentrated masses on the chord line and a trim
tab's section moment (docs/theory.md section 4a). Its lead, flap and twist deflections
are expanded in the uniform blade's non-rotating clamped-free modes (Ritz/Galerkin):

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

The model is assembled by three builders -- the structure (:func:`build_structure`: station
kinematics and the Lagrangian), the airloads (:func:`section_flows`,
:func:`section_airloads`, :func:`generalised_airloads`) and the root loads
(:func:`summed_root_loads`, :func:`modal_root_loads`) -- and offered to the solvers only as
the named Functions of :mod:`symrotor.blade_functions`, through
:func:`symrotor.models.build_blade_model`.
"""

from __future__ import annotations

from functools import cached_property

import casadi as ca
import numpy as np

from . import aero
from . import kinematics as kin
from .blade_functions import BLADE_FUNCTIONS, BladeFunctions
from .discretisation import ORDERINGS, BladeDiscretisation
from .parameters import DISTRIBUTED, PARAMETER_NAMES, parameter_names, unpack
from .quadrature import gauss_legendre

__all__ = ["ORDERINGS", "BladeDiscretisation", "BladeModel", "BladeSymbols"]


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


def _ordered(density: ca.SX, d: ca.SX, r: ca.SX) -> ca.SX:
    """A Lagrangian density truncated at third order in the station's deflections ``d`` and
    rates ``r``, counting ``u`` (and its rate) as second order since it is quadratic in the
    slopes: the ordering scheme."""
    eps = ca.SX.sym("eps")
    order = ca.DM([1] * 8 + [2])
    rate_order = ca.DM([1] * 5 + [2])
    scaled = ca.substitute(density, ca.vertcat(d, r), ca.vertcat(d * eps**order, r * eps**rate_order))
    return ca.substitute(ca.taylor(scaled, eps, 0, 3), eps, 1)


def _section_lagrangian(ordering: str) -> ca.Function:
    """Lagrangian density ``T - U`` at one span station, as a small Function.

    Inputs are those of :func:`symrotor.kinematics.section_kinematics` plus the scalar
    blade parameters ``p`` (:data:`symrotor.parameters.PARAMETER_NAMES`) with the
    station's mass and stiffness. With ``ordering="second_order"`` the density is
    truncated by :func:`_ordered`.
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
        density = _ordered(density, d, r)
    return ca.Function(
        "section_lagrangian", [x, d, r, pitch, e, cone, spin, p], [density],
        ["x", "defl", "rate", "pitch", "e", "cone", "spin", "p"], ["lagrangian"],
    )


def point_kinematics(rot: ca.SX, pos: ca.SX, vel: ca.SX, omega: ca.SX, offset: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Position and absolute velocity (B frame) of a point at ``offset`` (over R) along the
    section's chord, towards the leading edge, from the elastic axis.

    The chord direction ``e2`` turns with the section's absolute angular velocity
    ``omega`` (section components): ``de2/dt = omega x e2 = (-omega3, 0, omega1)``.
    """
    along = ca.vertcat(-omega[2], 0, omega[0])
    return pos + offset * rot[1, :].T, vel + offset * ca.mtimes(rot.T, along)


def _point_lagrangian(ordering: str) -> ca.Function:
    """Kinetic energy ``1/2 M |V|^2`` of a concentrated mass ``M`` at a chordwise offset, as a
    small Function with the inputs of :func:`symrotor.kinematics.section_kinematics` plus
    ``mass`` and ``offset``; ordered like the section density (:func:`_ordered`)."""
    kin_fun = kin.section_kinematics()
    x, e, spin = ca.SX.sym("x"), ca.SX.sym("e"), ca.SX.sym("spin")
    d, r = ca.SX.sym("defl", 9), ca.SX.sym("rate", 6)
    pitch, cone = ca.SX.sym("pitch", 2), ca.SX.sym("cone", 2)
    mass, offset = ca.SX.sym("mass"), ca.SX.sym("offset")
    rot, pos, vel, omega, _ = kin_fun(x, d, r, pitch, e, cone, spin)
    energy = 0.5 * mass * ca.sumsqr(point_kinematics(rot, pos, vel, omega, offset)[1])
    if ordering == "second_order":
        energy = _ordered(energy, d, r)
    return ca.Function(
        "point_lagrangian", [x, d, r, pitch, e, cone, spin, mass, offset], [energy],
        ["x", "defl", "rate", "pitch", "e", "cone", "spin", "mass", "offset"], ["lagrangian"],
    )


class BladeSymbols:
    """The symbolic inputs of the blade Functions (:mod:`symrotor.blade_functions`) and what
    follows from them directly: the parameters by name, the precone and the pitch with the
    blade's offset.

    Parameters
    ----------
    disc : BladeDiscretisation
        Its mode count and features fix the sizes of ``q`` and ``p``.
    """

    def __init__(self, disc: BladeDiscretisation) -> None:
        n = disc.n_dof
        self.q = ca.SX.sym("q", n)
        self.qd = ca.SX.sym("qd", n)
        self.qdd = ca.SX.sym("qdd", n)
        self.pitch = ca.SX.sym("pitch", 3)
        self.psi = ca.SX.sym("psi")
        self.flight = ca.SX.sym("flight", 6)
        self.p = ca.SX.sym("p", len(parameter_names(disc)))
        self.par = unpack(self.p, disc)
        self.cone = ca.vertcat(ca.cos(self.par["precone"]), ca.sin(self.par["precone"]))
        self.theta = ca.vertcat(self.pitch[0] + self.par["pitch_offset"], self.pitch[1])

    def inputs(self, names: tuple) -> list:
        """The input symbols by name, in order."""
        return [getattr(self, name) for name in names]

    def time_derivative(self, expr: ca.SX) -> ca.SX:
        """Total derivative along the motion: through q, qd, pitch, psi and the air."""
        states = ca.vertcat(self.q, self.qd, self.pitch[:2], self.psi, self.flight[:3])
        rates = ca.vertcat(self.qd, self.qdd, self.pitch[1:], self.par["omega"], self.flight[3:])
        return ca.jtimes(expr, states, rates)


def _fields(disc: BladeDiscretisation, q: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
    """The flap, lag and torsion coordinates of ``q``."""
    sl = disc.slices()
    return q[sl["flap"]], q[sl["lag"]], q[sl["torsion"]]


def _station_deflections(disc: BladeDiscretisation, sym: BladeSymbols, x_b: np.ndarray,
                         rule: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[list, list]:
    """Deflections ``[v, w, v', w', v'', w'', phi, phi', u]`` and their rates
    ``[v, w, v', w', phi, u]`` at the span stations ``x_b`` (the inputs of the station kinematics).

    ``rule = (x_r, S)`` integrates the foreshortening: ``u(x_b) = S f(x_r)`` for the slope
    integrand ``f`` at points ``x_r``; default the span quadrature's stations and
    cumulative matrix (then ``x_b`` must be those stations).
    """
    x_r, cum = rule if rule is not None else disc.quadrature()[::2]
    sh, sh_r = disc.shape_matrices(x_b), disc.shape_matrices(x_r)
    qw, qv, qp = _fields(disc, sym.q)
    qwd, qvd, qpd = _fields(disc, sym.qd)

    def field(mat, coords):
        return ca.mtimes(ca.DM(mat), coords) if mat.shape[1] else ca.SX.zeros(mat.shape[0])

    v, vp, vpp = field(sh["V"], qv), field(sh["V1"], qv), field(sh["V2"], qv)
    w, wp, wpp = field(sh["W"], qw), field(sh["W1"], qw), field(sh["W2"], qw)
    phi, phip = field(sh["P"], qp), field(sh["P1"], qp)
    vd, vpd = field(sh["V"], qvd), field(sh["V1"], qvd)
    wd, wpd = field(sh["W"], qwd), field(sh["W1"], qwd)
    phid = field(sh["P"], qpd)

    # Inextensible axis: u(x) = int_0^x (cos of the slope angle - 1) d xi; to second
    # order, -1/2 int (v'^2 + w'^2) (its higher terms reach L only at fourth order).
    svp, swp = field(sh_r["V1"], qv), field(sh_r["W1"], qw)
    svpd, swpd = field(sh_r["V1"], qvd), field(sh_r["W1"], qwd)
    if disc.ordering == "full":
        root = ca.sqrt(1 - svp**2 - swp**2)
        u_slope, ud_slope = root - 1, -(svp * svpd + swp * swpd) / root
    else:
        u_slope, ud_slope = -0.5 * (svp**2 + swp**2), -(svp * svpd + swp * swpd)
    u = ca.mtimes(ca.DM(cum), u_slope)
    ud = ca.mtimes(ca.DM(cum), ud_slope)
    defl = [ca.vertcat(v[g], w[g], vp[g], wp[g], vpp[g], wpp[g], phi[g], phip[g], u[g]) for g in range(len(x_b))]
    rate = [ca.vertcat(vd[g], wd[g], vpd[g], wpd[g], phid[g], ud[g]) for g in range(len(x_b))]
    return defl, rate


def station_parameters(disc: BladeDiscretisation, sym: BladeSymbols, x_b: np.ndarray) -> list[ca.SX]:
    """The scalar parameters (:data:`PARAMETER_NAMES`) at each station ``x_b``: mass and
    stiffness times their distributions' interpolated factors (the blade's own for a
    uniform blade)."""
    base = sym.p[:len(PARAMETER_NAMES)]
    if not disc.n_nodes:
        return [base] * len(x_b)
    hats = disc.hat_functions(x_b)
    out = []
    for g in range(len(x_b)):
        local = ca.SX(base)
        for name in DISTRIBUTED:
            factor = sum(hats[g, k] * f for k, f in enumerate(sym.par[f"{name}_factors"]))
            local[PARAMETER_NAMES.index(name)] = sym.par[name] * factor
        out.append(local)
    return out


def point_masses(disc: BladeDiscretisation, sym: BladeSymbols) -> tuple[list, ca.SX]:
    """The concentrated masses: their kinematics and kinetic energy (the Lagrangian's share).

    Each mass sits at its station of the discretisation, on the section's chord line at its
    offset parameter; the foreshortening at the station is integrated by its own
    ``n_gauss``-point Gauss rule from the clamp, so the span quadrature is not changed.

    Returns
    -------
    points : list of dict
        Per mass: ``x`` (from the clamp, over R), ``mass``, position ``pos`` and velocity
        ``vel`` of the point (B frame).
    lagrangian : casadi.SX
    """
    energy = _point_lagrangian(disc.ordering)
    kin_fun = kin.section_kinematics()
    common = (disc.root_offset, sym.cone, sym.par["omega"])
    points, lag = [], 0
    for k, station in enumerate(disc.point_masses):
        x = station - disc.root_offset
        x_r, w_r = gauss_legendre(disc.n_gauss, 0.0, x)
        (defl,), (rate,) = _station_deflections(disc, sym, np.array([x]), (x_r, w_r[None, :]))
        mass, offset = sym.par["point_mass"][k], sym.par["point_offset"][k]
        lag += energy(x, defl, rate, sym.theta, *common, mass, offset)
        rot, pos, vel, omega, _ = kin_fun(x, defl, rate, sym.theta, *common)
        pos, vel = point_kinematics(rot, pos, vel, omega, offset)
        points.append({"x": x, "mass": mass, "pos": pos, "vel": vel})
    return points, lag


def build_structure(disc: BladeDiscretisation, sym: BladeSymbols) -> tuple[list, list, ca.SX]:
    """The structure builder: station kinematics at the quadrature stations, the concentrated
    masses and the Lagrangian ``int (T - U) + sum T_point``.

    Returns
    -------
    stations : list of dict
        Per station ``x`` (from the clamp, over R), quadrature weight ``w``, trim-tab weight
        ``tab`` (1 on the tab), the scalar parameters there ``par``, section rotation
        ``rot``, position ``pos``, velocity ``vel`` (B frame) and angular velocity
        ``omega`` (section components).
    points : list of dict
        The concentrated masses (:func:`point_masses`).
    lagrangian : casadi.SX
    """
    x_b, wts, _ = disc.quadrature()
    tab = disc.tab_weights(x_b)
    defl, rate = _station_deflections(disc, sym, x_b)
    local = station_parameters(disc, sym, x_b)
    density = _section_lagrangian(disc.ordering)
    kin_fun = kin.section_kinematics()
    common = (disc.root_offset, sym.cone, sym.par["omega"])
    points, lag = point_masses(disc, sym)
    stations = []
    for g in range(len(x_b)):
        lag += wts[g] * density(x_b[g], defl[g], rate[g], sym.theta, *common, local[g])
        rot, pos, vel, omega, _ = kin_fun(x_b[g], defl[g], rate[g], sym.theta, *common)
        stations.append({"x": x_b[g], "w": wts[g], "tab": tab[g], "par": unpack(local[g]), "rot": rot,
                         "pos": pos, "vel": vel, "omega": omega})
    return stations, points, lag


def structural_residual(sym: BladeSymbols, lagrangian: ca.SX) -> ca.SX:
    """``d/dt (dL/dqd) - dL/dq`` (structure and inertia, no air)."""
    dl_dqd = ca.gradient(lagrangian, sym.qd)
    dl_dq = ca.gradient(lagrangian, sym.q)
    states = ca.vertcat(sym.q, sym.qd, sym.pitch[:2])
    rates = ca.vertcat(sym.qd, sym.qdd, sym.pitch[1:])
    return ca.jtimes(dl_dqd, states, rates) - dl_dq


def section_flows(sym: BladeSymbols, stations: list) -> list[tuple]:
    """The airloads builder, first part: relative flow ``(V2, V3, W34, W12)`` at every station."""
    flow = aero.section_flow()
    air_rot = kin.hub_to_rotating(sym.flight[:3], sym.psi)
    air_b = kin.blade_frame_vector(air_rot, sym.cone)
    b = 0.5 * sym.par["chord"]
    return [flow(s["rot"], s["vel"], s["omega"], air_b, b) for s in stations]


def section_airloads(sym: BladeSymbols, stations: list, flows: list) -> list[tuple[ca.SX, ca.SX]]:
    """The airloads builder, second part: section force (section components) and nose-up
    moment at every station (the trim tab's ``cm0`` on the stations of its span)."""
    loads = aero.section_airloads()
    w12 = ca.vertcat(*[f[3] for f in flows])
    om1 = ca.vertcat(*[s["omega"][0] for s in stations])
    w12dot, om1dot = sym.time_derivative(w12), sym.time_derivative(om1)
    par = sym.par
    return [
        loads(v2, v3, w34, w12dot[g], om1[g], om1dot[g], par["air_density"], par["chord"],
              par["lift_slope"], par["cd0"], par["noncirculatory"], stations[g]["tab"] * par["cm0"])
        for g, (v2, v3, w34, _) in enumerate(flows)
    ]


def generalised_airloads(sym: BladeSymbols, stations: list, airloads: list, ordering: str) -> ca.SX:
    """Generalised aerodynamic forces by Kane's method: sum of F . dV/dqd + M . domega/dqd.

    The loads are frozen while the virtual power is differentiated with respect to the
    rates, which gives exactly the partial velocities of each station.
    """
    ns = len(stations)
    f_sym, m_sym = ca.SX.sym("F", 3, ns), ca.SX.sym("M", ns)
    power = 0
    for g, s in enumerate(stations):
        power += s["w"] * (ca.dot(f_sym[:, g], ca.mtimes(s["rot"], s["vel"])) + m_sym[g] * s["omega"][0])
    q_frozen = ca.gradient(power, sym.qd)
    forces = ca.horzcat(*[f for f, _ in airloads])
    moments = ca.vertcat(*[m for _, m in airloads])
    q_aero = ca.substitute(q_frozen, ca.vertcat(ca.vec(f_sym), m_sym), ca.vertcat(ca.vec(forces), moments))
    if ordering == "second_order":
        eps = ca.SX.sym("eps")
        z = ca.vertcat(sym.q, sym.qd, sym.qdd)
        q_aero = ca.substitute(ca.taylor(ca.substitute(q_aero, z, eps * z), eps, 0, 2), eps, 1)
    return q_aero


def summed_root_loads(disc: BladeDiscretisation, sym: BladeSymbols, stations: list, points: list,
                      airloads: list) -> tuple[ca.SX, ca.SX]:
    """The root-loads builder by force summation: force and moment on the hub at the clamp.

    The span integral of the aerodynamic minus the inertial loads (translation and section
    rotary inertia, with the local mass), minus the inertial forces of the concentrated
    masses, in the rotating frame (moment about the clamp point).
    """
    cone = sym.cone
    omega_b = sym.par["omega"] * ca.vertcat(cone[1], 0, cone[0])
    clamp = ca.vertcat(disc.root_offset * cone[0], 0, -disc.root_offset * cone[1])

    def acceleration(vel):
        return sym.time_derivative(vel) + kin.cross(omega_b, vel)

    force, moment = 0, 0
    for s, (f_e, m_e) in zip(stations, airloads):
        par = s["par"]
        inertia = par["mass"] * ca.vertcat(par["km1_sq"] + par["km2_sq"], par["km1_sq"], par["km2_sq"])
        f = ca.mtimes(s["rot"].T, f_e) - par["mass"] * acceleration(s["vel"])
        h = ca.mtimes(s["rot"].T, inertia * s["omega"])
        hdot = sym.time_derivative(h) + kin.cross(omega_b, h)
        force += s["w"] * f
        moment += s["w"] * (kin.cross(s["pos"] - clamp, f) + s["rot"][0, :].T * m_e - hdot)
    for pt in points:
        f = -pt["mass"] * acceleration(pt["vel"])
        force += f
        moment += kin.cross(pt["pos"] - clamp, f)
    return kin.rotating_frame_vector(force, cone), kin.rotating_frame_vector(moment, cone)


def _root_factors(disc: BladeDiscretisation, sym: BladeSymbols, names: tuple) -> tuple[ca.SX, ca.SX]:
    """The distributions' factors of ``names`` at the clamp and their span slopes there (1 and 0
    on a uniform blade). The distributions are linear on the first quadrature segment, so a
    difference over half of it is their slope."""
    if not disc.n_nodes:
        return ca.DM.ones(len(names)), ca.DM.zeros(len(names))
    h = 0.5 * disc.segment_ends()[1]
    hats = disc.hat_functions(np.array([0.0, h]))
    nodal = [ca.vertcat(*sym.par[f"{name}_factors"]) for name in names]
    f0 = ca.vertcat(*[ca.dot(ca.DM(hats[0]), v) for v in nodal])
    df0 = ca.vertcat(*[ca.dot(ca.DM((hats[1] - hats[0]) / h), v) for v in nodal])
    return f0, df0


def modal_root_loads(disc: BladeDiscretisation, sym: BladeSymbols) -> tuple[ca.SX, ca.SX]:
    """The root-loads builder by the modal method: elastic moment and shear at the clamp.

    ``M`` is the elastic moment the blade exerts on the hub (rotating frame, about the
    clamp); ``S`` the transverse shear ``b1 x dM/dx`` it implies.
    """
    sh = disc.shape_matrices(np.array([0.0]), order=3)
    qw, qv, qp = _fields(disc, sym.q)

    def at_root(key, coords):
        return ca.mtimes(ca.DM(sh[key]), coords)[0] if sh[key].shape[1] else ca.SX(0)

    # Root quantities: s = (v', w', phi) vanish at the clamp; ds is their span
    # derivative and dds the next one (third derivatives of the bending shapes); f are the
    # stiffness factors of the distributions (1 on a uniform blade), df their span slope.
    s, ds = ca.SX.sym("s", 3), ca.SX.sym("ds", 3)
    f = ca.SX.sym("f", 3)
    stiff = ("flap_stiffness", "lag_stiffness", "torsion_stiffness")
    par = dict(sym.par, **{name: sym.par[name] * f[i] for i, name in enumerate(stiff)})
    rot_s = kin.section_rotation(s[0], s[1], sym.theta[0] + s[2])
    kappa = kin.axial_vector(rot_s, ca.reshape(ca.jtimes(ca.vec(rot_s), s, ds), 3, 3))
    m_b = ca.mtimes(rot_s.T, _elastic_moment(kappa, sym.theta[0], par))
    d1 = ca.vertcat(at_root("V2", qv), at_root("W2", qw), at_root("P1", qp))
    d2 = ca.vertcat(at_root("V3", qv), at_root("W3", qw), at_root("P2", qp))
    f0, df0 = _root_factors(disc, sym, stiff)
    dm_b = ca.jtimes(m_b, ca.vertcat(s, ds, f), ca.vertcat(ds, d2, df0))
    at_clamp = (ca.vertcat(s, ds, f), ca.vertcat(ca.DM.zeros(3), d1, f0))
    m_root, dm_root = ca.substitute(m_b, *at_clamp), ca.substitute(dm_b, *at_clamp)
    shear = kin.cross(ca.DM([1, 0, 0]), dm_root)
    return kin.rotating_frame_vector(m_root, sym.cone), kin.rotating_frame_vector(shear, sym.cone)


class ExpressionModel(BladeFunctions):
    """A blade model built from symbolic expressions: every Function of the registry from a few.

    A form provides ``symbols`` (:class:`BladeSymbols`) and, as properties, ``_residual``
    (the equations of motion), ``_structural_residual`` (structure and inertia alone),
    ``_lagrangian``, ``_exact_stations`` (the station kinematics, flows and airloads on
    which the section flow and the force-summation root loads are evaluated) and
    ``_points`` (the concentrated masses' kinematics, :func:`point_masses`).
    """

    def build(self, key: str) -> ca.Function:
        """Build the Function ``key`` of the registry from this form's expressions."""
        spec = BLADE_FUNCTIONS[key]
        outputs = getattr(self, f"_outputs_{key}")()
        return ca.Function(spec.name, self.symbols.inputs(spec.inputs), [outputs[o] for o in spec.outputs],
                           list(spec.inputs), list(spec.outputs))

    def _outputs_residual(self) -> dict:
        return {"R": self._residual}

    def _outputs_jacobians(self) -> dict:
        r, sym = self._residual, self.symbols
        return {"R": r, "dR_dq": ca.jacobian(r, sym.q), "dR_dqd": ca.jacobian(r, sym.qd),
                "dR_dqdd": ca.jacobian(r, sym.qdd)}

    def _outputs_residual_mass(self) -> dict:
        return {"R": self._residual, "dR_dqdd": ca.jacobian(self._residual, self.symbols.qdd)}

    def _outputs_sensitivities(self) -> dict:
        r, sym = self._residual, self.symbols
        return {**self._outputs_jacobians(), "dR_dpitch": ca.jacobian(r, sym.pitch),
                "dR_dflight": ca.jacobian(r, sym.flight)}

    def _outputs_parameter_sensitivity(self) -> dict:
        return {"R": self._residual, "dR_dp": ca.jacobian(self._residual, self.symbols.p)}

    def _outputs_mass(self) -> dict:
        return {"M": ca.jacobian(self._structural_residual, self.symbols.qdd)}

    def _outputs_energy(self) -> dict:
        lag, qd = self._lagrangian, self.symbols.qd
        return {"h": ca.dot(qd, ca.gradient(lag, qd)) - lag}

    def _outputs_section_flow(self) -> dict:
        stations, flows, _ = self._exact_stations
        return {"x": ca.DM([s["x"] for s in stations]), "U_T": ca.vertcat(*[-f[0] for f in flows]),
                "U_P": ca.vertcat(*[-f[1] for f in flows])}

    def _outputs_root_loads(self) -> dict:
        stations, _, airloads = self._exact_stations
        force, moment = summed_root_loads(self.disc, self.symbols, stations, self._points, airloads)
        return {"F": force, "M": moment}

    def _outputs_root_loads_modal(self) -> dict:
        moment, shear = modal_root_loads(self.disc, self.symbols)
        return {"M": moment, "S": shear}


class BladeModel(ExpressionModel):
    """The exact Hodges-Ormiston blade: every Function of :data:`symrotor.blade_functions.BLADE_FUNCTIONS`.

    Build through :func:`symrotor.models.build_blade_model` (cached per discretisation). The
    expressions come from the builders above (structure, airloads, root loads) and are
    formed once, when a Function first needs them.

    Parameters
    ----------
    disc : BladeDiscretisation
        Mode counts, quadrature, root offset and ordering.
    """

    def __init__(self, disc: BladeDiscretisation) -> None:
        super().__init__(disc)
        self.symbols = BladeSymbols(disc)

    @cached_property
    def _structure(self) -> tuple[list, list, ca.SX]:
        return build_structure(self.disc, self.symbols)

    @cached_property
    def _exact_stations(self) -> tuple[list, list, list]:
        stations = self._structure[0]
        flows = section_flows(self.symbols, stations)
        return stations, flows, section_airloads(self.symbols, stations, flows)

    @cached_property
    def _points(self) -> list:
        return self._structure[1]

    @cached_property
    def _lagrangian(self) -> ca.SX:
        return self._structure[2]

    @cached_property
    def _structural_residual(self) -> ca.SX:
        return structural_residual(self.symbols, self._lagrangian)

    @cached_property
    def _residual(self) -> ca.SX:
        """The blade residual ``d/dt (dL/dqd) - dL/dq - Q_aero``."""
        stations, _, airloads = self._exact_stations
        return self._structural_residual - generalised_airloads(self.symbols, stations, airloads, self.disc.ordering)
