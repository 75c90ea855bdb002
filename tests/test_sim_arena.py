"""Arena files with lines drawn on the floor: loaded as polylines (a closed one loops back),
and a line that leaves the walls is refused at its point (E621)."""

from __future__ import annotations

import pytest

from fsm_engine.errors import ScriptError
from fsm_engine.sim import load_arena, load_arena_text
from fsm_engine.sim.arena import LINE_WIDTH
from fsm_engine.sim.world import Line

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
