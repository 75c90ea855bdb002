"""Guard text → guard AST: a hand-written tokenizer and a bounded precedence parser.

The grammar (see ``docs/guards.md``)::

    guard    := or_expr
    or_expr  := and_expr ('or' and_expr)*
    and_expr := not_expr ('and' not_expr)*
    not_expr := 'not' not_expr | atom
    atom     := '(' guard ')' | 'after' DURATION | 'true' | 'false'
              | ('rose' | 'fell') '(' NAME ')'
              | NAME [ ('==' | '!=') VALUE ]
              | NAME ('<' | '<=' | '>' | '>=') NUMBER
    VALUE    := 'true' | 'false' | NUMBER | NAME
    NUMBER   := INTEGER | DECIMAL            (e.g. 20, -3, 20.5)

User text is never handed to ``eval``, ``exec``, ``compile`` or ``ast``: only the characters
above are understood, and everything else is a :class:`GuardSyntaxError`. Length and nesting
are bounded before they can cost time or stack, so any ``str`` is safe to parse.

Imports only :mod:`fsm_engine.errors`, the codes, :mod:`fsm_engine.expr.ast` and
:mod:`fsm_engine.expr.syntax` (the token cursor it shares with the action parser); never the
model, the loader or the interpreter.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Literal

from fsm_engine.errors import FsmError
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
    Span,
)
from fsm_engine.expr.syntax import (
    MAX_GUARD_DEPTH,
    ExpressionSyntaxError,
    GuardProblem,
    Language,
    Token,
    TokenCursor,
    check_length,
    word_end,
)

from ..codes import E301, E305, E306, E307

__all__ = [
    "EDGE_FUNCTIONS",
    "KEYWORDS",
    "MAX_GUARD_DEPTH",
    "MAX_GUARD_LENGTH",
    "DurationError",
    "GuardProblem",
    "GuardSyntaxError",
    "duration_hint",
    "parse_duration_ms",
    "parse_guard",
]

MAX_GUARD_LENGTH = 1000
"""Longest guard text accepted, in characters."""

KEYWORDS = frozenset({"and", "or", "not", "after", "true", "false"})
"""Reserved words of the guard language; case-sensitive."""

EDGE_FUNCTIONS = ("rose", "fell")
"""The guard language's only functions, ``rose(X)`` and ``fell(X)``: a name followed by ``(``.
Not keywords (a bare ``rose`` is still a name), but no input or random source may be called
so (E225)."""

# Words people write for an edge, with the function they most likely mean.
_EDGE_SYNONYMS = {
    **dict.fromkeys(("rising", "rise", "rises", "posedge", "pressed", "on_press", "went_high",
                     "up", "edge", "changed", "became"), "rose"),
    **dict.fromkeys(("falling", "fall", "falls", "negedge", "released", "on_release",
                     "went_low", "down"), "fell"),
}

# Aliases people write for the two units; the value is the unit to suggest and its factor in
# the suggested unit (so '2min' suggests '120s').
_UNIT_ALIASES: dict[str, tuple[str, int]] = {
    **dict.fromkeys(("s", "sec", "secs", "second", "seconds"), ("s", 1)),
    **dict.fromkeys(("ms", "msec", "msecs", "millis", "millisecond", "milliseconds"), ("ms", 1)),
    **dict.fromkeys(("m", "min", "mins", "minute", "minutes"), ("s", 60)),
    **dict.fromkeys(("h", "hr", "hrs", "hour", "hours"), ("s", 3600)),
}
_UNIT_MS = {"s": 1000, "ms": 1}
_DURATION_EXAMPLE = "write e.g. 100ms or 0.5s"
# Below 640, the least Python's int/str conversion limit can be set to, so no duration number
# (nor its suggestion, at most 3600 times larger) can hit that limit and raise a bare ValueError.
_MAX_DURATION_DIGITS = 600
_NUMBER = re.compile(r"(-?)([0-9]*)(?:(\.)([0-9]*))?(.*)", re.ASCII | re.DOTALL)
_INTEGER = re.compile(r"-?[0-9]+", re.ASCII)
_DECIMAL = re.compile(r"-?[0-9]+\.[0-9]+", re.ASCII)
# A decimal constant longer than this is refused: no sensor needs it, and float() of a
# thousand digits is time spent on nothing.
_MAX_NUMBER_CHARS = 40

# Characters that are never part of a guard, with the hint that usually fixes them.
_CHAR_HINTS = {
    "'": "values are written without quotes, e.g. Mode == Idle",
    '"': "values are written without quotes, e.g. Mode == Idle",
    ".": "a name cannot contain '.'; guards have no attributes",
    "[": "guards have no subscripts",
}


class GuardSyntaxError(ExpressionSyntaxError):
    """A guard's text is not a guard. ``problem`` says where and why.

    ``str()`` reads ``col N: message; hint`` with a 1-based column.
    """


_GUARD = Language(
    noun="guard",
    error=GuardSyntaxError,
    syntax_code=E301,
    length_code=E305,
    depth_code=E306,
    max_length=MAX_GUARD_LENGTH,
    length_hint="split the condition, e.g. into more transitions",
    depth_hint="simplify it, or split it over several transitions",
    empty_hint="write a condition, e.g. 'true'",
)


class DurationError(FsmError, ValueError):
    """A duration's text is not a duration: ``message`` says why, ``hint`` how to write it.

    ``str()`` reads ``message; hint``.
    """

    def __init__(self, message: str, hint: str) -> None:
        self.message = message
        self.hint = hint
        super().__init__(f"{message}; {hint}")

    def __reduce__(self) -> tuple[type[DurationError], tuple[str, str]]:
        return (type(self), (self.message, self.hint))


def parse_guard(text: str) -> Guard:
    """Parse guard text into its AST.

    Args:
        text: the guard as written, e.g. ``"after 0.5s and Rnd_num_generator == 1"``.

    Returns:
        The guard's root node; spans are 0-based offsets into ``text``.

    Raises:
        GuardSyntaxError: for any text that is not a guard (and for no other reason).
        TypeError: if ``text`` is not a ``str``.
    """
    if not isinstance(text, str):
        raise TypeError(f"guard text must be str, not {type(text).__name__}")
    check_length(text, _GUARD)
    return _Parser(text).parse()


def parse_duration_ms(text: str) -> int:
    """Read a duration such as ``100ms``, ``0.5s`` or ``3s`` as whole milliseconds.

    Zero (``0s``) is allowed; callers decide whether it makes sense.

    Raises:
        DurationError: if ``text`` is not a number immediately followed by ``ms`` or ``s``, or
            is not a whole number of milliseconds; its ``hint`` says how to write it.
        ValueError: if ``text`` is not a ``str``.
    """
    if not isinstance(text, str):
        raise ValueError(f"a duration must be text like 100ms, not {type(text).__name__}")
    result = _read_duration(text)
    if isinstance(result, int):
        return result
    raise DurationError(*result)


def _format_number(value: Fraction) -> str:
    if value.denominator == 1:
        return str(value.numerator)
    # Only values built from a finite decimal reach here, so this terminates.
    whole, rest = divmod(value, 1)
    digits = ""
    while rest:
        rest *= 10
        digit, rest = divmod(rest, 1)
        digits += str(digit)
    return f"{whole}.{digits}"


def _read_duration(text: str) -> int | tuple[str, str]:
    """Milliseconds for a duration, or ``(message, hint)`` saying what is wrong with it."""
    shown = _show_text(text)
    parts = text.split()
    if not parts:
        return "duration is empty", _DURATION_EXAMPLE
    compact = "".join(parts)
    if compact != text:
        # Report the deeper problem first: "-3 s" is wrong for its sign, not its space.
        inner = _read_duration(compact)
        if isinstance(inner, tuple):  # say it about what was written, spaces and all
            return inner[0].replace(_show_text(compact), shown, 1), inner[1]
        return f"bad duration {shown}: no space is allowed inside a duration", f"write {compact}"
    match = _NUMBER.fullmatch(text)
    assert match is not None  # the pattern matches any string
    sign, whole, dot, frac, unit = match.groups()
    if not whole and not frac:
        return f"{shown} is not a duration", _DURATION_EXAMPLE
    if len(whole) + len(frac or "") > _MAX_DURATION_DIGITS:
        return f"bad duration {shown}: the number is too long", _DURATION_EXAMPLE
    number = Fraction(f"{whole or '0'}.{frac or '0'}")
    alias = _UNIT_ALIASES.get(unit.lower())
    suggest_unit, factor = alias if alias is not None else ("s", 1)
    suggestion = f"write {_format_number(number * factor)}{suggest_unit}"
    if sign:
        return f"bad duration {shown}: a duration cannot be negative", suggestion
    if not whole or (dot and not frac):
        return f"bad duration {shown}: write the number in full", suggestion
    if not unit:
        return f"bad duration {shown}: the duration needs a unit", _spellings(number)
    if unit not in _UNIT_MS:
        if alias is None:
            return (f"bad duration {shown}: unknown unit {_show_text(unit)}",
                    f"the units are s and ms: {_spellings(number)}")
        return f"bad duration {shown}: unknown unit {_show_text(unit)}", suggestion
    ms = number * _UNIT_MS[unit]
    if ms.denominator != 1:
        nearest = max(1, round(ms))
        return (
            f"bad duration {shown}: not a whole number of milliseconds",
            f"durations count whole milliseconds; write e.g. {nearest}ms",
        )
    return ms.numerator


def _spellings(number: Fraction) -> str:
    """``write 0.5s or 500ms``: the valid ways to write ``number`` seconds — or milliseconds,
    when the writer meant those — each a whole number of milliseconds."""
    options = []
    if (number * 1000).denominator == 1:
        options.append(f"{_format_number(number)}s")
        if number.denominator != 1:
            options.append(f"{_format_number(number * 1000)}ms")
    if number.denominator == 1:
        options.append(f"{_format_number(number)}ms")
    return "write " + " or ".join(dict.fromkeys(options)) if options else _DURATION_EXAMPLE


def _show_char(char: str) -> str:
    if char == "'":
        return '"\'"'
    return f"'{char}'" if char.isprintable() else f"U+{ord(char):04X}"


def _show_text(text: str) -> str:
    if len(text) > 30:
        text = text[:27] + "..."
    if text.isprintable():
        return f"'{text}'"
    return "'" + "".join(c if c.isprintable() else f"\\u{ord(c):04x}" for c in text) + "'"


# Token kinds: "(", ")", "==", "!=", "<", "<=", ">", ">=", "word", "int", "number", "bad" (a
# character no guard has: its token carries the problem), "end".
_ORDER_KINDS: dict[str, Literal["<", "<=", ">", ">="]] = {
    "<": "<", "<=": "<=", ">": ">", ">=": ">="}


def _tokenize(text: str) -> list[Token]:
    """Every token of ``text``; characters that start no token become ``bad`` tokens.

    Bad characters are kept as tokens rather than raised at once so that the parser reports
    whichever problem comes first in the text.
    """
    tokens: list[Token] = []
    i, n = 0, len(text)
    while i < n:
        char = text[i]
        nxt = text[i + 1] if i + 1 < n else ""
        if char.isspace():
            i += 1
        elif char in "()":
            tokens.append(Token("(" if char == "(" else ")", char, i, i + 1))
            i += 1
        elif char in "=!" and nxt == "=":
            tokens.append(Token("==" if char == "=" else "!=", char + "=", i, i + 2))
            i += 2
        elif char in "<>" and nxt != (">" if char == "<" else "<"):
            lexeme = char + "=" if nxt == "=" else char
            tokens.append(Token(_ORDER_KINDS[lexeme], lexeme, i, i + len(lexeme)))
            i += len(lexeme)
        elif (char.isascii() and char.isdigit()) or (
            char in "-." and nxt.isascii() and nxt.isdigit()
        ):
            j = i + 1
            while j < n and (text[j].isalnum() or text[j] in "._"):
                j += 1
            lexeme = text[i:j]
            tokens.append(Token("int" if _INTEGER.fullmatch(lexeme) else "number", lexeme, i, j))
            i = j
        elif (j := word_end(text, i)) > i:
            tokens.append(Token("word", text[i:j], i, j))
            i = j
        else:
            tokens.append(_bad_token(text, i))
            i = tokens[-1].end
    tokens.append(Token("end", "", n, n))
    return tokens


def _bad_token(text: str, i: int) -> Token:
    char = text[i]
    pair = text[i : i + 2]
    if pair in ("&&", "||", "<>", "><"):
        meant = {"&&": "and", "||": "or", "<>": "!=", "><": "!="}[pair]
        pair_hint = f"did you mean '{meant}'?"
        problem = GuardProblem(E301, f"unexpected '{pair}'", i, pair_hint)
        return Token("bad", pair, i, i + 2, problem)
    hint: str | None
    hints = {"=": "'=='", "!": "'not'", "&": "'and'", "|": "'or'"}
    if char in hints:
        hint = f"did you mean {hints[char]}?"
        message = f"unexpected '{char}'"
    else:
        hint = _CHAR_HINTS.get(char)
        if char == "-":
            hint = "write a negative number without a space, e.g. -1"
        message = f"unexpected character {_show_char(char)}"
    return Token("bad", char, i, i + 1, GuardProblem(E301, message, i, hint))


@dataclass(frozen=True, slots=True)
class _Parsed:
    """A parsed sub-guard with its extent (including any parentheses) and nesting depth."""

    node: Guard
    start: int
    end: int
    depth: int


def _keyword_variant(token: Token) -> str | None:
    """The keyword ``token`` is a wrong-case spelling of ('AND' → 'and'), if any."""
    if token.kind != "word":
        return None
    lower = token.text.lower()
    return lower if lower in KEYWORDS and token.text != lower else None


class _Parser(TokenCursor):
    def __init__(self, text: str) -> None:
        super().__init__(text, _tokenize(text), _GUARD)

    def unexpected(self, token: Token, expected: str) -> ExpressionSyntaxError:
        """The error for ``token`` turning up where ``expected`` was wanted."""
        if token.problem is not None:
            return GuardSyntaxError(token.problem)
        previous = self.previous()
        if previous is not None and previous is not token:
            variant = _keyword_variant(previous)
            if variant in ("not", "after"):
                # 'NOT a' only fails at 'a', but the slip is the capitalised keyword before it.
                return self.fail(
                    f"'{previous.text}' is not a keyword",
                    previous.start,
                    f"keywords are lower-case: did you mean '{variant}'?",
                )
        if token.kind == "end":
            return super().unexpected(token, expected)
        message = f"unexpected {_show_text(token.text)}"
        variant = _keyword_variant(token)
        if variant is not None:
            return self.fail(
                message, token.start, f"keywords are lower-case: did you mean '{variant}'?"
            )
        if token.kind == "(" and previous is not None and previous.kind == "word":
            return self.fail(message, token.start, _call_hint(previous.text))
        if (previous is not None and previous.kind == "word" and previous.text in EDGE_FUNCTIONS
                and token.kind == "word"):
            return self.fail(message, token.start,
                             f"write the input in parentheses: '{previous.text}({token.text})'")
        if token.kind == "word" and token.text == "is":
            return self.fail(message, token.start, "did you mean '==' or '!='?")
        if token.kind == "number" and isinstance(_read_duration(token.text), int):
            return self.fail(message, token.start, f"did you mean 'after {token.text}'?")
        return self.fail(message, token.start, expected)

    # -- grammar --------------------------------------------------------------------------

    def parse(self) -> Guard:
        self.check_not_empty()
        parsed = self.or_expr(0)
        self.check_end("expected 'and', 'or' or the end of the guard")
        return parsed.node

    def or_expr(self, enclosing: int) -> _Parsed:
        return self.chain("or", enclosing)

    def chain(self, op: Literal["and", "or"], enclosing: int) -> _Parsed:
        operand = self.and_expr if op == "or" else self.not_expr
        parts = [operand(enclosing)]
        while self.at_word(op):
            self.advance()
            parts.append(operand(enclosing))
        if len(parts) == 1:
            return parts[0]
        start, end = parts[0].start, parts[-1].end
        depth = 1 + max(p.depth for p in parts)
        self.check_depth(depth, start)
        node = BoolOp(op, tuple(p.node for p in parts), Span(start, end))
        return _Parsed(node, start, end, depth)

    def and_expr(self, enclosing: int) -> _Parsed:
        return self.chain("and", enclosing)

    def not_expr(self, enclosing: int) -> _Parsed:
        # Iterative over a run of 'not's, so only parentheses recurse.
        nots: list[Token] = []
        while self.at_word("not"):
            token = self.advance()
            nots.append(token)
            self.check_depth(enclosing + len(nots), token.start)
        parsed = self.atom(enclosing + len(nots))
        for token in reversed(nots):
            depth = parsed.depth + 1
            self.check_depth(depth, token.start)
            parsed = _Parsed(
                Not(parsed.node, Span(token.start, parsed.end)), token.start, parsed.end, depth
            )
        return parsed

    def atom(self, enclosing: int) -> _Parsed:
        token = self.peek()
        if token.kind == "(":
            self.advance()
            self.check_depth(enclosing + 1, token.start)
            inner = self.or_expr(enclosing + 1)
            close = self.close(token, "expected 'and', 'or' or ')'")
            depth = inner.depth + 1
            self.check_depth(depth, token.start)
            return _Parsed(inner.node, token.start, close.end, depth)
        if token.kind == "word" and token.text in ("true", "false"):
            self.advance()
            node: Guard = Const(token.text == "true", Span(token.start, token.end))
            return _Parsed(node, token.start, token.end, 0)
        if token.kind == "word" and token.text == "after":
            self.advance()
            return self.duration(token)
        if (token.kind == "word" and token.text in EDGE_FUNCTIONS
                and self.peek_second().kind == "("):
            self.advance()
            return self.edge(token)
        if token.kind == "word" and token.text not in KEYWORDS:
            self.advance()
            if self.peek().kind in ("==", "!="):
                return self.compare(token)
            if self.peek().kind in _ORDER_KINDS:
                return self.order(token)
            return _Parsed(
                Name(token.text, Span(token.start, token.end)), token.start, token.end, 0
            )
        if token.kind in ("int", "number") and self.peek_second().kind in _ORDER_KINDS:
            raise self.fail(
                f"unexpected {_show_text(token.text)}",
                token.start,
                "write the input first, e.g. 'Distance > 20' for '20 < Distance'",
            )
        if token.kind in ("==", "!=", *_ORDER_KINDS):
            raise self.fail(
                f"unexpected '{token.text}'",
                token.start,
                f"write an input or random source name before '{token.text}'",
            )
        raise self.unexpected(token, "expected a condition: a name, 'after …', 'true' or 'false'")

    def duration(self, after: Token) -> _Parsed:
        token = self.peek()
        if token.kind not in ("int", "number"):
            raise self.unexpected(token, "expected a duration after 'after', e.g. 'after 500ms'")
        self.advance()
        lexeme, end = token.text, token.end
        following = self.peek()
        if following.kind == "word" and following.start == token.end + 1 and (
            following.text.lower() in _UNIT_ALIASES
            or (following.text.isalpha() and following.text.islower()
                and following.text not in KEYWORDS)
        ):
            # 'after 3 s', 'after 0.5 parsecs': read the unit too, so the message names what
            # was written and the hint can say 'write 3s'.
            self.advance()
            lexeme, end = self.text[token.start : following.end], following.end
        result = _read_duration(lexeme)
        if isinstance(result, tuple):
            message, hint = result
            raise self.fail(message, token.start, hint, E307)
        node = After(result, Span(after.start, end))
        return _Parsed(node, after.start, end, 0)

    def edge(self, function: Token) -> _Parsed:
        """``rose(NAME)`` / ``fell(NAME)``: exactly one name in the parentheses."""
        self.advance()  # '('
        op: Literal["rose", "fell"] = "rose" if function.text == "rose" else "fell"
        example = f"e.g. '{op}(Button)'"
        token = self.peek()
        if token.kind == ")":
            raise self.fail(f"{op}() needs the name of a bool input", token.start,
                            f"write the input in the parentheses, {example}")
        if token.kind == "word" and token.text == "not":
            other = "fell" if op == "rose" else "rose"
            raise self.fail(f"{op}() takes an input's name, not a condition", token.start,
                            f"for the opposite edge write {other}(X), not {op}(not X)")
        if token.kind != "word" or token.text in KEYWORDS:
            raise self.unexpected(token, f"{op}() takes the name of a bool input, {example}")
        self.advance()
        close = self.peek()
        if close.kind != ")":
            if close.problem is not None:
                raise GuardSyntaxError(close.problem)
            what = "unexpected end of guard" if close.kind == "end" else (
                f"unexpected {_show_text(close.text)}")
            raise self.fail(
                what, close.start,
                f"{op}() takes one input's name only: write '{op}({token.text})' and combine it "
                "with 'and' / 'or' outside the parentheses")
        self.advance()
        node = Edge(token.text, op, Span(function.start, close.end),
                    Span(token.start, token.end))
        return _Parsed(node, function.start, close.end, 0)

    def compare(self, name: Token) -> _Parsed:
        op_token = self.advance()
        op: Literal["==", "!="] = "==" if op_token.kind == "==" else "!="
        token = self.peek()
        value: LiteralValue
        if token.kind == "int":
            value = int(token.text)
        elif token.kind == "word" and token.text in ("true", "false"):
            value = token.text == "true"
        elif token.kind == "word" and token.text not in KEYWORDS:
            value = token.text
        elif token.kind == "number":
            value = self.decimal(token)
        else:
            raise self.unexpected(token, f"expected a value after '{op}'")
        self.advance()
        return _comparison(Compare(name.text, op, value, *_comparison_spans(name, token)))


    def decimal(self, token: Token) -> float:
        """A decimal constant (``20.5``); anything else in a ``number`` token is refused."""
        if len(token.text) > _MAX_NUMBER_CHARS or not _DECIMAL.fullmatch(token.text):
            raise self.fail(
                f"unexpected {_show_text(token.text)}",
                token.start,
                "a value is true, false, a number (20, -3, 20.5) or a name",
            )
        return float(token.text)

    def order(self, name: Token) -> _Parsed:
        op = _ORDER_KINDS[self.advance().kind]
        token = self.peek()
        value: int | float
        if token.kind == "int":
            if len(token.text) > _MAX_NUMBER_CHARS:
                self.decimal(token)  # raises: too long
            value = int(token.text)
        elif token.kind == "number":
            value = self.decimal(token)
        else:
            raise self.unexpected(token, f"expected a number after '{op}', e.g. '{op} 20'")
        self.advance()
        return _comparison(Order(name.text, op, value, *_comparison_spans(name, token)))


def _comparison_spans(name: Token, value: Token) -> tuple[Span, Span, Span]:
    """The spans of ``name OP value``: the whole comparison, the name, the value."""
    return (Span(name.start, value.end), Span(name.start, name.end),
            Span(value.start, value.end))


def _comparison(node: Compare | Order) -> _Parsed:
    return _Parsed(node, node.span.start, node.span.end, 0)


def _call_hint(word: str) -> str:
    """The hint for ``word(`` where ``word`` is not an edge function."""
    lower = word.lower()
    if lower in EDGE_FUNCTIONS:
        return f"function names are lower-case: did you mean '{lower}'?"
    meant = _EDGE_SYNONYMS.get(lower)
    if meant is not None:
        return f"for an edge of a bool input write {meant}(X); did you mean '{meant}'?"
    return "guards call nothing but rose(X) and fell(X), the edges of a bool input"


def duration_hint(value: object) -> str | None:
    """How to write ``value`` as a duration (``'3 sec'`` → ``"write 3s"``), if it can be said."""
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        return None
    text = value if isinstance(value, str) else f"{value}"
    try:
        parse_duration_ms(text)
    except DurationError as exc:
        return exc.hint
    return None
