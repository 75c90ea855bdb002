"""fsm_engine.export.mermaid: stateDiagram-v2 text, states declared by ASCII key, every unsafe
label character an entity (tests/test_export_tools.py has the real Mermaid parser read it)."""

from __future__ import annotations

import pytest

from fsm_engine import load_machine
from fsm_engine.export.graph import from_machine
from fsm_engine.export.mermaid import escape_mermaid, render_mermaid
from tests.machine_texts import small_machine
from tests.paths import MACHINES


def test_the_robot_as_mermaid_text() -> None:
    lines = render_mermaid(from_machine(load_machine(MACHINES / "obstacle_avoider.yaml")))
    lines_list = lines.splitlines()
    assert lines_list[0] == "stateDiagram-v2"
    assert lines_list[1:4] == ['    state "Start" as s0', "    s0 : Left_motor=Stop",
                               "    s0 : Right_motor=Stop"]
    assert "    [*] --> s0" in lines_list
    assert "    s2 --> s5 : 2. after 0.5s and Rnd_num_generator == 0" in lines_list
    assert sum(" --> " in line for line in lines_list) == 1 + 7
    assert lines.endswith("\n")


def test_a_final_state_gets_an_arrow_to_the_end() -> None:
    lines = render_mermaid(from_machine(small_machine([("A", "B", "Button")],
                                                      final=("B",)))).splitlines()
    assert lines[-1] == "    s1 --> [*]"
    assert "    s0 --> [*]" not in lines


@pytest.mark.parametrize(("text", "escaped"), [
    ("Obstacle_detector", "Obstacle_detector"),
    ("a == 1 and not (b != c)", "a == 1 and not (b != c)"),
    ("x # y; z: w", "x #35; y#59; z#58; w"),
    ('"<&>"', "#34;#60;#38;#62;#34;"),
    ("état Δ → x", "état Δ #8594; x"),  # letters stay, symbols become entities
    ("a|b{c}", "a#124;b#123;c#125;"),
])
def test_labels_keep_safe_characters_and_entity_the_rest(text: str, escaped: str) -> None:
    assert escape_mermaid(text) == escaped
