"""Where the strict YAML reader used to live; kept so existing imports work.

Use :mod:`fsm_engine.documents` (the reader is :mod:`fsm_engine.documents.strict_yaml`).
"""

from __future__ import annotations

from .documents.source import MAX_BYTES
from .documents.strict_yaml import (
    MAX_DEPTH,
    DataPath,
    ScalarInfo,
    YamlDocument,
    read_yaml_bytes,
    read_yaml_file,
    read_yaml_text,
    resolve_scalar,
)

__all__ = ["MAX_DEPTH", "MAX_FILE_BYTES", "DataPath", "ScalarInfo", "YamlDocument",
           "read_yaml_bytes", "read_yaml_file", "read_yaml_text", "resolve_scalar"]

MAX_FILE_BYTES = MAX_BYTES["machine"]
"""The machine file limit (see :data:`fsm_engine.documents.MAX_BYTES`)."""
