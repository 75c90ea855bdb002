"""Lengths in the units a number input declares, for the sensors that measure in metres.

A gpiozero ``DistanceSensor`` and the simulation's ``range`` sensor both measure metres; the
machine's input says its unit (``cm``). This module converts, and says whether every reading a
distance sensor can give fits the input it feeds (docs/semantics.md S36): the wiring and the
robot file refuse one that does not at load time, rather than stop the run at the first far
reading. Pure; imports only :mod:`fsm_engine.model` and the code registry.
"""

from __future__ import annotations

from types import MappingProxyType

from .codes import E615, E616, E617
from .model import Input, Number

__all__ = ["LENGTH_UNITS", "distance_problem", "distance_top", "metres_to", "scale_to_range"]

LENGTH_UNITS = MappingProxyType({"m": 1.0, "cm": 100.0, "mm": 1000.0, "in": 1 / 0.0254,
                                 "ft": 1 / 0.3048})
"""Each length unit a distance sensor can feed: how many of it make one metre."""


def metres_to(unit: str, metres: float) -> float:
    """``metres`` in ``unit`` (one of :data:`LENGTH_UNITS`)."""
    return metres * LENGTH_UNITS[unit]


def distance_top(item: Input, max_metres: float | None) -> float:
    """The farthest reading, in ``item``'s unit, of a sensor that sees ``max_metres`` metres
    (``None``: as far as ``item``'s range goes). ``item`` passed :func:`distance_problem`."""
    assert item.range is not None
    return item.range[1] if max_metres is None else metres_to(item.unit, max_metres)


def distance_problem(item: Input, max_metres: float | None) -> tuple[str, str, str] | None:
    """Why a sensor reading 0 to ``max_metres`` metres (``None``: to the top of ``item``'s
    range) cannot feed ``item``, as a code, a message and a hint for the caller to place:
    E617 (not a number input), E615 (not a length unit) or E616 (readings leave the range).

    ``None`` when every reading, converted to ``item``'s unit, lies in its range.
    """
    if item.range is None:
        return (E617, f"input {item.name} is a {item.type} input; a distance sensor feeds a number "
                "input", "declare it as type: number with a unit and a range")
    if item.unit not in LENGTH_UNITS:
        return (E615, f"input {item.name} has unit {item.unit!r}, which is not a length; a "
                "distance sensor measures metres",
                f"declare unit: one of {', '.join(LENGTH_UNITS)}")
    low, high = item.range
    top = distance_top(item, max_metres)
    if low > 0 or top > high:
        return (E616, f"the sensor reads 0 to {top:g} {item.unit}, but {item.name}'s range is "
                f"[{low:g}, {high:g}]: a reading outside it would stop the run",
                f"declare range: [0, {_ceil(top)}] on the input, or make the sensor's "
                "maximum shorter")
    return None


def scale_to_range(fraction: float, low: Number, high: Number) -> float:
    """``fraction`` (0 to 1) of the way from ``low`` to ``high``.

    Clamped to ``[low, high]`` only against rounding (``0.3 + 1 * (0.9 - 0.3)`` is above 0.9):
    a fraction outside 0 to 1 is the caller's to refuse.
    """
    return min(max(low + fraction * (high - low), low), high)


def _ceil(value: float) -> Number:
    whole = int(value)
    return whole if whole == value else whole + 1
