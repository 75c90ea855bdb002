"""``fsm-engine schema [KIND] [-o FILE]``: the packaged JSON Schema of a file kind, byte for byte.

So that a user's repository (and its editor) can have the schema the installed fsm-engine checks
against: no checkout, no network.
"""

from __future__ import annotations

import argparse
from typing import Any

from ._console import EXIT_OK, Console
from ._files import schema_bytes, write_output

KINDS = ("machine", "wiring", "arena", "robot")


def register(subparsers: Any) -> None:
    """Add the ``schema`` subcommand."""
    parser = subparsers.add_parser(
        "schema", help="write the JSON Schema of a file kind",
        description="Write the JSON Schema (draft 2020-12) that fsm-engine checks a file kind "
        "against, as shipped with this version: for editors (yaml-language-server) and other "
        "tools. Each schema has a stable $id.")
    parser.add_argument("kind", nargs="?", choices=KINDS, default="machine",
                        help="machine (default), wiring, arena or robot")
    parser.add_argument("-o", "--output", metavar="FILE",
                        help="write to FILE instead of stdout")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Write the schema to ``-o`` or stdout."""
    write_output(schema_bytes(args.kind), args.output, console)
    return EXIT_OK
