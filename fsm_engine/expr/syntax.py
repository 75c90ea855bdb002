"""What the guard and the action parser share: tokens, a cursor over them, and the refusals
both languages word alike.

Each language keeps its own tokenizer — they split the same characters differently (``3s``,
``-3`` and ``20.5`` are one guard token but two or three action tokens; a lone ``=`` is an
action's assignment and a guard's typo) — but both build :class:`Token` lists ending in an
``end`` token, read words with :func:`word_end`, and parse with a :class:`TokenCursor`
subclass. A :class:`Language` names what differs in the shared refusals (the noun, the codes,
the hints), so every message that both languages give is written once, here.

Imports only :mod:`fsm_engine.errors`; never the model, the loader or the interpreter.
"""

from __future__ import annotations

from dataclasses import dataclass

from fsm_engine.errors import FsmError

__all__ = [
    "MAX_GUARD_DEPTH",
    "ExpressionSyntaxError",
    "GuardProblem",
    "Language",
    "Token",
    "TokenCursor",
    "check_length",
    "word_end",
]

MAX_GUARD_DEPTH = 32
"""Deepest nesting accepted: each '(' … ')', each 'not' and each and/or chain is one level
(in an action: each '(' … ')', each '-' and each operator)."""


@dataclass(frozen=True)
class GuardProblem:
    """One problem in a guard's (or an action's) text.

    Attributes:
        code: stable diagnostic code, e.g. ``E301`` (from :mod:`fsm_engine.codes`).
        message: what is wrong, e.g. ``"unexpected '='"``.
        offset: 0-based character offset in the guard text where the problem is.
        hint: how to fix it, e.g. ``"did you mean '=='?"``, if there is a likely fix.
    """

    code: str
    message: str
    offset: int
    hint: str | None = None

    def __str__(self) -> str:
        text = f"col {self.offset + 1}: {self.message}"
        return f"{text}; {self.hint}" if self.hint else text


class ExpressionSyntaxError(FsmError, ValueError):
    """A guard's or an action's text is not in its language. ``problem`` says where and why.

    ``str()`` reads ``col N: message; hint`` with a 1-based column.
    """

    def __init__(self, problem: GuardProblem) -> None:
        self.problem = problem
        super().__init__(str(problem))

    def __reduce__(self) -> tuple[type[ExpressionSyntaxError], tuple[GuardProblem]]:
        return (type(self), (self.problem,))


@dataclass(frozen=True, slots=True)
class Token:
    """One token: its kind (``"end"`` closes every list), text and ``[start, end)`` offsets.

    ``problem`` is set on a token that stands for characters the language does not have, so
    that the parser reports whichever problem comes first in the text.
    """

    kind: str
    text: str
    start: int
    end: int
    problem: GuardProblem | None = None


@dataclass(frozen=True, slots=True)
class Language:
    """What the shared refusals say differently in each language.

    Attributes:
        noun: ``"guard"`` or ``"action"``, as in ``"action is empty"``.
        error: the language's exception.
        syntax_code: the code of a text that is not in the language (E301, E310).
        length_code: the code of a text that is too long (E305, E311).
        depth_code: the code of a text nested too deeply (E306, E311).
        max_length: the longest text accepted, in characters.
        length_hint: how to shorten a text that is too long.
        depth_hint: how to flatten a text nested too deeply.
        empty_hint: what to write instead of nothing.
    """

    noun: str
    error: type[ExpressionSyntaxError]
    syntax_code: str
    length_code: str
    depth_code: str
    max_length: int
    length_hint: str
    depth_hint: str
    empty_hint: str


def check_length(text: str, language: Language) -> None:
    """Refuse ``text`` if it is longer than ``language`` accepts: before it costs any time.

    Raises:
        ExpressionSyntaxError: the ``language.error`` of it.
    """
    if len(text) > language.max_length:
        raise language.error(GuardProblem(
            language.length_code,
            f"{language.noun} is too long ({len(text)} characters; at most "
            f"{language.max_length})",
            language.max_length,
            language.length_hint,
        ))


def word_end(text: str, start: int) -> int:
    """Where the word (a name or keyword) starting at ``text[start]`` ends; ``start`` itself
    when no word starts there. Words are identifiers, as Python reads them."""
    if not text[start].isidentifier():
        return start
    end, n = start + 1, len(text)
    while end < n and ("a" + text[end]).isidentifier():
        end += 1
    return end


class TokenCursor:
    """A parser's place in its tokens, and the refusals every language words alike.

    A subclass is one language's parser: it supplies :meth:`unexpected`, which says what a
    token out of place most likely means in that language.
    """

    def __init__(self, text: str, tokens: list[Token], language: Language) -> None:
        self.text = text
        self.tokens = tokens
        self.pos = 0
        self.language = language

    # -- token access -------------------------------------------------------------------

    def peek(self) -> Token:
        """The next token, not consumed."""
        return self.tokens[self.pos]

    def peek_second(self) -> Token:
        """The token after the next one; only asked when the next one is not ``end``."""
        return self.tokens[self.pos + 1]

    def previous(self) -> Token | None:
        """The token consumed last, if any."""
        return self.tokens[self.pos - 1] if self.pos > 0 else None

    def advance(self) -> Token:
        """Consume the next token and return it; ``end`` is never consumed."""
        token = self.tokens[self.pos]
        if token.kind != "end":
            self.pos += 1
        return token

    def at_word(self, word: str) -> bool:
        """Whether the next token is the word ``word`` (a keyword, say)."""
        token = self.tokens[self.pos]
        return token.kind == "word" and token.text == word

    # -- refusals -----------------------------------------------------------------------

    def fail(self, message: str, offset: int, hint: str | None = None,
             code: str | None = None) -> ExpressionSyntaxError:
        """The language's error for ``message`` at ``offset`` (its syntax code by default)."""
        return self.language.error(
            GuardProblem(code or self.language.syntax_code, message, offset, hint))

    def unexpected(self, token: Token, expected: str) -> ExpressionSyntaxError:
        """The error for ``token`` turning up where ``expected`` was wanted."""
        if token.problem is not None:
            return self.language.error(token.problem)
        if token.kind == "end":
            return self.fail(f"unexpected end of {self.language.noun}", token.start, expected)
        return self.fail(f"unexpected '{token.text}'", token.start, expected)

    def check_not_empty(self) -> None:
        """Refuse a text with no tokens at all."""
        if self.tokens[self.pos].kind == "end":
            raise self.fail(f"{self.language.noun} is empty", 0, self.language.empty_hint)

    def check_depth(self, depth: int, offset: int) -> None:
        """Refuse nesting past :data:`MAX_GUARD_DEPTH`, at the first level too deep."""
        if depth > MAX_GUARD_DEPTH:
            raise self.fail(
                f"{self.language.noun} is nested too deeply (more than {MAX_GUARD_DEPTH} "
                "levels)",
                offset,
                self.language.depth_hint,
                self.language.depth_code,
            )

    def close(self, opening: Token, expected: str) -> Token:
        """Consume the ``)`` that closes ``opening``, or refuse what stands there instead."""
        close = self.tokens[self.pos]
        if close.kind == "end" and close.problem is None:
            raise self.fail("missing ')'", close.start,
                            f"the '(' at col {opening.start + 1} is never closed")
        if close.kind != ")":
            raise self.unexpected(close, expected)
        self.pos += 1
        return close

    def check_end(self, expected: str) -> None:
        """Refuse anything left once the grammar is done: a stray ``)`` or ``expected``."""
        token = self.tokens[self.pos]
        if token.kind == ")":
            raise self.fail("unmatched ')'", token.start, "remove it, or add a '(' before")
        if token.kind != "end":
            raise self.unexpected(token, expected)
