"""Deciding a guard for one tick: a reference evaluator and a closure compiler that agree.

Both read the tick through a :class:`TickView`: ``time_in_state_ms``, the logical ``inputs``,
the ``previous`` tick's logical inputs (for ``rose()`` / ``fell()``) and ``draw(name)`` for
random sources. ``and``/``or`` short-circuit left to right, so a random
source is drawn only if evaluation reaches it; caching draws within a tick is the caller's job.

Values compare type-safely: the integer ``1`` never equals ``true`` (Python's ``1 == True``
does not leak into guards).

Imports only :mod:`fsm_engine.expr.ast`; never the model, the loader or the interpreter.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from collections.abc import Set as AbstractSet
from typing import Protocol

from fsm_engine.expr.ast import (
    After,
    BoolOp,
    Compare,
    Const,
    Edge,
    Guard,
    LiteralValue,
    Name,
    Not,
    Order,
    children,
)

__all__ = ["CompiledGuard", "TickView", "compile_guard", "edge_holds", "evaluate", "ordered",
           "same_value"]

CompiledGuard = Callable[["TickView"], bool]
"""A guard compiled by :func:`compile_guard`: call it with a tick's view."""

# Closures nest one Python call per AST level; parsed guards are at most 32 deep, and this
# leaves hand-built ASTs room while staying far from the interpreter's recursion limit.
_MAX_COMPILE_DEPTH = 200


class TickView(Protocol):
    """What a guard can see of the current tick."""

    @property
    def time_in_state_ms(self) -> int:
        """Milliseconds since the current state was entered."""
        ...

    @property
    def inputs(self) -> Mapping[str, bool | int | float | str]:
        """Logical value of every input for this tick."""
        ...

    @property
    def previous(self) -> Mapping[str, bool | int | float | str]:
        """Logical value of every input at the tick before (the defaults' at tick 1); read
        only by ``rose()`` / ``fell()``, always after the input's value for this tick."""
        ...

    def draw(self, name: str) -> bool | int | float | str:
        """The random source ``name``'s value for this tick (the caller caches it)."""
        ...


def edge_holds(op: str, now: object, before: object) -> bool:
    """``rose``: ``before`` is false and ``now`` true; ``fell``: the other way round."""
    if op == "rose":
        return now is True and before is False
    return now is False and before is True


def same_value(actual: object, expected: LiteralValue) -> bool:
    """Type-safe equality: like ``==``, except a bool never equals a non-bool (``1`` ≠ ``true``)."""
    return isinstance(actual, bool) is isinstance(expected, bool) and bool(actual == expected)


def ordered(actual: object, op: str, constant: int | float) -> bool:
    """``actual op constant`` for ``<``, ``<=``, ``>``, ``>=``; a number input's value is always
    an int or a finite float (S17), so this is plain arithmetic order."""
    if op == "<":
        return actual < constant  # type: ignore[operator]
    if op == "<=":
        return actual <= constant  # type: ignore[operator]
    if op == ">":
        return actual > constant  # type: ignore[operator]
    return actual >= constant  # type: ignore[operator]


def _read(name: str, view: TickView, random_names: AbstractSet[str]) -> object:
    return view.draw(name) if name in random_names else view.inputs[name]


def _leaf(node: Guard, view: TickView, random_names: AbstractSet[str]) -> bool:
    if isinstance(node, After):
        return view.time_in_state_ms >= node.ms
    if isinstance(node, Const):
        return node.value
    if isinstance(node, Name):
        return _read(node.name, view, random_names) is True
    if isinstance(node, Compare):
        equal = same_value(_read(node.name, view, random_names), node.value)
        return equal if node.op == "==" else not equal
    if isinstance(node, Order):
        return ordered(_read(node.name, view, random_names), node.op, node.value)
    if isinstance(node, Edge):
        now = view.inputs[node.name]  # the current value first: the analysis splits on it
        return edge_holds(node.op, now, view.previous[node.name])
    if isinstance(node, BoolOp):
        # Only an empty BoolOp reaches here (the parser never builds one): the identity.
        return node.op == "and"
    raise TypeError(f"not a guard node: {node!r}")


def evaluate(guard: Guard, view: TickView, random_names: AbstractSet[str]) -> bool:
    """Decide ``guard`` for one tick; the reference semantics.

    Iterative, so any AST depth is fine. Names in ``random_names`` are read with
    ``view.draw(name)``, every other name from ``view.inputs``.

    Args:
        guard: a parsed guard.
        view: the tick's time in state, inputs and random draws.
        random_names: names that are random sources.

    Returns:
        Whether the guard holds.
    """
    # Each frame is a Not or a BoolOp and the index of the operand being evaluated.
    stack: list[tuple[Not | BoolOp, int]] = []
    node = guard
    while True:
        while isinstance(node, Not) or (isinstance(node, BoolOp) and node.operands):
            stack.append((node, 0))
            node = children(node)[0]
        result = _leaf(node, view, random_names)
        while stack:
            parent, index = stack.pop()
            if isinstance(parent, Not):
                result = not result
                continue
            if result is (parent.op == "or") or index + 1 == len(parent.operands):
                continue  # short-circuit or last operand: this result is the BoolOp's
            stack.append((parent, index + 1))
            node = parent.operands[index + 1]
            break
        else:
            return result


def compile_guard(guard: Guard, random_names: AbstractSet[str]) -> CompiledGuard:
    """Build a fast callable that behaves exactly like :func:`evaluate` on ``guard``.

    The callable is nested closures specialised per node (no ``eval``); it makes the same
    ``draw`` calls in the same order as :func:`evaluate`.

    Args:
        guard: a parsed guard.
        random_names: names that are random sources; fixed at compile time.

    Returns:
        ``f(view) -> bool``.

    Raises:
        ValueError: if the AST is nested more than 200 levels (never for parsed guards).
    """
    if _depth(guard) > _MAX_COMPILE_DEPTH:
        raise ValueError(f"guard is nested more than {_MAX_COMPILE_DEPTH} levels deep")
    return _compile(guard, frozenset(random_names))


def _depth(guard: Guard) -> int:
    deepest = 0
    stack = [(guard, 0)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        stack.extend((child, depth + 1) for child in children(node))
    return deepest


def _compile(node: Guard, random_names: frozenset[str]) -> CompiledGuard:
    if isinstance(node, After):
        ms = node.ms
        return lambda v: v.time_in_state_ms >= ms
    if isinstance(node, Const):
        return (lambda v: True) if node.value else (lambda v: False)
    if isinstance(node, Name):
        return _compile_test(node.name, True, "==", random_names)
    if isinstance(node, Compare):
        return _compile_test(node.name, node.value, node.op, random_names)
    if isinstance(node, Order):
        return _compile_order(node)
    if isinstance(node, Edge):
        name = node.name
        if node.op == "rose":
            return lambda v: v.inputs[name] is True and v.previous[name] is False
        return lambda v: v.inputs[name] is False and v.previous[name] is True
    if isinstance(node, Not):
        operand = node.operand
        if isinstance(operand, Name):
            return _compile_test(operand.name, True, "!=", random_names)
        if isinstance(operand, Compare):
            flipped = "!=" if operand.op == "==" else "=="
            return _compile_test(operand.name, operand.value, flipped, random_names)
        inner = _compile(operand, random_names)
        return lambda v: not inner(v)
    if isinstance(node, BoolOp):
        parts = [_compile(operand, random_names) for operand in node.operands]
        return _compile_boolop(node.op == "and", parts)
    raise TypeError(f"not a guard node: {node!r}")


def _compile_order(node: Order) -> CompiledGuard:
    """``name < value`` and friends; only number inputs are ordered (never random sources)."""
    name, value = node.name, node.value
    if node.op == "<":
        return lambda v: v.inputs[name] < value  # type: ignore[operator]
    if node.op == "<=":
        return lambda v: v.inputs[name] <= value  # type: ignore[operator]
    if node.op == ">":
        return lambda v: v.inputs[name] > value  # type: ignore[operator]
    return lambda v: v.inputs[name] >= value  # type: ignore[operator]


def _compile_boolop(is_and: bool, parts: Sequence[CompiledGuard]) -> CompiledGuard:
    if not parts:
        return (lambda v: True) if is_and else (lambda v: False)
    if len(parts) == 1:
        return parts[0]
    if len(parts) == 2:
        a, b = parts
        if is_and:
            return lambda v: a(v) and b(v)
        return lambda v: a(v) or b(v)
    if len(parts) == 3:
        a, b, c = parts
        if is_and:
            return lambda v: a(v) and b(v) and c(v)
        return lambda v: a(v) or b(v) or c(v)
    frozen = tuple(parts)
    if is_and:
        return lambda v: all(part(v) for part in frozen)
    return lambda v: any(part(v) for part in frozen)


def _compile_test(
    name: str, value: LiteralValue, op: str, random_names: frozenset[str]
) -> CompiledGuard:
    """``name == value`` (or ``!=``), specialised on where the name is read and the value's type.

    Each form is :func:`same_value` unrolled: bools compare by identity (``x is True`` is false
    for ``1``), ints reject bools, and a str never equals a bool or an int anyway.
    """
    equal = op == "=="
    if name in random_names:
        if isinstance(value, bool):
            if equal:
                return lambda v: v.draw(name) is value
            return lambda v: v.draw(name) is not value
        if isinstance(value, int):
            if equal:
                return lambda v: (x := v.draw(name)) == value and x.__class__ is not bool
            return lambda v: not ((x := v.draw(name)) == value and x.__class__ is not bool)
        if equal:
            return lambda v: bool(v.draw(name) == value)
        return lambda v: v.draw(name) != value
    if isinstance(value, bool):
        if equal:
            return lambda v: v.inputs[name] is value
        return lambda v: v.inputs[name] is not value
    if isinstance(value, int):
        if equal:
            return lambda v: (x := v.inputs[name]) == value and x.__class__ is not bool
        return lambda v: not ((x := v.inputs[name]) == value and x.__class__ is not bool)
    if equal:
        return lambda v: bool(v.inputs[name] == value)
    return lambda v: v.inputs[name] != value
