"""Loading the machine files a command is given, reporting each bad one and going on."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ._console import Console

if TYPE_CHECKING:
    from ..errors import Diagnostic
    from ..model import Machine


def load_reporting(path: str, console: Console,
                   problems: list[Diagnostic] | None = None) -> Machine | None:
    """The machine in ``path``, or ``None`` after printing every problem it has, so that a
    command given several files goes on to the next one.

    Args:
        path: the machine file.
        console: where the problems are printed (stderr).
        problems: if given, the problems are also appended to it (for JSON output).
    """
    from ..errors import MachineError
    from ..loader import load_machine

    try:
        return load_machine(path)
    except MachineError as exc:
        console.diagnostics(exc.diagnostics)
        if problems is not None:
            problems.extend(exc.diagnostics)
        return None


def diagnostic_json(diagnostic: Diagnostic) -> dict[str, Any]:
    """A diagnostic as JSON, in the shape of ``check --format json``'s findings (plus hint)."""
    where = diagnostic.location
    return {"severity": diagnostic.severity.value, "code": diagnostic.code,
            "message": diagnostic.message,
            "location": {"file": where.file, "line": where.line, "col": where.col,
                         "path": where.json_path},
            "hint": diagnostic.hint}


def invalid_file_json(path: str, diagnostics: list[Diagnostic]) -> dict[str, Any]:
    """The JSON object for a file that did not load: its name and every problem."""
    return {"file": path, "valid": False,
            "diagnostics": [diagnostic_json(d) for d in diagnostics]}
