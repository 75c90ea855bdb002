"""Lamps outputs (one pin per lamp, each value lighting some of them, steady or blinking) and
every shipped machine with a wiring file run on gpiozero's mock pins.

The traffic light runs through ``machines/wiring/traffic_light.wiring.yaml``: a press shorter
than a tick (the latched button, S34) changes the lamps as the machine's table says, a lamp
fault makes the yellow lamp blink, and ``close()`` turns every lamp off."""

from __future__ import annotations

import functools
import itertools
import time
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path

import pytest
from gpiozero.pins.mock import MockFactory, MockPWMPin, MockTriggerPin

from fsm_engine import Machine, ScriptError, load_machine
from fsm_engine.gpio import GpioInputs, GpioOutputs
from fsm_engine.realtime import RealtimeRunner, TickRecord
from fsm_engine.wiring import (
    DigitalOutputWiring,
    DistanceWiring,
    Lamp,
    LampsWiring,
    MotorWiring,
    Wiring,
    load_wiring,
)
from tests.paths import ROOT

MACHINES = ROOT / "machines"
TRAFFIC = MACHINES / "traffic_light.yaml"
TRAFFIC_WIRING = MACHINES / "wiring" / "traffic_light.wiring.yaml"
# The traffic light's lamps as the shipped wiring has them (BCM numbers).
GREEN, YELLOW, RED, DONT_WALK, WALK, BUTTON, FAULT = 22, 23, 24, 5, 6, 17, 27
CAR_LAMPS = {"Green": {GREEN}, "Yellow": {YELLOW}, "Red": {RED}, "Flashing_yellow": {YELLOW}}
WALKER_LAMPS = {"Dont_walk": {DONT_WALK}, "Walk": {WALK}, "Dark": set()}


class StepTime:
    """A fake clock: every tick is due at once, so a run of minutes takes milliseconds."""

    def __init__(self) -> None:
        self.now = 0

    def now_ns(self) -> int:
        return self.now

    def sleep_until_ns(self, deadline_ns: int) -> None:
        self.now = max(self.now, deadline_ns)


@pytest.fixture
def factory() -> Iterator[MockFactory]:
    pins = MockFactory(pin_class=MockPWMPin)  # PWM everywhere: a motor may run at a speed
    yield pins
    pins.reset()


@pytest.fixture(scope="module")
def traffic() -> Machine:
    return load_machine(TRAFFIC)


def level(factory: MockFactory, pin: int) -> bool:
    return bool(factory.pin(pin).state)


def test_the_shipped_traffic_light_wiring_has_one_pin_per_lamp(traffic: Machine) -> None:
    cars, walkers = load_wiring(TRAFFIC_WIRING, traffic).outputs
    assert cars == LampsWiring("Cars", (GREEN, YELLOW, RED), cars.lit)
    assert dict(cars.lit) == {"Green": (Lamp(GREEN),), "Yellow": (Lamp(YELLOW),),
                              "Red": (Lamp(RED),), "Flashing_yellow": (Lamp(YELLOW, 0.5),)}
    assert isinstance(walkers, LampsWiring)
    assert walkers.pins == (DONT_WALK, WALK)
    assert walkers.lamps("Dark") == ()  # not listed: lights nothing


def test_the_traffic_light_runs_its_table_on_the_lamps(traffic: Machine,
                                                      factory: MockFactory) -> None:
    """A press and release between ticks 20 and 21 (shorter than a tick: latched, S34) gives
    the cars yellow once the 5 s of minimum green are over, then red and the walkers walk; a
    lamp fault at tick 200 blinks the yellow lamp and darkens the walkers' lamps."""
    wiring = load_wiring(TRAFFIC_WIRING, traffic)
    inputs, outputs = GpioInputs(wiring, factory), GpioOutputs(wiring, factory)
    button, fault = factory.pin(BUTTON), factory.pin(FAULT)
    seen: dict[int, tuple[str, Mapping[str, str], set[int]]] = {}
    blinked: list[bool] = []

    def on_tick(record: TickRecord) -> None:
        lit = {pin for pin in (GREEN, YELLOW, RED, DONT_WALK, WALK) if level(factory, pin)}
        seen[record.tick] = (record.snapshot.state, record.applied, lit)
        if record.tick == 20:
            button.drive_high()
            button.drive_low()
        if record.tick == 200:
            fault.drive_high()
        if record.tick == 201:
            blinked.extend(sample(factory, YELLOW))

    runner = RealtimeRunner(traffic, inputs=inputs, outputs=[outputs], clock=StepTime(),
                            threaded_providers=False, on_tick=on_tick)
    try:
        report = runner.run(210)
    finally:
        inputs.close()
    assert report.faults == ()
    for tick, (_, applied, lit) in seen.items():
        if applied["Cars"] != "Flashing_yellow":  # a blinking lamp may be either
            assert lit == CAR_LAMPS[applied["Cars"]] | WALKER_LAMPS[applied["Walkers"]], tick
    assert seen[20][0] == "Green_min"
    assert seen[21][:2] == ("Green_asked", {"Cars": "Green", "Walkers": "Dont_walk"})
    assert seen[21][2] == {GREEN, DONT_WALK}
    yellow = min(t for t, (state, _, _) in seen.items() if state == "Yellow")
    # Green_asked holds green for its 5 s (S34: the press was remembered, not lost), then yellow.
    assert yellow == 21 + 50
    assert seen[yellow][2] == {YELLOW, DONT_WALK}
    walk = min(t for t, (state, _, _) in seen.items() if state == "Walk")
    assert seen[walk][2] == {RED, WALK}
    assert seen[201][:2] == ("Fault", {"Cars": "Flashing_yellow", "Walkers": "Dark"})
    assert seen[201][2] <= {YELLOW}  # green, red and the walkers' lamps are off
    assert True in blinked  # the yellow lamp blinks ...
    assert False in blinked
    assert changes(blinked) >= 2  # ... on and off, not once
    # The end of the run leaves the safe outputs, which blink too; close() turns all off.
    outputs.close()
    assert not any(level(factory, pin) for pin in (GREEN, YELLOW, RED, DONT_WALK, WALK))
    time.sleep(0.6)  # longer than a blink: no blink thread switches a lamp back on
    assert not level(factory, YELLOW)


BLINK_WAIT_S = 5.0
"""How long a test watches a 0.5 s blink (gpiozero blinks in real time, on its own thread) for
two changes: ample on a loaded machine, and only a failing test waits that long."""


def sample(factory: MockFactory, pin: int, write: Callable[[], object] = lambda: None,
           ) -> list[bool]:
    """The pin's level every 50 ms (calling ``write`` before each look) until it has changed
    twice, or for at most ``BLINK_WAIT_S``."""
    levels: list[bool] = []
    end = time.monotonic() + BLINK_WAIT_S
    while time.monotonic() < end and changes(levels) < 2:
        write()
        levels.append(level(factory, pin))
        time.sleep(0.05)
    return levels


def changes(levels: list[bool]) -> int:
    return sum(a != b for a, b in itertools.pairwise(levels))


def test_a_value_shown_again_keeps_its_lamp_blinking(traffic: Machine,
                                                     factory: MockFactory) -> None:
    """Outputs are written at every tick; writing the blinking value again must not restart
    the blink (a 100 ms tick would then hold a 0.5 s blink on)."""
    outputs = GpioOutputs(load_wiring(TRAFFIC_WIRING, traffic), factory)
    try:
        levels = sample(factory, YELLOW, functools.partial(
            outputs.write, {"Cars": "Flashing_yellow", "Walkers": "Dark"}))
        outputs.write({"Cars": "Yellow", "Walkers": "Walk"})
        steady = [level(factory, YELLOW)]
        time.sleep(0.6)
        steady.append(level(factory, YELLOW))
    finally:
        outputs.close()
    assert changes(levels) >= 2
    assert steady == [True, True]  # from blinking to steady: the blink is stopped
    assert level(factory, WALK) is False  # closed: off


def test_one_value_may_light_several_lamps_and_one_lamp_several_values(
        traffic: Machine, tmp_path: Path, factory: MockFactory) -> None:
    path = tmp_path / "w.yaml"
    path.write_text(
        "format: 1\ninputs: {Button: {pin: 17}, Lamp_fault: {pin: 27}}\noutputs:\n"
        "  Cars: {lamps: {Green: 22, Yellow: [22, GPIO23], Red: BCM24, "
        "Flashing_yellow: {pin: [23, 24], blink: 200ms}}}\n"
        "  Walkers: {lamps: {Walk: 6}}\n", encoding="utf-8")
    cars = load_wiring(path, traffic).outputs[0]
    assert isinstance(cars, LampsWiring)
    assert cars.pins == (22, "GPIO23", "BCM24")  # each lamp once, as first written
    assert cars.lamps("Yellow") == (Lamp(22), Lamp("GPIO23"))
    assert cars.lamps("Flashing_yellow") == (Lamp("GPIO23", 0.2), Lamp("BCM24", 0.2))
    outputs = GpioOutputs(load_wiring(path, traffic), factory)
    try:
        outputs.write({"Cars": "Yellow", "Walkers": "Dont_walk"})
        shown = [level(factory, p) for p in (22, 23, 24, 6)]
    finally:
        outputs.close()
    assert shown == [True, True, False, False]


LAMPS_TEXT = """\
format: 1
machine: traffic_light
inputs: {Button: {pin: 17}, Lamp_fault: {pin: 27}}
outputs:
  Walkers: {lamps: {Dont_walk: 5, Walk: 6}}
  Cars:
    lamps:
      Green: 22
      Yellow: 23
      Red: 24
      Flashing_yellow: {pin: 23, blink: 0.5s}
"""
LAMP_PROBLEMS = [
    ("Yelow: 23", "10:7: E622 Cars has no value 'Yelow' (did you mean 'Yellow'?)"),
    ("Red: {pin: 24, blink: 0.5 sec}",
     "10:29: E623 Cars=Red: bad duration '0.5 sec': unknown unit 'sec' (write 0.5s)"),
    ("Red: {pin: 24, blink: 2}", "10:29: E623 Cars=Red: blink 2 is not a duration (write 2s "
                                 "or 2ms)"),
    ("Red: {pin: 24, blink: 0ms}", "10:29: E623 Cars=Red: blink 0ms is zero: a blinking lamp "
     "needs time on (write a duration such as 0.5s or 500ms: that long on, then that long off)"),
    ("Red: [24, GPIO24]", "10:17: E624 Cars=Red lists pin 'GPIO24' twice (as 24: the same pin) "
                          "(list each lamp once)"),
    ("Red: 6", "10:12: E602 pin 6 is already used by $.outputs.Walkers.lamps.Walk"),
    ("Red: 17", "10:12: E602 pin 17 is already used by $.inputs.Button.pin"),
    ("Red: 99", "10:12: E614 pin 99: "),
    ("Red: {pin: 24, blnk: 1s}",
     "10:22: E102 unknown property 'blnk' in outputs.Cars.lamps.Red (did you mean 'blink'?)"),
]


@pytest.mark.parametrize(("line", "shown"), LAMP_PROBLEMS)
def test_lamp_problems_name_file_line_and_column(traffic: Machine, tmp_path: Path, line: str,
                                                 shown: str) -> None:
    text = LAMPS_TEXT.replace("      Red: 24\n", f"      {line}\n")
    assert text.splitlines()[9] == f"      {line}"
    path = tmp_path / "w.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ScriptError) as caught:
        load_wiring(path, traffic)
    problems = [str(d).replace(str(path), "w.yaml") for d in caught.value.diagnostics]
    assert len(problems) == 1
    assert problems[0].startswith(f"w.yaml:{shown}")


# -- every shipped machine with a wiring file, on mock pins ------------------------------------

SHIPPED = sorted(path for path in MACHINES.glob("*.yaml")
                 if (MACHINES / "wiring" / f"{path.stem}.wiring.yaml").exists())


def test_the_shipped_machines_with_wiring_files_are_all_found() -> None:
    """The glob finds them (a new machine with a wiring file joins the test below by itself)."""
    assert {p.stem for p in SHIPPED} >= {"escape_avoider", "mealy_avoider", "obstacle_avoider",
                                         "sonar_avoider", "traffic_light"}


def expected_levels(wiring: Wiring, outputs: Mapping[str, str]) -> dict[object, float | None]:
    """Each output pin's level for ``outputs`` as the wiring says (``None``: a blinking lamp,
    which may be either)."""
    levels: dict[object, float | None] = {}
    for item in wiring.outputs:
        value = outputs[item.name]
        if isinstance(item, MotorWiring):
            action, speed = item.actions[value], item.speed(value)
            levels[item.forward_pin] = speed if action == "forward" else 0.0
            levels[item.backward_pin] = speed if action == "backward" else 0.0
        elif isinstance(item, DigitalOutputWiring):
            levels[item.pin] = 1.0 if item.actions[value] == "on" else 0.0
        else:
            lit = {lamp.pin: lamp for lamp in item.lamps(value)}
            for pin in item.pins:
                lamp = lit.get(pin)
                levels[pin] = 0.0 if lamp is None else None if lamp.blink_s else 1.0
    return levels


def mock_sensors(factory: MockFactory, wiring: Wiring) -> None:
    """Echoes from 3 m for every distance sensor, so it gives readings."""
    for item in wiring.inputs:
        if isinstance(item, DistanceWiring):
            echo = factory.pin(item.echo, pin_class=MockPWMPin)
            factory.pin(item.trigger, pin_class=TriggerPin, echo_pin=echo,
                        echo_time=2 * 3.0 / 343.26)


class TriggerPin(MockTriggerPin, MockPWMPin):
    """A mock HC-SR04 trigger among PWM-capable pins."""


@pytest.mark.filterwarnings("ignore::gpiozero.PWMSoftwareFallback")
@pytest.mark.filterwarnings("ignore::gpiozero.PinFactoryFallback")
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_machine_runs_on_mock_gpio_as_its_wiring_says(
        path: Path, factory: MockFactory) -> None:
    """60 ticks through its shipped wiring: no fault, the machine leaves its initial state,
    and at every tick each output pin is at the level the wiring gives the outputs applied;
    close() leaves every output pin low."""
    machine = load_machine(path)
    wiring = load_wiring(MACHINES / "wiring" / f"{path.stem}.wiring.yaml", machine)
    mock_sensors(factory, wiring)
    inputs, outputs = GpioInputs(wiring, factory), GpioOutputs(wiring, factory)
    wrong: list[tuple[int, object, float | None, float]] = []
    states: set[str] = set()
    record_outputs: dict[str, str] = {}

    def on_tick(record: TickRecord) -> None:
        states.add(record.snapshot.state)
        record_outputs.update(record.applied)
        for pin, want in expected_levels(wiring, record.applied).items():
            got = float(factory.pin(pin).state)
            if want is not None and got != want:
                wrong.append((record.tick, pin, want, got))

    runner = RealtimeRunner(machine, inputs=inputs, outputs=[outputs], clock=StepTime(),
                            threaded_providers=False, on_tick=on_tick)
    try:
        report = runner.run(60)
    finally:
        inputs.close()
        outputs.close()
    assert report.faults == ()
    assert wrong == []
    assert len(states) >= 2
    assert not any(factory.pin(pin).state for pin in expected_levels(wiring, record_outputs))
