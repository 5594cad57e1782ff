"""Fuzz: generated bad inputs of every class end with status 2, one line, nothing written.

Each class of the robustness issue has a generator of its members, built from the schemas
the package declares (so a field added later is fuzzed too):

* values: every field of the rotor, case, fuselage and saved-state files replaced by what
  its declaration refuses (NaN, infinity, huge, just outside the range, a boolean, a
  string, a list, a table), required fields deleted, unknown keys, tables made scalars;
  list fields (stations, vectors, coordinates) empty, short, non-finite, boolean;
* files: every input file not UTF-8, empty, blank, a directory, a FIFO, unreadable, random
  bytes (hypothesis);
* states: saved states of another format, rotor, flight condition or number of harmonics,
  or with controls outside the ranges a case file accepts;
* arguments: every numeric option given NaN, infinity, text that does not parse and values
  out of range (enumerated and hypothesis), bad choices, unknown options;
* outputs: every output option given a path it cannot write;
* ill-posed cases: a gust in hover for the march.

Every member runs ``symrotor.cli.main`` in-process with ``--json`` and must give exit
status 2, exactly one line on stderr starting ``symrotor: error:`` (naming the file or the
option), no traceback, nothing on stdout and no file written. The solvers are replaced by a
trap, so a member that got past validation fails the test instead of running one. The
number of members run is printed (``pytest -s``).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import tomllib
import warnings
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import symrotor.cli.balance as cli_balance
import symrotor.cli.fuselage as cli_fuselage
import symrotor.cli.modes as cli_modes
import symrotor.cli.optimize as cli_optimize
import symrotor.cli.response as cli_response
import symrotor.cli.simulate as cli_simulate
import symrotor.cli.stability as cli_stability
import symrotor.cli.sweep as cli_sweep
import symrotor.cli.trim as cli_trim
import symrotor.simulation as simulation
import symrotor.sweeprun as sweeprun
from symrotor import cases, rotordata, state
from symrotor.cli import build_parser, main
from symrotor.fe import model as fe_model
from symrotor.fe import truss as fe_truss
from symrotor.harmonics import collocation_points
from symrotor.validation import Field

from conftest import MODELS, SMALL_MODEL, rotor_raw

COUNT: dict[str, int] = {}
FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)


class ComputationStarted(BaseException):
    """Raised by the trapped solvers: a bad input got past validation (not caught by the CLI)."""


@pytest.fixture(autouse=True, scope="module")
def trapped_solvers():
    """Every solver the commands call raises :class:`ComputationStarted`."""
    def trap(*args, **kwargs):
        raise ComputationStarted("a solver was called: the input passed validation")

    patch = pytest.MonkeyPatch()
    for module, name in ((cli_modes, "rotating_modes"), (cli_response, "solve_periodic"), (cli_response, "solve_checked"),
                         (cli_trim, "solve_trim"), (cli_stability, "rotor_floquet"), (cli_fuselage, "fuselage_survey"),
                         (simulation, "solve_periodic"), (simulation, "solve_trim"), (simulation, "march"),
                         (sweeprun, "solve_periodic"), (sweeprun, "solve_trim")):
        patch.setattr(module, name, trap)
    yield
    patch.undo()


def run(args: list) -> tuple[int, str, str]:
    """``main(args)`` in-process: exit status, stdout, stderr."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main([str(a) for a in args])
    return status, out.getvalue(), err.getvalue()


def refused(kind: str, args: list, outputs: Path, names: tuple = ()) -> str:
    """Run one member: status 2, one ``symrotor: error:`` line naming ``names``, nothing else."""
    before = sorted(outputs.iterdir())
    inputs = "".join(f"\n--- {a}:\n{Path(a).read_text(errors='replace')[:3000]}" for a in args
                     if isinstance(a, Path) and a.is_file() and a.suffix in (".toml", ".json"))
    try:
        status, out, err = run([*args, "--json"])
    except ComputationStarted:
        raise AssertionError(f"{kind}: {args} passed validation{inputs}") from None
    lines = err.splitlines()
    where = f"{kind}: {args}: {err!r}{inputs}"
    assert status == 2, where
    assert out == "", where
    assert len(lines) == 1 and lines[0].startswith("symrotor: error: ") and "Traceback" not in err, where
    assert all(n in lines[0] for n in names), where
    assert sorted(outputs.iterdir()) == before, where  # nothing written
    COUNT[kind] = COUNT.get(kind, 0) + 1
    return lines[0]


# -- writing TOML (with nan, inf, booleans, nested and arrays of tables) ------------------

def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)  # the members' strings are ASCII: JSON's escapes are TOML's
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(v)


def _table(prefix: str, table: dict, lines: list) -> None:
    subs = []
    for k, v in table.items():
        if isinstance(v, dict):
            subs.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            subs.append((k, v))
        else:
            lines.append(f"{json.dumps(k)} = {_toml_value(v)}")
    for k, v in subs:
        name = f"{prefix}.{json.dumps(k)}" if prefix else json.dumps(k)
        if isinstance(v, dict):
            lines.append(f"[{name}]")
            _table(name, v, lines)
        else:
            for entry in v:
                lines.append(f"[[{name}]]")
                lines.extend(f"{json.dumps(kk)} = {_toml_value(x)}" for kk, x in entry.items())


def dump_toml(raw: dict) -> str:
    lines: list = []
    _table("", raw, lines)
    return "\n".join(lines) + "\n"


# -- what each declaration refuses ---------------------------------------------------------

def bad_values(spec: Field) -> list:
    """Values ``spec`` must refuse: of every wrong type, non-finite, huge, just outside."""
    wrong = {int: [True, 2.5, "3", [3], {"a": 1}], float: [True, "1.0", [1.0], {"a": 1.0}],
             str: [1, True, ["x"], {"a": "x"}], bool: [1, "true", [True]]}[spec.kind]
    out = list(wrong)
    if spec.kind in (int, float):
        out += [math.nan, math.inf, -math.inf, 1e300, -1e300] if spec.kind is float else [10**9, -10**9]
        step = 1 if spec.kind is int else None
        if spec.low is not None:
            out.append(spec.low if spec.low_open else spec.low - (step or max(abs(spec.low) * 1e-6, 1e-9)))
        if spec.high is not None:
            out.append(spec.high if spec.high_open else spec.high + (step or max(abs(spec.high) * 1e-6, 1e-9)))
    if spec.choices:
        out.append("no-such-choice")
    return out


def test_every_number_of_every_schema_is_bounded():
    # Bounded on both sides, so that no overflow or NaN reaches a solver.
    schemas = {**ROTOR_SCHEMA, **FEATURE_SCHEMA, **case_schema(4), **FUSELAGE_SCHEMA, **STATE_SCHEMA}
    assert rotordata.DISTRIBUTION_STATION_FIELD.high is not None and rotordata.DISTRIBUTION_FACTOR_FIELD.high is not None
    loose = [f"{t}.{k}" for t, specs in schemas.items() for k, s in specs.items()
             if s.kind in (int, float) and (s.low is None or s.high is None)]
    assert not loose, loose


ROTOR_SCHEMA = {"rotor": rotordata.ROTOR_FIELDS, "blade": {**rotordata.BLADE_FIELDS, **rotordata.FREQUENCY_FIELDS},
                "air": rotordata.AIR_FIELDS, "aero": rotordata.AERO_FIELDS, "model": rotordata.MODEL_FIELDS,
                "reference": rotordata.REFERENCE_FIELDS}


#: The blade features' scalar fields (issue 14), fuzzed on a rotor file that has a mass.
FEATURE_SCHEMA = {"blade": rotordata.TAB_FIELDS, "masses.0": rotordata.MASS_FIELDS}


def case_schema(n_blades: int) -> dict:
    return {"flight": cases.FLIGHT_FIELDS, "controls": cases.CONTROL_FIELDS, "inflow": cases.INFLOW_FIELDS,
            "gust": cases.GUST_FIELDS, "solver": cases.solver_fields(n_blades), "trim": cases.TRIM_FIELDS,
            "overrides.0": {**{k: replace(s, required=False) for k, s in rotordata.BLADE_FIELDS.items()},
                            "pitch_offset_deg": replace(rotordata.PITCH_OFFSET_FIELD, required=False)},
            "overrides.0.scale": dict.fromkeys(rotordata.BLADE_FIELDS, rotordata.SCALE_FIELD)}


FUSELAGE_SCHEMA = {"materials.aluminium": fe_model.MATERIAL_FIELDS, "sections.frame": fe_model.SECTION_FIELDS,
                   "truss": fe_truss.SCALARS, "structure": fe_model.STRUCTURE_FIELDS,
                   "masses.0": {"mass": fe_model.MASS, "node": Field(str), "group": Field(str)},
                   "truss.sections": {r: Field(str) for r in fe_truss.ROLES}}

STATE_SCHEMA = {"rotor": state.ROTOR_FIELDS, "flight": cases.FLIGHT_FIELDS, "controls_deg": state.STATE_CONTROLS}


def _at(raw: dict, path: str):
    """The table at a dotted path (integers index arrays of tables), created if absent."""
    node = raw
    for part in path.split("."):
        node = node[int(part)] if part.isdigit() else node.setdefault(part, {})
    return node


def _copy(raw):
    return json.loads(json.dumps(raw))


def value_members(base: dict, schema: dict) -> list[tuple[dict, str]]:
    """``(mutated raw, key the message must name)`` for every field and bad value, every
    required field deleted, an unknown key in every table and every table made a scalar."""
    out = []
    for path, specs in schema.items():
        for key, spec in specs.items():
            for value in bad_values(spec):
                raw = _copy(base)
                _at(raw, path)[key] = value
                out.append((raw, key))
            if spec.required and key in _at(_copy(base), path):
                raw = _copy(base)
                del _at(raw, path)[key]
                out.append((raw, key))
        raw = _copy(base)
        _at(raw, path)["no_such_key"] = 1.0
        out.append((raw, "no_such_key"))
    for top in base:
        if isinstance(base[top], dict):
            raw = _copy(base)
            raw[top] = 5
            out.append((raw, top))
    return out


# -- the input files of the members ----------------------------------------------------------

@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """A directory for the members' inputs, an empty one for their outputs, the base files."""
    d = tmp_path_factory.mktemp("fuzz")
    outputs = d / "outputs"
    outputs.mkdir()
    rotor = rotor_raw(model=SMALL_MODEL)  # the shipped rotor, [reference] left out, small model
    (d / "rotor.toml").write_text(dump_toml(rotor))
    case = {"rotor": str(d / "rotor.toml"), "flight": {"mu": 0.1, "shaft_angle_deg": 3.0},
            "controls": {"theta0_deg": 8.0, "theta1c_deg": 0.5, "theta1s_deg": -2.0}, "inflow": {"model": "momentum"},
            "gust": {"direction": "vertical", "amplitude": 1.0, "onset": 1.0, "length": 112.5},
            "solver": {"harmonics": 12, "tolerance": 1e-10},
            "trim": {"thrust": "CT", "CT": 0.006, "attitude": "zero_flapping", "Mx_Nm": 0.0, "My_Nm": 0.0},
            "overrides": [{"blade": 1, "pitch_offset_deg": 0.1, "chord": 0.27, "scale": {"lift_slope": 1.025}}]}
    (d / "case.toml").write_text(dump_toml(case))
    with open(MODELS / "fuselage_truss.toml", "rb") as fh:
        fuselage = tomllib.load(fh)
    (d / "fuselage.toml").write_text(dump_toml(fuselage))
    (d / "sweep.toml").write_text('case = "case.toml"\n[vary.grid]\nflight.mu = [0.05, 0.1]\n')
    st_case = cases.load_case(d / "case.toml")
    saved = _state(st_case, d / "state.json")
    return SimpleNamespace(dir=d, outputs=outputs, rotor=rotor, case=case, fuselage=fuselage, state=saved,
                           n_blades=st_case.rotor.n_blades)


def _state(case, path: Path) -> dict:
    """A valid saved state of ``case`` (zero coordinates), written to ``path``; its JSON."""
    h, n = case.harmonics, case.rotor.discretisation.n_dof
    blade = SimpleNamespace(psi=collocation_points(h), q=np.zeros((2 * h + 1, n)))
    response = SimpleNamespace(case=case, harmonics=h, blades=[blade] * case.rotor.n_blades)
    state.save_state(path, case.source, case.controls, 0.04, response)
    return json.loads(path.read_text())


def _write(work, name: str, raw: dict) -> Path:
    path = work.dir / name
    path.write_text(dump_toml(raw))
    return path


def test_the_base_files_are_valid(work):
    # The members differ from these in one place only: these pass validation.
    cases.load_case(work.dir / "case.toml")
    fe_model.load_fuselage(work.dir / "fuselage.toml")
    state.load_state(work.dir / "state.json", cases.load_case(work.dir / "case.toml"))


def test_every_bad_value_of_a_rotor_file(work):
    for raw, key in value_members(work.rotor, ROTOR_SCHEMA):
        path = _write(work, "bad_rotor.toml", raw)
        refused("rotor values", ["modes", path, "--plot", work.outputs / "fan.png"], work.outputs, (str(path), key))
    print(f"\nrotor values: {COUNT['rotor values']} members")


def test_every_bad_value_of_a_feature(work):
    base = _copy(work.rotor)
    base["masses"] = [{"station": 1.0, "mass": 0.0, "offset": 0.0}]
    for raw, key in value_members(base, FEATURE_SCHEMA):
        path = _write(work, "bad_rotor.toml", raw)
        refused("feature values", ["modes", path, "--plot", work.outputs / "fan.png"], work.outputs, (str(path), key))
    print(f"\nfeature values: {COUNT['feature values']} members")


def test_every_bad_value_of_a_case_file(work):
    for raw, key in value_members(work.case, case_schema(work.n_blades)):
        path = _write(work, "bad_case.toml", raw)
        refused("case values", ["response", path, "--no-check"], work.outputs, (str(path), key))
    for value in (5, True, str(work.dir / "no_such_rotor.toml"), str(work.dir)):
        path = _write(work, "bad_case.toml", {**work.case, "rotor": value})
        refused("case values", ["response", path, "--no-check"], work.outputs)
    for fix in ("theta0", ["theta9"], [1], ["theta0", "theta0"]):
        raw = _copy(work.case)
        raw["trim"]["fix"] = fix
        refused("case values", ["trim", _write(work, "bad_case.toml", raw)], work.outputs, ("trim.fix",))
    print(f"\ncase values: {COUNT['case values']} members")


LIST_MEMBERS = [[], [math.nan, 1.0], [True, 1.0], ["a", 1.0], [1e300, 1e301], 5, "1.0", [[1.0], [2.0]], [2.0, 1.0]]


def test_every_bad_value_of_a_fuselage_file(work):
    for raw, key in value_members(work.fuselage, FUSELAGE_SCHEMA):
        path = _write(work, "bad_fuselage.toml", raw)
        refused("fuselage values", ["fuselage", path, "--plot", work.outputs / "f.png"], work.outputs, (str(path), key))
    lists = [("truss", k, v) for k in fe_truss.STATION_LISTS for v in LIST_MEMBERS + [[0.0]]]
    lists += [("masses.0", "inertia", v) for v in ([1.0, 2.0], [math.nan, 0, 0], [-1.0, 0, 0], [True, 0, 0], "x", [1e300] * 3)]
    for path, key, value in lists:
        raw = _copy(work.fuselage)
        _at(raw, path)[key] = value
        refused("fuselage values", ["fuselage", _write(work, "bad_fuselage.toml", raw)], work.outputs, (key,))
    for nodes in ([{"name": "x", "xyz": [math.nan, 0, 0]}], [{"name": "x", "xyz": [0, 0]}], [{"name": 1, "xyz": [0, 0, 0]}],
                  [{"name": "x"}], [5], 5, [{"name": "x", "xyz": [0, 0, 1e300]}]):
        refused("fuselage values", ["fuselage", _write(work, "bad_fuselage.toml", {**work.fuselage, "nodes": nodes})],
                work.outputs, ("nodes",))
    for supports in ([{"node": "hub", "dofs": []}], [{"node": "hub", "dofs": [1]}], [{"node": "nowhere"}], [1], {"a": 1}):
        refused("fuselage values", ["fuselage", _write(work, "bad_fuselage.toml", {**work.fuselage, "supports": supports})],
                work.outputs, ("supports",))
    for points in (5, ["hub"], {"p": 1}, {"p": "nowhere"}):
        refused("fuselage values", ["fuselage", _write(work, "bad_fuselage.toml", {**work.fuselage, "points": points})],
                work.outputs, ("points",))
    print(f"\nfuselage values: {COUNT['fuselage values']} members")


def state_members(base: dict) -> list[tuple[str, object]]:
    """Bad saved states: every field of the wrong type, out of range or not fitting the case."""
    out = []
    for path, specs in STATE_SCHEMA.items():
        for key, spec in specs.items():
            for value in bad_values(spec) + [None]:
                raw = _copy(base)
                raw[path][key] = value
                out.append((f"{path}.{key} = {value!r}", raw))
    edits = {"format": ["symrotor-periodic-state-1", None, 2], "case": [None, 5], "inflow": [0.5, -0.3, None, True, "0.04"],
             "harmonics": [0, 8, 41, 10, 12.0, "12", None, True], "rotor": [None, [], 5], "flight": [None, []],
             "controls_deg": [None, [10.8, 0, 0]], "blades": [None, [], 5, base["blades"][:3], base["blades"] * 2],
             "rotor.fingerprint": ["0" * 16], "rotor.n_dof": [7], "flight.mu": [0.2], "controls_deg.theta0": [65.0, -11.0]}
    blade = base["blades"][0]
    edits.update({"blades.0": [5, None, {**blade, "blade": 2}, {k: v for k, v in blade.items() if k != "q"}],
                  "blades.0.psi_rad": [blade["psi_rad"][:-1], [math.nan] * len(blade["psi_rad"]),
                                       list(reversed(blade["psi_rad"])), None],
                  "blades.0.q": [blade["q"][:-1], None, 5, [row[:-1] for row in blade["q"]],
                                 [[math.nan] * len(blade["q"][0])] * len(blade["q"]),
                                 [[1e300] * len(blade["q"][0])] * len(blade["q"]),
                                 [[True] * len(blade["q"][0])] * len(blade["q"]), [[None] * len(blade["q"][0])] * len(blade["q"])]})
    for dotted, values in edits.items():
        *parents, key = dotted.split(".")
        for value in values:
            raw = _copy(base)
            node = _at(raw, ".".join(parents)) if parents else raw
            node[int(key) if key.isdigit() else key] = value
            out.append((f"{dotted} = {value!r}", raw))
    for key in base:
        raw = _copy(base)
        del raw[key]
        out.append((f"{key} deleted", raw))
    out += [("a list", [base]), ("a number", 5), ("null", None), ("an extra key", {**base, "extra": 1})]
    return out


def test_every_bad_saved_state(work):
    case = work.dir / "case.toml"
    for what, raw in state_members(work.state):
        path = work.dir / "bad_state.json"
        path.write_text(json.dumps(raw))
        refused("states", ["response", case, "--state", path, "--no-check"], work.outputs, (str(path),))
    print(f"\nstates: {COUNT['states']} members")


# -- Nastran decks (read by the library: symrotor.fe.nastran.import_bdf) -------------------

DECK = [["GRID", 1, "", "0.", "0.", "0."], ["GRID", 2, "", "1.", "0.", "0."], ["MAT1", 1, "7.e10", "2.7e10", "", "2700."],
        ["PBAR", 1, 1, "1.e-4", "1.e-8", "1.e-8", "2.e-8"], ["CBAR", 1, 1, 1, 2, "0.", "0.", "1."],
        ["CONM2", 5, 2, "", "3.0"], ["SPC1", 1, "123456", 1]]
NUMBER = ["nan", "abc", "1e300", "-1e300"]
REFERENCE = ["99", "abc", "1.5"]
#: What each field of :data:`DECK` must refuse, by (card index, field index).
DECK_BAD = {(0, 1): REFERENCE, (0, 2): ["99", "abc"], **{(k, j): NUMBER for k in (0, 1) for j in (3, 4, 5)},
            (2, 1): REFERENCE, (2, 2): NUMBER + ["0.", "-1."], (2, 3): NUMBER + ["0.", "-1."], (2, 4): ["nan", "abc"],
            (2, 5): NUMBER + ["-1."], (3, 1): REFERENCE, (3, 2): REFERENCE,
            **{(3, j): NUMBER + ["0.", "-1."] for j in (3, 4, 5, 6)}, (4, 1): ["abc", "1.5"], (4, 2): REFERENCE,
            (4, 3): REFERENCE + ["2"], (4, 4): REFERENCE + ["1"], (4, 5): NUMBER, (4, 6): NUMBER, (4, 7): NUMBER + ["0."],
            (5, 1): ["abc"], (5, 2): REFERENCE, (5, 3): ["99", "abc"], (5, 4): NUMBER + ["-1."],
            (6, 1): ["abc"], (6, 2): ["7", "abc"], (6, 3): REFERENCE}
#: Cards added to the deck that it must refuse: of kinds not read, a coordinate system,
#: pin flags, offsets, an orientation along the bar, products of inertia.
DECK_EXTRA = ["CROD,9,1,1,2", "SPC,2,1,123", "PROD,2,1,1.e-4", "RBE2,9,1,123456,2", "CELAS2,9,1.e6,1,3",
              "MAT8,2,1.e10,1.e10,0.3", "GRID,3,,0.,0.,0.,7",
              "CBAR,8,1,1,2,0.,0.,1.,\n,1", "CBAR,8,1,1,2,0.,0.,1.,\n,,,0.1", "CBAR,8,1,1,2,1.,0.,0.",
              "CONM2,6,1,,1.,0.1", "CONM2,6,1,,1.,,,,\n,,1.,0.5"]


def _deck(cards: list, extra: str = "") -> str:
    """Free-field bulk data of ``cards`` (lists of fields) and ``extra`` lines."""
    lines = "".join(",".join(map(str, c)) + "\n" for c in cards) + (extra + "\n" if extra else "")
    return "SOL 103\nCEND\nBEGIN BULK\n" + lines + "ENDDATA\n"


def deck_members() -> list[tuple[str, str]]:
    """``(what, deck text)``: :data:`DECK` with one field made bad, or one bad card added."""
    out = []
    for (k, j), values in DECK_BAD.items():
        for value in values:
            cards = [list(c) for c in DECK]
            cards[k][j] = value
            out.append((f"{DECK[k][0]} field {j} = {value!r}", _deck(cards)))
    out += [(f"{c!r} added", _deck(DECK, c)) for c in DECK_EXTRA]
    return out + [("no bulk data", "SOL 103\nCEND\n"), ("text", "hello\nworld\n")]


def test_every_bad_nastran_deck_is_one_line_naming_the_file(work, capfd):
    pytest.importorskip("pyNastran", reason="pyNastran is the optional extra symrotor[nastran]")
    from symrotor.errors import InputError
    from symrotor.fe.nastran import import_bdf

    path = work.dir / "deck.bdf"
    path.write_text(_deck(DECK))
    assert import_bdf(path).n_dof == 12  # the base deck is valid
    for what, text in deck_members():
        path.write_text(text)
        with pytest.raises(InputError) as info, warnings.catch_warnings():
            warnings.simplefilter("error")  # pyNastran's warnings are kept quiet too
            import_bdf(path)
        line = str(info.value)
        assert line.startswith(f"{path}: ") and "\n" not in line and "Traceback" not in line, (what, line)
        assert capfd.readouterr() == ("", ""), what  # pyNastran's own printing and logging kept quiet
        COUNT["nastran decks"] = COUNT.get("nastran decks", 0) + 1
    print(f"\nnastran decks: {COUNT['nastran decks']} members")


# -- broken files --------------------------------------------------------------------------

BROKEN = {"not UTF-8": b"\xff\xfe\x00rotor", "empty": b"", "blank": b"  \n\t\n", "not TOML": b"[rotor\nradius = ",
          "binary": bytes(range(256))}


def _broken_path(work, kind: str, name: str) -> Path:
    """An input path broken as ``kind`` (a file, a directory, a FIFO or an unreadable file)."""
    path = work.dir / "broken" / name
    path.parent.mkdir(exist_ok=True)
    if path.is_dir():
        path.rmdir()
    elif os.path.lexists(path):
        path.unlink()
    if kind == "directory":
        path.mkdir()
    elif kind == "FIFO":
        os.mkfifo(path)
    elif kind == "unreadable":
        path.write_text("x = 1\n")
        path.chmod(0)
    elif kind == "missing":
        pass
    else:
        path.write_bytes(BROKEN[kind])
    return path


def _broken_kinds() -> list[str]:
    kinds = [*BROKEN, "directory", "FIFO", "missing"]
    return kinds + ([] if os.geteuid() == 0 else ["unreadable"])  # root reads any file


def test_every_input_file_broken(work):
    case = work.dir / "case.toml"
    for kind in _broken_kinds():
        for name, args in (("rotor.toml", lambda p: ["modes", p]), ("case.toml", lambda p: ["response", p]),
                           ("fuselage.toml", lambda p: ["fuselage", p]),
                           ("state.json", lambda p: ["response", case, "--state", p]),
                           ("referenced_rotor.toml", None)):
            path = _broken_path(work, kind, name)
            if args is None:  # the rotor file a case names
                args = lambda p: ["response", _write(work, "case_on_broken_rotor.toml", {**work.case, "rotor": str(p)})]
            refused("broken files", args(path), work.outputs, (str(path),))
    print(f"\nbroken files: {COUNT['broken files']} members")


@FUZZ
@given(content=st.binary(max_size=300), name=st.sampled_from(["rotor.toml", "case.toml", "fuselage.toml", "state.json"]))
def test_random_bytes_as_any_input_file(work, content, name):
    path = work.dir / "random" / name
    path.parent.mkdir(exist_ok=True)
    path.write_bytes(content)
    command = {"rotor.toml": ["modes", path], "case.toml": ["response", path], "fuselage.toml": ["fuselage", path],
               "state.json": ["response", work.dir / "case.toml", "--state", path]}[name]
    refused("random files", command, work.outputs, (str(path),))


@FUZZ
@given(data=st.data())
def test_random_bad_numbers_in_any_field(work, data):
    schema = {**{f"rotor:{k}": v for k, v in ROTOR_SCHEMA.items()},
              **{f"case:{k}": v for k, v in case_schema(work.n_blades).items()}}
    path = data.draw(st.sampled_from(sorted(p for p, specs in schema.items()
                                            if any(f.kind in (int, float) for f in specs.values()))))
    key = data.draw(st.sampled_from(sorted(k for k, s in schema[path].items() if s.kind in (int, float))))
    spec = schema[path][key]
    value = data.draw(_outside(spec))
    kind, table = path.split(":")
    raw = _copy(work.rotor if kind == "rotor" else work.case)
    _at(raw, table)[key] = value
    file = _write(work, f"random_{kind}.toml", raw)
    args = ["modes", file] if kind == "rotor" else ["response", file, "--no-check"]
    refused("random field values", args, work.outputs, (str(file), key))


def _outside(spec: Field):
    """Numbers (and non-numbers) that ``spec`` refuses."""
    wrong = st.one_of(st.booleans(), st.text(alphabet="abz 0.", max_size=5), st.lists(st.floats(allow_nan=False), max_size=2))
    if spec.kind is int:
        return st.one_of(wrong, st.integers(max_value=int(spec.low) - 1), st.integers(min_value=int(spec.high) + 1),
                         st.floats(allow_nan=True).filter(lambda v: not float(v).is_integer()))
    below = st.floats(max_value=spec.low, exclude_max=not spec.low_open, allow_nan=False)
    above = st.floats(min_value=spec.high, exclude_min=not spec.high_open, allow_nan=False)
    return st.one_of(wrong, below, above, st.just(math.nan))


# -- arguments ---------------------------------------------------------------------------------

def numeric_options() -> list[tuple[str, str, object]]:
    """``(command, option, parse)`` of every option declared with :func:`symrotor.cli.harness.option`
    (``parse.spec`` its declaration)."""
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    return [(name, a.option_strings[-1], a.type) for name, p in sub.choices.items() for a in p._actions
            if hasattr(a.type, "spec")]


def _command_args(work, command: str) -> list:
    """A valid command line of ``command`` (its outputs in the outputs directory)."""
    case, out = work.dir / "case.toml", work.outputs
    return {"modes": ["modes", work.dir / "rotor.toml"], "response": ["response", case], "trim": ["trim", case],
            "stability": ["stability", case], "fuselage": ["fuselage", work.dir / "fuselage.toml"],
            "simulate": ["simulate", case, "--out", out / "march"],
            "vibration": ["vibration", case, "--fuselage", work.dir / "fuselage.toml"],
            "paper": ["paper", "--out", out / "paper"],
            "sweep": ["sweep", work.dir / "sweep.toml", "--out", out / "sweep"],
            "optimize": ["optimize", case, "--fuselage", work.dir / "fuselage.toml", "--out", out / "design"],
            "balance": ["balance", case, "--fuselage", work.dir / "fuselage.toml", "--out", out / "balance"]}[command]


def _bad_texts(spec: Field) -> list[str]:
    texts = ["nan", "inf", "-inf", "NaN", "abc", "", " ", "1e400", "True", "1,5", "0x10"]
    texts += [repr(v) for v in bad_values(spec) if isinstance(v, (int, float)) and not isinstance(v, bool)]
    return texts + (["2.5", "1e3"] if spec.kind is int else [])


def test_every_numeric_option_refuses_nan_infinity_and_what_does_not_parse(work):
    options = numeric_options()
    assert {o for _, o, _ in options} >= {"--revs", "--duration", "--dpsi-deg", "--step-deg", "--gust-clock",
                                          "--harmonics", "--steps", "--modes", "--damping", "--collective-deg",
                                          "--omega", "--blade", "--time-limit"}
    for command, opt, parse in options:
        for text in _bad_texts(parse.spec):
            line = refused("arguments", [*_command_args(work, command), f"{opt}={text}"], work.outputs, (opt,))
            assert "must be" in line
    print(f"\narguments: {COUNT['arguments']} members over {len(options)} numeric options")


def test_file_dependent_ranges_and_other_bad_arguments(work):
    rotor, case, fus = work.dir / "rotor.toml", work.dir / "case.toml", work.dir / "fuselage.toml"
    out = work.outputs / "march"
    held = _write(work, "held_fuselage.toml", {**work.fuselage, "supports": [{"node": "hub"}]})
    members = [
        (["modes", rotor, "--blade", 5], "--blade"), (["modes", rotor, "--omega", 1000], "--omega"),
        (["response", case, "--harmonics", 2 * work.n_blades], "--harmonics"),
        (["fuselage", fus, "--modes", 10**5], "--modes"), (["fuselage", fus, "--modes", 415], "--modes"),
        (["fuselage", held, "--modes", 409], "--modes"),  # 414 DOFs, 6 held by the support
        (["simulate", case, "--out", out, "--revs", 0.002], "--revs"),  # less than one output step
        (["simulate", case, "--out", out, "--duration", 1e-4, "--dpsi-deg", 1], "--duration"),
        (["fuselage", fus, "--frf", "port:q,hub:z"], "--frf"),
        (["fuselage", fus, "--frf", "nowhere:z,hub:z"], "--frf"), (["fuselage", fus, "--frf", "port"], "--frf"),
        (["simulate", case, "--out", out, "--scheme", "euler"], "--scheme"),
        (["simulate", case, "--out", out, "--start", "moon"], "--start"),
        (["simulate", case, "--out", out, "--inflow", "quasi-static"], "--inflow"),
        (["simulate", case, "--out", out, "--scheme", "radau", "--inflow", "quasi_static"], "--scheme"),
        (["simulate", case, "--out", out, "--revs", 1, "--duration", 1], "--duration"),
        (["simulate", case], "--out"), (["simulate", case, "--out"], "--out"), (["modes"], "rotor"),
        (["modes", rotor, "--frobnicate"], "--frobnicate"), (["frobnicate"], "frobnicate"), ([], "command"),
        (["trim", rotor], "trim"),  # a rotor file where a case with [trim] is expected
    ]
    for args, name in members:
        refused("arguments", args, work.outputs, (name,))


def test_the_ends_of_the_file_dependent_ranges_pass(work):
    # The members above are refused for the value named, not for something else: the
    # values at the end of each range reach the (trapped) solver.
    rotor, case, fus = work.dir / "rotor.toml", work.dir / "case.toml", work.dir / "fuselage.toml"
    held = _write(work, "held_fuselage.toml", {**work.fuselage, "supports": [{"node": "hub"}]})
    for args in (["modes", rotor, "--blade", work.n_blades], ["response", case, "--harmonics", 2 * work.n_blades + 1],
                 ["fuselage", fus, "--modes", 414], ["fuselage", held, "--modes", 408],
                 ["simulate", case, "--out", work.outputs / "march", "--revs", 0.006]):
        with pytest.raises(ComputationStarted):
            run([*args, "--json"])


@FUZZ
@given(data=st.data())
def test_random_text_for_any_numeric_option(work, data):
    command, opt, parse = data.draw(st.sampled_from(numeric_options()))
    text = data.draw(st.one_of(st.text(max_size=8), st.floats().map(repr), st.integers().map(str)))
    try:
        parse(text)
        valid = True
    except Exception:
        valid = False
    assume(not valid and "\0" not in text)
    refused("random arguments", [*_command_args(work, command), f"{opt}={text}"], work.outputs, (opt,))


# -- outputs -----------------------------------------------------------------------------------

def _output_fixtures(work) -> dict[str, Path]:
    """A file, a FIFO, a directory holding a file and (not as root, who may write anywhere)
    a directory without write permission."""
    d = work.dir / "outpaths"
    d.mkdir(exist_ok=True)
    out = {"dir": d, "file": d / "a_file.json", "fifo": d / "fifo.png", "full": d / "full_dir"}
    out["file"].write_text("{}")
    if not out["fifo"].exists():
        os.mkfifo(out["fifo"])
    out["full"].mkdir(exist_ok=True)
    (out["full"] / "precious.txt").write_text("keep me")
    if os.geteuid() != 0:
        out["locked"] = d / "locked"
        out["locked"].mkdir(exist_ok=True)
        out["locked"].chmod(0o500)
    return out


def _bad_outputs(f: dict, kind: str, suffix: str) -> list[Path]:
    """Paths an output of ``kind`` (``"file"`` with ``suffix``, or ``"directory"``) cannot be."""
    name = f"x{suffix}" if kind == "file" else "x"
    paths = [f["file"] / name, f["file"] / "a" / "b" / name, f["fifo"], Path("")]
    paths += [Path("/proc") / name] if Path("/proc/self").is_dir() else []  # no file can be made there, not even by root
    paths += [f["locked"] / name] if "locked" in f else []
    return paths + ([f["dir"], f["dir"] / "x.txt"] if kind == "file" else [f["file"], f["full"]])


def test_every_output_option_refuses_a_path_it_cannot_write_before_any_work(work):
    rotor, case, fus = work.dir / "rotor.toml", work.dir / "case.toml", work.dir / "fuselage.toml"
    options = [(["modes", rotor], "--plot", "file", ".png"), (["fuselage", fus], "--plot", "file", ".png"),
               (["fuselage", fus], "--export-bdf", "file", ".bdf"), (["trim", case], "--save", "file", ".json"),
               (["simulate", case], "--out", "directory", ""), (["sweep", work.dir / "sweep.toml"], "--out", "directory", ""),
               (["optimize", case, "--fuselage", fus], "--out", "directory", ""),
               (["balance", case, "--fuselage", fus], "--out", "directory", "")]
    declared = {(m.NAME, "--" + dest.replace("_", "-"))
                for m in (cli_modes, cli_trim, cli_fuselage, cli_simulate, cli_sweep, cli_optimize, cli_balance)
                for dest in m.OUTPUTS}
    assert declared == {(args[0], opt) for args, opt, _, _ in options}  # every output option of every command
    fixtures = _output_fixtures(work)
    for args, opt, kind, suffix in options:
        for path in _bad_outputs(fixtures, kind, suffix):
            refused("outputs", [*args, opt, path], fixtures["dir"], (opt,))
    assert (fixtures["full"] / "precious.txt").read_text() == "keep me"
    print(f"\noutputs: {COUNT['outputs']} members")


def test_a_gust_in_hover_is_refused_by_the_march(work):
    raw = _copy(work.case)
    raw["flight"]["mu"] = 0.0
    path = _write(work, "hover_gust.toml", raw)
    line = refused("ill-posed cases", ["simulate", path, "--out", work.outputs / "m"], work.outputs, ("gust",))
    assert "never reaches a hovering rotor" in line


def test_zz_fuzz_count():
    """The number of generated members run by this module (with ``pytest -s``)."""
    total = sum(COUNT.values())
    print(f"\nfuzz members: {total} ({', '.join(f'{k} {v}' for k, v in sorted(COUNT.items()))})")
    assert total > 1000
