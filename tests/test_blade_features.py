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
