"""Robot files with range and line sensors: loaded by type, and held against the machine: a
range sensor feeds a number input whose unit is a length and whose range holds every reading
(S36: E617, E615, E616), a line sensor reports raw values of a bool input (E617, E608)."""

from __future__ import annotations

import math

import pytest

from fsm_engine import load_machine_text
from fsm_engine.errors import ScriptError
from fsm_engine.sim import check_binding, load_robot_text, robot_for
from fsm_engine.sim.binding import LineBinding, RangeBinding
from fsm_engine.sim.sensor import Cone
from tests.machine_texts import LINE_FOLLOWER, LINE_ROBOT, sonar_with_range

SONAR_ROBOT = """\
format: 1
body: {radius: 0.1, wheel_base: 0.16}
wheels:
  left: {output: Left_motor, speeds: {Forward: 0.2, Slow: 0.1, Reverse: -0.2, Stop: 0}}
  right: {output: Right_motor, speeds: {Forward: 0.2, Slow: 0.1, Reverse: -0.2, Stop: 0}}
sensors:
  Distance: {type: range, max: MAX}
"""


def problems(machine_text_or_machine: object, robot_text: str) -> list[str]:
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
    (problem,) = problems(sonar_with_range(unit, low, high), SONAR_ROBOT.replace("MAX", most))
    assert problem.startswith(f"robot.yaml:7:3: {code} {shown}")


def test_e617_a_range_sensor_on_a_bool_input_and_a_line_sensor_on_a_number_input() -> None:
    on_bool = LINE_ROBOT.replace("Left_eye: {type: line, forward: 0.07, left: 0.02, on_line: 1, "
                                 "off_line: 0}", "Left_eye: {type: range, max: 1}")
    assert problems(LINE_FOLLOWER, on_bool)[0].startswith(
        "robot.yaml:7:3: E617 input Left_eye is a bool input; a distance sensor feeds a number "
        "input")
    on_number = SONAR_ROBOT.replace("{type: range, max: MAX}",
                                    "{type: line, forward: 0.1, on_line: 1, off_line: 0}")
    assert problems(sonar_with_range(), on_number) == [
        "robot.yaml:7:3: E617 input 'Distance' is a number input; a line sensor reports one of "
        "two raw values (feed a number input with a sensor of type: range (a distance))"]


def test_e608_a_line_sensor_value_that_is_not_a_raw_value() -> None:
    assert problems(LINE_FOLLOWER, LINE_ROBOT.replace("on_line: 1, off_line: 0}",
                                                      "on_line: 1, off_line: 2}", 1)) == [
        "robot.yaml:7:3: E608 off_line: 2 is not a raw value of Left_eye (raw values: 0, 1)"]


def test_a_range_sensor_is_refused_keys_of_the_other_types() -> None:
    with pytest.raises(ScriptError) as caught:
        load_robot_text(SONAR_ROBOT.replace("max: MAX}", "max: 2, obstacle: 0}"), "robot.yaml")
    assert "unknown property 'obstacle' in sensors.Distance" in str(caught.value)
