"""The exact configuration graph of a machine: every (state, time in state, memory) it can reach.

Time in state matters to a state's guards only through its ``after`` thresholds, so it is
counted in ticks and capped at the tick where the largest threshold holds. The memory is the
variables' values (S19), followed exactly: a transition's actions give the memory of the
configuration it leads to, and an action that would leave its variable's range leads nowhere
(the run stops there, S22) and is recorded as an overflow. A machine whose guards read
``rose(X)`` / ``fell(X)`` depends on the tick before as well: the memory also holds the
logical values, at the last tick, of those inputs (S33); every case of a tick fixes them, since
their values are the next configuration's memory. Inputs and random
sources have finite domains, but a tick is not enumerated over their product: the guards are
evaluated on *partial* values, and a name is split over its domain only when an evaluation
reads it (:class:`Cases`). Each resulting case fixes only what the guards distinguish, so a
state whose guards read 20 inputs one at a time has 21 cases, not 2**20. Guards are compiled
once per analysis with the interpreter's own compiler (:func:`compile_guard`), so draws happen
in the interpreter's lazy order (docs/semantics.md S10), and the cases of one list of guards
are computed once, for every state that has the same guards.

Imports the model, the errors, the code registry and the guard compiler; never the loader,
the interpreter or the CLI.
"""

from __future__ import annotations

import bisect
import itertools
from collections import deque
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, NamedTuple

from ..actions import VariableRangeError, run_actions
from ..codes import E405, E407
from ..errors import Diagnostic, Location, MachineError
from ..expr.ast import after_thresholds, edge_names, number_constants, referenced_names
from ..expr.evaluate import CompiledGuard, compile_guard, same_value
from ..model import Input, Machine, RawValue, Transition, Value

__all__ = [
    "MAX_CASES",
    "MAX_CONFIGURATIONS",
    "MAX_TICKS_IN_STATE",
    "MAX_VALUATIONS",
    "Assignment",
    "Cases",
    "Configuration",
    "Effects",
    "Exploration",
    "GuardInfo",
    "Guards",
    "Memory",
    "Mode",
    "Moment",
    "Overflow",
    "Progress",
    "Situation",
    "StateTable",
    "TooLargeError",
    "configuration_of",
    "edge_inputs",
    "explore",
    "input_domain",
    "raw_for",
    "readable_values",
    "ticks_until",
]

Mode = Literal["enabled", "disabled"]
"""``enabled``: a random source may take any of its values; ``disabled``: its disabled value."""

Progress = Callable[[str], None]
"""Called now and then during a long analysis with a short line saying how far it got."""

MAX_TICKS_IN_STATE = 100_000
"""The longest ``after`` a state may have, in ticks: time in state is followed tick by tick."""

MAX_CASES = 100_000
"""The most cases (distinguishable combinations of inputs and random values) per state and
time class."""

PROGRESS_EVERY = 4096
"""Configurations explored between two calls of the progress callback."""

MAX_CONFIGURATIONS = 2_000_000
"""The most configurations one exploration may reach (about 1 GB of memory)."""

MAX_VALUATIONS = 100_000
"""The most distinct valuations of the variables one exploration may reach (E407)."""


class TooLargeError(MachineError):
    """The machine is past a documented limit of the analysis; the diagnostic names the state."""


Memory = tuple[Value, ...]
"""The variables' values in declared order, then the logical values at the last tick of the
inputs the machine's guards read with ``rose()`` / ``fell()`` (in declared input order): empty
for a machine with neither."""

Situation = tuple[int, tuple[Value, ...]]
"""What a state's guards can tell apart before the inputs: a time class, then the values of
the variables they read (in declared order) followed by the edge inputs' values at the last
tick (the edge part of :data:`Memory`)."""

Moment = Situation
"""The name the edges code gave a :data:`Situation`."""


class Configuration(NamedTuple):
    """A state, the ticks spent in it (capped where the state's last ``after`` holds), and the
    memory (see :data:`Memory`)."""

    state: str
    ticks: int
    memory: Memory = ()


Named = tuple[tuple[str, Value], ...]


@dataclass(frozen=True, slots=True)
class Assignment:
    """One case of a tick in a state: the values the guards read, and what fires.

    Names the guards do not read in this case are free: any value gives the same result.

    Attributes:
        inputs: logical value of each input read, in read order.
        randoms: value of each random source read, in read order; for a case of
            :meth:`StateTable.cases` that is the interpreter's draw order.
        fired: position (in the state's transitions) of the first guard that holds, or ``None``.
    """

    inputs: Named
    randoms: tuple[tuple[str, RawValue], ...]
    fired: int | None

    @property
    def values(self) -> dict[str, Value]:
        """Every name this case fixes, inputs and random sources."""
        return {**dict(self.inputs), **dict(self.randoms)}


class _Unknown(Exception):  # noqa: N818 - control flow, not an error
    """A guard read a name the partial values do not fix yet."""

    def __init__(self, name: str) -> None:
        self.name = name


class _PartialValues(Mapping[str, Value]):
    """Values with only some names fixed: reading another one raises :class:`_Unknown`."""

    __slots__ = ("known", "read")

    def __init__(self, known: dict[str, Value]) -> None:
        self.known = known
        self.read: dict[str, Value] = {}

    def __getitem__(self, name: str) -> Value:
        try:
            value = self.known[name]
        except KeyError:
            raise _Unknown(name) from None
        self.read.setdefault(name, value)
        return value

    def __iter__(self) -> Iterator[str]:
        return iter(self.known)

    def __len__(self) -> int:
        return len(self.known)


class _PartialView:
    """A tick as a compiled guard sees it, with only some names fixed; records reads."""

    __slots__ = ("inputs", "previous", "time_in_state_ms")

    def __init__(self, time_in_state_ms: int, known: dict[str, Value],
                 previous: Mapping[str, Value]) -> None:
        self.time_in_state_ms = time_in_state_ms
        self.inputs = _PartialValues(known)
        self.previous = previous

    def draw(self, name: str) -> Value:
        return self.inputs[name]


class _TooManyCases(Exception):  # noqa: N818 - translated into TooLargeError by StateTable
    pass


class Cases:
    """What one list of guards (a state's transitions, in order) decides, per time class.

    Shared by every state whose transitions have the same guards, in the same order.
    """

    def __init__(self, guards: tuple[CompiledGuard, ...], thresholds: tuple[int, ...],
                 domains: Mapping[str, tuple[Value, ...]], random_names: frozenset[str],
                 variables: tuple[str, ...] = (), edge_inputs: tuple[str, ...] = ()) -> None:
        self._guards = guards
        self._thresholds = thresholds
        self._domains = domains
        self._random_names = random_names
        self.thresholds = thresholds
        self.variables = variables
        """The variables these guards read, in declared order: ``seen`` gives their values."""
        self._edge_inputs = edge_inputs
        self._moves: dict[tuple[int, Memory], tuple[tuple[int | None, Memory, Assignment],
                                                    ...]] = {}
        self._cases: dict[tuple[int, Memory], tuple[Assignment, ...]] = {}
        self._outcomes: dict[tuple[int, Memory], dict[int | None, Assignment]] = {}
        self._pairs: dict[tuple[int, Memory, int, int], Assignment | None] = {}
        self._overlapping: dict[tuple[int, Memory], dict[tuple[int, int], Assignment]] = {}

    def memory_of(self, case: Assignment) -> Memory:
        """The edge part of the memory after a tick of ``case``: the values it fixes for the
        edge inputs (``()`` without edges)."""
        if not self._edge_inputs:
            return ()
        values = dict(case.inputs)
        return tuple(values[name] for name in self._edge_inputs)

    def moves(self, time_class: int,
              seen: Memory = ()) -> tuple[tuple[int | None, Memory, Assignment], ...]:
        """The first case for each (fired position, edge memory after the tick)."""
        key = (time_class, seen)
        found = self._moves.get(key)
        if found is None:
            first: dict[tuple[int | None, Memory], Assignment] = {}
            if self._edge_inputs:
                for case in self.cases(time_class, seen):
                    first.setdefault((case.fired, self.memory_of(case)), case)
            else:
                for fired, case in self.outcomes(time_class, seen).items():
                    first[fired, ()] = case
            found = self._moves[key] = tuple(
                (fired, memory, case) for (fired, memory), case in first.items())
        return found

    def cases(self, time_class: int, seen: Memory = ()) -> tuple[Assignment, ...]:
        """Every case of a tick in ``time_class``, up to the first guard that holds, with the
        variables the guards read at the values ``seen`` (S20)."""
        key = (time_class, seen)
        found = self._cases.get(key)
        if found is None:
            guards = self._guards

            def first(view: _PartialView) -> int | None:
                for position, guard in enumerate(guards):
                    if guard(view):
                        return position
                return None

            found = self._cases[key] = tuple(self._split(time_class, seen, first, False))
        return found

    def outcomes(self, time_class: int, seen: Memory = ()) -> Mapping[int | None, Assignment]:
        """The first case for each outcome (the fired position, ``None`` when nothing fires)."""
        key = (time_class, seen)
        found = self._outcomes.get(key)
        if found is None:
            found = {}
            for case in self.cases(time_class, seen):
                found.setdefault(case.fired, case)
            self._outcomes[key] = found
        return found

    def both(self, time_class: int, first: int, second: int,
             seen: Memory = ()) -> Assignment | None:
        """A case where guard ``first`` fires (no earlier guard holds) while the later guard
        ``second`` holds too: the declared order decides between them. ``None`` if none."""
        key = (time_class, seen, first, second)
        if key not in self._pairs:
            earlier, a, b = self._guards[:first], self._guards[first], self._guards[second]

            # Earlier guards first, as the interpreter tries them: the case reads (and draws)
            # in the interpreter's order, and a tick an earlier guard decides is no overlap.
            def decide(view: _PartialView) -> bool:
                return not any(g(view) for g in earlier) and bool(a(view)) and bool(b(view))

            holding = (case for case in self._split(time_class, seen, decide, True)
                       if case.fired is not None)
            self._pairs[key] = next(holding, None)
        return self._pairs[key]

    def overlapping(self, time_class: int,
                    seen: Memory = ()) -> Mapping[tuple[int, int], Assignment]:
        """Each pair of positions ``(first, second)`` such that in ``time_class`` guard
        ``first`` can fire while guard ``second`` holds too, with a case (see :meth:`both`)."""
        key = (time_class, seen)
        found = self._overlapping.get(key)
        if found is None:
            count = len(self._guards)
            found = {}
            fires = self.outcomes(time_class, seen)
            for first in range(count):
                if first not in fires:
                    continue  # it never fires here, so the order never picks it
                for second in range(first + 1, count):
                    case = self.both(time_class, first, second, seen)
                    if case is not None:
                        found[first, second] = case
            self._overlapping[key] = found
        return found

    def _split(self, time_class: int, seen: Memory, decide: Callable[[_PartialView], object],
               as_flag: bool) -> Iterator[Assignment]:
        """Depth first over partial values: split a name only when an evaluation reads it, and
        every edge input, whose value is the next tick's memory, in any case.

        The variables are known from the start (the first values of ``seen``); they are not
        part of a case. The rest of ``seen`` are the edge inputs' values at the tick before."""
        tis = self._thresholds[time_class - 1] if time_class else 0
        count_variables = len(self.variables)
        fixed: dict[str, Value] = dict(zip(self.variables, seen[:count_variables], strict=True))
        previous = dict(zip(self._edge_inputs, seen[count_variables:], strict=True))
        stack: list[dict[str, Value]] = [fixed]
        count = 0
        while stack:
            known = stack.pop()
            view = _PartialView(tis, known, previous)
            try:
                result = decide(view)
            except _Unknown as unknown:
                domain = self._domains[unknown.name]
                stack.extend({**known, unknown.name: value} for value in reversed(domain))
                continue
            unset = next((n for n in self._edge_inputs if n not in known), None)
            if unset is not None:
                domain = self._domains[unset]
                stack.extend({**known, unset: value} for value in reversed(domain))
                continue
            count += 1
            if count > MAX_CASES:
                raise _TooManyCases
            fired = (0 if result else None) if as_flag else result
            read = view.inputs.read
            inputs = tuple((n, v) for n, v in read.items()
                           if n not in self._random_names and n not in fixed)
            inputs += tuple((n, known[n]) for n in self._edge_inputs if n not in read)
            randoms = tuple((n, v) for n, v in read.items() if n in self._random_names)
            yield Assignment(inputs, randoms, fired)  # type: ignore[arg-type]


class StateTable:
    """One state's transitions and the cases of its guards, with the state named in errors.

    A *time class* ``c`` means exactly ``c`` of the state's ``after`` thresholds hold.
    """

    def __init__(self, machine: Machine, state: str, cases: Cases,
                 thresholds: tuple[int, ...], edges: bool = False) -> None:
        self.machine = machine
        self.state = state
        self.transitions: tuple[Transition, ...] = machine.transitions_from(state)
        self.targets = tuple(t.target for t in self.transitions)
        self.thresholds = thresholds
        self.cap = _cap(thresholds, machine.tick_ms)
        self._tick_ms = machine.tick_ms
        self._cases = cases
        self._moves: dict[tuple[int, Memory],
                          tuple[tuple[str | None, Memory, Assignment], ...]] = {}
        position = {item.name: k for k, item in enumerate(machine.variables)}
        self.reads = tuple(position[name] for name in cases.variables)
        """Positions (in the memory) of the variables this state's guards read."""
        self.count_variables = len(machine.variables)
        """Where the edge part of a memory starts."""
        self.edges = edges
        """Whether the machine's guards read ``rose()`` / ``fell()`` (a memory has an edge
        part)."""
        self.acting = any(t.actions for t in self.transitions)
        """Whether some transition of the state has actions."""

    def time_class(self, ticks: int) -> int:
        """The time class of a tick evaluated ``ticks`` ticks after entering the state."""
        return bisect.bisect_right(self.thresholds, ticks * self._tick_ms)

    def seen(self, memory: Memory) -> Memory:
        """The values, in ``memory``, of the variables this state's guards read, then the edge
        part of ``memory``."""
        seen = tuple(memory[k] for k in self.reads) if self.reads else ()
        return seen + memory[self.count_variables:] if self.edges else seen

    def cases(self, time_class: int, seen: Memory = ()) -> tuple[Assignment, ...]:
        """Every case of a tick in ``time_class`` (see :class:`Cases`)."""
        try:
            return self._cases.cases(time_class, seen)
        except _TooManyCases:
            raise self._too_many() from None

    def outcomes(self, time_class: int, seen: Memory = ()) -> Mapping[int | None, Assignment]:
        """What can happen at ``time_class``: the first case for each fired position."""
        try:
            return self._cases.outcomes(time_class, seen)
        except _TooManyCases:
            raise self._too_many() from None

    def overlapping(self, time_class: int,
                    seen: Memory = ()) -> Mapping[tuple[int, int], Assignment]:
        """Each pair of positions where the first can fire at ``time_class`` while the second
        holds too, with a case (see :meth:`Cases.both`)."""
        try:
            return self._cases.overlapping(time_class, seen)
        except _TooManyCases:
            raise self._too_many() from None

    def moves(self, time_class: int,
              seen: Memory = ()) -> tuple[tuple[str | None, Memory, Assignment], ...]:
        """Per outcome at ``time_class``: the target state (``None``: nothing fires), the edge
        part of the memory after the tick, and a case."""
        key = (time_class, seen)
        found = self._moves.get(key)
        if found is None:
            targets = self.targets
            try:
                moves = self._cases.moves(time_class, seen)
            except _TooManyCases:
                raise self._too_many() from None
            found = self._moves[key] = tuple(
                (None if fired is None else targets[fired], memory, case)
                for fired, memory, case in moves)
        return found

    @property
    def shared(self) -> Cases:
        """The :class:`Cases` this state shares with every state that has the same guards."""
        return self._cases

    def _too_many(self) -> TooLargeError:
        names = dict.fromkeys(n for t in self.transitions for n in referenced_names(t.guard))
        return too_large(
            self.machine, self.machine.state(self.state).location,
            f"state '{self.state}' is too large to check exactly: its guards read "
            f"{len(names)} inputs and random sources and distinguish more than {MAX_CASES:,} "
            "combinations of their values in one tick",
            "split the state, or make each guard read fewer inputs")


def too_large(machine: Machine, location: Location | None, message: str,
              hint: str) -> TooLargeError:
    """The E405 error: the machine is past a limit of the analysis."""
    return TooLargeError([Diagnostic(E405, message, location or Location(machine.source),
                                     hint=hint)])


@dataclass(frozen=True, slots=True)
class GuardInfo:
    """What the analysis needs of one guard, computed once per guard text.

    Attributes:
        compiled: the guard compiled by the interpreter's compiler.
        thresholds: its ``after`` thresholds in milliseconds, ascending, without repeats.
        names: the inputs and random sources it reads, in first-use order.
    """

    compiled: CompiledGuard
    thresholds: tuple[int, ...]
    names: tuple[str, ...]


class Guards:
    """Every guard of a machine compiled once, and :class:`Cases` shared by every state with
    the same guards, for one analysis (both RNG modes).

    Guards are keyed by their text: the parser builds the same guard from the same text, and a
    string's hash is cached, where a deep guard's hash is recomputed on every lookup.
    """

    def __init__(self, machine: Machine) -> None:
        self.machine = machine
        self._random_names = frozenset(r.name for r in machine.random_sources)
        self._variable_names = tuple(v.name for v in machine.variables)
        self.edge_inputs = edge_inputs(machine)
        """The inputs read by ``rose()`` / ``fell()``, in declared order: the edge part of a
        memory."""
        self._info: dict[str, GuardInfo] = {}
        self._cases: dict[tuple[Mode, tuple[str, ...]], Cases] = {}
        inputs = {i.name: input_domain(machine, i) for i in machine.inputs}
        self._domains: dict[Mode, dict[str, tuple[Value, ...]]] = {
            mode: {**inputs, **{r.name: r.values if mode == "enabled" else (r.disabled,)
                                for r in machine.random_sources}}
            for mode in ("enabled", "disabled")}
        self._limits_checked = False

    def info(self, transition: Transition) -> GuardInfo:
        """The :class:`GuardInfo` of ``transition``'s guard."""
        found = self._info.get(transition.guard_text)
        if found is None:
            guard = transition.guard
            found = self._info[transition.guard_text] = GuardInfo(
                compile_guard(guard, self._random_names),
                tuple(sorted(set(after_thresholds(guard)))), referenced_names(guard))
        return found

    def compiled(self, transition: Transition) -> CompiledGuard:
        """``transition``'s guard, compiled."""
        return self.info(transition).compiled

    def thresholds(self, transitions: tuple[Transition, ...]) -> tuple[int, ...]:
        """The distinct ``after`` thresholds of ``transitions``' guards, ascending."""
        return tuple(sorted({ms for t in transitions for ms in self.info(t).thresholds}))

    def table(self, state: str, mode: Mode) -> StateTable:
        """The :class:`StateTable` of ``state`` in ``mode``."""
        transitions = self.machine.transitions_from(state)
        key = (mode, tuple(t.guard_text for t in transitions))
        cases = self._cases.get(key)
        thresholds = cases.thresholds if cases is not None else self.thresholds(transitions)
        if cases is None:
            read = {name for t in transitions for name in self.info(t).names}
            cases = self._cases[key] = Cases(
                tuple(self.compiled(t) for t in transitions), thresholds,
                self._domains[mode], self._random_names,
                tuple(name for name in self._variable_names if name in read), self.edge_inputs)
        # Passed in, not found by the table: a scan of the machine per state is quadratic.
        return StateTable(self.machine, state, cases, thresholds, bool(self.edge_inputs))

    def check_limits(self) -> None:
        """Refuse an ``after`` longer than :data:`MAX_TICKS_IN_STATE` ticks (E405), naming its
        state: each tick in state up to the largest ``after`` is a configuration."""
        if self._limits_checked:
            return
        machine = self.machine
        for transition in machine.transitions:
            longest = max(self.info(transition).thresholds, default=0)
            ticks = ticks_until(longest, machine.tick_ms)
            if ticks > MAX_TICKS_IN_STATE:
                raise too_large(
                    machine, transition.guard_location or transition.location,
                    f"state '{transition.source}' is too large to check exactly: "
                    f"'{transition.guard_text}' waits {ticks:,} ticks of {machine.tick_ms}ms, "
                    f"and check follows time in state tick by tick up to "
                    f"{MAX_TICKS_IN_STATE:,} ticks", "use a shorter 'after', or a longer tick")
        self._limits_checked = True


@dataclass(frozen=True, slots=True)
class Overflow:
    """A reachable tick whose transition's action would leave a variable's range (S22).

    Attributes:
        before: the configuration before the tick (a shallowest one).
        case: the case of the tick; its ``fired`` is the transition's position in its state.
        error: what the interpreter raises at that tick.
    """

    before: Configuration
    case: Assignment
    error: VariableRangeError


class Effects:
    """Each transition's actions applied to a memory, computed once (S21, S22)."""

    def __init__(self, machine: Machine) -> None:
        self.machine = machine
        self._names = tuple(v.name for v in machine.variables)
        self._done: dict[tuple[int, Memory], Memory | VariableRangeError] = {}

    def after(self, transition: Transition, memory: Memory,
              tick: int = 0) -> Memory | VariableRangeError:
        """The memory after ``transition``'s actions, or the error they raise (its tick is
        ``tick`` where the error was first met)."""
        if not transition.actions:
            return memory
        key = (transition.index, memory)
        found = self._done.get(key)
        if found is None:
            try:
                values = run_actions(self.machine, transition,
                                     dict(zip(self._names, memory, strict=True)),  # type: ignore[arg-type]
                                     tick)
                found = tuple(values[name] for name in self._names)
            except VariableRangeError as exc:
                found = exc
            self._done[key] = found
        return found


@dataclass
class Exploration:
    """The reachable configuration graph of a machine in one RNG mode.

    Attributes:
        parents: every reachable configuration, mapped to the configuration before it on a
            shortest path and the case of the tick between (``None`` for the start): one
            breadth-first tree that every witness is read from.
        tried: per state, each time class evaluated at some reachable configuration, mapped
            to the first (shallowest) configuration whose next tick is in that class.
        depth: per reachable configuration, the number of ticks of a shortest run to it.
        entries: per reachable state, its shallowest configuration.
        leaving: states from which some transition to another state fires.
        overflows: per transition index, the shallowest reachable tick where its actions
            would leave a variable's range (S22).
        effects: the actions' effects on memories, shared with the checks.
        edges: per reachable state, the states a transition that fires there leads to (a
            firing self-loop counts; a tick whose actions overflow leads nowhere).
        witness_cache: what :mod:`.witness` memoises along the tree.
        memo: results of the checks computed once per graph (see :mod:`.findings`).

    ``tried`` is keyed by :data:`Situation`: a time class and the values of the variables the
    state's guards read with the edge part of the memory (``()`` for a machine with neither);
    ``table.cases(*situation)``.
    """

    machine: Machine
    mode: Mode
    tables: dict[str, StateTable]
    guards: Guards
    parents: dict[Configuration, tuple[Configuration, Assignment] | None]
    tried: dict[str, dict[Situation, Configuration]]
    depth: dict[Configuration, int]
    entries: dict[str, Configuration]
    leaving: set[str]
    overflows: dict[int, Overflow] = field(default_factory=dict)
    effects: Effects | None = field(default=None, repr=False)
    edges: dict[str, set[str]] = field(default_factory=dict)
    witness_cache: dict[Configuration, Any] = field(default_factory=dict, repr=False)
    memo: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def reachable_states(self) -> Mapping[str, Configuration]:
        """States of every reachable configuration (a mapping, so ``in`` is fast)."""
        return self.entries

    def next_class(self, config: Configuration) -> Situation:
        """The situation of the tick after ``config``: its time class and the values of the
        variables the state's guards read; ``table.cases(*situation)`` are its cases."""
        table = self.tables[config.state]
        return table.time_class(min(config.ticks + 1, table.cap)), table.seen(config.memory)

    def successor(self, config: Configuration, case: Assignment) -> Configuration | None:
        """The configuration after a tick of ``case`` from ``config``, or ``None`` when the
        actions of the transition it fires would leave a variable's range (the run stops,
        S22). The edge part of the memory is what ``case`` fixes for the edge inputs."""
        table = self.tables[config.state]
        count = table.count_variables
        edge = table.shared.memory_of(case)
        variables = config.memory[:count]
        fired = case.fired
        if fired is None:
            return Configuration(config.state, min(config.ticks + 1, table.cap),
                                 variables + edge)
        transition = table.transitions[fired]
        if transition.actions:
            effects = self.effects if self.effects is not None else Effects(self.machine)
            after = effects.after(transition, variables)
            if isinstance(after, VariableRangeError):
                return None
            variables = after
        return Configuration(table.targets[fired], 0, variables + edge)

    def variables(self, config: Configuration) -> dict[str, int]:
        """The variables' values at ``config``, by name."""
        return {v.name: value  # type: ignore[misc]
                for v, value in zip(self.machine.variables,
                                    config.memory[:len(self.machine.variables)], strict=True)}

    def previous(self, config: Configuration) -> dict[str, Value]:
        """The logical values, at the tick of ``config``, of the inputs read by ``rose()`` /
        ``fell()``: what they compare with at the next tick (S30)."""
        edge = config.memory[len(self.machine.variables):]
        return dict(zip(self.guards.edge_inputs, edge, strict=True))

    def path(self, config: Configuration) -> list[tuple[Configuration, Assignment]]:
        """A shortest run from tick 0 to ``config``: each tick's configuration before it and
        its case, tick 1 first."""
        steps: list[tuple[Configuration, Assignment]] = []
        link = self.parents[config]
        while link is not None:
            steps.append(link)
            link = self.parents[link[0]]
        steps.reverse()
        return steps

    def equivalents(self, before: Configuration, assignment: Assignment) -> list[Assignment]:
        """Cases of the tick after ``before`` that fire like ``assignment``: interchangeable
        in a witness."""
        table = self.tables[before.state]
        cases = table.cases(*self.next_class(before))
        if not table.edges:
            return [a for a in cases if a.fired == assignment.fired]
        memory = table.shared.memory_of(assignment)  # the next memory must be the same too
        return [a for a in cases if a.fired == assignment.fired
                and table.shared.memory_of(a) == memory]


def explore(machine: Machine, mode: Mode, guards: Guards | None = None,
            progress: Progress | None = None) -> Exploration:
    """Breadth-first search of every configuration reachable over all input sequences.

    Raises:
        TooLargeError: a state's ``after`` is longer than :data:`MAX_TICKS_IN_STATE` ticks, its
            guards distinguish more than :data:`MAX_CASES` cases, or more than
            :data:`MAX_CONFIGURATIONS` configurations are reachable (E405); the variables
            reach more than :data:`MAX_VALUATIONS` valuations (E407).
    """
    guards = guards if guards is not None else Guards(machine)
    guards.check_limits()
    tables = {state.name: guards.table(state.name, mode) for state in machine.states}
    # S30: at tick 0 nothing has changed: the edge inputs' values before are their defaults'.
    start = Configuration(machine.initial, 0, (
        *(v.initial for v in machine.variables),
        *(machine.input(name).decode(machine.input(name).default)
          for name in guards.edge_inputs)))
    parents: dict[Configuration, tuple[Configuration, Assignment] | None] = {start: None}
    tried: dict[str, dict[Situation, Configuration]] = {}
    depth = {start: 0}
    entries = {start.state: start}
    leaving: set[str] = set()
    edges: dict[str, set[str]] = {}
    effects = Effects(machine)
    overflows: dict[int, Overflow] = {}
    count_variables = len(machine.variables)
    valuations = {start.memory[:count_variables]}
    final = {state.name for state in machine.states if state.final}
    queue = deque([start])
    new = Configuration._make
    popped = 0
    while queue:
        config = queue.popleft()
        popped += 1
        state, ticks, memory = config
        table = tables[state]
        if ticks < table.cap:
            ticks += 1
        time_class = table.time_class(ticks) if table.cap else 0
        seen = table.seen(memory) if table.reads or table.edges else ()
        classes = tried.get(state)
        if classes is None:
            classes = tried[state] = {}
        if (time_class, seen) not in classes:
            classes[time_class, seen] = config
        if state in final:
            continue  # S16: the run ends there (no transitions; its memory changes nothing)
        next_depth = depth[config] + 1
        variables = memory[:count_variables] if table.edges else memory
        for target, edge, case in table.moves(time_class, seen):
            # A plain tuple equals (and hashes like) the Configuration: build one only when new.
            if target is None:
                key = (state, ticks, variables + edge if edge else memory)
            elif not table.acting:
                key = (target, 0, variables + edge if edge else memory)
            else:
                transition = table.transitions[case.fired]  # type: ignore[index]
                after = effects.after(transition, variables, next_depth)
                if isinstance(after, VariableRangeError):
                    # S22: the run stops at this tick; the first found is a shallowest one.
                    overflows.setdefault(transition.index, Overflow(config, case, after))
                    continue
                key = (target, 0, after + edge)
                if after is not variables and after not in valuations:
                    valuations.add(after)
                    if len(valuations) > MAX_VALUATIONS:
                        raise _too_many_valuations(machine)
            if target is not None:
                edges.setdefault(state, set()).add(target)
                if target != state:
                    leaving.add(state)
            if key not in parents:
                successor = new(key)
                parents[successor] = (config, case)
                depth[successor] = next_depth
                if successor.state not in entries:
                    entries[successor.state] = successor
                queue.append(successor)
        if popped % PROGRESS_EVERY == 0:
            if len(parents) > MAX_CONFIGURATIONS:
                raise too_large(
                    machine, None, f"machine '{machine.name}' is too large to check exactly: "
                    f"more than {MAX_CONFIGURATIONS:,} configurations (state, ticks in state) "
                    "are reachable", "shorten the longest 'after' guards, or split the machine")
            if progress is not None:
                progress(f"exploring (rng {mode}): {len(parents):,} configurations")
    return Exploration(machine, mode, tables, guards, parents, tried, depth, entries, leaving,
                       overflows, effects, edges)


def _too_many_valuations(machine: Machine) -> TooLargeError:
    names = ", ".join(f"{v.name} [{v.range[0]}, {v.range[1]}]" for v in machine.variables)
    return TooLargeError([Diagnostic(
        E407, f"machine '{machine.name}' is too large to check exactly: its variables ({names}) "
        f"reach more than {MAX_VALUATIONS:,} combinations of values, and check follows each "
        "one", machine.variables[0].location or Location(machine.source),
        hint="narrow the variables' ranges to what the design needs")])


def configuration_of(machine: Machine, state: str, time_in_state_ms: int,
                     variables: Mapping[str, int] | None = None,
                     raw_inputs: Mapping[str, RawValue] | None = None) -> Configuration:
    """The configuration of a running machine (e.g. of an interpreter snapshot: its state,
    time in state and, for a machine with variables, its ``variables``).

    ``raw_inputs`` (the snapshot's) give the edge part of the memory of a machine whose guards
    read ``rose()`` / ``fell()`` (S33); without them, the inputs are taken at their defaults.
    """
    cap = _cap(_thresholds(machine.transitions_from(state)), machine.tick_ms)
    memory: Memory = () if variables is None else tuple(
        variables[v.name] for v in machine.variables)
    memory += tuple(item.decode(item.default if raw_inputs is None else raw_inputs[item.name])
                    for item in map(machine.input, edge_inputs(machine)))
    return Configuration(state, min(time_in_state_ms // machine.tick_ms, cap), memory)


def edge_inputs(machine: Machine) -> tuple[str, ...]:
    """The inputs the machine's guards read with ``rose()`` / ``fell()``, in declared order:
    the edge part of a :data:`Memory`."""
    edges = {name for t in machine.transitions for name in edge_names(t.guard)}
    return tuple(i.name for i in machine.inputs if i.name in edges)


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


def input_domain(machine: Machine, item: Input) -> tuple[Value, ...]:
    """The values the analysis tries for ``item``: :func:`readable_values`, or for a number
    input one value per piece of its range cut at the constants its guards use (S17).

    A guard compares a number input only with constants, so every value strictly between two
    neighbouring cut points gives every guard the same result: the cut points and one value
    between each pair cover the whole range exactly. Between two points the default is taken
    if it lies there (so a witness changes fewer cells), else a short number near the middle.
    """
    if item.range is None:
        return readable_values(item)
    low, high = item.range
    constants = {c for t in machine.transitions for c in number_constants(t.guard, item.name)}
    points = sorted({low, high, *(c for c in constants if low <= c <= high)})
    values: list[Value] = []
    for below, above in itertools.pairwise(points):
        values += [below, _between(below, above, item.default)]
    values.append(high)
    return tuple(values)


def _between(below: int | float, above: int | float, default: RawValue) -> int | float:
    """A number strictly between ``below`` and ``above``: ``default`` if it is, else the
    shortest decimal near the middle."""
    if type(default) in (int, float) and below < default < above:  # type: ignore[operator]
        return default  # type: ignore[return-value]
    middle = (below + above) / 2
    for digits in range(16):
        candidate = round(middle, digits)
        if below < candidate < above:
            return int(candidate) if digits == 0 else candidate
    return middle


def raw_for(machine: Machine, name: str, value: Value) -> RawValue:
    """The first raw value of input ``name`` that decodes to ``value``."""
    if machine.input(name).range is not None:
        return value  # a number input's raw value is its value
    for raw, logical in machine.input(name).encoding:
        if same_value(logical, value):
            return raw
    raise KeyError(f"{name} has no raw value for {value!r}")
