"""Canonical guard text: minimal parentheses, canonical durations and values."""

from __future__ import annotations

import pytest

from fsm_engine.expr.ast import BoolOp, Compare, Const, Name, Span
from fsm_engine.expr.parser import parse_guard
from fsm_engine.expr.render import duration_text, to_text, value_text

S = Span(0, 0)


@pytest.mark.parametrize(
    ("ms", "text"),
    [
        (0, "0s"),
        (3000, "3s"),
        (500, "500ms"),
        (100, "100ms"),
        (1250, "1.25s"),
        (1001, "1.001s"),
        (1500, "1.5s"),
        (60000, "60s"),
    ],
)
def test_duration_text(ms: int, text: str) -> None:
    assert duration_text(ms) == text


@pytest.mark.parametrize("ms", [0, 1, 999, 1000, 1001, 1010, 1100, 123456789])
def test_duration_text_reads_back_as_the_same_milliseconds(ms: int) -> None:
    node = parse_guard(f"after {duration_text(ms)}")
    assert node.ms == ms  # type: ignore[union-attr]


def test_value_text_writes_keywords_for_bools_and_keeps_ints_apart() -> None:
    assert [value_text(v) for v in (True, False, 1, -3, "Stop")] == [
        "true",
        "false",
        "1",
        "-3",
        "Stop",
    ]


@pytest.mark.parametrize(
    ("written", "canonical"),
    [
        ("a   and(b)", "a and b"),
        ("(a and b) or c", "a and b or c"),
        ("a and (b or c)", "a and (b or c)"),
        ("(a and b) and c", "(a and b) and c"),
        ("(a or b) or c", "(a or b) or c"),
        ("not (a and b)", "not (a and b)"),
        ("not not a", "not not a"),
        ("not (x == 1)", "not x == 1"),
        ("after 0.5s and Rnd_num_generator==1", "after 500ms and Rnd_num_generator == 1"),
        ("x != -0", "x != 0"),
        ("((true))", "true"),
    ],
)
def test_to_text_is_canonical_with_only_needed_parentheses(written: str, canonical: str) -> None:
    assert to_text(parse_guard(written)) == canonical


def test_hand_built_degenerate_boolops_render_as_something_that_means_the_same() -> None:
    assert to_text(BoolOp("and", (), S)) == "true"
    assert to_text(BoolOp("or", (), S)) == "false"
    assert to_text(BoolOp("and", (Name("a", S),), S)) == "a"
    single_or = BoolOp("and", (BoolOp("or", (Name("a", S), Const(True, S)), S),), S)
    assert to_text(single_or) == "(a or true)"


def test_compare_renders_bool_values_as_keywords() -> None:
    assert to_text(Compare("x", "==", True, S, S, S)) == "x == true"
