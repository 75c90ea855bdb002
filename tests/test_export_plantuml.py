"""fsm_engine.export.plantuml: @startuml text, states declared by ASCII key, Creole and markup
characters written as references (tests/test_export_tools.py has PlantUML render it)."""

from __future__ import annotations

import pytest

from fsm_engine import load_machine
from fsm_engine.export.graph import from_machine
from fsm_engine.export.plantuml import escape_plantuml, render_plantuml
from tests.machine_texts import small_machine
from tests.paths import MACHINES


def test_the_robot_as_plantuml_text() -> None:
    text = render_plantuml(from_machine(load_machine(MACHINES / "obstacle_avoider.yaml")))
    lines = text.splitlines()
    assert lines[:3] == ["@startuml", "hide empty description", "left to right direction"]
    assert lines[-1] == "@enduml"
    assert 'state "Move_forward" as s1' in lines
    assert "s1 : Left_motor=Forward" in lines
    assert "[*] --> s0" in lines
    assert "s1 --> s3 : Obstacle_detector" in lines
    assert sum(" --> " in line for line in lines) == 1 + 7


def test_a_final_state_gets_an_arrow_to_the_end() -> None:
    lines = render_plantuml(from_machine(small_machine([("A", "B", "Button")],
                                                       final=("B",)))).splitlines()
    assert lines[-2:] == ["s1 --> [*]", "@enduml"]


@pytest.mark.parametrize(("text", "escaped"), [
    ("Turn_left", "Turn_left"),  # a lone underscore is literal
    ("a__b", "a&#95;&#95;b"),  # a run is Creole underline
    ("a--b", "a&#45;&#45;b"),  # strike-through
    ("x < 1 & y", "x &#60; 1 &#38; y"),
    ("back\\slash", "back\\\\slash"),
    ("$money", "$money"),  # never a reference: PlantUML 1.2020 fails on it
    ("=heading", "&#61;heading"),
    ("-lost", "&#45;lost"),
    ("ÉTAT", "ÉTAT"),
    ('"quoted"', "&#34;quoted&#34;"),
])
def test_markup_characters_are_written_as_references(text: str, escaped: str) -> None:
    assert escape_plantuml(text) == escaped
