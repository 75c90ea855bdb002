"""``fsm-engine check FILE...``: exact analysis of each machine, with witness scripts.

Exit status: 0 no error finding, 1 an error finding (or, with ``--strict``, a warning), 2 an
invalid file (or a machine past the analysis limits), 4 ``check`` itself failed: an unexpected
exception is a bug in fsm-engine, reported as ``internal error while checking FILE: ...`` and
never as exit 1, so CI can tell a crash from a finding. Every file is checked either way.
"""

from __future__ import annotations

import argparse
import time
from typing import TYPE_CHECKING, Any, TextIO

from ..codes import E520
from ._console import EXIT_FOUND, EXIT_INTERNAL, EXIT_INVALID, EXIT_OK, Console
from ._load import invalid_file_json, load_reporting

if TYPE_CHECKING:
    from pathlib import Path

    from ..analysis import Finding, Report
    from ..model import Machine

DEFAULT_LIMIT = 10
"""Findings of one code shown in text; the rest are counted (thousands of similar findings)."""

PROGRESS_AFTER_S = 1.0
"""A check that runs longer than this shows progress on stderr (on a terminal only)."""


def register(subparsers: Any) -> None:
    """Add the ``check`` subcommand."""
    parser = subparsers.add_parser(
        "check", help="prove reachability, determinism and liveness properties of machines",
        description="Explore every configuration each machine can reach over all input "
        "sequences and report unreachable states, dead transitions, traps, nondeterminism and "
        "more, each with a witness input script. Exit 0 without errors, 1 with an error "
        "finding (with --strict: or a warning), 2 for an invalid file, 4 if check itself failed "
        "(a bug).")
    parser.add_argument("files", nargs="+", metavar="FILE", help="machine YAML files")
    parser.add_argument("--rng", choices=("enabled", "disabled"), default="enabled",
                        help="enabled (default): every random value is possible; disabled: each "
                        "random source takes its disabled value")
    parser.add_argument("--format", choices=("text", "json", "github"), default="text",
                        help="text (default), json, or github: each finding as a GitHub "
                        "Actions ::error/::warning/::notice annotation")
    parser.add_argument("--witness-dir", metavar="DIR",
                        help="write each witness input script to DIR")
    parser.add_argument("--limit", type=_count, default=DEFAULT_LIMIT, metavar="N",
                        help=f"text: show at most N findings of each code (default "
                        f"{DEFAULT_LIMIT}; 0 shows all); JSON always lists every finding")
    parser.add_argument("--strict", action="store_true",
                        help="a warning fails too: exit 1 when any finding is a warning or an "
                        "error (info never fails; an internal failure stays exit 4)")
    parser.set_defaults(handler=handle)


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 0, not {text!r}")
    return value


def handle(args: argparse.Namespace, console: Console) -> int:
    """Check every file given; report all of them, not only the first bad one."""
    import json

    from ..analysis import TooLargeError
    from ..errors import FsmError

    console.github = args.format == "github"
    status = EXIT_OK
    documents: list[dict[str, Any]] = []
    for path in args.files:
        problems: list[Any] = []
        machine = load_reporting(path, console, problems)
        if machine is None:
            status = max(status, EXIT_INVALID)
            documents.append(invalid_file_json(path, problems))
            continue
        progress = _Progress(path, console.err)
        try:
            found = _check_one(machine, args, console, documents, progress)
        except TooLargeError as exc:
            progress.clear()
            console.diagnostics(exc.diagnostics)
            status = max(status, EXIT_INVALID)
            continue
        except (FsmError, OSError):
            # A bad file is the user's; a closed or full stdout (`check | head`) is the
            # terminal's: main() reports both as such, never as a bug of fsm-engine.
            progress.clear()
            raise
        except Exception as exc:
            progress.clear()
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


class _Progress:
    """A progress line on stderr for a check that takes more than a second, on a terminal only."""

    def __init__(self, path: str, stream: TextIO) -> None:
        self._path = path
        self._stream = stream
        isatty = getattr(stream, "isatty", None)
        self._enabled = bool(isatty and isatty())
        self._start = time.monotonic()
        self._shown = False

    def __call__(self, message: str) -> None:
        if self._enabled and time.monotonic() - self._start > PROGRESS_AFTER_S:
            self._stream.write(f"\r{self._path}: {message}\x1b[K")
            self._stream.flush()
            self._shown = True

    def clear(self) -> None:
        """Erase the progress line, if one was shown."""
        if self._shown:
            self._stream.write("\r\x1b[K")
            self._stream.flush()
            self._shown = False


def _check_one(machine: Machine, args: argparse.Namespace, console: Console,
               documents: list[dict[str, Any]], progress: _Progress) -> bool:
    """Analyse one machine and print (or collect) its report; whether it fails the check:
    an error finding, or with ``--strict`` a warning."""
    from pathlib import Path

    from ..analysis import analyse

    report = analyse(machine, args.rng, progress=progress)
    if args.witness_dir:
        progress("writing witnesses")
    paths = _write_witnesses(report, Path(args.witness_dir)) if args.witness_dir else {}
    if args.format == "json":
        progress("building witnesses")
        document = report.to_json()
        for finding_json, key in zip(document["findings"], range(len(report.findings)),
                                     strict=True):
            if key in paths:
                finding_json["witness"]["file"] = paths[key]
        documents.append(document)
        progress.clear()
    elif args.format == "github":
        progress.clear()
        _print_github(report, paths, console)
    else:
        progress.clear()
        _print_text(report, paths, console, args.limit)
    return report.has_errors or (args.strict and report.has_warnings)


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


def _print_text(report: Report, paths: dict[int, str], console: Console, limit: int) -> None:
    """The summary line, the first ``limit`` findings of each code (0: all), then counts."""
    machine = report.machine
    out = console.out
    out.write(f"{machine.source}: {machine.name} (rng {report.mode}): {len(report.reachable)} of "
              f"{len(machine.states)} states reachable, {len(report.dead)} dead transitions, "
              f"deterministic with the RNG disabled: {_determinism(report, 'disabled')}, "
              f"enabled: {_determinism(report, 'enabled')}; guards exclusive: "
              f"{_exclusive(report)}\n")
    shown: dict[str, int] = {}
    for position, finding in enumerate(report.findings):
        shown[finding.code] = shown.get(finding.code, 0) + 1
        if not limit or shown[finding.code] <= limit:
            _print_finding(finding, machine.source, paths.get(position), console)
    for code, count in shown.items():
        if limit and count > limit:
            out.write(f"{machine.source}: {count - limit:,} more {code} findings not shown "
                      f"({count:,} in all; --limit 0 or --format json lists every one)\n")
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
    repeat = ("" if not witness.cycle else " (its last tick repeats for ever)" if witness.cycle == 1
              else f" (its last {witness.cycle} ticks repeat for ever)")
    out.write(f"    witness: {witness.command(source, path or 'WITNESS.csv')}{repeat}\n")
    if path is None:
        for line in witness.csv_text().splitlines():
            out.write(f"      {line}\n")


def _print_github(report: Report, paths: dict[int, str], console: Console) -> None:
    from ._github import github_annotation

    source = report.machine.source
    for position, finding in enumerate(report.findings):
        message = finding.message
        witness = finding.witness if position in paths else None  # built only if written
        if witness is not None:  # a command the reader can run
            message += f"; witness: {witness.command(source, paths[position])}"
        console.out.write(github_annotation(finding.severity, finding.location, finding.code,
                                            message) + "\n")
    console.out.write(f"{source}: {len(report.findings)} findings\n")


def _determinism(report: Report, mode: str) -> str:
    """``yes``, or ``no`` and where random values decide (the run depends on the draws)."""
    if report.deterministic[mode]:
        return "yes"
    return f"no (random values decide in {', '.join(report.random_states[mode])})"


def _exclusive(report: Report) -> str:
    """Whether no two guards of a state ever hold at once, in the mode checked."""
    count = report.overlap_count[report.mode]
    declared = " (declared)" if report.machine.exclusive_guards else ""
    if not count:
        return "yes" + declared
    pairs = "1 overlap" if count == 1 else f"{count:,} overlaps"
    return f"no{declared}, the declared order decides {pairs}"
