"""Canonical guard text: minimal parentheses, canonical durations and values."""

from __future__ import annotations

import pytest

from fsm_engine.expr.action import parse_action
from fsm_engine.expr.ast import Arith, BoolOp, Compare, Const, Int, Name, Negate, Span
from fsm_engine.expr.parser import parse_guard
from fsm_engine.expr.render import duration_text, expression_code, to_text, value_text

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


@pytest.mark.parametrize(("action", "code"), [
    ("n = 1", "<1>"),
    ("n = n", "[n]"),
    ("n = -n", "(-[n])"),
    ("n = a - b - c", "(([a] - [b]) - [c])"),
    ("n = a - (b - c)", "([a] - ([b] - [c]))"),
    ("n = 2 * a + -(b * 3)", "((<2> * [a]) + (-([b] * <3>)))"),
])
def test_expression_code_parenthesises_every_operation(action: str, code: str) -> None:
    assert expression_code(parse_action(action).value, lambda name: f"[{name}]",
                           lambda value: f"<{value}>") == code


def test_expression_code_writes_operators_from_its_table_not_the_node() -> None:
    forged = Arith("/", Int(1, S), Int(2, S), S)  # type: ignore[arg-type]
    with pytest.raises(KeyError):
        expression_code(forged, str, str)


def test_expression_code_refuses_a_node_no_expression_has() -> None:
    stray = Negate(Name("x", S), S)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="not an expression node: Name"):
        expression_code(stray, str, str)
    with pytest.raises(LookupError, match="Name"):
        expression_code(stray, str, str, lambda node: LookupError(type(node).__name__))
