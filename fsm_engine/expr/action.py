"""Action text → :class:`~fsm_engine.expr.ast.Assign`: a transition's ``NAME = EXPR``.

The grammar (see ``docs/guards.md``, "Actions")::

    action := NAME '=' expr
    expr   := term (('+' | '-') term)*
    term   := unary ('*' unary)*
    unary  := '-' unary | atom
    atom   := INTEGER | NAME | '(' expr ')'

Like guards, action text is never handed to ``eval``: this tokenizer knows only the characters
above, and length and nesting are bounded before they cost time or stack. The expression's
names are variables; which names exist is :func:`check_action`'s business.

Imports only :mod:`fsm_engine.errors`, the codes and its own package (the token cursor of
:mod:`fsm_engine.expr.syntax`, which the guard parser uses too).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from fsm_engine.errors import did_you_mean
from fsm_engine.expr.ast import Arith, Assign, Expr, Int, Negate, Span, Var, walk_expression
from fsm_engine.expr.parser import KEYWORDS
from fsm_engine.expr.syntax import (
    ExpressionSyntaxError,
    GuardProblem,
    Language,
    Token,
    TokenCursor,
    check_length,
    word_end,
)

from ..codes import E215, E216, E219, E310, E311, E312

__all__ = [
    "ACTION_INT_LIMIT",
    "MAX_ACTION_LENGTH",
    "ActionSyntaxError",
    "check_action",
    "evaluate_expression",
    "expression_bounds",
    "parse_action",
]

MAX_ACTION_LENGTH = 1000
"""Longest action text accepted, in characters."""

ACTION_INT_LIMIT = 2**62
"""Every value an action's expression can compute, and every step of it, lies strictly within
``±ACTION_INT_LIMIT`` (E312): so generated C computes it exactly in ``int64_t``."""

_MAX_DIGITS = 40

# Token kinds: "word", "int", "=", "+", "-", "*", "(", ")", "end". Unlike a guard's, a character
# no action has is refused at once, before parsing.


class ActionSyntaxError(ExpressionSyntaxError):
    """An action's text is not ``NAME = EXPR``. ``problem`` says where and why."""


_ACTION = Language(
    noun="action",
    error=ActionSyntaxError,
    syntax_code=E310,
    length_code=E311,
    depth_code=E311,
    max_length=MAX_ACTION_LENGTH,
    length_hint="split it into several actions",
    depth_hint="simplify it, or split it into several actions",
    empty_hint="write an assignment, e.g. 'attempts = 0'",
)


def _fail(message: str, offset: int, hint: str) -> ActionSyntaxError:
    return ActionSyntaxError(GuardProblem(E310, message, offset, hint))


_HINTS = {
    "/": "there is no division: actions use + - * on integers",
    "%": "there is no remainder: actions use + - * on integers",
    ".": "variables are integers: write whole numbers",
    ";": "write each assignment as its own item of the actions list",
    ",": "write each assignment as its own item of the actions list",
    "'": "an action assigns a number: no quotes",
    '"': "an action assigns a number: no quotes",
}


def _tokenize(text: str) -> list[Token]:
    tokens: list[Token] = []
    i, n = 0, len(text)
    while i < n:
        char = text[i]
        if char.isspace():
            i += 1
            continue
        if char == "=" and text[i + 1 : i + 2] == "=":
            raise _fail("unexpected '=='", i, "an action assigns with one '=': NAME = EXPR; "
                        "comparisons belong in the guard")
        if char in "=+-*()":
            if char == "+" and text[i + 1 : i + 2] == "=":
                raise _fail("unexpected '+='", i, "write it out, e.g. 'n = n + 1'")
            if char == "-" and text[i + 1 : i + 2] == "=":
                raise _fail("unexpected '-='", i, "write it out, e.g. 'n = n - 1'")
            tokens.append(Token(char, char, i, i + 1))
            i += 1
        elif char.isascii() and char.isdigit():
            j = i
            while j < n and text[j].isascii() and text[j].isdigit():
                j += 1
            if j - i > _MAX_DIGITS:
                raise _fail(f"the number at col {i + 1} is too long", i,
                            "variables hold integers of at most 32 bits")
            tokens.append(Token("int", text[i:j], i, j))
            i = j
        elif (j := word_end(text, i)) > i:
            tokens.append(Token("word", text[i:j], i, j))
            i = j
        else:
            shown = f"'{char}'" if char.isprintable() else f"U+{ord(char):04X}"
            raise _fail(f"unexpected character {shown}", i,
                        _HINTS.get(char, "an action is NAME = EXPR with + - *, integers, "
                                         "variables and parentheses"))
    tokens.append(Token("end", "", n, n))
    return tokens


def parse_action(text: str) -> Assign:
    """Parse one action, e.g. ``"attempts = attempts + 1"``.

    Raises:
        ActionSyntaxError: for any text that is not ``NAME = EXPR`` (E310), or is too long or
            nested too deeply (E311).
        TypeError: if ``text`` is not a ``str``.
    """
    if not isinstance(text, str):
        raise TypeError(f"action text must be str, not {type(text).__name__}")
    check_length(text, _ACTION)
    return _Parser(text, _tokenize(text)).action()


class _Parser(TokenCursor):
    def __init__(self, text: str, tokens: list[Token]) -> None:
        super().__init__(text, tokens, _ACTION)

    def unexpected(self, token: Token, expected: str) -> ExpressionSyntaxError:
        if token.kind == "word" and token.text in KEYWORDS:
            return self.fail(f"unexpected '{token.text}'", token.start,
                             "an action computes an integer; conditions belong in the guard")
        return super().unexpected(token, expected)

    def action(self) -> Assign:
        self.check_not_empty()
        target = self.peek()
        if target.kind != "word" or target.text in KEYWORDS:
            raise self.unexpected(target, "an action starts with the variable it sets, e.g. "
                                          "'attempts = attempts + 1'")
        self.advance()
        if self.peek().kind != "=":
            raise self.unexpected(self.peek(), f"expected '=' after '{target.text}': an action "
                                               "is NAME = EXPR")
        self.advance()
        value, _ = self.expr(0)
        self.check_end("expected + - * or the end of the action")
        span = Span(target.start, _end(value))
        return Assign(target.text, value, span, Span(target.start, target.end))

    def expr(self, enclosing: int) -> tuple[Expr, int]:
        return self.chain(("+", "-"), enclosing)

    def chain(self, ops: tuple[str, ...], enclosing: int) -> tuple[Expr, int]:
        operand = self.unary if ops == ("*",) else (lambda d: self.chain(("*",), d))
        left, depth = operand(enclosing)
        while self.peek().kind in ops:
            op = self.advance().kind
            right, right_depth = operand(enclosing)
            depth = max(depth, right_depth) + 1
            self.check_depth(enclosing + depth, left_start(left))
            left = Arith(op, left, right, Span(left_start(left), _end(right)))  # type: ignore[arg-type]
        return left, depth

    def unary(self, enclosing: int) -> tuple[Expr, int]:
        minus: list[Token] = []
        while self.peek().kind == "-":
            minus.append(self.advance())
            self.check_depth(enclosing + len(minus), minus[-1].start)
        node, depth = self.atom(enclosing + len(minus))
        for token in reversed(minus):
            depth += 1
            node = Negate(node, Span(token.start, _end(node)))
        return node, depth

    def atom(self, enclosing: int) -> tuple[Expr, int]:
        token = self.peek()
        if token.kind == "int":
            self.advance()
            return Int(int(token.text), Span(token.start, token.end)), 0
        if token.kind == "word" and token.text not in KEYWORDS:
            self.advance()
            if self.peek().kind == "(":
                raise self.fail("unexpected '('", self.peek().start,
                                "actions cannot call anything: + - * only")
            return Var(token.text, Span(token.start, token.end)), 0
        if token.kind == "(":
            self.advance()
            self.check_depth(enclosing + 1, token.start)
            inner, depth = self.expr(enclosing + 1)
            close = self.close(token, "expected + - * or ')'")
            return _Paren.wrap(inner, token.start, close.end), depth + 1
        raise self.unexpected(token, "expected a number, a variable or '('")


class _Paren:
    """Parentheses leave no node; only the spans of what they hold stretch over them."""

    @staticmethod
    def wrap(node: Expr, start: int, end: int) -> Expr:
        if isinstance(node, Int):
            return Int(node.value, Span(start, end))
        if isinstance(node, Var):
            return Var(node.name, Span(start, end))
        if isinstance(node, Negate):
            return Negate(node.operand, Span(start, end))
        return Arith(node.op, node.left, node.right, Span(start, end))


def left_start(node: Expr) -> int:
    """Where ``node``'s text starts."""
    return node.span.start


def _end(node: Expr) -> int:
    return node.span.end


def evaluate_expression(node: Expr, values: Mapping[str, int]) -> int:
    """The value of ``node`` with each variable read from ``values``: exact integer arithmetic.

    Recursive: parsed expressions are at most 32 levels deep.
    """
    if isinstance(node, Int):
        return node.value
    if isinstance(node, Var):
        return values[node.name]
    if isinstance(node, Negate):
        return -evaluate_expression(node.operand, values)
    left = evaluate_expression(node.left, values)
    right = evaluate_expression(node.right, values)
    if node.op == "+":
        return left + right
    if node.op == "-":
        return left - right
    return left * right


def expression_bounds(node: Expr, ranges: Mapping[str, tuple[int, int]]) -> tuple[int, int]:
    """The least and greatest value ``node`` can take with every variable in its range
    (interval arithmetic: exact for each operation, possibly wider for the whole)."""
    if isinstance(node, Int):
        return node.value, node.value
    if isinstance(node, Var):
        return ranges[node.name]
    if isinstance(node, Negate):
        low, high = expression_bounds(node.operand, ranges)
        return -high, -low
    a, b = expression_bounds(node.left, ranges)
    c, d = expression_bounds(node.right, ranges)
    if node.op == "+":
        return a + c, b + d
    if node.op == "-":
        return a - d, b - c
    products = (a * c, a * d, b * c, b * d)
    return min(products), max(products)


def check_action(action: Assign, variables: Mapping[str, tuple[int, int]],
                 others: Mapping[str, str]) -> list[GuardProblem]:
    """Every problem of ``action`` against the declared variables, in text order.

    Codes: ``E215`` an unknown name, ``E216`` an input or random source where a variable is
    needed, ``E219`` a value that is always outside the target's range, ``E312`` arithmetic
    that could leave ±2**62.

    Args:
        action: a parsed action.
        variables: every variable's range, by name.
        others: the other names a machine declares (inputs, random sources) and what each is
            (``"an input"``), for messages.
    """
    problems: list[GuardProblem] = []
    names = [(action.target, action.target_span.start, True)]
    names += [(n.name, n.span.start, False) for n in walk_expression(action.value)
              if isinstance(n, Var)]
    for name, offset, assigned in sorted(names, key=lambda item: item[1]):
        if name in variables:
            continue
        if name in others:
            verb = "assign to" if assigned else "read"
            problems.append(GuardProblem(
                E216, f"an action cannot {verb} '{name}': it is {others[name]}, not a variable",
                offset, "actions compute with variables only; test inputs in the guard"
                if not assigned else "declare a variable under variables: and assign that"))
        else:
            problems.append(GuardProblem(E215, f"unknown variable '{name}'", offset,
                                         did_you_mean(name, list(variables))
                                         or "declare it under variables:"))
    if problems:
        return problems
    overflow = _overflow(action.value, variables)
    if overflow is not None:
        problems.append(overflow)
        return problems
    low, high = variables[action.target]
    got_low, got_high = expression_bounds(action.value, variables)
    if got_high < low or got_low > high:
        shown = str(got_low) if got_low == got_high else f"{got_low} to {got_high}"
        problems.append(GuardProblem(
            E219, f"'{action.target}' would always get {shown}, outside its range "
            f"[{low}, {high}]", action.value.span.start,
            "assign a value inside the range, or widen the range"))
    return problems


def _overflow(node: Expr, ranges: Mapping[str, tuple[int, int]]) -> GuardProblem | None:
    for sub in _postorder(node):
        low, high = expression_bounds(sub, ranges)
        if max(-low, high) >= ACTION_INT_LIMIT:
            return GuardProblem(E312, "this arithmetic could exceed 64-bit integers "
                                f"(its value could reach {low if -low > high else high})",
                                sub.span.start, "use smaller constants or narrower ranges")
    return None


def _postorder(node: Expr) -> Iterable[Expr]:
    return reversed(list(walk_expression(node)))
