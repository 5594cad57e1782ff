"""Shared fixtures: the shipped rotor files and simple parameter sets."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from symrotor.parameters import BladeParameters
from symrotor.shapes import clamped_free_root

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"

# The unit tests run dozens of small discretisations: compiling each would cost more than it
# saves, so they run on CasADi's virtual machine. The compiled paths, the default of every
# command, have their own tests that turn compilation on (tests/test_codegen.py), each
# checking that it gives the virtual machine's numbers.
os.environ.setdefault("SYMROTOR_COMPILE", "0")


@pytest.fixture(scope="session")
def models_dir() -> Path:
    return MODELS


def uniform_blade(flap=0.5, lag=1.5, torsion=8.0, km1=0.0, km2=0.025, omega=1.0,
                  coupling=1.0, root_offset=0.0) -> BladeParameters:
    """Nondimensional uniform blade from first non-rotating frequencies (per rev)."""
    length = 1.0 - root_offset
    b2 = clamped_free_root(1) ** 2
    km_sq = km1**2 + km2**2
    return BladeParameters(
        mass=1.0,
        flap_stiffness=(flap / b2) ** 2 * length**4,
        lag_stiffness=(lag / b2) ** 2 * length**4,
        torsion_stiffness=(2 * torsion * length / np.pi) ** 2 * km_sq,
        km1_sq=km1**2, km2_sq=km2**2, structural_coupling=coupling, precone=0.0,
        omega=omega, pitch_offset=0.0, chord=0.06, lift_slope=2 * np.pi, cd0=0.01,
        air_density=4.24,
    )


def rotor_raw(name="rotor_4blade", blade=None, model=None, rotor=None):
    """The parsed shipped rotor file with some entries replaced (for small test models)."""
    import tomllib

    with open(MODELS / f"{name}.toml", "rb") as fh:
        raw = tomllib.load(fh)
    raw.pop("reference", None)
    for table, edits in (("blade", blade), ("model", model), ("rotor", rotor)):
        raw[table].update(edits or {})
    return raw


def make_case(raw_rotor, mu=0.1, shaft_deg=0.0, controls_deg=(8.0, 0.0, 0.0), inflow=None,
              harmonics=4, overrides=None, gust=None):
    """A Case built in memory (no files), for unit tests."""
    import math

    from symrotor.cases import Case, Controls
    from symrotor.rotordata import parse_rotor

    rotor = parse_rotor(raw_rotor, "test-rotor", overrides or [], "test-case")
    return Case(source="test-case", rotor=rotor, mu=mu, shaft_angle=math.radians(shaft_deg),
                controls=Controls(*map(math.radians, controls_deg)),
                inflow_model="fixed" if inflow is not None else "momentum", fixed_inflow=inflow,
                gust=gust, harmonics=harmonics, tolerance=1e-11)


def assert_on_the_periodic_orbit(res, per, samples_per_rev: int) -> None:
    """The mean and 4/rev hub loads of a march's last revolution equal the periodic
    (time-spectral) solution's to 0.5 % (of the larger harmonic where one is near zero)."""
    from symrotor.harmonics import complex_harmonics

    ref = per.hub_harmonics()
    for key in ("T", "H", "Mx", "My"):
        got = complex_harmonics(res.hub[key][-samples_per_rev - 1:-1], 8)
        scale = np.max(np.abs(ref[key][[0, 4]]))
        for n in (0, 4):
            assert abs(got[n] - ref[key][n]) < 5e-3 * max(abs(ref[key][n]), 0.05 * scale), (key, n)


SMALL_MODEL = {"flap_modes": 2, "lag_modes": 2, "torsion_modes": 1, "n_gauss": 10}


STIFF_BLADE = {"flap_frequency_nonrotating": 6.0, "lag_frequency_nonrotating": 8.0,
               "torsion_frequency_nonrotating": 30.0}
"""A blade that hardly bends: rigid-blade theory applies to it."""

SOFT_BLADE = {"flap_frequency_nonrotating": 0.01, "lag_frequency_nonrotating": 6.0,
              "torsion_frequency_nonrotating": 30.0, "structural_coupling": 0.0}
"""A string-like blade: its first flap mode is the rigid rotation of an articulated blade."""

SOFT_MODEL = {"flap_modes": 4, "lag_modes": 1, "torsion_modes": 1, "n_gauss": 16}


def hover_thrust_coefficient(rotor, theta0, inflow):
    """Blade-element momentum theory for a rigid untwisted blade with uniform inflow:
    ``C_T = sigma a / 2 (theta0 / 3 - lambda / 2)`` (Johnson, Helicopter Theory, 1980,
    eqs. 2.66-2.67; Leishman, Principles of Helicopter Aerodynamics, 2006, eq. 3.56)."""
    sigma_a = rotor.solidity * rotor.base_blade.lift_slope
    return sigma_a / 2 * (theta0 / 3 - inflow / 2)


def lossless(case):
    """The case without profile drag and apparent-mass airloads.

    What remains of the aerodynamics is the circulatory lift, which acts perpendicular to
    the flow relative to each section and so does no work against it: the rotor's power
    then all goes into the air (:func:`power_balance`).
    """
    from dataclasses import replace

    rotor = case.rotor
    rotor = replace(rotor, blades=tuple(replace(b, cd0=0.0) for b in rotor.blades),
                    base_blade=replace(rotor.base_blade, cd0=0.0), noncirculatory=False)
    return replace(case, rotor=rotor)


def power_balance(res, method="summation"):
    """Mean power put into the blades and mean power they give a lossless air stream, W.

    Energy conservation in steady periodic flight (the blades' energy is periodic): the
    shaft puts in ``Q Omega`` with ``Q = sum N_L`` (eq. 2) and the pitch links
    ``-N_T dtheta/dt`` per blade, from the root loads by ``method`` (``"summation"`` or
    ``"modal"``). For a :func:`lossless` rotor the blades give the air the work of the mean
    aerodynamic force (equal to the mean hub force, the blades' momentum being periodic)
    against the uniform free stream ``Omega R (mu, 0, -lambda)`` at the hub:
    ``Omega R (lambda T - mu H)``. Returns ``(power in, power to the air)``. The hub frame
    and the root loads are those of :mod:`symrotor.hubloads`; a clamp on the shaft axis (no
    root offset) is assumed.
    """
    from symrotor.hubloads import paper_components

    case, rotor = res.case, res.case.rotor
    assert rotor.root_offset == 0.0
    hub = res.hub_harmonics()
    power_in = 0.0
    for blade in res.blades:
        rate = case.controls.pitch(blade.psi)[:, 1]  # dtheta/dpsi
        root = paper_components(blade.force, blade.moment if method == "summation" else blade.modal_moment)
        power_in += rotor.omega * float(np.mean(root["N_L"] - root["N_T"] * rate))
    to_air = rotor.omega * rotor.radius * (res.inflow * hub["T"][0].real - case.mu * hub["H"][0].real)
    return power_in, to_air


def rigid_body_accelerance(model, mass, outputs, inputs):
    """Accelerance of the free fuselage as a rigid body (Newton-Euler), (len(outputs), len(inputs)).

    A unit force at input point ``P`` accelerates the centre of mass ``c`` at ``F / m`` and
    turns the body at ``alpha = I_c^-1 ((r_P - c) x F)`` (a unit moment: ``alpha = I_c^-1 M``);
    a point ``r`` then accelerates at ``F / m + alpha x (r - c)`` and turns at ``alpha``.
    The mass, centre of mass and inertia come from the assembled mass matrix ``mass``.
    ``outputs`` and ``inputs`` are ``(point, direction)`` pairs, direction x .. rz.
    """
    from symrotor.fe.modal import rigid_body_shapes

    r = rigid_body_shapes(model.xyz)
    mm = r.T @ (mass @ r)
    total = mm[0, 0]
    c = np.array([mm[1, 5], -mm[0, 5], mm[0, 4]]) / total  # T_i^T M R_j = m (c x e_i)_j
    shifted = rigid_body_shapes(model.xyz - c)[:, 3:]
    i_c = shifted.T @ (mass @ shifted)
    dirs = ("x", "y", "z", "rx", "ry", "rz")
    out = np.zeros((len(outputs), len(inputs)))
    for j, (point, d) in enumerate(inputs):
        unit = np.eye(3)[dirs.index(d) % 3]
        at = model.xyz[model.points[point]]
        if d.startswith("r"):
            force, alpha = np.zeros(3), np.linalg.solve(i_c, unit)
        else:
            force, alpha = unit, np.linalg.solve(i_c, np.cross(at - c, unit))
        for i, (point_o, d_o) in enumerate(outputs):
            k = dirs.index(d_o)
            acc = force / total + np.cross(alpha, model.xyz[model.points[point_o]] - c)
            out[i, j] = alpha[k - 3] if k >= 3 else acc[k]
    return out


def write_toml(path, raw: dict) -> None:
    """Write a rotor or case file (tables, arrays of tables, inline tables) as TOML."""
    from symrotor.tomlout import toml_text

    Path(path).write_text(toml_text(raw))


@pytest.fixture
def cli(capsys):
    """Run the ``symrotor`` command line in this process: ``cli(*args)`` gives its exit status,
    stdout and stderr (as ``subprocess.run`` would)."""
    from types import SimpleNamespace

    from symrotor.cli import main

    def call(*args):
        capsys.readouterr()  # drop what came before
        code = main([str(a) for a in args])
        out = capsys.readouterr()
        return SimpleNamespace(returncode=code, stdout=out.out, stderr=out.err)
    return call
