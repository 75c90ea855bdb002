"""Guard AST → canonical guard text, for diagram labels, messages and round-trip tests; and an
action's expression → infix code, for the compiled tick and the code generators.

The canonical form has single spaces, lower-case keywords, and only the parentheses that the
structure needs; ``parse_guard(to_text(g))`` gives ``g`` back (spans aside), and for canonical
text every node's span covers exactly ``to_text(node)``.

Imports only :mod:`fsm_engine.expr.ast`; never the model, the loader or the interpreter.
"""

from __future__ import annotations

from collections.abc import Callable
from decimal import Decimal

from fsm_engine.expr.ast import (
    After,
    Arith,
    BoolOp,
    Compare,
    Const,
    Edge,
    Expr,
    Guard,
    Int,
    LiteralValue,
    Name,
    Negate,
    Not,
    Order,
    Var,
)

__all__ = ["duration_text", "expression_code", "to_text", "value_text"]

# The operators reach code through a fixed table: a hand-built node's text never does.
_ARITH_CODE = {"+": "+", "-": "-", "*": "*"}


def duration_text(ms: int) -> str:
    """Canonical text of a duration: ``3s`` for whole seconds, ``500ms`` below, else ``1.25s``."""
    if ms % 1000 == 0:
        return f"{ms // 1000}s"
    if ms < 1000:
        return f"{ms}ms"
    seconds, rest = divmod(ms, 1000)
    return f"{seconds}.{rest:03d}".rstrip("0") + "s"


def value_text(value: LiteralValue) -> str:
    """A value as written in a guard: ``true``, ``-1``, ``Stop``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        # The shortest text that reads back as the same float, never in exponent form
        # (the guard language has no '1e-05').
        text = format(Decimal(repr(value)), "f")
        return text if "." in text else f"{text}.0"
    return str(value)


def to_text(guard: Guard) -> str:
    """The canonical text of ``guard``.

    Recursive; fine for any guard from :func:`~fsm_engine.expr.parser.parse_guard`, whose
    nesting is bounded.
    """
    if isinstance(guard, After):
        return f"after {duration_text(guard.ms)}"
    if isinstance(guard, Const):
        return value_text(guard.value)
    if isinstance(guard, Name):
        return guard.name
    if isinstance(guard, Edge):
        return f"{guard.op}({guard.name})"
    if isinstance(guard, Compare | Order):
        return f"{guard.name} {guard.op} {value_text(guard.value)}"
    if isinstance(guard, Not):
        return f"not {_operand(guard.operand, None)}"
    if isinstance(guard, BoolOp):
        if not guard.operands:
            # Never parsed, but hand-built ASTs may have one: render the identity it means.
            return "true" if guard.op == "and" else "false"
        return f" {guard.op} ".join(_operand(op, guard.op) for op in guard.operands)
    raise TypeError(f"not a guard node: {guard!r}")


def _operand(node: Guard, parent_op: str | None) -> str:
    # Under 'not' any and/or needs parentheses; under 'and' an 'or' needs them for precedence
    # and an 'and' because the parser flattens unparenthesised chains; under 'or' only 'or'.
    text = to_text(node)
    if not isinstance(node, BoolOp) or len(node.operands) < 2:
        return text
    if parent_op is None or parent_op == "and" or node.op == "or":
        return f"({text})"
    return text


def _not_an_expression(node: object) -> Exception:
    return TypeError(f"not an expression node: {node!r}")


def expression_code(
    node: Expr,
    read: Callable[[str], str],
    integer: Callable[[int], str],
    refuse: Callable[[object], Exception] = _not_an_expression,
) -> str:
    """An action's expression as infix code that C and Python read alike: every operation in
    parentheses, each variable as ``read(name)``, each constant as ``integer(value)``.

    Recursive: parsed expressions are at most 32 levels deep.

    Raises:
        Exception: ``refuse(node)`` for a node that is no expression node (only a hand-built
            AST has one); by default a ``TypeError``.
    """
    if isinstance(node, Int):
        return integer(node.value)
    if isinstance(node, Var):
        return read(node.name)
    if isinstance(node, Negate):
        return f"(-{expression_code(node.operand, read, integer, refuse)})"
    if isinstance(node, Arith):
        return (f"({expression_code(node.left, read, integer, refuse)} {_ARITH_CODE[node.op]} "
                f"{expression_code(node.right, read, integer, refuse)})")
    raise refuse(node)
