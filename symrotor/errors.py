"""Exceptions raised for bad input and for solvers that fail.

Both carry a message meant for a person: the CLI prints it and exits non-zero, without a
traceback.
"""

from __future__ import annotations

import math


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


class OutputError(InputError):
    """An output cannot be written (a special file, no permission, no space, ...).

    Parameters
    ----------
    path : str
        The file or directory.
    problem : str
        What went wrong.
    """

    def __init__(self, path: str, problem: str) -> None:
        super().__init__(path, "", problem)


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


def iteration_failure(what: str, residuals: list, detail: str) -> ConvergenceError:
    """The error of an iteration that stopped short: it diverged, or it ran out of iterations.

    Parameters
    ----------
    what : str
        The solve, as for :class:`ConvergenceError`.
    residuals : list of float
        The residual norm at each iterate, the starting one first.
    detail : str
        What to say when the iteration ran out (e.g. ``"30 Newton iterations"``).

    Returns
    -------
    ConvergenceError
        For a residual that turned non-finite: the last finite residual and the iteration
        where the state turned non-finite; else the last residual and ``detail``.
    """
    if residuals and not math.isfinite(residuals[-1]):
        finite = [r for r in residuals if math.isfinite(r)]
        last = finite[-1] if finite else float("nan")
        return ConvergenceError(what, last, f"diverged: non-finite at iteration {len(residuals) - 1}, "
                                            "the residual above is the last finite one")
    return ConvergenceError(what, residuals[-1] if residuals else float("nan"), detail)
