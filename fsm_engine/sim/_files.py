"""Reading the simulator's YAML files (arenas, robots) through the document pipeline.

The same bounded reader, strict YAML and schema wording as every user file; each problem is a
:class:`~fsm_engine.errors.ScriptError` whose ``kind`` is ``"arena"`` or ``"robot"``. Shipped
files are found by :func:`fsm_engine.documents.shipped_file`. Never imports the interpreter or
the cli.
"""

from __future__ import annotations

import os

from ..documents import (
    DataPath,
    YamlDocument,
    check_schema,
    read_document,
    read_yaml_bytes,
    shipped_file,
)
from ..errors import Diagnostic

__all__ = ["problem", "read_checked", "read_shipped", "read_user_file"]


def read_checked(data: bytes, source: str, kind: str) -> YamlDocument:
    """Read ``data`` strictly and check it against ``schemas/<kind>.schema.json``.

    Raises:
        ScriptError: with every YAML and schema problem, each at its line and column.
    """
    return check_schema(read_yaml_bytes(data, source, kind), kind)


def read_user_file(path: str | os.PathLike[str], kind: str) -> YamlDocument:
    """Read and schema-check the user's ``kind`` file at ``path`` (bounded, regular files only).

    Raises:
        ScriptError: it cannot be read or breaks the schema; every problem is listed.
    """
    return read_document(path, kind)


def read_shipped(relative: str, source: str, kind: str) -> YamlDocument:
    """Read and schema-check a file shipped with fsm-engine, e.g. ``arenas/clutter.yaml``."""
    return read_checked(shipped_file(relative).read_bytes(), source, kind)


def problem(doc: YamlDocument, code: str, message: str, path: DataPath,
            hint: str | None = None) -> Diagnostic:
    """A diagnostic at the value ``path`` of ``doc``."""
    return Diagnostic(code, message, doc.value_location(path), hint=hint)
