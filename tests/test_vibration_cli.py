"""``symrotor vibration``: the JSON contract, the hub loads through the shipped truss against a
direct solve, a pure tone through the march route, the periodic route against a march
started on the periodic orbit, the compiled-code policy and the bad inputs."""

import contextlib
import io
import json
import math
import re

import numpy as np
import pytest
import scipy.linalg

from symrotor.cabin import HUB_DOFS, hub_load_vector
from symrotor.cli import main
from symrotor.comfort import comfort_labels, weighting_factor
from symrotor.conventions import G0
from symrotor.fe.assembly import assemble
from symrotor.fe.model import load_fuselage
from symrotor.io import write_file_set

from conftest import SMALL_MODEL

OMEGA = 44.4
LOADS = ("T", "H", "Y", "Mx", "My", "Q")


def _json(*args) -> dict:
    """Run the command in-process with ``--json``; its one JSON object."""
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main([str(a) for a in args] + ["--json"])
    assert code == 0
    assert buf.getvalue().count("\n") == 1  # one object and nothing else
    return json.loads(buf.getvalue())


@pytest.fixture(scope="module")
def small_case(tmp_path_factory, models_dir):
    """The paper's asymmetric mu = 0.05 case on a small blade discretisation, without [trim]."""
    d = tmp_path_factory.mktemp("vibration")
    rotor = (models_dir / "rotor_4blade.toml").read_text()
    for key, value in SMALL_MODEL.items():
        rotor = re.sub(rf"\n{key} = \d+", f"\n{key} = {value}", rotor)
    (d / "rotor.toml").write_text(rotor)
    case = (models_dir / "cases" / "rotor4_asym_mu005.toml").read_text()
    case = case.replace('rotor = "../rotor_4blade.toml"', 'rotor = "rotor.toml"')
    case = case.replace('fuselage = "../fuselage_truss_placed.toml"', f'fuselage = "{models_dir / "fuselage_truss_placed.toml"}"')
    case = case[:case.index("[trim]")]
    (d / "case.toml").write_text(case)
    return d / "case.toml"


@pytest.fixture(scope="module")
def periodic(small_case):
    """The vibration command's JSON (2 % damping, the default) and the response command's."""
    return _json("vibration", small_case), _json("response", small_case, "--no-check")


def _phasor(row) -> complex:
    return row["amplitude"] * np.exp(1j * math.radians(row["phase_deg"]))


def test_json_contract(periodic, models_dir):
    out, _ = periodic
    assert out["trimmed"] is False and out["omega"] == OMEGA and out["gust_ignored"] is False
    assert out["controls"] == pytest.approx({"theta0_deg": 9.7, "theta1c_deg": 0.26, "theta1s_deg": -1.32})
    air = out["airframe"]
    assert air["fuselage"] == str(models_dir / "fuselage_truss_placed.toml")
    assert air["damping_ratio"] == 0.02 and air["damping_source"] == "default"
    assert air["weighting"] == {"x": "W_d", "y": "W_d", "z": "W_k"}
    assert [p["point"] for p in out["points"]] == ["port", "starboard"]
    for p in out["points"]:
        assert set(p) == {"point", "harmonics", "weighted_rms_ms2", "total_value_ms2", "comfort"}
        for d in "xyz":
            rows = p["harmonics"][d]
            assert [r["n"] for r in rows] == list(range(1, 10))  # 1 .. 2N + 1
            for r in rows:
                assert set(r) == {"n", "frequency_hz", "amplitude_ms2", "amplitude_g", "phase_deg"}
                assert r["frequency_hz"] == pytest.approx(r["n"] * OMEGA / (2 * math.pi), rel=1e-14)
                assert r["amplitude_g"] == pytest.approx(r["amplitude_ms2"] / G0, rel=1e-14)
                assert -180 <= r["phase_deg"] <= 180
            # ISO 2631-1, 6.1 for a sum of tones: a_w^2 = sum (|W(f_n)| A_n)^2 / 2.
            f = np.array([r["frequency_hz"] for r in rows])
            a = np.array([r["amplitude_ms2"] for r in rows])
            kind = "k" if d == "z" else "d"
            expected = math.sqrt(np.sum((weighting_factor(kind, f) * a) ** 2) / 2)
            assert p["weighted_rms_ms2"][d] == pytest.approx(expected, rel=1e-12)
        w = p["weighted_rms_ms2"]
        assert p["total_value_ms2"] == pytest.approx(math.hypot(w["x"], w["y"], w["z"]), rel=1e-12)
        assert p["comfort"] == list(comfort_labels(p["total_value_ms2"]))


def _direct_accelerance(model, points, omega, zeta):
    """(K + i w C - w^2 M)^-1 (-w^2) from the hub to the points' x, y, z, by a dense solve of
    the whole truss; C = M Phi diag(2 zeta w_r) Phi^T M over every elastic mode (SciPy's
    generalised eigensolver, not symrotor's modal code)."""
    k, m = (a.toarray() for a in assemble(model))
    w2, phi = scipy.linalg.eigh(k, m)
    wr = np.sqrt(np.clip(w2, 0.0, None))
    elastic = np.arange(len(wr)) >= 6  # the free airframe's six rigid-body modes
    mphi = m @ phi[:, elastic]
    c = mphi @ np.diag(2 * zeta * wr[elastic]) @ mphi.T
    inputs = [model.dof("hub", d) for d in HUB_DOFS]
    x = np.linalg.solve(k + 1j * omega * c - omega**2 * m, np.eye(len(k))[:, inputs])
    return -(omega**2) * x[[model.dof(p, d) for p in points for d in "xyz"]]


@pytest.mark.parametrize("damping", ["0", None])
def test_hub_loads_through_the_truss_are_the_direct_solve(periodic, small_case, models_dir, damping):
    # Eq. (4) at 1/rev and 4/rev on the default (placed) truss, from the response command's hub-load
    # harmonics: the command's 100 modes with the residual flexibility of the rest against
    # the full dense solve (their difference, the dynamic part of the modes left out, is
    # 0.03 % at 4/rev, 1e-5 at 1/rev; 0.13 % and 4e-6 on the first truss).
    out = _json("vibration", small_case, "--damping", damping) if damping else periodic[0]
    zeta = out["airframe"]["damping_ratio"]
    assert zeta == (0.0 if damping else 0.02)
    hub = {k: np.array([_phasor(r) for r in periodic[1]["hub_loads"][k]]) for k in LOADS}
    model = load_fuselage(models_dir / "fuselage_truss_placed.toml")
    for n, tol in ((1, 1e-4), (4, 1e-3)):
        expected = _direct_accelerance(model, ["port", "starboard"], n * OMEGA, zeta) @ hub_load_vector(hub, n)
        got = np.array([p["harmonics"][d][n - 1]["amplitude_ms2"] * np.exp(1j * math.radians(p["harmonics"][d][n - 1]["phase_deg"]))
                        for p in out["points"] for d in "xyz"])
        assert np.max(np.abs(got - expected)) < tol * np.max(np.abs(expected)), n


def _write_march(directory, t, psi, hub, case="nowhere.toml", drop=()):
    """A march archive as ``symrotor simulate`` writes it (the channels this command reads,
    less those in ``drop``), as one set of files with its manifest."""
    arrays = {"t": t, "psi": psi, "meta": np.array(json.dumps({"case": case, "stopped": None}))}
    units = {"T": "N", "H": "N", "Y": "N", "Mx": "Nm", "My": "Nm", "Q": "Nm"}
    arrays.update({f"{k}_{units[k]}": hub[k] for k in LOADS})
    for name in drop:
        del arrays[name]

    def npz(path):
        with open(path, "wb") as fh:
            np.savez(fh, **arrays)

    write_file_set(directory, {"march.npz": npz}, {"case": case})


def test_pure_tone_through_the_march_route(tmp_path, models_dir):
    # A 4/rev thrust tone of 300 N over three revolutions: one spectral line at 4/rev, of the
    # amplitude of the direct solve; the weighted r.m.s. of the record is |W(f)| A / sqrt(2).
    per_rev, revs, amp = 90, 3, 300.0
    t = np.arange(revs * per_rev + 1) * (2 * math.pi / OMEGA) / per_rev
    psi = OMEGA * t
    hub = {k: np.zeros_like(t) for k in LOADS}
    hub["T"] = 5000.0 + amp * np.cos(4 * psi + 0.4)  # the mean (the weight) is not vibration
    _write_march(tmp_path / "run", t, psi, hub)
    fus = models_dir / "fuselage_truss.toml"
    out = _json("vibration", "--march", tmp_path / "run", "--fuselage", fus, "--points", "port", "--damping", "0.03")
    assert out["revolutions"] == revs and out["samples"] == revs * per_rev
    assert out["frequency_resolution_hz"] == pytest.approx(OMEGA / (2 * math.pi) / revs, rel=1e-12)
    spectrum = np.loadtxt(out["files"]["spectrum_csv"], delimiter=",", skiprows=1)
    line = 4 * revs - 1  # lines k = 1, 2, ... at k / T
    f = 4 * OMEGA / (2 * math.pi)
    assert spectrum[line, 0] == pytest.approx(f, rel=1e-9)  # the CSV holds 10 digits
    load = np.zeros(6, dtype=complex)
    load[2] = amp * np.exp(0.4j)
    direct = _direct_accelerance(load_fuselage(fus), ["port"], 4 * OMEGA, 0.03) @ load
    assert spectrum[line, 1:] == pytest.approx(np.abs(direct), rel=5e-3)
    others = np.delete(spectrum[:, 1:], line, axis=0)
    assert np.max(others) < 1e-9 * np.max(spectrum[line, 1:])
    point = out["points"][0]
    for j, (d, kind) in enumerate(zip("xyz", "ddk")):
        expected = float(weighting_factor(kind, f)) * spectrum[line, 1 + j] / math.sqrt(2)
        assert point["weighted_rms_ms2"][d] == pytest.approx(expected, rel=1e-9)
        assert point["peak_ms2"][d] == pytest.approx(spectrum[line, 1 + j], rel=2e-3)  # 90 samples a rev
    record = np.loadtxt(out["files"]["time_csv"], delimiter=",", skiprows=1)
    assert record.shape == (revs * per_rev, 4) and abs(record[:, 3].mean()) < 1e-9 * point["peak_ms2"]["z"]
    assert out["end_mismatch"] < 1e-9 and out["note"] is None  # a periodic record


def test_a_record_that_is_not_periodic_is_said_to_be(tmp_path, models_dir):
    # A thrust that rises through the window (a transient): one period on it is 300 N above
    # its start, 20 % of its range; the transform would wrap that step around, so it says so.
    per_rev, revs = 90, 3
    t = np.arange(revs * per_rev + 1) * (2 * math.pi / OMEGA) / per_rev
    hub = {k: np.zeros_like(t) for k in LOADS}
    hub["T"] = 5000.0 + 100.0 * t / t[per_rev] + 600.0 * np.cos(4 * OMEGA * t)
    _write_march(tmp_path / "ramp", t, OMEGA * t, hub)
    out = _json("vibration", "--march", tmp_path / "ramp", "--fuselage", models_dir / "fuselage_truss.toml")
    window = hub["T"][:revs * per_rev]  # the three whole revolutions used
    assert out["end_mismatch"] == pytest.approx(300.0 / np.ptp(window), rel=1e-9)
    assert "not periodic" in out["note"]


def test_periodic_route_equals_a_march_on_the_periodic_orbit(periodic, small_case, tmp_path):
    # Two independent routes to the same seat vibration: the time-spectral periodic solution
    # through eq. (4), and a Radau march started on that orbit, its hub-load record
    # transformed by FFT. Lines k = 2n of the two-revolution record are the harmonics n.
    # They agree to 1e-5 in the weighted r.m.s. (dominated by 1/rev) and 0.1 % at 2 and 4/rev,
    # the march's error at Radau's 24 deg steps; asserted with headroom for that error on
    # other machines' round-off: 1e-4 and 0.2 %.
    run = tmp_path / "run"
    with contextlib.redirect_stdout(io.StringIO()):
        code = main(["simulate", str(small_case), "--start", "trim", "--revs", "2", "--out", str(run), "--json"])
    assert code == 0
    march = _json("vibration", "--march", run, "--plot")
    assert march["case"] == str(small_case) and march["revolutions"] == 2
    assert march["airframe"] == periodic[0]["airframe"]
    for p, q in zip(periodic[0]["points"], march["points"]):
        for d in "xyz":
            assert q["weighted_rms_ms2"][d] == pytest.approx(p["weighted_rms_ms2"][d], rel=1e-4)
        assert q["total_value_ms2"] == pytest.approx(p["total_value_ms2"], rel=1e-4)
    spectrum = np.loadtxt(march["files"]["spectrum_csv"], delimiter=",", skiprows=1)
    for n, tol in ((1, 1e-4), (2, 2e-3), (4, 2e-3)):
        line = spectrum[2 * n - 1]
        assert line[0] == pytest.approx(n * OMEGA / (2 * math.pi), rel=1e-9)
        periodic_z = [p["harmonics"]["z"][n - 1]["amplitude_ms2"] for p in periodic[0]["points"]]
        assert [line[3], line[6]] == pytest.approx(periodic_z, rel=tol), n
    for name in ("time_png", "spectrum_png"):
        assert open(march["files"][name], "rb").read(8) == b"\x89PNG\r\n\x1a\n"


def test_damping_from_the_fuselage_file_and_the_command_line(models_dir, tmp_path):
    text = (models_dir / "fuselage_truss.toml").read_text() + "\n[modal]\ndamping = 0.035\n"
    (tmp_path / "damped.toml").write_text(text)
    out = _json("vibration", "--march", _tone_march(tmp_path), "--fuselage", tmp_path / "damped.toml")
    assert out["airframe"]["damping_ratio"] == 0.035 and out["airframe"]["damping_source"] == "fuselage file"
    out = _json("vibration", "--march", tmp_path / "tone", "--fuselage", tmp_path / "damped.toml", "--damping", "0.01")
    assert out["airframe"]["damping_ratio"] == 0.01 and out["airframe"]["damping_source"] == "argument"


def _tone_march(tmp_path):
    t = np.arange(181) * (2 * math.pi / OMEGA) / 180
    hub = {k: 10.0 * np.cos(OMEGA * t) for k in LOADS}
    _write_march(tmp_path / "tone", t, OMEGA * t, hub)
    return tmp_path / "tone"


def test_compiled_code_only_when_it_is_cached(small_case, tmp_path, monkeypatch):
    # The command's default: compiled code if it is already built for this blade model, else
    # the virtual machine at once (with a note), never minutes of compiling on a first run.
    from symrotor.blade_functions import BLADE_FUNCTIONS
    from symrotor.cabin_vibration import compiled_route
    from symrotor.cases import load_case
    from symrotor.codegen import compiler, compiling, library_path
    from symrotor.models import build_blade_model
    from symrotor.response import PERIODIC_FUNCTIONS

    if compiler() is None:
        pytest.skip("no C compiler: the virtual machine is the only route")
    monkeypatch.setenv("SYMROTOR_CACHE", str(tmp_path / "cache"))
    case = load_case(small_case)
    with compiling(True):
        assert compiled_route(case, None)[0] is False and "virtual machine" in compiled_route(case, None)[1]
        assert compiled_route(case, True) == (True, None)
        key = build_blade_model(case.rotor.discretisation).library_key()
        for name in PERIODIC_FUNCTIONS:
            lib = library_path(BLADE_FUNCTIONS[name].name, f"{key}-{name}")
            lib.parent.mkdir(parents=True, exist_ok=True)
            lib.touch()
        assert compiled_route(case, None) == (True, None)  # the trim needs no other Functions
    with compiling(False):
        assert compiled_route(case, None) == (False, None)


def _case_without_its_fuselage(case, tmp_path):
    text = case.read_text()
    text = re.sub(r'fuselage = "[^"]*"', 'fuselage = "gone.toml"', text).replace('rotor = "rotor.toml"', f'rotor = "{case.parent / "rotor.toml"}"')
    (tmp_path / "nofus.toml").write_text(text)
    return tmp_path / "nofus.toml"


def _no_hub_fuselage(path):
    nodes = "\n".join(f'[[nodes]]\nname = "n{i}"\nxyz = [{0.5 * i}, 0.0, 0.0]' for i in range(3))
    elements = "\n".join(f'[[elements]]\nnodes = ["n{i}", "n{i + 1}"]\nsection = "tube"' for i in range(2))
    path.write_text('[materials.al]\nE = 70e9\nG = 26.9e9\ndensity = 2700.0\n'
                    '[sections]\ntube = { material = "al", outer_diameter = 0.06, wall = 0.003 }\n'
                    f'[points]\nport = "n1"\nstarboard = "n2"\n{nodes}\n{elements}\n')
    return path


@pytest.mark.parametrize("args, words", [
    (["CASE", "--points", "port,cockpit"], "field '--points': unknown point 'cockpit'"),
    (["CASE", "--points", "port,cockpit"], "its named points: hub, port, starboard, engine, tail_gearbox, end_plate"),
    (["CASE", "--fuselage", "NOHUB"], "field 'points.hub': missing: the fuselage needs a 'hub' point"),
    (["CASE", "--damping", "1"], "field '--damping': must be in [0, 1) (got 1.0)"),
    (["CASE", "--damping", "-0.01"], "field '--damping': must be in [0, 1) (got -0.01)"),
    (["CASE", "--fuselage", "DAMPING2"], "field 'modal.damping': must be in [0, 1) (got 2.0)"),
    (["CASE", "--trim"], "field 'trim': missing table"),
    (["NOFUS"], "field 'fuselage': fuselage file"),
    (["--march", "MISSING"], "not a directory"),
    (["--march", "EMPTY"], "no march.npz: not the output directory of 'symrotor simulate'"),
    (["--march", "NOCHANNEL"], "field 'Q_Nm': missing from the archive"),
    (["--march", "SHORT", "--fuselage", "FUS"], "0.27 revolutions marched: less than one whole revolution"),
    (["--march", "ODD", "--fuselage", "FUS"], "the azimuth step 2.2 deg does not divide a revolution"),
    (["--march", "TONE"], "the march's case nowhere.toml cannot be read for its fuselage; give --fuselage"),
    ([], "field 'case': missing: give a case file, or --march DIR"),
])
def test_bad_input_is_one_line_and_exit_2(args, words, small_case, models_dir, tmp_path, cli):
    t = np.arange(50) * (2 * math.pi / 180) / OMEGA  # 2 deg steps, 49 of the 180 of a revolution
    _write_march(tmp_path / "short", t, OMEGA * t, {k: 0 * t for k in LOADS})
    _write_march(tmp_path / "odd", 1.1 * t, 1.1 * OMEGA * t, {k: 0 * t for k in LOADS})
    _write_march(tmp_path / "nochannel", t, OMEGA * t, {k: 0 * t for k in LOADS}, drop=("Q_Nm",))
    (tmp_path / "empty").mkdir()
    (tmp_path / "damping2.toml").write_text((models_dir / "fuselage_truss.toml").read_text() + "\n[modal]\ndamping = 2.0\n")
    names = {"CASE": small_case, "NOHUB": _no_hub_fuselage(tmp_path / "nohub.toml"), "MISSING": tmp_path / "nothing",
             "EMPTY": tmp_path / "empty", "NOCHANNEL": tmp_path / "nochannel", "SHORT": tmp_path / "short", "ODD": tmp_path / "odd",
             "TONE": _tone_march(tmp_path), "NOFUS": _case_without_its_fuselage(small_case, tmp_path),
             "FUS": models_dir / "fuselage_truss.toml", "DAMPING2": tmp_path / "damping2.toml"}
    res = cli("vibration", *[names.get(a, a) for a in args])
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and words in res.stderr, res.stderr
    assert res.stdout == ""
