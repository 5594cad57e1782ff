"""The compiled-code cache: built once, reused, atomic, and a clean fallback without a compiler."""

import casadi as ca
import numpy as np
import pytest

from symrotor import codegen


def _toy():
    x, p = ca.MX.sym("x", 2), ca.MX.sym("p")
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-14}
    nlp = {"x": x, "p": p, "f": ca.sumsqr(x - ca.vertcat(p, 1)), "g": x[0] + x[1] - 1}
    return ca.nlpsol("toy", "ipopt", nlp, opts), opts


@pytest.mark.skipif(codegen.compiler() is None, reason="no C compiler on this machine")
def test_compiled_solver_is_cached_and_agrees(tmp_path, monkeypatch):
    monkeypatch.setenv("SYMROTOR_CACHE", str(tmp_path))
    solver, opts = _toy()
    key = codegen.cache_key("toy-test")
    first, info1 = codegen.compiled_nlpsol("toy", solver, key, opts)
    second, info2 = codegen.compiled_nlpsol("toy", solver, key, opts)
    assert not info1["cached"] and info2["cached"] and info1["library"] == info2["library"]
    assert list(tmp_path.iterdir()) == [tmp_path / f"toy-{key}.so"]  # no temporary left
    args = dict(x0=[2.0, 1.0], p=2.0, lbg=0, ubg=0)
    # The minimiser of |x - (2, 1)|^2 on x0 + x1 = 1 is (1, 0).
    for s in (solver, first, second):
        assert np.asarray(s(**args)["x"]).ravel() == pytest.approx([1.0, 0.0], abs=1e-9)


def test_cache_key_changes_with_its_parts():
    assert codegen.cache_key("a", 1) == codegen.cache_key("a", 1)
    assert codegen.cache_key("a", 1) != codegen.cache_key("a", 2)


def test_no_compiler_falls_back_to_the_virtual_machine(monkeypatch, capsys):
    monkeypatch.setattr(codegen, "compiler", lambda: None)
    monkeypatch.setattr(codegen, "_warned", False)
    solver, opts = _toy()
    s1, info = codegen.compiled_nlpsol("toy", solver, "k", opts)
    s2, _ = codegen.compiled_nlpsol("toy", solver, "k", opts)
    assert s1 is solver and s2 is solver and info["library"] is None
    assert capsys.readouterr().err.count("no C compiler found") == 1
