"""The machine model: frozen, plain data describing a Moore or Mealy machine. No I/O, no execution.

A :class:`Machine` is what the loader builds from a YAML file and what the interpreter,
the analysis and the exporters read. Imports only :mod:`fsm_engine.errors` and
:mod:`fsm_engine.expr.ast`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Literal

from .errors import Location
from .expr.ast import Assign, Guard

__all__ = [
    "EMPTY_OUTPUTS",
    "Input",
    "InputType",
    "Machine",
    "MachineKind",
    "Number",
    "Output",
    "RandomSource",
    "RawValue",
    "State",
    "Transition",
    "Value",
    "Variable",
    "frozen_mapping",
    "held_after",
    "is_number_in",
]

RawValue = int | float | str
"""A value as a sensor (or a CSV cell) reports it, before decoding: ``0``, ``1``, ``"HIGH"``,
``23.5`` (a number input)."""

Value = bool | int | float | str
"""A logical value a guard compares: ``True`` for a bool input, ``"Left"`` for an enum, the
number itself for a number input."""

InputType = Literal["bool", "enum", "number"]
"""An input's ``type`` in the machine file: a bool, an enumeration of names, or a number."""

MachineKind = Literal["moore", "mealy"]
"""``moore``: outputs are products of states; ``mealy``: products of transitions (S25)."""

Number = int | float
"""A number input's value: an int or a finite float, never a bool."""


def is_number_in(value: object, low: Number, high: Number) -> bool:
    """Whether ``value`` is a number (an int or a float, not a bool) with ``low <= value <= high``.

    NaN fails every comparison, and ±inf lies outside every declared (finite) range.
    """
    return type(value) in (int, float) and low <= value <= high  # type: ignore[operator]


def frozen_mapping(items: Mapping[str, str]) -> Mapping[str, str]:
    """A read-only copy of ``items`` that keeps its order."""
    return MappingProxyType(dict(items))


EMPTY_OUTPUTS: Mapping[str, str] = MappingProxyType({})
"""The outputs of a Mealy state, and of a transition that sets none."""


def held_after(held: Mapping[str, str], sets: Mapping[str, str]) -> Mapping[str, str]:
    """``held`` with the signals in ``sets`` replaced, in ``held``'s order (S27); ``held``
    itself when that changes nothing."""
    if all(held.get(name) == value for name, value in sets.items()):
        return held
    return MappingProxyType({name: sets.get(name, value) for name, value in held.items()})


@dataclass(frozen=True, slots=True)
class Input:
    """A sensor the machine reads once per tick.

    Attributes:
        name: identifier used in guards and input scripts.
        type: ``"bool"``, ``"enum"`` or ``"number"``.
        values: the logical domain: ``(False, True)`` for bool, the declared names for enum;
            empty for a number input (its domain is ``range``).
        encoding: ``(raw, logical)`` pairs in declared order; each raw value appears once;
            empty for a number input (its raw value is its logical value).
        default: the raw value the input holds before its first reading.
        range: a number input's closed range ``(low, high)``; ``None`` for bool and enum.
        unit: a number input's unit, as text (``"cm"``); only for messages and documents.
        latched: a bool input whose true reading at any time since the previous tick counts
            for this tick (docs/semantics.md S18).
    """

    name: str
    type: InputType
    values: tuple[Value, ...]
    encoding: tuple[tuple[RawValue, Value], ...]
    default: RawValue
    description: str = ""
    location: Location | None = field(default=None, compare=False)
    range: tuple[Number, Number] | None = None
    unit: str = ""
    latched: bool = False

    @property
    def raw_values(self) -> tuple[RawValue, ...]:
        """The raw domain, in declared order."""
        return tuple(raw for raw, _ in self.encoding)

    def decode(self, raw: RawValue) -> Value:
        """The logical value of ``raw``. Raises ``KeyError`` when ``raw`` is outside the domain."""
        if self.range is not None:
            if is_number_in(raw, *self.range):
                return raw
            raise KeyError(raw)
        for candidate, value in self.encoding:
            if candidate == raw and type(candidate) is type(raw):
                return value
        raise KeyError(raw)


@dataclass(frozen=True, slots=True)
class RandomSource:
    """A random value a guard may read; drawn at most once per tick.

    Attributes:
        values: the domain, in declared order.
        disabled: the value the source takes when the RNG is disabled.
    """

    name: str
    values: tuple[RawValue, ...]
    disabled: RawValue
    description: str = ""
    location: Location | None = field(default=None, compare=False)


@dataclass(frozen=True, slots=True)
class Variable:
    """A bounded integer the machine remembers between ticks (docs/semantics.md S19).

    Attributes:
        range: the closed range ``(low, high)`` every value lies in (S22).
        initial: the value at tick 0.
    """

    name: str
    range: tuple[int, int]
    initial: int
    description: str = ""
    location: Location | None = field(default=None, compare=False)


@dataclass(frozen=True, slots=True)
class Output:
    """An output signal (e.g. a motor command) with its enumerated values."""

    name: str
    values: tuple[str, ...]
    description: str = ""
    location: Location | None = field(default=None, compare=False)


@dataclass(frozen=True, slots=True)
class State:
    """A state and its Moore outputs: one value for every output signal, in declared order
    (empty in a Mealy machine, whose outputs belong to its transitions).

    Attributes:
        final: entering the state ends the run (docs/semantics.md S16); it has no transitions.
    """

    name: str
    outputs: Mapping[str, str]
    description: str = ""
    location: Location | None = field(default=None, compare=False)
    final: bool = False

    def __hash__(self) -> int:
        # Consistent with the generated ``__eq__``: the outputs mapping hashed as its items.
        return hash((self.name, tuple(self.outputs.items()), self.description, self.final))


@dataclass(frozen=True, slots=True)
class Transition:
    """A guarded transition. ``index`` is its position in the file: lower fires first.

    Attributes:
        guard_text: the guard exactly as written in the file.
        guard: the parsed guard.
        actions: the parsed actions, run in order when the transition fires (S21).
        action_texts: each action exactly as written in the file.
        outputs: a Mealy transition's outputs: the signals it sets, in declared output order
            (the others hold their value, S27); empty in a Moore machine.
    """

    index: int
    source: str
    target: str
    guard_text: str
    guard: Guard
    description: str = ""
    location: Location | None = field(default=None, compare=False)
    guard_location: Location | None = field(default=None, compare=False)
    actions: tuple[Assign, ...] = ()
    action_texts: tuple[str, ...] = ()
    outputs: Mapping[str, str] = field(default_factory=lambda: EMPTY_OUTPUTS)

    def __hash__(self) -> int:
        # Consistent with the generated ``__eq__``: the outputs mapping hashed as its items.
        return hash((self.index, self.source, self.target, self.guard_text, self.guard,
                     self.description, tuple(self.outputs.items()), self.actions,
                     self.action_texts))

    @property
    def label(self) -> str:
        """``Source -> Target`` for messages."""
        return f"{self.source} -> {self.target}"

    @property
    def guard_and_actions(self) -> str:
        """The guard as written, then ``/`` and the actions, if any: ``n < 3 / n = n + 1``."""
        if not self.action_texts:
            return self.guard_text
        return f"{self.guard_text} / {'; '.join(self.action_texts)}"


@dataclass(frozen=True, slots=True)
class Machine:
    """A complete machine declaration, Moore or Mealy.

    Attributes:
        tick_ms: the tick period in milliseconds.
        initial: name of the initial state.
        transitions: every transition in declared (priority) order.
        safe_outputs: outputs to drive when something goes wrong, if declared.
        source: the file the machine was loaded from (``"<string>"`` for text).
        variables: the bounded integer variables, in declared order (S19).
        kind: ``"moore"`` (outputs of states) or ``"mealy"`` (outputs of transitions, S25).
        initial_outputs: a Mealy machine's outputs at tick 0 (S26), every output in declared
            order; ``None`` for a Moore machine.
        exclusive_guards: the file declares that no two transitions of a state hold at once;
            ``check`` then reports an overlap as an error (E404), not a warning (W415).
    """

    name: str
    description: str
    tick_ms: int
    initial: str
    inputs: tuple[Input, ...]
    random_sources: tuple[RandomSource, ...]
    outputs: tuple[Output, ...]
    states: tuple[State, ...]
    transitions: tuple[Transition, ...]
    safe_outputs: Mapping[str, str] | None = None
    source: str = "<string>"
    variables: tuple[Variable, ...] = ()
    kind: MachineKind = "moore"
    initial_outputs: Mapping[str, str] | None = None
    exclusive_guards: bool = False
    # Lookups built once, so that asking per state stays cheap on machines of 10,000 states.
    _states_by_name: Mapping[str, State] = field(init=False, repr=False, compare=False)
    _transitions_by_source: Mapping[str, tuple[Transition, ...]] = field(
        init=False, repr=False, compare=False
    )
    _hash: int | None = field(init=False, default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        grouped: dict[str, list[Transition]] = {}
        for transition in self.transitions:
            grouped.setdefault(transition.source, []).append(transition)
        object.__setattr__(
            self, "_states_by_name", MappingProxyType({s.name: s for s in self.states})
        )
        object.__setattr__(
            self,
            "_transitions_by_source",
            MappingProxyType({name: tuple(group) for name, group in grouped.items()}),
        )

    def __hash__(self) -> int:
        """A content hash, consistent with ``==``, computed once (the machine is frozen).

        Hashable so that per-machine caches (the compiled tick) key on the machine itself.
        """
        cached = self._hash
        if cached is None:
            safe = None if self.safe_outputs is None else tuple(self.safe_outputs.items())
            first = None if self.initial_outputs is None else tuple(self.initial_outputs.items())
            cached = hash((self.name, self.description, self.tick_ms, self.initial, self.inputs,
                           self.random_sources, self.outputs, self.states, self.transitions,
                           safe, self.source, self.kind, first, self.exclusive_guards,
                           self.variables))
            object.__setattr__(self, "_hash", cached)
        return cached

    def state(self, name: str) -> State:
        """The state called ``name``. Raises ``KeyError`` if there is none."""
        return self._states_by_name[name]

    def input(self, name: str) -> Input:
        """The input called ``name``. Raises ``KeyError`` if there is none."""
        for item in self.inputs:
            if item.name == name:
                return item
        raise KeyError(name)

    def random_source(self, name: str) -> RandomSource:
        """The random source called ``name``. Raises ``KeyError`` if there is none."""
        for item in self.random_sources:
            if item.name == name:
                return item
        raise KeyError(name)

    def variable(self, name: str) -> Variable:
        """The variable called ``name``. Raises ``KeyError`` if there is none."""
        for item in self.variables:
            if item.name == name:
                return item
        raise KeyError(name)

    def output(self, name: str) -> Output:
        """The output signal called ``name``. Raises ``KeyError`` if there is none."""
        for item in self.outputs:
            if item.name == name:
                return item
        raise KeyError(name)

    def transitions_from(self, state: str) -> tuple[Transition, ...]:
        """Transitions leaving ``state``, in priority order."""
        return self._transitions_by_source.get(state, ())

    @property
    def is_mealy(self) -> bool:
        """Whether the outputs are products of transitions (``kind: mealy``, S25)."""
        return self.kind == "mealy"

    @property
    def start_outputs(self) -> Mapping[str, str]:
        """The outputs at tick 0: the initial state's (S2), or a Mealy machine's
        ``initial_outputs`` (S26)."""
        if self.initial_outputs is not None:
            return self.initial_outputs
        return self.state(self.initial).outputs

    def outputs_after(self, held: Mapping[str, str], fired: Transition) -> Mapping[str, str]:
        """The outputs once ``fired`` has fired with ``held`` before: the target state's
        (Moore, S7), or ``held`` with what the transition sets replaced (Mealy, S27)."""
        if self.kind == "moore":
            return self.state(fired.target).outputs
        return held_after(held, fired.outputs)

    @property
    def final_states(self) -> tuple[str, ...]:
        """Names of the final states, in declared order."""
        return tuple(s.name for s in self.states if s.final)

    @property
    def state_names(self) -> tuple[str, ...]:
        """State names in declared order."""
        return tuple(s.name for s in self.states)
