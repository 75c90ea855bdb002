"""The token cursor the guard and action parsers share, and the refusals both word alike.

The table pins each shared refusal in both languages to the letter (code, message, offset,
hint): the two parsers used to word them each on their own, and these are the messages that
folding them into :mod:`fsm_engine.expr.syntax` must keep.
"""

from __future__ import annotations

import pickle
from collections.abc import Callable

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fsm_engine.expr import parser as parser_module
from fsm_engine.expr.action import ActionSyntaxError, parse_action
from fsm_engine.expr.parser import GuardSyntaxError, parse_guard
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

PARSERS: dict[str, tuple[Callable[[str], object], type[Exception]]] = {
    "guard": (parse_guard, GuardSyntaxError),
    "action": (parse_action, ActionSyntaxError),
}

SHARED = [
    ("guard", "", "E301", "guard is empty", 0, "write a condition, e.g. 'true'"),
    ("guard", "a)", "E301", "unmatched ')'", 1, "remove it, or add a '(' before"),
    ("guard", "(a", "E301", "missing ')'", 2, "the '(' at col 1 is never closed"),
    ("guard", "(a b", "E301", "unexpected 'b'", 3, "expected 'and', 'or' or ')'"),
    ("guard", "(a @", "E301", "unexpected character '@'", 3, None),
    ("guard", "a and", "E301", "unexpected end of guard", 5,
     "expected a condition: a name, 'after …', 'true' or 'false'"),
    ("guard", "(" * 33 + "a" + ")" * 33, "E306",
     "guard is nested too deeply (more than 32 levels)", 32,
     "simplify it, or split it over several transitions"),
    ("guard", "not " * 33 + "a", "E306", "guard is nested too deeply (more than 32 levels)",
     128, "simplify it, or split it over several transitions"),
    ("guard", "a" * 1001, "E305", "guard is too long (1001 characters; at most 1000)", 1000,
     "split the condition, e.g. into more transitions"),
    ("action", "", "E310", "action is empty", 0, "write an assignment, e.g. 'attempts = 0'"),
    ("action", "n = 1)", "E310", "unmatched ')'", 5, "remove it, or add a '(' before"),
    ("action", "n = (1", "E310", "missing ')'", 6, "the '(' at col 5 is never closed"),
    ("action", "n = (1 n", "E310", "unexpected 'n'", 7, "expected + - * or ')'"),
    ("action", "n = (1 @", "E310", "unexpected character '@'", 7,
     "an action is NAME = EXPR with + - *, integers, variables and parentheses"),
    ("action", "n = 1 +", "E310", "unexpected end of action", 7,
     "expected a number, a variable or '('"),
    ("action", "n = and", "E310", "unexpected 'and'", 4,
     "an action computes an integer; conditions belong in the guard"),
    ("action", "n = " + "(" * 33 + "1" + ")" * 33, "E311",
     "action is nested too deeply (more than 32 levels)", 36,
     "simplify it, or split it into several actions"),
    ("action", "n = " + "-" * 33 + "1", "E311",
     "action is nested too deeply (more than 32 levels)", 36,
     "simplify it, or split it into several actions"),
    ("action", "n = " + "1" * 997, "E311", "action is too long (1001 characters; at most 1000)",
     1000, "split it into several actions"),
]


@pytest.mark.parametrize(("language", "text", "code", "message", "offset", "hint"), SHARED,
                         ids=[f"{row[0]}-{row[3]}" for row in SHARED])
def test_each_shared_refusal_reads_the_same_as_before_in_both_languages(
        language: str, text: str, code: str, message: str, offset: int,
        hint: str | None) -> None:
    parse, error = PARSERS[language]
    with pytest.raises(error) as caught:
        parse(text)
    assert caught.value.problem == GuardProblem(code, message, offset, hint)  # type: ignore[attr-defined]


@pytest.mark.parametrize("language", sorted(PARSERS))
def test_both_languages_raise_one_kind_of_error_that_pickles_with_its_problem(
        language: str) -> None:
    parse, error = PARSERS[language]
    with pytest.raises(ExpressionSyntaxError) as caught:
        parse("(")
    assert type(caught.value) is error
    assert isinstance(caught.value, ValueError)
    again = pickle.loads(pickle.dumps(caught.value))  # noqa: S301 - our own object
    assert type(again) is error
    assert again.problem == caught.value.problem
    assert str(again) == str(caught.value) == str(caught.value.problem)


def test_the_nesting_bound_is_the_one_both_parsers_apply() -> None:
    assert parser_module.MAX_GUARD_DEPTH is MAX_GUARD_DEPTH
    parse_action("n = " + "(" * (MAX_GUARD_DEPTH - 1) + "1" + ")" * (MAX_GUARD_DEPTH - 1))
    parse_guard("(" * MAX_GUARD_DEPTH + "a" + ")" * MAX_GUARD_DEPTH)


class _RefusedError(ExpressionSyntaxError):
    """The error of a made-up language, so that the tests see only the cursor's wording."""


LANGUAGE = Language(noun="thing", error=_RefusedError, syntax_code="E900", length_code="E901",
                    depth_code="E902", max_length=5, length_hint="shorter",
                    depth_hint="flatter", empty_hint="write something")


def _cursor(*tokens: Token) -> TokenCursor:
    end = tokens[-1].end if tokens else 0
    return TokenCursor("", [*tokens, Token("end", "", end, end)], LANGUAGE)


def _raised(run: Callable[[], object]) -> GuardProblem:
    with pytest.raises(_RefusedError) as caught:
        run()
    return caught.value.problem


def _raise(error: ExpressionSyntaxError) -> None:
    raise error


def test_the_cursor_walks_the_tokens_and_never_passes_the_end() -> None:
    a, b = Token("word", "a", 0, 1), Token("word", "b", 2, 3)
    cursor = _cursor(a, b)
    assert cursor.previous() is None
    assert (cursor.peek(), cursor.peek_second()) == (a, b)
    assert cursor.at_word("a")
    assert not cursor.at_word("b")
    assert cursor.advance() is a
    assert cursor.previous() is a
    assert cursor.advance() is b
    end = cursor.advance()
    assert end.kind == "end"
    assert cursor.advance() is end
    assert cursor.peek() is end
    assert cursor.previous() is b


def test_the_language_names_the_noun_codes_and_hints_of_each_refusal() -> None:
    assert _raised(_cursor().check_not_empty) == GuardProblem(
        "E900", "thing is empty", 0, "write something")
    assert _raised(lambda: _cursor().check_depth(MAX_GUARD_DEPTH + 1, 4)) == GuardProblem(
        "E902", "thing is nested too deeply (more than 32 levels)", 4, "flatter")
    _cursor().check_depth(MAX_GUARD_DEPTH, 4)
    assert _raised(lambda: check_length("123456", LANGUAGE)) == GuardProblem(
        "E901", "thing is too long (6 characters; at most 5)", 5, "shorter")
    check_length("12345", LANGUAGE)
    assert _raised(lambda: _raise(_cursor().unexpected(Token("end", "", 3, 3), "more"))) == (
        GuardProblem("E900", "unexpected end of thing", 3, "more"))


def test_close_consumes_the_parenthesis_or_says_what_stands_there() -> None:
    opening, close = Token("(", "(", 0, 1), Token(")", ")", 2, 3)
    cursor = _cursor(close)
    assert cursor.close(opening, "x") is close
    assert cursor.peek().kind == "end"
    assert _raised(lambda: _cursor().close(opening, "x")) == GuardProblem(
        "E900", "missing ')'", 0, "the '(' at col 1 is never closed")
    assert _raised(lambda: _cursor(Token("word", "b", 2, 3)).close(opening, "x or ')'")) == (
        GuardProblem("E900", "unexpected 'b'", 2, "x or ')'"))
    bad = GuardProblem("E900", "unexpected character '@'", 2)
    assert _raised(lambda: _cursor(Token("bad", "@", 2, 3, bad)).close(opening, "x")) is bad


def test_check_end_refuses_a_stray_parenthesis_or_anything_left() -> None:
    _cursor().check_end("x")
    assert _raised(lambda: _cursor(Token(")", ")", 4, 5)).check_end("x")) == GuardProblem(
        "E900", "unmatched ')'", 4, "remove it, or add a '(' before")
    assert _raised(lambda: _cursor(Token("word", "c", 4, 5)).check_end("the end")) == (
        GuardProblem("E900", "unexpected 'c'", 4, "the end"))


@pytest.mark.parametrize(("text", "start", "end"), [
    ("abc def", 0, 3), ("abc def", 4, 7), ("_x1+", 0, 3), ("é2 ", 0, 2), ("1ab", 0, 0),
    ("1ab", 1, 3), ("(", 0, 0), ("a\u00b7b", 0, 3), ("a-b", 0, 1),
])
def test_word_end_reads_an_identifier(text: str, start: int, end: int) -> None:
    assert word_end(text, start) == end


@given(st.text(min_size=1, max_size=20), st.data())
def test_word_end_stops_where_python_identifiers_stop(text: str, data: st.DataObject) -> None:
    start = data.draw(st.integers(0, len(text) - 1))
    end = word_end(text, start)
    assert start <= end <= len(text)
    if end > start:
        assert text[start:end].isidentifier()
        assert end == len(text) or not ("a" + text[end]).isidentifier()
    else:
        assert not text[start].isidentifier()
