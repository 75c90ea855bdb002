"""fsm_engine.sim.binding: a robot file is read into wheels, body and sensors, and held against a
machine — every mismatch listed at its place in the robot file, before any tick runs."""

from __future__ import annotations

import dataclasses
import math

import pytest

from fsm_engine import load_machine, load_machine_text
from fsm_engine.codes import E604, E605, E606, E607, E608, E613
from fsm_engine.errors import ScriptError
from fsm_engine.model import Machine
from fsm_engine.sim.binding import check_binding, load_robot, load_robot_text, robot_for
from tests.machine_texts import small_machine
from tests.paths import MACHINES, ROOT

SHIPPED = ROOT / "fsm_engine" / "sim" / "robots" / "obstacle_avoider.yaml"
TEXT = SHIPPED.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def machine() -> Machine:
    return load_machine(MACHINES / "obstacle_avoider.yaml")


def problems(text: str, machine: Machine) -> list[tuple[str, int | None, str]]:
    with pytest.raises(ScriptError) as caught:
        check_binding(load_robot_text(text, "r.yaml"), machine)
    return [(d.code, d.location.line, d.message) for d in caught.value.diagnostics]


def test_the_shipped_robot_is_read_into_its_parts(machine: Machine) -> None:
    robot = robot_for(machine)
    assert robot.source == "robot obstacle_avoider"  # diagnostics name the shipped robot so
    assert load_robot(SHIPPED).source == str(SHIPPED)  # and a file by its path
    assert dataclasses.replace(load_robot(SHIPPED), source=robot.source) == robot
    assert (robot.body.radius, robot.body.wheel_base) == (0.1, 0.16)
    assert robot.left.output == "Left_motor"
    assert dict(robot.right.speeds) == {"Forward": 0.2, "Reverse": -0.2, "Stop": 0.0}
    (sensor,) = robot.sensors
    assert (sensor.input, sensor.obstacle, sensor.clear) == ("Obstacle_detector", 0, 1)
    assert sensor.cone.rays == 5
    assert (sensor.cone.range, sensor.cone.rays) == (0.25, 5)
    assert math.isclose(sensor.cone.width, math.radians(50))  # degrees in the file
    check_binding(robot, machine)  # fits: no error


def test_a_machine_without_a_shipped_robot_is_e604_naming_it() -> None:
    lamp = small_machine([("A", "B", "Button")], name="lamp")
    with pytest.raises(ScriptError) as caught:
        robot_for(lamp)
    (problem,) = caught.value.diagnostics
    assert problem.code == E604
    assert problem.message == "no simulated robot is shipped for machine 'lamp'"
    assert problem.location.file == "<lamp>"


def test_a_wheel_bound_to_an_unknown_output_is_e605_with_a_suggestion(machine: Machine) -> None:
    text = TEXT.replace("output: Left_motor", "output: Left_moter")
    with pytest.raises(ScriptError) as caught:
        check_binding(load_robot_text(text, "r.yaml"), machine)
    (problem,) = caught.value.diagnostics
    assert (problem.code, problem.location.line) == (E605, 13)
    assert problem.hint == "did you mean 'Left_motor'?"


def test_a_missing_or_extra_speed_is_e606(machine: Machine) -> None:
    missing = TEXT.replace("speeds: {Forward: 0.2, Reverse: -0.2, Stop: 0.0}   # m/s",
                           "speeds: {Forward: 0.2, Stop: 0.0}")
    assert problems(missing, machine) == [(E606, 13, "no speed for Left_motor = Reverse")]
    extra = TEXT.replace("speeds: {Forward: 0.2, Reverse: -0.2, Stop: 0.0}   # m/s",
                         "speeds: {Forward: 0.2, Reverse: -0.2, Stop: 0.0, Turbo: 9}")
    assert problems(extra, machine) == [(E606, 13, "Left_motor has no value Turbo")]


def test_a_sensor_on_an_unknown_input_or_with_foreign_raw_values(machine: Machine) -> None:
    unknown = TEXT.replace("  Obstacle_detector:", "  Bumper:")
    assert [p[0] for p in problems(unknown, machine)] == [E607]
    foreign = TEXT.replace("obstacle: 0 ", "obstacle: 7 ")
    assert problems(foreign, machine) == [
        (E608, 19, "obstacle: 7 is not a raw value of Obstacle_detector")]


def test_every_mismatch_is_listed_at_once(machine: Machine) -> None:
    text = (TEXT.replace("output: Left_motor", "output: Nope")
            .replace("output: Right_motor", "output: Nope2").replace("clear: 1", "clear: 5"))
    assert [p[0] for p in problems(text, machine)] == [E605, E605, E608]


def test_a_latched_input_cannot_be_simulated_yet() -> None:
    text = (MACHINES / "obstacle_avoider.yaml").read_text(encoding="utf-8").replace(
        "    default: 1\n", "    default: 1\n    latched: true\n", 1)
    latched = load_machine_text(text)
    assert [p[0] for p in problems(TEXT, latched)] == [E608]
    assert "latched" in problems(TEXT, latched)[0][2]


def test_a_robot_too_small_for_its_speed_is_e613_at_the_radius(machine: Machine) -> None:
    tiny = TEXT.replace("radius: 0.1 ", "radius: 0.000001 ")
    ((code, line, message),) = problems(tiny, machine)
    assert (code, line) == (E613, 9)
    assert message.startswith("radius 1e-06 m is too small for this robot's speed")
