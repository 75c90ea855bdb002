"""Reading the simulator's YAML files (arenas, robots): strict YAML, then their JSON Schema.

The same strict reader and schema-error wording as machine files, but every problem is a
:class:`~fsm_engine.errors.ScriptError`: these are not machine files. Imports the YAML reader,
the schema helpers and the loader's schema translation; never the interpreter or the cli.
"""

from __future__ import annotations

from pathlib import Path

from ..codes import E601
from ..errors import Diagnostic, Location, MachineError, ScriptError
from ..loader import schema_diagnostics
from ..schema import schema_validator
from ..yamlread import DataPath, YamlDocument, read_yaml_bytes

__all__ = ["problem", "read_bytes", "read_checked"]


def read_checked(data: bytes, source: str, schema: str) -> YamlDocument:
    """Read ``data`` strictly and check it against ``schemas/<schema>.schema.json``.

    Raises:
        ScriptError: with every YAML and schema problem, each at its line and column.
    """
    try:
        doc = read_yaml_bytes(data, source)
    except MachineError as exc:
        raise ScriptError(exc.diagnostics) from exc
    found = schema_diagnostics(doc, schema_validator(schema))
    if found:
        raise ScriptError(found)
    return doc


def read_bytes(path: str | Path, what: str) -> bytes:
    """The bytes of a user file; a :class:`ScriptError` (E601) naming it if it cannot be read."""
    try:
        return Path(path).read_bytes()
    except OSError as exc:
        raise ScriptError([Diagnostic(E601, f"cannot read the {what} file: {exc.strerror}",
                                      Location(str(path)))]) from exc


def problem(doc: YamlDocument, code: str, message: str, path: DataPath,
            hint: str | None = None) -> Diagnostic:
    """A diagnostic at the value ``path`` of ``doc``."""
    return Diagnostic(code, message, doc.value_location(path), hint=hint)
