"""``fsm-engine convert FILE --to moore``: the equivalent Moore machine of a Mealy machine."""

from __future__ import annotations

import argparse
from typing import Any

from ..codes import E503
from ._console import EXIT_OK, Console
from ._files import write_output


def register(subparsers: Any) -> None:
    """Add the ``convert`` subcommand."""
    parser = subparsers.add_parser(
        "convert", help="write a Mealy machine as the equivalent Moore machine",
        description="Write the Moore machine equivalent to a Mealy machine (kind: mealy) as a "
        "machine file: one state per reachable state and held outputs, named "
        "State__Value_Value (docs/semantics.md S29). Given the same inputs and draws, both "
        "produce the same outputs at every tick.")
    parser.add_argument("file", metavar="FILE", help="machine YAML file (kind: mealy)")
    parser.add_argument("--to", choices=("moore",), required=True,
                        help="the kind to convert to: moore")
    parser.add_argument("-o", "--output", metavar="OUT",
                        help="write the machine file to OUT instead of stdout")
    # The default is fsm_engine.convert's, not imported here: the CLI starts without it.
    parser.add_argument("--max-states", metavar="N", type=int, default=None,
                        help="refuse to write more than N Moore states (default 10000; see "
                        "docs/errors.md#e525)")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Convert, and write the machine file to ``-o`` or stdout."""
    from ..convert import MAX_SPLIT_STATES, split_to_moore
    from ..documents import read_yaml_file
    from ..errors import Diagnostic, Location, ScriptError
    from ..loader import load_document

    if args.max_states is not None and args.max_states < 1:
        raise ScriptError([Diagnostic(E503, f"--max-states must be at least 1, not "
                                      f"{args.max_states}", Location("--max-states"),
                                      hint="e.g. --max-states 100000")])
    document = read_yaml_file(args.file, "machine")
    machine = load_document(document)
    limit = MAX_SPLIT_STATES if args.max_states is None else args.max_states
    split = split_to_moore(machine, document.data, args.file, max_states=limit)
    write_output(split.text.encode("utf-8"), args.output, console, [args.file])
    return EXIT_OK
