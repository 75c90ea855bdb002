"""The guard checker: unknown names (E302), values outside a domain (E303), type misuse (E304)."""

from __future__ import annotations

from collections.abc import Mapping

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fsm_engine.expr.ast import Guard
from fsm_engine.expr.check import Symbol, check_guard
from fsm_engine.expr.parser import GuardProblem, parse_guard
from fsm_engine.expr.render import to_text
from tests.expr_strategies import guards

SYMBOLS: Mapping[str, Symbol] = {
    "Obstacle_detector": Symbol("input", "bool", (False, True)),
    "Turn_left": Symbol("input", "bool", (False, True)),
    "Mode": Symbol("input", "enum", ("Idle", "Drive", "Fault")),
    "Rnd_num_generator": Symbol("random", "enum", (0, 1)),
    "Coin": Symbol("random", "enum", ("Heads", "Tails")),
}


def check(text: str) -> list[GuardProblem]:
    return check_guard(parse_guard(text), SYMBOLS)


@pytest.mark.parametrize(
    "text",
    [
        "Obstacle_detector",
        "not Obstacle_detector and after 0.5s",
        "Obstacle_detector == true",
        "Obstacle_detector != false",
        "Mode == Drive",
        "Mode != Fault",
        "Rnd_num_generator == 1",
        "Rnd_num_generator != 0",
        "Coin == Tails",
        "true or false",
    ],
)
def test_valid_guards_have_no_problems(text: str) -> None:
    assert check(text) == []


def test_unknown_name_is_e302_at_the_name() -> None:
    assert check("true and Nothing_here") == [
        GuardProblem("E302", "unknown name 'Nothing_here'", 9, None)
    ]


def test_unknown_name_with_a_case_typo_suggests_the_declared_spelling() -> None:
    [got] = check("after 1s and Turn_Left")
    assert (got.code, got.offset, got.hint) == ("E302", 13, "did you mean 'Turn_left'?")


def test_unknown_name_with_a_spelling_typo_suggests_the_close_name() -> None:
    [got] = check("Obstacle_detecter")
    assert got.hint == "did you mean 'Obstacle_detector'?"


def test_unknown_name_in_a_comparison_points_at_the_name() -> None:
    [got] = check("mode == Drive")
    assert (got.code, got.offset, got.hint) == ("E302", 0, "did you mean 'Mode'?")


def test_unknown_capitalised_keyword_suggests_the_keyword() -> None:
    [got] = check("True")
    assert (got.code, got.hint) == ("E302", "keywords are lower-case: did you mean 'true'?")


def test_value_outside_an_enum_is_e303_at_the_value_with_a_hint() -> None:
    [got] = check("Mode == drive")
    assert got.code == "E303"
    assert got.offset == 8
    assert got.hint == "did you mean 'Drive'?"
    assert got.message == "'drive' is not a value of input 'Mode' (values: Idle, Drive, Fault)"


def test_value_typo_hint_uses_close_matches() -> None:
    [got] = check("Coin == Tials")
    assert (got.code, got.hint) == ("E303", "did you mean 'Tails'?")


def test_integer_outside_a_random_source_is_e303() -> None:
    [got] = check("Rnd_num_generator == 2")
    assert got.code == "E303"
    assert got.offset == 21
    assert "random source 'Rnd_num_generator'" in got.message


def test_true_is_not_the_integer_one() -> None:
    """Python's 1 == True must not make 'true' a value of a [0, 1] random source."""
    [got] = check("Rnd_num_generator == true")
    assert got.code == "E303"


def test_integer_value_is_not_a_same_looking_name() -> None:
    symbols = {"Pick": Symbol("random", "enum", ("A", "B"))}
    [got] = check_guard(parse_guard("Pick == 1"), symbols)
    assert got.code == "E303"


def test_enum_input_alone_is_e304_with_a_compare_hint() -> None:
    [got] = check("Mode")
    assert (got.code, got.offset) == ("E304", 0)
    assert got.hint == "compare it, e.g. 'Mode == Idle'"
    assert "enum input" in got.message


def test_random_source_alone_is_e304() -> None:
    [got] = check("after 1s and not Rnd_num_generator")
    assert (got.code, got.offset) == ("E304", 17)
    assert got.hint == "compare it, e.g. 'Rnd_num_generator == 0'"
    assert "random source" in got.message


def test_bool_input_compared_with_a_number_is_e304() -> None:
    [got] = check("Obstacle_detector == 1")
    assert (got.code, got.offset) == ("E304", 21)


def test_bool_input_compared_with_capitalised_true_hints_the_keyword() -> None:
    [got] = check("Obstacle_detector == True")
    assert (got.code, got.hint) == ("E304", "keywords are lower-case: did you mean 'true'?")


def test_every_problem_is_reported_in_text_order() -> None:
    got = check("Turn_Left or Mode or (Mode == idle and Rnd_num_generator == 5) or Turn_left == 0")
    assert [p.code for p in got] == ["E302", "E304", "E303", "E303", "E304"]
    offsets = [p.offset for p in got]
    assert offsets == sorted(offsets)


def test_no_symbols_makes_every_name_unknown() -> None:
    got = check_guard(parse_guard("a and b == 1 and after 1s"), {})
    assert [(p.code, p.offset, p.hint) for p in got] == [("E302", 0, None), ("E302", 6, None)]


@given(guards(names=st.sampled_from([*sorted(SYMBOLS), "Zz"])))
def test_problem_offsets_are_inside_the_guard_text(guard: Guard) -> None:
    text = to_text(guard)
    for got in check_guard(parse_guard(text), SYMBOLS):
        assert 0 <= got.offset < len(text)
        assert got.code in {"E302", "E303", "E304", "E315", "E316", "E317"}


@pytest.mark.parametrize(("text", "code", "hint"), [
    ("rose(Mode)", "E315", "compare it, e.g. 'Mode == Idle'; to react to a change, use a state "
                           "for each value"),
    ("fell(Coin)", "E316", "fell() reads bool inputs; compare the source instead, e.g. "
                           "'Coin == Heads'"),
    ("rose(Obstacle_detecter)", "E317", "did you mean 'Obstacle_detector'?"),
    ("rose(Zz)", "E317", "the bool inputs are: Obstacle_detector, Turn_left"),
])
def test_an_edge_of_anything_but_a_bool_input_is_refused(text: str, code: str,
                                                         hint: str) -> None:
    (got,) = check(text)
    assert (got.code, got.offset, got.hint) == (code, 5, hint)


def test_an_edge_of_a_bool_input_is_fine() -> None:
    assert check("rose(Obstacle_detector) or fell(Turn_left)") == []
