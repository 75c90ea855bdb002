"""gpiozero adapter: input and output providers for the pins a wiring file names.

gpiozero (the optional extra ``robot-fsm-engine[gpio]``) is imported only when devices are opened,
so the rest of fsm-engine works without it. Inputs read the raw pin level (0 low, 1 high) of a
``DigitalInputDevice``; the machine's ``encoding`` says what a level means (an FC-51 IR module
reads 0 when it sees something). Outputs call ``forward()`` / ``backward()`` / ``stop()`` on a
``Motor``, or ``on()`` / ``off()`` on a ``DigitalOutputDevice``, as the wiring's actions say.
Never imports the interpreter or the CLI.
"""

from __future__ import annotations

import functools
import importlib
from collections.abc import Callable, Mapping
from types import ModuleType
from typing import Any

from .codes import E610, E611
from .errors import Diagnostic, Location, ScriptError
from .model import RawValue
from .wiring import DigitalOutputWiring, MotorWiring, Wiring

__all__ = ["GpioInputs", "GpioOutputs", "import_gpiozero"]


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
    try:
        return make()
    except Exception as exc:  # gpiozero raises its own tree, plus ValueError/OSError
        raise ScriptError([Diagnostic(E611, f"cannot open the pins of {name}: {exc}",
                                      Location(wiring.source),
                                      hint="check the pin numbers and that no other program "
                                      "uses them")]) from exc


class GpioInputs:
    """Input provider: the level of each wired input pin.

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
                    wiring, item.name, functools.partial(
                        gpiozero.DigitalInputDevice, item.pin, pull_up=item.pull_up,
                        pin_factory=pin_factory))
        except ScriptError:
            self.close()
            raise

    def read(self, time_ms: int) -> Mapping[str, RawValue]:
        """``{input: 0 or 1}``: the raw level of each pin now.

        Raises:
            gpiozero.GPIODeviceClosed: the pins were released (or lost).
        """
        # A closed device has no pin; asking for its value then raises GPIODeviceClosed.
        return {name: int(device.pin.state) if device.pin is not None else device.value
                for name, device in self._devices.items()}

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
        # Per output, value -> the device call: looked up once here, not at every tick.
        self._calls: dict[str, dict[str, Callable[[], object]]] = {}
        try:
            for item in wiring.outputs:
                self._calls[item.name] = self._open(gpiozero, wiring, item, pin_factory)
        except ScriptError:
            self.close()
            raise

    def _open(self, gpiozero: ModuleType, wiring: Wiring, item: MotorWiring | DigitalOutputWiring,
              pin_factory: Any) -> dict[str, Callable[[], object]]:
        if isinstance(item, MotorWiring):
            device = _opened(wiring, item.name, functools.partial(
                gpiozero.Motor, item.forward_pin, item.backward_pin, pwm=item.pwm,
                pin_factory=pin_factory))
        else:
            device = _opened(wiring, item.name, functools.partial(
                gpiozero.DigitalOutputDevice, item.pin, pin_factory=pin_factory))
        self._devices.append(device)
        # The schema limits actions to forward/backward/stop/on/off: gpiozero's method names.
        return {value: (functools.partial(getattr(device, action), item.speed)
                        if isinstance(item, MotorWiring) and action != "stop"
                        else getattr(device, action))
                for value, action in item.actions.items()}

    def write(self, outputs: Mapping[str, str]) -> None:
        """Call each device's method for its output's value (``Motor.forward(speed)`` …)."""
        for name, calls in self._calls.items():
            calls[outputs[name]]()

    def close(self) -> None:
        """Drive every output low (a Motor stopped, a digital output off), then release the pins.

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
        self._calls.clear()
