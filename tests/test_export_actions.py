"""Diagrams, tables and docs pages show a transition's actions after its guard: ``g / a; b``;
a Mealy transition's outputs join its actions after the one ``/`` (UML's ``guard / effect``)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from fsm_engine import load_machine_text
from fsm_engine.export.dot import render_dot
from fsm_engine.export.graph import from_machine
from fsm_engine.export.markdown import render_csv, transition_table
from fsm_engine.export.mermaid import render_mermaid
from fsm_engine.export.page import build_page
from fsm_engine.export.plantuml import render_plantuml
from tests.export_tools import (
    MermaidParser,
    render_dot_svg,
    render_plantuml_svgs,
    require_mermaid,
    svg_texts,
)

TEXT = """\
format: 1
name: counter
tick: 100ms
initial: Idle
inputs:
  Button: {type: bool, default: 0}
variables:
  attempts: {range: [0, 3], initial: 0, description: tries so far}
outputs:
  Lamp: {values: [Off, On]}
states:
  Idle: {outputs: {Lamp: Off}}
  Busy: {outputs: {Lamp: On}}
transitions:
  - {from: Idle, to: Busy, guard: Button and attempts < 3, actions: attempts = attempts + 1}
  - {from: Idle, to: Idle, guard: after 5s, actions: [attempts = 0]}
  - {from: Busy, to: Idle, guard: not Button}
"""


def test_the_graph_edge_is_labelled_guard_slash_actions() -> None:
    graph = from_machine(load_machine_text(TEXT))
    assert [edge.label for edge in graph.edges] == [
        "1. Button and attempts < 3 / attempts = attempts + 1",
        "2. after 5s / attempts = 0",
        "not Button",
    ]


def test_every_renderer_draws_the_actions_on_the_edge() -> None:
    graph = from_machine(load_machine_text(TEXT))
    assert "Button and attempts &lt; 3 / attempts = attempts + 1" in render_dot(graph)
    assert "after 5s / attempts = 0" in render_mermaid(graph)
    plantuml = render_plantuml(graph)
    assert "after 5s &#47; attempts = 0" in plantuml or "after 5s / attempts = 0" in plantuml


def test_the_transition_table_rule_has_the_actions() -> None:
    table = transition_table(load_machine_text(TEXT))
    assert render_csv(table).splitlines()[1:3] == [
        "Idle,Busy,Button and attempts < 3 / attempts = attempts + 1",
        "Idle,Idle,after 5s / attempts = 0"]


def test_the_docs_page_lists_the_variables_and_explains_the_slash() -> None:
    page = build_page(load_machine_text(TEXT), "counter", "counter.yaml").markdown
    assert "| attempts | 0 to 3 | 0 | tries so far |" in page
    assert "## Inputs, variables, random sources and outputs" in page
    assert "actions (after the `/`) run when it fires" in page


# A Mealy counter: a transition with actions and outputs, one with outputs only, one with
# actions only.
MEALY = """\
format: 1
name: mealy_counter
kind: mealy
tick: 100ms
initial: Idle
inputs:
  Button: {type: bool, default: 0}
variables:
  presses: {range: [0, 3], initial: 0}
outputs:
  Lamp: {values: [Off, On]}
  Horn: {values: [Quiet, Loud]}
initial_outputs: {Lamp: Off, Horn: Quiet}
states:
  Idle: {}
  Busy: {}
transitions:
  - {from: Idle, to: Busy, guard: Button and presses < 3,
     actions: [presses = presses + 1, presses = presses * 1], outputs: {Lamp: On, Horn: Loud}}
  - {from: Idle, to: Idle, guard: after 5s, actions: presses = 0}
  - {from: Busy, to: Idle, guard: not Button, outputs: {Lamp: Off}}
"""
MEALY_LABELS = [
    "1. Button and presses < 3 / presses = presses + 1; presses = presses * 1; Lamp=On, Horn=Loud",
    "2. after 5s / presses = 0",
    "not Button / Lamp=Off",
]


def test_a_mealy_edge_has_one_slash_before_its_actions_and_outputs() -> None:
    graph = from_machine(load_machine_text(MEALY))
    assert [edge.label for edge in graph.edges] == MEALY_LABELS
    assert all(edge.label.count(" / ") == 1 for edge in graph.edges)


@pytest.fixture(scope="module")
def mermaid() -> Iterator[MermaidParser]:
    """The real Mermaid parser, started once for the module."""
    require_mermaid()
    parser = MermaidParser()
    yield parser
    parser.close()


def test_every_tool_draws_the_mealy_effect_after_one_slash(mermaid: MermaidParser) -> None:
    """Graphviz and PlantUML render the labels as they are, and the real Mermaid parser reads
    them back."""
    graph = from_machine(load_machine_text(MEALY))
    result = mermaid.parse(render_mermaid(graph))
    assert result["ok"], result.get("error")
    transitions = result["transitions"]
    assert isinstance(transitions, list)
    assert [label for _, _, label in transitions[1:]] == MEALY_LABELS
    (plantuml_texts,) = render_plantuml_svgs([render_plantuml(graph)])
    dot_texts = svg_texts(render_dot_svg(render_dot(graph)))
    for label in MEALY_LABELS:
        assert label in dot_texts
        assert label in plantuml_texts


def test_a_mealy_table_has_one_slash_and_the_outputs_in_their_columns() -> None:
    table = transition_table(load_machine_text(MEALY))
    assert render_csv(table).splitlines() == [
        "From state,To state,Rule,Lamp,Horn",
        "Idle,Busy,Button and presses < 3 / presses = presses + 1; presses = presses * 1,On,Loud",
        "Idle,Idle,after 5s / presses = 0,,",
        "Busy,Idle,not Button,Off,"]
