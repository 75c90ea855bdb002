"""fsm_engine.export.graph: the neutral graph every renderer draws — nodes in declared order with
their outputs, edges in file order with priorities among siblings, labels on one line."""

from __future__ import annotations

import pytest

from fsm_engine import load_machine, load_machine_text
from fsm_engine.export.graph import Graph, from_machine, one_line
from tests.machine_texts import TEMPLATE
from tests.paths import MACHINES


@pytest.fixture(scope="module")
def graph() -> Graph:
    return from_machine(load_machine(MACHINES / "obstacle_avoider.yaml"))


def test_nodes_follow_the_declared_states_with_short_ascii_keys(graph: Graph) -> None:
    assert [node.name for node in graph.nodes] == [
        "Start", "Move_forward", "Move_back", "Obstacle", "Turn_left", "Turn_right"]
    assert [node.key for node in graph.nodes] == [f"s{i}" for i in range(6)]
    assert graph.initial.name == "Start"
    assert [node.initial for node in graph.nodes].count(True) == 1


def test_a_node_lists_its_outputs_in_declared_output_order(graph: Graph) -> None:
    turn_left = graph.nodes[4]
    assert turn_left.outputs == (("Left_motor", "Reverse"), ("Right_motor", "Forward"))
    assert turn_left.output_lines == ("Left_motor=Reverse", "Right_motor=Forward")
    assert graph.nodes[3].description == "robot has detected an obstacle"


def test_edges_keep_file_order_and_number_siblings_by_priority(graph: Graph) -> None:
    leaving = [edge for edge in graph.edges if edge.source.name == "Move_back"]
    assert [(e.target.name, e.priority, e.siblings) for e in leaving] == [
        ("Turn_left", 1, 2), ("Turn_right", 2, 2)]
    assert leaving[1].label == "2. after 0.5s and Rnd_num_generator == 0"
    lone = next(edge for edge in graph.edges if edge.source.name == "Start")
    assert (lone.priority, lone.siblings, lone.label) == (1, 1, "after 3s")
    assert len(graph.edges) == 7


def test_multi_line_guards_and_descriptions_are_drawn_on_one_line() -> None:
    text = TEMPLATE.format(
        name="wrapped", tick="100ms", initial="A",
        states="  A: {outputs: {Lamp: Off}, description: \"two\\n  lines\"}\n"
               "  B: {outputs: {Lamp: On}}",
        transitions="  - from: A\n    to: B\n    guard: >-\n      Button and\n      Mode == Fast")
    graph = from_machine(load_machine_text(text))
    assert graph.edges[0].guard == "Button and Mode == Fast"
    assert graph.nodes[0].description == "two lines"


@pytest.mark.parametrize(("text", "flat"), [
    ("a\n b\t\tc ", "a b c"), ("  ", ""), ("one", "one"), ("x\r\ny", "x y")])
def test_one_line_collapses_every_run_of_whitespace(text: str, flat: str) -> None:
    assert one_line(text) == flat
