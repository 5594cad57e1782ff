"""Design optimisation: the NLP's hub harmonics, exact gradients, a known optimum, KKT, bad input."""

import math
from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from symrotor.design import DesignGoal, DesignSpace, parse_variables
from symrotor.errors import InputError
from symrotor.optimize import OptimizationProblem, optimise, reduced_gradient
from symrotor.response import solve_periodic
from symrotor.trim import TrimSpec
from symrotor.vibration_objective import hub_harmonic

from conftest import SMALL_MODEL, make_case, rotor_raw

A = 2 * math.pi
#: One blade's lift slope 2.5 % high: the paper's dissimilar rotor.
ASYM = [{"blade": 1, "scale": {"lift_slope": 1.025}}]
SPEC = TrimSpec("thrust", 20000.0, "zero_hub_moments", fixed=())
H = 6


def _case(overrides=ASYM):
    return make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, shaft_deg=3.0, controls_deg=(9.0, 0.5, -3.0),
                     harmonics=H, overrides=overrides)


def _problem(tables, harmonic=1, margin=0.0):
    case = _case()
    space = DesignSpace(case.rotor, parse_variables("test", tables, case.rotor))
    goal = DesignGoal("hub", harmonic, frequency_margin=margin, root_load_factor=100.0)
    return OptimizationProblem(case, SPEC, space, goal, compiled=False)


def test_hub_harmonics_of_the_nlp_equal_the_periodic_response():
    # Independent route: the periodic solver at the trimmed controls and inflow, its hub
    # harmonics by hubloads.hub_harmonics (root-load harmonics, blade by blade in time).
    prob = _problem([{"field": "pitch_offset_deg", "blades": [2], "lower": -1.0, "upper": 1.0}])
    x, d = prob.start()
    ctrl = prob.trim.controls(x)
    from dataclasses import replace
    case = replace(prob.case.replace_controls(ctrl), inflow_model="fixed",
                   fixed_inflow=float(x[prob.trim.unknowns.inflow]))
    ref = solve_periodic(case).hub_harmonics()
    sym = prob.trim.symbols
    for n in (1, 2, 4):
        parts = ca.Function("h", [sym["x"], sym["mu"], sym["d"]], list(hub_harmonic(prob.trim, n)))(x, case.mu, d)
        got = np.asarray(parts[0]).ravel() + 1j * np.asarray(parts[1]).ravel()
        want = np.array([ref["H"][n], ref["Y"][n], ref["T"][n], ref["Mx"][n], ref["My"][n], -ref["Q"][n]])
        scale = np.max(np.abs(want))
        assert scale > 1.0  # the dissimilar rotor has every harmonic
        assert np.max(np.abs(got - want)) < 1e-6 * scale, n


def test_reduced_gradient_equals_central_differences():
    prob = _problem([{"field": "mass_per_length", "lower": 5.0, "upper": 7.0},
                     {"field": "flap_stiffness", "lower": 5e4, "upper": 2e5},
                     {"field": "pitch_offset_deg", "blades": [2], "lower": -1.0, "upper": 1.0},
                     {"field": "lift_slope", "blades": [3], "lower": 5.0, "upper": 7.0}], harmonic=1)
    d0 = prob.space.initial + np.array([0.01, -0.02, 0.3, 0.005])
    j, grad, x = reduced_gradient(prob, d0)
    assert j > 0
    fd = []
    for k in range(len(d0)):
        step = np.zeros_like(d0)
        step[k] = 1e-4 * max(1.0, abs(d0[k]))
        jp = reduced_gradient(prob, d0 + step, x)[0]
        jm = reduced_gradient(prob, d0 - step, x)[0]
        fd.append((jp - jm) / (2 * step[k]))
    fd = np.array(fd)
    # Central differences of a trim solved to 1e-10: error ~ step^2 J''' + 1e-10 / step.
    assert np.max(np.abs(grad - fd)) < 1e-5 * np.max(np.abs(fd))
    assert np.all(np.abs(fd) > 1e-3 * np.max(np.abs(fd)))  # every variable matters here


def test_restoring_the_odd_blades_lift_slope_removes_the_one_per_rev():
    # The known optimum: blade 1 back to the others' lift slope makes the blades identical,
    # and an identical rotor has no 1/rev hub load at all.
    prob = _problem([{"field": "lift_slope", "blades": [1], "lower": 0.97 * A, "upper": 1.05 * A}], harmonic=1)
    res = optimise(prob)
    assert res.success, res.status
    assert res.final.values["lift_slope[blade 1]"] == pytest.approx(A, rel=1e-6)
    assert res.final.objective < 1e-9 * res.initial.objective
    # KKT: the gradient of the Lagrangian vanishes at the optimum (CasADi's signs:
    # f + lam_g'g + lam_x'z).
    nlp = res.multipliers["nlp"]
    z = nlp["z"]
    lag = nlp["f"](z, prob.case.mu) + ca.dot(ca.DM(res.multipliers["lam_g"]), nlp["g"](z, prob.case.mu))
    grad = np.asarray(ca.Function("gl", [z], [ca.gradient(lag, z)])(res.z)).ravel() + res.multipliers["lam_x"]
    assert np.max(np.abs(grad)) < 1e-6


def test_design_input_errors_name_the_field():
    case = _case()
    with pytest.raises(InputError, match=r"design.variables\[0\].field.*unknown design field .wing_span.; allowed"):
        parse_variables("f.toml", [{"field": "wing_span", "lower": 0.0, "upper": 1.0}], case.rotor)
    with pytest.raises(InputError, match=r"exclude the initial design 5.9"):
        parse_variables("f.toml", [{"field": "mass_per_length", "lower": 6.0, "upper": 7.0}], case.rotor)
    with pytest.raises(InputError, match=r"blades differ in lift_slope"):
        parse_variables("f.toml", [{"field": "lift_slope", "lower": 6.0, "upper": 7.0}], case.rotor)
    with pytest.raises(InputError, match=r"must be above lower"):
        parse_variables("f.toml", [{"field": "lift_slope", "blades": [1], "lower": 7.0, "upper": 6.0}], case.rotor)


def test_written_design_reads_back_as_the_designed_blades(models_dir, tmp_path):
    from symrotor.cases import load_case
    from symrotor.design import designed_files

    path = models_dir / "cases" / "rotor4_asym_mu015.toml"
    case = load_case(path)
    space = DesignSpace(case.rotor, parse_variables(str(path), [
        {"field": "mass_per_length", "lower": 5.0, "upper": 7.0},
        {"field": "pitch_offset_deg", "blades": [3], "lower": -1.0, "upper": 1.0}], case.rotor))
    d = space.initial + np.array([0.02, 0.4])
    for name, text in designed_files(path, space, d, "test").items():
        (tmp_path / name).write_text(text)
    new = load_case(tmp_path / "case.toml")
    # TOML keeps Python's shortest round-trip repr of every float: equal, not close.
    assert list(new.rotor.blades) == space.blades_at(d)
    assert new.rotor.blades[0].lift_slope == pytest.approx(1.025 * A)  # the case's own override kept
    assert math.degrees(new.rotor.blades[2].pitch_offset) == pytest.approx(0.4)
    assert new.fuselage == case.fuselage and new.mu == case.mu and new.trim == case.trim
    with pytest.raises(InputError, match=r"no \[\[masses\]\] stations"):
        parse_variables("f.toml", [{"field": "masses[0].mass", "lower": 0.0, "upper": 1.0}], case.rotor)
