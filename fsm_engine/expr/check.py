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
from fsm_engine.expr.ast import Compare, Guard, Name, walk
from fsm_engine.expr.evaluate import same_value
from fsm_engine.expr.parser import KEYWORDS, GuardProblem
from fsm_engine.expr.render import value_text

from ..codes import E302, E303, E304

__all__ = ["Symbol", "check_guard"]


@dataclass(frozen=True)
class Symbol:
    """What a guard may know about a name.

    Attributes:
        kind: ``"input"`` or ``"random"`` (a random source).
        type: ``"bool"`` for a bool input, ``"enum"`` for an enum input or a random source.
        values: the logical values: ``(False, True)`` for a bool input, the value names of an
            enum input, the values (ints or names) of a random source.
    """

    kind: Literal["input", "random"]
    type: Literal["bool", "enum"]
    values: tuple[bool | int | str, ...]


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
        elif isinstance(node, Compare):
            problems.extend(_check_compare(node, symbols))
    return problems


def _check_name(node: Name, symbols: Mapping[str, Symbol]) -> Iterable[GuardProblem]:
    symbol = symbols.get(node.name)
    if symbol is None:
        yield _unknown(node.name, node.span.start, symbols)
        return
    if symbol.type != "bool":
        what = "a random source" if symbol.kind == "random" else "an enum input"
        example = value_text(symbol.values[0]) if symbol.values else "…"
        yield GuardProblem(
            E304,
            f"'{node.name}' is {what}, not true or false on its own",
            node.span.start,
            f"compare it, e.g. '{node.name} == {example}'",
        )


def _check_compare(node: Compare, symbols: Mapping[str, Symbol]) -> Iterable[GuardProblem]:
    symbol = symbols.get(node.name)
    if symbol is None:
        yield _unknown(node.name, node.name_span.start, symbols)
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
