"""S34: a latched input on GPIO pins: an edge to its true level at any time since the previous
tick's reading is read at the next tick, so a press shorter than a tick is not lost."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

# gpiozero is in the [test] extra: a missing install fails here rather than skipping silently.
import pytest
from gpiozero.pins.mock import MockFactory

from fsm_engine import Machine, load_machine_text
from fsm_engine.gpio import GpioInputs, GpioOutputs
from fsm_engine.realtime import RealtimeRunner, TickRecord
from fsm_engine.wiring import InputWiring, Wiring, load_wiring

MACHINE = """\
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
WIRING = """\
format: 1
inputs:
  Button: {pin: 17}
  Plain: {pin: 27}
outputs:
  Lamp: {digital: {pin: 4}, actions: {Green: off, Red: on}}
"""
# The same button wired active low, as a push button to ground with the pull-up on.
ACTIVE_LOW = MACHINE.replace("latched: true, default: 0}",
                             "latched: true, default: 1, encoding: [{raw: 0, value: true}, "
                             "{raw: 1, value: false}]}")


class StepTime:
    """A fake clock for the real-time runner."""

    def __init__(self) -> None:
        self.now = 0

    def now_ns(self) -> int:
        return self.now

    def sleep_until_ns(self, deadline_ns: int) -> None:
        self.now = max(self.now, deadline_ns)


@pytest.fixture
def factory() -> Iterator[MockFactory]:
    pins = MockFactory()
    yield pins
    pins.reset()


def wired(tmp_path: Path, machine_text: str = MACHINE,
          wiring_text: str = WIRING) -> tuple[Machine, Wiring]:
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
    text = WIRING.replace("Button: {pin: 17}", "Button: {pin: 17, pull_up: true}")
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


@pytest.mark.parametrize("machine_text", [MACHINE, ACTIVE_LOW])
def test_s34_a_press_shorter_than_a_tick_changes_the_state_on_the_robot(
        tmp_path: Path, factory: MockFactory, machine_text: str) -> None:
    """The real-time runner with mock pins: a press and release between ticks 4 and 5 turns
    the lamp red at tick 5; the same pulse on the plain input between ticks 12 and 13 is lost."""
    pull = "pull_up: true" if machine_text is ACTIVE_LOW else "pull_up: false"
    machine, wiring = wired(tmp_path, machine_text,
                            WIRING.replace("Button: {pin: 17}", f"Button: {{pin: 17, {pull}}}"))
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
