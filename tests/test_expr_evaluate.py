"""Guard evaluation: evaluate() is the reference, compile_guard() must agree with it exactly."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import pytest
from hypothesis import given
from hypothesis import strategies as st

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
    Span,
)
from fsm_engine.expr.evaluate import TickView, compile_guard, evaluate, same_value
from fsm_engine.expr.parser import parse_guard
from tests.expr_strategies import guards

RANDOM = frozenset({"r", "s"})
INPUTS = ("a", "b", "c")
POOL: tuple[LiteralValue, ...] = (True, False, 0, 1, 2, -1, "X", "Y")


@dataclass
class FakeView:
    """A TickView that records every draw, in order (no caching, so repeats show)."""

    time_in_state_ms: int = 0
    inputs: Mapping[str, bool | int | str] = field(default_factory=dict)
    draws: Mapping[str, bool | int | str] = field(default_factory=dict)
    log: list[str] = field(default_factory=list)
    previous: Mapping[str, bool | int | str] = field(default_factory=dict)

    def draw(self, name: str) -> bool | int | str:
        self.log.append(name)
        return self.draws[name]


def _typed_view_is_a_tick_view() -> TickView:
    """Typing-only check: the fake satisfies the Protocol (mypy checks this assignment)."""
    return FakeView()


Evaluator = Callable[[Guard, FakeView], bool]


def _eval(guard: Guard, view: FakeView) -> bool:
    return evaluate(guard, view, RANDOM)


def _compiled(guard: Guard, view: FakeView) -> bool:
    return compile_guard(guard, RANDOM)(view)


BOTH = pytest.mark.parametrize("run", [_eval, _compiled], ids=["evaluate", "compiled"])


def run_text(run: Evaluator, text: str, **view: object) -> tuple[bool, list[str]]:
    fake = FakeView(**view)  # type: ignore[arg-type]
    result = run(parse_guard(text), fake)
    assert type(result) is bool
    return result, fake.log


# -- semantics of each node ----------------------------------------------------------------


@BOTH
@pytest.mark.parametrize(("ms", "expected"), [(499, False), (500, True), (501, True)])
def test_after_holds_once_time_in_state_reaches_the_threshold(
    run: Evaluator, ms: int, expected: bool
) -> None:
    assert run_text(run, "after 0.5s", time_in_state_ms=ms)[0] is expected


@BOTH
def test_constants(run: Evaluator) -> None:
    assert run_text(run, "true")[0] is True
    assert run_text(run, "false")[0] is False


@BOTH
@pytest.mark.parametrize(("value", "expected"), [(True, True), (False, False), (1, False)])
def test_bare_name_holds_only_when_the_input_is_true(
    run: Evaluator, value: LiteralValue, expected: bool
) -> None:
    assert run_text(run, "a", inputs={"a": value})[0] is expected
    assert run_text(run, "not a", inputs={"a": value})[0] is (not expected)


@BOTH
@pytest.mark.parametrize(
    ("text", "value", "expected"),
    [
        ("a == true", True, True),
        ("a == true", 1, False),
        ("a == false", 0, False),
        ("a == 1", True, False),
        ("a == 0", False, False),
        ("a != 1", True, True),
        ("a == 1", 1, True),
        ("a == -1", -1, True),
        ("a == X", "X", True),
        ("a == X", "Y", False),
        ("a != X", "Y", True),
        ("a == 1", "1", False),
        ("a != true", 1, True),
    ],
)
def test_comparison_is_type_safe(
    run: Evaluator, text: str, value: LiteralValue, expected: bool
) -> None:
    """1 never equals true, nor '1' equals 1, for inputs and random sources alike."""
    assert run_text(run, text, inputs={"a": value})[0] is expected
    random_text = text.replace("a ", "r ", 1)
    assert run_text(run, random_text, draws={"r": value})[0] is expected
    assert run_text(run, f"not ({text})", inputs={"a": value})[0] is (not expected)


@BOTH
def test_names_in_random_names_are_drawn_other_names_are_inputs(run: Evaluator) -> None:
    result, log = run_text(run, "a and r == 1", inputs={"a": True}, draws={"r": 1})
    assert (result, log) == (True, ["r"])


# -- short-circuit and draw order ------------------------------------------------------------


@BOTH
def test_and_stops_at_the_first_false_operand(run: Evaluator) -> None:
    result, log = run_text(run, "r == 0 and s == 0", draws={"r": 1, "s": 0})
    assert (result, log) == (False, ["r"])


@BOTH
def test_or_stops_at_the_first_true_operand(run: Evaluator) -> None:
    result, log = run_text(run, "r == 1 or s == 0", draws={"r": 1, "s": 0})
    assert (result, log) == (True, ["r"])


@BOTH
def test_random_source_is_not_drawn_before_time_is_up(run: Evaluator) -> None:
    _, log = run_text(run, "after 0.5s and r == 1", time_in_state_ms=100, draws={"r": 1})
    assert log == []
    _, log = run_text(run, "after 0.5s and r == 1", time_in_state_ms=500, draws={"r": 1})
    assert log == ["r"]


@BOTH
def test_draws_happen_left_to_right_and_each_time_reached(run: Evaluator) -> None:
    """The evaluator does not cache; the caller's view does."""
    _, log = run_text(run, "s == 9 or r == 9 or s == 9 or r == 9", draws={"r": 0, "s": 0})
    assert log == ["s", "r", "s", "r"]


@BOTH
def test_long_chains_short_circuit(run: Evaluator) -> None:
    text = " and ".join(["true"] * 3 + ["r == 0"] + ["s == 0"] * 3)
    _, log = run_text(run, text, draws={"r": 1, "s": 0})
    assert log == ["r"]
    text = " or ".join(["false"] * 3 + ["r == 1"] + ["s == 0"] * 3)
    _, log = run_text(run, text, draws={"r": 1, "s": 0})
    assert log == ["r"]


@BOTH
def test_nested_short_circuit(run: Evaluator) -> None:
    _, log = run_text(run, "(r == 1 or s == 1) and not (s == 0 and r == 0)", draws={"r": 1, "s": 0})
    assert log == ["r", "s", "r"]


# -- the two evaluators agree ----------------------------------------------------------------


def oracle(node: Guard, view: FakeView) -> bool:
    """An independent, plainly recursive statement of the semantics."""
    if isinstance(node, After):
        return view.time_in_state_ms >= node.ms
    if isinstance(node, Const):
        return node.value
    if isinstance(node, Name | Compare):
        value = view.draw(node.name) if node.name in RANDOM else view.inputs[node.name]
        if isinstance(node, Name):
            return value is True
        equal = type(value) is type(node.value) and value == node.value
        return equal if node.op == "==" else not equal
    if isinstance(node, Edge):  # S30: true now, false before (rose); the other way (fell)
        now, before = view.inputs[node.name], view.previous[node.name]
        return (now is True and before is False) if node.op == "rose" else (
            now is False and before is True)
    if isinstance(node, Not):
        return not oracle(node.operand, view)
    for operand in node.operands:
        if oracle(operand, view) is (node.op == "or"):
            return node.op == "or"
    return node.op == "and"


names = st.sampled_from([*INPUTS, *sorted(RANDOM)])
views = st.builds(
    FakeView,
    time_in_state_ms=st.integers(0, 4000),
    inputs=st.fixed_dictionaries({n: st.sampled_from(POOL) for n in INPUTS}),
    draws=st.fixed_dictionaries({n: st.sampled_from(POOL) for n in sorted(RANDOM)}),
    previous=st.fixed_dictionaries({n: st.sampled_from(POOL) for n in INPUTS}),
)
small_guards = guards(names=names, vals=st.sampled_from(POOL), max_leaves=12,
                      edge_names=st.sampled_from(INPUTS)).map(
    # Keep thresholds near the view's times so both outcomes of 'after' happen.
    lambda g: parse_guard(_small_times(g))
)


def _small_times(guard: Guard) -> str:
    from fsm_engine.expr.render import to_text

    return to_text(_clamp(guard))


def _clamp(node: Guard) -> Guard:
    if isinstance(node, After):
        return After(node.ms % 4000, node.span)
    if isinstance(node, Not):
        return Not(_clamp(node.operand), node.span)
    if isinstance(node, BoolOp):
        return BoolOp(node.op, tuple(_clamp(op) for op in node.operands), node.span)
    return node


def _copy(view: FakeView) -> FakeView:
    return FakeView(view.time_in_state_ms, dict(view.inputs), dict(view.draws),
                    previous=dict(view.previous))


@given(small_guards, views)
def test_evaluate_compiled_and_oracle_agree_on_result_and_draws(
    guard: Guard, view: FakeView
) -> None:
    v1, v2, v3 = _copy(view), _copy(view), _copy(view)
    expected = oracle(guard, v3)
    assert evaluate(guard, v1, RANDOM) is expected
    assert compile_guard(guard, RANDOM)(v2) is expected
    assert v1.log == v2.log == v3.log


@given(small_guards, st.lists(views, min_size=2, max_size=5))
def test_a_compiled_guard_is_reusable_across_ticks(guard: Guard, ticks: list[FakeView]) -> None:
    compiled = compile_guard(guard, RANDOM)
    for view in ticks:
        v1, v2 = _copy(view), _copy(view)
        assert compiled(v1) is evaluate(guard, v2, RANDOM)
        assert v1.log == v2.log


# -- odd inputs ------------------------------------------------------------------------------


def test_same_value_keeps_bools_and_ints_apart() -> None:
    assert same_value(1, 1)
    assert same_value(True, True)
    assert not same_value(1, True)
    assert not same_value(True, 1)
    assert not same_value(0, False)
    assert not same_value("1", 1)


def test_evaluate_handles_hand_built_asts_of_any_depth() -> None:
    node: Guard = Const(True, Span(0, 0))
    for _ in range(10_000):
        node = Not(node, Span(0, 0))
    assert evaluate(node, FakeView(), RANDOM) is True


def test_compile_refuses_absurdly_deep_hand_built_asts() -> None:
    node: Guard = Const(True, Span(0, 0))
    for _ in range(1000):
        node = Not(node, Span(0, 0))
    with pytest.raises(ValueError, match="nested"):
        compile_guard(node, RANDOM)


@BOTH
def test_empty_boolops_are_their_identity(run: Evaluator) -> None:
    assert run(BoolOp("and", (), Span(0, 0)), FakeView()) is True
    assert run(BoolOp("or", (), Span(0, 0)), FakeView()) is False


@BOTH
def test_missing_input_raises_key_error(run: Evaluator) -> None:
    with pytest.raises(KeyError):
        run(parse_guard("a"), FakeView())


def test_compile_fixes_random_names_at_compile_time() -> None:
    names = {"r"}
    compiled = compile_guard(parse_guard("r == 1"), names)
    names.clear()
    view = FakeView(draws={"r": 1})
    assert compiled(view) is True
    assert view.log == ["r"]
