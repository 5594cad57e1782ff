"""TOML text of the simple data symrotor writes back: rotor and case files of a design.

Tables of scalars, lists of scalars, inline tables and arrays of tables: what the rotor and
case schemas use (``docs/data.md``). Python's ``tomllib`` reads TOML but does not write it.
"""

from __future__ import annotations

import math


def _scalar(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float) or hasattr(value, "dtype"):
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"TOML has no {value}")
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_scalar(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_scalar(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"cannot write {type(value).__name__} as TOML")


def _is_table_array(value) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def toml_text(data: dict, header: str = "") -> str:
    """TOML of ``data``: top-level scalars first, then its tables, then its arrays of tables.

    Parameters
    ----------
    data : dict
        Keys to scalars, lists of scalars, dicts (tables; nested dicts inside a table are
        written inline) and lists of dicts (arrays of tables).
    header : str
        Comment lines put first (without the ``#``).
    """
    lines = [f"# {line}" if line else "#" for line in header.splitlines()]
    scalars = {k: v for k, v in data.items() if not isinstance(v, dict) and not _is_table_array(v)}
    lines += [f"{k} = {_scalar(v)}" for k, v in scalars.items()]
    for key, value in data.items():
        if isinstance(value, dict):
            lines += ["", f"[{key}]"] + [f"{k} = {_scalar(v)}" for k, v in value.items()]
    for key, value in data.items():
        if _is_table_array(value):
            for table in value:
                lines += ["", f"[[{key}]]"] + [f"{k} = {_scalar(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"
