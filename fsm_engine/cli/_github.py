"""GitHub Actions workflow commands: a diagnostic or finding as an ``::error ...::`` line, which
GitHub shows as an annotation on the file and line of the pull request."""

from __future__ import annotations

from ..errors import Location, Severity

_LEVELS = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "notice"}


def _escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(text: str) -> str:
    return _escape_data(text).replace(":", "%3A").replace(",", "%2C")


def github_annotation(severity: Severity, location: Location, code: str, message: str) -> str:
    """``::error file=F,line=L,col=C::CODE message`` (``::warning`` / ``::notice`` alike)."""
    properties = [f"file={_escape_property(location.file)}"]
    if location.line is not None:
        properties.append(f"line={location.line}")
        if location.col is not None:
            properties.append(f"col={location.col}")
    return f"::{_LEVELS[severity]} {','.join(properties)}::{_escape_data(f'{code} {message}')}"
