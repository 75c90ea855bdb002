"""fsm_engine.sim.arena: arenas by shipped name or by path, built into the world's geometry; an
unknown name is E612 located at the name itself (never at a command-line option), a start
inside an obstacle E603; lines drawn on the floor load as polylines (a closed one loops back),
and one that leaves the walls is E621 at its point. (Reading errors common to every file kind:
tests/test_sim_files.py.)"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from fsm_engine.codes import E603, E612
from fsm_engine.errors import ScriptError
from fsm_engine.sim.arena import (
    DEFAULT_ARENA,
    LINE_WIDTH,
    load_arena,
    load_arena_text,
    shipped_arenas,
)
from fsm_engine.sim.world import Box, Circle, Line
from tests.paths import ROOT

ARENAS = ROOT / "fsm_engine" / "sim" / "arenas"

SMALL = """\
format: 1
name: small
size: {width: 2, height: 1}
start: {x: 0.5, y: 0.5, heading: 90}
obstacles:
  - {box: {x: 1.2, y: 0.1, width: 0.3, height: 0.2}}
  - {circle: {x: 1.7, y: 0.7, radius: 0.1}}
"""


def test_the_shipped_arenas_are_the_files_in_the_arenas_folder() -> None:
    assert shipped_arenas() == tuple(sorted(path.stem for path in ARENAS.glob("*.yaml")))
    assert DEFAULT_ARENA in shipped_arenas()


def test_an_arena_is_built_into_its_geometry_with_the_heading_in_radians() -> None:
    arena = load_arena_text(SMALL, "small.yaml")
    assert (arena.name, arena.width, arena.height, arena.source) == ("small", 2.0, 1.0,
                                                                     "small.yaml")
    assert arena.obstacles == (Box(1.2, 0.1, 0.3, 0.2), Circle(1.7, 0.7, 0.1))
    assert (arena.start.x, arena.start.y) == (0.5, 0.5)
    assert math.isclose(arena.start.heading, math.pi / 2)
    assert arena.description == ""


def test_a_shipped_name_and_its_file_give_the_same_arena() -> None:
    by_name = load_arena("corridor")
    by_path = load_arena(ARENAS / "corridor.yaml")
    assert by_name.obstacles == by_path.obstacles
    assert by_name.start == by_path.start
    assert by_name.source == "arena corridor"
    assert by_path.source == str(ARENAS / "corridor.yaml")


def test_a_path_that_looks_like_a_file_is_read_as_one(tmp_path: Path) -> None:
    (tmp_path / "open").write_text(SMALL, encoding="utf-8")
    assert load_arena(tmp_path / "open").name == "small"  # a path, though a shipped name


def test_an_unknown_name_is_e612_located_at_the_name_not_at_an_option() -> None:
    with pytest.raises(ScriptError) as caught:
        load_arena("clutterr")
    (problem,) = caught.value.diagnostics
    assert problem.code == E612
    assert str(problem) == ("clutterr: E612 no shipped arena called 'clutterr' "
                            "(did you mean 'clutter'?)")
    assert not problem.location.file.startswith("-")


def test_an_unknown_name_far_from_every_arena_lists_the_shipped_ones() -> None:
    with pytest.raises(ScriptError) as caught:
        load_arena("kitchen")
    assert caught.value.diagnostics[0].hint == (
        f"shipped: {', '.join(shipped_arenas())}; or give the path of an arena file")


def test_a_very_long_unknown_name_is_clipped_in_the_message() -> None:
    with pytest.raises(ScriptError) as caught:
        load_arena("x" * 500)
    (problem,) = caught.value.diagnostics
    assert len(problem.location.file) == 40
    assert len(problem.message) < 100


def test_a_start_inside_an_obstacle_is_e603_at_the_start() -> None:
    text = SMALL.replace("start: {x: 0.5, y: 0.5", "start: {x: 1.7, y: 0.7")  # the circle
    with pytest.raises(ScriptError) as caught:
        load_arena_text(text, "small.yaml")
    (problem,) = caught.value.diagnostics
    assert (problem.code, problem.location.line) == (E603, 4)
    assert problem.location.path == ("start",)
    outside = SMALL.replace("start: {x: 0.5, y: 0.5", "start: {x: 2.5, y: 0.5")
    with pytest.raises(ScriptError, match="outside the walls"):
        load_arena_text(outside, "small.yaml")


# -- lines drawn on the floor ------------------------------------------------------------------

ROOM = "format: 1\nname: room\nsize: {width: 2, height: 1}\nstart: {x: 0.5, y: 0.5}\n"


def test_a_line_is_a_polyline_with_a_width_and_a_closed_one_loops() -> None:
    arena = load_arena_text(ROOM + "lines:\n  - {points: [[0.2, 0.2], [1.8, 0.2]], width: 0.05}\n"
                            "  - {points: [[0.2, 0.8], [1.0, 0.8], [1.0, 0.5]], closed: true}\n")
    assert arena.lines == (
        Line(((0.2, 0.2), (1.8, 0.2)), 0.05),
        Line(((0.2, 0.8), (1.0, 0.8), (1.0, 0.5), (0.2, 0.8)), LINE_WIDTH))
    assert load_arena_text(ROOM).lines == ()


def test_the_shipped_track_is_one_closed_loop() -> None:
    (loop,) = load_arena("track").lines
    assert loop.points[0] == loop.points[-1]
    assert loop.width == 0.02


def test_e621_a_line_point_outside_the_walls_is_refused_at_that_point() -> None:
    text = ROOM + "lines:\n  - points: [[0.2, 0.2], [2.5, 0.2], [1, -0.1]]\n"
    with pytest.raises(ScriptError) as caught:
        load_arena_text(text, "room.yaml")
    assert [str(d) for d in caught.value.diagnostics] == [
        "room.yaml:6:26: E621 line point (2.5, 0.2) is outside the walls (0 to 2, 0 to 1) "
        "(a line is drawn on the floor inside the arena)",
        "room.yaml:6:38: E621 line point (1, -0.1) is outside the walls (0 to 2, 0 to 1) "
        "(a line is drawn on the floor inside the arena)"]


@pytest.mark.parametrize(("lines", "shown"), [
    ("[{points: [[0.2, 0.2]]}]", "lines[0].points needs at least 2 items"),
    ("[{points: [[0.2, 0.2, 3], [1, 1]]}]", "lines[0].points[0]"),
    ("[{points: [[0.2, 0.2], [1, 1]], width: 0}]", "lines[0].width"),
    ("[{points: [[0.2, 0.2], [1, 1]], colour: red}]", "unknown property 'colour'"),
])
def test_a_malformed_line_is_a_schema_error_at_its_place(lines: str, shown: str) -> None:
    with pytest.raises(ScriptError) as caught:
        load_arena_text(ROOM + f"lines: {lines}\n", "room.yaml")
    shown_all = "\n".join(str(d) for d in caught.value.diagnostics)
    assert "room.yaml:5:" in shown_all
    assert shown in shown_all
