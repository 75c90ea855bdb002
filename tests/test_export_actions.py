"""Diagrams, tables and docs pages show a transition's actions after its guard: ``g / a; b``."""

from __future__ import annotations

from fsm_engine import load_machine_text
from fsm_engine.export.dot import render_dot
from fsm_engine.export.graph import from_machine
from fsm_engine.export.markdown import render_csv, transition_table
from fsm_engine.export.mermaid import render_mermaid
from fsm_engine.export.page import build_page
from fsm_engine.export.plantuml import render_plantuml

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
