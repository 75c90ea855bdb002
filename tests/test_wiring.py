"""Wiring pins: gpiozero's board_info.to_gpio() resolves every pin name when gpiozero is
installed (one physical pin under two names is caught; a pin gpiozero refuses is E614); without
gpiozero, BCM numbers and GPIO/BCM names are still checked and validation still works. Number
inputs need a sensor that fits them (E615-E617, E619), and motor speeds name moving values
(E618)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from fsm_engine import Machine, ScriptError, load_machine
from fsm_engine import wiring as wiring_module
from fsm_engine.wiring import (
    AnalogWiring,
    DistanceWiring,
    MotorWiring,
    load_wiring,
    pin_key,
    pin_problem,
)
from tests.machine_texts import sonar_with_range
from tests.paths import ROOT

ACTIONS = "actions: {Forward: forward, Reverse: backward, Stop: stop}"


@pytest.fixture(scope="module")
def robot() -> Machine:
    return load_machine(ROOT / "machines" / "obstacle_avoider.yaml")


@pytest.fixture
def without_gpiozero(monkeypatch: pytest.MonkeyPatch) -> None:
    """As on a machine without the gpio extra: the lookup finds no gpiozero."""
    monkeypatch.setattr(wiring_module, "_board_info", lambda: None)


def wiring_text(sensor: object, left_forward: object) -> str:
    return (f"format: 1\ninputs: {{Obstacle_detector: {{pin: {sensor}}}}}\noutputs:\n"
            f"  Left_motor: {{motor: {{forward: {left_forward}, backward: 6}}, {ACTIONS}}}\n"
            f"  Right_motor: {{motor: {{forward: 7, backward: 8}}, {ACTIONS}}}\n")


def problems(robot: Machine, tmp_path: Path, text: str) -> list[str]:
    path = tmp_path / "w.yaml"
    path.write_text(text, encoding="utf-8")
    try:
        load_wiring(path, robot)
    except ScriptError as exc:
        return [str(d).replace(str(path), "w.yaml") for d in exc.diagnostics]
    return []


@pytest.mark.parametrize("name", [17, "17", "GPIO17", "BCM17", "BOARD11", "J8:11", "WPI0"])
def test_gpiozero_resolves_every_name_of_gpio17_to_one_pin(name: object) -> None:
    assert pin_key(name) == "GPIO17"


@pytest.mark.parametrize("other", ["J8:11", "WPI0", "BOARD11"])
def test_one_pin_under_two_names_is_used_twice(robot: Machine, tmp_path: Path,
                                               other: str) -> None:
    assert problems(robot, tmp_path, wiring_text(17, f'"{other}"')) == [
        f"w.yaml:4:33: E602 pin '{other}' is already used by $.inputs.Obstacle_detector.pin "
        "(as 17: the same pin)"]


def test_a_pin_that_is_no_gpio_pin_is_e614_at_its_value(robot: Machine, tmp_path: Path) -> None:
    assert problems(robot, tmp_path, wiring_text("BOARD1", 5)) == [
        "w.yaml:2:35: E614 pin 'BOARD1': BOARD1 is not a GPIO pin"]


def test_the_pins_accepted_are_exactly_those_gpiozero_opens() -> None:
    from gpiozero.pins.mock import MockFactory

    factory = MockFactory()
    specs: list[object] = [*range(-1, 42), "WPI0", "WPI30", "J8:11", "BOARD1", "gpio17", ""]
    for spec in specs:
        try:
            factory.pin(spec)
            opens = True
        except Exception:
            opens = False
        assert (pin_problem(spec) is None) == opens, spec


def test_the_shipped_wiring_loads(robot: Machine) -> None:
    loaded = load_wiring(ROOT / "machines/wiring/obstacle_avoider.wiring.yaml", robot)
    assert len(loaded.outputs) == 2


@pytest.mark.usefixtures("without_gpiozero")
def test_without_gpiozero_bcm_numbers_and_names_are_still_one_pin(
    robot: Machine, tmp_path: Path
) -> None:
    assert [pin_key(p) for p in (17, "17", "GPIO17", "BCM17")] == ["GPIO17"] * 4
    assert pin_problem(28) == "there is no GPIO28; BCM numbers are 0 to 27"
    assert pin_problem("banana") is not None
    assert problems(robot, tmp_path, wiring_text(17, "GPIO17")) == [
        "w.yaml:4:33: E602 pin 'GPIO17' is already used by $.inputs.Obstacle_detector.pin "
        "(as 17: the same pin)"]


@pytest.mark.usefixtures("without_gpiozero")
def test_without_gpiozero_header_names_are_compared_as_written(
    robot: Machine, tmp_path: Path
) -> None:
    """The documented limit: BOARD11 is GPIO17, but only gpiozero knows the header."""
    assert pin_key("BOARD11") == "BOARD11"
    assert problems(robot, tmp_path, wiring_text(17, "BOARD11")) == []
    assert problems(robot, tmp_path, wiring_text("BOARD1", 5)) == []  # checked when opened
    assert problems(robot, tmp_path, wiring_text("BOARD11", "BOARD11")) == [
        "w.yaml:4:33: E602 pin 'BOARD11' is already used by $.inputs.Obstacle_detector.pin"]


def test_without_gpiozero_installed_the_lookup_falls_back_by_itself() -> None:
    probe = ("import sys; sys.modules['gpiozero'] = None\n"
             "from fsm_engine.wiring import pin_key\n"
             "print(pin_key('BOARD11'), pin_key('GPIO17'), pin_key(17))")
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                            check=True, cwd=ROOT)
    assert result.stdout.split() == ["BOARD11", "GPIO17", "GPIO17"]

# -- number inputs and per-value speeds -----------------------------------------------------------

SONAR = ROOT / "machines" / "sonar_avoider.yaml"
SONAR_WIRING = ROOT / "machines" / "wiring" / "sonar_avoider.wiring.yaml"
MOTORS = ("outputs:\n"
          "  Left_motor: {motor: {forward: 5, backward: 6}, actions: {Forward: forward, "
          "Slow: forward, Reverse: backward, Stop: stop}}\n"
          "  Right_motor: {motor: {forward: 13, backward: 19}, actions: {Forward: forward, "
          "Slow: forward, Reverse: backward, Stop: stop}}\n")


@pytest.fixture(scope="module")
def sonar() -> Machine:
    return load_machine(SONAR)


def refused(machine: Machine, tmp_path: Path, text: str) -> list[str]:
    found = problems(machine, tmp_path, text)
    assert found, "the wiring loaded"
    return found


def test_the_shipped_sonar_wiring_loads(sonar: Machine) -> None:
    wiring = load_wiring(SONAR_WIRING, sonar)
    assert wiring.inputs == (DistanceWiring("Distance", 24, 23, 4.0, 400),)
    left = wiring.outputs[0]
    assert isinstance(left, MotorWiring)
    assert dict(left.speeds) == {"Slow": 0.5}
    assert [left.speed(v) for v in ("Forward", "Slow", "Reverse")] == [1.0, 0.5, 1.0]


def test_an_analog_input_and_a_distance_sensor_with_its_maximum_load(tmp_path: Path) -> None:
    machine = sonar_with_range("mm", 0, 3000)
    path = tmp_path / "w.yaml"
    path.write_text("format: 1\ninputs:\n  Distance: {distance: {echo: 24, trigger: 23, "
                    "max_distance: 2.5}}\n" + MOTORS, encoding="utf-8")
    assert load_wiring(path, machine).inputs == (DistanceWiring("Distance", 24, 23, 2.5, 2500.0),)
    path.write_text("format: 1\ninputs:\n  Distance: {analog: {channel: 3, device: 1}}\n"
                    + MOTORS, encoding="utf-8")
    assert load_wiring(path, machine).inputs == (AnalogWiring("Distance", 3, 1, 0, 3000),)


def test_an_mcp3008_on_chip_select_1_claims_gpio7(tmp_path: Path) -> None:
    machine = sonar_with_range("cm", 0, 80)
    text = ("format: 1\ninputs:\n  Distance: {analog: {channel: 0, device: 1}}\n"
            + MOTORS.replace("forward: 13", "forward: 7"))
    assert refused(machine, tmp_path, text) == [
        "w.yaml:6:34: E602 pin 7 is already used by $.inputs.Distance.analog"]


def test_e615_a_distance_sensor_on_a_unit_that_is_not_a_length(tmp_path: Path) -> None:
    machine = sonar_with_range("lux")
    text = "format: 1\ninputs:\n  Distance: {distance: {echo: 24, trigger: 23}}\n" + MOTORS
    assert refused(machine, tmp_path, text) == [
        "w.yaml:3:14: E615 input Distance has unit 'lux', which is not a length; a distance "
        "sensor measures metres (declare unit: one of m, cm, mm, in, ft)"]


@pytest.mark.parametrize(("low", "high", "max_distance", "shown"), [
    (0, 400, 5, "the sensor reads 0 to 500 cm, but Distance's range is [0, 400]"),
    (2, 400, None, "the sensor reads 0 to 400 cm, but Distance's range is [2, 400]"),
])
def test_e616_a_distance_sensor_whose_readings_leave_the_range(
        tmp_path: Path, low: int, high: int, max_distance: float | None, shown: str) -> None:
    machine = sonar_with_range("cm", low, high)
    extra = "" if max_distance is None else f", max_distance: {max_distance}"
    text = f"format: 1\ninputs:\n  Distance: {{distance: {{echo: 24, trigger: 23{extra}}}}}\n"
    (problem,) = refused(machine, tmp_path, text + MOTORS)
    assert problem.startswith(f"w.yaml:3:14: E616 {shown}: a reading outside it would stop")
    assert "declare range: [0, " in problem


@pytest.mark.parametrize(("entry", "where", "shown"), [
    ("{pin: 24}", "3:14", "input Distance is a number input; a digital pin reads 0 or 1"),
    ("{pin: 24, pull_up: true}", "3:14",
     "input Distance is a number input; a digital pin reads 0 or 1"),
])
def test_e617_a_digital_pin_cannot_feed_a_number_input(sonar: Machine, tmp_path: Path,
                                                       entry: str, where: str,
                                                       shown: str) -> None:
    (problem,) = refused(sonar, tmp_path, f"format: 1\ninputs:\n  Distance: {entry}\n" + MOTORS)
    assert problem.startswith(f"w.yaml:{where}: E617 {shown}")
    assert "distance: {echo: N, trigger: N}" in problem


@pytest.mark.parametrize("entry", ["{distance: {echo: 24, trigger: 23}}",
                                   "{analog: {channel: 0}}"])
def test_e617_a_number_sensor_cannot_feed_a_bool_input(tmp_path: Path, entry: str) -> None:
    robot = load_machine(ROOT / "machines" / "obstacle_avoider.yaml")
    text = (f"format: 1\ninputs:\n  Obstacle_detector: {entry}\n"
            + MOTORS.replace(" Slow: forward,", ""))
    (problem,) = refused(robot, tmp_path, text)
    assert problem.startswith("w.yaml:3:23: E617 input Obstacle_detector is a bool input; ")


def test_e618_a_speed_for_a_value_that_stops_or_does_not_exist(sonar: Machine,
                                                               tmp_path: Path) -> None:
    text = SONAR_WIRING.read_text(encoding="utf-8").replace(
        "speeds: {Slow: 0.5}                 #", "speeds: {Slow: 0.5, Stop: 0.2, Slw: 1} #", 1)
    assert refused(sonar, tmp_path, text) == [
        "w.yaml:16:25: E618 Left_motor=Stop stops the motor; a speed for it means nothing "
        "(leave Stop out of speeds)",
        "w.yaml:16:36: E618 Left_motor has no value 'Slw' (did you mean 'Slow'?)"]


def test_a_speed_below_one_without_pwm_is_refused_at_that_speed(sonar: Machine,
                                                                tmp_path: Path) -> None:
    text = SONAR_WIRING.read_text(encoding="utf-8").replace(
        "speeds: {Slow: 0.5}                 #", "pwm: false\n    speeds: {Slow: 0.5} #", 1)
    assert refused(sonar, tmp_path, text) == [
        "w.yaml:17:20: E602 Left_motor: speed 0.5 needs PWM, but pwm is false (set pwm: true, "
        "or leave the speed out (full speed))"]


def test_the_old_single_speed_is_refused_with_the_new_key(sonar: Machine,
                                                          tmp_path: Path) -> None:
    text = SONAR_WIRING.read_text(encoding="utf-8").replace("speeds: {Slow: 0.5}", "speed: 0.5",
                                                            1)
    (problem,) = refused(sonar, tmp_path, text)
    assert "E102 unknown property 'speed' in outputs.Left_motor (did you mean 'speeds'?)" in problem


def test_e619_one_mcp3008_channel_for_two_inputs(tmp_path: Path) -> None:
    path = tmp_path / "two.yaml"
    path.write_text(SONAR.read_text(encoding="utf-8").replace(
        "inputs:\n", "inputs:\n  Light: {type: number, unit: lux, range: [0, 1000], "
        "default: 0}\n"), encoding="utf-8")
    machine = load_machine(path)
    text = ("format: 1\ninputs:\n  Distance: {analog: {channel: 2}}\n"
            "  Light: {analog: {channel: 2, device: 0}}\n" + MOTORS)
    assert refused(machine, tmp_path, text) == [
        "w.yaml:4:19: E619 channel 2 of the MCP3008 on CE0 is already read by Distance (each "
        "channel carries one input; use another channel)"]
