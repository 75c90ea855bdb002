"""fsm_engine.export.dot: DOT text with HTML-like labels, any name or guard escaped, the initial
and final states marked (tests/test_export_tools.py has Graphviz draw it)."""

from __future__ import annotations

import re

import pytest

from fsm_engine import load_machine
from fsm_engine.export.dot import escape_html_label, render_dot
from fsm_engine.export.graph import Edge, Graph, Node, from_machine
from tests.machine_texts import small_machine
from tests.paths import MACHINES


def test_the_robot_has_one_line_per_node_and_edge_and_an_initial_arrow() -> None:
    text = render_dot(from_machine(load_machine(MACHINES / "obstacle_avoider.yaml")))
    lines = text.splitlines()
    assert lines[0] == 'digraph "obstacle_avoider" {'
    assert lines[-1] == "}"
    assert "  rankdir=TB;" in lines
    assert sum(1 for line in lines if re.match(r"  s\d \[label=", line)) == 6
    assert sum(1 for line in lines if re.match(r"  s\d -> s\d ", line)) == 7
    assert "  __initial -> s0;" in lines
    assert '  s0 [label=<<TABLE BORDER="0" CELLBORDER="0" CELLSPACING="0"><TR><TD><B>Start' \
        "</B></TD></TR><TR><TD>Left_motor=Stop</TD></TR><TR><TD>Right_motor=Stop</TD></TR>" \
        '</TABLE>> penwidth="2"];' in lines
    assert "  s2 -> s4 [label=<1. after 0.5s and Rnd_num_generator == 1>];" in lines


def test_the_text_is_deterministic() -> None:
    graph = from_machine(load_machine(MACHINES / "obstacle_avoider.yaml"))
    assert render_dot(graph) == render_dot(graph)
    assert render_dot(graph).endswith("}\n")


def test_a_final_state_gets_a_double_border() -> None:
    text = render_dot(from_machine(small_machine([("A", "B", "Button")], final=("B",))))
    (line,) = [line for line in text.splitlines() if line.startswith("  s1 [")]
    assert line.endswith(" peripheries=2];")
    assert "peripheries" not in next(line for line in text.splitlines()
                                     if line.startswith("  s0 ["))


@pytest.mark.parametrize(("text", "escaped"), [
    ("a < b & c > d", "a &lt; b &amp; c &gt; d"),
    ("\"quoted\" 'single'", "&quot;quoted&quot; &#39;single&#39;"),
    ("ends]", "ends&#93;"),
    ("back\\slash", "back\\\\slash"),
    ("&lt;", "&amp;lt;"),  # an entity written by the user stays text
])
def test_labels_are_xml_escaped(text: str, escaped: str) -> None:
    assert escape_html_label(text) == escaped


def test_a_hostile_machine_name_cannot_break_out_of_the_graph_id() -> None:
    node = Node("s0", "A", (), "", True)
    graph = Graph('x" { evil } -- <!--', "", (node,), (Edge(node, node, "true", 1, 1, ""),))
    first = render_dot(graph).splitlines()[0]
    assert re.fullmatch(r'digraph "\w+" \{', first), first
    empty = Graph("", "", (node,), ())
    assert render_dot(empty).splitlines()[0] == 'digraph "machine" {'
