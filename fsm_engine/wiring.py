"""Wiring files: which GPIO pins a machine's inputs and outputs use, read strictly and checked.

A wiring file is YAML (read by :mod:`fsm_engine.documents`, so positions are exact and YAML 1.1
booleans stay text), validated by ``schemas/wiring.schema.json``, then checked against the
machine: every pin a GPIO pin, every input and output wired to a device that can give its
values (a digital pin for a bool or enum input, a ``DistanceSensor`` or an ``MCP3008`` channel
for a number input), every value of a motor or digital output given an action, every value of
a lamps output (one pin per lamp) an output value, no pin used twice. All problems come
at once in one :class:`~fsm_engine.errors.ScriptError`.

Pin names are gpiozero's. With gpiozero installed (the ``gpio`` extra) each pin is looked up
by its ``board_info.to_gpio()`` for the 40-pin header, so a pin is refused exactly when gpiozero
would refuse it (E614, at its line and column), and ``17``, ``"GPIO17"``, ``"BCM17"``,
``"BOARD11"``, ``"J8:11"`` and ``"WPI0"`` are one pin. Without gpiozero, BCM numbers 0-27 and
their ``GPIO``/``BCM`` names are checked and resolved; ``BOARD``/``J8:``/``WPI`` names are
accepted as written and compared as written (``"BOARD11"`` and ``17`` are not seen as one pin),
and gpiozero checks them when the pins are opened. gpiozero is imported only for that lookup;
never the interpreter or the CLI.
"""

from __future__ import annotations

import functools
import importlib
import os
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, cast

from .codes import E602, E614, E617, E618, E619, E622, E623, E624
from .documents import YamlDocument, read_document
from .errors import Diagnostic, Location, clip, did_you_mean, document_error, file_order
from .expr.parser import DurationError, duration_hint, parse_duration_ms
from .model import Input, Machine, frozen_mapping
from .units import LENGTH_UNITS, distance_problem, distance_top

__all__ = ["SPI_PINS", "WIRING_SCHEMA_FILE", "AnalogWiring", "DigitalOutputWiring",
           "DistanceWiring", "InputWiring", "Lamp", "LampsWiring", "MotorWiring", "Wiring",
           "load_wiring"]

WIRING_SCHEMA_FILE = "schemas/wiring.schema.json"
"""Where the wiring schema is, relative to the shipped data root."""

Pin = int | str
"""A pin as gpiozero names it: a BCM number or a name like ``"GPIO17"``."""


@dataclass(frozen=True, slots=True)
class InputWiring:
    """A machine input read from a digital input pin; the pin level (0/1) is the raw value.

    Attributes:
        latched: the raw level (0 or 1) that a latched input's true value reads, or ``None``
            for an input that is not latched (docs/semantics.md S34).
    """

    name: str
    pin: Pin
    pull_up: bool = False
    latched: int | None = None


@dataclass(frozen=True, slots=True)
class DistanceWiring:
    """A number input read from a gpiozero ``DistanceSensor`` (HC-SR04).

    Attributes:
        max_distance: metres, gpiozero's ``max_distance``: readings are capped there.
        top: ``max_distance`` in the input's unit; a reading of ``max_distance`` is ``top``.
    """

    name: str
    echo: Pin
    trigger: Pin
    max_distance: float
    top: float


@dataclass(frozen=True, slots=True)
class AnalogWiring:
    """A number input read from a channel of a gpiozero ``MCP3008`` on SPI port 0.

    Attributes:
        device: the chip select, 0 (CE0) or 1 (CE1).
        low: the input's range bottom, which 0 V reads.
        high: the input's range top, which full scale reads.
    """

    name: str
    channel: int
    device: int
    low: float
    high: float


AnyInputWiring = InputWiring | DistanceWiring | AnalogWiring

SPI_PINS = {"clock": 11, "mosi": 10, "miso": 9}
"""The BCM pins of SPI port 0, which every MCP3008 channel shares; chip select 0 is GPIO8 and
chip select 1 GPIO7."""
_CHIP_SELECT = (8, 7)


@dataclass(frozen=True, slots=True)
class MotorWiring:
    """A machine output driving a ``gpiozero.Motor``.

    Attributes:
        actions: output value → ``"forward"``, ``"backward"`` or ``"stop"``.
        speeds: output value → speed (0 to 1) passed to ``forward()`` / ``backward()``; a
            moving value not listed runs at 1.
    """

    name: str
    forward_pin: Pin
    backward_pin: Pin
    actions: Mapping[str, str]
    pwm: bool = True
    speeds: Mapping[str, float] = field(default_factory=dict)

    def speed(self, value: str) -> float:
        """The speed of output value ``value``: its entry in ``speeds``, else 1 (full)."""
        return self.speeds.get(value, 1.0)


@dataclass(frozen=True, slots=True)
class DigitalOutputWiring:
    """A machine output driving a ``gpiozero.DigitalOutputDevice``; actions are on/off."""

    name: str
    pin: Pin
    actions: Mapping[str, str]


@dataclass(frozen=True, slots=True)
class Lamp:
    """One lamp that an output value lights: its pin, steady or blinking.

    Attributes:
        blink_s: seconds on, then as many off, repeated; ``None`` for a steady light.
    """

    pin: Pin
    blink_s: float | None = None


@dataclass(frozen=True, slots=True)
class LampsWiring:
    """A machine output shown on lamps, one ``gpiozero.DigitalOutputDevice`` per pin.

    Attributes:
        pins: every pin of the output, each physical pin once, in the order written.
        lit: output value → the lamps it lights; every other pin of the output is off. A
            value not listed lights nothing.
    """

    name: str
    pins: tuple[Pin, ...]
    lit: Mapping[str, tuple[Lamp, ...]]

    def lamps(self, value: str) -> tuple[Lamp, ...]:
        """The lamps that output value ``value`` lights (none for a value not listed)."""
        return self.lit.get(value, ())


OutputWiring = MotorWiring | DigitalOutputWiring | LampsWiring


@dataclass(frozen=True, slots=True)
class Wiring:
    """A checked wiring file."""

    source: str
    inputs: tuple[AnyInputWiring, ...]
    outputs: tuple[OutputWiring, ...]


def load_wiring(path: str | os.PathLike[str], machine: Machine) -> Wiring:
    """Read the wiring file at ``path`` and check it against ``machine``.

    Raises:
        ScriptError: with every problem, each at its file, line and column (``kind`` is
            ``"wiring"``).
    """
    doc = read_document(path, "wiring")
    problems = list(_pin_problems(doc)) + list(_pwm_problems(doc))
    if not problems:
        problems = list(_machine_problems(doc, machine))
    problems.sort(key=file_order)
    if problems:
        raise document_error("wiring", problems)
    return _build(doc, machine)


def _problem(doc: YamlDocument, path: tuple[str | int, ...], message: str,
             hint: str | None = None, *, key: bool = True) -> Diagnostic:
    where = doc.key_location(path) if key else doc.value_location(path)
    return Diagnostic(E602, message, where, hint=hint)


def _machine_problems(doc: YamlDocument, machine: Machine) -> Iterator[Diagnostic]:
    data = doc.data
    if data.get("machine", machine.name) != machine.name:
        yield _problem(doc, ("machine",), f"this wiring is for machine {data['machine']!r}, "
                       f"not {machine.name!r}", key=False)
    inputs = {item.name: item for item in machine.inputs}
    outputs = {item.name: item for item in machine.outputs}
    yield from _wired_names(doc, "inputs", list(inputs))
    yield from _wired_names(doc, "outputs", list(outputs))
    for name, entry in data["inputs"].items():
        if name in inputs:
            yield from _input_problems(doc, inputs[name], entry)
    yield from _channel_reuse(doc)
    for name, entry in data["outputs"].items():
        if name in outputs and "lamps" in entry:
            yield from _lamp_problems(doc, name, entry["lamps"], outputs[name].values)
        elif name in outputs:
            yield from _action_problems(doc, name, entry, outputs[name].values)
            yield from _speed_problems(doc, name, entry, outputs[name].values)
    yield from _pin_reuse(doc)


def _input_problems(doc: YamlDocument, item: Input,
                    entry: Mapping[str, Any]) -> Iterator[Diagnostic]:
    path = ("inputs", item.name)
    if "distance" in entry:
        problem = distance_problem(item, entry["distance"].get("max_distance"))
        if problem is not None:
            code, message, hint = problem
            yield Diagnostic(code, message, doc.key_location((*path, "distance")), hint=hint)
    elif "analog" in entry:
        if item.range is None:
            yield Diagnostic(E617, f"input {item.name} is a {item.type} input; an analog "
                             "channel feeds a number input", doc.key_location((*path, "analog")),
                             hint="declare it as type: number with a range, or wire it to a "
                                  "digital pin: {pin: N}")
    elif item.range is not None:
        yield Diagnostic(E617, f"input {item.name} is a number input; a digital pin reads 0 "
                         "or 1", doc.key_location((*path, "pin")),
                         hint="wire it to a DistanceSensor (distance: {echo: N, trigger: N}) "
                              "or an MCP3008 channel (analog: {channel: N})")
    else:
        raw = set(item.raw_values)
        if raw != {0, 1} or not all(isinstance(r, int) for r in raw):
            yield _problem(doc, path, f"input {item.name} has raw values "
                           f"{sorted(raw, key=str)!r}; a digital pin reads 0 or 1")


def _channel_reuse(doc: YamlDocument) -> Iterator[Diagnostic]:
    seen: dict[tuple[int, int], str] = {}
    for name, entry in doc.data["inputs"].items():
        if "analog" not in entry:
            continue
        key = (entry["analog"].get("device", 0), entry["analog"]["channel"])
        if key in seen:
            yield Diagnostic(E619, f"channel {key[1]} of the MCP3008 on CE{key[0]} is already "
                             f"read by {seen[key]}", doc.value_location(("inputs", name, "analog")),
                             hint="each channel carries one input; use another channel")
        else:
            seen[key] = name


def _wired_names(doc: YamlDocument, section: str, declared: list[str]) -> Iterator[Diagnostic]:
    wired = doc.data[section]
    for name in wired:
        if name not in declared:
            yield _problem(doc, (section, name), f"the machine has no {section[:-1]} {name!r}",
                           did_you_mean(name, declared))
    for name in declared:
        if name not in wired:
            yield _problem(doc, (section,), f"{section[:-1]} {name!r} is not wired",
                           f"add {name}: under {section}:")


def _action_problems(doc: YamlDocument, name: str, entry: Mapping[str, Any],
                     values: tuple[str, ...]) -> Iterator[Diagnostic]:
    actions = entry["actions"]
    for value in actions:
        if value not in values:
            yield _problem(doc, ("outputs", name, "actions", value),
                           f"{name} has no value {value!r}", did_you_mean(value, values)
                           or f"values: {', '.join(values)}")
    for value in values:
        if value not in actions:
            yield _problem(doc, ("outputs", name, "actions"), f"no action for {name}={value}",
                           "every output value needs one")


def _speed_problems(doc: YamlDocument, name: str, entry: Mapping[str, Any],
                    values: tuple[str, ...]) -> Iterator[Diagnostic]:
    actions = entry["actions"]
    for value in entry.get("speeds", {}):
        where = doc.key_location(("outputs", name, "speeds", value))
        if value not in values:
            yield Diagnostic(E618, f"{name} has no value {value!r}", where,
                             hint=did_you_mean(value, values) or f"values: {', '.join(values)}")
        elif actions.get(value) == "stop":
            yield Diagnostic(E618, f"{name}={value} stops the motor; a speed for it means "
                             "nothing", where, hint=f"leave {value} out of speeds")


def _lamp_problems(doc: YamlDocument, name: str, lamps: Mapping[str, Any],
                   values: tuple[str, ...]) -> Iterator[Diagnostic]:
    for value, lamp in lamps.items():
        path = ("outputs", name, "lamps", value)
        if value not in values:
            yield Diagnostic(E622, f"{name} has no value {value!r}", doc.key_location(path),
                             hint=did_you_mean(value, values) or f"values: {', '.join(values)}")
        if isinstance(lamp, dict) and "blink" in lamp:
            problem = _blink_problem(lamp["blink"])
            if problem is not None:
                yield Diagnostic(E623, f"{name}={value}: {problem[0]}",
                                 doc.value_location((*path, "blink")), hint=problem[1])
        seen: dict[object, object] = {}
        for where, pin in _lamp_pins(path, lamp):
            key = pin_key(pin)
            if key in seen:
                same = "" if seen[key] == pin else f" (as {seen[key]!r}: the same pin)"
                yield Diagnostic(E624, f"{name}={value} lists pin {pin!r} twice{same}",
                                 doc.value_location(where), hint="list each lamp once")
            else:
                seen[key] = pin


def _blink_problem(blink: object) -> tuple[str, str] | None:
    """(why, hint) when ``blink`` is no blink period (a duration above zero), else ``None``."""
    how = "write a duration such as 0.5s or 500ms: that long on, then that long off"
    if not isinstance(blink, str):
        return f"blink {clip(repr(blink))} is not a duration", duration_hint(blink) or how
    try:
        ms = parse_duration_ms(blink)
    except DurationError as exc:
        return exc.message, exc.hint
    return (f"blink {blink} is zero: a blinking lamp needs time on", how) if ms == 0 else None


def _lamp_pins(path: tuple[str | int, ...],
               lamp: object) -> Iterator[tuple[tuple[str | int, ...], object]]:
    """(data path, pin) of each pin that one value's entry under ``lamps`` lights."""
    if isinstance(lamp, dict):
        path, lamp = (*path, "pin"), lamp["pin"]
    if isinstance(lamp, list):
        yield from (((*path, i), pin) for i, pin in enumerate(lamp))
    else:
        yield path, lamp


_Placed = tuple[tuple[str | int, ...], object, str | None]
"""(data path, pin, lamps output): the lamps output that a pin belongs to, else ``None``."""


def _pins(doc: YamlDocument) -> Iterator[_Placed]:
    chips: set[int] = set()
    for name, entry in doc.data["inputs"].items():
        if "distance" in entry:
            for end in ("echo", "trigger"):
                yield ("inputs", name, "distance", end), entry["distance"][end], None
        elif "analog" in entry:
            # Every channel shares the SPI bus, and a chip's channels its select pin: only the
            # first channel claims them.
            where = ("inputs", name, "analog")
            if not chips:
                yield from ((where, pin, None) for pin in SPI_PINS.values())
            device = entry["analog"].get("device", 0)
            if device not in chips:
                chips.add(device)
                yield where, _CHIP_SELECT[device], None
        else:
            yield ("inputs", name, "pin"), entry["pin"], None
    for name, entry in doc.data["outputs"].items():
        if "digital" in entry:
            yield ("outputs", name, "digital", "pin"), entry["digital"]["pin"], None
        elif "lamps" in entry:
            for value, lamp in entry["lamps"].items():
                for at, pin in _lamp_pins(("outputs", name, "lamps", value), lamp):
                    yield at, pin, name
        else:
            for end in ("forward", "backward"):
                yield ("outputs", name, "motor", end), entry["motor"][end], None


# Every Raspberry Pi with the 40-pin J8 header (the B+ onwards) numbers it the same way; the
# Pi 4 Model B stands for them all.
_HEADER_BOARD_REVISION = 0xC03111
_BCM_COUNT = 28  # GPIO0-GPIO27 on the header
_BCM_NAME = re.compile(r"(GPIO|BCM)?(0|[1-9][0-9]?)", re.ASCII)  # as gpiozero: case matters
_HEADER_NAME = re.compile(r"(BOARD|J8:|WPI)(0|[1-9][0-9]?)", re.ASCII)


@functools.cache
def _board_info() -> Any | None:
    """gpiozero's description of the 40-pin header, or ``None`` without gpiozero."""
    try:
        pi = importlib.import_module("gpiozero.pins.pi")
    except ImportError:
        return None
    return pi.PiBoardInfo.from_revision(_HEADER_BOARD_REVISION)


def _bcm_number(pin: object) -> int | None:
    """The BCM number of ``17`` / ``"17"`` / ``"GPIO17"`` / ``"BCM17"``, else ``None``."""
    if isinstance(pin, int) and not isinstance(pin, bool):
        return pin
    match = _BCM_NAME.fullmatch(pin) if isinstance(pin, str) else None
    return int(match[2]) if match else None


def pin_problem(pin: object) -> str | None:
    """Why ``pin`` is not a GPIO pin of the 40-pin header, or ``None`` if it is one.

    gpiozero's own answer when it is installed; without it, BCM numbers and names are checked
    and header names (``BOARD11``, ``J8:11``, ``WPI0``) are left to gpiozero when the pins are
    opened. Refused here, at its line and column (E614), rather than with no position (E611).
    """
    if isinstance(pin, bool) or not isinstance(pin, int | str):
        return "not a pin: write a BCM number (17) or a name like GPIO17 or BOARD11"
    board = _board_info()
    if board is not None:
        try:
            board.to_gpio(pin)
        except ValueError as exc:  # gpiozero's PinInvalidPin, or int() of a huge number
            return clip(str(exc))
        return None
    number = _bcm_number(pin)
    if number is not None:
        return None if 0 <= number < _BCM_COUNT else \
            f"there is no GPIO{number}; BCM numbers are 0 to 27"
    if isinstance(pin, str) and _HEADER_NAME.fullmatch(pin):
        return None  # gpiozero (the gpio extra) is needed to map header pins
    return "not a pin: write a BCM number (17) or a name like GPIO17 or BOARD11"


def _pin_problems(doc: YamlDocument) -> Iterator[Diagnostic]:
    for path, pin, _ in _pins(doc):
        problem = pin_problem(pin)
        if problem is not None:
            yield Diagnostic(E614, f"pin {clip(repr(pin))}: {problem}", doc.value_location(path))


def _pwm_problems(doc: YamlDocument) -> Iterator[Diagnostic]:
    for name, entry in doc.data["outputs"].items():
        if "lamps" in entry or entry.get("pwm", True) is not False:
            continue
        for value, speed in entry.get("speeds", {}).items():
            if speed != 1:
                yield Diagnostic(E602, f"{name}: speed {speed} needs PWM, but pwm is false",
                                 doc.value_location(("outputs", name, "speeds", value)),
                                 hint="set pwm: true, or leave the speed out (full speed)")


def pin_key(pin: object) -> object:
    """One key per physical pin of a valid ``pin`` (see :func:`pin_problem`): ``"GPIO17"`` for
    ``17``, ``"BCM17"``, ``"BOARD11"``, ``"J8:11"``, ``"WPI0"`` by gpiozero when it is
    installed; without it BCM numbers and names are resolved and other names kept as written."""
    board = _board_info()
    if board is not None:
        return str(board.to_gpio(pin))
    number = _bcm_number(pin)
    return pin if number is None else f"GPIO{number}"


def _pin_reuse(doc: YamlDocument) -> Iterator[Diagnostic]:
    seen: dict[object, _Placed] = {}
    for path, pin, lamps in _pins(doc):
        key = pin_key(pin)
        if key in seen:
            first_path, first_pin, first_lamps = seen[key]
            if lamps is not None and lamps == first_lamps:
                continue  # one lamp lit by several values of its output (twice in one: E624)
            first = Location("", path=first_path).json_path
            same = "" if first_pin == pin else f" (as {first_pin!r}: the same pin)"
            yield _problem(doc, path, f"pin {pin!r} is already used by {first}{same}",
                           key=False)
        else:
            seen[key] = (path, pin, lamps)


def _lamps(name: str, lamps: Mapping[str, Any]) -> LampsWiring:
    pins: dict[object, Pin] = {}  # physical pin -> the name it is first written as
    lit: dict[str, tuple[Lamp, ...]] = {}
    for value, lamp in lamps.items():
        blink = lamp.get("blink") if isinstance(lamp, dict) else None
        blink_s = None if blink is None else parse_duration_ms(blink) / 1000
        lit_pins = []
        for _, pin in _lamp_pins((), lamp):
            # Checked: a pin is an int or a str (the schema), and a GPIO pin (pin_problem).
            lit_pins.append(pins.setdefault(pin_key(pin), cast(Pin, pin)))
        lit[value] = tuple(Lamp(pin, blink_s) for pin in lit_pins)
    return LampsWiring(name, tuple(pins.values()), MappingProxyType(lit))


def _output(name: str, entry: Mapping[str, Any]) -> OutputWiring:
    if "lamps" in entry:
        return _lamps(name, entry["lamps"])
    actions = frozen_mapping(entry["actions"])
    if "digital" in entry:
        return DigitalOutputWiring(name, entry["digital"]["pin"], actions)
    speeds = MappingProxyType({v: float(s) for v, s in entry.get("speeds", {}).items()})
    return MotorWiring(name, entry["motor"]["forward"], entry["motor"]["backward"], actions,
                       entry.get("pwm", True), speeds)


def _input(item: Input, entry: Mapping[str, Any]) -> AnyInputWiring:
    if "distance" in entry:
        sensor = entry["distance"]
        given = sensor.get("max_distance")
        top = distance_top(item, given)
        metres = float(given) if given is not None else top / LENGTH_UNITS[item.unit]
        return DistanceWiring(item.name, sensor["echo"], sensor["trigger"], metres, top)
    if "analog" in entry:
        assert item.range is not None  # checked: an analog channel feeds a number input
        low, high = item.range
        return AnalogWiring(item.name, entry["analog"]["channel"],
                            entry["analog"].get("device", 0), low, high)
    latched = None
    if item.latched:
        # Checked: a digital input's raw values are the ints 0 and 1.
        latched = next(int(raw) for raw, value in item.encoding if value is True)
    return InputWiring(item.name, entry["pin"], entry.get("pull_up", False), latched)


def _build(doc: YamlDocument, machine: Machine) -> Wiring:
    inputs = tuple(_input(machine.input(name), entry)
                   for name, entry in doc.data["inputs"].items())
    outputs = tuple(_output(name, entry) for name, entry in doc.data["outputs"].items())
    return Wiring(doc.source, inputs, outputs)
