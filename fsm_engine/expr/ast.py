"""Frozen nodes of a parsed guard. Plain data: no parsing, no evaluation.

Every node carries the span of guard text it was parsed from, so that diagnostics, diagram
labels and code generation can point back at what the user wrote.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Literal

__all__ = [
    "After",
    "Arith",
    "Assign",
    "BoolOp",
    "Compare",
    "Const",
    "Edge",
    "Expr",
    "Guard",
    "Int",
    "LiteralValue",
    "Name",
    "Negate",
    "Not",
    "Order",
    "Span",
    "Var",
    "after_thresholds",
    "children",
    "edge_names",
    "expression_names",
    "number_constants",
    "referenced_names",
    "walk",
    "walk_expression",
]

LiteralValue = bool | int | float | str
"""A value written in a guard: ``true``/``false``, an integer, a decimal (``20.5``, only for
number inputs), or an identifier such as ``Stop``."""


@dataclass(frozen=True, slots=True)
class Span:
    """Half-open range ``[start, end)`` of 0-based character offsets in the guard text."""

    start: int
    end: int


@dataclass(frozen=True, slots=True)
class After:
    """``after <duration>``: holds when time in state >= ``ms`` milliseconds."""

    ms: int
    span: Span


@dataclass(frozen=True, slots=True)
class Name:
    """A bool input on its own: holds when the input's logical value is true."""

    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class Compare:
    """``name == value`` or ``name != value`` for an input or a random source."""

    name: str
    op: Literal["==", "!="]
    value: LiteralValue
    span: Span
    name_span: Span
    value_span: Span


@dataclass(frozen=True, slots=True)
class Order:
    """``name < value`` (or ``<=``, ``>``, ``>=``) for a number input and a number constant.

    A node of its own, not a :class:`Compare`: a consumer that knows only ``==`` / ``!=``
    meets a type it does not handle instead of misreading ``<``.
    """

    name: str
    op: Literal["<", "<=", ">", ">="]
    value: int | float
    span: Span
    name_span: Span
    value_span: Span


@dataclass(frozen=True, slots=True)
class Edge:
    """``rose(name)`` or ``fell(name)`` for a bool input: holds at the tick whose logical value
    of the input differs from the previous tick's (``rose``: false -> true; ``fell``: true ->
    false). At tick 1 the previous value is the default's (docs/semantics.md S30-S33).

    A node of its own, not a :class:`Name`: a consumer that knows only the current tick meets
    a type it does not handle instead of misreading an edge as a level.
    """

    name: str
    op: Literal["rose", "fell"]
    span: Span
    name_span: Span


@dataclass(frozen=True, slots=True)
class Const:
    """The literal ``true`` or ``false``."""

    value: bool
    span: Span


@dataclass(frozen=True, slots=True)
class Not:
    """``not <operand>``."""

    operand: Guard
    span: Span


@dataclass(frozen=True, slots=True)
class BoolOp:
    """``a and b and …`` or ``a or b or …``; operands are evaluated left to right, short-circuit."""

    op: Literal["and", "or"]
    operands: tuple[Guard, ...]
    span: Span


Guard = After | Name | Compare | Order | Edge | Const | Not | BoolOp
"""Any guard node."""


def children(node: Guard) -> tuple[Guard, ...]:
    """The direct sub-guards of ``node``, left to right."""
    if isinstance(node, Not):
        return (node.operand,)
    if isinstance(node, BoolOp):
        return node.operands
    return ()


def walk(node: Guard) -> Iterator[Guard]:
    """Every node of the guard, depth first, left to right, ``node`` itself first."""
    stack = [node]
    while stack:
        current = stack.pop()
        yield current
        stack.extend(reversed(children(current)))


def referenced_names(node: Guard) -> tuple[str, ...]:
    """Input and random-source names the guard reads, in first-use order, without repeats."""
    seen: dict[str, None] = {}
    for sub in walk(node):
        if isinstance(sub, Name | Compare | Order | Edge):
            seen.setdefault(sub.name, None)
    return tuple(seen)


def edge_names(node: Guard) -> tuple[str, ...]:
    """Inputs the guard reads with ``rose()`` / ``fell()``, in first-use order, without repeats:
    the inputs whose previous tick's value it depends on."""
    found: dict[str, None] = {}
    _collect_edges(node, found)
    return tuple(found)


def _collect_edges(node: Guard, found: dict[str, None]) -> None:
    # Recursion, not walk(): analysis asks this of every guard, and the generator costs 3x.
    # Parsed guards nest at most MAX_GUARD_DEPTH levels, far below the recursion limit.
    if isinstance(node, Edge):
        found.setdefault(node.name, None)
    elif isinstance(node, Not):
        _collect_edges(node.operand, found)
    elif isinstance(node, BoolOp):
        for operand in node.operands:
            _collect_edges(operand, found)


def number_constants(node: Guard, name: str) -> tuple[int | float, ...]:
    """The distinct numbers the guard compares ``name`` with (``<``, ``==`` …), ascending."""
    found: set[int | float] = set()
    for sub in walk(node):
        if (isinstance(sub, Compare | Order) and sub.name == name
                and isinstance(sub.value, int | float) and not isinstance(sub.value, bool)):
            found.add(sub.value)
    return tuple(sorted(found))


def after_thresholds(node: Guard) -> tuple[int, ...]:
    """The distinct ``after`` thresholds in the guard, in milliseconds, ascending."""
    return tuple(sorted({sub.ms for sub in walk(node) if isinstance(sub, After)}))


# -- actions: the arithmetic of transition actions (``attempts = attempts + 1``) ---------------


@dataclass(frozen=True, slots=True)
class Int:
    """An integer constant in an action's expression."""

    value: int
    span: Span


@dataclass(frozen=True, slots=True)
class Var:
    """A variable read in an action's expression: its value before this assignment."""

    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class Negate:
    """``-<operand>``."""

    operand: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class Arith:
    """``left + right``, ``left - right`` or ``left * right``, in exact integer arithmetic."""

    op: Literal["+", "-", "*"]
    left: Expr
    right: Expr
    span: Span


Expr = Int | Var | Negate | Arith
"""Any node of an action's arithmetic expression."""


@dataclass(frozen=True, slots=True)
class Assign:
    """One action: ``target = value``.

    Attributes:
        target: the variable assigned.
        value: the expression whose value it gets.
        span: the whole action; ``target_span`` the variable's name.
    """

    target: str
    value: Expr
    span: Span
    target_span: Span


def walk_expression(node: Expr) -> Iterator[Expr]:
    """Every node of the expression, depth first, left to right, ``node`` itself first."""
    stack: list[Expr] = [node]
    while stack:
        current = stack.pop()
        yield current
        if isinstance(current, Negate):
            stack.append(current.operand)
        elif isinstance(current, Arith):
            stack.extend((current.right, current.left))


def expression_names(node: Expr) -> tuple[str, ...]:
    """The variables the expression reads, in first-use order, without repeats."""
    seen: dict[str, None] = {}
    for sub in walk_expression(node):
        if isinstance(sub, Var):
            seen.setdefault(sub.name, None)
    return tuple(seen)
