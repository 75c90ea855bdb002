"""``fsm-engine replay TRACE [FILE]``: re-run a machine on a trace's inputs and draws, compare."""

from __future__ import annotations

import argparse
from typing import Any

from ..codes import E704, E705
from ._console import EXIT_FOUND, EXIT_OK, Console


def register(subparsers: Any) -> None:
    """Add the ``replay`` subcommand."""
    parser = subparsers.add_parser(
        "replay", help="check that a machine still behaves as a trace recorded",
        description="Re-run a machine on the raw inputs and random draws recorded in a trace "
        "(from run --trace) and compare state, outputs and fired transition tick by tick. "
        "Exit 0 if identical, 1 at the first divergence.")
    parser.add_argument("trace", metavar="TRACE", help="trace file (JSON Lines)")
    parser.add_argument("file", nargs="?", metavar="FILE",
                        help="machine YAML file (default: the file named in the trace header)")
    parser.add_argument("--strict", action="store_true",
                        help="a machine file whose SHA-256 differs from the recorded one is an "
                        "error (exit 2), not a warning")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="text (default), or json: one object with the trace, the machine "
                        "file, the ticks compared and the first divergence (or null)")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Replay the trace and report the first divergence, or that the runs are identical."""
    import json

    from ..errors import Diagnostic, Location, ScriptError
    from ..loader import load_machine
    from ..replay import replay
    from ..trace import read_trace

    trace = read_trace(args.trace)
    console.diagnostics(trace.warnings)
    path = args.file if args.file is not None else trace.header.get("machine_file")
    if not isinstance(path, str):
        raise ScriptError([Diagnostic(E704, "the trace header names no machine file",
                                      Location(args.trace, 1), hint="give FILE")])
    machine = load_machine(path)
    result = replay(trace, machine)
    if result.same_file is False:
        message = (f"{path} is not the machine file the trace was recorded with "
                   "(SHA-256 differs)")
        if args.strict:
            raise ScriptError([Diagnostic(E705, message, Location(path),
                                          hint="drop --strict to compare anyway")])
        console.err.write(f"fsm-engine: warning: {message}\n")
    if args.format == "json":
        divergence = result.divergence
        console.out.write(json.dumps({
            "trace": args.trace, "machine_file": path, "identical": divergence is None,
            "ticks": result.ticks, "same_file": result.same_file,
            "divergence": None if divergence is None else {
                "tick": divergence.tick, "line": divergence.line, "what": divergence.what,
                "expected": divergence.expected, "got": divergence.got},
        }, indent=2, ensure_ascii=False, default=str) + "\n")
        return EXIT_OK if divergence is None else EXIT_FOUND
    if result.divergence is not None:
        console.out.write(f"{args.trace}: diverges from {path} at {result.divergence}\n")
        return EXIT_FOUND
    console.info(f"{args.trace}: identical to {path} ({result.ticks} ticks)")
    return EXIT_OK
