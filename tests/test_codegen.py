"""The compiled-code cache: built once, reused, atomic, and a clean fallback without a compiler."""

import casadi as ca
import numpy as np
import pytest

from symrotor import codegen
from symrotor.trim import TrimSpec, solve_trim

from conftest import SMALL_MODEL, make_case, rotor_raw


def _toys():
    """Two small Functions: f(x) = (sin x0^2 + x1, x0 x1) and g(x) = exp(x0) - x1."""
    x = ca.SX.sym("x", 2)
    return {"first": ca.Function("toy_f", [x], [ca.vertcat(ca.sin(x[0] ** 2) + x[1], x[0] * x[1])]),
            "second": ca.Function("toy_g", [x], [ca.exp(x[0]) - x[1]])}


@pytest.mark.skipif(codegen.compiler() is None, reason="no C compiler on this machine")
def test_compiled_functions_are_cached_agree_and_carry_their_jacobian(tmp_path, monkeypatch):
    # Two libraries built at once (concurrent compiler processes), loaded from the cache the
    # second time, equal to the virtual machine's numbers; the one built with its Jacobian
    # gives CasADi's derivative of a call to it from the compiled code.
    monkeypatch.setenv("SYMROTOR_CACHE", str(tmp_path))
    toys = _toys()
    key = codegen.cache_key("toy-test")
    first, info1 = codegen.compiled_functions(toys, key, with_jacobian=("first",))
    second, info2 = codegen.compiled_functions(toys, key, with_jacobian=("first",))
    assert not any(i["cached"] for i in info1.values()) and all(i["cached"] for i in info2.values())
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(f"{f.name()}-{key}-{label}.so" for label, f in toys.items())
    x0 = np.array([0.7, -0.4])
    for label, fun in toys.items():
        for compiled in (first[label], second[label]):
            assert np.asarray(compiled(x0)).ravel() == pytest.approx(np.asarray(fun(x0)).ravel(), rel=1e-15)
    x = ca.MX.sym("x", 2)
    jac = ca.Function("j", [x], [ca.jacobian(first["first"](x), x)])
    # d/dx of (sin x0^2 + x1, x0 x1) = [[2 x0 cos x0^2, 1], [x1, x0]].
    expected = [[2 * x0[0] * np.cos(x0[0] ** 2), 1.0], [x0[1], x0[0]]]
    assert np.asarray(jac(x0)) == pytest.approx(np.array(expected), rel=1e-14)


def test_cache_key_changes_with_its_parts():
    assert codegen.cache_key("a", 1) == codegen.cache_key("a", 1)
    assert codegen.cache_key("a", 1) != codegen.cache_key("a", 2)


def test_no_compiler_falls_back_to_the_virtual_machine(monkeypatch, capsys):
    monkeypatch.setattr(codegen, "compiler", lambda: None)
    monkeypatch.setattr(codegen, "_warned", False)
    toys = _toys()
    with pytest.warns(codegen.SymrotorWarning, match="no C compiler found") as record:
        out1, info = codegen.compiled_functions(toys, "k")
        out2, _ = codegen.compiled_functions(toys, "k")
    assert len(record) == 1  # said once
    assert all(i["library"] is None for i in info.values())
    assert float(out1["second"]([0.0, 2.0])) == pytest.approx(1.0 - 2.0) and out2["second"].name() == "toy_g"
    assert capsys.readouterr().err == ""  # the library prints nothing: the CLI shows warnings


def test_compiled_function_prepares_only_when_it_builds(tmp_path, monkeypatch):
    # ``prepare`` (e.g. shared subexpressions) runs for the build, not for a cache hit; and
    # without a compiler the prepared Function is used.
    monkeypatch.setenv("SYMROTOR_CACHE", str(tmp_path))
    x = ca.SX.sym("x", 2)
    fun = ca.Function("toyfun", [x], [ca.sin(x[0]) * ca.sin(x[0]) + x[1]])
    calls = []

    def prepare(f):
        calls.append(f.name())
        return codegen.shared_subexpressions(f)

    key = codegen.cache_key("toyfun-test")
    if codegen.compiler() is not None:
        first, info1 = codegen.compiled_function(fun, key, prepare=prepare)
        second, info2 = codegen.compiled_function(fun, key, prepare=prepare)
        assert not info1["cached"] and info2["cached"] and calls == ["toyfun"]
        for f in (first, second):
            assert float(f([0.3, 2.0])) == pytest.approx(np.sin(0.3) ** 2 + 2.0, rel=1e-15)
    monkeypatch.setattr(codegen, "compiler", lambda: None)
    monkeypatch.setattr(codegen, "_warned", True)
    vm, info = codegen.compiled_function(fun, key, prepare=prepare)
    assert info["library"] is None and float(vm([0.3, 2.0])) == pytest.approx(np.sin(0.3) ** 2 + 2.0, rel=1e-15)


@pytest.mark.slow
@pytest.mark.skipif(codegen.compiler() is None, reason="no C compiler on this machine")
def test_compiled_march_is_the_virtual_machine_march(tmp_path, monkeypatch):
    # The march's generated code (Newton update and accelerations, compiled once into the
    # cache) takes the same steps as CasADi's virtual machine, and a second march loads it.
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parent))
    from conftest import SMALL_MODEL, make_case, rotor_raw
    from symrotor.march import RotorMarch, march

    monkeypatch.setenv("SYMROTOR_CACHE", str(tmp_path))
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.15, controls_deg=(10.0, 1.0, -4.0), harmonics=2)
    vm = march(case, 0.25, 3.0, inflow=0.04)
    compiled = march(case, 0.25, 3.0, inflow=0.04, compiled=True)
    assert np.max(np.abs(compiled.q - vm.q)) < 1e-12 * np.max(np.abs(vm.q))
    assert np.array_equal(compiled.newton_iterations, vm.newton_iterations)
    again = RotorMarch(case, 0.04, compiled=True)
    again.update  # noqa: B018
    assert again.codegen["update"]["cached"]


@pytest.mark.slow
@pytest.mark.skipif(codegen.compiler() is None, reason="no C compiler on this machine")
def test_compiled_trim_is_the_virtual_machine_trim(tmp_path, monkeypatch):
    # The trim's blade Functions (residual sensitivities, root loads with their Jacobian)
    # generated as C and compiled give IPOPT the same numbers, so the same iterates: the
    # controls and inflow of CasADi's virtual machine to 1e-9. Small model at H = 2 compiled
    # at -O0 (the flag only changes the machine code's speed, not the arithmetic).
    monkeypatch.setenv("SYMROTOR_CACHE", str(tmp_path))
    monkeypatch.setattr(codegen, "FLAGS", ("-O0", "-fPIC", "-shared"))
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, shaft_deg=3.0, controls_deg=(8.0, 0, 0), harmonics=2)
    spec = TrimSpec("gross_mass", 1500.0, "zero_flapping")
    vm, compiled = solve_trim(case, spec), solve_trim(case, spec, compiled=True)
    built = [p.name for p in tmp_path.iterdir()]
    for name in ("blade_residual_sens-", "blade_root_loads-"):  # it was compiled, not the fallback
        assert any(b.startswith(name) for b in built), built
    for got, ref in zip((compiled.controls.theta0, compiled.controls.theta1c, compiled.controls.theta1s, compiled.inflow),
                        (vm.controls.theta0, vm.controls.theta1c, vm.controls.theta1s, vm.inflow)):
        assert got == pytest.approx(ref, abs=1e-9)
    assert compiled.iterations == vm.iterations


@pytest.mark.slow
@pytest.mark.skipif(codegen.compiler() is None, reason="no C compiler on this machine")
def test_compiled_radau_is_the_virtual_machine_radau(tmp_path, monkeypatch):
    # The Radau route's whole step loop, generated and compiled, takes the same steps (and
    # the same number of corrections) as CasADi's virtual machine evaluating it. -O0: the
    # flag changes only the machine code's speed.
    from symrotor.march import march

    monkeypatch.setenv("SYMROTOR_CACHE", str(tmp_path))
    monkeypatch.setattr(codegen, "FLAGS", ("-O0", "-fPIC", "-shared"))
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.15, controls_deg=(10.0, 1.0, -4.0), harmonics=2)
    vm = march(case, 0.5, 2.0, inflow=0.04, method="radau", compiled=False)
    compiled = march(case, 0.5, 2.0, inflow=0.04, method="radau", compiled=True)
    assert any(p.name.startswith("map4_radau_block-") for p in tmp_path.iterdir())
    assert np.max(np.abs(compiled.q - vm.q)) < 1e-12 * np.max(np.abs(vm.q))
    assert np.array_equal(compiled.newton_iterations, vm.newton_iterations)
