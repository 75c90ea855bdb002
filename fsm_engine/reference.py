"""The reference tick: ``docs/semantics.md`` read clause by clause, slowly and obviously.

Nothing runs on it: it is what the compiled tick (:mod:`fsm_engine.compiled`) is proven equal
to, tick by tick, in ``tests/test_compiled.py``, and what generated code can be checked
against. Every lookup is a linear search over the model, every guard goes through the reference
guard evaluator, nothing is cached between ticks. Imports the model, the guard evaluator, the
errors and the snapshot types; never the compiled tick, a provider or the CLI.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType

from .actions import run_actions
from .errors import ProviderError, RunError
from .expr.evaluate import evaluate
from .model import Input, Machine, RandomSource, RawValue, Value
from .snapshot import Snapshot, TickInputs

__all__ = ["reference_initial_snapshot", "reference_script_answers", "reference_step"]


def reference_initial_snapshot(machine: Machine) -> Snapshot:
    """Tick 0 (S2): the initial state, time in state 0, its outputs (a Mealy machine's
    ``initial_outputs``, S26), inputs at their defaults."""
    defaults = {item.name: item.default for item in machine.inputs}
    initial = machine.state(machine.initial)
    variables = {item.name: item.initial for item in machine.variables}  # S19
    outputs = initial.outputs if machine.initial_outputs is None else machine.initial_outputs
    return Snapshot(0, 0, machine.initial, 0, outputs,
                    MappingProxyType(defaults), MappingProxyType({}), None, initial.final,
                    MappingProxyType(variables))


def reference_script_answers(machine: Machine, rows: Sequence[tuple[int, Mapping[str, RawValue]]],
                             ticks: int) -> list[dict[str, RawValue]]:
    """The raw value of every input that ticks 1..``ticks`` read from a CSV script (S15, S18).

    ``rows`` are the script's rows as written: ``(time_ms, {input: raw})``, times increasing,
    an empty cell left out. Tick *k* reads at *k* x tick: each input the last value a row set
    at or before then (its default before any row, S15); a latched input, instead, the last
    true raw value a row set since the tick before (at or before tick 1, for tick 1), when
    there is one (S18). Every tick is worked out from the rows alone, none from another.
    """
    answers = []
    for k in range(1, ticks + 1):
        now, before = k * machine.tick_ms, (k - 1) * machine.tick_ms
        answer: dict[str, RawValue] = {}
        for item in machine.inputs:
            cells = [(t, values[item.name]) for t, values in rows if item.name in values]
            raw = next((raw for t, raw in reversed(cells) if t <= now), item.default)
            if item.latched:
                pressed = [raw for t, raw in cells
                           if (k == 1 or before < t) and t <= now and _reads_true(item, raw)]
                raw = pressed[-1] if pressed else raw
            answer[item.name] = raw
        answers.append(answer)
    return answers


def _reads_true(item: Input, raw: RawValue) -> bool:
    return any(_in_domain(raw, (r,)) and value is True for r, value in item.encoding)


def _in_domain(value: object, domain: tuple[RawValue, ...]) -> bool:
    # Type-exact: 1 is not True and 1.0 is not 1.
    return any(type(value) is type(item) and value == item for item in domain)


class _ReferenceView:
    """A guard's view of one tick; draws each random source on first read, once (S10)."""

    def __init__(self, machine: Machine, tick: int, time_in_state_ms: int,
                 inputs: dict[str, Value], previous: dict[str, Value],
                 tick_inputs: TickInputs) -> None:
        self.machine = machine
        self.tick = tick
        self.time_in_state_ms = time_in_state_ms
        self.inputs = inputs
        self.previous = previous
        self.tick_inputs = tick_inputs
        self.draws: dict[str, RawValue] = {}

    def draw(self, name: str) -> RawValue:
        if name in self.draws:
            return self.draws[name]
        source: RandomSource = self.machine.random_source(name)
        try:
            value = self.tick_inputs.draw(source)
        except Exception as exc:  # S11: a provider that raises stops the run
            raise ProviderError(f"drawing {name} raised {exc!r}", provider="random",
                                tick=self.tick) from exc
        if not _in_domain(value, source.values):
            raise ProviderError(f"drew {value!r} for {name}, which is not one of "
                                f"{list(source.values)!r}", provider="random", tick=self.tick)
        self.draws[name] = value
        return value


def reference_step(machine: Machine, snapshot: Snapshot, tick_inputs: TickInputs) -> Snapshot:
    """The snapshot one tick after ``snapshot`` (S3-S7), by the letter of the semantics.

    Raises:
        ProviderError: the inputs are not a mapping, name an unknown input or hold a value
            outside its raw domain (S4), or a draw failed (S11).
        RunError: ``snapshot`` is in a final state: the run has ended (S16).
        VariableRangeError: the transition's action would leave a variable's range (S22).
    """
    if machine.state(snapshot.state).final:
        raise RunError(f"the run has ended: state {snapshot.state!r} is final")
    tick = snapshot.tick + 1
    time_in_state = snapshot.time_in_state_ms + machine.tick_ms  # S3
    raw = dict(snapshot.raw_inputs)  # S4: an input left out keeps its raw value
    try:
        items = list(tick_inputs.raw.items())
    except Exception as exc:
        raise ProviderError(f"returned {tick_inputs.raw!r}, not a mapping of input names to "
                            "raw values", provider="inputs", tick=tick) from exc
    names = [item.name for item in machine.inputs]
    for name, value in items:
        if name not in names:
            raise ProviderError(f"returned unknown input {name!r}", provider="inputs", tick=tick)
        try:
            machine.input(name).decode(value)  # S4; a number input: S17
            known = True
        except (KeyError, TypeError):
            known = False
        if not known:
            raise ProviderError(f"returned {value!r} for {name}, outside its raw values",
                                provider="inputs", tick=tick)
        raw[name] = value
    values: dict[str, Value] = {item.name: item.decode(raw[item.name]) for item in machine.inputs}
    variables = {item.name: snapshot.variables[item.name] for item in machine.variables}
    values.update(variables)  # S20: guards read the values before this tick's actions
    # S30: rose() / fell() compare with the logical values of the tick before: those of the
    # raw inputs it read (the defaults at tick 0).
    previous = {item.name: item.decode(snapshot.raw_inputs[item.name]) for item in machine.inputs}
    view = _ReferenceView(machine, tick, time_in_state, values, previous, tick_inputs)
    random_names = {source.name for source in machine.random_sources}
    fired = None
    for transition in machine.transitions_from(snapshot.state):  # S5: in declared order
        if evaluate(transition.guard, view, random_names):
            fired = transition  # S6: the first that holds, and only one
            break
    state = snapshot.state
    outputs = dict(snapshot.outputs)  # S28: with no transition, every output holds (Mealy)
    if fired is not None:
        variables = run_actions(machine, fired, variables, tick)  # S21, S22
        state, time_in_state = fired.target, 0
        for name, value in fired.outputs.items():  # S27: what the transition sets; the rest hold
            outputs[name] = value
    if machine.kind == "moore":
        outputs = dict(machine.state(state).outputs)  # S7: Moore outputs of the current state
    return Snapshot(tick, tick * machine.tick_ms, state, time_in_state,
                    MappingProxyType(outputs),
                    MappingProxyType(raw), MappingProxyType(view.draws), fired,
                    machine.state(state).final,  # S16
                    MappingProxyType(variables))  # S24
