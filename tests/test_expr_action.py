"""Actions: the parser, the checks, the evaluator and the loader's diagnostics for variables."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fsm_engine import MachineError, load_machine_text
from fsm_engine.expr.action import (
    ACTION_INT_LIMIT,
    ActionSyntaxError,
    check_action,
    evaluate_expression,
    expression_bounds,
    parse_action,
)
from fsm_engine.expr.ast import Arith, Int, Negate, Var


def test_an_action_parses_into_the_ast_with_precedence_and_spans() -> None:
    action = parse_action("n = 1 + m * (2 - k)")
    assert action.target == "n"
    assert action.target_span.start == 0
    assert action.target_span.end == 1
    value = action.value
    assert isinstance(value, Arith)
    assert value.op == "+"
    assert value.left == Int(1, value.left.span)
    assert isinstance(value.right, Arith)
    assert value.right.op == "*"
    assert isinstance(value.right.right, Arith)
    assert value.right.right.op == "-"
    # The parenthesised operand's span covers its parentheses.
    assert "n = 1 + m * (2 - k)"[value.right.right.span.start:value.right.right.span.end] \
        == "(2 - k)"


def test_minus_is_left_associative_and_negation_binds_tightest() -> None:
    values = {"a": 10, "b": 3, "c": 2}
    assert evaluate_expression(parse_action("x = a - b - c").value, values) == 5
    assert evaluate_expression(parse_action("x = -a * -b").value, values) == 30
    assert evaluate_expression(parse_action("x = a - -b").value, values) == 13
    assert evaluate_expression(parse_action("x = 2 * a + b * c").value, values) == 26
    assert isinstance(parse_action("x = --a").value, Negate)
    assert parse_action("x=a").value == Var("a", parse_action("x=a").value.span)


@pytest.mark.parametrize(("text", "message", "hint"), [
    ("", "action is empty", "attempts = 0"),
    ("n += 1", "unexpected '+='", "n = n + 1"),
    ("n -= 1", "unexpected '-='", "n = n - 1"),
    ("n == 1", "unexpected '=='", "comparisons belong in the guard"),
    ("n = n / 2", "unexpected character '/'", "no division"),
    ("n = n % 2", "unexpected character '%'", "no remainder"),
    ("n = 1.5", "unexpected character '.'", "whole numbers"),
    ("n = 1; m = 2", "unexpected character ';'", "its own item"),
    ("n = (n + 1", "missing ')'", "never closed"),
    ("n = n + 1)", "unmatched ')'", None),
    ("n = f(1)", "unexpected '('", "cannot call"),
    ("n = 'x'", "unexpected character", "no quotes"),
    ("n = true", "unexpected 'true'", "conditions belong in the guard"),
    ("n", "unexpected end of action", "expected '='"),
    ("1 = n", "unexpected '1'", "starts with the variable"),
    ("n = ", "unexpected end of action", None),
    ("n = n +", "unexpected end of action", None),
    ("n = __import__('os')", "unexpected character", None),
    ("n = __import__(os)", "unexpected '('", "cannot call"),
])
def test_bad_action_text_is_an_e310_with_a_hint(text: str, message: str, hint: str | None) -> None:
    with pytest.raises(ActionSyntaxError) as caught:
        parse_action(text)
    problem = caught.value.problem
    assert problem.code == "E310"
    assert message in problem.message
    if hint is not None:
        assert hint in (problem.hint or "")


def test_length_depth_and_digits_are_bounded_before_they_cost() -> None:
    with pytest.raises(ActionSyntaxError) as caught:
        parse_action("n = " + "1 + " * 300 + "1")
    assert caught.value.problem.code == "E311"
    with pytest.raises(ActionSyntaxError) as caught:
        parse_action("n = " + "(" * 33 + "1" + ")" * 33)
    assert caught.value.problem.code == "E311"
    with pytest.raises(ActionSyntaxError) as caught:
        parse_action("n = " + "-" * 40 + "1")
    assert caught.value.problem.code == "E311"
    parse_action("n = " + "(" * 31 + "1" + ")" * 31)  # within the bound
    with pytest.raises(ActionSyntaxError, match="too long"):
        parse_action("n = " + "9" * 41)


@given(st.text(max_size=60))
def test_any_text_parses_or_raises_only_action_syntax_error(text: str) -> None:
    problem = None
    try:
        action = parse_action(text)
    except ActionSyntaxError as exc:
        problem = exc.problem
    if problem is None:
        assert action.target.isidentifier()
    else:
        assert problem.code in ("E310", "E311")
        assert 0 <= problem.offset <= max(len(text), 1000)


@given(st.integers(-5, 5), st.integers(-5, 5), st.sampled_from(["+", "-", "*"]))
def test_bounds_contain_every_value(a: int, b: int, op: str) -> None:
    action = parse_action(f"x = p {op} q * -1")
    ranges = {"p": (-5, 5), "q": (-5, 5)}
    low, high = expression_bounds(action.value, ranges)
    assert low <= evaluate_expression(action.value, {"p": a, "q": b}) <= high


def test_check_names_unknown_names_inputs_and_overflow() -> None:
    ranges = {"n": (0, 3), "big": (0, 2**31 - 1)}
    others = {"Button": "an input", "Coin": "a random source"}
    codes = lambda text: [p.code for p in check_action(parse_action(text), ranges, others)]  # noqa: E731
    assert codes("n = n + 1") == []
    assert codes("m = n") == ["E215"]
    assert codes("n = Button") == ["E216"]
    assert codes("Coin = 1") == ["E216"]
    assert codes("n = 4") == ["E219"]
    assert codes("n = n + 10") == ["E219"]
    assert codes("n = n - 1") == []  # may leave the range: that is the run's (and check's)
    assert codes("big = big * big * big") == ["E312"]
    assert max(abs(v) for v in expression_bounds(parse_action("x = big * big").value,
                                                 ranges)) < ACTION_INT_LIMIT


BASE = """\
format: 1
name: counter
tick: 100ms
initial: Idle
inputs:
  Button: {type: bool, default: 0}
variables:
  n: {range: [0, 3], initial: 0}
outputs:
  Lamp: {values: [Off, On]}
states:
  Idle: {outputs: {Lamp: Off}}
  Busy: {outputs: {Lamp: On}}
transitions:
  - {from: Idle, to: Busy, guard: Button and n < 3, actions: n = n + 1}
  - {from: Busy, to: Idle, guard: not Button}
"""


def diagnostics(text: str) -> list[tuple[str, int | None, int | None]]:
    with pytest.raises(MachineError) as caught:
        load_machine_text(text, "m.yaml")
    return [(d.code, d.location.line, d.location.col) for d in caught.value.diagnostics]


def test_the_base_machine_loads_with_its_variables_and_actions() -> None:
    machine = load_machine_text(BASE)
    assert [(v.name, v.range, v.initial) for v in machine.variables] == [("n", (0, 3), 0)]
    first = machine.transitions[0]
    assert first.action_texts == ("n = n + 1",)
    assert first.actions[0].target == "n"
    assert first.guard_and_actions == "Button and n < 3 / n = n + 1"
    assert machine.transitions[1].actions == ()


# Renaming the declaration leaves the guard's and the action's 'n' unknown.
RENAMED = [("E302", 15, 46), ("E215", 15, 62), ("E215", 15, 66)]


@pytest.mark.parametrize(("old", "new", "expected"), [
    ("n = n + 1}", "m = n + 1}", [("E215", 15, 62)]),
    ("n = n + 1}", "n = Button}", [("E216", 15, 66)]),
    ("n = n + 1}", "[n = n + 1, n = 9]}", [("E219", 15, 78)]),
    ("n = n + 1}", "[n = n + 1, n ++ 1]}", [("E310", 15, 76)]),
    ("initial: 0}", "initial: 4}", [("E217", 8, 31)]),
    ("range: [0, 3]", "range: [3, 0]", [("E217", 8, 14)]),
    ("range: [0, 3]", "range: [0, 3000000000]", [("E217", 8, 14)]),
    ("  n: {range", "  Button: {range", [("E218", 8, 3), *RENAMED]),
    ("  n: {range", "  t: {range", [("E211", 8, 3), *RENAMED]),
    ("  n: {range", "  and: {range", [("E209", 8, 3), *RENAMED]),
    ("initial: 0}", "initial: 0, start: 1}", [("E102", 8, 34)]),
    ("n = n + 1}", "[]}", [("E106", 15, 62)]),
    ("n = n + 1}", "5}", [("E103", 15, 62)]),
])
def test_variable_and_action_problems_are_diagnosed_at_their_place(
        old: str, new: str, expected: list[tuple[str, int, int]]) -> None:
    assert diagnostics(BASE.replace(old, new, 1)) == expected


def test_a_guard_on_an_undeclared_variable_is_an_unknown_name() -> None:
    assert diagnostics(BASE.replace("n < 3", "count < 3")) == [("E302", 15, 46)]


def test_keys_of_other_tools_point_at_variables_and_actions() -> None:
    with pytest.raises(MachineError) as caught:
        load_machine_text(BASE.replace("actions: n = n + 1", "effect: n = n + 1"))
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == "E102"
    assert "actions:" in (diagnostic.hint or "")
