"""gpiozero wiring with MockFactory: the robot drives mock motors through the spec's sequence,
a latched input keeps a press between two ticks (S34), number sensors read in the input's unit
and range (S36), and each motor value runs at its own speed."""

from __future__ import annotations

import math
import sys
import time
import types
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

# gpiozero is in the [test] extra: a missing install fails here rather than skipping silently.
import pytest
from gpiozero.pins.mock import MockFactory, MockPWMPin, MockSPIDevice, MockTriggerPin

from fsm_engine import Machine, ScriptError, load_machine, load_machine_text
from fsm_engine.gpio import GpioInputs, GpioOutputs
from fsm_engine.realtime import FaultKind, RealtimeRunner, TickRecord
from fsm_engine.wiring import DistanceWiring, InputWiring, MotorWiring, Wiring, load_wiring
from tests.machine_texts import sonar_with_range
from tests.paths import ROOT

ROBOT = ROOT / "machines" / "obstacle_avoider.yaml"
WIRING = ROOT / "machines" / "wiring" / "obstacle_avoider.wiring.yaml"
MS = 1_000_000


class StepTime:
    """A fake clock; ``at_tick`` callbacks let the test act on the pins between ticks."""

    def __init__(self) -> None:
        self.now = 0

    def now_ns(self) -> int:
        return self.now

    def sleep_until_ns(self, deadline_ns: int) -> None:
        duration_ns = max(0, deadline_ns - self.now_ns())
        self.now += duration_ns


@pytest.fixture
def robot() -> Machine:
    return load_machine(ROBOT)


@pytest.fixture
def factory() -> MockFactory:
    pins = MockFactory()
    yield pins
    pins.reset()


def motor_pins(factory: MockFactory) -> tuple[tuple[int, int], tuple[int, int]]:
    """(forward, backward) levels of the left and the right motor."""
    return ((int(factory.pin(5).state), int(factory.pin(6).state)),
            (int(factory.pin(13).state), int(factory.pin(19).state)))


FWD, BACK, STOP = (1, 0), (0, 1), (0, 0)


def test_the_shipped_wiring_loads_against_the_robot(robot: Machine) -> None:
    wiring = load_wiring(WIRING, robot)
    assert [i.name for i in wiring.inputs] == ["Obstacle_detector"]
    left = wiring.outputs[0]
    assert isinstance(left, MotorWiring)
    assert (left.forward_pin, left.backward_pin) == (5, 6)


def test_sensor_low_drives_the_motors_through_the_spec_sequence(robot: Machine,
                                                                factory: MockFactory) -> None:
    from fsm_engine.gpio import GpioInputs, GpioOutputs

    wiring = load_wiring(WIRING, robot)
    inputs, outputs = GpioInputs(wiring, factory), GpioOutputs(wiring, factory)
    sensor = factory.pin(17)
    seen: list[tuple[int, str, object]] = []

    def on_tick(record: TickRecord) -> None:
        seen.append((record.tick, record.snapshot.state, motor_pins(factory)))
        if record.tick == 35:
            sensor.drive_low()  # an obstacle: the FC-51 pulls its line low
        if record.tick == 40:
            sensor.drive_high()

    runner = RealtimeRunner(robot, inputs=inputs, outputs=[outputs], clock=StepTime(),
                            threaded_providers=False, on_tick=on_tick)
    runner.run(55)
    states = {tick: (state, pins) for tick, state, pins in seen}
    assert states[29] == ("Start", (STOP, STOP))
    assert states[30] == ("Move_forward", (FWD, FWD))
    assert states[36] == ("Obstacle", (STOP, STOP))  # the tick after the pin went low
    assert states[41] == ("Move_back", (BACK, BACK))
    assert states[46] == ("Turn_right", (FWD, BACK))  # RNG disabled: turn right
    assert states[51] == ("Move_forward", (FWD, FWD))
    assert motor_pins(factory) == (STOP, STOP)  # the end of the run leaves the safe outputs
    inputs.close()
    outputs.close()


def test_a_failing_sensor_stops_the_motors_within_one_tick(robot: Machine,
                                                           factory: MockFactory) -> None:
    from fsm_engine.gpio import GpioInputs, GpioOutputs

    wiring = load_wiring(WIRING, robot)
    inputs, outputs = GpioInputs(wiring, factory), GpioOutputs(wiring, factory)
    pins_at: dict[int, object] = {}

    def on_tick(record: TickRecord) -> None:
        pins_at[record.tick] = motor_pins(factory)
        if record.tick == 33:
            inputs.close()  # the sensor goes away: reading its pin now raises

    runner = RealtimeRunner(robot, inputs=inputs, outputs=[outputs], clock=StepTime(),
                            threaded_providers=False, on_tick=on_tick)
    report = runner.run(100)
    assert pins_at[33] == (FWD, FWD)
    assert pins_at[34] == (STOP, STOP)
    assert report.faults[0].tick == 34
    assert report.faults[0].kind is FaultKind.INPUT_ERROR
    outputs.close()


def test_a_pwm_motor_runs_at_its_speed_and_a_digital_output_switches(
        robot: Machine, tmp_path: Path) -> None:
    from gpiozero.pins.mock import MockPWMPin

    from fsm_engine.gpio import GpioOutputs

    path = tmp_path / "w.yaml"
    path.write_text("format: 1\ninputs: {Obstacle_detector: {pin: 17}}\noutputs:\n"
                    "  Left_motor: {motor: {forward: 5, backward: 6}, speeds: {Forward: 0.5, "
                    "Reverse: 0.5}, actions: "
                    "{Forward: forward, Reverse: backward, Stop: stop}}\n"
                    "  Right_motor: {digital: {pin: 4}, actions: {Forward: on, Reverse: on, "
                    "Stop: off}}\n")
    pins = MockFactory(pin_class=MockPWMPin)
    outputs = GpioOutputs(load_wiring(path, robot), pins)
    levels = []
    for value in ("Forward", "Reverse", "Stop"):
        outputs.write({"Left_motor": value, "Right_motor": value})
        levels.append((pins.pin(5).state, pins.pin(6).state, pins.pin(4).state))
    outputs.close()
    pins.reset()
    assert levels == [(0.5, 0, 1), (0, 0.5, 1), (0, 0, 0)]


@pytest.mark.parametrize(("text", "where", "message"), [
    ("format: 1\ninputs: {Obstacle_detector: {pin: 17}}\noutputs: {}\n", ":3:1:",
     "output 'Left_motor' is not wired"),
    ("format: 1\ninputs: {Obstacle_detectr: {pin: 17}}\noutputs: {}\n", ":2:10",
     "did you mean 'Obstacle_detector'?"),
    ("format: 1\ninputs: {Obstacle_detector: {pin: 17, pullup: true}}\noutputs: {}\n", ":2:39:",
     "unknown property 'pullup' in inputs.Obstacle_detector (did you mean 'pull_up'?)"),
    ("format: 1\ninputs: {Obstacle_detector: {pin: 5}}\noutputs:\n"
     "  Left_motor: {motor: {forward: 5, backward: 6}, actions: {Forward: forward, "
     "Reverse: backward, Stop: stop}}\n"
     "  Right_motor: {motor: {forward: 7, backward: 8}, actions: {Forward: forward, "
     "Reverse: backward, Stop: halt}}\n", ":5:", "Stop is 'halt'; expected 'forward'"),
    ("format: 1\ninputs: {Obstacle_detector: {pin: 5}}\noutputs:\n"
     "  Left_motor: {motor: {forward: 5, backward: 6}, actions: {Forward: forward, "
     "Reverse: backward, Stop: stop}}\n"
     "  Right_motor: {motor: {forward: 7, backward: 8}, actions: {Forward: forward, "
     "Reverse: backward}}\n", ":5:", "no action for Right_motor=Stop"),
    ("format: 1\ninputs: {Obstacle_detector: {pin: 5}}\noutputs:\n"
     "  Left_motor: {motor: {forward: 5, backward: 6}, actions: {Forward: forward, "
     "Reverse: backward, Stop: stop}}\n"
     "  Right_motor: {motor: {forward: 7, backward: 8}, actions: {Forward: forward, "
     "Reverse: backward, Stop: stop}}\n", ":4:", "pin 5 is already used by $.inputs"),
    ("format: 1\ninputs: {Obstacle_detector: {pin: BOARD11}}\noutputs:\n"
     "  Left_motor: {motor: {forward: GPIO17, backward: 6}, actions: {Forward: forward, "
     "Reverse: backward, Stop: stop}}\n"
     "  Right_motor: {motor: {forward: 7, backward: 8}, actions: {Forward: forward, "
     "Reverse: backward, Stop: stop}}\n", ":4:",
     "pin 'GPIO17' is already used by $.inputs.Obstacle_detector.pin (as 'BOARD11': the same pin)"),
])
def test_wiring_problems_name_file_line_and_column(robot: Machine, tmp_path: Path, text: str,
                                                   where: str, message: str) -> None:
    path = tmp_path / "w.yaml"
    path.write_text(text)
    with pytest.raises(ScriptError) as caught:
        load_wiring(path, robot)
    shown = "\n".join(str(d) for d in caught.value.diagnostics)
    assert f"{path}{where}" in shown
    assert message in shown


def test_broken_wiring_yaml_is_a_script_error_with_position(robot: Machine,
                                                           tmp_path: Path) -> None:
    path = tmp_path / "w.yaml"
    path.write_text("format: 1\ninputs: {a: 1\n")
    with pytest.raises(ScriptError) as caught:
        load_wiring(path, robot)
    assert str(caught.value.diagnostics[0].location).startswith(f"{path}:")


def test_a_wiring_for_another_machine_or_a_non_digital_input_is_refused(tmp_path: Path) -> None:
    machine = tmp_path / "m.yaml"
    machine.write_text(ROBOT.read_text().replace("{raw: 0, value: true}", "{raw: 2, value: true}"))
    path = tmp_path / "w.yaml"
    path.write_text(WIRING.read_text().replace("machine: obstacle_avoider", "machine: other"))
    with pytest.raises(ScriptError) as caught:
        load_wiring(path, load_machine(machine))
    shown = [str(d) for d in caught.value.diagnostics]
    assert len(shown) == 2
    assert "this wiring is for machine 'other', not 'obstacle_avoider'" in shown[0]
    assert "input Obstacle_detector has raw values [1, 2]; a digital pin reads 0 or 1" in shown[1]


def test_close_without_a_write_drives_the_motor_pins_low(robot: Machine,
                                                         factory: MockFactory) -> None:
    """Issue #9: close() only released the pins, leaving a pin that was high (left so by a
    program before, or by the driver's wiring) high, against its docstring."""
    from fsm_engine.gpio import GpioOutputs

    outputs = GpioOutputs(load_wiring(WIRING, robot), factory)
    at_close: list[tuple[int, bool]] = []
    for number in (5, 6, 13, 19):
        pin = factory.pin(number)
        pin.state = True  # high before any write
        original = pin.close

        def close(pin: object = pin, number: int = number, original: object = original) -> None:
            at_close.append((number, bool(pin.state)))  # type: ignore[attr-defined]
            original()  # type: ignore[operator]

        pin.close = close  # type: ignore[method-assign]
    outputs.close()
    assert sorted(at_close) == [(5, False), (6, False), (13, False), (19, False)]


# -- S34: latched inputs on the pins ------------------------------------------------------------

LATCHED = """\
format: 1
name: crossing
tick: 100ms
initial: Green
inputs:
  Button: {type: bool, latched: true, default: 0}
  Plain: {type: bool, default: 0}
outputs:
  Lamp: {values: [Green, Red]}
safe_outputs: {Lamp: Red}
states:
  Green: {outputs: {Lamp: Green}}
  Red: {outputs: {Lamp: Red}}
transitions:
  - {from: Green, to: Red, guard: Button or Plain}
  - {from: Red, to: Green, guard: after 200ms}
"""
LATCHED_WIRING = """\
format: 1
inputs:
  Button: {pin: 17}
  Plain: {pin: 27}
outputs:
  Lamp: {digital: {pin: 4}, actions: {Green: off, Red: on}}
"""
# The same button wired active low, as a push button to ground with the pull-up on.
ACTIVE_LOW = LATCHED.replace("latched: true, default: 0}",
                             "latched: true, default: 1, encoding: [{raw: 0, value: true}, "
                             "{raw: 1, value: false}]}")


def wired(tmp_path: Path, machine_text: str = LATCHED,
          wiring_text: str = LATCHED_WIRING) -> tuple[Machine, Wiring]:
    machine = load_machine_text(machine_text, "crossing.yaml")
    path = tmp_path / "w.yaml"
    path.write_text(wiring_text, encoding="utf-8")
    return machine, load_wiring(path, machine)


def test_s34_a_pulse_between_two_reads_is_read_once(tmp_path: Path,
                                                    factory: MockFactory) -> None:
    _, wiring = wired(tmp_path)
    assert wiring.inputs == (InputWiring("Button", 17, False, latched=1),
                             InputWiring("Plain", 27, False))
    inputs = GpioInputs(wiring, factory)
    button, plain = factory.pin(17), factory.pin(27)
    try:
        first = inputs.read(0)
        for pin in (button, plain):
            pin.drive_high()
            pin.drive_low()
        pulsed = inputs.read(100)
        after = inputs.read(200)
        button.drive_high()
        held = [inputs.read(300), inputs.read(400)]
    finally:
        inputs.close()
    assert first == {"Button": 0, "Plain": 0}
    assert pulsed == {"Button": 1, "Plain": 0}  # the latched pin saw it; the plain one did not
    assert after == {"Button": 0, "Plain": 0}  # counted for one tick only
    assert held == [{"Button": 1, "Plain": 0}] * 2  # a held press reads as its level


def test_s34_an_active_low_button_latches_its_low_level(tmp_path: Path,
                                                        factory: MockFactory) -> None:
    text = LATCHED_WIRING.replace("Button: {pin: 17}", "Button: {pin: 17, pull_up: true}")
    _, wiring = wired(tmp_path, ACTIVE_LOW, text)
    assert wiring.inputs[0] == InputWiring("Button", 17, True, latched=0)
    inputs = GpioInputs(wiring, factory)
    button = factory.pin(17)
    try:
        idle = inputs.read(0)["Button"]
        button.drive_low()
        button.drive_high()
        pressed = inputs.read(100)["Button"]
        again = inputs.read(200)["Button"]
    finally:
        inputs.close()
    assert (idle, pressed, again) == (1, 0, 1)


@pytest.mark.parametrize("machine_text", [LATCHED, ACTIVE_LOW])
def test_s34_a_press_shorter_than_a_tick_changes_the_state_on_the_robot(
        tmp_path: Path, factory: MockFactory, machine_text: str) -> None:
    """The real-time runner with mock pins: a press and release between ticks 4 and 5 turns
    the lamp red at tick 5; the same pulse on the plain input between ticks 12 and 13 is lost."""
    pull = "pull_up: true" if machine_text is ACTIVE_LOW else "pull_up: false"
    machine, wiring = wired(tmp_path, machine_text, LATCHED_WIRING.replace(
        "Button: {pin: 17}", f"Button: {{pin: 17, {pull}}}"))
    inputs = GpioInputs(wiring, factory)
    outputs = GpioOutputs(wiring, factory)
    button, plain, lamp = factory.pin(17), factory.pin(27), factory.pin(4)
    pressed, released = (button.drive_low, button.drive_high) if machine_text is ACTIVE_LOW \
        else (button.drive_high, button.drive_low)
    if machine_text is ACTIVE_LOW:
        button.drive_high()
    states: dict[int, tuple[str, int]] = {}

    def on_tick(record: TickRecord) -> None:
        states[record.tick] = (record.snapshot.state, int(lamp.state))
        if record.tick == 4:
            pressed()
            released()
        if record.tick == 12:
            plain.drive_high()
            plain.drive_low()

    runner = RealtimeRunner(machine, inputs=inputs, outputs=[outputs], clock=StepTime(),
                            threaded_providers=False, on_tick=on_tick)
    try:
        runner.run(16)
    finally:
        inputs.close()
        outputs.close()
    assert [states[k] for k in (4, 5, 6, 7)] == [("Green", 0), ("Red", 1), ("Red", 1),
                                                 ("Green", 0)]
    assert all(states[k] == ("Green", 0) for k in range(8, 17))


# -- S36: number sensors, and per-value motor speeds ----------------------------------------------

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
_SENSOR_WARNINGS = ("PWMSoftwareFallback", "SPISoftwareFallback", "PinFactoryFallback")


def sensor_warnings(test: Callable[..., None]) -> Callable[..., None]:
    """``test`` with gpiozero's advice about mock sensors ignored (see above)."""
    for name in _SENSOR_WARNINGS:
        test = pytest.mark.filterwarnings(f"ignore::gpiozero.{name}")(test)
    return test


@pytest.fixture
def pwm_factory() -> Iterator[MockFactory]:
    """Mock pins that all do PWM, for motors running at a speed below 1."""
    pins = MockFactory(pin_class=MockPWMPin)
    yield pins
    pins.reset()


@pytest.fixture(scope="module")
def sonar() -> Machine:
    return load_machine(SONAR)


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


def echo_pins(pwm_factory: MockFactory, metres: float) -> None:
    """An HC-SR04 on echo 24 / trigger 23 whose echo comes back from ``metres`` away."""
    echo = pwm_factory.pin(24, pin_class=MockPWMPin)
    pwm_factory.pin(23, pin_class=TriggerPin, echo_pin=echo,
                echo_time=2 * metres / SPEED_OF_SOUND)


@sensor_warnings
def test_s36_a_distance_sensor_reading_beyond_its_maximum_reads_the_top_of_the_range(
        sonar: Machine, pwm_factory: MockFactory) -> None:
    """S36: metres become the input's unit; gpiozero caps a far echo at max_distance, which the
    shipped wiring leaves at the top of the range (4 m = 400 cm): 400, not a guess."""
    wiring = load_wiring(SONAR_WIRING, sonar)
    (item,) = wiring.inputs
    assert isinstance(item, DistanceWiring)
    assert (item.echo, item.trigger, item.max_distance, item.top) == (24, 23, 4.0, 400)
    echo_pins(pwm_factory, 7.0)
    inputs = GpioInputs(wiring, pwm_factory)
    try:
        assert inputs.read(0) == {"Distance": 400.0}
    finally:
        inputs.close()


@sensor_warnings
def test_s36_a_distance_sensor_reads_centimetres(sonar: Machine, pwm_factory: MockFactory) -> None:
    echo_pins(pwm_factory, 1.5)
    inputs = GpioInputs(load_wiring(SONAR_WIRING, sonar), pwm_factory)
    try:
        reading = inputs.read(0)["Distance"]
    finally:
        inputs.close()
    # The mock's echo is timed by sleeping threads, so it can only come back late, never early.
    assert isinstance(reading, float)
    assert 148 <= reading < 400


@sensor_warnings
def test_s36_a_distance_sensor_in_millimetres_with_its_own_maximum(
        tmp_path: Path, pwm_factory: MockFactory) -> None:
    machine = sonar_with_range("mm", 0, 3000)
    path = tmp_path / "w.yaml"
    path.write_text("format: 1\ninputs:\n  Distance: {distance: {echo: 24, trigger: 23, "
                    "max_distance: 2.5}}\n" + MOTORS, encoding="utf-8")
    wiring = load_wiring(path, machine)
    assert wiring.inputs[0] == DistanceWiring("Distance", 24, 23, 2.5, 2500.0)
    echo_pins(pwm_factory, 5.0)
    inputs = GpioInputs(wiring, pwm_factory)
    try:
        assert inputs.read(0) == {"Distance": 2500.0}
    finally:
        inputs.close()


@pytest.mark.filterwarnings("ignore::gpiozero.DistanceSensorNoEcho")  # from gpiozero's thread
@sensor_warnings
def test_a_distance_sensor_without_echo_fails_when_opened(sonar: Machine,
                                                          pwm_factory: MockFactory) -> None:
    pwm_factory.pin(24, pin_class=MockPWMPin)  # nothing answers the trigger
    with pytest.raises(ScriptError) as caught:
        GpioInputs(load_wiring(SONAR_WIRING, sonar), pwm_factory)
    (problem,) = caught.value.diagnostics
    assert problem.code == "E611"
    assert "cannot open the pins of Distance: no echo within 2 s on echo pin 24" in str(problem)


@pytest.mark.parametrize("fraction", [math.nan, 1.5, -0.1, None])
@sensor_warnings
def test_s36_a_reading_outside_0_to_1_is_refused_not_guessed(
        sonar: Machine, pwm_factory: MockFactory, fraction: object) -> None:
    echo_pins(pwm_factory, 1.0)
    inputs = GpioInputs(load_wiring(SONAR_WIRING, sonar), pwm_factory)
    sensor = inputs._devices["Distance"]
    sensor.device.close()
    sensor.device = type("Broken", (), {"value": fraction, "close": lambda self: None})()
    with pytest.raises(ValueError, match=r"Distance: the sensor gave .*not a reading from 0 to 1"):
        inputs.read(0)


@sensor_warnings
def test_closing_a_distance_sensor_stops_its_reading_thread_before_its_trigger(
        sonar: Machine, pwm_factory: MockFactory) -> None:
    """gpiozero closes the trigger first; a reading between the two raised AttributeError in
    gpiozero's thread (seen as a flaky PytestUnhandledThreadExceptionWarning)."""
    echo_pins(pwm_factory, 1.0)
    inputs = GpioInputs(load_wiring(SONAR_WIRING, sonar), pwm_factory)
    device = inputs._devices["Distance"].device
    queue, trigger = device._queue, device._trigger
    reading_at_trigger_close: list[bool] = []
    close_trigger = trigger.close

    def close() -> None:
        reading_at_trigger_close.append(queue.is_alive())
        close_trigger()

    trigger.close = close
    inputs.close()
    assert reading_at_trigger_close == [False]


@sensor_warnings
def test_the_sonar_avoider_slows_down_and_stops_on_mock_gpio(sonar: Machine,
                                                             pwm_factory: MockFactory) -> None:
    """The shipped sonar wiring end to end: far away it drives Forward at full speed, at
    0.3 m it drives Slow at the wiring's half speed, at 0.1 m it stops."""
    wiring = load_wiring(SONAR_WIRING, sonar)
    echo_pins(pwm_factory, 3.0)
    inputs, outputs = GpioInputs(wiring, pwm_factory), GpioOutputs(wiring, pwm_factory)
    trigger = pwm_factory.pin(23)
    seen: dict[int, tuple[str, float, float]] = {}

    def on_tick(record: TickRecord) -> None:
        seen[record.tick] = (record.snapshot.state, pwm_factory.pin(5).state,
                             pwm_factory.pin(13).state)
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


@sensor_warnings
def test_s36_an_mcp3008_channel_is_scaled_to_the_range(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    from gpiozero import Device

    factory = MockFactory()  # plain pins: the mock chip's clock pin is not a PWM pin
    # gpiozero's software SPI bus asks for the global pin factory even when given one.
    monkeypatch.setattr(Device, "pin_factory", factory)
    machine = sonar_with_range("cm", 0, 80)
    path = tmp_path / "w.yaml"
    path.write_text("format: 1\ninputs:\n  Distance: {analog: {channel: 3}}\n" + MOTORS,
                    encoding="utf-8")
    wiring = load_wiring(path, machine)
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


@sensor_warnings
def test_each_motor_value_runs_at_its_own_speed(sonar: Machine, pwm_factory: MockFactory) -> None:
    outputs = GpioOutputs(load_wiring(SONAR_WIRING, sonar), pwm_factory)
    levels = []
    for value in ("Forward", "Slow", "Reverse", "Stop"):
        outputs.write({"Left_motor": value, "Right_motor": value})
        levels.append((pwm_factory.pin(5).state, pwm_factory.pin(6).state))
    outputs.close()
    assert levels == [(1.0, 0), (0.5, 0), (0, 1.0), (0, 0)]


_DEFAULT_FACTORIES = {"gpiozero.pins.lgpio": "LGPIOFactory", "gpiozero.pins.rpigpio":
                      "RPiGPIOFactory", "gpiozero.pins.pigpio": "PiGPIOFactory",
                      "gpiozero.pins.native": "NativeFactory"}


def _no_pin_library(monkeypatch: pytest.MonkeyPatch) -> None:
    """gpiozero's default pin factories, each failing as on a computer without GPIO."""
    import gpiozero

    def unavailable(library: str) -> Callable[[], object]:
        def make() -> object:
            raise RuntimeError(f"{library} is not here")
        return make

    monkeypatch.delenv("GPIOZERO_PIN_FACTORY", raising=False)
    monkeypatch.setattr(gpiozero.Device, "pin_factory", None)
    for module_name, factory_name in _DEFAULT_FACTORIES.items():
        module = types.ModuleType(module_name)
        setattr(module, factory_name, unavailable(module_name.rsplit(".", 1)[1]))
        monkeypatch.setitem(sys.modules, module_name, module)


def test_no_pin_library_is_one_error_that_names_each_library_tried_and_what_to_do(
        robot: Machine, monkeypatch: pytest.MonkeyPatch) -> None:
    """Without a pin library (any computer but a Pi without lgpio…), gpiozero warns once per
    library it falls back from, then fails: one E611 that says so, and no warnings."""
    _no_pin_library(monkeypatch)
    wiring = load_wiring(WIRING, robot)
    with warnings.catch_warnings(record=True) as shown:
        warnings.simplefilter("always")
        with pytest.raises(ScriptError) as caught:
            GpioInputs(wiring)
    (problem,) = caught.value.diagnostics
    assert shown == []
    assert problem.code == "E611"
    assert problem.message == (
        "cannot open the pins of Obstacle_detector: no GPIO pin library works on this computer "
        "(lgpio: lgpio is not here; rpigpio: rpigpio is not here; pigpio: pigpio is not here; "
        "native: native is not here)")
    assert "pip install lgpio" in (problem.hint or "")
    assert "GPIOZERO_PIN_FACTORY=mock" in (problem.hint or "")


def test_a_pin_library_name_gpiozero_lacks_is_e611_with_the_names_it_has(
        robot: Machine, monkeypatch: pytest.MonkeyPatch) -> None:
    """GPIOZERO_PIN_FACTORY set to a library gpiozero does not have: the hint is about that
    variable, not about pin numbers."""
    import gpiozero

    monkeypatch.setenv("GPIOZERO_PIN_FACTORY", "no_such_library")
    monkeypatch.setattr(gpiozero.Device, "pin_factory", None)
    with pytest.raises(ScriptError) as caught:
        GpioInputs(load_wiring(WIRING, robot))
    (problem,) = caught.value.diagnostics
    assert problem.code == "E611"
    assert "no_such_library" in problem.message
    assert (problem.hint or "").startswith(
        "set GPIOZERO_PIN_FACTORY to lgpio, rpigpio, pigpio, native or mock")


def test_other_warnings_while_pins_open_are_shown_as_they_were(
        robot: Machine, factory: MockFactory, monkeypatch: pytest.MonkeyPatch) -> None:
    """Only gpiozero's pin library fallbacks are held back: any other warning raised while a
    device opens reaches the user as before."""
    import gpiozero

    opened = gpiozero.DigitalInputDevice

    def warning_device(*args: Any, **kwargs: Any) -> Any:
        warnings.warn("a word from the device", UserWarning, stacklevel=1)
        return opened(*args, **kwargs)

    monkeypatch.setattr(gpiozero, "DigitalInputDevice", warning_device)
    with warnings.catch_warnings(record=True) as shown:
        warnings.simplefilter("always")
        inputs = GpioInputs(load_wiring(WIRING, robot), factory)
    inputs.close()
    assert [(w.category, str(w.message)) for w in shown] == [
        (UserWarning, "a word from the device")]
