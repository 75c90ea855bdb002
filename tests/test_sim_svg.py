"""fsm_engine.sim.svg: the scene as a standalone SVG — well-formed, scaled to fit, y flipped,
one polyline per stroke, markers and legend, text escaped; the arena's lines under the path."""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET

from fsm_engine.sim.scene import Scene, build_scene
from fsm_engine.sim.summary import summarize
from fsm_engine.sim.svg import render_svg
from fsm_engine.sim.world import Line
from tests.export_tools import SVG_NS
from tests.sim_runs import hand_run


def scene() -> Scene:
    run = hand_run()
    return build_scene(run, summarize(run))


def parsed(text: str) -> ET.Element:
    return ET.fromstring(text)  # noqa: S314 - our own output


def test_the_svg_is_well_formed_with_title_and_subtitle() -> None:
    root = parsed(render_svg(scene()))
    assert root.tag == f"{SVG_NS}svg"
    assert root.findtext(f"{SVG_NS}title") == "obstacle_avoider in arena small, seed 1, 0.7 s"
    texts = [t.text or "" for t in root.iter(f"{SVG_NS}text")]
    assert "0.3 m driven, 1 collisions, 1 obstacles seen, 0 s stuck" in texts
    assert "Start  0.2 s (29 %)" in texts  # a legend line


def test_each_stroke_is_one_polyline_in_its_colour_with_y_flipped() -> None:
    the_scene = scene()
    root = parsed(render_svg(the_scene))
    lines = list(root.iter(f"{SVG_NS}polyline"))
    assert [line.get("stroke") for line in lines] == [s.colour for s in the_scene.strokes]
    # A 3 m x 2 m arena scaled to fit 760 x 540 px: 253.3 px per metre; x from the 24 px margin,
    # y from the top (74 px) down, so the arena's y = 1 m is 1 m above its bottom edge.
    first = lines[0].get("points", "").split()
    assert first[0] == f"{24 + 760 / 3:.1f},{74 + (2 - 1) * 760 / 3:.1f}"
    assert len(first) == 3


def test_spots_collisions_start_and_end_are_drawn() -> None:
    text = render_svg(scene())
    root = parsed(text)
    circles = list(root.iter(f"{SVG_NS}circle"))
    assert sum(c.get("r") == "3.2" and c.get("fill") != "#555" for c in circles) == 2  # spots
    assert sum(c.get("fill") == "#ffe600" for c in circles) == 1 + 1  # collision + legend
    labels = [t.text for t in root.iter(f"{SVG_NS}text")]
    assert labels.count("start") == 1
    assert labels.count("end") == 1
    assert "1 m (grid lines every metre)" in labels


def test_titles_are_escaped() -> None:
    hostile = dataclasses.replace(scene(), title="<script>&", subtitle="a < b")
    text = render_svg(hostile)
    assert "<script>" not in text
    assert parsed(text).findtext(f"{SVG_NS}title") == "<script>&"


def test_the_picture_is_deterministic() -> None:
    assert render_svg(scene()) == render_svg(scene())


def test_the_arena_lines_are_drawn_under_the_path_at_their_width() -> None:
    lined = dataclasses.replace(scene(), lines=(Line(((0.2, 0.2), (1.0, 0.2), (1.0, 0.8)), 0.05),))
    text = render_svg(lined)
    root = parsed(text)
    (tape,) = [p for p in root.iter(f"{SVG_NS}polyline") if p.get("class") == "line"]
    assert len(tape.get("points", "").split()) == 3
    assert float(tape.get("stroke-width", "0")) > 1
    assert text.index("class='line'") < text.index("<g fill='none'")  # the path is on top
    assert "class='line'" not in render_svg(scene())
