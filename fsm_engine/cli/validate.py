"""``fsm-engine validate FILE...``: load each machine and report every problem."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import MachineError
from ..loader import load_machine
from ..model import Machine
from ._console import EXIT_INVALID, EXIT_OK, Console


def register(subparsers: Any) -> None:
    """Add the ``validate`` subcommand."""
    parser = subparsers.add_parser(
        "validate",
        help="check machine files against the format",
        description="Load each machine file; exit 0 if all are valid, else print every "
        "problem as file:line:col: CODE message and exit 2.",
    )
    parser.add_argument("files", nargs="+", metavar="FILE", help="machine YAML files")
    parser.add_argument("--format", choices=("text", "github"), default="text",
                        help="text (default), or github: each problem as a GitHub Actions "
                        "::error file=...,line=...,col=...:: annotation on stdout")
    parser.set_defaults(handler=handle)


def load_reporting(path: str, console: Console) -> Machine | None:
    """The machine in ``path``, or ``None`` after printing every problem it has, so that a
    command given several files goes on to the next one."""
    try:
        return load_machine(path)
    except MachineError as exc:
        console.diagnostics(exc.diagnostics)
        return None


def handle(args: argparse.Namespace, console: Console) -> int:
    """Validate every file given; report all of them, not only the first bad one."""
    console.github = args.format == "github"
    status = EXIT_OK
    for path in args.files:
        machine = load_reporting(path, console)
        if machine is None:
            status = EXIT_INVALID
            continue
        console.out.write(
            f"{path}: ok ({machine.name}: {len(machine.states)} states, "
            f"{len(machine.transitions)} transitions)\n"
        )
    return status
