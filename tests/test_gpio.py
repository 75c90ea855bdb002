"""gpiozero wiring with MockFactory: the robot drives mock motors through the spec's sequence."""

from __future__ import annotations

from pathlib import Path

# gpiozero is in the [test] extra: a missing install fails here rather than skipping silently.
import pytest
from gpiozero.pins.mock import MockFactory

from fsm_engine import Machine, ScriptError, load_machine
from fsm_engine.realtime import FaultKind, RealtimeRunner, TickRecord
from fsm_engine.wiring import MotorWiring, load_wiring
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
                    "  Left_motor: {motor: {forward: 5, backward: 6}, speed: 0.5, actions: "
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
