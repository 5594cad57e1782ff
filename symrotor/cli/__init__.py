"""The ``symrotor`` command line: one module per command over a shared harness.

Each command module (:mod:`.modes`, :mod:`.response`, :mod:`.trim`, :mod:`.stability`,
:mod:`.fuselage`, :mod:`.simulate`, :mod:`.vibration`, :mod:`.paper`, :mod:`.sweep`, :mod:`.optimize`, :mod:`.balance`) holds its parser, its run (check the arguments, call one
library driver, write the files asked for) and its printer; :mod:`.harness` holds what they
share: exit codes, error printing, ``--json`` and progress. Keys of the JSON objects are in
``docs/cli.md``.
"""

from __future__ import annotations

from . import balance, fuselage, modes, optimize, paper, response, simulate, stability, sweep, trim, vibration
from .harness import EXIT_INPUT, EXIT_OK, EXIT_SOLVER
from .harness import build_parser as _harness_parser
from .harness import run

__all__ = ["COMMANDS", "EXIT_INPUT", "EXIT_OK", "EXIT_SOLVER", "build_parser", "main"]

DESCRIPTION = "The ``symrotor`` command line."

#: The commands by name, in the order of the help.
COMMANDS = {command.NAME: command for command in (vibration, simulate, fuselage, stability, trim, modes, response, paper,
                                                    sweep, optimize, balance)}


def build_parser():
    """The argument parser with every command."""
    return _harness_parser(COMMANDS, DESCRIPTION)


def main(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``); return the exit status."""
    return run(COMMANDS, argv, DESCRIPTION)
