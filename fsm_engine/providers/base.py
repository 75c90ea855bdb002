"""The provider Protocols, and adapters that turn plain values and callables into providers.

Imports only the model and the errors; never an implementation module.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Protocol, runtime_checkable

from ..model import RandomSource, RawValue

__all__ = [
    "Clock",
    "HeldInputProvider",
    "InputProvider",
    "InputsLike",
    "OutputProvider",
    "OutputsLike",
    "RandomLike",
    "RandomProvider",
    "as_clock",
    "as_input_provider",
    "as_output_provider",
    "as_random_provider",
]


@runtime_checkable
class Clock(Protocol):
    """The one clock port: monotonic time in integer nanoseconds since the clock started.

    It paces :meth:`Interpreter.run <fsm_engine.Interpreter.run>` and times the real-time
    runner's deadlines and lateness alike; inject a fake one in tests.
    """

    def now_ns(self) -> int:
        """Nanoseconds since the clock started; never goes backwards."""
        ...

    def sleep_until_ns(self, deadline_ns: int) -> None:
        """Return once ``now_ns() >= deadline_ns`` (at once for a virtual clock)."""
        ...


@runtime_checkable
class InputProvider(Protocol):
    """Raw sensor values, read once per tick."""

    def read(self, time_ms: int) -> Mapping[str, RawValue]:
        """Raw values at ``time_ms``. Inputs left out keep their previous raw value.

        Two optional promises make a provider cheaper to read (the interpreter looks for them):

        - a class attribute ``returns_immutable_rows = True``: returning the very same mapping
          object again means nothing changed, so it is not compared or decoded again;
        - a method ``read_held(time_ms) -> (row, until_ms)`` (see :class:`HeldInputProvider`):
          the row is also the answer for every time before ``until_ms``, so the provider is not
          called again until then.

        Any answer equal to the one before, value for value the same objects, is decoded once.
        """
        ...


@runtime_checkable
class HeldInputProvider(InputProvider, Protocol):
    """An input provider that can also say how long its answer holds."""

    def read_held(self, time_ms: int) -> tuple[Mapping[str, RawValue], int | None]:
        """``(read(time_ms), until_ms)``: that row is the answer for every time from
        ``time_ms`` up to (not including) ``until_ms``; ``None`` means for ever."""
        ...


@runtime_checkable
class RandomProvider(Protocol):
    """Values of random sources; called at most once per source per tick."""

    def draw(self, source: RandomSource) -> RawValue:
        """A value from ``source.values``."""
        ...


@runtime_checkable
class OutputProvider(Protocol):
    """Actuators: receive the outputs after every tick."""

    def write(self, outputs: Mapping[str, str]) -> None:
        """Drive the actuators to ``outputs`` (one value per output signal)."""
        ...


InputsLike = InputProvider | Mapping[str, RawValue] | Callable[[int], Mapping[str, RawValue]] | None
"""What ``Interpreter(inputs=...)`` accepts: a provider, constant raw values, ``f(time_ms)``, or
``None`` for the declared defaults."""

RandomLike = RandomProvider | Callable[[RandomSource], RawValue] | None
"""What ``Interpreter(rng=...)`` accepts: a provider, ``f(source)``, or ``None`` for disabled."""


OutputsLike = OutputProvider | Callable[[Mapping[str, str]], None]
"""An actuator: an :class:`OutputProvider` or a callable ``f(outputs)``."""


class _CallableInputs:
    read: Callable[[int], Mapping[str, RawValue]]

    def __init__(self, function: Callable[[int], Mapping[str, RawValue]]) -> None:
        # The function itself, not a method calling it: one Python call less on every tick.
        self.read = function


class _CallableRandom:
    def __init__(self, function: Callable[[RandomSource], RawValue]) -> None:
        self._function = function

    def draw(self, source: RandomSource) -> RawValue:
        return self._function(source)


class _CallableOutputs:
    def __init__(self, function: Callable[[Mapping[str, str]], None]) -> None:
        self._function = function

    def write(self, outputs: Mapping[str, str]) -> None:
        self._function(outputs)


def as_output_provider(output: OutputsLike) -> OutputProvider:
    """Turn anything :data:`OutputsLike` into an :class:`OutputProvider`."""
    if isinstance(output, OutputProvider):
        return output
    if callable(output):
        return _CallableOutputs(output)
    raise TypeError(f"an output must be a provider or a callable, not {type(output).__name__}")


def as_input_provider(inputs: InputsLike) -> InputProvider:
    """Turn anything :data:`InputsLike` into an :class:`InputProvider`."""
    # Imported here: base must not depend on the implementations at import time.
    from .inputs import ConstantInputs

    if inputs is None:
        return ConstantInputs({})
    if isinstance(inputs, Mapping):
        return ConstantInputs(inputs)
    if isinstance(inputs, InputProvider):
        return inputs
    if callable(inputs):
        return _CallableInputs(inputs)
    raise TypeError(
        f"inputs must be a provider, a mapping or a callable, not {type(inputs).__name__}"
    )


def as_random_provider(rng: RandomLike) -> RandomProvider:
    """Turn anything :data:`RandomLike` into a :class:`RandomProvider`."""
    from .random import DisabledRandom

    if rng is None:
        return DisabledRandom()
    if isinstance(rng, RandomProvider):
        return rng
    if callable(rng):
        return _CallableRandom(rng)
    raise TypeError(f"rng must be a provider or a callable, not {type(rng).__name__}")


def as_clock(clock: Clock | None) -> Clock:
    """``clock``, or a new :class:`~fsm_engine.providers.VirtualClock` for ``None``."""
    from .clock import VirtualClock

    return VirtualClock() if clock is None else clock
