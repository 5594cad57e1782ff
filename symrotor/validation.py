"""Checking the tables of an input file against a declared schema.

Each field is declared once with its type, unit and allowed range; a bad value raises
:class:`symrotor.errors.InputError` naming the file, the dotted field and what is allowed.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .errors import InputError

_TYPE_NAMES = {int: "an integer", float: "a number", str: "a string", bool: "true or false"}


@dataclass(frozen=True)
class Field:
    """Declaration of one input field.

    Attributes
    ----------
    kind : type
        ``int``, ``float``, ``str`` or ``bool``.
    unit : str
        Unit printed in messages (``""`` for dimensionless).
    low, high : float
        Allowed range; ``None`` for unbounded.
    low_open, high_open : bool
        Whether the bound itself is excluded.
    required : bool
        Whether the field must be present.
    choices : tuple
        Allowed values of a string field.
    default : Any
        Value used when an optional field is absent (only for numerical options, never for
        a physical property).
    """

    kind: type = float
    unit: str = ""
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    required: bool = True
    choices: tuple = ()
    default: Any = None

    def describe_range(self) -> str:
        """The allowed range in words, e.g. ``"in (0, inf) m"``."""
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if self.low is None and self.high is None:
            return _TYPE_NAMES[self.kind]
        lo = "-inf" if self.low is None else f"{self.low:g}"
        hi = "inf" if self.high is None else f"{self.high:g}"
        left = "(" if self.low_open or self.low is None else "["
        right = ")" if self.high_open or self.high is None else "]"
        return f"in {left}{lo}, {hi}{right}" + (f" {self.unit}" if self.unit else "")


def load_toml(path: str | Path) -> dict:
    """Read a TOML file, turning a missing file or a syntax error into an InputError."""
    path = Path(path)
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise InputError(str(path), "", "file not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(str(path), "", f"not valid TOML: {exc}") from None


def check_value(source: str, name: str, value: Any, spec: Field) -> Any:
    """Check one value against its declaration and return it (ints widened to float)."""
    if spec.kind is float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        value = float(value) if ok else value
    else:
        ok = isinstance(value, spec.kind) and not (spec.kind is int and isinstance(value, bool))
    if not ok:
        raise InputError(
            source, name, f"must be {_TYPE_NAMES[spec.kind]} (got {type(value).__name__} {value!r})"
        )
    if spec.choices and value not in spec.choices:
        raise InputError(source, name, f"must be {spec.describe_range()} (got {value!r})")
    if spec.kind in (int, float):
        bad = isinstance(value, float) and not math.isfinite(value)
        if spec.low is not None:
            bad |= value <= spec.low if spec.low_open else value < spec.low
        if spec.high is not None:
            bad |= value >= spec.high if spec.high_open else value > spec.high
        if bad:
            raise InputError(source, name, f"must be {spec.describe_range()} (got {value!r})")
    return value


def check_table(
    source: str, prefix: str, table: Any, specs: dict[str, Field], extra_ok: tuple = ()
) -> dict:
    """Check a table's keys and values against ``specs``.

    Parameters
    ----------
    source : str
        File name for messages.
    prefix : str
        Dotted name of the table, e.g. ``"blade"``.
    table : dict
        The parsed table.
    specs : dict
        Field declarations by key.
    extra_ok : tuple
        Keys allowed but checked by the caller.

    Returns
    -------
    dict
        Checked values, optional fields with their defaults filled in.
    """
    if not isinstance(table, dict):
        raise InputError(source, prefix, "must be a table")
    allowed = set(specs) | set(extra_ok)
    for key in table:
        if key not in allowed:
            raise InputError(
                source, f"{prefix}.{key}", "unknown key; allowed: " + ", ".join(sorted(allowed))
            )
    out = {}
    for key, spec in specs.items():
        if key in table:
            out[key] = check_value(source, f"{prefix}.{key}", table[key], spec)
        elif spec.required:
            raise InputError(
                source, f"{prefix}.{key}", f"missing (required, {spec.describe_range()})"
            )
        elif spec.default is not None:
            out[key] = spec.default
    return out
