"""Where the CLI writes, and how it writes errors."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TextIO

from ..errors import Diagnostic
from ._github import github_annotation

EXIT_OK = 0
EXIT_FOUND = 1
EXIT_INVALID = 2
EXIT_RUN_FAILED = 3
EXIT_INTERNAL = 4
"""A command failed inside fsm-engine (a bug, not a finding): never confused with 1."""


@dataclass
class Console:
    """The two streams a command writes to, and how diagnostics are written.

    Attributes:
        github: write diagnostics as GitHub Actions annotations on ``out`` (``--format
            github``) instead of ``file:line:col`` lines on ``err``.
        quiet: drop the messages that only say all went well (``ok``, ``wrote``, summaries;
            ``--quiet``), never the data asked for or a problem.
    """

    out: TextIO
    err: TextIO
    github: bool = False
    quiet: bool = False

    def info(self, message: str) -> None:
        """``message`` on stdout, unless ``--quiet``."""
        if not self.quiet:
            self.out.write(message + "\n")

    def error(self, message: str) -> None:
        """``fsm-engine: error: message`` on stderr."""
        self.err.write(f"fsm-engine: error: {message}\n")

    def diagnostics(self, diagnostics: Iterable[Diagnostic]) -> None:
        """One ``file:line:col: CODE message (hint)`` line per diagnostic on stderr; with
        :attr:`github`, one ``::error file=…,line=…,col=…::`` line each on stdout."""
        for diagnostic in diagnostics:
            if self.github:
                message = diagnostic.message + (f" ({diagnostic.hint})" if diagnostic.hint else "")
                self.out.write(github_annotation(diagnostic.severity, diagnostic.location,
                                                 diagnostic.code, message) + "\n")
            else:
                self.err.write(f"{diagnostic}\n")
