"""``fsm-engine completion SHELL``: print a shell completion script (needs shtab).

shtab is the optional extra ``robot-fsm-engine[completion]``, imported only here; without it the
command says what to install and exits 2.
"""

from __future__ import annotations

import argparse
from typing import Any

from ..codes import E542
from ._console import EXIT_OK, Console

SHELLS = ("bash", "zsh", "tcsh")


def register(subparsers: Any) -> None:
    """Add the ``completion`` subcommand."""
    parser = subparsers.add_parser(
        "completion", help="print a shell completion script",
        description="Print the completion script for SHELL on stdout (needs the optional "
        "extra: pip install 'robot-fsm-engine[completion]'). E.g. bash: "
        "fsm-engine completion bash > ~/.local/share/bash-completion/completions/fsm-engine")
    parser.add_argument("shell", choices=SHELLS, metavar="SHELL",
                        help=f"one of: {', '.join(SHELLS)}")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Print the script for ``args.shell``."""
    from ..errors import Diagnostic, Location, ScriptError

    try:
        import shtab
    except ImportError as exc:
        raise ScriptError([Diagnostic(
            E542, "shell completion needs shtab, which is not installed", Location("shtab"),
            hint="pip install 'robot-fsm-engine[completion]'")]) from exc
    # The root parser comes with the arguments (fsm_engine.cli sets it as a default): a command
    # module never imports the package that registers it (no cli <-> cli.completion cycle).
    parser: argparse.ArgumentParser = args.root_parser
    console.out.write(shtab.complete(parser, shell=args.shell))
    return EXIT_OK
