"""Structured errors: where a problem is, what it is, and what to do about it.

This module imports nothing from the rest of fsm_engine; every other module may import it.

Exception tree (every class fsm-engine raises on purpose; each defined where it is raised)::

    FsmError                           root of everything fsm-engine raises on purpose
    ├── DocumentError(ValueError)      a user file or option is invalid; carries every
    │   │                              Diagnostic and the file's ``kind``
    │   ├── MachineError               a machine file (kind "machine")
    │   │   └── TooLargeError          analysis.explore: the machine is past a limit of the
    │   │                              analysis
    │   └── ScriptError                any other user file (wiring, arena, robot, input script,
    │       │                          trace) or a command-line option
    │       └── OutputError            output: an output file cannot be written, or would
    │                                  overwrite an input
    ├── ExpressionSyntaxError(ValueError)  expr.syntax: a guard's or an action's text is
    │   │                              not in its language; ``problem`` says where and why
    │   ├── GuardSyntaxError           expr.parser: a guard's text is not a guard
    │   └── ActionSyntaxError          expr.action: an action's text is not NAME = EXPR
    ├── DurationError(ValueError)      expr.parser: a duration's text is not a duration
    ├── RenderError                    export.render: Graphviz failed to draw a diagram
    │   └── DotMissingError            export.render: Graphviz ``dot`` is not installed
    ├── PngUnavailableError            sim.png: PNG output needs an optional dependency
    └── RunError(RuntimeError)         a failure while a machine runs
        ├── ProviderError              a provider raised, or returned a value outside its domain
        └── VariableRangeError         actions: an action would leave a variable's range (S22)
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from enum import Enum
from typing import Protocol

__all__ = [
    "Diagnostic",
    "DocumentError",
    "FsmError",
    "Location",
    "MachineError",
    "ProviderError",
    "RunError",
    "ScriptError",
    "Severity",
    "clip",
    "did_you_mean",
    "document_error",
    "file_order",
    "listed",
    "lone_surrogate",
]

PathPart = str | int


class Severity(str, Enum):
    """How bad a diagnostic is."""

    ERROR = "error"
    WARNING = "warning"
    INFO = "info"


@dataclass(frozen=True, slots=True)
class Location:
    """A place in a user file: 1-based line and column, and the data path inside the document."""

    file: str
    line: int | None = None
    col: int | None = None
    path: tuple[PathPart, ...] = ()

    def __str__(self) -> str:
        parts = [self.file]
        if self.line is not None:
            parts.append(str(self.line))
            if self.col is not None:
                parts.append(str(self.col))
        return ":".join(parts)

    @property
    def json_path(self) -> str:
        """The data path as ``$.states.Start.outputs`` / ``$.transitions[2]``."""
        text = "$"
        for part in self.path:
            text += f"[{part}]" if isinstance(part, int) else f".{part}"
        return text


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One problem found in a user file, with a stable code and an optional hint."""

    code: str
    message: str
    location: Location
    severity: Severity = Severity.ERROR
    hint: str | None = None

    def __str__(self) -> str:
        text = f"{self.location}: {self.code} {self.message}"
        if self.hint:
            text += f" ({self.hint})"
        return text


class _Placed(Protocol):
    @property
    def code(self) -> str: ...

    @property
    def location(self) -> Location: ...


def file_order(item: _Placed) -> tuple[int, int, str]:
    """Sort key for diagnostics and findings: by line, then column, then code."""
    return (item.location.line or 0, item.location.col or 0, item.code)


def listed(items: Iterable[object], most: int = 8) -> str:
    """``"0, 1, 2, ..., 400 (401 values)"``: items for a message, the middle left out when
    there are more than ``most``, so a domain of hundreds of values stays one short line."""
    shown = [str(item) for item in items]
    if len(shown) <= most:
        return ", ".join(shown)
    return ", ".join([*shown[: most - 1], "...", shown[-1]]) + f" ({len(shown)} values)"


def clip(text: str, limit: int = 40) -> str:
    """``text`` cut to ``limit`` characters (ending in ``...``) for a message: a value shown
    in a diagnostic can be as long as the file it came from."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


_SURROGATE = re.compile("[\ud800-\udfff]")


def lone_surrogate(text: str) -> str | None:
    """The first lone surrogate in ``text`` (from a ``\\ud800`` escape in a YAML or JSON file),
    or ``None``. Such text cannot be printed or written as UTF-8, so readers refuse it."""
    found = _SURROGATE.search(text)
    return None if found is None else found.group()


_HINT_CHARS = 100
"""Longer words get no did-you-mean hint: difflib's cost grows with the product of lengths."""


def did_you_mean(word: object, options: Iterable[object]) -> str | None:
    """``"did you mean 'X'?"`` for the option closest to ``word``, or ``None``.

    Case-only differences count as closest ('Turn_Left' → 'Turn_left'): difflib alone finds
    'of' far from 'Off', which is a likely slip for a human. ``None`` when ``word`` is itself
    an option, or is not text.
    """
    if not isinstance(word, str) or len(word) > _HINT_CHARS:
        return None
    texts = [o for o in options if isinstance(o, str) and len(o) <= _HINT_CHARS]
    if word in texts:
        return None
    folded: dict[str, str] = {}
    for text in texts:
        folded.setdefault(text.casefold(), text)
    import difflib  # here, not at start-up: only a misspelling needs it

    close = difflib.get_close_matches(word.casefold(), list(folded), n=1, cutoff=0.6)
    return f"did you mean '{folded[close[0]]}'?" if close else None


def _summary(diagnostics: Sequence[Diagnostic]) -> str:
    if not diagnostics:
        return "no diagnostics"
    lines = [str(d) for d in diagnostics]
    return "\n".join(lines)


class FsmError(Exception):
    """Root of every error fsm-engine raises on purpose."""


class DocumentError(FsmError, ValueError):
    """A user file (or an option) is invalid: every problem found, and which kind of file.

    Raise it through :func:`document_error`, which picks the subclass callers catch.

    Attributes:
        diagnostics: every problem found, in file order.
        kind: ``"machine"``, ``"wiring"``, ``"arena"``, ``"robot"``, ``"script"`` (an input
            script), ``"trace"``, or ``"option"`` for a command-line option.
    """

    default_kind = "option"

    def __init__(self, diagnostics: Iterable[Diagnostic], kind: str | None = None) -> None:
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        self.kind: str = kind or self.default_kind
        super().__init__(_summary(self.diagnostics))


class MachineError(DocumentError):
    """A machine file is invalid. ``diagnostics`` lists every problem found, in file order."""

    default_kind = "machine"


class ScriptError(DocumentError):
    """An input script (CSV), a wiring, arena, robot or trace file, or an option is invalid."""


def document_error(kind: str, diagnostics: Iterable[Diagnostic]) -> DocumentError:
    """The error for a bad file of ``kind``: a :class:`MachineError` for a machine file, a
    :class:`ScriptError` (carrying ``kind``) for every other kind."""
    if kind == "machine":
        return MachineError(diagnostics)
    return ScriptError(diagnostics, kind)


class RunError(FsmError, RuntimeError):
    """A machine could not go on running."""


class ProviderError(RunError):
    """A provider raised, or returned a value outside the declared domain.

    Attributes:
        provider: which provider failed (``"inputs"``, ``"random"``, ``"clock"`` …).
        tick: the tick being computed when it failed.
    """

    def __init__(self, message: str, *, provider: str, tick: int) -> None:
        self.provider = provider
        self.tick = tick
        super().__init__(f"tick {tick}: {provider} provider: {message}")
