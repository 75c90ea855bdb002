"""The exact configuration graph of a machine: every (state, time-in-state) pair it can reach.

Time in state matters to a state's guards only through its ``after`` thresholds, so it is
counted in ticks and capped at the tick where the largest threshold holds. Inputs and random
sources have finite domains, so each tick's possibilities are the cartesian product of the
values of the names the state's guards read. Guards are decided with the interpreter's own
compiled closures, so draws happen in the interpreter's lazy order (docs/semantics.md S10).

Imports the model and the guard evaluator; never the loader, the interpreter or the CLI.
"""

from __future__ import annotations

import bisect
import itertools
from collections import deque
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Literal, NamedTuple

from ..expr.ast import after_thresholds, referenced_names
from ..expr.evaluate import compile_guard, same_value
from ..model import Input, Machine, RawValue, Transition, Value

__all__ = [
    "Assignment",
    "Configuration",
    "Exploration",
    "Mode",
    "StateTable",
    "configuration_of",
    "explore",
    "raw_for",
    "readable_values",
    "ticks_until",
]

Mode = Literal["enabled", "disabled"]
"""``enabled``: a random source may take any of its values; ``disabled``: its disabled value."""


class Configuration(NamedTuple):
    """A state and the ticks spent in it, capped where the state's last ``after`` holds."""

    state: str
    ticks: int


@dataclass(frozen=True, slots=True)
class Assignment:
    """One possibility for a tick in a state: what the guards read and what happens.

    Attributes:
        inputs: logical value of each input the state's guards read.
        randoms: value of each random source the state's guards read.
        draws: the values the interpreter draws, in draw order, until the firing guard.
        results: each transition's guard value, in priority order.
        fired: position (in the state's transitions) of the first guard that holds, or ``None``.
    """

    inputs: tuple[tuple[str, Value], ...]
    randoms: tuple[tuple[str, RawValue], ...]
    draws: tuple[tuple[str, RawValue], ...]
    results: tuple[bool, ...]
    fired: int | None

    @property
    def enabled(self) -> tuple[int, ...]:
        """Positions of every transition whose guard holds."""
        return tuple(i for i, held in enumerate(self.results) if held)


class _View:
    """A tick as a compiled guard sees it; remembers the order of the draws."""

    __slots__ = ("draws", "inputs", "randoms", "time_in_state_ms")

    def __init__(self, time_in_state_ms: int, inputs: Mapping[str, Value],
                 randoms: Mapping[str, RawValue]) -> None:
        self.time_in_state_ms = time_in_state_ms
        self.inputs = inputs
        self.randoms = randoms
        self.draws: dict[str, RawValue] = {}

    def draw(self, name: str) -> RawValue:
        value = self.randoms[name]
        self.draws.setdefault(name, value)
        return value


class StateTable:
    """Every possibility of one tick in one state, per time class, computed on first use.

    A *time class* ``c`` means exactly ``c`` of the state's ``after`` thresholds hold.
    """

    def __init__(self, machine: Machine, state: str, mode: Mode) -> None:
        self.state = state
        self.transitions: tuple[Transition, ...] = machine.transitions_from(state)
        random_names = frozenset(r.name for r in machine.random_sources)
        self._guards: tuple[Callable[[_View], bool], ...] = tuple(
            compile_guard(t.guard, random_names) for t in self.transitions)
        self.thresholds = _thresholds(self.transitions)
        self.cap = _cap(self.thresholds, machine.tick_ms)
        self._tick_ms = machine.tick_ms
        names = dict.fromkeys(n for t in self.transitions for n in referenced_names(t.guard))
        self._inputs = [(i.name, readable_values(i)) for i in machine.inputs if i.name in names]
        self._randoms = [(r.name, r.values if mode == "enabled" else (r.disabled,))
                         for r in machine.random_sources if r.name in names]
        self._tables: dict[int, tuple[Assignment, ...]] = {}
        self._successors: dict[int, dict[int | None, Assignment]] = {}

    def time_class(self, ticks: int) -> int:
        """The time class of a tick evaluated ``ticks`` ticks after entering the state."""
        return bisect.bisect_right(self.thresholds, ticks * self._tick_ms)

    def assignments(self, time_class: int) -> tuple[Assignment, ...]:
        """Every combination of input and random values, decided at ``time_class``."""
        table = self._tables.get(time_class)
        if table is None:
            table = self._tables[time_class] = tuple(self._decide_all(time_class))
        return table

    def successors(self, time_class: int) -> Mapping[int | None, Assignment]:
        """What can happen at ``time_class``: the first assignment for each fired position."""
        found = self._successors.get(time_class)
        if found is None:
            found = {}
            for assignment in self.assignments(time_class):
                found.setdefault(assignment.fired, assignment)
            self._successors[time_class] = found
        return found

    def _decide_all(self, time_class: int) -> list[Assignment]:
        tis = self.thresholds[time_class - 1] if time_class else 0
        input_names = [name for name, _ in self._inputs]
        random_names = [name for name, _ in self._randoms]
        decided = []
        for values in itertools.product(*(domain for _, domain in self._inputs)):
            inputs = dict(zip(input_names, values, strict=True))
            for draws in itertools.product(*(domain for _, domain in self._randoms)):
                randoms = dict(zip(random_names, draws, strict=True))
                decided.append(self._decide(tis, inputs, randoms))
        return decided

    def _decide(self, tis: int, inputs: dict[str, Value],
                randoms: dict[str, RawValue]) -> Assignment:
        view = _View(tis, inputs, randoms)
        results, fired, drawn = [], None, 0
        for position, guard in enumerate(self._guards):
            held = guard(view)
            results.append(held)
            if held and fired is None:
                fired, drawn = position, len(view.draws)
        if fired is None:
            drawn = len(view.draws)
        # Guards after the firing one are decided too (for nondeterminism), but the
        # interpreter never evaluates them, so their draws are not part of the tick.
        return Assignment(tuple(inputs.items()), tuple(randoms.items()),
                          tuple(view.draws.items())[:drawn], tuple(results), fired)


@dataclass
class Exploration:
    """The reachable configuration graph of a machine in one RNG mode.

    Attributes:
        parents: every reachable configuration, mapped to the configuration before it on a
            shortest path and the assignment of the tick between (``None`` for the start).
        tried: per state, each time class evaluated at some reachable configuration, mapped
            to the first (shallowest) configuration whose next tick is in that class.
        edges: per reachable configuration, its successors and one assignment leading there.
        depth: per reachable configuration, the number of ticks of a shortest run to it.
        entries: per reachable state, its shallowest configuration.
        leaving: states from which some transition to another state fires.
    """

    machine: Machine
    mode: Mode
    tables: dict[str, StateTable]
    parents: dict[Configuration, tuple[Configuration, Assignment] | None]
    tried: dict[str, dict[int, Configuration]]
    edges: dict[Configuration, dict[Configuration, Assignment]]
    depth: dict[Configuration, int]
    entries: dict[str, Configuration]
    leaving: set[str]
    _equivalents: dict[tuple[str, int, int | None, tuple[tuple[str, RawValue], ...]],
                       list[Assignment]] = field(default_factory=dict, repr=False)

    @property
    def reachable_states(self) -> Mapping[str, Configuration]:
        """States of every reachable configuration (a mapping, so ``in`` is fast)."""
        return self.entries

    def next_class(self, config: Configuration) -> int:
        """The time class of the tick after ``config``."""
        table = self.tables[config.state]
        return table.time_class(min(config.ticks + 1, table.cap))

    def path(self, config: Configuration) -> list[tuple[Configuration, Assignment]]:
        """A shortest run from tick 0 to ``config``: each tick's configuration before it and
        its assignment, tick 1 first."""
        steps: list[tuple[Configuration, Assignment]] = []
        link = self.parents[config]
        while link is not None:
            steps.append(link)
            link = self.parents[link[0]]
        steps.reverse()
        return steps

    def equivalents(self, before: Configuration, assignment: Assignment) -> list[Assignment]:
        """Assignments of the tick after ``before`` that fire the same transition with the
        same draws as ``assignment``: interchangeable in a witness."""
        time_class = self.next_class(before)
        key = (before.state, time_class, assignment.fired, assignment.draws)
        found = self._equivalents.get(key)
        if found is None:
            found = self._equivalents[key] = [
                a for a in self.tables[before.state].assignments(time_class)
                if a.fired == assignment.fired and a.draws == assignment.draws]
        return found


def explore(machine: Machine, mode: Mode) -> Exploration:
    """Breadth-first search of every configuration reachable over all input sequences."""
    tables = {state.name: StateTable(machine, state.name, mode) for state in machine.states}
    start = Configuration(machine.initial, 0)
    parents: dict[Configuration, tuple[Configuration, Assignment] | None] = {start: None}
    tried: dict[str, dict[int, Configuration]] = {}
    edges: dict[Configuration, dict[Configuration, Assignment]] = {}
    depth = {start: 0}
    entries = {start.state: start}
    leaving: set[str] = set()
    queue = deque([start])
    while queue:
        config = queue.popleft()
        table = tables[config.state]
        ticks = min(config.ticks + 1, table.cap)
        time_class = table.time_class(ticks)
        tried.setdefault(config.state, {}).setdefault(time_class, config)
        out: dict[Configuration, Assignment] = {}
        for fired, assignment in table.successors(time_class).items():
            if fired is None:
                successor = Configuration(config.state, ticks)
            else:
                successor = Configuration(table.transitions[fired].target, 0)
            out.setdefault(successor, assignment)
            if successor.state != config.state:
                leaving.add(config.state)
            if successor not in parents:
                parents[successor] = (config, assignment)
                depth[successor] = depth[config] + 1
                entries.setdefault(successor.state, successor)
                queue.append(successor)
        edges[config] = out
    return Exploration(machine, mode, tables, parents, tried, edges, depth, entries, leaving)


def configuration_of(machine: Machine, state: str, time_in_state_ms: int) -> Configuration:
    """The configuration of a running machine (e.g. of an interpreter snapshot)."""
    cap = _cap(_thresholds(machine.transitions_from(state)), machine.tick_ms)
    return Configuration(state, min(time_in_state_ms // machine.tick_ms, cap))


def ticks_until(ms: int, tick_ms: int) -> int:
    """The ticks in state after which ``after ms`` holds: ``ms`` rounded up to whole ticks."""
    return -(-ms // tick_ms)


def _thresholds(transitions: tuple[Transition, ...]) -> tuple[int, ...]:
    """The distinct ``after`` thresholds of ``transitions``' guards, ascending."""
    return tuple(sorted({ms for t in transitions for ms in after_thresholds(t.guard)}))


def _cap(thresholds: tuple[int, ...], tick_ms: int) -> int:
    """The tick in state from which every threshold holds (0 without thresholds)."""
    return ticks_until(thresholds[-1], tick_ms) if thresholds else 0


def readable_values(item: Input) -> tuple[Value, ...]:
    """The logical values some raw reading of ``item`` decodes to, in declared order.

    By S4 a raw value outside the encoding stops the run, so an enum value that no raw value
    encodes can never be read: the analysis never assumes it.
    """
    encoded = [logical for _, logical in item.encoding]
    return tuple(v for v in item.values if any(same_value(e, v) for e in encoded))


def raw_for(machine: Machine, name: str, value: Value) -> RawValue:
    """The first raw value of input ``name`` that decodes to ``value``."""
    for raw, logical in machine.input(name).encoding:
        if same_value(logical, value):
            return raw
    raise KeyError(f"{name} has no raw value for {value!r}")
