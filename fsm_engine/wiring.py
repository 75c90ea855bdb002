"""Wiring files: which GPIO pins a machine's inputs and outputs use, read strictly and checked.

A wiring file is YAML (read by :mod:`fsm_engine.documents`, so positions are exact and YAML 1.1
booleans stay text), validated by ``schemas/wiring.schema.json``, then checked against the
machine: every pin a GPIO pin, every input and output wired, every output value given an
action, no pin used twice. All problems come at once in one
:class:`~fsm_engine.errors.ScriptError`.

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
from dataclasses import dataclass
from typing import Any

from .codes import E602, E614
from .documents import YamlDocument, read_document
from .errors import Diagnostic, Location, clip, did_you_mean, document_error, file_order
from .model import Machine, frozen_mapping

__all__ = ["WIRING_SCHEMA_FILE", "DigitalOutputWiring", "InputWiring", "MotorWiring", "Wiring",
           "load_wiring"]

WIRING_SCHEMA_FILE = "schemas/wiring.schema.json"
"""Where the wiring schema is, relative to the shipped data root."""

Pin = int | str
"""A pin as gpiozero names it: a BCM number or a name like ``"GPIO17"``."""


@dataclass(frozen=True, slots=True)
class InputWiring:
    """A machine input read from a digital input pin; the pin level (0/1) is the raw value."""

    name: str
    pin: Pin
    pull_up: bool = False


@dataclass(frozen=True, slots=True)
class MotorWiring:
    """A machine output driving a ``gpiozero.Motor``.

    Attributes:
        actions: output value → ``"forward"``, ``"backward"`` or ``"stop"``.
    """

    name: str
    forward_pin: Pin
    backward_pin: Pin
    actions: Mapping[str, str]
    pwm: bool = True
    speed: float = 1.0


@dataclass(frozen=True, slots=True)
class DigitalOutputWiring:
    """A machine output driving a ``gpiozero.DigitalOutputDevice``; actions are on/off."""

    name: str
    pin: Pin
    actions: Mapping[str, str]


OutputWiring = MotorWiring | DigitalOutputWiring


@dataclass(frozen=True, slots=True)
class Wiring:
    """A checked wiring file."""

    source: str
    inputs: tuple[InputWiring, ...]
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
    return _build(doc)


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
    for name in data["inputs"]:
        if name in inputs and inputs[name].range is not None:
            yield _problem(doc, ("inputs", name), f"input {name} is a number input; wiring a "
                           "number sensor (a DistanceSensor, an analog channel) is not supported "
                           "yet", hint="read it in Python and hand the readings to "
                           "Interpreter.step_with, or run with --inputs from a CSV script")
        elif name in inputs and inputs[name].latched:
            yield _problem(doc, ("inputs", name), f"input {name} is latched; the GPIO wiring "
                           "does not latch presses between ticks yet (only CSV scripts do)",
                           hint="drop 'latched: true' to run it on hardware, or use a tick "
                                "shorter than the shortest press")
        elif name in inputs:
            raw = set(inputs[name].raw_values)
            if raw != {0, 1} or not all(isinstance(r, int) for r in raw):
                yield _problem(doc, ("inputs", name), f"input {name} has raw values "
                               f"{sorted(raw, key=str)!r}; a digital pin reads 0 or 1")
    for name, entry in data["outputs"].items():
        if name in outputs:
            yield from _action_problems(doc, name, entry, outputs[name].values)
    yield from _pin_reuse(doc)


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


def _pins(doc: YamlDocument) -> Iterator[tuple[tuple[str | int, ...], object]]:
    for name, entry in doc.data["inputs"].items():
        yield ("inputs", name, "pin"), entry["pin"]
    for name, entry in doc.data["outputs"].items():
        if "digital" in entry:
            yield ("outputs", name, "digital", "pin"), entry["digital"]["pin"]
        else:
            for end in ("forward", "backward"):
                yield ("outputs", name, "motor", end), entry["motor"][end]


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
    for path, pin in _pins(doc):
        problem = pin_problem(pin)
        if problem is not None:
            yield Diagnostic(E614, f"pin {clip(repr(pin))}: {problem}", doc.value_location(path))


def _pwm_problems(doc: YamlDocument) -> Iterator[Diagnostic]:
    for name, entry in doc.data["outputs"].items():
        speed = entry.get("speed", 1.0)
        if entry.get("pwm", True) is False and speed != 1:
            yield Diagnostic(E602, f"{name}: speed {speed} needs PWM, but pwm is false",
                             doc.value_location(("outputs", name, "speed")),
                             hint="set pwm: true, or leave speed out (full speed)")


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
    seen: dict[object, tuple[tuple[str | int, ...], object]] = {}
    for path, pin in _pins(doc):
        key = pin_key(pin)
        if key in seen:
            first_path, first_pin = seen[key]
            first = Location("", path=first_path).json_path
            same = "" if first_pin == pin else f" (as {first_pin!r}: the same pin)"
            yield _problem(doc, path, f"pin {pin!r} is already used by {first}{same}",
                           key=False)
        else:
            seen[key] = (path, pin)


def _output(name: str, entry: Mapping[str, Any]) -> OutputWiring:
    actions = frozen_mapping(entry["actions"])
    if "digital" in entry:
        return DigitalOutputWiring(name, entry["digital"]["pin"], actions)
    return MotorWiring(name, entry["motor"]["forward"], entry["motor"]["backward"], actions,
                       entry.get("pwm", True), float(entry.get("speed", 1.0)))


def _build(doc: YamlDocument) -> Wiring:
    inputs = tuple(InputWiring(name, entry["pin"], entry.get("pull_up", False))
                   for name, entry in doc.data["inputs"].items())
    outputs = tuple(_output(name, entry) for name, entry in doc.data["outputs"].items())
    return Wiring(doc.source, inputs, outputs)
