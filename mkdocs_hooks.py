"""MkDocs hooks: publish the packaged JSON Schemas at their ``$id`` (``<site>/schemas/…``).

Each schema's ``$id`` is ``https://robot-fsm-engine.readthedocs.io/en/stable/schemas/NAME``;
copying ``schemas/`` into the built site makes that address serve the file once the site is
published, so a ``$schema`` URL in a machine file works without a local copy.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

SCHEMAS = Path(__file__).resolve().parent / "schemas"


def on_post_build(config: Any, **_: Any) -> None:
    """Copy every ``schemas/*.schema.json`` to ``<site_dir>/schemas/``."""
    target = Path(config["site_dir"]) / "schemas"
    target.mkdir(parents=True, exist_ok=True)
    for schema in sorted(SCHEMAS.glob("*.schema.json")):
        shutil.copyfile(schema, target / schema.name)
