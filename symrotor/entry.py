"""The ``symrotor`` console command and ``python -m symrotor``.

Loading the command line imports CasADi, NumPy and SciPy, which takes a few tenths of a
second; a Ctrl-C or SIGTERM in that time would end in a traceback of the import. Until
the command line installs its own handlers (:mod:`symrotor.interrupts`), these exit at
once with one line and the usual status, 130 or 143: nothing has been computed or
written yet.
"""

from __future__ import annotations

import os
import signal
import sys


def _quit(signum: int, frame) -> None:
    terminated = signum == signal.SIGTERM
    sys.stderr.write(f"symrotor: interrupted while starting{' (SIGTERM)' if terminated else ''}\n")
    sys.stderr.flush()
    os._exit(143 if terminated else 130)


def main() -> int:
    """Run the command line on ``sys.argv[1:]``; return its exit status."""
    signal.signal(signal.SIGINT, _quit)
    signal.signal(signal.SIGTERM, _quit)
    from .cli import main as run_command_line

    return run_command_line()
