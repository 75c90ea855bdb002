"""Semantic checks of a parsed guard against the names a machine declares.

The caller (the loader) describes each input and random source as a :class:`Symbol`;
:func:`check_guard` reports every unknown name, out-of-domain value and type misuse at once.

Imports only its own package (:mod:`fsm_engine.expr`); never the model, the loader or the
interpreter.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Literal

from fsm_engine.errors import did_you_mean
from fsm_engine.expr.ast import Compare, Guard, Name, Order, walk
from fsm_engine.expr.evaluate import same_value
from fsm_engine.expr.parser import KEYWORDS, GuardProblem
from fsm_engine.expr.render import value_text

from ..codes import E302, E303, E304, E308, E309

__all__ = ["Symbol", "check_guard"]


@dataclass(frozen=True)
class Symbol:
    """What a guard may know about a name.

    Attributes:
        kind: ``"input"``, ``"random"`` (a random source) or ``"variable"`` (an integer
            variable: its type is ``"number"``, its range the declared one).
        type: ``"bool"`` for a bool input, ``"enum"`` for an enum input or a random source,
            ``"number"`` for a number input.
        values: the logical values: ``(False, True)`` for a bool input, the value names of an
            enum input, the values (ints or names) of a random source; empty for a number.
        range: a number input's closed range ``(low, high)``.
        unit: a number input's unit, for messages.
    """

    kind: Literal["input", "random", "variable"]
    type: Literal["bool", "enum", "number"]
    values: tuple[bool | int | str, ...]
    range: tuple[int | float, int | float] | None = None
    unit: str = ""


def check_guard(guard: Guard, symbols: Mapping[str, Symbol]) -> list[GuardProblem]:
    """Every problem of ``guard`` with respect to ``symbols``, in text order.

    Codes: ``E302`` unknown name, ``E303`` value not in the symbol's values, ``E304`` type
    misuse (an enum or random source used as a condition on its own; a bool input compared with
    something other than ``true``/``false``). Offsets point at the name or the value.

    Args:
        guard: a parsed guard.
        symbols: every input and random source, by name.

    Returns:
        The problems; empty if the guard is fine.
    """
    problems: list[GuardProblem] = []
    for node in walk(guard):
        if isinstance(node, Name):
            problems.extend(_check_name(node, symbols))
        elif isinstance(node, Compare | Order):
            problems.extend(_check_compare(node, symbols))
    return problems


def _kind_text(symbol: Symbol) -> str:
    if symbol.kind == "random":
        return "a random source"
    if symbol.kind == "variable":
        return "a variable"
    return {"bool": "a bool input", "enum": "an enum input"}.get(symbol.type, "a number input")


def _range_text(symbol: Symbol) -> str:
    assert symbol.range is not None
    low, high = (value_text(v) for v in symbol.range)
    return f"{low} to {high}{' ' + symbol.unit if symbol.unit else ''}"


def _always(op: str, value: int | float, low: int | float, high: int | float) -> bool | None:
    """``True``/``False`` when ``x op value`` has that result for every ``x`` in [low, high]."""
    holds = {"<": (value > high, value <= low), "<=": (value >= high, value < low),
             ">": (value < low, value >= high), ">=": (value <= low, value > high),
             "==": (low == high == value, not low <= value <= high),
             "!=": (not low <= value <= high, low == high == value)}
    always_true, always_false = holds[op]
    return True if always_true else False if always_false else None


def _check_number(node: Compare | Order, symbol: Symbol) -> Iterable[GuardProblem]:
    written = value_text(node.value)
    offset = node.value_span.start
    if isinstance(node.value, bool) or not isinstance(node.value, int | float):
        yield GuardProblem(
            E304,
            f"'{node.name}' is {_kind_text(symbol)}; it cannot equal {written}",
            offset,
            f"compare it with a number, e.g. '{node.name} < 20'",
        )
        return
    if symbol.kind == "variable" and not isinstance(node.value, int):
        yield GuardProblem(
            E304,
            f"'{node.name}' is a variable, which holds integers; compare it with one",
            offset,
            f"e.g. '{node.name} >= 3'",
        )
        return
    assert symbol.range is not None
    low, high = symbol.range
    always = _always(node.op, node.value, low, high)
    if always is None:
        return
    result = "true" if always else "false"
    if not low <= node.value <= high:
        yield GuardProblem(
            E308,
            f"{written} is outside the range of '{node.name}' ({_range_text(symbol)}): "
            f"'{node.name} {node.op} {written}' is always {result}",
            offset,
            "use a constant inside the range, or widen the range if the sensor reads further",
        )
    else:
        yield GuardProblem(
            E309,
            f"'{node.name} {node.op} {written}' is always {result} over the range of "
            f"'{node.name}' ({_range_text(symbol)})",
            offset,
            "remove the comparison, or change its constant or operator",
        )


def _check_name(node: Name, symbols: Mapping[str, Symbol]) -> Iterable[GuardProblem]:
    symbol = symbols.get(node.name)
    if symbol is None:
        yield _unknown(node.name, node.span.start, symbols)
        return
    if symbol.type == "number":
        yield GuardProblem(
            E304,
            f"'{node.name}' is {_kind_text(symbol)}, not true or false on its own",
            node.span.start,
            f"compare it, e.g. '{node.name} < 20'" if symbol.kind != "variable"
            else f"compare it, e.g. '{node.name} >= 3'",
        )
    elif symbol.type != "bool":
        what = "a random source" if symbol.kind == "random" else "an enum input"
        example = value_text(symbol.values[0]) if symbol.values else "…"
        yield GuardProblem(
            E304,
            f"'{node.name}' is {what}, not true or false on its own",
            node.span.start,
            f"compare it, e.g. '{node.name} == {example}'",
        )


def _check_compare(node: Compare | Order,
                   symbols: Mapping[str, Symbol]) -> Iterable[GuardProblem]:
    symbol = symbols.get(node.name)
    if symbol is None:
        yield _unknown(node.name, node.name_span.start, symbols)
        return
    if symbol.type == "number":
        yield from _check_number(node, symbol)
        return
    if isinstance(node, Order):
        yield GuardProblem(
            E304,
            f"'{node.op}' compares numbers, and '{node.name}' is {_kind_text(symbol)}",
            node.name_span.start,
            "'<', '<=', '>' and '>=' are for number inputs and variables; compare this one "
            "with == or !=",
        )
        return
    written = value_text(node.value)
    offset = node.value_span.start
    if symbol.type == "bool":
        if not isinstance(node.value, bool):
            lower = written.lower()
            if lower in ("true", "false"):
                hint = f"keywords are lower-case: did you mean '{lower}'?"
            else:
                hint = "a bool input compares with true or false (its logical value)"
            yield GuardProblem(
                E304,
                f"'{node.name}' is a bool input; it cannot equal {written}",
                offset,
                hint,
            )
        return
    if any(same_value(allowed, node.value) for allowed in symbol.values):
        return
    domain = [value_text(v) for v in symbol.values]
    what = "random source" if symbol.kind == "random" else "input"
    yield GuardProblem(
        E303,
        f"'{written}' is not a value of {what} '{node.name}' (values: {', '.join(domain)})",
        offset,
        did_you_mean(written, domain),
    )


def _unknown(name: str, offset: int, symbols: Mapping[str, Symbol]) -> GuardProblem:
    hint = did_you_mean(name, list(symbols))
    lower = name.lower()
    if hint is None and lower in KEYWORDS:
        hint = f"keywords are lower-case: did you mean '{lower}'?"
    return GuardProblem(E302, f"unknown name '{name}'", offset, hint)
