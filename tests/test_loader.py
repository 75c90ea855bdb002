"""The loader: the shipped machine as the spec says, and every diagnostic with its place."""

from __future__ import annotations

from pathlib import Path

import pytest

from fsm_engine.errors import Diagnostic, MachineError
from fsm_engine.expr.ast import After, BoolOp
from fsm_engine.expr.parser import parse_guard
from fsm_engine.loader import load_machine, load_machine_text
from tests.paths import ROOT

# Small valid machine; tests break one thing at a time with `replace`.
BASE = """\
format: 1
name: lamp
tick: 100ms
initial: Off
inputs:
  Switch: {type: bool, default: 0}
  Mode: {type: enum, values: [on, off, auto], default: auto}
random:
  Coin: {values: [0, 1], disabled: 0}
outputs:
  Lamp: {values: [Dark, Lit]}
states:
  Off: {outputs: {Lamp: Dark}}
  On: {outputs: {Lamp: Lit}}
transitions:
  - {from: Off, to: On, guard: Switch and Mode != off}
  - {from: On, to: Off, guard: not Switch or Coin == 1}
"""


def diagnostics(text: str, source: str = "m.yaml") -> list[Diagnostic]:
    with pytest.raises(MachineError) as caught:
        load_machine_text(text, source)
    return list(caught.value.diagnostics)


def one(text: str) -> Diagnostic:
    found = diagnostics(text)
    assert len(found) == 1, [str(d) for d in found]
    return found[0]


def at(diagnostic: Diagnostic) -> tuple[str, int | None, int | None]:
    return (diagnostic.code, diagnostic.location.line, diagnostic.location.col)


def spot(code: str, text: str, needle: str, after: str = "") -> tuple[str, int, int]:
    """``(code, line, col)`` of the first ``needle`` in ``text`` that follows ``after``."""
    index = text.index(needle, text.index(after) + len(after) if after else 0)
    line = text.count("\n", 0, index) + 1
    return (code, line, index - (text.rfind("\n", 0, index) + 1) + 1)


# --- the shipped machine ---------------------------------------------------------------------


def test_obstacle_avoider_is_the_spec_machine(obstacle_avoider_path: Path) -> None:
    machine = load_machine(obstacle_avoider_path)
    assert machine.name == "obstacle_avoider"
    assert machine.tick_ms == 100
    assert machine.initial == "Start"
    # The spec's output table, with its repeated Move_back row once and 'Froward' as Forward.
    assert {s.name: dict(s.outputs) for s in machine.states} == {
        "Start": {"Left_motor": "Stop", "Right_motor": "Stop"},
        "Move_forward": {"Left_motor": "Forward", "Right_motor": "Forward"},
        "Move_back": {"Left_motor": "Reverse", "Right_motor": "Reverse"},
        "Obstacle": {"Left_motor": "Stop", "Right_motor": "Stop"},
        "Turn_left": {"Left_motor": "Reverse", "Right_motor": "Forward"},
        "Turn_right": {"Left_motor": "Forward", "Right_motor": "Reverse"},
    }
    assert [o.name for o in machine.outputs] == ["Left_motor", "Right_motor"]
    assert all(o.values == ("Stop", "Forward", "Reverse") for o in machine.outputs)
    assert [(t.source, t.target) for t in machine.transitions] == [
        ("Start", "Move_forward"),
        ("Move_forward", "Obstacle"),
        ("Obstacle", "Move_back"),
        ("Move_back", "Turn_left"),
        ("Move_back", "Turn_right"),
        ("Turn_left", "Move_forward"),
        ("Turn_right", "Move_forward"),
    ]
    assert [t.index for t in machine.transitions] == list(range(7))
    detector = machine.input("Obstacle_detector")
    assert (detector.type, detector.default) == ("bool", 1)
    assert detector.decode(0) is True  # active low: raw 0 = obstacle detected
    assert detector.decode(1) is False
    rng = machine.random_source("Rnd_num_generator")
    assert (rng.values, rng.disabled) == ((0, 1), 0)
    assert machine.safe_outputs == {"Left_motor": "Stop", "Right_motor": "Stop"}
    first = machine.transitions[0].guard
    assert isinstance(first, After)
    assert first.ms == 3000
    assert isinstance(machine.transitions[3].guard, BoolOp)


def test_shipped_machines_load(shipped_machine_path: Path) -> None:
    assert load_machine(shipped_machine_path).states


def test_locations_point_into_the_file(obstacle_avoider_path: Path) -> None:
    machine = load_machine(str(obstacle_avoider_path))
    lines = obstacle_avoider_path.read_text(encoding="utf-8").splitlines()
    for transition in machine.transitions:
        where = transition.guard_location
        assert where is not None
        assert where.file == str(obstacle_avoider_path)
        assert where.line is not None
        assert where.col is not None
        line = lines[where.line - 1]
        assert line[where.col - 1 :].startswith(transition.guard_text)
        assert transition.location is not None
        assert line[transition.location.col - 1] == "{"  # type: ignore[operator]
    state = machine.state("Turn_left").location
    assert state is not None
    assert lines[state.line - 1][state.col - 1 :].startswith("Turn_left:")  # type: ignore[operator]


def test_yaml_11_booleans_stay_names() -> None:
    text = BASE.replace("[Dark, Lit]", "[Off, On, yes, no]").replace("Lamp: Dark", "Lamp: Off")
    machine = load_machine_text(text.replace("Lamp: Lit", "Lamp: yes"))
    assert machine.state_names == ("Off", "On")
    assert machine.initial == "Off"
    assert machine.output("Lamp").values == ("Off", "On", "yes", "no")
    assert machine.input("Mode").values == ("on", "off", "auto")
    assert dict(machine.state("On").outputs) == {"Lamp": "yes"}


def test_encoding_defaults_are_active_high_bool_and_enum_by_name() -> None:
    machine = load_machine_text(BASE)
    assert machine.input("Switch").encoding == ((0, False), (1, True))
    assert machine.input("Mode").encoding == (("on", "on"), ("off", "off"), ("auto", "auto"))
    assert machine.input("Mode").default == "auto"


def test_guard_description_and_source_are_kept() -> None:
    text = BASE.replace("guard: not Switch or Coin == 1}", "guard: 'true', description: why}")
    machine = load_machine_text(text, "lamp.yaml")
    assert machine.source == "lamp.yaml"
    assert machine.transitions[1].description == "why"
    assert machine.transitions[1].guard_text == "true"


# --- several problems at once ------------------------------------------------------------------

MISSPELLED = """\
format: 1
name: robot
tick: 100ms
initial: Start
outputs:
  Left_motor: {values: [Stop, Forward, Reverse]}
states:
  Start: {outputs: {Left_motor: Stop}}
  Turn_left: {outputs: {Left_motor: Froward}}
transitions:
  - {from: Start, to: Turn_Left, guard: after 3s}
  - {from: Turn_left, to: Start, gaurd: after 1s}
"""


def test_misspelled_machine_reports_every_problem_with_line_and_column() -> None:
    rendered = [str(d) for d in diagnostics(MISSPELLED, "machines/x.yaml")]
    assert rendered == [
        "machines/x.yaml:9:37: E203 output 'Left_motor' has no value 'Froward'"
        " (did you mean 'Forward'?)",
        "machines/x.yaml:11:23: E201 unknown state 'Turn_Left' (did you mean 'Turn_left'?)",
        "machines/x.yaml:12:5: E101 transitions[1] is missing the required property 'guard'"
        " (add guard: 'true' for a transition that always fires)",
        "machines/x.yaml:12:34: E102 unknown property 'gaurd' in transitions[1]"
        " (did you mean 'guard'?)",
    ]


def test_diagnostics_are_sorted_by_line_and_column() -> None:
    found = diagnostics(MISSPELLED)
    keys = [(d.location.line or 0, d.location.col or 0) for d in found]
    assert keys == sorted(keys)


def test_load_machine_names_the_file_as_given(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(MISSPELLED, encoding="utf-8")
    with pytest.raises(MachineError) as caught:
        load_machine(path)
    assert {d.location.file for d in caught.value.diagnostics} == {str(path)}


def test_yaml_problems_come_through_the_loader() -> None:
    assert at(one(BASE + "name: again\n")) == ("E005", 18, 1)


# --- schema diagnostics ------------------------------------------------------------------------


def test_e101_missing_required_at_the_parent() -> None:
    found = one(BASE.replace("tick: 100ms\n", ""))
    assert at(found) == ("E101", 1, 1)
    assert "'tick'" in found.message


def test_e102_unknown_property_at_the_key() -> None:
    text = BASE.replace("  Switch: {type: bool,", "  Switch: {type: bool, colour: red,")
    found = one(text)
    assert at(found) == spot("E102", text, "colour")
    assert found.message == "unknown property 'colour' in inputs.Switch"


def test_e102_values_on_a_bool_input() -> None:
    text = BASE.replace("{type: bool, default: 0}", "{type: bool, values: [a], default: 0}")
    found = one(text)
    assert at(found) == spot("E102", text, "values")
    assert "enum" in (found.hint or "")


def test_e103_wrong_type_with_duration_hint() -> None:
    found = one(BASE.replace("tick: 100ms", "tick: 100"))
    assert at(found) == ("E103", 3, 7)
    assert found.hint == "write 100s or 100ms"


def test_e103_boolean_text_suggests_quoting() -> None:
    """A boolean where text belongs (not a guard: a bare true there is the guard true)."""
    found = one(BASE.replace("name: lamp", "name: true"))
    assert found.code == "E103"
    assert "quote" in (found.hint or "")


def test_e104_value_not_allowed_with_suggestion() -> None:
    text = BASE.replace("type: bool", "type: booll")
    found = one(text)
    assert at(found) == spot("E104", text, "booll")
    assert found.hint == "did you mean 'bool'?"


def test_e104_format_version() -> None:
    assert at(one(BASE.replace("format: 1", "format: 2"))) == ("E104", 1, 9)


def test_e105_duration_pattern_with_hint() -> None:
    found = one(BASE.replace("tick: 100ms", "tick: 3 sec"))
    assert at(found) == ("E105", 3, 7)
    assert found.hint == "write 3s"


def test_e105_duration_hint_is_given_whole() -> None:
    """A hint that itself contains '; ' is not cut at it."""
    found = one(BASE.replace("tick: 100ms", "tick: 2.5 ms"))
    assert found.hint == "durations count whole milliseconds; write e.g. 2ms"


def test_e106_other_schema_errors() -> None:
    text = BASE.replace("[Dark, Lit]", "[Dark, Lit, Dark]")
    found = one(text)
    assert at(found) == spot("E106", text, "[Dark")
    assert "'Dark' more than once" in found.message


def test_schema_errors_and_semantic_errors_together() -> None:
    text = BASE.replace("tick: 100ms", "tick: 3 sec").replace("to: On,", "to: Onn,")
    assert [d.code for d in diagnostics(text)] == ["E105", "E201"]


# --- semantic diagnostics ----------------------------------------------------------------------


def test_e201_unknown_initial_state() -> None:
    found = one(BASE.replace("initial: Off", "initial: of"))
    assert at(found) == ("E201", 4, 10)
    assert found.hint == "did you mean 'Off'?"


def test_e202_unknown_output_at_the_key() -> None:
    text = BASE.replace("On: {outputs: {Lamp: Lit}}", "On: {outputs: {Lamp: Lit, Lmap: Lit}}")
    found = one(text)
    assert at(found) == spot("E202", text, "Lmap")
    assert found.hint == "did you mean 'Lamp'?"


def test_e203_output_value_not_declared() -> None:
    text = BASE.replace("Lamp: Lit}", "Lamp: Lti}")
    assert at(one(text)) == spot("E203", text, "Lti")


def test_e204_state_missing_an_output() -> None:
    text = BASE.replace("[Dark, Lit]}", "[Dark, Lit]}\n  Fan: {values: [Still]}")
    found = diagnostics(text)
    assert [at(d) for d in found] == [
        spot("E204", text, "outputs", after="Off:"),
        spot("E204", text, "outputs", after="On:"),
    ]
    assert "'Fan'" in found[0].message


def test_e204_safe_outputs_missing_one() -> None:
    text = BASE.replace("states:\n", "safe_outputs: {}\nstates:\n")
    assert at(one(text)) == spot("E204", text, "safe_outputs")


def test_e205_duplicate_transition() -> None:
    text = BASE + "  - {from: Off, to: On, guard: Switch  and Mode != off}\n"
    found = one(text)
    assert at(found) == ("E205", 18, 5)
    assert "line 16" in (found.hint or "")


def test_e205_same_source_and_guard_different_target() -> None:
    text = BASE + "  - {from: Off, to: Off, guard: Switch and Mode != off}\n"
    assert at(one(text)) == ("E205", 18, 5)


def test_e205_each_repeat_names_the_first_transition() -> None:
    """A repeat of a repeat still points at the first of them; a same-guard one at the first
    transition that left on that guard (each text is normalised once, however often used)."""
    text = (BASE + "  - {from: Off, to: Off, guard: Switch and Mode != off}\n"
            "  - {from: Off, to: Off, guard: Switch  and  Mode != off}\n"
            "  - {from: Off, to: On, guard: Switch and Mode != off}\n")
    found = diagnostics(text)
    assert [at(d) for d in found] == [("E205", 18, 5), ("E205", 19, 5), ("E205", 20, 5)]
    assert "can never fire: transitions[0]" in found[0].message
    assert "written twice" in found[1].message
    assert "same as transitions[2] at line 18" in (found[1].hint or "")
    assert "written twice" in found[2].message
    assert "line 16" in (found[2].hint or "")


def test_a_transition_from_a_list_is_a_schema_error_only() -> None:
    """A malformed from/to (a list, not hashable) does not stop the reference checks."""
    text = BASE.replace("{from: Off, to: On,", "{from: [Off], to: Nowhere,", 1)
    found = diagnostics(text)
    assert [d.code for d in found] == ["E103", "E201"]
    assert "'Nowhere'" in found[1].message


BOOL_INPUT = "{type: bool, default: 0}"
ENUM_INPUT = "{type: enum, values: [on, off, auto], default: auto}"


@pytest.mark.parametrize(
    ("old", "new", "needle", "after"),
    [
        (
            BOOL_INPUT,
            "{type: bool, encoding: [{raw: 0, value: true}, {raw: 0, value: false}], default: 0}",
            "0",
            "true}, {raw: ",
        ),
        (BOOL_INPUT, "{type: bool, encoding: [{raw: 0, value: true}], default: 0}", "[", ""),
        (BOOL_INPUT, "{type: bool, default: 2}", "2", ""),
        (
            ENUM_INPUT,
            "{type: enum, values: [on, off], encoding: [{raw: 1, value: of}], default: 1}",
            "of}",
            "",
        ),
        (ENUM_INPUT, "{type: enum, values: [on, off, auto], default: Auto}", "Auto", ""),
    ],
)
def test_e206_encoding_problems(old: str, new: str, needle: str, after: str) -> None:
    text = BASE.replace(old, new)
    assert at(one(text)) == spot("E206", text, needle, after=after)


def test_e206_default_given_as_text_suggests_a_number() -> None:
    found = one(BASE.replace("{type: bool, default: 0}", "{type: bool, default: '1'}"))
    assert found.hint == "write 1 without quotes"


def test_e207_random_disabled_and_duplicates() -> None:
    text = BASE.replace("{values: [0, 1], disabled: 0}", "{values: [0, 1, 1], disabled: 2}")
    assert [at(d) for d in diagnostics(text)] == [
        spot("E207", text, "1", after="[0, 1, "),
        spot("E207", text, "2"),
    ]


def test_e208_name_both_input_and_random() -> None:
    text = BASE.replace("  Coin: {", "  Mode: {values: [a], disabled: a}\n  Coin: {")
    assert [at(d) for d in diagnostics(text) if d.code == "E208"] == [
        spot("E208", text, "Mode", after="random:")
    ]


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("  On: {outputs", "  not: {outputs"),
        ("[Dark, Lit]", "[Dark, 2Lit]"),
        ("  Coin: {", "  my-coin: {"),
        ("[on, off, auto]", "[on, off, after]"),
    ],
)
def test_e209_names_a_guard_could_not_use(old: str, new: str) -> None:
    codes = [d.code for d in diagnostics(BASE.replace(old, new))]
    assert "E209" in codes


@pytest.mark.parametrize("tick", ["0ms", "0s", "0.5ms", "0.0001s"])
def test_e210_tick_positive_whole_ms(tick: str) -> None:
    assert at(one(BASE.replace("tick: 100ms", f"tick: {tick}"))) == ("E210", 3, 7)


def test_e210_message_and_hint_of_a_fractional_tick() -> None:
    found = one(BASE.replace("tick: 100ms", "tick: 0.5ms"))
    assert found.message == "tick: bad duration '0.5ms': not a whole number of milliseconds"
    assert found.hint == "durations count whole milliseconds; write e.g. 1ms"


# --- guards ------------------------------------------------------------------------------------


def test_guard_problem_column_in_plain_scalar() -> None:
    text = BASE.replace("Coin == 1}", "Coinn == 1}")
    found = one(text)
    assert at(found) == spot("E302", text, "Coinn")
    assert found.hint == "did you mean 'Coin'?"


def test_guard_problem_column_in_quoted_scalar() -> None:
    text = BASE.replace("not Switch or Coin == 1}", "'not Switch or Coin == 7'}")
    found = one(text)
    assert at(found) == spot("E303", text, "7")


def test_guard_syntax_error_column() -> None:
    text = BASE.replace("Coin == 1}", "Coin = 1}")
    found = one(text)
    assert at(found) == spot("E301", text, "=", after="Coin ")


def test_guard_problem_in_block_scalar_points_at_the_scalar() -> None:
    text = BASE.replace(
        "  - {from: On, to: Off, guard: not Switch or Coin == 1}\n",
        "  - from: On\n    to: Off\n    guard: >-\n      not Switch or\n      Coinn == 1\n",
    )
    found = one(text)
    assert at(found) == spot("E302", text, ">-")
    assert "guard col 15" in found.message


def test_guard_on_malformed_input_is_not_second_guessed() -> None:
    found = one(BASE.replace(ENUM_INPUT, "{type: enum, default: auto}"))
    assert found.code == "E101"


@pytest.mark.parametrize(("where", "key", "says"), [
    ("top", "events", "events by name are not supported"),
    ("state", "entry", "entry and exit actions are not supported"),
    ("state", "on_exit", "entry and exit actions are not supported"),
    ("state", "states", "nested (hierarchical or parallel) states are not supported"),
    ("transition", "event", "events by name are not supported"),
    ("transition", "effect", "write actions: with assignments to variables"),
    ("top", "context", "declare memory under variables:"),
])
def test_constructs_of_other_tools_are_refused_as_not_supported_with_how_to_model_them(
        where: str, key: str, says: str) -> None:
    text = BASE
    if where == "top":
        text = text.replace("tick:", f"{key}: [x]\ntick:", 1)
    elif where == "state":
        text = text.replace("outputs: {Lamp: Dark}", f"outputs: {{Lamp: Dark}}, {key}: x", 1)
    else:
        text = text.replace("guard: ", f"{key}: x, guard: ", 1)
    with pytest.raises(MachineError) as caught:
        load_machine_text(text, "m.yaml")
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == "E102"
    assert f"'{key}'" in diagnostic.message
    assert says in (diagnostic.hint or "")


MEALY_BASE = """\
format: 1
name: lamp
kind: mealy
tick: 100ms
initial: Off
inputs:
  Switch: {type: bool, default: 0}
outputs:
  Lamp: {values: [Dark, Lit]}
initial_outputs: {Lamp: Dark}
states:
  Off: {}
  On: {}
transitions:
  - {from: Off, to: On, guard: Switch, output: {Lamp: Lit}}
  - {from: On, to: Off, guard: not Switch, outputs: {Lamp: Dark}}
"""


@pytest.mark.parametrize("key", ["entry", "on_exit"])
def test_entry_actions_in_a_mealy_machine_are_hinted_at_its_transitions_outputs(key: str) -> None:
    """A Mealy machine's outputs are set by its transitions (S27), not held by its states:
    the hint says to put them there, not in the state's outputs (which it has none of)."""
    diagnostic = one(MEALY_BASE.replace("Off: {}", f"Off: {{{key}: x}}")
                     .replace("output: {", "outputs: {"))
    assert (diagnostic.code, diagnostic.message) == ("E102",
                                                     f"unknown property '{key}' in states.Off")
    hint = diagnostic.hint or ""
    assert hint.startswith("entry and exit actions are not supported: in a Mealy machine")
    assert "outputs of the transitions into the state" in hint
    assert "(Moore)" not in hint


def _misspelt_output_hint(text: str) -> str:
    (diagnostic,) = diagnostics(text)
    assert (diagnostic.code, diagnostic.message) == (
        "E102", "unknown property 'output' in transitions[0]")
    where = diagnostic.location
    assert where is not None
    assert where.line is not None
    assert where.col is not None
    assert text.splitlines()[where.line - 1][where.col - 1:].startswith("output: {")
    return diagnostic.hint or ""


def test_a_mealy_transitions_misspelt_output_key_is_told_to_write_outputs() -> None:
    """Transitions have outputs in a Mealy machine (S27): the hint says the plural, and the
    file written as it says loads."""
    assert _misspelt_output_hint(MEALY_BASE) == (
        "write outputs: (plural), e.g. outputs: {<output>: <value>}")
    fixed = load_machine_text(MEALY_BASE.replace("output: {", "outputs: {"), "m.yaml")
    assert dict(fixed.transitions[0].outputs) == {"Lamp": "Lit"}


def test_a_moore_transitions_output_key_is_told_about_outputs_and_kind_mealy() -> None:
    """In a Moore machine the plural alone would be E221: the hint also says kind: mealy and
    initial_outputs."""
    moore = BASE.replace("Mode != off}", "Mode != off, output: {Lamp: Lit}}")
    assert _misspelt_output_hint(moore) == (
        "write outputs: (plural), e.g. outputs: {<output>: <value>}; outputs on a transition "
        "need a Mealy machine: add kind: mealy and initial_outputs (or set them in the target "
        "state's outputs)")
    assert [d.code for d in diagnostics(moore.replace("output: {", "outputs: {"))] == ["E221"]


ROBOT_TEXT = (ROOT / "machines" / "obstacle_avoider.yaml"
              ).read_text(encoding="utf-8")


def test_the_missing_guard_hint_is_valid_yaml_for_the_schema() -> None:
    """Issue #9: E101's hint for a missing guard, written exactly, loads."""
    text = ROBOT_TEXT.replace(", guard: after 3s}", "}")
    with pytest.raises(MachineError) as caught:
        load_machine_text(text)
    (problem,) = caught.value.diagnostics
    assert problem.code == "E101"
    assert problem.hint == "add guard: 'true' for a transition that always fires"
    written = problem.hint.removeprefix("add ").split(" for ")[0]
    machine = load_machine_text(ROBOT_TEXT.replace(", guard: after 3s}", f", {written}}}"))
    assert machine.transitions[0].guard_text == "true"


@pytest.mark.parametrize(("written", "guard"), [("true", "true"), ("True", "true"),
                                                ("false", "false")])
def test_a_bare_yaml_boolean_guard_is_that_guard(written: str, guard: str) -> None:
    machine = load_machine_text(ROBOT_TEXT.replace("guard: after 3s}", f"guard: {written}}}"))
    assert machine.transitions[0].guard_text == guard
    assert machine.transitions[0].guard == parse_guard(guard)
