"""The ``fsm-engine`` command: the only part of fsm-engine that prints or exits.

Each subcommand lives in its own module with ``register(subparsers)``; :func:`main` parses the
arguments, runs the command and turns every error into a message and an exit status:

- 0 success; 1 the command found what it checks for (e.g. ``check`` found an error);
- 2 invalid input: a machine file, an input script, an option;
- 3 the run failed (a provider raised or returned a value outside its domain);
- 4 ``check`` failed inside fsm-engine (a bug, reported with a message, never a finding);
- 130 interrupted.
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence
from typing import Any, TextIO

from .. import __version__
from ..documents.source import size_limit
from ..errors import DocumentError, FsmError, RunError
from . import check, diagram, docs, generate, init, replay, run, schema, simulate, table, validate
from ._console import EXIT_INVALID, EXIT_RUN_FAILED, Console

__all__ = ["main"]

COMMANDS = (validate, run, diagram, table, docs, check, simulate, replay, schema, init,
            generate)


class _Parser(argparse.ArgumentParser):
    """argparse that writes to our console instead of ``sys.stderr`` and never exits itself."""

    console: Console

    def _print_message(self, message: str, file: Any = None) -> None:
        if message:
            stream = self.console.out if file is sys.stdout else self.console.err
            stream.write(message)

    def exit(self, status: int = 0, message: str | None = None) -> None:  # type: ignore[override]
        if message:
            self.console.err.write(message)
        raise _ParserExitError(status)


class _ParserExitError(Exception):
    def __init__(self, status: int) -> None:
        self.status = status


def build_parser(console: Console) -> argparse.ArgumentParser:
    """The argument parser with every subcommand registered."""
    _Parser.console = console
    parser = _Parser(
        prog="fsm-engine",
        description="Run, check and draw robot state machines written as YAML tables.",
    )
    parser.add_argument("--version", action="version", version=f"fsm-engine {__version__}")
    subparsers = parser.add_subparsers(
        dest="command", metavar="COMMAND", required=True, parser_class=_Parser
    )
    for command in COMMANDS:
        command.register(subparsers)
    for command_parser in subparsers.choices.values():
        command_parser.add_argument(
            "--max-file-size", type=_byte_count, metavar="BYTES", default=None,
            help="refuse user files larger than this, e.g. 20000000 or 20M (default: per kind, "
            "8M for a machine file; see docs/errors.md#e002)")
    return parser


def _byte_count(text: str) -> int:
    """``--max-file-size``: a whole number of bytes, optionally with a K, M or G suffix."""
    scale = {"K": 1024, "M": 1024**2, "G": 1024**3}.get(text[-1:].upper(), 1)
    digits = text[:-1] if scale > 1 else text
    if re.fullmatch(r"[0-9]{1,15}", digits) is None or int(digits) == 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of bytes like 20000000 or 20M")
    return int(digits) * scale


def main(
    argv: Sequence[str] | None = None, stdout: TextIO | None = None, stderr: TextIO | None = None
) -> int:
    """Run the ``fsm-engine`` command line; return the exit status."""
    console = Console(
        stdout if stdout is not None else sys.stdout, stderr if stderr is not None else sys.stderr
    )
    parser = build_parser(console)
    try:
        args = parser.parse_args(argv)
        with size_limit(args.max_file_size):
            status: int = args.handler(args, console)
    except _ParserExitError as exc:
        return exc.status
    except DocumentError as exc:
        console.diagnostics(exc.diagnostics)
        return EXIT_INVALID
    except RunError as exc:
        console.error(str(exc))
        return EXIT_RUN_FAILED
    except FsmError as exc:
        console.error(str(exc))
        return EXIT_INVALID
    except KeyboardInterrupt:
        console.error("interrupted")
        return 130
    except BrokenPipeError:
        # The reader went away (e.g. `| head`); nothing left to tell anyone.
        return 0
    return status
