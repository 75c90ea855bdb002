"""The ``fsm-engine`` command: the only part of fsm-engine that prints or exits.

Each subcommand lives in its own module with ``register(subparsers)`` and ``handle(args,
console)``. Registering is cheap: a command module imports its implementation (the loader,
jsonschema, the exporters, the simulation …) inside ``handle``, so ``fsm-engine --help`` and a
command only pay for what they use. Command modules never import each other; what several
share lives in the private ``_console``, ``_options``, ``_load`` and ``_files`` modules.

:func:`main` parses the arguments, runs the command and turns every error into a message and
an exit status (:data:`EXIT_CODES`).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import re
import sys
import textwrap
from collections.abc import Sequence
from typing import Any, TextIO

from .. import __version__
from ..errors import DocumentError, FsmError, RunError
from . import (
    check,
    completion,
    convert,
    diagram,
    docs,
    generate,
    init,
    replay,
    run,
    schema,
    simulate,
    table,
    validate,
)
from ._console import EXIT_INVALID, EXIT_OK, EXIT_RUN_FAILED, Console

__all__ = ["EXIT_CODES", "build_parser", "main"]

COMMANDS = (validate, run, diagram, table, docs, check, simulate, replay, schema, init,
            completion, generate, convert)

EXIT_CODES = (
    (0, "success"),
    (1, "the command found what it checks for (check: an error finding; docs --check: a "
        "stale page; generate --check: a stale file; replay: a divergence)"),
    (2, "invalid input: a machine or other user file, an option; also no command given"),
    (3, "the run failed: a provider fault, or the trace or stdout could not be written"),
    (4, "check failed inside fsm-engine (a bug, reported with a message, never a finding)"),
    (130, "interrupted by Ctrl-C (SIGINT); 128+N for the other signals that end a run "
          "(143 SIGTERM, 129 SIGHUP, 141 SIGPIPE)"),
)
"""Every exit status of ``fsm-engine`` with its meaning (shown in ``--help``)."""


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


def _epilog() -> str:
    lines = ["exit status:"] + [textwrap.fill(meaning, 79, initial_indent=f"  {code:<5}",
                                              subsequent_indent=" " * 7)
                                for code, meaning in EXIT_CODES]
    return "\n".join(lines) + "\n\nfsm-engine COMMAND --help shows a command's options."


def _add_quiet(parser: argparse.ArgumentParser, default: Any) -> None:
    parser.add_argument("-q", "--quiet", action="store_true", default=default,
                        help="print only problems and the output asked for, not the messages "
                        "saying that all went well")


def build_parser(console: Console) -> argparse.ArgumentParser:
    """The argument parser with every subcommand registered."""
    _Parser.console = console
    parser = _Parser(
        prog="fsm-engine",
        description="Run, check and draw robot state machines written as YAML tables.",
        epilog=_epilog(), formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"fsm-engine {__version__}")
    _add_quiet(parser, False)
    # For commands that need the whole parser (completion), without importing this module.
    parser.set_defaults(root_parser=parser)
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for command in COMMANDS:
        command.register(subparsers)
    for sub in subparsers.choices.values():
        sub.add_argument(
            "--max-file-size", type=_byte_count, metavar="BYTES", default=None,
            help="refuse user files larger than this, e.g. 20000000 or 20M (default: per kind, "
            "8M for a machine file; see docs/errors.md#e002)")
        # Also after the command (fsm-engine validate -q x.yaml); SUPPRESS keeps a -q given
        # before the command from being reset by the subcommand's default.
        _add_quiet(sub, argparse.SUPPRESS)
    return parser


def _lenient(stream: TextIO) -> TextIO:
    """``stream``, printing what it cannot encode as backslash escapes instead of raising: a
    file name given on the command line may hold undecodable bytes (surrogate escapes)."""
    if isinstance(stream, io.TextIOWrapper) and stream.errors == "strict":
        stream.reconfigure(errors="backslashreplace")
    return stream


def _byte_count(text: str) -> int:
    """``--max-file-size``: a whole number of bytes, optionally with a K, M or G suffix."""
    scale = {"K": 1024, "M": 1024**2, "G": 1024**3}.get(text[-1:].upper(), 1)
    digits = text[:-1] if scale > 1 else text
    if re.fullmatch(r"[0-9]{1,15}", digits) is None or int(digits) == 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of bytes like 20000000 or 20M")
    return int(digits) * scale


def _silence_stdout(stdout: TextIO) -> None:
    # stdout is gone (a closed pipe, a full disk): point its descriptor at /dev/null so that
    # Python's own flush at exit does not print a second error (and exit 120).
    if stdout is sys.stdout:
        with contextlib.suppress(OSError, ValueError):
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, stdout.fileno())


def main(
    argv: Sequence[str] | None = None, stdout: TextIO | None = None, stderr: TextIO | None = None
) -> int:
    """Run the ``fsm-engine`` command line; return the exit status."""
    console = Console(
        stdout if stdout is not None else _lenient(sys.stdout),
        stderr if stderr is not None else _lenient(sys.stderr),
    )
    parser = build_parser(console)
    try:
        args = parser.parse_args(argv)
        if args.command is None:  # bare `fsm-engine`: the help, as for a usage error
            parser.print_help(console.err)
            return EXIT_INVALID
        console.quiet = args.quiet
        # Imported here, not at start-up: the documents package brings YAML and jsonschema.
        from ..documents.source import size_limit

        with size_limit(args.max_file_size):
            status: int = args.handler(args, console)
        console.out.flush()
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
        _silence_stdout(console.out)
        return EXIT_OK
    except OSError as exc:
        # Every file a command reads or writes reports its own errors; what is left is the
        # standard output itself failing (`> /dev/full`).
        _silence_stdout(console.out)
        console.error(f"E504 cannot write to stdout: {exc.strerror or exc}")
        return EXIT_INVALID
    return status
