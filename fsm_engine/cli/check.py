"""``fsm-engine check FILE...``: exact analysis of each machine, with witness scripts.

Exit status: 0 no error finding, 1 an error finding, 2 an invalid file (or a machine past the
analysis limits), 4 ``check`` itself failed: an unexpected exception is a bug in fsm-engine,
reported as ``internal error while checking FILE: ...`` and never as exit 1, so CI can tell
a crash from a finding. Every file is checked either way.
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path
from typing import Any

from ..analysis import Finding, Report, analyse
from ..errors import Diagnostic, FsmError, Location, ScriptError
from ..model import Machine
from ._console import EXIT_FOUND, EXIT_INTERNAL, EXIT_INVALID, EXIT_OK, Console
from .validate import load_reporting


def register(subparsers: Any) -> None:
    """Add the ``check`` subcommand."""
    parser = subparsers.add_parser(
        "check", help="prove reachability, determinism and liveness properties of machines",
        description="Explore every configuration each machine can reach over all input "
        "sequences and report unreachable states, dead transitions, traps, nondeterminism and "
        "more, each with a witness input script. Exit 0 without errors, 1 with an error "
        "finding, 2 for an invalid file, 4 if check itself failed (a bug).")
    parser.add_argument("files", nargs="+", metavar="FILE", help="machine YAML files")
    parser.add_argument("--rng", choices=("enabled", "disabled"), default="enabled",
                        help="enabled (default): every random value is possible; disabled: each "
                        "random source takes its disabled value")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="text (default) or json")
    parser.add_argument("--witness-dir", metavar="DIR",
                        help="write each witness input script to DIR")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Check every file given; report all of them, not only the first bad one."""
    status = EXIT_OK
    documents: list[dict[str, Any]] = []
    for path in args.files:
        machine = load_reporting(path, console)
        if machine is None:
            status = EXIT_INVALID
            continue
        try:
            found = _check_one(machine, args, console, documents)
        except FsmError:
            raise
        except Exception as exc:
            console.error(f"internal error while checking {path}: {type(exc).__name__}: {exc} "
                          "(a bug in fsm-engine: please report it with the machine file)")
            status = EXIT_INTERNAL
            continue
        if found and status == EXIT_OK:
            status = EXIT_FOUND
    if args.format == "json" and documents:
        shown = documents[0] if len(args.files) == 1 else documents
        console.out.write(json.dumps(shown, indent=2) + "\n")
    return status


def _check_one(machine: Machine, args: argparse.Namespace, console: Console,
               documents: list[dict[str, Any]]) -> bool:
    """Analyse one machine and print (or collect) its report; whether it has an error."""
    report = analyse(machine, args.rng)
    paths = _write_witnesses(report, Path(args.witness_dir)) if args.witness_dir else {}
    if args.format == "json":
        document = report.to_json()
        for finding_json, key in zip(document["findings"], range(len(report.findings)),
                                     strict=True):
            if key in paths:
                finding_json["witness"]["file"] = paths[key]
        documents.append(document)
    else:
        _print_text(report, paths, console)
    return report.has_errors


def _write_witnesses(report: Report, directory: Path) -> dict[int, str]:
    """Write each finding's witness CSV; return the file written per finding position."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ScriptError([Diagnostic("E520", f"cannot create witness directory: {exc.strerror}",
                                      Location(str(directory)))]) from exc
    stem = re.sub(r"[^A-Za-z0-9_.-]", "_", report.machine.name)
    written: dict[int, str] = {}
    for position, finding in enumerate(report.findings):
        if finding.witness is None:
            continue
        path = directory / f"{stem}-{position + 1:02d}-{finding.code}.csv"
        try:
            path.write_text(finding.witness.csv_text(), encoding="utf-8")
        except OSError as exc:
            raise ScriptError([Diagnostic("E520", f"cannot write witness: {exc.strerror}",
                                          Location(str(path)))]) from exc
        written[position] = str(path)
    return written


def _print_text(report: Report, paths: dict[int, str], console: Console) -> None:
    machine = report.machine
    out = console.out
    deterministic = report.deterministic
    out.write(f"{machine.source}: {machine.name} (rng {report.mode}): {len(report.reachable)} of "
              f"{len(machine.states)} states reachable, {len(report.dead)} dead transitions, "
              f"deterministic with the RNG disabled: {_yes(deterministic['disabled'])}, "
              f"enabled: {_yes(deterministic['enabled'])}\n")
    for position, finding in enumerate(report.findings):
        _print_finding(finding, machine.source, paths.get(position), console)
    counts = {s: sum(f.severity.value == s for f in report.findings)
              for s in ("error", "warning", "info")}
    out.write(f"{machine.source}: {counts['error']} errors, {counts['warning']} warnings, "
              f"{counts['info']} info\n")


def _print_finding(finding: Finding, source: str, path: str | None, console: Console) -> None:
    out = console.out
    out.write(f"{finding.location}: {finding.severity.value} {finding.code} {finding.message}\n")
    witness = finding.witness
    if witness is None:
        return
    out.write(f"    witness: {witness.command(source, path or 'WITNESS.csv')}\n")
    if path is None:
        for line in witness.csv_text().splitlines():
            out.write(f"      {line}\n")


def _yes(flag: bool) -> str:
    return "yes" if flag else "no"
