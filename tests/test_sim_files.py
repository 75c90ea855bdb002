"""Arena and robot files: shipped ones load; broken ones fail at a line and column."""

from __future__ import annotations

from pathlib import Path

import pytest

from fsm_engine import load_machine
from fsm_engine.errors import ScriptError
from fsm_engine.sim import (
    check_binding,
    load_arena,
    load_arena_text,
    load_robot_text,
    robot_for,
    shipped_arenas,
)
from fsm_engine.sim.world import Box, Circle
from tests.paths import ROOT

MACHINE = ROOT / "machines" / "obstacle_avoider.yaml"

ROBOT = """\
format: 1
body: {radius: 0.1, wheel_base: 0.16}
wheels:
  left: {output: Left_motor, speeds: {Forward: 0.2, Reverse: -0.2, Stop: 0}}
  right: {output: Right_motor, speeds: {Forward: 0.2, Reverse: -0.2, Stop: 0}}
sensors:
  Obstacle_detector: {type: obstacle_cone, range: 0.25, cone: 50, rays: 5, obstacle: 0, clear: 1}
"""


def test_the_three_arenas_are_shipped_and_load() -> None:
    assert {"open", "corridor", "clutter"} <= set(shipped_arenas())
    clutter = load_arena("clutter")
    assert any(isinstance(o, Box) for o in clutter.obstacles)
    assert any(isinstance(o, Circle) for o in clutter.obstacles)
    assert load_arena("open").obstacles == ()


def test_an_arena_file_is_loaded_by_path(tmp_path: Path) -> None:
    path = tmp_path / "room.yaml"
    path.write_text("format: 1\nname: room\nsize: {width: 2, height: 1}\n"
                    "start: {x: 0.5, y: 0.5, heading: 90}\n", encoding="utf-8")
    arena = load_arena(path)
    assert (arena.name, arena.width, arena.height) == ("room", 2.0, 1.0)
    assert arena.start.heading == pytest.approx(1.5707963, abs=1e-6)


def test_an_unknown_arena_name_lists_the_shipped_ones() -> None:
    with pytest.raises(ScriptError) as caught:
        load_arena("kitchen")
    assert "clutter" in str(caught.value)


def test_a_schema_error_in_an_arena_names_line_and_column() -> None:
    text = "format: 1\nname: x\nsize: {width: 2, height: -1}\nstart: {x: 1, y: 0.5}\n"
    with pytest.raises(ScriptError) as caught:
        load_arena_text(text, "bad.yaml")
    (problem,) = caught.value.diagnostics
    assert (problem.location.file, problem.location.line) == ("bad.yaml", 3)
    assert problem.location.col is not None


def test_an_unknown_obstacle_kind_is_reported_at_its_key() -> None:
    text = ("format: 1\nname: x\nsize: {width: 2, height: 1}\nstart: {x: 1, y: 0.5}\n"
            "obstacles:\n  - {triangle: {x: 1, y: 1}}\n")
    with pytest.raises(ScriptError) as caught:
        load_arena_text(text, "bad.yaml")
    assert any(d.location.line == 6 and "triangle" in d.message
               for d in caught.value.diagnostics)


def test_broken_yaml_in_an_arena_is_a_script_error_with_a_position() -> None:
    with pytest.raises(ScriptError) as caught:
        load_arena_text("format: 1\nname: [x\n", "bad.yaml")
    assert caught.value.diagnostics[0].location.line is not None


def test_a_start_inside_an_obstacle_is_refused() -> None:
    text = ("format: 1\nname: x\nsize: {width: 2, height: 1}\nstart: {x: 1, y: 0.5}\n"
            "obstacles:\n  - {box: {x: 1, y: 0.5, width: 0.4, height: 0.4}}\n")
    with pytest.raises(ScriptError) as caught:
        load_arena_text(text, "bad.yaml")
    assert caught.value.diagnostics[0].code == "E603"
    assert caught.value.diagnostics[0].location.line == 4


def test_the_shipped_robot_fits_the_obstacle_avoider() -> None:
    machine = load_machine(MACHINE)
    check_binding(robot_for(machine), machine)


def test_a_robot_file_binds_by_name_and_is_checked_against_the_machine() -> None:
    machine = load_machine(MACHINE)
    check_binding(load_robot_text(ROBOT, "robot.yaml"), machine)
    wrong = (ROBOT.replace("output: Left_motor", "output: Left_wheel")
             .replace("Reverse: -0.2, Stop: 0}}\nsensors", "Stop: 0}}\nsensors")
             .replace("obstacle: 0", "obstacle: 2"))
    with pytest.raises(ScriptError) as caught:
        check_binding(load_robot_text(wrong, "robot.yaml"), machine)
    codes = sorted(d.code for d in caught.value.diagnostics)
    assert codes == ["E605", "E606", "E608"]
    assert all(d.location.line is not None for d in caught.value.diagnostics)


def test_a_misspelled_arena_name_gets_a_did_you_mean() -> None:
    with pytest.raises(ScriptError) as caught:
        load_arena("coridor")
    assert caught.value.diagnostics[0].hint == "did you mean 'corridor'?"
