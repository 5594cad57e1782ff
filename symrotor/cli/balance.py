"""``symrotor balance CASE.toml``: per-blade adjustments against the 1/rev cabin vibration, and
which blade is off (``--identify MEASURED.toml``)."""

from __future__ import annotations

import json
import math
import tomllib
import warnings
from dataclasses import dataclass, replace

import numpy as np

from ..balance import ADJUSTMENTS, balance, identify
from ..cabin_vibration import DEFAULT_POINTS, airframe, compiled_route
from ..cases import FLIGHT_FIELDS, load_case
from ..conventions import G0
from ..design import designed_files
from ..errors import InputError
from ..io import Output, check_output, write_file_set
from ..tomlout import toml_text
from ..validation import Field, check_table, check_tables, check_value, load_toml
from ..vibration import DIRECTIONS
from .harness import JsonResult, Progress, case_argument, compiled_option, option

NAME = "balance"
HELP = "track and balance: pitch-link, tab and weight adjustments per blade against the 1/rev cabin vibration"

#: The output options, checked before the work starts (that a directory can be made there);
#: which files it may already hold is checked in :func:`run`, where the conditions are known.
OUTPUTS = {"out": Output("directory", members=None)}
#: The files of ``--out`` besides one ``case_mu<MU>.toml`` per condition.
OUT_FILES = ("rotor.toml", "result.json", "manifest.json")
MEASUREMENT_FIELDS = {"mu": FLIGHT_FIELDS["mu"], "point": Field(str), "direction": Field(str, "", choices=DIRECTIONS),
                      "amplitude_ms2": Field(float, "m/s^2", 0.0, 1e3), "phase_deg": Field(float, "deg", -360.0, 360.0)}


def _names(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


def _mus(text: str) -> list[float]:
    out = []
    for item in _names(text):
        try:
            value = float(item)
        except ValueError:
            raise InputError("argument", "--conditions", f"{item!r} is not an advance ratio") from None
        out.append(check_value("argument", "--conditions", value, FLIGHT_FIELDS["mu"]))
    if not out or len(set(out)) != len(out):
        raise InputError("argument", "--conditions", f"give distinct advance ratios, comma separated (got {text!r})")
    return out


def add_arguments(p) -> None:
    compiled_option(p, "compiled code when it is already cached for the blade model, else CasADi's virtual "
                       "machine at once; --compiled builds it")
    case_argument(p, "case file (TOML) with a [trim] table: the rotor as it is")
    p.add_argument("--adjust", default="pitch",
                   help="adjustments, comma separated: pitch (pitch links, +-2 deg), tab (trim tabs, cm0 +-0.02), "
                        "weight (kg at the rotor's first [[masses]] station, +-1 kg, not below none); default pitch")
    p.add_argument("--conditions", default=None,
                   help="advance ratios balanced together, comma separated (default the case's)")
    p.add_argument("--points", default=",".join(DEFAULT_POINTS),
                   help=f"seats (fuselage points), comma separated (default {','.join(DEFAULT_POINTS)})")
    p.add_argument("--directions", default="z", help="directions at the seats, comma separated (default z)")
    p.add_argument("--fuselage", default=None, help="fuselage file (default the one the case names)")
    p.add_argument("--refine", type=option(Field(int, "", 0, 20)), default=0,
                   help="Gauss-Newton steps after the influence-coefficient step (default 0)")
    p.add_argument("--identify", default=None, metavar="MEASURED.toml",
                   help="instead: which blade is off, from measured 1/rev accelerations ([[measurement]] tables)")
    p.add_argument("--out", default=None, help="directory for the adjusted rotor.toml, a case per condition, result.json")


def _complex_list(values) -> list[dict]:
    return [{"amplitude_ms2": abs(v), "amplitude_g": abs(v) / G0, "phase_deg": math.degrees(np.angle(v))}
            for v in np.asarray(values).ravel()]


@dataclass(frozen=True)
class BalanceOutput(JsonResult):
    """The result of ``symrotor balance`` (keys in ``docs/cli.md``)."""

    case: str
    mu: list
    outputs: list
    adjustments: dict
    before: list
    predicted: list
    after: list
    removed: list
    by_kind: dict
    files: dict


@dataclass(frozen=True)
class IdentifyOutput(JsonResult):
    """The result of ``symrotor balance --identify``."""

    case: str
    measured: str
    mu: list
    hypotheses: list


def _measurements(path: str, points: list[str], directions: list[str]) -> tuple[list, list]:
    """Advance ratios and, per ratio, the complex accelerations in the order points x directions."""
    rows = check_tables(path, "measurement", load_toml(path).get("measurement", []))
    if not rows:
        raise InputError(path, "measurement", "missing: give [[measurement]] tables")
    data = {}
    for k, row in enumerate(rows):
        v = check_table(path, f"measurement[{k}]", row, MEASUREMENT_FIELDS)
        key = (v["mu"], v["point"], v["direction"])
        if key in data:
            raise InputError(path, f"measurement[{k}]", "a second measurement of the same mu, point and direction")
        data[key] = v["amplitude_ms2"] * np.exp(1j * math.radians(v["phase_deg"]))
    mus = sorted({k[0] for k in data})
    out = []
    for mu in mus:
        row = []
        for pt in points:
            for d in directions:
                if (mu, pt, d) not in data:
                    raise InputError(path, "measurement", f"no measurement at mu = {mu:g}, {pt}, {d}")
                row.append(data[(mu, pt, d)])
        out.append(np.array(row))
    return mus, out


#: The unit suffix of each kind's numbers in the JSON (degrees only in fields named *_deg).
UNITS = {"pitch": "_deg", "tab": "_cm0", "weight": "_kg", "lift_slope": "_per_rad", "mass": "_kg_per_m"}


def _hypothesis(h) -> dict:
    u = UNITS[h.kind]
    error = "error_deg" if h.kind == "pitch" else "error_relative"
    return {"blade": h.blade, "kind": h.kind, f"value{u}": h.value, f"nominal{u}": h.nominal, error: h.error,
            "residual": h.residual, "nonlinear_fit": h.iterations > 0, "converged": h.converged}


def run(args, progress: Progress):
    case = load_case(args.case)
    if case.trim is None:
        raise InputError(args.case, "trim", "missing table: the rotor is balanced with the case's trim held")
    points, directions = _names(args.points), _names(args.directions)
    for d in directions:
        if d not in DIRECTIONS:
            raise InputError("argument", "--directions", f"unknown direction {d!r}; allowed: x, y, z")
    transfer = airframe(args.fuselage, case, points).transfer
    use, note = compiled_route(case, args.compiled)  # as `symrotor vibration`: no compile wait by default
    if note:
        warnings.warn(note, stacklevel=2)
    if args.identify:
        mus, measured = _measurements(args.identify, points, directions)
        hyps = identify(case, case.trim, mus, measured, transfer, tuple(points), tuple(directions), compiled=use,
                        progress=progress)
        return IdentifyOutput(args.case, args.identify, mus, [_hypothesis(h) for h in hyps])
    kinds = _names(args.adjust)
    if not kinds or any(k not in ADJUSTMENTS for k in kinds) or len(set(kinds)) != len(kinds):
        raise InputError("argument", "--adjust", f"give distinct adjustments from {', '.join(ADJUSTMENTS)} "
                                                 f"(got {args.adjust!r})")
    mus = _mus(args.conditions) if args.conditions is not None else [case.mu]
    if args.out:  # before the work: a directory that holds other files is refused now, not after it
        check_output(args.out, Output("directory", members=(*OUT_FILES, *(_case_name(m) for m in mus))), "--out")
    res = balance(case, case.trim, mus, kinds, transfer, tuple(points), tuple(directions), args.refine,
                  compiled=use, progress=progress)
    out = BalanceOutput(args.case, mus, res.outputs, {k + UNITS[k]: v for k, v in res.adjustments.items()},
                        [_complex_list(v) for v in res.before], [_complex_list(v) for v in res.predicted],
                        [_complex_list(v) for v in res.after], res.removed(res.after),
                        {k: {"adjustment" + UNITS[k]: v["adjustment"], "removed": res.removed(v["after"])}
                         for k, v in res.by_kind.items()}, {})
    if args.out:
        out = replace(out, files=_write(args, res, mus, out))
    return out


def _case_name(mu: float) -> str:
    return f"case_mu{mu:g}.toml"


def _write(args, res, mus: list[float], out: BalanceOutput) -> dict:
    texts = designed_files(args.case, res.space, res.d, f"Written by symrotor balance from {args.case}: the adjusted "
                                                          "rotor.", args.fuselage)
    case_raw = tomllib.loads(texts.pop("case.toml"))
    writers = {"rotor.toml": texts["rotor.toml"]}
    for mu, controls in zip(mus, res.controls_deg):
        one = dict(case_raw, flight=dict(case_raw["flight"], mu=mu),
                   controls={f"{k}_deg": v for k, v in controls.items()})
        writers[_case_name(mu)] = toml_text(one, f"Written by symrotor balance from {args.case}: the adjusted rotor "
                                                 f"at mu = {mu:g}, with the controls it is trimmed to.")
    writers["result.json"] = json.dumps(out.to_json(), indent=1) + "\n"
    return write_file_set(args.out, {n: (lambda t: lambda path: path.write_text(t, encoding="utf-8"))(t)
                                     for n, t in writers.items()}, {"command": "balance", "case": args.case})


def show(out) -> None:
    if isinstance(out, IdentifyOutput):
        print(f"{out.case}: 1/rev measurements of {out.measured} at mu = {', '.join(f'{m:g}' for m in out.mu)}")
        for h in out.hypotheses[:6]:
            error = h.get("error_deg", h.get("error_relative"))
            unit = "deg" if h["kind"] == "pitch" else "(relative)"
            note = "" if h["converged"] else "  (linear fit)" if not h["nonlinear_fit"] else "  (fit did not converge)"
            print(f"  blade {h['blade']} {h['kind']:10s} error {error:+.5g} {unit}  residual {h['residual']:.2e}{note}")
        return
    print(f"{out.case}: balanced at mu = {', '.join(f'{m:g}' for m in out.mu)} on {', '.join(out.outputs)} "
          "(1/rev amplitudes in that order; removed: the share of their r.m.s.)")
    for key, values in out.adjustments.items():
        kind, unit = key.split("_", 1)
        print(f"  {kind:6s} " + "  ".join(f"blade {b + 1} {v:+.4f}" for b, v in enumerate(values)) + f" {unit}")
    for c, mu in enumerate(out.mu):
        before, predicted, after = (", ".join(f"{v['amplitude_g']:.4f}" for v in block[c])
                                    for block in (out.before, out.predicted, out.after))
        print(f"  mu {mu:g}: 1/rev {before} g -> {after} g (predicted {predicted}; {100 * out.removed[c]:.0f} % removed)")
    if len(out.by_kind) > 1:
        for kind, v in out.by_kind.items():
            print(f"  {kind} alone removes " + ", ".join(f"{100 * r:.0f} % at mu {m:g}" for r, m in zip(v["removed"], out.mu)))
    for name, path in out.files.items():
        print(f"wrote {path}")
