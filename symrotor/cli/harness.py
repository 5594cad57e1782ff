"""What every ``symrotor`` command shares: exit codes, errors, ``--json``, progress, arguments.

A command is a module with ``NAME``, ``HELP``, ``add_arguments(parser)``,
``run(args, progress) -> result`` (parse and check the arguments, call one library driver,
write the files asked for), ``show(result)`` (the text for a person) and optionally
``OUTPUTS`` (the output options, checked before the run starts: :func:`symrotor.io.check_output`);
the result has ``to_json()``, the object printed with ``--json`` (keys in ``docs/cli.md``),
and may have ``outcome()``: an exit status and a line for work done only in part (a march
that stopped early).

With ``--json`` a command prints exactly one JSON object on stdout and nothing else there;
progress lines go to stderr, only on a terminal and without ``--json``. An error prints one
line on stderr, without a traceback, and nothing on stdout. Ctrl-C (SIGINT) and SIGTERM stop
a command at any stage with one line and exit status 130 or 143
(:mod:`symrotor.interrupts`); warnings are one ``symrotor: warning:`` line each.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import re
import sys
import warnings
from contextlib import contextmanager
from types import ModuleType
from typing import Iterator

from .. import __version__, interrupts
from ..codegen import compile_default, compiling
from ..errors import ConvergenceError, InputError, SymrotorError
from ..io import Output, Progress, check_output
from ..validation import Field, check_value, describe

__all__ = ["EXIT_INPUT", "EXIT_INTERRUPTED", "EXIT_OK", "EXIT_SOLVER", "EXIT_TERMINATED", "Field", "JsonResult",
           "Output", "Progress", "argument", "as_json", "build_parser", "case_argument", "compiled_option", "option",
           "run"]

#: Exit status: the command did its work.
EXIT_OK = 0
#: Exit status: bad input (a file, a field or an argument) or an output that cannot be written, named on stderr.
EXIT_INPUT = 2
#: Exit status: a solver did not converge (the message gives the residual reached).
EXIT_SOLVER = 3
#: Exit status: interrupted by Ctrl-C (SIGINT), 128 + 2 as a shell reports it.
EXIT_INTERRUPTED = 130
#: Exit status: stopped by SIGTERM, 128 + 15.
EXIT_TERMINATED = 143


def as_json(value):
    """``value`` with every dataclass in it (nested in lists and dicts too) as a dict of its
    fields, and every number that is not finite (a diverged result) as None (null)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: as_json(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {k: as_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [as_json(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


class JsonResult:
    """Base of the result dataclasses: the JSON object is the fields in order (:func:`as_json`)."""

    def to_json(self) -> dict:
        return as_json(self)


def argument(name: str, value, spec: Field):
    """Check a command-line value like a file field (source ``argument``), for ranges that
    depend on an input file (e.g. ``--blade`` up to the rotor's blade count).

    Raises
    ------
    InputError
        Naming the option and the allowed range.
    """
    return check_value("argument", name, value, spec)


def option(spec: Field):
    """An argparse ``type`` that parses the text as ``spec.kind`` and checks it against ``spec``.

    A value that does not parse, NaN, infinity or a value out of range is refused while the
    arguments are parsed, with one line naming the option and the allowed range.
    """
    def parse(text: str):
        try:
            value = spec.kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {describe(spec)} (got {text!r})") from None
        try:
            return check_value("argument", "", value, spec)
        except InputError as exc:
            raise argparse.ArgumentTypeError(exc.problem) from None
    parse.__name__ = spec.kind.__name__
    parse.spec = spec  # what it accepts, for the help and for tests
    return parse


class ArgumentParser(argparse.ArgumentParser):
    """An argument parser whose errors are one :class:`InputError` line (no usage, no exit)."""

    def error(self, message: str):
        match = re.fullmatch(r"argument (\S+): (.*)", message, flags=re.S)
        if match:
            raise InputError("argument", match[1], match[2])
        raise InputError("argument", "", message)


def case_argument(parser: argparse.ArgumentParser, text: str = "case file (TOML)") -> None:
    """The positional flight-case file of the rotor commands."""
    parser.add_argument("case", help=text)


def compiled_option(parser: argparse.ArgumentParser, default: str = "the default, unless $SYMROTOR_COMPILE=0") -> None:
    """``--compiled`` or ``--no-compiled``: the rotor commands' blade Functions as generated C
    code, built once per model structure and cached on disk, or on CasADi's virtual machine
    (no compiler needed, several times slower); ``default`` says what happens without either."""
    parser.add_argument("--compiled", action=argparse.BooleanOptionalAction, default=None,
                        help=f"run the blade equations as compiled C code, built once and cached "
                             f"({default}; --no-compiled: CasADi's virtual machine, no compiler needed, "
                             f"several times slower)")


def build_parser(commands: dict[str, ModuleType], description: str) -> argparse.ArgumentParser:
    """The argument parser with every command's subparser, each with ``--json``."""
    parser = ArgumentParser(prog="symrotor", description=description)
    parser.add_argument("--version", action="version", version=f"symrotor {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for command in commands.values():
        command.add_arguments(sub.add_parser(command.NAME, help=command.HELP))
    for action in sub.choices.values():
        action.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    return parser


@contextmanager
def warnings_as_lines() -> Iterator[None]:
    """Within the block, every warning is one ``symrotor: warning: ...`` line on stderr."""
    def show(message, category, filename, lineno, file=None, line=None):
        print(f"symrotor: warning: {message}", file=sys.stderr, flush=True)

    before = warnings.showwarning
    warnings.showwarning = show
    try:
        yield
    finally:
        warnings.showwarning = before


def check_outputs(command: ModuleType, args) -> None:
    """Check every output path the arguments ask for (``command.OUTPUTS``) before the work starts."""
    for dest, spec in getattr(command, "OUTPUTS", {}).items():
        value = getattr(args, dest, None)
        if value is not None:
            check_output(value, spec, "--" + dest.replace("_", "-"))


def _fail(message: str, status: int) -> int:
    print(f"symrotor: error: {message}", file=sys.stderr)
    return status


def _interrupted(exc: KeyboardInterrupt, progress: Progress | None, text: str | None = None) -> int:
    """One line for an interrupt; its exit status (130 for SIGINT, 143 for SIGTERM)."""
    terminated = isinstance(exc, interrupts.Terminated)
    where = text or (f"interrupted during: {progress.last}" if progress and progress.last else "interrupted")
    print(f"symrotor: {where}{' (SIGTERM)' if terminated else ''}", file=sys.stderr, flush=True)
    return EXIT_TERMINATED if terminated else EXIT_INTERRUPTED


def _print(command: ModuleType, result, as_json_object: bool) -> None:
    """The result on stdout: one JSON object, or the text for a person."""
    try:
        if as_json_object:
            sys.stdout.write(json.dumps(as_json(result.to_json()), allow_nan=False) + "\n")
        else:
            command.show(result)
        sys.stdout.flush()
    except BrokenPipeError:  # the reader went away (e.g. `| head`): not our error
        sys.stderr.close()


def _run(commands: dict[str, ModuleType], argv: list[str] | None, description: str) -> int:
    """Parse, check the outputs, run and print (interrupts pass through)."""
    progress = None
    try:
        try:
            args = build_parser(commands, description).parse_args(argv)
        except SystemExit as exc:  # --help and --version print and exit
            return int(exc.code or 0)
        command = commands[args.command]
        progress = Progress(not args.json)
        check_outputs(command, args)
        compiled = getattr(args, "compiled", None)
        with compiling(compile_default() if compiled is None else compiled):
            result = command.run(args, progress)
    except KeyboardInterrupt as exc:
        return _interrupted(exc, progress)
    except InputError as exc:
        return _fail(str(exc), EXIT_INPUT)
    except (ConvergenceError, SymrotorError) as exc:
        return _fail(str(exc), EXIT_SOLVER)
    except Exception:
        # C++ code (CasADi) that noticed the signal may end in an error of its own: the
        # interrupt recorded is what happened. Anything else is a bug, shown as one.
        if interrupts.pending() is None:
            raise
        return _interrupted(interrupts.pending(), progress)
    finally:
        if progress is not None:
            progress.close()
    _print(command, result, args.json)
    outcome = result.outcome() if hasattr(result, "outcome") else None
    pending = interrupts.pending()
    if pending is not None:
        return _interrupted(pending, progress, outcome[1] if outcome else None)
    return _fail(outcome[1], outcome[0]) if outcome else EXIT_OK


def run(commands: dict[str, ModuleType], argv: list[str] | None, description: str) -> int:
    """Parse ``argv``, run its command and print its result; return the exit status.

    Never raises ``SystemExit``: argument errors are one line and status 2, ``--help`` and
    ``--version`` status 0; SIGINT and SIGTERM give 130 and 143.
    """
    with interrupts.recorded(), warnings_as_lines():
        try:
            return _run(commands, argv, description)
        except KeyboardInterrupt as exc:  # while printing
            return _interrupted(exc, None)
