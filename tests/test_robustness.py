"""Robustness: outputs written safely, solver outcomes reported, library options checked.

The classes of bad input are generated in ``test_fuzz.py`` and the interrupts sent in
``test_signals.py``; these are the closed cases: file permissions, symbolic links, special
files and file sets; a trim that cannot reach its targets; divergence; a statically
divergent blade mode; the fuselage mode count; library options; the compiler's failure.
"""

from __future__ import annotations

import json
import math
import os
import signal
import stat
from pathlib import Path

import numpy as np
import pytest

from symrotor import codegen, interrupts
from symrotor.errors import ConvergenceError, InputError, OutputError, SymrotorError
from symrotor.inflow import momentum_inflow, momentum_residual
from symrotor.io import MANIFEST, Output, atomic_path, check_output, read_manifest, write_file_set, write_text
from symrotor.march import march
from symrotor.newmark import newmark_step
from symrotor.simulation import simulate
from symrotor.trim import TrimSpec, solve_trim

from conftest import SMALL_MODEL, make_case, rotor_raw, write_toml


# -- outputs ---------------------------------------------------------------------------------

@pytest.fixture
def umask_022():
    before = os.umask(0o022)
    yield
    os.umask(before)


def _mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def test_new_files_get_the_umask_permissions_and_replaced_ones_keep_theirs(tmp_path, umask_022):
    target = tmp_path / "out.json"
    write_text(target, "{}")
    assert _mode(target) == 0o644
    target.chmod(0o600)  # the user's choice for this file stays
    write_text(target, "{}\n")
    assert _mode(target) == 0o600 and target.read_text() == "{}\n"
    os.umask(0o077)
    write_text(tmp_path / "private.json", "{}")
    assert _mode(tmp_path / "private.json") == 0o600


def test_a_symbolic_link_is_written_through(tmp_path):
    real = tmp_path / "real.json"
    real.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(real)
    write_text(link, "new")
    assert link.is_symlink() and real.read_text() == "new"
    dangling = tmp_path / "dangling.json"
    dangling.symlink_to(tmp_path / "made.json")
    write_text(dangling, "made")
    assert dangling.is_symlink() and (tmp_path / "made.json").read_text() == "made"


def test_special_files_are_refused(tmp_path):
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match="special file"):
        write_text(fifo, "x")
    with pytest.raises(InputError, match="special file"):
        check_output(fifo, Output("file", (".json",)), "--save")
    with pytest.raises(InputError, match="special file"):
        check_output("/dev/null", Output("file"), "--save")
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)  # left as it was


def test_a_write_that_fails_is_one_error_and_leaves_no_temporary_file(tmp_path):
    target = tmp_path / "x.npz"
    with pytest.raises(OutputError, match="cannot be written"):
        with atomic_path(target) as tmp:
            raise OSError(28, "No space left on device")
    assert list(tmp_path.iterdir()) == []


def _set(directory, generation: int) -> dict:
    writers = {name: (lambda p, k=k: p.write_text(f"{generation}:{k}")) for k, name in enumerate(("a.csv", "b.csv"))}
    return write_file_set(directory, writers, {"generation": generation})


def test_a_file_set_is_replaced_whole_with_its_manifest(tmp_path, umask_022):
    target = tmp_path / "run"
    _set(target, 1)
    assert read_manifest(target)["generation"] == 1 and _mode(target) == 0o755 and _mode(target / "a.csv") == 0o644
    paths = _set(target, 2)
    assert read_manifest(target)["generation"] == 2 and (target / "b.csv").read_text() == "2:1"
    assert paths == {"a.csv": str(target / "a.csv"), "b.csv": str(target / "b.csv")}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # the old set removed, no temporaries
    (target / "a.csv").write_text("tampered")
    with pytest.raises(InputError, match="a.csv"):
        read_manifest(target)
    (target / MANIFEST).unlink()
    with pytest.raises(InputError, match="not a complete set"):
        read_manifest(target)


def test_a_file_set_never_replaces_a_directory_holding_other_files(tmp_path):
    target = tmp_path / "mine"
    target.mkdir()
    (target / "thesis.tex").write_text("keep")
    with pytest.raises(OutputError, match="holds other files"):
        _set(target, 1)
    assert (target / "thesis.tex").read_text() == "keep"


def test_the_output_check_names_what_is_wrong(tmp_path):
    (tmp_path / "f").write_text("")
    cases = [(tmp_path / "f" / "x.json", Output("file", (".json",)), "is not a directory"),
             (tmp_path, Output("file", (".json",)), "is a directory"),
             (tmp_path / "x.png", Output("file", (".json",)), "must end in .json"),
             (tmp_path / "y.txt", Output("file", (".png", ".pdf", ".svg")), "must end in .png, .pdf or .svg"),
             (tmp_path / "f", Output("directory"), "is not a directory")]
    if os.path.isdir("/proc/self"):  # a pseudo file system: its permissions allow what it refuses
        cases.append((Path("/proc/symrotor.json"), Output("file", (".json",)), "cannot be written"))
    for path, spec, words in cases:
        with pytest.raises(InputError, match=words):
            check_output(path, spec, "--opt")
    # A new file in directories still to be made is fine: they are made when it is written.
    assert check_output(tmp_path / "a" / "b" / "x.json", Output("file", (".json",)), "--save") == \
        tmp_path / "a" / "b" / "x.json"


# -- the command line harness ------------------------------------------------------------------

def test_main_returns_the_status_and_never_raises_system_exit(cli):
    assert cli("--version").returncode == 0
    assert cli("modes", "--help").returncode == 0
    res = cli("modes", "--collective-deg")
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "usage" not in res.stderr


def test_an_interrupt_that_cpp_code_turned_into_an_error_is_an_interrupt(capsys):
    # CasADi notices Ctrl-C itself and raises its own RuntimeError: the recorded signal decides.
    from types import SimpleNamespace

    from symrotor.cli import harness

    def run(args, progress):
        progress.stage("evaluating a CasADi Function")
        with interrupts.deferred():
            os.kill(os.getpid(), signal.SIGTERM)  # recorded (the handler of symrotor.interrupts)
            raise RuntimeError("Error in Function::call for 'F' [MXFunction] at .../casadi/core/function.cpp:1458")

    def fails(args, progress):
        raise RuntimeError("a bug")

    for body, expected in ((run, 143), (fails, None)):
        command = SimpleNamespace(NAME="fake", HELP="", add_arguments=lambda p: None, run=body, show=print)
        if expected is None:  # without a signal an error is a bug, shown with its traceback
            with pytest.raises(RuntimeError, match="a bug"):
                harness.run({"fake": command}, ["fake"], "")
            continue
        assert harness.run({"fake": command}, ["fake"], "") == expected
        err = capsys.readouterr().err
        assert err == "symrotor: interrupted during: evaluating a CasADi Function (SIGTERM)\n"


def test_a_warning_is_one_line(monkeypatch, tmp_path, cli):
    monkeypatch.setattr(codegen, "compiler", lambda: None)
    monkeypatch.setattr(codegen, "_warned", False)
    rotor, case = tmp_path / "rotor.toml", tmp_path / "case.toml"
    write_toml(rotor, rotor_raw(model=SMALL_MODEL))
    write_toml(case, {"rotor": str(rotor), "flight": {"mu": 0.0, "shaft_angle_deg": 0.0},
                      "controls": {"theta0_deg": 6.0, "theta1c_deg": 0.0, "theta1s_deg": 0.0},
                      "inflow": {"model": "momentum"}})
    res = cli("response", case, "--no-check", "--compiled", "--json")
    assert res.returncode == 0 and json.loads(res.stdout)
    assert res.stderr == "symrotor: warning: no C compiler found; using CasADi's virtual machine\n"


# -- solver outcomes -----------------------------------------------------------------------------

def test_an_impossible_trim_fails_in_bounded_time_with_status_residual_and_best_controls():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, shaft_deg=3.0, harmonics=4)
    with pytest.raises(ConvergenceError) as info:
        solve_trim(case, TrimSpec("CT", 0.05, "zero_hub_moments"), time_limit=20.0)
    msg = str(info.value)
    assert msg.startswith("trim did not converge: residual ") and info.value.residual > 1e-3
    assert "IPOPT status " in msg and "best controls theta0 " in msg
    assert "theta0 = 30 deg (upper bound)" in msg  # the collective it would need is beyond a case's range


def test_the_trim_time_limit_stops_ipopt():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.1, shaft_deg=3.0, harmonics=4)
    with pytest.raises(ConvergenceError, match=r"the time limit of 0\.05 s after \d+ iterations"):
        solve_trim(case, TrimSpec("CT", 0.05, "zero_hub_moments"), time_limit=0.05)


@pytest.mark.parametrize("factor, words", [(1.0, "converged onto a bound"), (1.001, "Infeasible")])
def test_a_trim_onto_a_control_bound_is_a_failure_naming_it(factor, words):
    # The cyclics held at zero in hover: the thrust of theta0 = 30 deg (the top of a case
    # file's range) is met only at the bound, and a little more thrust not at all.
    from symrotor.response import solve_periodic

    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.0, controls_deg=(30.0, 0, 0), harmonics=4)
    ct = solve_periodic(case).ct
    with pytest.raises(ConvergenceError, match=r"theta0 = 30 deg \(upper bound\)") as info:
        solve_trim(case, TrimSpec("CT", ct * factor, fixed=("theta1c", "theta1s")))
    assert words in str(info.value)


def test_divergence_reports_the_iteration_and_the_last_finite_residual():
    calls = []

    def fun(q, v, a, t):  # a linear system whose residual turns non-finite at the third iterate
        calls.append(1)
        r = np.array([1.0 if len(calls) < 3 else np.nan]) * 10.0 ** len(calls)
        return r, np.eye(1), np.zeros((1, 1)), np.zeros((1, 1))

    with pytest.raises(ConvergenceError) as info:
        newmark_step(fun, np.zeros(1), np.zeros(1), np.zeros(1), 0.0, 0.1)
    assert info.value.residual == 100.0  # the last finite one
    assert "non-finite at iteration 2" in str(info.value)


def test_modes_flags_a_statically_divergent_mode(tmp_path, cli):
    # With the section's mass all across its thickness (k_m1 = k_m, k_m2 = 0) the propeller
    # moment destabilises torsion: w^2 = w0^2 + Omega^2 (k_m2^2 - k_m1^2) / k_m^2 = 0.25 - 1
    # per rev^2 (docs/theory.md sec. 6), so the mode grows at sqrt(0.75) per rev.
    rotor = tmp_path / "rotor.toml"
    write_toml(rotor, rotor_raw(model=SMALL_MODEL, blade={"km1": 0.025, "torsion_frequency_nonrotating": 0.5}))
    out = json.loads(cli("modes", rotor, "--json").stdout)
    torsion = next(m for m in out["modes"] if m["field"] == "torsion")
    assert torsion["stability"] == "divergent" and torsion["frequency_per_rev"] == 0.0
    assert torsion["growth_rate_per_rev"] == pytest.approx(math.sqrt(0.75), rel=0.01)
    assert all(m["stability"] == "stable" for m in out["modes"] if m is not torsion)
    assert "DIVERGENT" in cli("modes", rotor).stdout


def test_fuselage_counts_modes_below_60_hz_only_when_it_computed_them(models_dir, cli):
    model = models_dir / "fuselage_truss.toml"
    few = json.loads(cli("fuselage", model, "--modes", 7, "--json").stdout)
    assert few["elastic_modes_below_60_hz"] is None  # 7 modes stop at 6 Hz
    assert "at least 1" in cli("fuselage", model, "--modes", 7).stdout
    many = json.loads(cli("fuselage", model, "--modes", 40, "--json").stdout)
    assert many["elastic_modes_below_60_hz"] == sum(0 < f < 60 for f in many["frequencies_hz"]) == 23


# -- the march ---------------------------------------------------------------------------------------

def _small(mu=0.1, **kw):
    return make_case(rotor_raw(model=SMALL_MODEL), mu=mu, shaft_deg=3.0, controls_deg=(8.0, 0.0, -2.0), **kw)


@pytest.mark.parametrize("method", ["implicit", "radau"])
def test_an_interrupted_march_keeps_the_steps_it_finished(method):
    def progress(done, total):
        if done >= 30:  # implicit: after step 46 (called every 45 steps); radau: after block 1 of 3
            raise KeyboardInterrupt  # Ctrl-C, as the signal handler raises it

    res = march(_small(harmonics=2), 6, 2.0, inflow=0.04, method=method, progress=progress)
    assert res.interrupted and res.stopped.startswith("interrupted at t = ")
    steps = len(res.t) - 1
    assert 40 < steps < 540 and f"(after step {steps if method == 'implicit' else steps // 12} of " in res.stopped
    assert res.q.shape[0] == res.hub["T"].shape[0] == steps + 1 and np.all(np.isfinite(res.q))


@pytest.mark.parametrize("method, words", [("implicit", "diverged: a coordinate beyond 10"),
                                           ("radau", "diverged state of blade 1 (a coordinate beyond 10)")])
def test_a_march_stops_where_a_coordinate_runs_away(method, words):
    # Finite but far beyond any blade deflection (20 R at the tip): the march stops at once
    # instead of running on to overflow.
    start = (np.full((4, 5), 20.0), np.zeros((4, 5)))
    res = march(_small(harmonics=2), 1, 2.0, start=start, inflow=0.04, method=method)
    assert words in res.stopped and "step 1 of " in res.stopped and not res.interrupted
    assert len(res.t) == 1


def test_library_options_are_checked():
    case = _small(harmonics=2)
    with pytest.raises(ValueError, match="inflow_mode"):
        march(case, 0.1, inflow=0.04, inflow_mode="quasi-static")
    with pytest.raises(ValueError, match="start"):
        simulate(case, 0.1, start="Trim")


def test_a_gust_in_hover_is_an_input_error_not_a_division_by_zero():
    from symrotor.gust import Gust

    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.0, gust=Gust("vertical", 1.0, 0.0, 112.5))
    with pytest.raises(InputError, match="never reaches a hovering rotor"):
        simulate(case, 0.1)


def test_quasi_static_inflow_by_newton_in_hover_and_forward_flight():
    # Hover: lambda = sqrt(C_T / 2) (momentum theory); the fixed-point iteration it replaces
    # does not converge there (its contraction factor is 1).
    assert momentum_inflow(0.006, 0.0, 0.0, 0.01) == pytest.approx(math.sqrt(0.003), rel=1e-9)
    assert momentum_inflow(0.006, 0.0, 0.0, -0.02) == pytest.approx(math.sqrt(0.003), rel=1e-9)
    mu, alpha = 0.15, math.radians(3.0)
    lam = momentum_inflow(0.008, mu, alpha, 0.04)
    assert abs(momentum_residual(lam, mu, alpha, 0.008)) < 1e-10
    with pytest.raises(ConvergenceError, match="quasi-static inflow") as info:
        momentum_inflow(0.008, mu, alpha, 0.5, max_iter=1)
    assert info.value.residual > 1e-10


def test_a_hover_sudden_start_with_quasi_static_inflow_marches_on():
    case = make_case(rotor_raw(model=SMALL_MODEL), mu=0.0, controls_deg=(8.0, 0, 0), harmonics=1)
    res = march(case, 0.5, 2.0, inflow=0.04, inflow_mode="quasi_static")
    assert res.stopped is None and len(res.t) == 91 and np.all(np.isfinite(res.inflow))
    # The blades' inertia makes the first thrusts of a sudden start small and of either sign
    # (the inflow with them); the inflow then builds up towards hover's, downwards.
    assert res.inflow[-1] > 0.02


def test_a_march_that_stops_early_writes_its_files_and_exits_3(tmp_path, cli):
    rotor, case = tmp_path / "rotor.toml", tmp_path / "case.toml"
    write_toml(rotor, rotor_raw(model=SMALL_MODEL))
    write_toml(case, {"rotor": str(rotor), "flight": {"mu": 0.1, "shaft_angle_deg": 3.0}, "inflow": {"model": "momentum"},
                      "controls": {"theta0_deg": 8.0, "theta1c_deg": 0.0, "theta1s_deg": -2.0}})
    out = tmp_path / "m"
    res = cli("simulate", case, "--scheme", "radau", "--step-deg", 90, "--dpsi-deg", 30, "--revs", 2, "--out", out, "--json")
    assert res.returncode == 3
    summary = json.loads(res.stdout)
    assert not summary["completed"] and "did not converge" in summary["stopped"]
    assert res.stderr.startswith("symrotor: error: the march stopped early: Radau step 1 of ")
    assert read_manifest(out)["stopped"] == summary["stopped"]


# -- library errors ---------------------------------------------------------------------------------

def test_a_compiler_that_fails_is_a_symrotor_error_with_its_messages(tmp_path, monkeypatch):
    fake = tmp_path / "cc"
    fake.write_text("#!/bin/sh\necho 'fatal error: the disk is on fire' >&2\nexit 1\n")
    fake.chmod(0o755)
    monkeypatch.setattr(codegen, "compiler", lambda: str(fake))
    monkeypatch.setenv("SYMROTOR_CACHE", str(tmp_path / "cache"))
    import casadi as ca

    x = ca.SX.sym("x")
    with pytest.raises(SymrotorError, match="the disk is on fire"):
        codegen.compiled_function(ca.Function("toy_fail", [x], [x * x]), "k")
    assert not list((tmp_path / "cache").glob("**/*.so")) and not [p for p in (tmp_path / "cache").iterdir()
                                                                    if p.is_dir()]


def test_an_unknown_node_in_a_nastran_deck_is_an_input_error(tmp_path):
    pytest.importorskip("pyNastran", reason="pyNastran is the optional extra symrotor[nastran]")
    from symrotor.fe.nastran import import_bdf

    deck = tmp_path / "deck.bdf"
    deck.write_text("SOL 103\nCEND\nBEGIN BULK\nGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nMAT1,1,7.e10,2.7e10,,2700.\n"
                    "PBAR,1,1,1.e-4,1.e-8,1.e-8,2.e-8\nCBAR,1,1,1,2,0.,0.,1.\nSPC1,1,123456,999\nENDDATA\n")
    with pytest.raises(InputError, match="node 999, which has no GRID card"):
        import_bdf(deck)


def test_an_interrupt_within_deferred_is_recorded_and_raised_at_its_end():
    reached = False
    with interrupts.recorded():
        with pytest.raises(KeyboardInterrupt):
            with interrupts.deferred():
                os.kill(os.getpid(), signal.SIGINT)  # delivered at the next bytecode: recorded only
                assert isinstance(interrupts.pending(), KeyboardInterrupt)
                reached = True
        assert reached
    assert interrupts.pending() is None  # cleared when the outermost block ends
