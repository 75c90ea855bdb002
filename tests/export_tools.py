"""Helpers for the exporter tests: the real parsers (Graphviz, PlantUML, Mermaid under node),
and Hypothesis strategies for labels full of characters that formats give a meaning to.

A missing tool fails the test in CI (CI=true, where .ci/run installs it) and skips it, with a
reason naming what to install, elsewhere.
"""

from __future__ import annotations

import html
import json
import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from typing import Any

import pytest
from hypothesis import strategies as st

from fsm_engine.export.graph import Edge, Graph, Node, one_line
from tests.paths import ROOT

MERMAID_SCRIPT = ROOT / "tests" / "js" / "parse_mermaid.mjs"
SVG_NS = "{http://www.w3.org/2000/svg}"


def require(available: bool, what: str) -> None:
    """Fail in CI, skip elsewhere, when a tool the test needs is missing."""
    if available:
        return
    if os.environ.get("CI") == "true":
        pytest.fail(f"{what} is missing, but .ci/run installs it")
    pytest.skip(f"{what} is not installed (CI installs it; see .ci/run)")


def require_mermaid() -> None:
    """node and tests/js/node_modules (``npm ci --prefix tests/js``)."""
    require(shutil.which("node") is not None, "node")
    require((ROOT / "tests/js/node_modules/mermaid").is_dir()
            and (ROOT / "tests/js/node_modules/jsdom").is_dir(),
            "the mermaid and jsdom npm packages (npm ci --prefix tests/js)")


def svg_texts(svg: bytes | str) -> list[str]:
    """Every ``<text>`` element's content in an SVG, XML-unescaped by the XML parser."""
    # Graphviz output made by the test itself, not untrusted input.
    root = ET.fromstring(svg if isinstance(svg, bytes) else svg.encode("utf-8"))  # noqa: S314
    return ["".join(t.itertext()) for t in root.iter(f"{SVG_NS}text")]


def render_dot_svg(dot_text: str) -> bytes:
    """``dot -Tsvg`` of ``dot_text``; the test fails if dot does."""
    require(shutil.which("dot") is not None, "Graphviz dot (apt-get install graphviz)")
    done = subprocess.run(["dot", "-Tsvg"], input=dot_text.encode("utf-8"),
                          capture_output=True, timeout=60, check=False)
    assert done.returncode == 0, done.stderr.decode()
    return done.stdout


def render_plantuml_svgs(texts: list[str]) -> list[list[str]]:
    """Render several PlantUML diagrams in one Java start; each one's SVG text contents."""
    require(shutil.which("plantuml") is not None, "PlantUML (apt-get install plantuml)")
    done = subprocess.run(["plantuml", "-tsvg", "-pipe", "-charset", "UTF-8"],
                          input="".join(texts).encode("utf-8"), capture_output=True,
                          timeout=120, check=False)
    output = done.stdout.decode("utf-8")
    svgs = output.split("<?xml")[1:]
    assert len(svgs) == len(texts), output[:2000]
    for text, svg in zip(texts, svgs, strict=True):
        assert "An error has occured" not in svg, text
    assert done.returncode == 0, done.stderr.decode("utf-8", "replace")[:2000]
    return [[html.unescape(t) for t in re.findall(r"<text[^>]*>([^<]*)</text>", s)] for s in svgs]


class MermaidParser:
    """One long-lived node process running tests/js/parse_mermaid.mjs."""

    def __init__(self) -> None:
        self.process = subprocess.Popen(
            ["node", str(MERMAID_SCRIPT)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            text=True, encoding="utf-8")

    def parse(self, text: str) -> dict[str, Any]:
        """What Mermaid understood of ``text`` (see the script's header)."""
        assert self.process.stdin is not None
        assert self.process.stdout is not None
        self.process.stdin.write(json.dumps(text) + "\n")
        self.process.stdin.flush()
        line = self.process.stdout.readline()
        assert line, "the mermaid parser process died"
        result: dict[str, Any] = json.loads(line)
        return result

    def close(self) -> None:
        """Stop the process."""
        assert self.process.stdin is not None
        assert self.process.stdout is not None
        self.process.stdin.close()
        self.process.wait(timeout=30)
        self.process.stdout.close()


# Characters with a meaning in at least one format, plus non-ASCII letters.
_ALPHABET = [*"aZ09 _-.:;\"'<>&|#%{}[]()\\/=!*~`$@^?+,\t\n", "é", "ß", "Ω", "ж", "名"]
labels = st.text(st.sampled_from(_ALPHABET), min_size=1, max_size=16).map(one_line).filter(bool)
"""Non-empty one-line labels; one_line, as the graph builder does, because no format keeps
newlines or runs of spaces in a one-line label."""


@st.composite
def graphs(draw: st.DrawFn) -> Graph:
    """A small graph whose every name, output value, guard and action is a drawn label; some
    are Mealy graphs (outputs on edges and on the initial arrow)."""
    count = draw(st.integers(1, 3))
    nodes = tuple(
        Node(key=f"s{i}", name=draw(labels), description="", initial=i == 0,
             outputs=tuple((f"o{j}", draw(labels)) for j in range(draw(st.integers(0, 2)))))
        for i in range(count))
    pairs = draw(st.lists(st.tuples(st.integers(0, count - 1), st.integers(0, count - 1)),
                          min_size=1, max_size=3))
    mealy = draw(st.booleans())
    sets = st.lists(st.tuples(labels, labels), max_size=2 if mealy else 0).map(tuple)
    edges = tuple(Edge(source=nodes[a], target=nodes[b], guard=draw(labels), priority=1,
                       siblings=1, description="", outputs=draw(sets),
                       actions=tuple(draw(st.lists(labels, max_size=2)))) for a, b in pairs)
    return Graph(name=draw(labels), description="", nodes=nodes, edges=edges,
                 initial_outputs=draw(sets))
