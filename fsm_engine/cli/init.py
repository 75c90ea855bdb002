"""``fsm-engine init [DIR]``: a starter repository for a robot team.

Writes the spec's robot and its input scenario, the machine schema the editor settings and the
machine's ``$schema`` comment point to, VS Code settings and a pre-commit configuration whose
local hooks are the entries of the shipped ``.pre-commit-hooks.yaml``. Refuses to overwrite any
file; then, unless DIR is already inside a git work tree (or ``--no-git``), runs ``git init`` and
stages the files, so that ``pre-commit run --all-files`` has them to check.
"""

from __future__ import annotations

import argparse
from typing import Any

from ._console import Console


def register(subparsers: Any) -> None:
    """Add the ``init`` subcommand."""
    parser = subparsers.add_parser(
        "init", help="start a repository: example machine, schema, editor and hook settings",
        description="Write a starter project into DIR (default: the current directory): the "
        "spec's robot (machines/obstacle_avoider.yaml) and its input scenario, the machine "
        "schema, .vscode/settings.json mapping *.fsm.yaml and machines/*.yaml to it, and a "
        ".pre-commit-config.yaml running fsm-engine validate and check. Never overwrites a "
        "file (exit 2 naming each one that exists). Outside a git work tree it also runs git "
        "init and stages the new files.")
    parser.add_argument("directory", nargs="?", default=".", metavar="DIR",
                        help="where to write (created if missing; default: .)")
    parser.add_argument("--no-git", action="store_true",
                        help="do not run git init or stage the files")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Write the starter files, refusing to overwrite any."""
    from ._initrepo import create

    return create(args, console)
