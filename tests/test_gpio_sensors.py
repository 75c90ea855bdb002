"""Number sensors and per-value motor speeds on mock GPIO: a DistanceSensor (HC-SR04) and an
MCP3008 channel feed number inputs in their declared unit and range (S36), each value of a
motor runs at its own speed, and every wiring mistake about them is named at its place."""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from pathlib import Path

# gpiozero is in the [test] extra: a missing install fails here rather than skipping silently.
import pytest
from gpiozero.pins.mock import MockFactory, MockPWMPin, MockSPIDevice, MockTriggerPin

from fsm_engine import Machine, ScriptError, load_machine
from fsm_engine.gpio import GpioInputs, GpioOutputs
from fsm_engine.realtime import RealtimeRunner, TickRecord
from fsm_engine.units import LENGTH_UNITS, distance_problem, metres_to, scale_to_range
from fsm_engine.wiring import AnalogWiring, DistanceWiring, load_wiring

ROOT = Path(__file__).resolve().parents[1]
SONAR = ROOT / "machines" / "sonar_avoider.yaml"
SONAR_WIRING = ROOT / "machines" / "wiring" / "sonar_avoider.wiring.yaml"
SPEED_OF_SOUND = 343.26  # m/s, as gpiozero's DistanceSensor reckons
MOTORS = ("outputs:\n"
          "  Left_motor: {motor: {forward: 5, backward: 6}, actions: {Forward: forward, "
          "Slow: forward, Reverse: backward, Stop: stop}}\n"
          "  Right_motor: {motor: {forward: 13, backward: 19}, actions: {Forward: forward, "
          "Slow: forward, Reverse: backward, Stop: stop}}\n")

# gpiozero warns that a DistanceSensor is more accurate with the pigpio factory, and that mock
# pins have no hardware SPI (it talks to the mock MCP3008 by software SPI on the same pins).
pytestmark = [pytest.mark.filterwarnings("ignore::gpiozero.PWMSoftwareFallback"),
              pytest.mark.filterwarnings("ignore::gpiozero.SPISoftwareFallback"),
              pytest.mark.filterwarnings("ignore::gpiozero.PinFactoryFallback")]


class StepTime:
    """A fake clock for the real-time runner."""

    def __init__(self) -> None:
        self.now = 0

    def now_ns(self) -> int:
        return self.now

    def sleep_until_ns(self, deadline_ns: int) -> None:
        self.now = max(self.now, deadline_ns)


class TriggerPin(MockTriggerPin, MockPWMPin):
    """A mock HC-SR04 trigger in a factory whose pins are all PWM-capable (for the motors)."""


class MockMCP3008(MockSPIDevice):
    """The chip side of an MCP3008 on mock pins, as gpiozero's own tests model it: after a
    start bit, a single-ended bit and three channel bits, it clocks out a null bit and the
    10-bit reading of that channel's voltage."""

    def __init__(self, factory: MockFactory, select_pin: int = 8) -> None:
        super().__init__(11, 10, 9, select_pin, pin_factory=factory)
        self.volts = [0.0] * 8
        self.state = "idle"

    def on_start(self) -> None:
        super().on_start()
        self.state = "idle"

    def on_bit(self) -> None:
        if self.state == "idle":
            if self.rx_buf[-1]:
                self.state, self.rx_buf = "mode", []
        elif self.state == "mode":
            self.state, self.rx_buf = "channel", []
        elif self.state == "channel" and len(self.rx_buf) == 3:
            code = int(min(max(self.volts[self.rx_word()], 0.0), 3.3) / 3.3 * 1023)
            self.tx_word(code, 12)
            self.state = "result"


@pytest.fixture
def factory() -> Iterator[MockFactory]:
    pins = MockFactory(pin_class=MockPWMPin)
    yield pins
    pins.reset()


@pytest.fixture(scope="module")
def sonar() -> Machine:
    return load_machine(SONAR)


def number_machine(tmp_path: Path, unit: str = "cm", low: int = 0, high: int = 400) -> Machine:
    path = tmp_path / "m.yaml"
    path.write_text(SONAR.read_text(encoding="utf-8").replace(
        "unit: cm\n    range: [0, 400]\n    default: 400",
        f"unit: {unit}\n    range: [{low}, {high}]\n    default: {high}"), encoding="utf-8")
    return load_machine(path)


def echo_pins(factory: MockFactory, metres: float) -> None:
    """An HC-SR04 on echo 24 / trigger 23 whose echo comes back from ``metres`` away."""
    echo = factory.pin(24, pin_class=MockPWMPin)
    factory.pin(23, pin_class=TriggerPin, echo_pin=echo,
                echo_time=2 * metres / SPEED_OF_SOUND)


def refused(machine: Machine, tmp_path: Path, text: str) -> list[str]:
    path = tmp_path / "w.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ScriptError) as caught:
        load_wiring(path, machine)
    return [str(d).replace(str(path), "w.yaml") for d in caught.value.diagnostics]


# -- conversion --------------------------------------------------------------------------------

@pytest.mark.parametrize("unit", sorted(LENGTH_UNITS))
def test_metres_convert_to_every_length_unit(unit: str) -> None:
    one_inch = metres_to(unit, 0.0254)
    assert math.isclose(metres_to(unit, 1.0) * 0.0254, one_inch)
    assert math.isclose(metres_to("in", 1.0) * 0.0254, 1.0)
    assert metres_to("cm", 2.5) == 250.0


def test_scaling_stays_in_the_range_despite_rounding() -> None:
    assert 0.3 + 1.0 * (0.9 - 0.3) > 0.9  # what the clamp is for
    assert scale_to_range(1.0, 0.3, 0.9) == 0.9
    assert scale_to_range(0.0, -5, 5) == -5
    assert scale_to_range(0.25, 0, 400) == 100.0


def test_s36_a_distance_sensor_reading_beyond_its_maximum_reads_the_top_of_the_range(
        sonar: Machine, factory: MockFactory) -> None:
    """S36: metres become the input's unit; gpiozero caps a far echo at max_distance, which the
    shipped wiring leaves at the top of the range (4 m = 400 cm): 400, not a guess."""
    wiring = load_wiring(SONAR_WIRING, sonar)
    (item,) = wiring.inputs
    assert isinstance(item, DistanceWiring)
    assert (item.echo, item.trigger, item.max_distance, item.top) == (24, 23, 4.0, 400)
    echo_pins(factory, 7.0)
    inputs = GpioInputs(wiring, factory)
    try:
        assert inputs.read(0) == {"Distance": 400.0}
    finally:
        inputs.close()


def test_s36_a_distance_sensor_reads_centimetres(sonar: Machine, factory: MockFactory) -> None:
    echo_pins(factory, 1.5)
    inputs = GpioInputs(load_wiring(SONAR_WIRING, sonar), factory)
    try:
        reading = inputs.read(0)["Distance"]
    finally:
        inputs.close()
    # The mock's echo is timed by sleeping threads, so it can only come back late, never early.
    assert isinstance(reading, float)
    assert 148 <= reading < 400


def test_s36_a_distance_sensor_in_millimetres_with_its_own_maximum(
        tmp_path: Path, factory: MockFactory) -> None:
    machine = number_machine(tmp_path, "mm", 0, 3000)
    path = tmp_path / "w.yaml"
    path.write_text("format: 1\ninputs:\n  Distance: {distance: {echo: 24, trigger: 23, "
                    "max_distance: 2.5}}\n" + MOTORS, encoding="utf-8")
    wiring = load_wiring(path, machine)
    assert wiring.inputs[0] == DistanceWiring("Distance", 24, 23, 2.5, 2500.0)
    echo_pins(factory, 5.0)
    inputs = GpioInputs(wiring, factory)
    try:
        assert inputs.read(0) == {"Distance": 2500.0}
    finally:
        inputs.close()


@pytest.mark.filterwarnings("ignore::gpiozero.DistanceSensorNoEcho")  # from gpiozero's thread
def test_a_distance_sensor_without_echo_fails_when_opened(sonar: Machine,
                                                          factory: MockFactory) -> None:
    factory.pin(24, pin_class=MockPWMPin)  # nothing answers the trigger
    with pytest.raises(ScriptError) as caught:
        GpioInputs(load_wiring(SONAR_WIRING, sonar), factory)
    (problem,) = caught.value.diagnostics
    assert problem.code == "E611"
    assert "cannot open the pins of Distance: no echo within 2 s on echo pin 24" in str(problem)


@pytest.mark.parametrize("fraction", [math.nan, 1.5, -0.1, None])
def test_s36_a_reading_outside_0_to_1_is_refused_not_guessed(
        sonar: Machine, factory: MockFactory, fraction: object) -> None:
    echo_pins(factory, 1.0)
    inputs = GpioInputs(load_wiring(SONAR_WIRING, sonar), factory)
    sensor = inputs._devices["Distance"]
    sensor.device.close()
    sensor.device = type("Broken", (), {"value": fraction, "close": lambda self: None})()
    with pytest.raises(ValueError, match=r"Distance: the sensor gave .*not a reading from 0 to 1"):
        inputs.read(0)


def test_the_sonar_avoider_slows_down_and_stops_on_mock_gpio(sonar: Machine,
                                                             factory: MockFactory) -> None:
    """The shipped sonar wiring end to end: far away it drives Forward at full speed, at
    0.3 m it drives Slow at the wiring's half speed, at 0.1 m it stops."""
    wiring = load_wiring(SONAR_WIRING, sonar)
    echo_pins(factory, 3.0)
    inputs, outputs = GpioInputs(wiring, factory), GpioOutputs(wiring, factory)
    trigger = factory.pin(23)
    seen: dict[int, tuple[str, float, float]] = {}

    def on_tick(record: TickRecord) -> None:
        seen[record.tick] = (record.snapshot.state, factory.pin(5).state, factory.pin(13).state)
        if record.tick == 32:
            trigger.echo_time = 2 * 0.3 / SPEED_OF_SOUND
        if record.tick == 40:
            trigger.echo_time = 2 * 0.1 / SPEED_OF_SOUND

    def wait_for_echoes(record: TickRecord) -> None:
        on_tick(record)
        if record.tick in (32, 40):  # let gpiozero's median of 9 echoes follow the change
            time.sleep(1.0)

    runner = RealtimeRunner(sonar, inputs=inputs, outputs=[outputs], clock=StepTime(),
                            threaded_providers=False, on_tick=wait_for_echoes)
    try:
        runner.run(45)
    finally:
        inputs.close()
        outputs.close()
    assert seen[31] == ("Move_forward", 1.0, 1.0)
    assert seen[33] == ("Slow_down", 0.5, 0.5)
    assert seen[41] == ("Obstacle", 0.0, 0.0)


# -- MCP3008 -----------------------------------------------------------------------------------

def test_s36_an_mcp3008_channel_is_scaled_to_the_range(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    from gpiozero import Device

    factory = MockFactory()  # plain pins: the mock chip's clock pin is not a PWM pin
    # gpiozero's software SPI bus asks for the global pin factory even when given one.
    monkeypatch.setattr(Device, "pin_factory", factory)
    machine = number_machine(tmp_path, "cm", 0, 80)
    path = tmp_path / "w.yaml"
    path.write_text("format: 1\ninputs:\n  Distance: {analog: {channel: 3}}\n" + MOTORS,
                    encoding="utf-8")
    wiring = load_wiring(path, machine)
    assert wiring.inputs[0] == AnalogWiring("Distance", 3, 0, 0, 80)
    chip = MockMCP3008(factory)
    inputs = GpioInputs(wiring, factory)
    try:
        readings = []
        for volts in (0.0, 3.3, 1.65):
            chip.volts[3] = volts
            readings.append(inputs.read(0)["Distance"])
    finally:
        inputs.close()
        chip.close()
    assert readings == [0.0, 80.0, 511 / 1023 * 80]  # 1.65 V is code 511 of 1023


def test_an_mcp3008_on_chip_select_1_claims_gpio7(tmp_path: Path) -> None:
    machine = number_machine(tmp_path, "cm", 0, 80)
    text = ("format: 1\ninputs:\n  Distance: {analog: {channel: 0, device: 1}}\n"
            + MOTORS.replace("forward: 13", "forward: 7"))
    assert refused(machine, tmp_path, text) == [
        "w.yaml:6:34: E602 pin 7 is already used by $.inputs.Distance.analog"]


# -- per-value motor speeds --------------------------------------------------------------------

def test_each_motor_value_runs_at_its_own_speed(sonar: Machine, factory: MockFactory) -> None:
    outputs = GpioOutputs(load_wiring(SONAR_WIRING, sonar), factory)
    levels = []
    for value in ("Forward", "Slow", "Reverse", "Stop"):
        outputs.write({"Left_motor": value, "Right_motor": value})
        levels.append((factory.pin(5).state, factory.pin(6).state))
    outputs.close()
    assert levels == [(1.0, 0), (0.5, 0), (0, 1.0), (0, 0)]


# -- diagnostics -------------------------------------------------------------------------------

def test_e615_a_distance_sensor_on_a_unit_that_is_not_a_length(tmp_path: Path) -> None:
    machine = number_machine(tmp_path, "lux")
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
    machine = number_machine(tmp_path, "cm", low, high)
    extra = "" if max_distance is None else f", max_distance: {max_distance}"
    text = f"format: 1\ninputs:\n  Distance: {{distance: {{echo: 24, trigger: 23{extra}}}}}\n"
    (problem,) = refused(machine, tmp_path, text + MOTORS)
    assert problem.startswith(f"w.yaml:3:14: E616 {shown}: a reading outside it would stop")
    assert "declare range: [0, " in problem


def test_e616_is_decided_by_the_shared_rule(sonar: Machine) -> None:
    (item,) = sonar.inputs
    assert distance_problem(item, 4.0) is None
    assert distance_problem(item, None) is None
    problem = distance_problem(item, 4.01)
    assert problem is not None
    assert "401" in problem[1]


@pytest.mark.parametrize(("entry", "where", "shown"), [
    ("{pin: 24}", "3:14", "input Distance is a number input; a digital pin reads 0 or 1"),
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
