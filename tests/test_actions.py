"""fsm_engine.actions: the reference reading of S21-S22 and its VariableRangeError."""

from __future__ import annotations

import pickle

import pytest

from fsm_engine import RunError, load_machine_text
from fsm_engine.actions import VariableRangeError, range_message, run_actions

TEXT = """\
format: 1
name: counter
tick: 100ms
initial: A
variables:
  n: {range: [0, 3], initial: 0}
  m: {range: [-4, 4], initial: 2}
states:
  A: {}
transitions:
  - {from: A, to: A, guard: true, actions: [m = n, n = n + 2, m = m - n]}
  - {from: A, to: A, guard: false}
"""


def test_actions_run_in_order_each_seeing_the_ones_before() -> None:
    machine = load_machine_text(TEXT)
    first, plain = machine.transitions
    assert run_actions(machine, first, {"n": 1, "m": 0}, 1) == {"n": 3, "m": -2}
    # No actions: every variable as it was, in a new dict.
    values = {"n": 1, "m": 0}
    after = run_actions(machine, plain, values, 1)
    assert after == values
    assert after is not values


def test_a_value_outside_the_range_raises_and_names_everything() -> None:
    machine = load_machine_text(TEXT)
    first = machine.transitions[0]
    with pytest.raises(VariableRangeError) as caught:
        run_actions(machine, first, {"n": 2, "m": 0}, 7)
    error = caught.value
    assert isinstance(error, RunError)
    assert (error.tick, error.action, error.value, error.transition) == (7, 1, 4, first)
    assert str(error) == range_message(7, first, 1, 4, 0, 3) == (
        "tick 7: E521 transition A -> A (action 'n = n + 2') would set n to 4, outside its "
        "range [0, 3]")


def test_the_error_survives_pickling() -> None:
    machine = load_machine_text(TEXT)
    with pytest.raises(VariableRangeError) as caught:
        run_actions(machine, machine.transitions[0], {"n": 3, "m": 0}, 2)
    again = pickle.loads(pickle.dumps(caught.value))  # noqa: S301 - bytes we just made
    assert str(again) == str(caught.value)
    assert (again.tick, again.action, again.value) == (2, 1, 5)
