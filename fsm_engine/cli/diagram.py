"""``fsm-engine diagram FILE``: draw a machine as Mermaid, DOT, PlantUML, SVG or PNG."""

from __future__ import annotations

import argparse
import os
from typing import Any

from ..codes import E503
from ._console import EXIT_OK, Console
from ._files import write_output

TEXT_FORMATS = ("mermaid", "dot", "plantuml")
FORMATS = (*TEXT_FORMATS, "svg", "png")
_SUFFIXES = {".mmd": "mermaid", ".mermaid": "mermaid", ".dot": "dot", ".gv": "dot",
             ".puml": "plantuml", ".plantuml": "plantuml", ".svg": "svg", ".png": "png"}


def register(subparsers: Any) -> None:
    """Add the ``diagram`` subcommand."""
    parser = subparsers.add_parser(
        "diagram", help="draw a machine's state diagram",
        description="Draw a machine: states with their outputs, the initial state marked, one "
        "arrow per transition labelled with its guard (numbered in priority order where a state "
        "has several). Text formats need nothing else; svg and png run Graphviz 'dot'.")
    parser.add_argument("file", metavar="FILE", help="machine YAML file")
    parser.add_argument("--format", choices=FORMATS,
                        help="output format (default: from the -o suffix, else mermaid)")
    parser.add_argument("-o", "--output", metavar="OUT",
                        help="write to OUT instead of stdout (required for png)")
    parser.set_defaults(handler=handle)


def _format(args: argparse.Namespace) -> str:
    if args.format is not None:
        return str(args.format)
    if args.output is not None:
        return _SUFFIXES.get(os.path.splitext(args.output)[1].lower(), "mermaid")
    return "mermaid"


def handle(args: argparse.Namespace, console: Console) -> int:
    """Render the diagram to ``-o`` or stdout."""
    from ..errors import Diagnostic, Location, ScriptError
    from ..export.dot import render_dot
    from ..export.graph import from_machine
    from ..export.mermaid import render_mermaid
    from ..export.plantuml import render_plantuml
    from ..export.render import render_with_dot
    from ..loader import load_machine

    renderers = {"mermaid": render_mermaid, "dot": render_dot, "plantuml": render_plantuml}
    fmt = _format(args)
    if fmt == "png" and args.output is None:
        raise ScriptError([Diagnostic(E503, "--format png writes binary data and needs -o OUT",
                                      Location("--format"), hint="e.g. -o diagram.png")])
    graph = from_machine(load_machine(args.file))
    if fmt in renderers:
        data = renderers[fmt](graph).encode("utf-8")
    else:
        data = render_with_dot(render_dot(graph), "png" if fmt == "png" else "svg")
    write_output(data, args.output, console, [args.file])
    return EXIT_OK
