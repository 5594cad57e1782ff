"""Blade features beyond the uniform blade (issue 14): a trim tab's section pitching moment,
concentrated masses with a chordwise offset, piecewise-linear spanwise distributions of
mass and stiffness.

Where the features are is structure (the discretisation); their values are entries of the
parameter vector p. Checked: the lean model equals its reference with every feature, and
each feature against an independent solution (closed forms, a finite-element beam).
"""

import numpy as np
import pytest

from symrotor.blade import BladeDiscretisation, BladeModel
from symrotor.lean import LeanBladeModel
from symrotor.parameters import PARAMETER_NAMES, check_layout, parameter_names, unpack

from conftest import uniform_blade

FEATURES = {  # flap, lag, torsion modes, root offset, Gauss points per segment, features
    "tab": (3, 2, 2, 0.0, 8, {"tab_span": (0.7, 0.9)}),
    "masses": (3, 3, 2, 0.1, 8, {"point_masses": (0.6, 1.0)}),
    "distribution": (3, 2, 2, 0.05, 8, {"distribution_stations": (0.05, 0.5, 1.0)}),
    "all": (2, 2, 1, 0.0, 6, {"tab_span": (0.8, 1.0), "point_masses": (0.45,),
                              "distribution_stations": (0.0, 0.3, 0.9)}),
}


def _features(rng, disc):
    """Random values of every feature of ``disc``, as BladeParameters entries."""
    n_pts, n_nodes = len(disc.point_masses), disc.n_nodes
    out = {"cm0": rng.uniform(-0.05, 0.05),
           "point_mass": tuple(rng.uniform(0.0, 0.2, n_pts)),
           "point_offset": tuple(rng.uniform(-0.03, 0.03, n_pts))}
    for group in ("mass_factors", "flap_stiffness_factors", "lag_stiffness_factors", "torsion_stiffness_factors"):
        out[group] = tuple(rng.uniform(0.6, 1.4, n_nodes))
    return out


def _random_point(rng, disc):
    p = uniform_blade(km1=0.01 * rng.uniform(), km2=0.024, coupling=rng.uniform(),
                      root_offset=disc.root_offset).replace(
        precone=rng.uniform(-0.1, 0.1), omega=rng.uniform(0.5, 1.5), pitch_offset=rng.uniform(-0.1, 0.1),
        noncirculatory=float(rng.integers(0, 2)), cd0=rng.uniform(0.0, 0.02), **_features(rng, disc))
    check_layout(p, disc)
    flight = np.r_[rng.uniform(0.0, 0.3), rng.uniform(-0.02, 0.02), -rng.uniform(0.0, 0.08),
                   0.01 * rng.standard_normal(3)]
    z = [0.02 * rng.standard_normal(disc.n_dof) for _ in range(3)]
    return z + [0.3 * rng.standard_normal(3), rng.uniform(0, 2 * np.pi), flight, p.vector()]


def _relative_gap(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


@pytest.mark.parametrize("name", sorted(FEATURES))
def test_lean_equals_the_reference_with_features(name):
    nf, nl, nt, e, ng, extra = FEATURES[name]
    disc = BladeDiscretisation(nf, nl, nt, root_offset=e, ordering="second_order", n_gauss=ng, **extra)
    lean, ref = LeanBladeModel(disc), BladeModel(disc)
    rng = np.random.default_rng(len(name))
    worst = 0.0
    for _ in range(4):
        args = _random_point(rng, disc)
        for fun in ("sensitivities", "root_loads"):
            for a, b in zip(getattr(lean, fun)(*args), getattr(ref, fun)(*args)):
                worst = max(worst, _relative_gap(a, b))
        q, qd, _, pitch, _, _, p = args
        worst = max(worst, _relative_gap(lean.mass(q, pitch, p), ref.mass(q, pitch, p)),
                    _relative_gap(lean.energy(q, qd, pitch, p), ref.energy(q, qd, pitch, p)),
                    _relative_gap(lean.root_loads_modal(q, pitch, p)[0], ref.root_loads_modal(q, pitch, p)[0]))
    assert worst < 1e-12


def test_parameter_layout_names_every_entry():
    # The scalar entries keep their indices; the features follow in the order of their names.
    disc = BladeDiscretisation(2, 0, 0, point_masses=(0.5, 1.0), distribution_stations=(0.0, 0.5, 1.0))
    names = parameter_names(disc)
    assert names[:len(PARAMETER_NAMES)] == PARAMETER_NAMES
    assert names[len(PARAMETER_NAMES):len(PARAMETER_NAMES) + 4] == (
        "point_mass[0]", "point_mass[1]", "point_offset[0]", "point_offset[1]")
    assert names[-1] == "torsion_stiffness_factors[2]" and len(names) == len(PARAMETER_NAMES) + 4 + 12
    p = uniform_blade().replace(point_mass=(0.1, 0.2), point_offset=(0.01, 0.02), mass_factors=(1.0, 2.0, 3.0),
                                flap_stiffness_factors=(4.0, 5.0, 6.0), lag_stiffness_factors=(7.0, 8.0, 9.0),
                                torsion_stiffness_factors=(10.0, 11.0, 12.0))
    vec = p.vector()
    assert len(vec) == len(names)
    assert vec[names.index("point_offset[1]")] == 0.02 and vec[names.index("lag_stiffness_factors[0]")] == 7.0
    assert unpack(vec, disc)["mass_factors"] == [1.0, 2.0, 3.0]
    assert type(p).from_vector(vec, disc) == p
    with pytest.raises(ValueError, match="the discretisation needs 32"):
        type(p).from_vector(vec[:-1], disc)
    with pytest.raises(ValueError, match="point_mass has 0 entries"):
        check_layout(uniform_blade(), disc)


def test_composite_quadrature_is_the_single_rule_without_breakpoints():
    # A blade without breakpoints keeps exactly today's quadrature; with breakpoints each
    # segment gets its own Gauss rule, and the cumulative matrix integrates across them.
    from symrotor.quadrature import cumulative_matrix, gauss_legendre

    plain = BladeDiscretisation(root_offset=0.1, n_gauss=12)
    x, w, cum = plain.quadrature()
    x0, w0 = gauss_legendre(12, 0.0, 0.9)
    assert np.array_equal(x, x0) and np.array_equal(w, w0) and np.array_equal(cum, cumulative_matrix(12, 0.0, 0.9))
    split = BladeDiscretisation(root_offset=0.1, n_gauss=6, tab_span=(0.4, 1.0), distribution_stations=(0.1, 0.7, 1.0))
    x, w, cum = split.quadrature()
    assert np.allclose(split.segment_ends(), [0.0, 0.3, 0.6, 0.9])
    f = np.abs(x - 0.3)  # a kink on a segment end (r/R = 0.4, the tab's start): integrated exactly
    assert w @ f == pytest.approx(0.3**2 / 2 + 0.6**2 / 2, rel=1e-14)
    # Within a segment the integral is that of the 6-point interpolant (measured error 8e-12).
    assert cum @ np.cos(x) == pytest.approx(np.sin(x), abs=5e-11)


# -- the trim tab ------------------------------------------------------------------------------
def _tab_model(n_torsion, tab, ordering):
    return BladeModel(BladeDiscretisation(0, 0, n_torsion, ordering=ordering, n_gauss=16, tab_span=tab))


def _tab_twist(model, cm0, gj):
    """Steady twist coordinates of a hovering blade in still air, pitch 0, from the tab alone."""
    n = model.disc.n_dof
    # Equal radii of gyration: no propeller moment; no apparent mass: the tab's moment is the
    # only torsional airload (the lift acts on the elastic axis, the quarter chord).
    p = uniform_blade(km1=0.02, km2=0.02).replace(torsion_stiffness=gj, noncirculatory=0.0, cm0=cm0).vector()
    zero = np.zeros(n)
    r, k = (np.asarray(a) for a in model.jacobians(zero, zero, zero, [0.0, 0.0, 0.0], 0.0, np.zeros(6), p)[:2])
    # The tab's moment 1/2 rho c^2 cm0 (Omega r)^2 does not depend on the twist, so the
    # equations are linear in q: one Newton step from 0 is the solution.
    return -np.linalg.solve(k, r.ravel()), p


@pytest.mark.parametrize("ordering", ["full", "second_order"])
def test_tab_twist_is_the_galerkin_solution_of_the_torsion_equation(ordering):
    # GJ phi'' = -M(x), phi(0) = 0, phi'(1) = 0, M = 1/2 rho c^2 cm0 r^2 on r in [0.7, 0.9].
    # The Ritz functions P_n = sin(k_n x) / sin(k_n), k_n = (2n-1) pi/2 (tip value 1), are
    # the eigenfunctions of this operator, so each Galerkin coordinate is the exact Fourier
    # coefficient q_n = int M P_n / (GJ int P_n'^2), integrated here by adaptive quadrature;
    # their sum over all n is the exact tip twist int_0^1 x M(x) dx / GJ.
    from scipy.integrate import quad

    tab, cm0, gj = (0.7, 0.9), 0.02, 0.05
    q, p = _tab_twist(_tab_model(6, tab, ordering), cm0, gj)
    par = unpack(p)
    load = 0.5 * par["air_density"] * par["chord"] ** 2 * cm0

    def coefficient(n):
        k = (2 * n - 1) * np.pi / 2
        work = quad(lambda x: load * x**2 * np.sin(k * x), *tab, epsabs=1e-16)[0] / np.sin(k)
        return work / (gj * k**2 / 2 / np.sin(k) ** 2)

    expected = np.array([coefficient(n) for n in range(1, 7)])
    # 16 Gauss points on the inboard segment [0, 0.7] resolve P_6'^2 to 1.3e-11 (measured).
    assert q == pytest.approx(expected, rel=1e-10)
    assert q.sum() > 0  # nose-up cm0, nose-up tip twist
    exact_tip = quad(lambda x: load * x**3, *tab)[0] / gj
    partial = sum(coefficient(n) for n in range(1, 41))
    assert partial == pytest.approx(exact_tip, rel=1e-4)  # the series tends to the closed form
    assert abs(q.sum() / exact_tip - 1) < 0.02


def test_tab_twist_is_linear_in_cm0_and_vanishes_without_it():
    model = _tab_model(3, (0.75, 0.95), "full")
    q1, _ = _tab_twist(model, 0.01, 0.05)
    q2, _ = _tab_twist(model, -0.03, 0.05)
    q0, _ = _tab_twist(model, 0.0, 0.05)
    assert q2 == pytest.approx(-3 * q1, rel=1e-12)
    assert np.max(np.abs(q0)) == 0.0


# -- concentrated masses -----------------------------------------------------------------------
def _flap_frequencies(n_flap, p, **features):
    from symrotor.models import build_blade_model
    from symrotor.modes import natural_modes

    model = build_blade_model(BladeDiscretisation(n_flap, 0, 0, ordering="second_order", n_gauss=24, **features))
    return np.array([m.frequency for m in natural_modes(model, p.vector())])


def _tip_mass_roots(ratio, count=3):
    """Roots beta of a non-rotating cantilever with a tip mass M = ratio m L:
    1 + cos b cosh b + ratio b (cos b sinh b - sin b cosh b) = 0 (Blevins, Formulas for
    Natural Frequency and Mode Shape, 1979, table 8-8); the frequency is b^2 sqrt(EI/mL^4)."""
    from scipy.optimize import brentq

    def f(b):
        return 1 + np.cos(b) * np.cosh(b) + ratio * b * (np.cos(b) * np.sinh(b) - np.sin(b) * np.cosh(b))
    grid = np.linspace(0.3, 12.0, 2000)
    signs = np.flatnonzero(np.sign(f(grid[:-1])) != np.sign(f(grid[1:])))
    return np.array([brentq(f, grid[i], grid[i + 1]) for i in signs[:count]])


def test_tip_mass_cantilever_converges_to_the_closed_form():
    # Non-rotating, M = m L / 2 at the tip. The uniform blade's modes have no shear at the
    # tip where the mass needs one, so Rayleigh-Ritz converges from above and only
    # algebraically (measured ~ n^-3): errors of the first frequency 6.8e-3 (1 mode),
    # 1.4e-4 (4), 1.8e-5 (8).
    exact = _tip_mass_roots(0.5) ** 2
    p = uniform_blade(km2=0.0, omega=0.0).replace(flap_stiffness=1.0, point_mass=(0.5,), point_offset=(0.0,))
    rows = [_flap_frequencies(n, p, point_masses=(1.0,))[:3] for n in (3, 4, 6, 8)]
    errors = np.array([r / exact - 1 for r in rows])
    assert np.all(errors > 0) and np.all(np.diff(errors, axis=0) < 0)
    assert errors[-1, 0] < 2e-5 and errors[-1, 2] < 1.1e-3
    assert errors[-1, 0] < 0.15 * errors[1, 0]  # halving the mode gap: at least n^-2.7


@pytest.mark.parametrize("station, mass", [(1.0, 0.5), (0.6, 0.8)])
def test_rotating_point_mass_against_finite_elements(station, mass):
    # Rotating (EI = 0.02 m Omega^2 R^4: first flap ~1.1/rev): the mass adds its inertia and
    # the centrifugal tension M Omega^2 r_M inboard of it. Reference: Hermite-cubic finite
    # elements with the same tension (tests/reference_beam.py, 150 elements; 100 elements
    # differ by at most 1.4e-8). Measured Ritz errors with 10 modes: tip mass 9.7e-6,
    # 5.6e-5, 4.2e-4; at 0.6 R 1.3e-5, 2.9e-4, 2.0e-4 (4 modes: up to 9e-3).
    from reference_beam import fe_flap_frequencies

    p = uniform_blade(km2=0.0).replace(flap_stiffness=0.02, point_mass=(mass,), point_offset=(0.0,))
    got = _flap_frequencies(10, p, point_masses=(station,))[:3]
    ref = fe_flap_frequencies(lambda r: 0.02 * np.ones_like(r), np.ones_like, omega=1.0,
                              points=((station, mass),), n_el=150)
    assert np.all(got >= ref * (1 - 1e-8))  # Ritz from above, within the reference's own error
    assert got == pytest.approx(ref, rel=5e-4)


def test_offset_mass_is_a_tip_inertia_in_torsion():
    # Torsion only, non-rotating: a mass M at chordwise offset d at the tip is a tip inertia
    # J = M d^2 on a rod of polar inertia I = m k_m^2: beta tan beta = I / J, omega = beta
    # sqrt(GJ / I) (Blevins 1979, table 8-19). The sign of d cannot matter.
    from scipy.optimize import brentq

    from symrotor.models import build_blade_model
    from symrotor.modes import natural_modes

    # The uniform rod's modes have no twist rate at the tip, where the inertia needs one, so
    # the Ritz frequency converges from above only like 1/n (measured errors 1.07e-2, 5.4e-3,
    # 2.7e-3, 1.36e-3 with 2, 4, 8, 16 modes); the 1/n Richardson extrapolation of 4 and 8
    # modes is within 2.5e-5.
    gj, km_sq, mass, d = 0.002, 2 * 0.02**2, 0.3, 0.03
    ratio = km_sq / (mass * d**2)
    exact = brentq(lambda b: b * np.tan(b) - ratio, 1e-6, np.pi / 2 - 1e-9) * np.sqrt(gj / km_sq)
    for offset in (d, -d):
        p = uniform_blade(km1=0.02, km2=0.02, omega=0.0).replace(torsion_stiffness=gj, point_mass=(mass,),
                                                                   point_offset=(offset,))
        got = {}
        for n in (4, 8):
            disc = BladeDiscretisation(0, 0, n, ordering="second_order", n_gauss=24, point_masses=(1.0,))
            got[n] = natural_modes(build_blade_model(disc), p.vector())[0].frequency / exact - 1
        assert 0 < got[8] < 3e-3 and got[8] == pytest.approx(got[4] / 2, rel=0.05)
        assert abs(2 * got[8] - got[4]) < 5e-5


def test_root_loads_include_the_offset_mass():
    # Undeflected, pitched blade in vacuum: the hub carries the centrifugal force of the
    # blade and of the mass at (r_M, d cos theta, d sin theta):
    # F = Omega^2 (int m r + M r_M, M d cos theta, 0), and the mass's moment about the
    # clamp r_M x F_M = M Omega^2 (-d^2 sin theta cos theta, d r_M sin theta, 0).
    from symrotor.models import build_blade_model

    r_m, mass, d, theta, omega = 0.7, 0.4, 0.05, 0.2, 1.3
    for form in ("fast", "reference"):
        model = build_blade_model(BladeDiscretisation(2, 2, 1, ordering="second_order", point_masses=(r_m,)), form)
        p = uniform_blade(km2=0.0, omega=omega).replace(air_density=0.0, point_mass=(mass,), point_offset=(d,))
        zero = np.zeros(model.disc.n_dof)
        force, moment = (np.asarray(a).ravel() for a in
                         model.root_loads(zero, zero, zero, [theta, 0, 0], 0.0, np.zeros(6), p.vector()))
        c, s = np.cos(theta), np.sin(theta)
        assert force == pytest.approx(omega**2 * np.array([0.5 + mass * r_m, mass * d * c, 0.0]), abs=1e-14)
        blade_moment = np.zeros(3)  # a blade on the radial axis: its centrifugal force has no moment
        assert moment == pytest.approx(blade_moment + mass * omega**2 * np.array([-d**2 * s * c, d * r_m * s, 0.0]),
                                       abs=1e-14)


# -- spanwise distributions --------------------------------------------------------------------
TAPER = {"nodes": (0.0, 0.5, 1.0), "flap": (1.5, 1.0, 0.4), "mass": (1.3, 1.0, 0.6)}


def _distributed(p, flap=(1.0, 1.0, 1.0), mass=(1.0, 1.0, 1.0), lag=(1.0, 1.0, 1.0), torsion=(1.0, 1.0, 1.0)):
    return p.replace(mass_factors=mass, flap_stiffness_factors=flap, lag_stiffness_factors=lag,
                     torsion_stiffness_factors=torsion)


@pytest.mark.parametrize("omega", [0.0, 1.0])
def test_kinked_taper_converges_to_finite_elements(omega):
    # EI and m linear on [0, 0.5] and on [0.5, 1] with a kink between (EI 1.5 -> 1 -> 0.4,
    # m 1.3 -> 1 -> 0.6 times the uniform values), non-rotating and rotating at 1.27/rev.
    # Reference: Hermite-cubic finite elements with a node on the kink (150 elements; 100
    # differ by at most 2e-8). Ritz on the uniform blade's modes converges from above;
    # measured relative errors of the first three flap frequencies:
    #   modes    Omega = 0                       Omega = 1
    #     3    4.0e-5  3.5e-4  1.4e-2        1.3e-4  1.1e-3  1.4e-2
    #     4    6.8e-7  2.0e-4  7.9e-4        5.0e-5  8.6e-5  1.4e-3
    #     6    4.4e-7  1.2e-5  3.6e-5        7.3e-6  6.5e-6  6.1e-5
    #     8    5.7e-8  2.8e-6  6.4e-6        2.0e-6  9.5e-7  8.0e-6
    #    10    5.4e-8  5.7e-7  1.4e-6        6.4e-7  5.7e-7  1.1e-6
    from reference_beam import fe_flap_frequencies

    nodes, ef, mf = TAPER["nodes"], TAPER["flap"], TAPER["mass"]
    ref = fe_flap_frequencies(lambda r: 0.02 * np.interp(r, nodes, ef), lambda r: np.interp(r, nodes, mf),
                              omega=omega, breaks=(0.5,), n_el=150)
    p = _distributed(uniform_blade(km2=0.0, omega=omega).replace(flap_stiffness=0.02), flap=ef, mass=mf)
    errors = np.array([_flap_frequencies(n, p, distribution_stations=nodes)[:3] / ref - 1 for n in (3, 4, 6, 8, 10)])
    assert np.all(errors > -1e-8) and np.all(np.diff(errors, axis=0) < 1e-9)
    assert np.all(errors[-1] < 2e-6) and np.all(errors[-1] < 1e-2 * errors[0])  # 3 -> 10 modes: >= 100 times


def test_unit_factors_are_the_uniform_blade():
    # A distribution of all-1 factors is the uniform blade; only the quadrature differs: two
    # segments of 16 points against one of 40, which resolves the smooth integrands to
    # round-off (a single 16-point rule is 2e-9 off in the root loads, from the foreshortening).
    from symrotor.models import build_blade_model

    rng = np.random.default_rng(4)
    plain = BladeDiscretisation(3, 3, 2, root_offset=0.05, ordering="second_order", n_gauss=40)
    split = BladeDiscretisation(3, 3, 2, root_offset=0.05, ordering="second_order", n_gauss=16,
                                distribution_stations=(0.05, 0.4, 1.0))
    args = _random_point(rng, plain)
    p = _distributed(uniform_blade(km2=0.024, root_offset=0.05))
    p_plain = p.replace(mass_factors=(), flap_stiffness_factors=(), lag_stiffness_factors=(), torsion_stiffness_factors=())
    args_plain = args[:-1] + [p_plain.replace(cm0=0.0).vector()]
    args_split = args[:-1] + [p.replace(cm0=0.0).vector()]
    for fun in ("jacobians", "root_loads"):
        for a, b in zip(getattr(build_blade_model(split), fun)(*args_split),
                        getattr(build_blade_model(plain), fun)(*args_plain)):
            assert _relative_gap(a, b) < 1e-12, fun


def test_modal_root_loads_follow_the_root_stiffness_and_its_slope():
    # M = EI(0) kappa(0) and S = b1 x dM/dx with dM/dx = EI'(0) kappa + EI kappa': with one
    # factor f for all three stiffnesses, M = f(0) M_u and S = f(0) S_u + f'(0) b1 x M_u, where
    # _u is the uniform blade at the same coordinates.
    from symrotor.models import build_blade_model

    nodes, factors = (0.0, 0.25, 1.0), (1.6, 1.2, 0.5)
    dist = BladeDiscretisation(3, 3, 2, ordering="second_order", distribution_stations=nodes)
    uni = BladeDiscretisation(3, 3, 2, ordering="second_order")
    rng = np.random.default_rng(8)
    q, pitch = 0.02 * rng.standard_normal(dist.n_dof), [0.2, 0.0, 0.0]
    p = uniform_blade(coupling=0.6)
    m_u, s_u = (np.asarray(a).ravel() for a in build_blade_model(uni).root_loads_modal(q, pitch, p.vector()))
    pd = _distributed(p, flap=factors, lag=factors, torsion=factors)
    m_d, s_d = (np.asarray(a).ravel() for a in build_blade_model(dist).root_loads_modal(q, pitch, pd.vector()))
    slope = (factors[1] - factors[0]) / 0.25
    assert m_d == pytest.approx(factors[0] * m_u, rel=1e-13)
    assert s_d == pytest.approx(factors[0] * s_u + slope * np.cross([1.0, 0.0, 0.0], m_u), rel=1e-12, abs=1e-15)
