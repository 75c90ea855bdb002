"""The MkDocs site builds with --strict offline: the machine diagram is a legible SVG linked to
its full size, search works from local files, and the API reference documents every public name."""

from __future__ import annotations

import importlib
import importlib.util
import json
import re
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree as ET

import pytest

from tests.export_tools import SVG_NS, require, svg_texts
from tests.paths import ROOT

COLUMN_PX = 700  # the docs' content column, as the issue measured it (Material: ~690 px)
SMALLEST_LABEL_PX = 10
REFERENCED_MODULES = ["fsm_engine", "fsm_engine.providers", "fsm_engine.analysis",
                      "fsm_engine.export", "fsm_engine.realtime", "fsm_engine.trace",
                      "fsm_engine.replay", "fsm_engine.sim", "fsm_engine.wiring",
                      "fsm_engine.gpio", "fsm_engine.testing", "fsm_engine.codes"]


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The site, built once for the module, with no network and a bare PATH."""
    for module, what in (("mkdocs", "mkdocs"), ("material", "mkdocs-material"),
                         ("mkdocstrings_handlers.python", "mkdocstrings[python]")):
        require(importlib.util.find_spec(module.split(".")[0]) is not None
                and importlib.util.find_spec(module) is not None,
                f"{what} (pip install -e '.[docs]')")
    target = tmp_path_factory.mktemp("site")
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir",
                           str(target)], cwd=ROOT, capture_output=True, text=True, timeout=300,
                          check=False, env={"NO_MKDOCS_2_WARNING": "1", "PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr
    return target


def machine_page(site: Path) -> str:
    return (site / "machines/obstacle_avoider/index.html").read_text("utf-8")


def test_site_builds_offline_with_the_svg_diagram(site: Path) -> None:
    page = machine_page(site)
    images = re.findall(r'<img [^>]*src="([^"]+\.svg)"', page)
    assert images == ["../obstacle_avoider.svg", "../obstacle_avoider.simulation.svg"]
    svg = (site / "machines/obstacle_avoider/" / images[0]).resolve().read_bytes()
    assert "Turn_left" in svg_texts(svg)
    picture = (site / "machines/obstacle_avoider/" / images[1]).resolve().read_bytes()
    assert "obstacle_avoider in arena clutter, seed 1, 120 s" in svg_texts(picture)
    # Nothing the page loads comes from elsewhere: no remote scripts, styles or fonts, and no
    # Mermaid block that would make Material fetch mermaid.js.
    assert not re.search(r'<(script|link|img)[^>]+(src|href)="https?://', page)
    assert 'class="mermaid"' not in page
    assert "fonts.googleapis" not in page


def _px(length: str) -> float:
    """A CSS/SVG length in px (Graphviz writes pt; 1 pt = 4/3 px)."""
    number = float(re.sub(r"[a-z]+$", "", length))
    return number * 4 / 3 if length.endswith("pt") else number


def test_the_machine_diagram_is_legible_at_the_column_width_and_links_to_full_size(
    site: Path,
) -> None:
    page = machine_page(site)
    assert re.search(r'<a href="\.\./obstacle_avoider\.svg"><img [^>]*src="\.\./obstacle_avoider'
                     r'\.svg"', page), "the diagram should link to the full-size SVG"
    svg = ET.fromstring((site / "machines/obstacle_avoider.svg").read_bytes())  # noqa: S314 - ours
    width_px = _px(svg.attrib["width"])
    # An <img> wider than the column is scaled down to it (max-width: 100%), never up.
    scale = min(1.0, COLUMN_PX / width_px)
    sizes = [_px(text.attrib["font-size"] + "pt") for text in svg.iter(f"{SVG_NS}text")]
    assert sizes, "the SVG has no labels"
    assert min(sizes) * scale >= SMALLEST_LABEL_PX, (
        f"{width_px:.0f} px wide: its smallest label renders at {min(sizes) * scale:.1f} px")


def test_search_is_on_and_runs_from_local_files(site: Path) -> None:
    index = json.loads((site / "search/search_index.json").read_text("utf-8"))
    locations = {doc["location"] for doc in index["docs"]}
    assert "machines/obstacle_avoider/" in locations
    assert any("Move_forward" in doc["text"] for doc in index["docs"])
    workers = list((site / "assets/javascripts/workers").glob("search.*.js"))
    assert workers, "Material's search worker is not in the built site"
    assert 'data-md-component="search"' in machine_page(site)


@pytest.mark.parametrize("module_name", REFERENCED_MODULES)
def test_the_api_reference_documents_every_public_name(site: Path, module_name: str) -> None:
    page = (site / "reference/index.html").read_text("utf-8")
    anchors = set(re.findall(r'id="(fsm_engine[\w.]*)"', page))
    module = importlib.import_module(module_name)
    missing = [name for name in module.__all__ if f"{module_name}.{name}" not in anchors]
    assert missing == [], f"reference.md does not document {module_name}: {missing}"


def test_the_schemas_are_published_where_their_id_points(site: Path) -> None:
    for schema in sorted((ROOT / "schemas").glob("*.schema.json")):
        published = site / "schemas" / schema.name
        assert published.read_bytes() == schema.read_bytes()
        schema_id = json.loads(schema.read_text("utf-8"))["$id"]
        assert schema_id.endswith(f"/en/stable/schemas/{schema.name}")


def test_the_api_reference_shows_no_raw_sphinx_roles_and_links_them(site: Path) -> None:
    page = (site / "reference/index.html").read_text("utf-8")
    assert not re.search(r":(class|func|meth|mod|attr|exc|data|obj):<code>", page)
    assert ('<a href="#fsm_engine.providers.InputProvider"><code>InputProvider</code></a>'
            in page)
