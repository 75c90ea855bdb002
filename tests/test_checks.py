"""fsm_engine.checks: the semantic checks run on the plain document, whether or not the schema
passed, report every problem at once, and hand the parsed guards on by transition index.

(Each code's wording and position through ``load_machine`` is in tests/test_loader.py.)
"""

from __future__ import annotations

import pytest

from fsm_engine.checks import (
    MAX_NAME_LENGTH,
    RESERVED_NAMES,
    check_document,
    is_name,
    number_range,
)
from fsm_engine.documents import read_yaml_text
from fsm_engine.expr.ast import Name
from fsm_engine.expr.parser import KEYWORDS

GOOD = """\
format: 1
name: lamp
tick: 100ms
initial: Off_state
inputs:
  Button: {type: bool, default: 0}
outputs:
  Lamp: {values: [Off, On]}
states:
  Off_state: {outputs: {Lamp: Off}}
  On_state: {outputs: {Lamp: On}}
transitions:
  - {from: Off_state, to: On_state, guard: Button}
  - {from: On_state, to: Off_state, guard: not Button}
"""


def codes(text: str) -> list[str]:
    return [d.code for d in check_document(read_yaml_text(text, "m.yaml")).diagnostics]


def test_a_good_document_has_no_diagnostic_and_every_guard_parsed() -> None:
    result = check_document(read_yaml_text(GOOD, "m.yaml"))
    assert result.diagnostics == []
    assert sorted(result.guards) == [0, 1]
    first = result.guards[0]
    assert isinstance(first, Name)
    assert first.name == "Button"


def test_the_checks_run_on_a_document_the_schema_refuses() -> None:
    """`tick: 5` and `states: 3` are the schema's to report; the unknown state is still found."""
    text = GOOD.replace("tick: 100ms", "tick: 5").replace("to: On_state", "to: Onn_state")
    assert codes(text) == ["E201"]
    # `states: 3` is no mapping: no state exists, so both ends are unknown, and `x` names
    # no input; each is reported at its own column.
    broken = "format: 1\nstates: 3\ntransitions: [{from: A, to: B, guard: x}]\n"
    assert [str(d) for d in check_document(read_yaml_text(broken, "m.yaml")).diagnostics] == [
        "m.yaml:3:22: E201 unknown state 'A'", "m.yaml:3:29: E201 unknown state 'B'",
        "m.yaml:3:39: E302 unknown name 'x'"]


def test_every_problem_is_reported_in_one_run() -> None:
    text = (GOOD.replace("to: On_state", "to: Onn_state")
            .replace("Lamp: On}", "Lamp: Onn}")
            .replace("guard: not Button", "guard: not Buton"))
    assert sorted(codes(text)) == ["E201", "E203", "E302"]


def test_a_guard_with_a_problem_is_left_out_of_the_parsed_guards() -> None:
    text = GOOD.replace("guard: not Button", "guard: 'not (Button'")
    result = check_document(read_yaml_text(text, "m.yaml"))
    assert [d.code for d in result.diagnostics] == ["E301"]
    assert sorted(result.guards) == [0]


@pytest.mark.parametrize("name", RESERVED_NAMES)
def test_a_reserved_csv_column_name_is_refused_for_an_input_or_output(name: str) -> None:
    assert codes(GOOD.replace("Button", name)) == ["E211"]
    assert codes(GOOD.replace("Lamp", name)) == ["E211"]


def test_names_equal_after_nfkc_normalisation_are_refused() -> None:
    fullwidth = "\N{FULLWIDTH LATIN CAPITAL LETTER B}utton"  # NFKC: Button
    line = "  Button: {type: bool, default: 0}\n"
    text = GOOD.replace(line, line + line.replace("Button", fullwidth))
    assert codes(text) == ["E212"]


def test_a_final_state_with_transitions_is_refused() -> None:
    text = GOOD.replace("On_state: {outputs: {Lamp: On}}",
                        "On_state: {final: true, outputs: {Lamp: On}}")
    assert codes(text) == ["E213"]


def test_a_name_longer_than_the_limit_is_refused() -> None:
    long = "B" * (MAX_NAME_LENGTH + 1)
    assert "E209" in codes(GOOD.replace("Button", long))
    assert codes(GOOD.replace("Button", "B" * MAX_NAME_LENGTH)) == []


@pytest.mark.parametrize(("value", "expected"), [
    ("Button", True), ("_x1", True), ("1x", False), ("two words", False), ("", False),
    (3, False), (None, False), *[(keyword, False) for keyword in sorted(KEYWORDS)],
])
def test_is_name_accepts_identifiers_that_are_not_keywords(value: object, expected: bool) -> None:
    assert is_name(value) is expected


@pytest.mark.parametrize(("entry", "expected"), [
    ({"range": [0, 400]}, (0, 400)),
    ({"range": [-1.5, 2]}, (-1.5, 2)),
    ({"range": [0]}, None),
    ({"range": [0, "400"]}, None),
    ({"range": [False, True]}, None),  # booleans are no bounds
    ({}, None),
])
def test_number_range_reads_two_numbers_or_nothing(entry: dict[str, object],
                                                    expected: tuple[float, float] | None) -> None:
    assert number_range(entry) == expected
