"""Sweep files: a base case, the parameters to vary and what each case runs.

A sweep file is TOML (keys in ``docs/cli.md``)::

    case = "cases/rotor4_mu005.toml"     # the base case, relative to this file
    run = "response"                      # or "trim" (the case's [trim] targets), or "gust"
    [march]                               # run = "gust": lead_s, tail_s, dpsi_deg
    seed = 1                              # with [vary.random]
    samples = 100                         # random draws per grid and zip point
    [vibration]                           # optional: seat acceleration at these points
    points = ["port", "starboard"]
    [vary.grid]                           # every combination
    flight.mu = [0.05, 0.15]
    controls.theta0_deg = { from = 8.0, to = 12.0, count = 3 }
    [vary.zip]                            # lists of one length, taken together
    [vary.random]                         # independent draws
    blades.1.scale.lift_slope = { distribution = "normal", mean = 1.0, std = 0.01 }

A parameter is named as in the files: ``flight.*``, ``controls.*``, ``inflow.*``,
``gust.*``, ``solver.*`` and ``trim.*`` of the case; ``rotor.*``, ``blade.*``, ``air.*`` and
``model.*`` of the rotor file; ``blades.K.*`` for blade K's override (a blade field, a
non-rotating frequency, ``pitch_offset_deg`` or ``scale.FIELD``), merged into the override
of blade K if the rotor or case file has one; with ``[vibration]``, ``fuselage.PATH`` for a
number of the fuselage file (``fuselage.sections.boom.wall``), applied to the airframe only.
Values are checked against the ranges the files accept. The cases are the product of the grid's points, the zip's points and the
random samples; sample ``s`` draws the same values at every grid point (common random
numbers), and each parameter's draws depend only on the seed and its name.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import zlib
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy import stats

from .cases import CONTROL_FIELDS, FLIGHT_FIELDS, GUST_FIELDS, INFLOW_FIELDS, TRIM_FIELDS, load_case, solver_fields
from .errors import InputError
from .io import sha256_file
from .rotordata import (AIR_FIELDS, BLADE_FIELDS, FREQUENCY_FIELDS, MODEL_FIELDS, PITCH_OFFSET_FIELD, ROTOR_FIELDS,
                        SCALE_FIELD)
from .validation import Field, check_table, check_value, describe, load_toml

__all__ = ["CasePlan", "Sweep", "case_inputs", "fuselage_inputs", "fuselage_values", "load_sweep", "parameter_spec"]

RUNS = ("response", "trim", "gust")
#: The ``[march]`` table of ``run = "gust"``: where the march starts before the gust, how
#: long it goes on after it, its output spacing.
MARCH_FIELDS = {
    "lead_s": Field(float, "s", 0.2, 100.0, required=False, default=1.0),
    "tail_s": Field(float, "s", 0.0, 100.0, required=False, default=2.0),
    "dpsi_deg": Field(float, "deg", 0.5, 10.0, required=False, default=2.0),
}
TOP_LEVEL_FIELDS = {
    "case": Field(str),
    "run": Field(str, "", choices=RUNS, required=False, default="response"),
    "seed": Field(int, "", 0, 2**63 - 1, required=False),
    "samples": Field(int, "", 1, 10**7, required=False),
}
VIBRATION_FIELDS = {"fuselage": Field(str, required=False), "damping": Field(float, "", 0.0, 1.0, high_open=True,
                                                                             required=False)}
SECTIONS = ("grid", "zip", "random")
DISTRIBUTIONS = {"normal": ("mean", "std"), "uniform": ("low", "high"), "truncnorm": ("mean", "std", "low", "high")}
RANGE_KEYS = ("from", "to", "count")
#: Most cases one sweep file may define.
MAX_CASES = 10**7
#: The case file's tables and the rotor file's tables a parameter may address.
CASE_TABLES = {"flight": FLIGHT_FIELDS, "controls": CONTROL_FIELDS, "inflow": INFLOW_FIELDS, "gust": GUST_FIELDS,
               "trim": TRIM_FIELDS}
ROTOR_TABLES = {"rotor": {k: v for k, v in ROTOR_FIELDS.items() if k != "n_blades"},
                "blade": {**BLADE_FIELDS, **FREQUENCY_FIELDS}, "air": AIR_FIELDS, "model": MODEL_FIELDS}
BLADE_OVERRIDE_FIELDS = {**BLADE_FIELDS, **FREQUENCY_FIELDS, "pitch_offset_deg": PITCH_OFFSET_FIELD}


@dataclass(frozen=True)
class CasePlan:
    """One case of a sweep.

    Attributes
    ----------
    index : int
        Position in the sweep (the row of the table).
    values : dict
        Parameter name to value.
    key : str
        Hash of the resolved inputs (case, rotor, fuselage and task): the case file's name.
    """

    index: int
    values: dict
    key: str


@dataclass(frozen=True)
class Sweep:
    """A validated sweep file.

    Attributes
    ----------
    source : str
        The sweep file.
    case_path : str
        The base case file.
    run : str
        ``"response"``, ``"trim"`` or ``"gust"``.
    march : dict or None
        The ``[march]`` options of a gust march (:data:`MARCH_FIELDS`).
    vibration : dict or None
        ``{"points": tuple, "fuselage": str or None, "damping": float or None}``.
    parameters : list of str
        The names varied, in the order of the table's columns.
    cases : list of CasePlan
    base : tuple of dict
        The parsed base case and rotor files.
    """

    source: str
    case_path: str
    run: str
    vibration: dict | None
    parameters: list
    cases: list
    base: tuple = ({}, {})
    march: dict | None = None

    def task(self) -> dict:
        """What every case runs (part of each case's hash)."""
        return {"run": self.run, "vibration": self.vibration, **({"march": self.march} if self.march else {})}

    def inputs(self, plan: CasePlan) -> tuple[dict, dict]:
        """The case and rotor files' tables of ``plan`` (:func:`case_inputs`)."""
        return case_inputs(*self.base, plan.values)


def parameter_spec(source: str, name: str, n_blades: int) -> Field:
    """The declaration of the field a parameter name addresses.

    Raises
    ------
    InputError
        Naming ``source`` and the parameter, for a name no file has.
    """
    parts = name.split(".")
    tables = {**CASE_TABLES, "solver": solver_fields(n_blades), **ROTOR_TABLES}
    if len(parts) == 2 and parts[0] in tables and parts[1] in tables[parts[0]]:
        return tables[parts[0]][parts[1]]
    if len(parts) in (3, 4) and parts[0] == "blades":
        if not parts[1].isdigit() or not 1 <= int(parts[1]) <= n_blades:
            raise InputError(source, name, f"unknown blade '{parts[1]}': blades are 1..{n_blades}")
        if len(parts) == 3 and parts[2] in BLADE_OVERRIDE_FIELDS:
            return BLADE_OVERRIDE_FIELDS[parts[2]]
        if len(parts) == 4 and parts[2] == "scale" and parts[3] in BLADE_FIELDS:
            return SCALE_FIELD
    raise InputError(source, name, "unknown field; give TABLE.KEY of the case (" + ", ".join([*CASE_TABLES, "solver"])
                     + ") or rotor file (" + ", ".join(ROTOR_TABLES) + "), or blades.K.KEY / blades.K.scale.KEY")


def _flatten(source: str, prefix: str, table: dict) -> dict:
    """Dotted names to values: a list, or a table of a range or a distribution, is a leaf."""
    out = {}
    for key, value in table.items():
        name = f"{prefix}.{key}" if prefix else key
        if isinstance(value, dict) and not ({"distribution", *RANGE_KEYS} & set(value)):
            out.update(_flatten(source, name, value))
        else:
            out[name] = value
    return out


def _range_values(source: str, where: str, value: dict, spec: Field) -> list:
    """The points of a ``{from, to, count}`` range (evenly spaced, ends included)."""
    check_table(source, where, value, {"from": Field(float), "to": Field(float), "count": Field(int, "", 1, 10**6)})
    if spec.kind is not float:
        raise InputError(source, where, f"a range needs a number field ({describe(spec)}); give a list")
    return [float(v) for v in np.linspace(value["from"], value["to"], value["count"])]


def _listed(source: str, where: str, value, spec: Field) -> list:
    """The checked values of a grid or zip parameter (a list, or a range of floats)."""
    if isinstance(value, dict):
        values = _range_values(source, where, value, spec)
    elif isinstance(value, list):
        values = value
    else:
        raise InputError(source, where, "must be a list of values or { from, to, count }")
    if not values:
        raise InputError(source, where, "empty range: give at least one value")
    return [check_value(source, f"{where}[{k}]", v, spec) for k, v in enumerate(values)]


def _distribution(source: str, where: str, value, spec: Field) -> dict:
    """A checked random distribution: its keys, a positive std, bounds within the field's range."""
    if not isinstance(value, dict) or value.get("distribution") not in DISTRIBUTIONS:
        raise InputError(source, where, "bad distribution: must be { distribution = "
                         + " | ".join(f'"{d}"' for d in DISTRIBUTIONS) + ", ... }")
    if spec.kind is not float:
        raise InputError(source, where, f"bad distribution: random draws need a number field, not {describe(spec)}")
    keys = DISTRIBUTIONS[value["distribution"]]
    dist = check_table(source, where, value, dict.fromkeys(keys, Field(float)), extra_ok=("distribution",))
    if "std" in dist and not dist["std"] > 0:
        raise InputError(source, f"{where}.std", f"bad distribution: must be > 0 (got {dist['std']:g})")
    if "low" in dist:
        if not dist["low"] < dist["high"]:
            raise InputError(source, f"{where}.high", f"bad distribution: must be > low = {dist['low']:g}")
        for bound in ("low", "high"):
            check_value(source, f"{where}.{bound}", dist[bound], spec)
    if "mean" in dist:
        check_value(source, f"{where}.mean", dist["mean"], spec)
    return {"distribution": value["distribution"], **dist}


def _draws(dist: dict, seed: int, name: str, samples: int) -> list[float]:
    """``samples`` draws of ``dist``, from a generator seeded by the seed and the parameter's name."""
    rng = np.random.default_rng([seed, zlib.crc32(name.encode())])
    kind = dist["distribution"]
    if kind == "uniform":
        x = rng.uniform(dist["low"], dist["high"], samples)
    elif kind == "normal":
        x = rng.normal(dist["mean"], dist["std"], samples)
    else:
        a, b = ((dist[k] - dist["mean"]) / dist["std"] for k in ("low", "high"))
        x = stats.truncnorm.rvs(a, b, loc=dist["mean"], scale=dist["std"], size=samples, random_state=rng)
    return [float(v) for v in x]


def _axes(source: str, top: dict, vary: dict, n_blades: int) -> tuple[list, list]:
    """The parameter names and the list of value tuples of the grid, zip and random axes."""
    names, axes, seen = [], [], set()
    for section in SECTIONS:
        table = vary.get(section, {})
        if not isinstance(table, dict):
            raise InputError(source, f"vary.{section}", "must be a table")
        flat = _flatten(source, "", table)
        for name in flat:
            if name in seen:
                raise InputError(source, f"vary.{section}.{name}", "varied twice (in two sections)")
            seen.add(name)
        specs = {n: _spec(source, section, n, n_blades) for n in flat}
        if section == "grid":
            lists = [_listed(source, f"vary.grid.{n}", v, specs[n]) for n, v in flat.items()]
            axes.append(list(itertools.product(*lists)))
        elif section == "zip":
            axes.append(_zipped(source, flat, specs))
        else:
            axes.append(_random(source, top, flat, specs))
        names += list(flat)
    return names, axes


#: The prefix of a parameter of the fuselage file (``fuselage.TABLE.KEY``, any depth).
FUSELAGE = "fuselage"


def _spec(source: str, section: str, name: str, n_blades: int) -> Field:
    """:func:`parameter_spec`, the message naming the parameter as written in the sweep file.
    A fuselage parameter is any number here; :func:`_check_fuselage` checks it against the file."""
    if name.split(".")[0] == FUSELAGE:
        return Field(float)
    try:
        return parameter_spec(source, name, n_blades)
    except InputError as exc:
        raise InputError(source, f"vary.{section}.{name}", exc.problem) from None


def _zipped(source: str, flat: dict, specs: dict) -> list[tuple]:
    """The points of the zip: the lists taken together (all of one length)."""
    lists = [_listed(source, f"vary.zip.{n}", v, specs[n]) for n, v in flat.items()]
    if len({len(v) for v in lists}) > 1:
        lengths = ", ".join(f"{n} {len(v)}" for n, v in zip(flat, lists))
        raise InputError(source, "vary.zip", f"lists of different lengths ({lengths}); they are taken together")
    return list(zip(*lists)) if lists else [()]


def _random(source: str, top: dict, flat: dict, specs: dict) -> list[tuple]:
    """The random samples: ``samples`` draws of every parameter (seeded)."""
    if not flat:
        return [()]
    for key in ("seed", "samples"):
        if key not in top:
            raise InputError(source, key, f"missing: [vary.random] needs {key} ({describe(TOP_LEVEL_FIELDS[key])})")
    dists = {n: _distribution(source, f"vary.random.{n}", v, specs[n]) for n, v in flat.items()}
    columns = [_draws(d, top["seed"], n, top["samples"]) for n, d in dists.items()]
    return list(zip(*columns))


def _blade_override(case_raw: dict, rotor_raw: dict, blade: int) -> dict:
    """The override table of ``blade`` (the rotor file's, else the case's; a new one in the case)."""
    for raw in (rotor_raw, case_raw):
        for table in raw.get("overrides", []):
            if isinstance(table, dict) and table.get("blade") == blade:
                return table
    table = {"blade": blade}
    case_raw.setdefault("overrides", []).append(table)
    return table


def apply_value(case_raw: dict, rotor_raw: dict, name: str, value) -> None:
    """Set parameter ``name`` to ``value`` in the parsed case and rotor files (in place)."""
    parts = name.split(".")
    if parts[0] == "blades":
        table = _blade_override(case_raw, rotor_raw, int(parts[1]))
        if parts[2] == "scale":
            table = table.setdefault("scale", {})
        table[parts[-1]] = value
    elif parts[0] in ROTOR_TABLES:
        rotor_raw.setdefault(parts[0], {})[parts[1]] = value
    else:
        case_raw.setdefault(parts[0], {})[parts[1]] = value


def case_inputs(case_raw: dict, rotor_raw: dict, values: dict) -> tuple[dict, dict]:
    """Copies of the parsed case and rotor files with the parameters' values applied (those
    of the fuselage file apart: :func:`fuselage_inputs`)."""
    case_raw, rotor_raw = copy.deepcopy(case_raw), copy.deepcopy(rotor_raw)
    for name, value in values.items():
        if name.split(".")[0] != FUSELAGE:
            apply_value(case_raw, rotor_raw, name, value)
    return case_raw, rotor_raw


def fuselage_values(values: dict) -> dict:
    """The parameters of the fuselage file among ``values``, without the ``fuselage.`` prefix."""
    return {name.split(".", 1)[1]: v for name, v in values.items() if name.split(".")[0] == FUSELAGE}


def fuselage_inputs(fuselage_raw: dict, values: dict) -> dict:
    """A copy of the parsed fuselage file with ``values`` (:func:`fuselage_values`) set."""
    raw = copy.deepcopy(fuselage_raw)
    for name, value in values.items():
        *tables, key = name.split(".")
        table = raw
        for t in tables:
            table = table.setdefault(t, {})
        table[key] = value
    return raw


def input_key(case_raw: dict, rotor_raw: dict, extra: dict) -> str:
    """Hash of a case's resolved inputs (canonical JSON), 24 hexadecimal digits."""
    text = json.dumps({"case": case_raw, "rotor": rotor_raw, **extra}, sort_keys=True, allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def _file_digest(path: str | None) -> str | None:
    """SHA-256 of a file's bytes (None for no file or one that cannot be read)."""
    try:
        return sha256_file(Path(path)) if path else None
    except OSError:
        return None


def _vibration(source: str, sweep_dir: Path, raw) -> dict:
    """The checked ``[vibration]`` table: points, fuselage (resolved) and damping."""
    from .cabin_vibration import DEFAULT_POINTS
    points = raw.get("points", list(DEFAULT_POINTS)) if isinstance(raw, dict) else None
    table = check_table(source, "vibration", {k: v for k, v in raw.items() if k != "points"} if points is not None
                        else raw, VIBRATION_FIELDS)
    if not isinstance(points, list) or not points or not all(isinstance(p, str) and p for p in points):
        raise InputError(source, "vibration.points", "must be a list of point names (at least one)")
    fuselage = str(sweep_dir / table["fuselage"]) if "fuselage" in table else None
    return {"points": list(points), "fuselage": fuselage, "damping": table.get("damping")}


def _march(source: str, run: str, raw: dict, base) -> dict | None:
    """The checked ``[march]`` table of a gust march (defaults filled), None for other runs."""
    if run != "gust":
        if "march" in raw:
            raise InputError(source, "march", f"a [march] table is for run = \"gust\", not \"{run}\"")
        return None
    if base.gust is None:
        raise InputError(source, "run", f"\"gust\" needs a [gust] table in the case {base.source}")
    return check_table(source, "march", raw.get("march", {}), MARCH_FIELDS)


def _top_level(source: str, raw: dict) -> dict:
    """The checked top-level keys (``case``, ``run``, ``seed``, ``samples``)."""
    allowed = (*TOP_LEVEL_FIELDS, "vary", "vibration", "march")
    for key in raw:
        if key not in allowed:
            raise InputError(source, key, "unknown key; allowed: " + ", ".join(allowed))
    if "case" not in raw:
        raise InputError(source, "case", "missing (path of the base case file, relative to this file)")
    out = {}
    for key, spec in TOP_LEVEL_FIELDS.items():
        if key in raw:
            out[key] = check_value(source, key, raw[key], spec)
        elif spec.default is not None:
            out[key] = spec.default
    return out


def load_sweep(path: str | Path) -> Sweep:
    """Load and validate a sweep file and its base case; expand its cases.

    Raises
    ------
    InputError
        Naming the file and the field: an unknown field, an empty range, a bad
        distribution, a value out of the range the files accept, a bad base case.
    """
    path = Path(path)
    source = str(path)
    raw = load_toml(path)
    top = _top_level(source, raw)
    case_path = path.parent / top["case"]
    base = load_case(case_path)
    vary = raw.get("vary", {})
    if not isinstance(vary, dict) or not vary:
        raise InputError(source, "vary", "missing table: give [vary.grid], [vary.zip] or [vary.random]")
    for key in vary:
        if key not in SECTIONS:
            raise InputError(source, f"vary.{key}", "unknown key; allowed: " + ", ".join(SECTIONS))
    vibration = _vibration(source, path.parent, raw["vibration"]) if "vibration" in raw else None
    if top["run"] == "trim" and base.trim is None:
        raise InputError(source, "run", f"\"trim\" needs a [trim] table in the case {case_path}")
    march = _march(source, top["run"], raw, base)
    if march is not None and vibration is not None:
        raise InputError(source, "vibration", "seat vibration of a gust march is not a sweep result: "
                                              "run = \"gust\" gives the hub loads' extremes")
    names, axes = _axes(source, top, vary, base.rotor.n_blades)
    count = int(np.prod([len(a) for a in axes]))
    if count > MAX_CASES:
        raise InputError(source, "vary", f"defines {count} cases, more than {MAX_CASES}")
    _check_fuselage(source, vibration, base, vary, names, axes)
    case_raw = load_toml(case_path)
    sweep = Sweep(source, str(case_path), top["run"], vibration, names, [],
                  (case_raw, load_toml(case_path.parent / case_raw["rotor"])), march)
    return replace(sweep, cases=_plans(sweep, case_path, names, axes))


def _fuselage_file(vibration: dict | None, base) -> str | None:
    """The fuselage file of the sweep's vibration: its own, else the base case's."""
    if vibration is None:
        return None
    return vibration["fuselage"] or base.fuselage


def _check_fuselage(source: str, vibration: dict | None, base, vary: dict, names: list, axes: list) -> None:
    """Each fuselage parameter names a number of the fuselage file, and its smallest and
    largest values make a valid fuselage (the message names the parameter and the file's).

    Raises
    ------
    InputError
        A fuselage parameter without ``[vibration]``, one the file does not have, or a value
        the fuselage file refuses.
    """
    from .fe.model import parse_fuselage
    columns = dict(zip(names, zip(*[list(itertools.chain(*combo)) for combo in itertools.product(*axes)])))
    params = [n for n in names if n.split(".")[0] == FUSELAGE]
    if not params:
        return
    where = {n: f"vary.{sec}.{n}" for sec in SECTIONS for n in _flatten(source, "", vary.get(sec, {}))}
    path = _fuselage_file(vibration, base)
    if path is None:
        raise InputError(source, where[params[0]], "a fuselage parameter needs a [vibration] table and a fuselage")
    raw = load_toml(path)
    for name in params:
        key = name.split(".", 1)[1]
        table, parts = raw, key.split(".")
        for part in parts[:-1]:
            table = table.get(part) if isinstance(table, dict) else None
        known = isinstance(table, dict) and isinstance(table.get(parts[-1]), (int, float)) \
            and not isinstance(table.get(parts[-1]), bool)
        if not known and key not in ("modal.damping", "structure.mass"):
            raise InputError(source, where[name], f"unknown field: {path} has no number {key}")
        for value in (min(columns[name]), max(columns[name])):
            try:
                parse_fuselage(fuselage_inputs(raw, {key: value}), path)
            except InputError as exc:
                raise InputError(source, where[name], f"{value:g} is refused by {path}: {exc.problem}") from None


def _plans(sweep: Sweep, case_path: Path, names: list, axes: list) -> list[CasePlan]:
    """Every case: the product of the axes and the hash of its resolved inputs."""
    case_raw = sweep.base[0]
    fuselage = None
    if sweep.vibration is not None:
        fuselage = sweep.vibration["fuselage"] or (
            str(case_path.parent / case_raw["fuselage"]) if "fuselage" in case_raw else None)
    extra = {**sweep.task(), "fuselage": _file_digest(fuselage)}
    plans = []
    for index, combo in enumerate(itertools.product(*axes)):
        values = dict(zip(names, itertools.chain(*combo)))
        own = {"fuselage_values": fuselage_values(values)} if fuselage_values(values) else {}
        plans.append(CasePlan(index, values, input_key(*sweep.inputs(CasePlan(index, values, "")), {**extra, **own})))
    return plans
