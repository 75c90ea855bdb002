"""Running a transition's actions: the reference reading of S21-S22 and its one error.

:func:`run_actions` is the slow, obvious semantics (each assignment in order, exact integers,
the range checked after each); the compiled tick (:mod:`fsm_engine.compiled`) generates the
same steps and raises the same :class:`VariableRangeError`, and the analysis explores with
:func:`run_actions` itself. Imports the model, the expression evaluator, the errors and the
codes; never the interpreter, a provider or the CLI.
"""

from __future__ import annotations

from collections.abc import Mapping

from .codes import E521
from .errors import RunError
from .expr.action import evaluate_expression
from .model import Machine, Transition

__all__ = ["VariableRangeError", "range_message", "run_actions"]


def range_message(tick: int, transition: Transition, action: int, value: int,
                  low: int, high: int) -> str:
    """The text of a :class:`VariableRangeError`; generated code prints exactly this."""
    target = transition.actions[action].target
    return (f"tick {tick}: {E521} transition {transition.label} "
            f"(action '{transition.action_texts[action]}') would set {target} to {value}, "
            f"outside its range [{low}, {high}]")


class VariableRangeError(RunError):
    """An action would put a variable outside its range (S22): the run stops at this tick.

    Attributes:
        tick: the tick being computed.
        transition: the transition whose action it is.
        action: the action's position in ``transition.actions``.
        value: the value it computed.
    """

    def __init__(self, tick: int, transition: Transition, action: int, value: int,
                 low: int, high: int) -> None:
        self.tick = tick
        self.transition = transition
        self.action = action
        self.value = value
        super().__init__(range_message(tick, transition, action, value, low, high))

    def __reduce__(self) -> tuple[object, ...]:
        # The transition stays behind (a model object need not pickle); the message names it.
        return (_rebuilt, (str(self), self.tick, self.action, self.value))


def _rebuilt(message: str, tick: int, action: int, value: int) -> VariableRangeError:
    error = VariableRangeError.__new__(VariableRangeError)
    RunError.__init__(error, message)
    error.tick, error.action, error.value = tick, action, value
    error.transition = None  # type: ignore[assignment]
    return error


def run_actions(machine: Machine, transition: Transition, values: Mapping[str, int],
                tick: int) -> dict[str, int]:
    """The valuation after ``transition``'s actions, run in order on ``values`` (S21).

    Each assignment sees the values the ones before it left; an empty action list leaves
    every variable as it is (S23).

    Raises:
        VariableRangeError: an assignment's value lies outside its variable's range (S22).
    """
    result = dict(values)
    for position, action in enumerate(transition.actions):
        value = evaluate_expression(action.value, result)
        low, high = machine.variable(action.target).range
        if not low <= value <= high:
            raise VariableRangeError(tick, transition, position, value, low, high)
        result[action.target] = value
    return result
