"""gpiozero adapter: input and output providers for the pins a wiring file names.

gpiozero (the optional extra ``robot-fsm-engine[gpio]``) is imported only when devices are opened,
so the rest of fsm-engine works without it. Inputs read the raw pin level (0 low, 1 high) of a
``DigitalInputDevice``; the machine's ``encoding`` says what a level means (an FC-51 IR module
reads 0 when it sees something). A latched input also listens for the pin's edges, so a press
between two ticks is read at the next one (docs/semantics.md S34). A number input reads a
``DistanceSensor`` (metres, in the input's unit) or an ``MCP3008`` channel (scaled to the
input's range). Outputs call ``forward(speed)`` / ``backward(speed)`` / ``stop()`` on a
``Motor``, or ``on()`` / ``off()`` on a ``DigitalOutputDevice``, as the wiring's actions say;
a lamps output lights, blinks or switches off one ``DigitalOutputDevice`` per lamp pin.
Never imports the interpreter or the CLI.
"""

from __future__ import annotations

import functools
import importlib
import threading
import warnings
from collections.abc import Callable, Mapping
from types import ModuleType
from typing import Any

from .codes import E610, E611
from .errors import Diagnostic, Location, ScriptError
from .model import RawValue
from .units import scale_to_range
from .wiring import (
    AnalogWiring,
    AnyInputWiring,
    DistanceWiring,
    InputWiring,
    Lamp,
    LampsWiring,
    MotorWiring,
    OutputWiring,
    Wiring,
)

__all__ = ["FIRST_READING_S", "GpioInputs", "GpioOutputs", "import_gpiozero"]


def import_gpiozero(source: str = "gpiozero") -> ModuleType:
    """The ``gpiozero`` module.

    Args:
        source: the wiring file that needs it, named in the error.

    Raises:
        ScriptError: it is not installed, with the command that installs it.
    """
    try:
        return importlib.import_module("gpiozero")
    except ImportError as exc:
        raise ScriptError([Diagnostic(E610, "the GPIO pins of a wiring file need gpiozero, "
                                      "which is not installed", Location(source),
                                      hint="pip install 'robot-fsm-engine[gpio]'")]) from exc


def _opened(wiring: Wiring, name: str, make: Callable[[], Any]) -> Any:
    # gpiozero warns once per pin library it cannot load before it settles on one (or on
    # none): on a computer without GPIO, four warnings with paths before our error. Those are
    # kept for the error, if no library loads; every other warning is shown as it would be.
    gpiozero_exc = importlib.import_module("gpiozero.exc")
    fallback = gpiozero_exc.PinFactoryFallback
    failure: Exception | None = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.filterwarnings("always", category=fallback)
        try:
            device = make()
        except Exception as exc:  # gpiozero raises its own tree, plus ValueError/OSError
            failure = exc
    tried = []
    for message in caught:
        if issubclass(message.category, fallback):
            tried.append(str(message.message).removeprefix("Falling back from "))
        else:
            warnings.showwarning(message.message, message.category, message.filename,
                                 message.lineno, message.file, message.line)
    if failure is None:
        return device
    no_library = isinstance(failure, gpiozero_exc.BadPinFactory)
    raise ScriptError([_cannot_open(wiring, name, failure, tried, no_library)]) from failure


def _cannot_open(wiring: Wiring, name: str, failure: Exception, tried: list[str],
                 no_library: bool) -> Diagnostic:
    """E611 for ``failure``; ``tried``: the pin libraries gpiozero fell back from."""
    where = Location(wiring.source)
    if no_library and tried:
        return Diagnostic(
            E611, f"cannot open the pins of {name}: no GPIO pin library works on this "
            f"computer ({'; '.join(tried)})", where,
            hint="on a Raspberry Pi, install one: pip install lgpio (or sudo apt install "
            "python3-lgpio); to try the wiring on another computer, set "
            "GPIOZERO_PIN_FACTORY=mock (pins that only pretend)")
    hint = ("set GPIOZERO_PIN_FACTORY to lgpio, rpigpio, pigpio, native or mock, or unset it "
            "to let gpiozero choose" if no_library  # it names a library gpiozero lacks
            else "check the pin numbers and that no other program uses them")
    return Diagnostic(E611, f"cannot open the pins of {name}: {failure}", where, hint=hint)


FIRST_READING_S = 2.0
"""How long opening a ``DistanceSensor`` waits for its first full set of echoes (gpiozero
needs 9, 60 ms apart) before it calls the sensor unwired."""


class _Latch:
    """Remembers an edge to a latched input's true level until the next tick takes it (S34).

    gpiozero calls :meth:`saw` from its own thread on the edge; the lock makes take-and-clear
    one step, so an edge is counted for exactly one tick.
    """

    def __init__(self, level: int) -> None:
        self.level = level
        self._seen = False
        self._lock = threading.Lock()

    def saw(self) -> None:
        with self._lock:
            self._seen = True

    def take(self) -> bool:
        with self._lock:
            seen, self._seen = self._seen, False
        return seen


class _Pin:
    """A digital input: the pin's level, or the latched level when an edge came since."""

    def __init__(self, gpiozero: ModuleType, item: InputWiring, pin_factory: Any) -> None:
        self.device = gpiozero.DigitalInputDevice(item.pin, pull_up=item.pull_up,
                                                  pin_factory=pin_factory)
        self.latch = None if item.latched is None else _Latch(item.latched)
        if self.latch is not None:
            # gpiozero's "active" is the high level, or the low one with a pull-up.
            active = 0 if item.pull_up else 1
            if item.latched == active:
                self.device.when_activated = self.latch.saw
            else:
                self.device.when_deactivated = self.latch.saw

    def read(self) -> RawValue:
        device = self.device
        # A closed device has no pin; asking for its value then raises GPIODeviceClosed.
        level = int(device.pin.state) if device.pin is not None else device.value
        # The level first, then the edge: an edge between the two still counts for this tick.
        if self.latch is not None and self.latch.take():
            return self.latch.level
        return level

    def close(self) -> None:
        self.device.close()


class _Distance:
    """A ``DistanceSensor``: gpiozero's 0-1 value (distance / max_distance) in the unit."""

    def __init__(self, gpiozero: ModuleType, item: DistanceWiring, pin_factory: Any) -> None:
        self.item = item
        self.device = gpiozero.DistanceSensor(echo=item.echo, trigger=item.trigger,
                                              max_distance=item.max_distance,
                                              pin_factory=pin_factory)
        # gpiozero's value waits for the first full queue of echoes, and for ever without
        # them: wait here, bounded, so an unwired sensor fails at open, not at tick 1.
        first = threading.Thread(target=lambda: self.device.value, daemon=True)
        first.start()
        first.join(FIRST_READING_S)
        if first.is_alive():
            self.device.close()
            raise OSError(f"no echo within {FIRST_READING_S:g} s on echo pin {item.echo} "
                          f"(trigger pin {item.trigger})")

    def read(self) -> RawValue:
        return _reading(self.item.name, self.device.value, 0.0, self.item.top)

    def close(self) -> None:
        # gpiozero's DistanceSensor.close() lets go of its trigger before it stops the thread
        # that fires it, so a reading in between raises in that thread: stop the thread first.
        queue = getattr(self.device, "_queue", None)
        if queue is not None:
            queue.stop()
        self.device.close()


class _Analog:
    """An ``MCP3008`` channel: its raw code (0 to 1023) scaled to the input's range.

    The raw code, not gpiozero's ``value``: that one is ``(2 * (raw + 1024) / 2047) - 1``, so
    0 V would read a little above the bottom of the range.
    """

    def __init__(self, gpiozero: ModuleType, item: AnalogWiring, pin_factory: Any) -> None:
        self.item = item
        self.device = gpiozero.MCP3008(channel=item.channel, port=0, device=item.device,
                                       pin_factory=pin_factory)

    def read(self) -> RawValue:
        device = self.device
        fraction = device.raw_value / (2 ** device.bits - 1)
        return _reading(self.item.name, fraction, self.item.low, self.item.high)

    def close(self) -> None:
        self.device.close()


def _reading(name: str, fraction: object, low: float, high: float) -> RawValue:
    """``fraction`` of the way from ``low`` to ``high``; anything but a number from 0 to 1 is
    refused (the interpreter then stops with a ProviderError, S17), never guessed."""
    # NaN fails 0 <= NaN, so it is refused with the rest.
    if isinstance(fraction, bool) or not isinstance(fraction, int | float) \
            or not 0 <= fraction <= 1:
        raise ValueError(f"{name}: the sensor gave {fraction!r}, not a reading from 0 to 1")
    return scale_to_range(fraction, low, high)


def _device(gpiozero: ModuleType, item: AnyInputWiring, pin_factory: Any) -> Any:
    if isinstance(item, DistanceWiring):
        return _Distance(gpiozero, item, pin_factory)
    if isinstance(item, AnalogWiring):
        return _Analog(gpiozero, item, pin_factory)
    return _Pin(gpiozero, item, pin_factory)


class _Lamps:
    """A lamps output: one ``DigitalOutputDevice`` per pin; :meth:`show` lights a value's lamps.

    Only a change of value touches the pins: ``blink()`` starts its cycle again when called,
    so calling it at every tick would hold a lamp that blinks slower than the tick on.
    """

    def __init__(self, item: LampsWiring, devices: Mapping[object, Any]) -> None:
        self.item = item
        self.devices = devices
        self.shown: str | None = None

    def show(self, value: str) -> None:
        if value == self.shown:
            return
        lit: dict[object, Lamp] = {lamp.pin: lamp for lamp in self.item.lamps(value)}
        for pin, device in self.devices.items():
            lamp = lit.get(pin)
            if lamp is None:
                device.off()
            elif lamp.blink_s is None:
                device.on()
            else:
                device.blink(on_time=lamp.blink_s, off_time=lamp.blink_s)
        self.shown = value


class GpioInputs:
    """Input provider: the level of each wired input pin, the reading of each number sensor.

    Args:
        wiring: the checked wiring.
        pin_factory: a gpiozero pin factory (``MockFactory()`` in tests); gpiozero's default
            otherwise.
    """

    def __init__(self, wiring: Wiring, pin_factory: Any = None) -> None:
        gpiozero = import_gpiozero(wiring.source)
        self._devices: dict[str, Any] = {}
        try:
            for item in wiring.inputs:
                self._devices[item.name] = _opened(
                    wiring, item.name, functools.partial(_device, gpiozero, item, pin_factory))
        except ScriptError:
            self.close()
            raise

    def read(self, time_ms: int) -> Mapping[str, RawValue]:
        """``{input: raw value}``: each pin's level (0 or 1; for a latched input, its true
        level if an edge to it came since the last read) and each number sensor's reading.

        Raises:
            gpiozero.GPIODeviceClosed: the pins were released (or lost).
            ValueError: a number sensor gave no reading from 0 to 1.
        """
        return {name: device.read() for name, device in self._devices.items()}

    def close(self) -> None:
        """Release the pins; reading them afterwards raises."""
        for device in self._devices.values():
            device.close()


class GpioOutputs:
    """Output provider: drives each wired output's device as its actions say.

    Args:
        wiring: the checked wiring.
        pin_factory: a gpiozero pin factory, as for :class:`GpioInputs`.
    """

    def __init__(self, wiring: Wiring, pin_factory: Any = None) -> None:
        gpiozero = import_gpiozero(wiring.source)
        self._devices: list[Any] = []
        # Per output, what shows a value on its device: the device calls are looked up once
        # here, not at every tick.
        self._shows: dict[str, Callable[[str], object]] = {}
        try:
            for item in wiring.outputs:
                self._shows[item.name] = self._open(gpiozero, wiring, item, pin_factory)
        except ScriptError:
            self.close()
            raise

    def _open(self, gpiozero: ModuleType, wiring: Wiring, item: OutputWiring,
              pin_factory: Any) -> Callable[[str], object]:
        if isinstance(item, LampsWiring):
            devices: dict[object, Any] = {}
            for pin in item.pins:
                devices[pin] = _opened(wiring, item.name, functools.partial(
                    gpiozero.DigitalOutputDevice, pin, pin_factory=pin_factory))
                self._devices.append(devices[pin])
            return _Lamps(item, devices).show
        if isinstance(item, MotorWiring):
            device = _opened(wiring, item.name, functools.partial(
                gpiozero.Motor, item.forward_pin, item.backward_pin, pwm=item.pwm,
                pin_factory=pin_factory))
        else:
            device = _opened(wiring, item.name, functools.partial(
                gpiozero.DigitalOutputDevice, item.pin, pin_factory=pin_factory))
        self._devices.append(device)
        # The schema limits actions to forward/backward/stop/on/off: gpiozero's method names.
        calls: dict[str, Callable[[], object]] = {
            value: (functools.partial(getattr(device, action), item.speed(value))
                    if isinstance(item, MotorWiring) and action != "stop"
                    else getattr(device, action))
            for value, action in item.actions.items()}
        return lambda value: calls[value]()

    def write(self, outputs: Mapping[str, str]) -> None:
        """Call each device's method for its output's value (``Motor.forward(speed)`` …, the
        speed of that value); light the value's lamps of a lamps output, the others off."""
        for name, show in self._shows.items():
            show(outputs[name])

    def close(self) -> None:
        """Drive every output low (a Motor stopped, a digital output or lamp off, a blinking
        lamp stopped), then release the pins.

        Low first, whether or not anything was written: releasing a pin only makes it an input,
        which leaves a motor driver's input at whatever level it last had (or floating).
        """
        for device in self._devices:
            try:
                if hasattr(device, "stop"):
                    device.stop()
                else:
                    device.off()
            finally:
                device.close()
        self._devices.clear()
        self._shows.clear()
