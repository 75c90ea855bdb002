"""``fsm-engine check FILE...``: exact analysis of each machine, with witness scripts.

Exit status: 0 no error finding, 1 an error finding, 2 an invalid file (or a machine past the
analysis limits), 4 ``check`` itself failed: an unexpected exception is a bug in fsm-engine,
reported as ``internal error while checking FILE: ...`` and never as exit 1, so CI can tell
a crash from a finding. Every file is checked either way.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from ..codes import E520
from ._console import EXIT_FOUND, EXIT_INTERNAL, EXIT_INVALID, EXIT_OK, Console
from ._load import invalid_file_json, load_reporting

if TYPE_CHECKING:
    from pathlib import Path

    from ..analysis import Finding, Report
    from ..model import Machine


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
    parser.add_argument("--format", choices=("text", "json", "github"), default="text",
                        help="text (default), json, or github: each finding as a GitHub "
                        "Actions ::error/::warning/::notice annotation")
    parser.add_argument("--witness-dir", metavar="DIR",
                        help="write each witness input script to DIR")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace, console: Console) -> int:
    """Check every file given; report all of them, not only the first bad one."""
    import json

    from ..errors import FsmError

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
    from pathlib import Path

    from ..analysis import analyse

    report = analyse(machine, args.rng)
    paths = _write_witnesses(report, Path(args.witness_dir)) if args.witness_dir else {}
    if args.format == "json":
        document = report.to_json()
        for finding_json, key in zip(document["findings"], range(len(report.findings)),
                                     strict=True):
            if key in paths:
                finding_json["witness"]["file"] = paths[key]
        documents.append(document)
    elif args.format == "github":
        _print_github(report, paths, console)
    else:
        _print_text(report, paths, console)
    return report.has_errors


def _write_witnesses(report: Report, directory: Path) -> dict[int, str]:
    """Write each finding's witness CSV; return the file written per finding position."""
    import re

    from ..errors import Diagnostic, Location, ScriptError
    from ..output import refuse_input, write_output_file

    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ScriptError([Diagnostic(E520, f"cannot create witness directory: {exc.strerror}",
                                      Location(str(directory)))]) from exc
    stem = re.sub(r"[^A-Za-z0-9_.-]", "_", report.machine.name)
    written: dict[int, str] = {}
    for position, finding in enumerate(report.findings):
        if finding.witness is None:
            continue
        path = directory / f"{stem}-{position + 1:02d}-{finding.code}.csv"
        refuse_input(path, [report.machine.source], "witness")
        write_output_file(path, finding.witness.csv_text().encode("utf-8"))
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


def _print_github(report: Report, paths: dict[int, str], console: Console) -> None:
    from ._github import github_annotation

    source = report.machine.source
    for position, finding in enumerate(report.findings):
        message = finding.message
        if finding.witness is not None and position in paths:  # a command the reader can run
            message += f"; witness: {finding.witness.command(source, paths[position])}"
        console.out.write(github_annotation(finding.severity, finding.location, finding.code,
                                            message) + "\n")
    console.out.write(f"{source}: {len(report.findings)} findings\n")
