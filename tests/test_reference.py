"""fsm_engine.reference: the slow, literal tick of docs/semantics.md, and what a CSV script's
ticks read, on small machines whose every tick is worked out by hand here (tests/test_compiled.py
proves the fast tick and the CSV reader equal to them)."""

from __future__ import annotations

import pytest

from fsm_engine import load_machine_text
from fsm_engine.errors import ProviderError, RunError
from fsm_engine.model import RandomSource, RawValue
from fsm_engine.reference import (
    reference_initial_snapshot,
    reference_script_answers,
    reference_step,
)
from fsm_engine.snapshot import TickInputs
from tests.machine_texts import small_machine


def never(source: RandomSource) -> RawValue:
    raise AssertionError(f"{source.name} must not be drawn")


def test_tick_0_is_the_initial_state_with_default_inputs_and_no_draws() -> None:
    machine = small_machine([("A", "B", "Button")])
    first = reference_initial_snapshot(machine)
    assert (first.tick, first.time_ms, first.state, first.time_in_state_ms) == (0, 0, "A", 0)
    assert dict(first.outputs) == {"Lamp": "Off"}
    assert dict(first.raw_inputs) == {"Button": 0, "Mode": "Slow"}
    assert dict(first.draws) == {}
    assert first.fired is None
    assert first.final is False


def test_a_tick_without_a_holding_guard_keeps_the_state_and_counts_time() -> None:
    machine = small_machine([("A", "B", "Button")], tick="250ms")
    after = reference_step(machine, reference_initial_snapshot(machine), TickInputs({}, never))
    assert (after.tick, after.time_ms, after.state, after.time_in_state_ms) == (1, 250, "A", 250)
    assert after.fired is None


def test_the_first_holding_transition_in_file_order_fires_and_resets_time() -> None:
    # The third guard would draw Coin (and `never` fail): it is not reached.
    machine = small_machine([("A", "C", "Mode == Fast"), ("A", "B", "Button"),
                             ("A", "C", "Coin == 1")])
    after = reference_step(machine, reference_initial_snapshot(machine),
                           TickInputs({"Button": 1}, never))
    assert after.state == "B"
    assert after.fired is machine.transitions[1]
    assert after.time_in_state_ms == 0
    assert dict(after.outputs) == {"Lamp": "On"}  # the outputs of the state entered


def test_an_input_left_out_keeps_its_raw_value() -> None:
    machine = small_machine([("B", "A", "not Button")], initial="B")
    one = reference_step(machine, reference_initial_snapshot(machine),
                         TickInputs({"Button": 1}, never))
    two = reference_step(machine, one, TickInputs({}, never))
    assert dict(two.raw_inputs) == {"Button": 1, "Mode": "Slow"}
    assert two.state == "B"


def test_a_random_source_is_drawn_once_per_tick_only_when_a_guard_reads_it() -> None:
    machine = small_machine([("A", "B", "Button and Coin == 1"), ("A", "C", "Coin == 0")])
    drawn: list[str] = []

    def draw(source: RandomSource) -> RawValue:
        drawn.append(source.name)
        return 0

    after = reference_step(machine, reference_initial_snapshot(machine), TickInputs({}, draw))
    # Button is false, so the first guard stops before Coin; the second draws it, once.
    assert drawn == ["Coin"]
    assert dict(after.draws) == {"Coin": 0}
    assert after.state == "C"


def test_entering_a_final_state_marks_the_snapshot_and_stepping_it_again_fails() -> None:
    machine = small_machine([("A", "B", "Button")], final=("B",))
    last = reference_step(machine, reference_initial_snapshot(machine),
                          TickInputs({"Button": 1}, never))
    assert last.final is True
    with pytest.raises(RunError, match="final"):
        reference_step(machine, last, TickInputs({}, never))


@pytest.mark.parametrize(("raw", "message"), [
    ({"Nope": 1}, "unknown input 'Nope'"),
    ({"Button": 2}, "returned 2 for Button"),
    ({"Button": True}, "returned True for Button"),  # the type counts: True is not 1
    ({"Mode": "Medium"}, "returned 'Medium' for Mode"),
])
def test_readings_outside_the_declared_inputs_stop_the_run(raw: dict[str, RawValue],
                                                           message: str) -> None:
    machine = small_machine([("A", "B", "Button")])
    with pytest.raises(ProviderError, match=message) as caught:
        reference_step(machine, reference_initial_snapshot(machine), TickInputs(raw, never))
    assert (caught.value.provider, caught.value.tick) == ("inputs", 1)


def test_readings_that_are_no_mapping_stop_the_run() -> None:
    machine = small_machine([("A", "B", "Button")])
    with pytest.raises(ProviderError, match="not a mapping"):
        reference_step(machine, reference_initial_snapshot(machine),
                       TickInputs(None, never))  # type: ignore[arg-type]


@pytest.mark.parametrize(("draw", "message"), [
    (lambda source: 2, "drew 2 for Coin"),
    (lambda source: True, "drew True for Coin"),
    (lambda source: 1 / 0, "drawing Coin raised ZeroDivisionError"),
])
def test_a_draw_outside_the_domain_or_that_raises_stops_the_run(draw: object,
                                                                message: str) -> None:
    machine = small_machine([("A", "B", "Coin == 1")])
    with pytest.raises(ProviderError, match=message) as caught:
        reference_step(machine, reference_initial_snapshot(machine),
                       TickInputs({}, draw))  # type: ignore[arg-type]
    assert caught.value.provider == "random"


LATCHED = """\
format: 1
name: m
tick: 100ms
initial: A
inputs:
  Button: {type: bool, latched: true, default: 0,
           encoding: [{raw: 0, value: false}, {raw: 1, value: true}, {raw: 2, value: true}]}
  Plain: {type: bool, default: 1}
outputs:
  Lamp: {values: [Off, On]}
states:
  A: {outputs: {Lamp: Off}}
transitions: []
"""


def test_script_answers_hold_each_row_and_latch_the_last_true_row_since_the_tick_before() -> None:
    """S15: before any row, the default; an input a row leaves out keeps its value. S18: rows
    at or before tick 1 count for it; of several true rows between two ticks, the last one's raw
    value, even when a false row follows before the tick; a row on a tick belongs to it; the
    tick after reads the script again. A plain input is never latched."""
    machine = load_machine_text(LATCHED, "m.yaml")
    rows: list[tuple[int, dict[str, RawValue]]] = [
        (0, {"Button": 1}), (50, {"Button": 0, "Plain": 0}),  # tick 1 (100 ms)
        (230, {"Button": 2}), (250, {"Button": 1}), (270, {"Button": 0}),  # tick 3 (300 ms)
        (400, {"Button": 2}), (420, {"Button": 0}),  # on tick 4, then released
        (520, {"Plain": 1}), (560, {"Plain": 0})]  # tick 6: a plain press is not latched
    answers = reference_script_answers(machine, rows, 7)
    assert [a["Button"] for a in answers] == [1, 0, 1, 2, 0, 0, 0]
    assert [a["Plain"] for a in answers] == [0, 0, 0, 0, 0, 0, 0]
    assert reference_script_answers(machine, [], 2) == [{"Button": 0, "Plain": 1}] * 2
