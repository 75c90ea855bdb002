"""Diagrams checked by the real tools: Graphviz renders them, PlantUML renders them, Mermaid
parses them — for every shipped machine, and for labels full of special characters."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsm_engine import load_machine
from fsm_engine.export.dot import render_dot
from fsm_engine.export.graph import Graph, from_machine
from fsm_engine.export.mermaid import render_mermaid
from fsm_engine.export.plantuml import render_plantuml
from tests.export_tools import (
    MermaidParser,
    graphs,
    render_dot_svg,
    render_plantuml_svgs,
    require_mermaid,
    svg_texts,
)
from tests.machine_texts import pulse, small_machine


@pytest.fixture(scope="module")
def mermaid() -> Iterator[MermaidParser]:
    """The real Mermaid parser, started once for the module."""
    require_mermaid()
    parser = MermaidParser()
    yield parser
    parser.close()


def _expected_texts(graph: Graph) -> list[str]:
    texts = [node.name for node in graph.nodes]
    texts += [line for node in graph.nodes for line in node.output_lines]
    texts += [graph.initial_label] if graph.initial_label else []
    return texts + [edge.label for edge in graph.edges]


def test_dot_svg_shows_every_state_output_and_guard(shipped_machine_path: Path) -> None:
    graph = from_machine(load_machine(shipped_machine_path))
    texts = svg_texts(render_dot_svg(render_dot(graph)))
    for text in _expected_texts(graph):
        assert text in texts


def test_obstacle_avoider_svg_has_six_states_and_seven_guarded_edges(
        obstacle_avoider_path: Path) -> None:
    graph = from_machine(load_machine(obstacle_avoider_path))
    svg = render_dot_svg(render_dot(graph))
    texts = svg_texts(svg)
    assert svg.count(b'class="node"') == 6 + 1  # six states and the initial point
    assert svg.count(b'class="edge"') == 7 + 1  # seven transitions and the initial arrow
    assert {"1. after 0.5s and Rnd_num_generator == 1",
            "2. after 0.5s and Rnd_num_generator == 0"} <= set(texts)
    assert b'stroke-width="2"' in svg  # the initial state's bold border


@settings(max_examples=40)
@given(graphs())
def test_dot_round_trips_any_label(graph: Graph) -> None:
    texts = svg_texts(render_dot_svg(render_dot(graph)))
    for text in _expected_texts(graph):
        assert text in texts


def test_mermaid_parses_every_shipped_machine(shipped_machine_path: Path,
                                              mermaid: MermaidParser) -> None:
    graph = from_machine(load_machine(shipped_machine_path))
    result = mermaid.parse(render_mermaid(graph))
    assert result["ok"], result.get("error")
    _assert_mermaid_matches(graph, result)


def _assert_mermaid_matches(graph: Graph, result: dict[str, object]) -> None:
    states = result["states"]
    assert isinstance(states, dict)
    for node in graph.nodes:
        assert states[node.key] == [node.name, *node.output_lines]
    transitions = result["transitions"]
    assert isinstance(transitions, list)
    assert transitions[0] == ["root_start", graph.initial.key, graph.initial_label]
    assert transitions[1:] == [[e.source.key, e.target.key, e.label] for e in graph.edges]


@given(graph=graphs())
def test_mermaid_round_trips_any_label(graph: Graph, mermaid: MermaidParser) -> None:
    result = mermaid.parse(render_mermaid(graph))
    assert result["ok"], result.get("error")
    _assert_mermaid_matches(graph, result)


def test_mermaid_parser_rejects_broken_text(mermaid: MermaidParser) -> None:
    """The checker itself can fail: a broken diagram is reported, not accepted."""
    assert not mermaid.parse("stateDiagram-v2\n    s0 --> : x ; }\n")["ok"]


def _plantuml_lines(graph: Graph, texts: list[str]) -> None:
    for text in _expected_texts(graph):
        assert text in texts, (text, texts)


def test_plantuml_renders_every_shipped_machine_and_random_labels() -> None:
    """One Java start for all: the shipped machines, then a batch of Hypothesis graphs."""
    from tests.paths import SHIPPED_MACHINES

    shipped = [from_machine(load_machine(path)) for path in SHIPPED_MACHINES]
    drawn: list[Graph] = []

    @settings(max_examples=25, database=None)
    @given(graphs())
    def collect(graph: Graph) -> None:
        drawn.append(graph)

    collect()
    batch = shipped + drawn
    for graph, texts in zip(batch, render_plantuml_svgs([render_plantuml(g) for g in batch]),
                            strict=True):
        _plantuml_lines(graph, texts)


@pytest.mark.parametrize("label", ['a "quoted" b', "x: y", "<b>&amp;</b>", "a | b # c",
                                   "ünïcødé ж 名", "--strike-- __u__ ~~w~~ **b** //i//",
                                   "back\\slash \\n", "$x %% '; {}"])
def test_tricky_labels_survive_every_text_format(label: str, mermaid: MermaidParser) -> None:
    graph = _one_state(label)
    assert label in svg_texts(render_dot_svg(render_dot(graph)))
    result = mermaid.parse(render_mermaid(graph))
    assert result["ok"], result.get("error")
    _assert_mermaid_matches(graph, result)


def _one_state(label: str) -> Graph:
    from fsm_engine.export.graph import Edge, Node

    node = Node(key="s0", name=label, outputs=(("out", label),), description="", initial=True)
    edge = Edge(source=node, target=node, guard=label, priority=1, siblings=1, description="")
    return Graph(name=label, description="", nodes=(node,), edges=(edge,))


def test_strategy_draws_the_special_characters() -> None:
    """Guard against a strategy that silently stopped producing what the tests are about."""
    seen: set[str] = set()

    @settings(max_examples=200, database=None, derandomize=True)  # a fixed draw: never flaky
    @given(st.data())
    def draw(data: st.DataObject) -> None:
        seen.update(data.draw(graphs()).name)

    draw()
    assert set('"<>&|#:') <= seen


def test_a_final_state_is_drawn_as_an_end_by_every_tool(mermaid: MermaidParser) -> None:
    machine = small_machine([("A", "B", "Button")], states=("A", "B"), final=("B",))
    graph = from_machine(machine)
    assert [node.final for node in graph.nodes] == [False, True]
    dot = render_dot(graph)
    assert "peripheries=2" in dot
    svg = render_dot_svg(dot)
    final_node = svg.split(b"<title>s1</title>")[1].split(b"</g>")[0]
    assert final_node.count(b"<path") == 2  # B's double border
    result = mermaid.parse(render_mermaid(graph))
    assert result["ok"], result.get("error")
    transitions = result["transitions"]
    assert isinstance(transitions, list)
    assert transitions[-1] == ["s1", "root_end", ""]
    plantuml = render_plantuml(graph)
    assert "s1 --> [*]" in plantuml
    assert render_plantuml_svgs([plantuml])


def test_a_mealy_machine_labels_each_edge_guard_slash_outputs_in_every_tool(
        mermaid: MermaidParser) -> None:
    graph = from_machine(pulse())
    assert [e.label for e in graph.edges] == ["Go / Left=Fwd, Right=Fwd",
                                              "1. after 300ms and Go / Left=Rev",
                                              "2. not Go / Left=Stop, Right=Stop"]
    assert graph.initial_label == "/ Left=Stop, Right=Stop"
    assert all(not node.outputs for node in graph.nodes)
    expected = [*(e.label for e in graph.edges), graph.initial_label]
    dot_texts = svg_texts(render_dot_svg(render_dot(graph)))
    result = mermaid.parse(render_mermaid(graph))
    assert result["ok"], result.get("error")
    _assert_mermaid_matches(graph, result)
    (plantuml_texts,) = render_plantuml_svgs([render_plantuml(graph)])
    for text in expected:
        assert text in dot_texts
        assert text in plantuml_texts
