"""What every generator needs from a machine: indices, value positions, and refusals.

A generator turns a guard into target code through :func:`guard_code`, which walks the guard
AST once and asks the target for each construct. A construct a target has no translation for is
refused with an ``E530`` diagnostic naming it (never wrong code). Imports the model, the guard
AST and errors; never the interpreter, the loader or the CLI.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

from ..codes import E530
from ..errors import Diagnostic, Location, MachineError
from ..expr import render
from ..expr.ast import (
    After,
    BoolOp,
    Compare,
    Const,
    Edge,
    Expr,
    Guard,
    LiteralValue,
    Name,
    Not,
    Order,
    walk,
)
from ..model import Input, Machine, RandomSource, RawValue, Transition, Value, Variable
from .provenance import Provenance

__all__ = [
    "GeneratedFile",
    "GuardTarget",
    "UnsupportedError",
    "expression_code",
    "guard_code",
    "has_edges",
    "position",
    "provenance",
    "random_reads",
    "refuse",
    "translate_guards",
]


@dataclass(frozen=True, slots=True)
class GeneratedFile:
    """One generated file: its name (no directory) and its text."""

    name: str
    text: str


class UnsupportedError(Exception):
    """A construct a target cannot translate; ``what`` names it for the E530 message."""

    def __init__(self, what: str) -> None:
        super().__init__(what)
        self.what = what


def position(domain: Sequence[Value | RawValue], value: LiteralValue) -> int:
    """The index of ``value`` in ``domain``, compared type-safely (``1`` is not ``true``).

    Raises:
        UnsupportedError: ``value`` is not in the domain (the loader refuses such guards: E303).
    """
    for index, candidate in enumerate(domain):
        if candidate == value and isinstance(candidate, bool) is isinstance(value, bool):
            return index
    raise UnsupportedError(f"comparison with {value!r}, which is not one of {list(domain)!r}")


class GuardTarget(Protocol):
    """How one target language spells each guard construct (operands are already code)."""

    def after(self, ms: int) -> str:
        """``time in state >= ms``."""
        ...

    def const(self, value: bool) -> str:
        """``true`` / ``false``."""
        ...

    def bool_input(self, item: Input, index: int, holds: bool) -> str:
        """A bool input is true (``holds``) or false."""
        ...

    def enum_input(self, item: Input, index: int, value: int, equal: bool) -> str:
        """An enum input equals (``equal``) or differs from its ``value``-th value."""
        ...

    def random(self, source: RandomSource, index: int, value: int, equal: bool) -> str:
        """A random source (drawn lazily) equals or differs from its ``value``-th value."""
        ...

    def edge(self, item: Input, index: int, rose: bool) -> str:
        """``rose(X)`` (``rose``) or ``fell(X)`` of bool input ``item``: its value this tick
        against the one the tick before (docs/semantics.md S30)."""
        ...

    def number_input(self, item: Input, index: int, op: str, value: int | float) -> str:
        """A number input compared (``op``: ``==`` ``!=`` ``<`` ``<=`` ``>`` ``>=``) with a
        number constant, in plain arithmetic (S17)."""
        ...

    def variable(self, item: Variable, index: int, op: str, value: int) -> str:
        """A variable compared (``op``: ``==`` ``!=`` ``<`` ``<=`` ``>`` ``>=``) with an
        integer constant (S20)."""
        ...

    def negate(self, code: str) -> str:
        """``not code``."""
        ...

    def join(self, op: str, codes: Sequence[str]) -> str:
        """``and`` / ``or`` of operands, left to right, short-circuit."""
        ...


def guard_code(node: Guard, machine: Machine, target: GuardTarget) -> str:
    """The target's code for ``node``.

    Raises:
        UnsupportedError: the guard holds a construct the target has no translation for.
    """
    if isinstance(node, After):
        return target.after(node.ms)
    if isinstance(node, Const):
        return target.const(node.value)
    if isinstance(node, Name | Compare | Order):
        return _test(node, machine, target)
    if isinstance(node, Not) and isinstance(node.operand, Name | Compare):
        flipped = Compare(node.operand.name, "!=", True, node.span, node.span, node.span) \
            if isinstance(node.operand, Name) else Compare(
                node.operand.name, "!=" if node.operand.op == "==" else "==",
                node.operand.value, node.span, node.span, node.span)
        return _test(flipped, machine, target)
    if isinstance(node, Not):
        return target.negate(guard_code(node.operand, machine, target))
    if isinstance(node, BoolOp):
        if not node.operands:
            return target.const(node.op == "and")
        return target.join(node.op, [guard_code(o, machine, target) for o in node.operands])
    if isinstance(node, Edge):
        names = [item.name for item in machine.inputs]
        if node.name not in names or machine.inputs[names.index(node.name)].type != "bool":
            raise UnsupportedError(f"the edge {node.op}({node.name}) of no bool input")
        index = names.index(node.name)
        return target.edge(machine.inputs[index], index, node.op == "rose")
    raise UnsupportedError(f"the guard construct {type(node).__name__}")


def _test(node: Name | Compare | Order, machine: Machine, target: GuardTarget) -> str:
    names = [item.name for item in machine.inputs]
    sources = [source.name for source in machine.random_sources]
    variables = [item.name for item in machine.variables]
    if node.name in variables:
        index = variables.index(node.name)
        if isinstance(node, Name) or type(node.value) is not int:
            raise UnsupportedError(f"variable {node.name} used other than with an integer")
        return target.variable(machine.variables[index], index, node.op, node.value)
    if isinstance(node, Order) or (node.name in names and
                                   machine.inputs[names.index(node.name)].type == "number"):
        return _number(node, machine, target)
    value: LiteralValue = True if isinstance(node, Name) else node.value
    equal = isinstance(node, Name) or node.op == "=="
    if isinstance(node, Compare) and node.name in names and isinstance(value, bool):
        value, equal = value is equal, True  # b == false is not b: one spelling per test
    if node.name in names:
        index = names.index(node.name)
        item = machine.inputs[index]
        if item.type == "bool":
            if not isinstance(value, bool):
                raise UnsupportedError(f"bool input {item.name} compared with {value!r}")
            return target.bool_input(item, index, value is equal)
        if isinstance(node, Name):
            raise UnsupportedError(f"enum input {item.name} used as a condition on its own")
        return target.enum_input(item, index, position(item.values, value), equal)
    if node.name in sources:
        if isinstance(node, Name):
            raise UnsupportedError(f"random source {node.name} used as a condition on its own")
        index = sources.index(node.name)
        source = machine.random_sources[index]
        return target.random(source, index, position(source.values, value), equal)
    raise UnsupportedError(f"the name {node.name}, which is no input or random source")


def _number(node: Name | Compare | Order, machine: Machine, target: GuardTarget) -> str:
    # The loader allows only number constants with a number input (and only number inputs
    # in an order comparison); anything else is refused, not guessed.
    names = [item.name for item in machine.inputs]
    if node.name not in names or machine.inputs[names.index(node.name)].type != "number":
        raise UnsupportedError(f"the order comparison of {node.name}, which is no number input")
    index = names.index(node.name)
    item = machine.inputs[index]
    if isinstance(node, Name) or isinstance(node.value, bool) or \
            not isinstance(node.value, int | float):
        raise UnsupportedError(f"number input {item.name} used other than with a number")
    return target.number_input(item, index, node.op, node.value)


def has_edges(machine: Machine) -> bool:
    """Whether a guard of ``machine`` reads ``rose()`` / ``fell()``: its generated code then
    keeps the inputs of the tick before (only then, so other machines' code is unchanged)."""
    return any(isinstance(node, Edge) for t in machine.transitions for node in walk(t.guard))
def expression_code(node: Expr, read: Callable[[str], str],
                    integer: Callable[[int], str]) -> str:
    """An action's expression in infix code both C and Python read alike: every operation in
    parentheses, each variable as ``read(name)``, each constant as ``integer(value)``
    (:func:`fsm_engine.expr.render.expression_code`, which the compiled tick writes too).

    Raises:
        UnsupportedError: the expression holds a node no expression has.
    """
    return render.expression_code(node, read, integer, _unknown_expression)


def _unknown_expression(node: object) -> UnsupportedError:
    return UnsupportedError(f"the expression construct {type(node).__name__}")


def random_reads(guard: Guard, machine: Machine) -> tuple[int, ...]:
    """Indices of the random sources ``guard`` may draw, in first-read order."""
    sources = [source.name for source in machine.random_sources]
    seen: dict[int, None] = {}
    for node in walk(guard):
        if isinstance(node, Compare | Name) and node.name in sources:
            seen.setdefault(sources.index(node.name), None)
    return tuple(seen)


def refuse(machine: Machine, lang: str,
           problems: Sequence[tuple[Transition | Location | None, str]]) -> None:
    """Raise one ``E530`` diagnostic per unsupported construct, if there are any.

    Raises:
        MachineError: ``problems`` is not empty.
    """
    if not problems:
        return
    diagnostics = []
    for transition, what in problems:
        location = Location(machine.source)
        if isinstance(transition, Location):
            location = transition
        elif transition is not None:
            location = transition.guard_location or transition.location or location
        diagnostics.append(Diagnostic(
            E530, f"the {lang} generator does not support {what}", location,
            hint="run the machine with `fsm-engine run`, or leave that construct out"))
    raise MachineError(diagnostics)


def _declarations(machine: Machine) -> list[tuple[Transition | Location | None, str]]:
    # An input type or random value that came after the generators is refused by name until
    # it is translated, never half supported.
    problems: list[tuple[Transition | Location | None, str]] = [
        (item.location, f"the {item.type} input {item.name}")
        for item in machine.inputs if item.type not in ("bool", "enum", "number")]
    problems += [(source.location, f"the value {value!r} of random source {source.name} "
                  "(only integers and names are translated)")
                 for source in machine.random_sources for value in source.values
                 if not isinstance(value, int | str) or isinstance(value, bool)]
    return problems


def translate_guards(
    machine: Machine, lang: str, translate: Callable[[Transition], str]
) -> dict[int, str]:
    """Each transition's guard code, by transition index; every refusal reported at once
    (unknown input types and non-integer random values too).

    Raises:
        MachineError: some guard or declaration holds a construct the target refuses (E530).
    """
    codes: dict[int, str] = {}
    problems = _declarations(machine)
    for transition in machine.transitions:
        try:
            codes[transition.index] = translate(transition)
        except UnsupportedError as exc:
            problems.append((transition, exc.what))
    refuse(machine, lang, problems)
    return codes


def provenance(lang: str, machine_file: str, sha256: str | None) -> Provenance:
    """The provenance of a file generated now for ``lang``."""
    from .._version import __version__  # not the package root: it sits above generate

    return Provenance(machine_file, sha256 or "unknown", f"fsm-engine {__version__} generate "
                      f"--lang {lang}")
