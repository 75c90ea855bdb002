"""Where the CLI writes, and how it writes errors."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TextIO

from ..errors import Diagnostic

EXIT_OK = 0
EXIT_FOUND = 1
EXIT_INVALID = 2
EXIT_RUN_FAILED = 3
EXIT_INTERNAL = 4
"""A command failed inside fsm-engine (a bug, not a finding): never confused with 1."""


@dataclass
class Console:
    """The two streams a command writes to."""

    out: TextIO
    err: TextIO

    def error(self, message: str) -> None:
        """``fsm-engine: error: message`` on stderr."""
        self.err.write(f"fsm-engine: error: {message}\n")

    def diagnostics(self, diagnostics: Iterable[Diagnostic]) -> None:
        """One ``file:line:col: CODE message (hint)`` line per diagnostic on stderr."""
        for diagnostic in diagnostics:
            self.err.write(f"{diagnostic}\n")
