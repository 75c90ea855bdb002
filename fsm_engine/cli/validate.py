"""``fsm-engine validate FILE...``: load each machine and report every problem."""

from __future__ import annotations

import argparse
from typing import Any

from ._console import EXIT_INVALID, EXIT_OK, Console
from ._load import invalid_file_json, load_reporting


def register(subparsers: Any) -> None:
    """Add the ``validate`` subcommand."""
    parser = subparsers.add_parser(
        "validate",
        help="check machine files against the format",
        description="Load each machine file; exit 0 if all are valid, else print every "
        "problem as file:line:col: CODE message and exit 2.",
    )
    parser.add_argument("files", nargs="+", metavar="FILE", help="machine YAML files")
    parser.add_argument("--format", choices=("text", "json", "github"), default="text",
                        help="text (default); json: one object per file, in a list, on stdout "
                        "(problems still go to stderr too); github: each problem as a GitHub "
                        "Actions ::error file=...,line=...,col=...:: annotation on stdout")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Validate every file given; report all of them, not only the first bad one."""
    console.github = args.format == "github"
    status = EXIT_OK
    documents: list[dict[str, Any]] = []
    for path in args.files:
        problems: list[Any] = []
        machine = load_reporting(path, console, problems)
        if machine is None:
            status = EXIT_INVALID
            documents.append(invalid_file_json(path, problems))
            continue
        documents.append({"file": path, "valid": True, "machine": machine.name,
                          "states": len(machine.states),
                          "transitions": len(machine.transitions), "diagnostics": []})
        if args.format == "text":
            console.info(f"{path}: ok ({machine.name}: {len(machine.states)} states, "
                         f"{len(machine.transitions)} transitions)")
    if args.format == "json":
        import json

        console.out.write(json.dumps(documents, indent=2, ensure_ascii=False) + "\n")
    return status
