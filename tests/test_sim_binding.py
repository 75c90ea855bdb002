"""fsm_engine.sim.binding: a robot file is read into wheels, body and sensors, and held against a
machine — every mismatch listed at its place in the robot file, before any tick runs. Range
and line sensors: a range sensor feeds a number input whose unit is a length and whose range
holds every reading (S36: E617, E615, E616), a line sensor reports raw values of a bool input
(E617, E608)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from fsm_engine import load_machine, load_machine_text
from fsm_engine.codes import E604, E605, E606, E607, E608, E613
from fsm_engine.errors import ScriptError
from fsm_engine.model import Machine
from fsm_engine.sim.binding import (
    LineBinding,
    RangeBinding,
    check_binding,
    load_robot,
    load_robot_text,
    robot_for,
)
from fsm_engine.sim.sensor import Cone
from tests.machine_texts import LINE_FOLLOWER, LINE_ROBOT, small_machine, sonar_with_range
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


def test_an_unknown_output_or_input_names_the_machine_and_what_it_has(machine: Machine) -> None:
    def diagnostic(text: str) -> tuple[str, str, str | None]:
        with pytest.raises(ScriptError) as caught:
            check_binding(load_robot_text(text, "r.yaml"), machine)
        (problem,) = caught.value.diagnostics
        return problem.code, problem.message, problem.hint

    assert diagnostic(TEXT.replace("output: Left_motor", "output: Xyzzy")) == (
        E605, "machine 'obstacle_avoider' has no output 'Xyzzy'",
        "outputs: Left_motor, Right_motor")
    assert diagnostic(TEXT.replace("  Obstacle_detector:", "  Bumper:")) == (
        E607, "machine 'obstacle_avoider' has no input 'Bumper'", "inputs: Obstacle_detector")
    assert diagnostic(TEXT.replace("  Obstacle_detector:", "  Obstacle_detectr:")) == (
        E607, "machine 'obstacle_avoider' has no input 'Obstacle_detectr'",
        "did you mean 'Obstacle_detector'?")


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


def test_a_latched_input_is_simulated() -> None:
    """S35 (tests/test_sim_robot_io.py): the simulation latches, so the binding takes it."""
    text = (MACHINES / "obstacle_avoider.yaml").read_text(encoding="utf-8").replace(
        "    default: 1\n", "    default: 1\n    latched: true\n", 1)
    latched = load_machine_text(text)
    assert latched.input("Obstacle_detector").latched
    check_binding(load_robot_text(TEXT), latched)


def test_a_robot_too_small_for_its_speed_is_e613_at_the_radius(machine: Machine) -> None:
    tiny = TEXT.replace("radius: 0.1 ", "radius: 0.000001 ")
    ((code, line, message),) = problems(tiny, machine)
    assert (code, line) == (E613, 9)
    assert message.startswith("radius 1e-06 m is too small for this robot's speed")


# -- range and line sensors --------------------------------------------------------------------

SONAR_ROBOT = """\
format: 1
body: {radius: 0.1, wheel_base: 0.16}
wheels:
  left: {output: Left_motor, speeds: {Forward: 0.2, Slow: 0.1, Reverse: -0.2, Stop: 0}}
  right: {output: Right_motor, speeds: {Forward: 0.2, Slow: 0.1, Reverse: -0.2, Stop: 0}}
sensors:
  Distance: {type: range, max: MAX}
"""


def sensor_problems(machine_text_or_machine: object, robot_text: str) -> list[str]:
    machine = (load_machine_text(machine_text_or_machine, "m.yaml")
               if isinstance(machine_text_or_machine, str) else machine_text_or_machine)
    with pytest.raises(ScriptError) as caught:
        check_binding(load_robot_text(robot_text, "robot.yaml"), machine)  # type: ignore[arg-type]
    return [str(d) for d in caught.value.diagnostics]


def test_the_shipped_sonar_robot_fits_the_sonar_avoider() -> None:
    machine = sonar_with_range()
    robot = robot_for(machine)
    check_binding(robot, machine)
    (sensor,) = robot.sensors
    assert sensor == RangeBinding("Distance", Cone(4.0, math.radians(30), 7), near=0.2)


def test_a_range_sensor_defaults_to_one_ray_and_a_line_sensor_to_the_centre_line() -> None:
    (sensor,) = load_robot_text(SONAR_ROBOT.replace("MAX", "2")).sensors
    assert sensor == RangeBinding("Distance", Cone(2.0, 0.0, 1))
    robot = load_robot_text(LINE_ROBOT.replace(", left: -0.02", ""))
    assert robot.sensors[1] == LineBinding("Right_eye", 0.07, 0.0, 1, 0)
    check_binding(load_robot_text(LINE_ROBOT), load_machine_text(LINE_FOLLOWER))


@pytest.mark.parametrize(("unit", "low", "high", "most", "code", "shown"), [
    ("lux", 0, 400, "4", "E615", "input Distance has unit 'lux', which is not a length"),
    ("cm", 0, 400, "5", "E616", "the sensor reads 0 to 500 cm, but Distance's range is [0, 400]"),
    ("cm", 5, 400, "4", "E616", "the sensor reads 0 to 400 cm, but Distance's range is [5, 400]"),
    ("mm", 0, 400, "4", "E616", "the sensor reads 0 to 4000 mm, but Distance's range is [0, 400]"),
])
def test_s36_a_range_sensor_must_fit_its_number_input(unit: str, low: int, high: int, most: str,
                                                      code: str, shown: str) -> None:
    (problem,) = sensor_problems(sonar_with_range(unit, low, high),
                                 SONAR_ROBOT.replace("MAX", most))
    assert problem.startswith(f"robot.yaml:7:3: {code} {shown}")


def test_e617_a_range_sensor_on_a_bool_input_and_a_line_sensor_on_a_number_input() -> None:
    on_bool = LINE_ROBOT.replace("Left_eye: {type: line, forward: 0.07, left: 0.02, on_line: 1, "
                                 "off_line: 0}", "Left_eye: {type: range, max: 1}")
    assert sensor_problems(LINE_FOLLOWER, on_bool)[0].startswith(
        "robot.yaml:7:3: E617 input Left_eye is a bool input; a distance sensor feeds a number "
        "input")
    on_number = SONAR_ROBOT.replace("{type: range, max: MAX}",
                                    "{type: line, forward: 0.1, on_line: 1, off_line: 0}")
    assert sensor_problems(sonar_with_range(), on_number) == [
        "robot.yaml:7:3: E617 input 'Distance' is a number input; a line sensor reports one of "
        "two raw values (feed a number input with a sensor of type: range (a distance))"]


def test_e608_a_line_sensor_value_that_is_not_a_raw_value() -> None:
    assert sensor_problems(LINE_FOLLOWER, LINE_ROBOT.replace("on_line: 1, off_line: 0}",
                                                      "on_line: 1, off_line: 2}", 1)) == [
        "robot.yaml:7:3: E608 off_line: 2 is not a raw value of Left_eye (raw values: 0, 1)"]


def test_a_range_sensor_is_refused_keys_of_the_other_types() -> None:
    with pytest.raises(ScriptError) as caught:
        load_robot_text(SONAR_ROBOT.replace("max: MAX}", "max: 2, obstacle: 0}"), "robot.yaml")
    assert "unknown property 'obstacle' in sensors.Distance" in str(caught.value)
