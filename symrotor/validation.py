"""Checking the tables of an input file against a declared schema.

Each field is declared once with its type, unit and allowed range; a bad value raises
:class:`symrotor.errors.InputError` naming the file, the dotted field and what is allowed.
"""

from __future__ import annotations

import math
import os
import stat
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


def describe(spec: Field) -> str:
    """The type and range of a field in words, e.g. ``"a number in (0, inf) m"``."""
    if spec.choices:
        return spec.describe_range()
    kind = _TYPE_NAMES[spec.kind]
    return kind if spec.low is None and spec.high is None else f"{kind} {spec.describe_range()}"


#: Largest input file read, bytes (an input file is a few kB; this refuses a wrong file quickly).
MAX_INPUT_BYTES = 16 * 2**20


def read_text(path: str | Path) -> str:
    """The text of an input file, refusing what is not a readable, non-empty UTF-8 text file.

    Raises
    ------
    InputError
        Naming the file: not found, a directory, a special file (a FIFO would block), not
        readable, too large, not UTF-8 text, or empty.
    """
    path = Path(path)
    source = str(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputError(source, "", "file not found") from None
    except OSError as exc:
        raise InputError(source, "", f"cannot be read: {exc.strerror or exc}") from None
    if stat.S_ISDIR(st.st_mode):
        raise InputError(source, "", "is a directory, not a file")
    if not stat.S_ISREG(st.st_mode):
        raise InputError(source, "", "is a special file (device, FIFO or socket), not a file")
    if st.st_size > MAX_INPUT_BYTES:
        raise InputError(source, "", f"is {st.st_size / 2**20:.0f} MB, more than an input file can be "
                                     f"({MAX_INPUT_BYTES // 2**20} MB)")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(source, "", f"cannot be read: {exc.strerror or exc}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(source, "", f"is not UTF-8 text (byte {exc.start})") from None
    if not text.strip():
        raise InputError(source, "", "is empty")
    return text


def load_toml(path: str | Path) -> dict:
    """Read a TOML file (:func:`read_text`), turning a syntax error into an InputError."""
    text = read_text(path)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(str(path), "", f"not valid TOML: {exc}") from None
    except RecursionError:
        raise InputError(str(path), "", "nested too deeply to be a symrotor file") from None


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


def check_list(source: str, name: str, value: Any, spec: Field, length: int | None = None,
               min_length: int = 0) -> list:
    """Check a list of values, each against ``spec``; return the checked values.

    Parameters
    ----------
    source, name : str
        File and dotted field, for messages (an entry is named ``name[k]``).
    value : Any
        The parsed value.
    spec : Field
        Declaration of each entry (a boolean is not a number).
    length : int, optional
        Exact length required.
    min_length : int
        Least length.

    Raises
    ------
    InputError
        If ``value`` is not a list of the right length, or an entry is bad.
    """
    count = length if length is not None else min_length
    size = f"{count}" if length is not None else f"at least {count}"
    what = f"a list of {size} {'entry' if count == 1 else 'entries'} ({describe(spec)} each)" if count else \
        f"a list ({describe(spec)} each)"
    if value is None:
        raise InputError(source, name, f"missing (required, {what})")
    if not isinstance(value, list):
        raise InputError(source, name, f"must be {what} (got {type(value).__name__})")
    if (length is not None and len(value) != length) or len(value) < min_length:
        raise InputError(source, name, f"must be {what} (got {len(value)})")
    return [check_value(source, f"{name}[{k}]", v, spec) for k, v in enumerate(value)]


def check_tables(source: str, name: str, value: Any) -> list[dict]:
    """Check an array of tables (``[[name]]``); return it.

    Raises
    ------
    InputError
        If ``value`` is not a list of tables.
    """
    if not isinstance(value, list):
        raise InputError(source, name, f"must be an array of tables ([[{name}]])")
    for k, table in enumerate(value):
        if not isinstance(table, dict):
            raise InputError(source, f"{name}[{k}]", f"must be a table (got {type(table).__name__})")
    return value
