"""Where the JSON Schemas used to live; kept so existing imports work.

Use :mod:`fsm_engine.documents` (``load_schema``, ``schema_validator``, ``shipped_file``).
"""

from __future__ import annotations

from .documents.schema import load_schema, schema_validator
from .documents.shipped import shipped_file

__all__ = ["SCHEMA_FILE", "load_schema", "schema_validator", "shipped_file"]

SCHEMA_FILE = "schemas/machine.schema.json"
"""Where the machine schema is, relative to the shipped data root."""
