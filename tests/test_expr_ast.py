"""fsm_engine.expr.ast: the guard nodes are frozen values; walk, children and the queries over a
guard (names read, number constants, after thresholds) see every node once, in text order."""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given

from fsm_engine.expr.ast import (
    After,
    BoolOp,
    Compare,
    Edge,
    Guard,
    Name,
    Not,
    Span,
    after_thresholds,
    children,
    edge_names,
    number_constants,
    referenced_names,
    walk,
)
from fsm_engine.expr.parser import parse_guard
from tests.expr_strategies import guards


def pre_order(node: Guard) -> list[Guard]:
    """The obvious recursive walk that :func:`walk` must equal."""
    return [node, *(sub for child in children(node) for sub in pre_order(child))]


@given(guards())
def test_walk_is_the_depth_first_pre_order_of_the_tree(guard: Guard) -> None:
    walked = list(walk(guard))
    assert walked == pre_order(guard)
    assert walked[0] is guard


def test_children_are_the_direct_sub_guards_left_to_right() -> None:
    guard = parse_guard("not A or B == 1 or after 2s")
    assert isinstance(guard, BoolOp)
    assert guard.op == "or"
    first, second, third = children(guard)
    assert isinstance(first, Not)
    assert children(first) == (Name("A", Span(4, 5)),)
    assert isinstance(second, Compare)
    assert (second.name, second.op, second.value) == ("B", "==", 1)
    assert third == After(2000, Span(19, 27))  # "after 2s" at offset 19
    assert children(third) == ()


def test_referenced_names_are_in_first_use_order_without_repeats() -> None:
    guard = parse_guard("Mode == Fast and (Button or Coin == 1) and not Button and Mode != Slow")
    assert referenced_names(guard) == ("Mode", "Button", "Coin")
    assert referenced_names(parse_guard("after 1s and true")) == ()


def test_edge_names_are_the_rose_and_fell_inputs_in_first_use_order_without_repeats() -> None:
    guard = parse_guard("fell(B) and (A or rose(C)) or not rose(B) and rose(A)")
    assert edge_names(guard) == ("B", "C", "A")
    assert edge_names(parse_guard("A and B > 2")) == ()


@given(guards())
def test_edge_names_see_every_edge_node_of_the_walk(guard: Guard) -> None:
    walked = (sub.name for sub in walk(guard) if isinstance(sub, Edge))
    assert edge_names(guard) == tuple(dict.fromkeys(walked))


def test_number_constants_are_the_distinct_numbers_compared_with_one_name() -> None:
    guard = parse_guard("Sonar < 30 or Sonar >= 12.5 or Sonar == 30 or Other > 99 or Mode == Fast")
    assert number_constants(guard, "Sonar") == (12.5, 30)
    assert number_constants(guard, "Other") == (99,)
    assert number_constants(guard, "Mode") == ()  # an identifier value is no number
    assert number_constants(parse_guard("Flag == true"), "Flag") == ()  # nor is a boolean


def test_after_thresholds_are_distinct_and_ascending_in_ms() -> None:
    guard = parse_guard("after 3s or (after 500ms and A) or after 3000ms or after 0.25s")
    assert after_thresholds(guard) == (250, 500, 3000)
    assert after_thresholds(parse_guard("A")) == ()


def test_nodes_are_frozen_and_compare_by_value() -> None:
    node = parse_guard("A and B")
    assert node == parse_guard("A and B")
    assert node != parse_guard("A  and B")  # spans are part of the value
    assert hash(node) == hash(parse_guard("A and B"))
    with pytest.raises(dataclasses.FrozenInstanceError):
        node.op = "or"  # type: ignore[misc,union-attr]
