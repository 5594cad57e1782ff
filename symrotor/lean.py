"""The paper's second-order blade equations in lean form: span integrals done once.

The second-order (ordered) residual of :class:`symrotor.blade.BladeModel` is, by its
construction, exactly quadratic in ``z = (q, q', q'')``. Its cost there comes from
re-deriving, at 16 span stations and in every evaluation, what does not change between
evaluations. This module evaluates the *same* residual, Jacobians and root loads with the
span integrals of the structure done once, when the model is built:

* **Structure and inertia.** The ordered Lagrangian density is linear in six blade
  properties, ``P = (m, m k_m1^2, m k_m2^2, EI_flap, EI_lag, GJ)``, and depends on the
  pitch, the rotor speed and the precone only through products of a few generators:
  ``theta'``, ``Omega``, ``cos/sin(beta_p)``, ``cos/sin(theta)`` (the section's inertia
  axes turn with the pitch) and ``cos/sin(R theta)`` (the principal bending axes turn by
  the structural-coupling share R of the pitch). So

      L(q, q') = sum_j P_j sum_a g_a(theta, theta', Omega, beta_p, R) C_ja(q, q'),

  with ``C_ja`` numeric cubic polynomials whose span integrals are Gauss sums on the
  reference's own quadrature, taken once in numpy. Which generator monomials ``g_a`` can
  occur follows from the kinematics (:func:`candidate_generators`); their coefficients are
  found by a least-squares fit over random generator values, which must reproduce the
  samples to round-off or the build fails. Blade properties stay symbolic.
* **Aerodynamics.** The generalised airloads stay pointwise at the span stations. Each
  station's loads are reduced to the forces conjugate to its local rates (a blade-frame
  force on the elastic axis and a moment conjugate to the slope and twist rates),
  truncated at second order in that station's local deflections (the foreshortening ``u``
  and its rates counting twice), and projected on the modes; the radial force acts through
  the foreshortening rate, which becomes one cumulative sum. The truncation of a sum is the
  sum of the truncations, so this is the reference's ordered airload; but the Taylor
  coefficients now belong to one station at a time, which makes the Jacobians several
  times cheaper than the reference's expansion of the whole sum at once.
* **Root loads, section flow, modal root loads.** These are the reference's expressions
  (force summation on the exact section kinematics of the ordered deflections). They are
  evaluated after a solve, not in its iterations.

``tests/test_lean.py`` checks every Function against the reference to 1e-12.
"""

from __future__ import annotations

import itertools
from dataclasses import astuple
from functools import cached_property, lru_cache

import casadi as ca
import numpy as np

from . import aero
from . import kinematics as kin
from .blade import (BladeSymbols, ExpressionModel, build_structure, point_masses, section_airloads, section_flows,
                    structural_residual)
from .codegen import cache_dir, cache_key
from .discretisation import BladeDiscretisation
from .io import atomic_path

#: Generators of the structural Lagrangian, in the order of the exponent tuples.
GENERATORS = ("thd", "spin", "cp", "sp", "ct", "st", "cr", "sr")

#: The six blade properties the ordered Lagrangian density is linear in.
LINEAR_PROPERTIES = ("m", "mk1", "mk2", "EIf", "EIl", "GJ")

#: The spanwise distribution (:data:`symrotor.parameters.DISTRIBUTED`) each linear property
#: follows: the section's mass and rotary inertia go with the mass.
PROPERTY_DISTRIBUTION = ("mass", "mass", "mass", "flap_stiffness", "lag_stiffness", "torsion_stiffness")

#: Local deflections of a station by order in the ordering scheme: deflections, slopes,
#: twist and their rates are first order; the foreshortening u and its rates second order.
FIRST_ORDER = ("v", "w", "vp", "wp", "phi", "vd", "wd", "vpd", "wpd", "phid",
               "vdd", "wdd", "vpdd", "wpdd", "phidd")
SECOND_ORDER = ("u", "ud", "udd")

#: Largest relative misfit of the generator expansion accepted at build time.
FIT_TOLERANCE = 1e-12


# -- which generator monomials can occur ---------------------------------------------------
def _exponents(factor: dict) -> tuple:
    return tuple(factor.get(g, 0) for g in GENERATORS)


def _products(first: list[tuple], second: list[tuple]) -> list[tuple]:
    """Every product of a monomial of ``first`` with one of ``second`` (exponent tuples)."""
    return sorted({tuple(a + b for a, b in zip(x, y)) for x in first for y in second})


def _squares(factors: list[dict]) -> list[tuple]:
    """Every product of two factors of a set: the monomials of a quadratic form in them."""
    exps = [_exponents(f) for f in factors]
    return sorted({tuple(a + b for a, b in zip(x, y))
                   for x, y in itertools.combinations_with_replacement(exps, 2)})


@lru_cache(maxsize=1)
def candidate_generators() -> dict[str, tuple]:
    """The generator monomials each linear property can multiply, from the kinematics.

    * The elastic axis moves with ``r' + Omega b x r``, ``Omega b = Omega (s_p, 0, c_p)``,
      ``r = (e c_p + x + u, v, w - e s_p)``: its velocity is linear in
      ``{1, Omega s_p, Omega c_p, Omega c_p^2, Omega s_p^2}``.
    * The section's angular velocity before the pitch rotation is linear in
      ``{1, theta', Omega s_p, Omega c_p}``; the rotation by the pitch multiplies its chord
      and normal components by ``cos(theta)`` or ``sin(theta)``.
    * The curvatures in the principal axes are linear in ``cos(R theta), sin(R theta)``.

    Kinetic and strain energies are quadratic in these.
    """
    vel = [{}, {"spin": 1, "sp": 1}, {"spin": 1, "cp": 1}, {"spin": 1, "cp": 2}, {"spin": 1, "sp": 2}]
    omega = _squares([{}, {"thd": 1}, {"spin": 1, "sp": 1}, {"spin": 1, "cp": 1}])
    turned = _products(omega, _squares([{"ct": 1}, {"st": 1}]))
    rotary = tuple(sorted(set(omega) | set(turned)))
    bending = tuple(_squares([{"cr": 1}, {"sr": 1}]))
    return {"m": tuple(_squares(vel)), "mk1": rotary, "mk2": rotary, "EIf": bending, "EIl": bending,
            "GJ": (_exponents({}),)}


def generator_values(theta, theta_dot, par: dict) -> dict:
    """The generators for a total pitch ``theta`` (offset included), its rate and parameters."""
    coupled = par["structural_coupling"] * theta
    return {"thd": theta_dot, "spin": par["omega"], "cp": ca.cos(par["precone"]), "sp": ca.sin(par["precone"]),
            "ct": ca.cos(theta), "st": ca.sin(theta), "cr": ca.cos(coupled), "sr": ca.sin(coupled)}


def node_factors(par: dict, disc: BladeDiscretisation) -> list[list]:
    """Per linear property, the nodal factors of its distribution (``[1]`` on a uniform blade)."""
    if not disc.n_nodes:
        return [[1.0]] * len(LINEAR_PROPERTIES)
    return [par[f"{name}_factors"] for name in PROPERTY_DISTRIBUTION]


def linear_property_values(par: dict) -> list:
    """``P = (m, m k_m1^2, m k_m2^2, EI_flap, EI_lag, GJ)`` from the parameter entries."""
    m = par["mass"]
    return [m, m * par["km1_sq"], m * par["km2_sq"], par["flap_stiffness"], par["lag_stiffness"],
            par["torsion_stiffness"]]


# -- the structural Lagrangian in generator form ---------------------------------------------
def _density_in_generators() -> ca.Function:
    """Ordered Lagrangian density at one station with the generators as free symbols.

    The section kinematics are taken with zero pitch (but the pitch rate), and the pitch
    rotation about the tangent is applied afterwards: the true angular velocity and
    curvature in section axes are ``R1(theta) omega_0`` and ``R1(theta) kappa_0``, so the
    principal curvatures are ``R1(R theta) kappa_0`` (the pitch and the coupling share
    compose to ``R theta``). The truncation is the reference's: Taylor to third order in a
    bookkeeping ``eps``, with ``u`` and its rate of second order.
    """
    x, e = ca.SX.sym("x"), ca.SX.sym("e")
    d, r = ca.SX.sym("defl", 9), ca.SX.sym("rate", 6)
    gen = ca.SX.sym("gen", len(GENERATORS))
    prop = ca.SX.sym("prop", len(LINEAR_PROPERTIES))
    g = dict(zip(GENERATORS, ca.vertsplit(gen)))
    m, mk1, mk2, eif, eil, gj = ca.vertsplit(prop)
    kf = kin.section_kinematics()
    _, _, vel, om0, ka0 = kf(x, d, r, ca.vertcat(0, g["thd"]), e, ca.vertcat(g["cp"], g["sp"]), g["spin"])
    ct, st, cr, sr = g["ct"], g["st"], g["cr"], g["sr"]
    om2, om3 = ct * om0[1] + st * om0[2], -st * om0[1] + ct * om0[2]
    k2, k3 = cr * ka0[1] + sr * ka0[2], -sr * ka0[1] + cr * ka0[2]
    density = (0.5 * m * ca.sumsqr(vel) + 0.5 * ((mk1 + mk2) * om0[0] ** 2 + mk1 * om2**2 + mk2 * om3**2)
               - 0.5 * (eif * k2**2 + eil * k3**2 + gj * ka0[0] ** 2))
    eps = ca.SX.sym("eps")
    order, rate_order = ca.DM([1] * 8 + [2]), ca.DM([1] * 5 + [2])
    scaled = ca.substitute(density, ca.vertcat(d, r), ca.vertcat(d * eps**order, r * eps**rate_order))
    density = ca.substitute(ca.taylor(scaled, eps, 0, 3), eps, 1)
    return ca.Function("ordered_density", [x, d, r, e, gen, prop], [density])


class SpanStations:
    """The Gauss stations of a discretisation, their shape values and the local deflections.

    Parameters
    ----------
    disc : BladeDiscretisation
    """

    def __init__(self, disc: BladeDiscretisation) -> None:
        self.disc = disc
        self.x, self.w, self.cum = disc.quadrature()
        self.shapes = disc.shape_matrices(self.x)
        self.tab = disc.tab_weights(self.x)
        self.hats = disc.hat_functions(self.x)

    def _field(self, key: str, field: str, coords: ca.SX) -> ca.SX:
        mat = self.shapes[key]
        sub = coords[self.disc.slices()[field]]
        return ca.mtimes(ca.DM(mat), sub) if mat.shape[1] else ca.SX.zeros(len(self.x))

    def fields(self, coords: ca.SX) -> dict:
        """``v, v', v'', w, w', w'', phi, phi'`` at the stations for coordinates ``coords``."""
        f = self._field
        return {"v": f("V", "lag", coords), "vp": f("V1", "lag", coords), "vpp": f("V2", "lag", coords),
                "w": f("W", "flap", coords), "wp": f("W1", "flap", coords), "wpp": f("W2", "flap", coords),
                "phi": f("P", "torsion", coords), "phip": f("P1", "torsion", coords)}

    def locals(self, q: ca.SX, qd: ca.SX, qdd: ca.SX | None = None) -> dict:
        """Local deflections and rates at every station, with the ordered foreshortening.

        ``u = -1/2 int (v'^2 + w'^2)``, its rate and (given ``qdd``) its second rate, by the
        cumulative-integration matrix on the Gauss points.
        """
        a, b = self.fields(q), self.fields(qd)
        out = dict(a)
        out.update({k + "d": b[k] for k in ("v", "w", "vp", "wp", "phi")})
        cum = ca.DM(self.cum)
        out["u"] = ca.mtimes(cum, -0.5 * (a["vp"] ** 2 + a["wp"] ** 2))
        out["ud"] = ca.mtimes(cum, -(a["vp"] * b["vp"] + a["wp"] * b["wp"]))
        if qdd is not None:
            c = self.fields(qdd)
            out.update({k + "dd": c[k] for k in ("v", "w", "vp", "wp", "phi")})
            out["udd"] = ca.mtimes(cum, -(b["vp"] ** 2 + a["vp"] * c["vp"] + b["wp"] ** 2 + a["wp"] * c["wp"]))
        return out

    def mode_row(self, key: str, field: str, g: int) -> ca.DM:
        """Shape values ``key`` of ``field`` at station ``g``, placed in a full coordinate vector."""
        row = np.zeros(self.disc.n_dof)
        row[self.disc.slices()[field]] = self.shapes[key][g]
        return ca.DM(row)


def _lagrangian_in_generators(stations: SpanStations) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    """The ordered Lagrangian of the discretisation with symbolic generators and properties.

    The properties are nodal: ``prop[j, k]`` is property ``j`` times its distribution's
    factor at node ``k``, interpolated to each station by the hat functions (one node of
    weight 1 on a uniform blade), so the span integrals become per-node tensors.
    """
    n = stations.disc.n_dof
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    gen = ca.SX.sym("gen", len(GENERATORS))
    prop = ca.SX.sym("prop", len(LINEAR_PROPERTIES), stations.hats.shape[1])
    loc = stations.locals(q, qd)
    density = _density_in_generators()
    lag = 0
    for g in range(len(stations.x)):
        defl = ca.vertcat(*[loc[k][g] for k in ("v", "w", "vp", "wp", "vpp", "wpp", "phi", "phip", "u")])
        rate = ca.vertcat(*[loc[k][g] for k in ("vd", "wd", "vpd", "wpd", "phid", "ud")])
        local = ca.mtimes(prop, ca.DM(stations.hats[g]))
        lag += stations.w[g] * density(stations.x[g], defl, rate, stations.disc.root_offset, gen, local)
    return lag, ca.vertcat(q, qd), gen, prop


def _taylor_tensors(expr: ca.SX, z: ca.SX, gen: ca.SX) -> ca.Function:
    """``gen -> (c0, c1, vec c2, vec c3)``: the Taylor tensors in ``z`` at 0 of a cubic ``expr``."""
    grad = ca.gradient(expr, z)
    hess = ca.jacobian(grad, z)
    third = ca.jacobian(ca.vec(hess), z)
    zero = ca.DM.zeros(z.shape[0])
    at0 = [ca.substitute(x, z, zero) for x in (expr, grad, ca.vec(hess))]
    return ca.Function("taylor_tensors", [gen], at0 + [ca.vec(third)])


def _fit_generators(tensors: ca.Function, monomials: tuple, seed: int) -> np.ndarray:
    """Coefficients (n_monomials, n_tensor_entries) of the generator expansion, exact or error."""
    rng = np.random.default_rng(seed)
    samples = rng.uniform(-1.3, 1.3, size=(2 * len(monomials) + 8, len(GENERATORS)))
    values = np.vstack([np.asarray(o) for o in tensors.map(len(samples))(samples.T)]).T
    basis = np.prod(samples[:, None, :] ** np.array(monomials)[None, :, :], axis=2)
    coef, *_ = np.linalg.lstsq(basis, values, rcond=None)
    scale = max(np.max(np.abs(values)), 1e-300)
    misfit = np.max(np.abs(basis @ coef - values)) / scale
    if misfit > FIT_TOLERANCE:
        raise RuntimeError(f"lean blade model: the generator expansion misfits by {misfit:.1e}; "
                           "the candidate monomials are incomplete")
    coef[np.abs(coef) < 1e-14 * scale] = 0.0
    return coef


def _monomial_terms(coef_row: np.ndarray, nz: int) -> dict[tuple, float]:
    """Polynomial coefficients by monomial (tuple of sorted z indices) of one tensor set."""
    c0, c1 = coef_row[0], coef_row[1:1 + nz]
    c2 = coef_row[1 + nz:1 + nz + nz * nz].reshape(nz, nz, order="F")
    c3 = coef_row[1 + nz + nz * nz:].reshape(nz, nz, nz, order="F")
    terms = {(): c0} if c0 else {}
    for i in np.flatnonzero(c1):
        terms[(int(i),)] = c1[i]
    for i, k in zip(*np.nonzero(np.triu(c2))):
        terms[(int(i), int(k))] = c2[i, k] * (0.5 if i == k else 1.0)
    for i, j, k in zip(*np.nonzero(c3)):
        if i <= j <= k:
            terms[(int(i), int(j), int(k))] = c3[i, j, k] / {1: 6.0, 2: 2.0, 3: 1.0}[len({i, j, k})]
    return terms


def structural_terms(disc: BladeDiscretisation) -> list[tuple[int, int, tuple, tuple, float]]:
    """The lean Lagrangian as ``(property index, node, generator exponents, z monomial, value)`` rows.

    ``z = (q, q')``; a z monomial is a tuple of indices (empty for the constant). Cached on
    disk (the fit takes seconds), keyed by the discretisation and the sources.
    """
    path = cache_dir() / f"lean-structure-{cache_key('lean-structure', astuple(disc))}.npz"
    if path.exists():
        with np.load(path) as data:
            return _rows_from_arrays(data)
    stations = SpanStations(disc)
    lag, z, gen, prop = _lagrangian_in_generators(stations)
    rows = []
    candidates = candidate_generators()
    for j, name in enumerate(LINEAR_PROPERTIES):
        for node in range(prop.shape[1]):
            part = ca.substitute(ca.jacobian(lag, prop[j, node]), ca.vec(prop), ca.DM.zeros(prop.numel()))
            monomials = candidates[name]
            coef = _fit_generators(_taylor_tensors(part, z, gen), monomials, seed=j)
            for a, mono in enumerate(monomials):
                for zmono, value in _monomial_terms(coef[a], z.shape[0]).items():
                    rows.append((j, node, mono, zmono, float(value)))
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **_rows_to_arrays(rows))
    return rows


def _rows_to_arrays(rows: list) -> dict:
    zidx = np.full((len(rows), 3), -1, dtype=np.int64)
    for r, (_, _, _, zm, _) in enumerate(rows):
        zidx[r, :len(zm)] = zm
    return {"prop": np.array([r[0] for r in rows], dtype=np.int64),
            "node": np.array([r[1] for r in rows], dtype=np.int64),
            "gen": np.array([r[2] for r in rows], dtype=np.int64).reshape(len(rows), len(GENERATORS)),
            "z": zidx, "value": np.array([r[4] for r in rows])}


def _rows_from_arrays(data) -> list:
    return [(int(j), int(k), tuple(int(v) for v in g), tuple(int(v) for v in zi if v >= 0), float(val))
            for j, k, g, zi, val in zip(data["prop"], data["node"], data["gen"], data["z"], data["value"])]


# -- aerodynamics at one station ------------------------------------------------------------
def _station_airload_inputs() -> tuple[dict, ca.SX, ca.SX]:
    """Symbols of a station's locals (by name) and of the flight and blade inputs it needs."""
    local = {k: ca.SX.sym(k) for k in FIRST_ORDER + SECOND_ORDER}
    names = ("theta", "theta_dot", "theta_ddot", "air_x", "air_y", "air_z", "air_x_dot", "air_y_dot",
             "air_z_dot", "spin", "cp", "sp", "rho", "chord", "lift_slope", "cd0", "nc", "cm0")
    inputs = ca.SX.sym("inputs", len(names))
    return local, inputs, ca.vertcat(*[local[k] for k in FIRST_ORDER + SECOND_ORDER])


def station_conjugate_loads(root_offset: float) -> ca.Function:
    """Ordered conjugate airloads of one station: ``(x, locals, inputs) -> (S, f_radial)``.

    ``S = (f_B, m_A)``: the airload on the elastic axis in the blade frame B (radial, lead,
    flap) and the moment conjugate to ``(v', w', phi)`` rates, truncated at second order in
    the locals (``u`` and its rates of second order). ``f_radial`` is the radial force
    truncated at first order: it multiplies the first-order foreshortening rate direction.
    """
    loc, inputs, lvec = _station_airload_inputs()
    (th, thd, thdd, ax, ay, az, axd, ayd, azd, spin, cp, sp, rho, chord, a0, cd0, nc, cm0) = ca.vertsplit(inputs)
    x = ca.SX.sym("x")
    defl = ca.vertcat(loc["v"], loc["w"], loc["vp"], loc["wp"], 0, 0, loc["phi"], 0, loc["u"])
    rate = ca.vertcat(loc["vd"], loc["wd"], loc["vpd"], loc["wpd"], loc["phid"], loc["ud"])
    rot, _, vel, om, _ = kin.section_kinematics()(x, defl, rate, ca.vertcat(th, thd), root_offset,
                                                  ca.vertcat(cp, sp), spin)
    air, air_dot = ca.vertcat(ax, ay, az), ca.vertcat(axd, ayd, azd)
    v2, v3, w34, w12 = aero.section_flow()(rot, vel, om, air, 0.5 * chord)
    moving = ("v", "w", "vp", "wp", "phi", "vd", "wd", "vpd", "wpd", "phid", "u", "ud")
    rates = ("vd", "wd", "vpd", "wpd", "phid", "vdd", "wdd", "vpdd", "wpdd", "phidd", "ud", "udd")
    states = ca.vertcat(*[loc[k] for k in moving], th, thd, air)
    state_rates = ca.vertcat(*[loc[k] for k in rates], thd, thdd, air_dot)
    w12dot, om1dot = ca.jtimes(w12, states, state_rates), ca.jtimes(om[0], states, state_rates)
    force, moment = aero.section_airloads()(v2, v3, w34, w12dot, om[0], om1dot, rho, chord, a0, cd0, nc, cm0)
    conj = ca.vertcat(ca.mtimes(rot.T, force),
                      moment * ca.jacobian(om[0], ca.vertcat(loc["vpd"], loc["wpd"], loc["phid"])).T)
    eps = ca.SX.sym("eps")
    weight = ca.vertcat(*([eps] * len(FIRST_ORDER) + [eps**2] * len(SECOND_ORDER)))
    scaled = ca.substitute(conj, lvec, lvec * weight)
    ordered = ca.substitute(ca.taylor(scaled, eps, 0, 2), eps, 1)
    radial = ca.substitute(ca.taylor(scaled[0], eps, 0, 1), eps, 1)
    return ca.Function("station_conjugate_loads", [x, lvec, inputs], [ordered, radial],
                       ["x", "locals", "inputs"], ["S", "f_radial"])


# -- the lean model --------------------------------------------------------------------------
class LeanBladeModel(ExpressionModel):
    """The ordered blade model with precomputed structure: every Function of the registry.

    Build through :func:`symrotor.models.build_blade_model` (which chooses this form for
    ``ordering="second_order"``). Inputs and outputs of every Function are those of
    :data:`symrotor.blade_functions.BLADE_FUNCTIONS`, and their values those of the
    reference :class:`symrotor.blade.BladeModel` of the same discretisation.

    Parameters
    ----------
    disc : BladeDiscretisation
        Must have ``ordering="second_order"``.
    """

    def __init__(self, disc: BladeDiscretisation) -> None:
        if disc.ordering != "second_order":
            raise ValueError("the lean blade model is the second-order (ordered) form")
        super().__init__(disc)
        self.symbols = BladeSymbols(disc)
        self.stations = SpanStations(disc)

    # -- structure ---------------------------------------------------------------------------
    @cached_property
    def _lagrangian(self) -> ca.SX:
        """The ordered Lagrangian from the precomputed polynomial (nondimensional)."""
        sym = self.symbols
        gens = generator_values(sym.theta[0], sym.pitch[1], sym.par)
        props = linear_property_values(sym.par)
        nodal = node_factors(sym.par, self.disc)
        z = ca.vertcat(sym.q, sym.qd)
        coef: dict[tuple, ca.SX] = {}
        factor: dict[tuple, ca.SX] = {}
        for j, node, mono, zmono, value in structural_terms(self.disc):
            if (j, node, mono) not in factor:
                f = props[j] if not self.disc.n_nodes else props[j] * nodal[j][node]
                for name, k in zip(GENERATORS, mono):
                    f = f * gens[name] ** k if k else f
                factor[(j, node, mono)] = f
            coef[zmono] = coef.get(zmono, 0) + value * factor[(j, node, mono)]
        lag = 0
        for zmono, c in coef.items():
            for i in zmono:
                c = c * z[i]
            lag += c
        # The concentrated masses are single stations: their ordered energy directly.
        return lag + self._points_and_energy[1]

    @cached_property
    def _points_and_energy(self) -> tuple[list, ca.SX]:
        return point_masses(self.disc, self.symbols)

    @cached_property
    def _points(self) -> list:
        return self._points_and_energy[0]

    @cached_property
    def _structural_residual(self) -> ca.SX:
        """``d/dt (dL/dqd) - dL/dq`` of the lean Lagrangian."""
        return structural_residual(self.symbols, self._lagrangian)

    # -- aerodynamics ------------------------------------------------------------------------
    def _station_inputs(self) -> ca.SX:
        sym, par = self.symbols, self.symbols.par
        air = kin.blade_frame_vector(kin.hub_to_rotating(sym.flight[:3], sym.psi), sym.cone)
        air_dot = ca.jtimes(air, ca.vertcat(sym.psi, sym.flight[:3]), ca.vertcat(par["omega"], sym.flight[3:]))
        return ca.vertcat(sym.theta[0], sym.pitch[1], sym.pitch[2], air, air_dot, par["omega"], sym.cone,
                          par["air_density"], par["chord"], par["lift_slope"], par["cd0"], par["noncirculatory"])

    @cached_property
    def _airloads(self) -> ca.SX:
        """The ordered generalised airloads, station by station (see the module docstring)."""
        st, sym = self.stations, self.symbols
        loc = st.locals(sym.q, sym.qd, sym.qdd)
        fun = station_conjugate_loads(self.disc.root_offset)
        inputs = self._station_inputs()
        conj, radial = [], []
        for g in range(len(st.x)):
            here = ca.vertcat(inputs, st.tab[g] * sym.par["cm0"])
            s, f = fun(st.x[g], ca.vertcat(*[loc[k][g] for k in FIRST_ORDER + SECOND_ORDER]), here)
            conj.append(s)
            radial.append(f)
        # The radial force does work through the foreshortening rate u' = cum(-(v' v'' + w' w'')):
        # its virtual power sums to a tension T(x_h) = sum_g w_g cum[g, h] f_radial,g.
        tension = ca.mtimes(ca.DM(st.cum.T), ca.DM(st.w) * ca.vertcat(*radial))
        row = st.mode_row
        q_aero = 0
        for g, s in enumerate(conj):
            q_aero += st.w[g] * (s[1] * row("V", "lag", g) + s[2] * row("W", "flap", g) + s[3] * row("V1", "lag", g)
                                 + s[4] * row("W1", "flap", g) + s[5] * row("P", "torsion", g))
            q_aero -= tension[g] * (loc["vp"][g] * row("V1", "lag", g) + loc["wp"][g] * row("W1", "flap", g))
        return q_aero

    @cached_property
    def _residual(self) -> ca.SX:
        return self._structural_residual - self._airloads

    @cached_property
    def _exact_stations(self) -> tuple[list, list, list]:
        """The reference's station kinematics, flows and airloads (for root loads and flow)."""
        stations, _, _ = build_structure(self.disc, self.symbols)
        flows = section_flows(self.symbols, stations)
        return stations, flows, section_airloads(self.symbols, stations, flows)
