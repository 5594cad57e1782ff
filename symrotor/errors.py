"""Exceptions raised for bad input and for solvers that fail.

Both carry a message meant for a person: the CLI prints it and exits non-zero, without a
traceback.
"""

from __future__ import annotations


class SymrotorError(Exception):
    """Base class of every error symrotor raises on purpose."""


class InputError(SymrotorError, ValueError):
    """An input file or argument is invalid.

    Parameters
    ----------
    source : str
        The file (or ``"argument"``) the bad value came from.
    field : str
        Dotted name of the offending field, e.g. ``"blade.chord"``; empty when the
        problem is the file itself.
    problem : str
        What is wrong and what is allowed, e.g. ``"must be > 0 (got -1)"``.
    """

    def __init__(self, source: str, field: str, problem: str) -> None:
        self.source = source
        self.field = field
        self.problem = problem
        where = f"{source}: field '{field}'" if field else source
        super().__init__(f"{where}: {problem}")


class ConvergenceError(SymrotorError, RuntimeError):
    """A solver stopped without meeting its tolerance.

    Parameters
    ----------
    what : str
        The solve that failed, e.g. ``"steady deflection at collective 10 deg"``.
    residual : float
        Norm of the residual reached.
    detail : str, optional
        Iterations, status or anything else worth saying.
    """

    def __init__(self, what: str, residual: float, detail: str = "") -> None:
        self.what = what
        self.residual = residual
        msg = f"{what} did not converge: residual {residual:.3e}"
        super().__init__(msg + (f" ({detail})" if detail else ""))
