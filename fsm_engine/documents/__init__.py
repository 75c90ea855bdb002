"""The one document pipeline every user file goes through.

``source`` (bounded, non-blocking, UTF-8, editor line numbers) → ``strict_yaml`` (strict YAML
with positions; LibYAML when present) → ``schema`` (the shipped JSON Schema of the kind, errors
in the E1xx words) → the kind's own semantic checks, which live with the kind (the loader for
machines, :mod:`fsm_engine.wiring`, :mod:`fsm_engine.sim`, the CSV reader, the trace reader).
:func:`read_document` runs the first three for a YAML kind. ``shipped`` finds the files that
come with fsm-engine.

Imports errors, codes and expr only; never the loader, interpreter, cli or exporters.
"""

from __future__ import annotations

import os

from ..errors import document_error
from .schema import SCHEMA_KINDS, load_schema, schema_diagnostics, schema_validator
from .shipped import shipped_file, shipped_names
from .source import (
    KINDS,
    MAX_BYTES,
    LineIndex,
    Source,
    decode_source,
    limit_for,
    paused_gc,
    read_source,
    size_limit,
    text_source,
)
from .strict_yaml import (
    HAVE_LIBYAML,
    MAX_DEPTH,
    DataPath,
    ScalarInfo,
    YamlDocument,
    read_yaml_bytes,
    read_yaml_file,
    read_yaml_source,
    read_yaml_text,
    resolve_scalar,
)

__all__ = [
    "HAVE_LIBYAML",
    "KINDS",
    "MAX_BYTES",
    "MAX_DEPTH",
    "SCHEMA_KINDS",
    "DataPath",
    "LineIndex",
    "ScalarInfo",
    "Source",
    "YamlDocument",
    "check_schema",
    "decode_source",
    "limit_for",
    "load_schema",
    "paused_gc",
    "read_document",
    "read_source",
    "read_yaml_bytes",
    "read_yaml_file",
    "read_yaml_source",
    "read_yaml_text",
    "resolve_scalar",
    "schema_diagnostics",
    "schema_validator",
    "shipped_file",
    "shipped_names",
    "size_limit",
    "text_source",
]


def check_schema(doc: YamlDocument, kind: str) -> YamlDocument:
    """``doc`` if it passes the shipped schema of ``kind``.

    Raises:
        DocumentError: every schema problem, in the E1xx words.
    """
    found = schema_diagnostics(doc, kind)
    if found:
        raise document_error(kind, found)
    return doc


def read_document(path: str | os.PathLike[str], kind: str, *,
                  max_bytes: int | None = None) -> YamlDocument:
    """Read a YAML file of ``kind`` strictly and check it against its shipped schema.

    Raises:
        DocumentError: every YAML or schema problem (a ``MachineError`` for a machine file).
    """
    return check_schema(read_yaml_file(path, kind, max_bytes=max_bytes), kind)
