"""The MkDocs site builds with --strict and shows the machine diagram without any network."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

from tests.export_tools import ROOT, require, svg_texts


def test_site_builds_offline_with_the_svg_diagram(tmp_path: Path) -> None:
    require(importlib.util.find_spec("mkdocs") is not None
            and importlib.util.find_spec("material") is not None,
            "mkdocs-material (pip install -e '.[docs]')")
    site = tmp_path / "site"
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir",
                           str(site)], cwd=ROOT, capture_output=True, text=True, timeout=120,
                          check=False, env={"NO_MKDOCS_2_WARNING": "1", "PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr
    page = (site / "machines/obstacle_avoider/index.html").read_text("utf-8")
    images = re.findall(r'<img [^>]*src="([^"]+\.svg)"', page)
    assert images == ["../obstacle_avoider.svg"]
    svg = (site / "machines/obstacle_avoider/" / images[0]).resolve().read_bytes()
    assert "Turn_left" in svg_texts(svg)
    # Nothing the page loads comes from elsewhere: no remote scripts, styles or fonts, and no
    # Mermaid block that would make Material fetch mermaid.js.
    assert not re.search(r'<(script|link|img)[^>]+(src|href)="https?://', page)
    assert 'class="mermaid"' not in page
    assert "fonts.googleapis" not in page
