"""Interrupts (Ctrl-C, SIGTERM) that stop the solvers promptly, even inside CasADi's C++ code.

Python raises ``KeyboardInterrupt`` in the main thread at its next bytecode. Inside CasADi
the signal is noticed by CasADi's own check, which turns it into a C++ exception; IPOPT
takes that for a failed function evaluation and runs on, so a trim would swallow Ctrl-C.
:func:`recorded` therefore installs handlers that raise the interrupt *and* record it: a
solver whose C++ loop calls back into Python (the trim's IPOPT iteration callback) asks
:func:`pending` and stops, and the caller re-raises it with :func:`check`. SIGTERM raises
:class:`Terminated`, a ``KeyboardInterrupt``, so that everything that cleans up after
Ctrl-C (temporary files, compiler processes, a march keeping its finished steps) does so
after a ``kill`` too.

CasADi may swallow the exception elsewhere too (while it builds a large Function), so
every stage announced (:meth:`symrotor.io.Progress.stage`) is a checkpoint that raises a
recorded interrupt. An interrupt stays recorded until the outermost :func:`recorded` block
ends, also one that a caller has handled (a march keeping its steps): the command line then
exits with 130 or 143.
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from typing import Iterator

__all__ = ["Terminated", "caused", "check", "deferred", "pending", "recorded"]


class Terminated(KeyboardInterrupt):
    """The process was asked to stop by SIGTERM (a ``KeyboardInterrupt``, so handled alike)."""


_pending: KeyboardInterrupt | None = None
_deferring = 0


def pending() -> KeyboardInterrupt | None:
    """The interrupt received within :func:`recorded`, or None."""
    return _pending


def caused(exc: BaseException) -> bool:
    """Whether ``exc`` is an interrupt, or an error that CasADi raised in its place (the
    signal arrived inside its C++ code and an interrupt is recorded)."""
    return isinstance(exc, KeyboardInterrupt) or _pending is not None


def check() -> None:
    """Raise the recorded interrupt, if any (after a C++ solver that swallowed it has returned)."""
    if _pending is not None:
        raise _pending


def _handler(signum: int, frame) -> None:
    """Record the interrupt and raise it (unless within :func:`deferred`)."""
    global _pending
    _pending = Terminated("SIGTERM") if signum == signal.SIGTERM else KeyboardInterrupt()
    if not _deferring:
        raise _pending


@contextmanager
def recorded(terminate: bool = True) -> Iterator[None]:
    """Within the block, SIGINT (and SIGTERM if ``terminate``) raise and are recorded.

    The handlers before the block are restored after it. Nested blocks share the outer
    block's record. Outside the main thread (where Python delivers no signals) this does
    nothing.
    """
    global _pending
    names = [signal.SIGINT] + ([signal.SIGTERM] if terminate else [])
    if threading.current_thread() is not threading.main_thread() or signal.getsignal(signal.SIGINT) is _handler:
        yield
        return
    before = {s: signal.getsignal(s) for s in names}
    _pending = None
    for s in names:
        signal.signal(s, _handler)
    try:
        yield
    finally:
        for s, h in before.items():
            signal.signal(s, h)
        _pending = None


@contextmanager
def deferred(raise_after: bool = True) -> Iterator[None]:
    """Within the block an interrupt is only recorded; it is raised when the block ends
    (``raise_after``) or left recorded for the caller to act on once its result is safe.

    For work that must finish once begun, such as writing the files of a march that has
    already stopped, or computing the loads of a march whose steps are done (the command
    line writes them and then exits 130 or 143). An interrupt recorded before the block is
    not raised again.
    """
    global _deferring
    before = _pending
    _deferring += 1
    try:
        yield
    finally:
        _deferring -= 1
    if raise_after and _pending is not before and not _deferring:
        raise _pending
