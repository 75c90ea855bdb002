"""MkDocs hooks: publish the packaged JSON Schemas at their ``$id`` (``<site>/schemas/…``), and
turn the Sphinx roles docstrings use into code (and links) on the generated API reference.

Each schema's ``$id`` is ``https://robot-fsm-engine.readthedocs.io/en/stable/schemas/NAME``;
copying ``schemas/`` into the built site makes that address serve the file once the site is
published, so a ``$schema`` URL in a machine file works without a local copy.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from typing import Any

SCHEMAS = Path(__file__).resolve().parent / "schemas"
# mkdocstrings renders ``:class:`~a.b.C``` as the role's name and then <code>~a.b.C</code>
# (``:meth:`text <a.b.c>``` as <code>text &lt;a.b.c&gt;</code>).
_ROLE = re.compile(r":(?:class|func|meth|mod|attr|exc|data|obj):"
                   r"<code>(~?)([\w.]+)(?: &lt;([\w.]+)&gt;)?</code>")


def on_page_content(html: str, **_: Any) -> str:
    """``:class:`~fsm_engine.x.Y``` → ``Y`` as code, linked when the page documents it."""
    anchors = set(re.findall(r'id="([\w.]+)"', html))

    def replace(match: re.Match[str]) -> str:
        tilde, target = match[1], match[3] or match[2]
        shown = match[2].rsplit(".", 1)[-1] if tilde else match[2]
        code = f"<code>{shown}</code>"
        return f'<a href="#{target}">{code}</a>' if target in anchors else code

    return _ROLE.sub(replace, html)


def on_post_build(config: Any, **_: Any) -> None:
    """Copy every ``schemas/*.schema.json`` to ``<site_dir>/schemas/``."""
    target = Path(config["site_dir"]) / "schemas"
    target.mkdir(parents=True, exist_ok=True)
    for schema in sorted(SCHEMAS.glob("*.schema.json")):
        shutil.copyfile(schema, target / schema.name)
