"""``fsm-engine table FILE``: the spec's two tables, regenerated from the machine file."""

from __future__ import annotations

import argparse
from typing import Any

from ._console import EXIT_OK, Console

TABLES = ("all", "states", "transitions")


def register(subparsers: Any) -> None:
    """Add the ``table`` subcommand."""
    parser = subparsers.add_parser(
        "table", help="print the state and transition tables",
        description="Print the machine's two tables: state -> outputs, and from -> to -> rule "
        "(transitions in priority order). With --format csv and --table all, the two CSV "
        "tables are separated by one empty line.")
    parser.add_argument("file", metavar="FILE", help="machine YAML file")
    parser.add_argument("--format", choices=("markdown", "csv"), default="markdown",
                        help="markdown (default) or csv")
    parser.add_argument("--table", choices=TABLES, default="all",
                        help="which table: all (default), states or transitions")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Print the chosen tables to stdout."""
    from ..export.markdown import render_csv, render_markdown, state_table, transition_table
    from ..loader import load_machine

    machine = load_machine(args.file)
    render = render_csv if args.format == "csv" else render_markdown
    tables = []
    if args.table in ("all", "states"):
        tables.append(state_table(machine))
    if args.table in ("all", "transitions"):
        tables.append(transition_table(machine))
    console.out.write("\n".join(render(table) for table in tables))
    return EXIT_OK
