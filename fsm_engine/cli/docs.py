"""``fsm-engine docs FILE... -o DIR``: write one docs page (+ SVG) per machine, or ``--check``.

``--check`` needs no Graphviz: a page must equal what would be generated, byte for byte, and
its SVG must carry the stamp of the current DOT source (layout coordinates differ between
Graphviz versions and installed fonts, so they are not compared). Each page lists the findings
of :func:`fsm_engine.analysis.analyse`, as ``fsm-engine check`` reports them.
"""

from __future__ import annotations

import argparse
from typing import Any

from ._console import Console


def register(subparsers: Any) -> None:
    """Add the ``docs`` subcommand."""
    parser = subparsers.add_parser(
        "docs", help="generate (or --check) the machines' documentation pages",
        description="Write DIR/<name>.md and DIR/<name>.svg for each machine FILE, and "
        "DIR/index.md linking them; a page shows DIR/<name>.simulation.svg (from fsm-engine "
        "simulate) when it exists. With --check, write nothing and exit 1 if any of "
        "those files is missing or differs from what would be generated.")
    parser.add_argument("files", nargs="+", metavar="FILE", help="machine YAML files")
    parser.add_argument("-o", "--output", metavar="DIR", default="docs/machines",
                        help="directory for the pages (default: docs/machines)")
    parser.add_argument("--check", action="store_true",
                        help="compare with the files in DIR instead of writing them")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Generate the pages, or check them."""
    from ._docspages import generate

    return generate(args, console)
