"""The exact configuration graph of a machine: every (state, time-in-state) pair it can reach.

Time in state matters to a state's guards only through its ``after`` thresholds, so it is
counted in ticks and capped at the tick where the largest threshold holds. Inputs and random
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

from ..codes import E405
from ..errors import Diagnostic, Location, MachineError
from ..expr.ast import after_thresholds, number_constants, referenced_names
from ..expr.evaluate import CompiledGuard, compile_guard, same_value
from ..model import Input, Machine, RawValue, Transition, Value

__all__ = [
    "MAX_CASES",
    "MAX_CONFIGURATIONS",
    "MAX_TICKS_IN_STATE",
    "Assignment",
    "Cases",
    "Configuration",
    "Exploration",
    "GuardInfo",
    "Guards",
    "Mode",
    "Progress",
    "StateTable",
    "TooLargeError",
    "configuration_of",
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


class TooLargeError(MachineError):
    """The machine is past a documented limit of the analysis; the diagnostic names the state."""


class Configuration(NamedTuple):
    """A state and the ticks spent in it, capped where the state's last ``after`` holds."""

    state: str
    ticks: int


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

    __slots__ = ("inputs", "time_in_state_ms")

    def __init__(self, time_in_state_ms: int, known: dict[str, Value]) -> None:
        self.time_in_state_ms = time_in_state_ms
        self.inputs = _PartialValues(known)

    def draw(self, name: str) -> Value:
        return self.inputs[name]


class _TooManyCases(Exception):  # noqa: N818 - translated into TooLargeError by StateTable
    pass


class Cases:
    """What one list of guards (a state's transitions, in order) decides, per time class.

    Shared by every state whose transitions have the same guards, in the same order.
    """

    def __init__(self, guards: tuple[CompiledGuard, ...], thresholds: tuple[int, ...],
                 domains: Mapping[str, tuple[Value, ...]], random_names: frozenset[str]) -> None:
        self._guards = guards
        self._thresholds = thresholds
        self._domains = domains
        self._random_names = random_names
        self.thresholds = thresholds
        self._cases: dict[int, tuple[Assignment, ...]] = {}
        self._outcomes: dict[int, dict[int | None, Assignment]] = {}
        self._pairs: dict[tuple[int, int, int], Assignment | None] = {}
        self._overlapping: dict[int, dict[tuple[int, int], Assignment]] = {}

    def cases(self, time_class: int) -> tuple[Assignment, ...]:
        """Every case of a tick in ``time_class``, up to the first guard that holds."""
        found = self._cases.get(time_class)
        if found is None:
            guards = self._guards

            def first(view: _PartialView) -> int | None:
                for position, guard in enumerate(guards):
                    if guard(view):
                        return position
                return None

            found = self._cases[time_class] = tuple(self._split(time_class, first, False))
        return found

    def outcomes(self, time_class: int) -> Mapping[int | None, Assignment]:
        """The first case for each outcome (the fired position, ``None`` when nothing fires)."""
        found = self._outcomes.get(time_class)
        if found is None:
            found = {}
            for case in self.cases(time_class):
                found.setdefault(case.fired, case)
            self._outcomes[time_class] = found
        return found

    def both(self, time_class: int, first: int, second: int) -> Assignment | None:
        """A case where guard ``first`` fires (no earlier guard holds) while the later guard
        ``second`` holds too: the declared order decides between them. ``None`` if none."""
        key = (time_class, first, second)
        if key not in self._pairs:
            earlier, a, b = self._guards[:first], self._guards[first], self._guards[second]

            # Earlier guards first, as the interpreter tries them: the case reads (and draws)
            # in the interpreter's order, and a tick an earlier guard decides is no overlap.
            def decide(view: _PartialView) -> bool:
                return not any(g(view) for g in earlier) and bool(a(view)) and bool(b(view))

            holding = (case for case in self._split(time_class, decide, True)
                       if case.fired is not None)
            self._pairs[key] = next(holding, None)
        return self._pairs[key]

    def overlapping(self, time_class: int) -> Mapping[tuple[int, int], Assignment]:
        """Each pair of positions ``(first, second)`` such that in ``time_class`` guard
        ``first`` can fire while guard ``second`` holds too, with a case (see :meth:`both`)."""
        found = self._overlapping.get(time_class)
        if found is None:
            count = len(self._guards)
            found = {}
            fires = self.outcomes(time_class)
            for first in range(count):
                if first not in fires:
                    continue  # it never fires here, so the order never picks it
                for second in range(first + 1, count):
                    case = self.both(time_class, first, second)
                    if case is not None:
                        found[first, second] = case
            self._overlapping[time_class] = found
        return found

    def _split(self, time_class: int, decide: Callable[[_PartialView], object],
               as_flag: bool) -> Iterator[Assignment]:
        """Depth first over partial values: split a name only when an evaluation reads it."""
        tis = self._thresholds[time_class - 1] if time_class else 0
        stack: list[dict[str, Value]] = [{}]
        count = 0
        while stack:
            known = stack.pop()
            view = _PartialView(tis, known)
            try:
                result = decide(view)
            except _Unknown as unknown:
                domain = self._domains[unknown.name]
                stack.extend({**known, unknown.name: value} for value in reversed(domain))
                continue
            count += 1
            if count > MAX_CASES:
                raise _TooManyCases
            fired = (0 if result else None) if as_flag else result
            read = view.inputs.read.items()
            inputs = tuple((n, v) for n, v in read if n not in self._random_names)
            randoms = tuple((n, v) for n, v in read if n in self._random_names)
            yield Assignment(inputs, randoms, fired)  # type: ignore[arg-type]


class StateTable:
    """One state's transitions and the cases of its guards, with the state named in errors.

    A *time class* ``c`` means exactly ``c`` of the state's ``after`` thresholds hold.
    """

    def __init__(self, machine: Machine, state: str, cases: Cases,
                 thresholds: tuple[int, ...]) -> None:
        self.machine = machine
        self.state = state
        self.transitions: tuple[Transition, ...] = machine.transitions_from(state)
        self.targets = tuple(t.target for t in self.transitions)
        self.thresholds = thresholds
        self.cap = _cap(thresholds, machine.tick_ms)
        self._tick_ms = machine.tick_ms
        self._cases = cases
        self._moves: dict[int, tuple[tuple[str | None, Assignment], ...]] = {}

    def time_class(self, ticks: int) -> int:
        """The time class of a tick evaluated ``ticks`` ticks after entering the state."""
        return bisect.bisect_right(self.thresholds, ticks * self._tick_ms)

    def cases(self, time_class: int) -> tuple[Assignment, ...]:
        """Every case of a tick in ``time_class`` (see :class:`Cases`)."""
        try:
            return self._cases.cases(time_class)
        except _TooManyCases:
            raise self._too_many() from None

    def outcomes(self, time_class: int) -> Mapping[int | None, Assignment]:
        """What can happen at ``time_class``: the first case for each fired position."""
        try:
            return self._cases.outcomes(time_class)
        except _TooManyCases:
            raise self._too_many() from None

    def overlapping(self, time_class: int) -> Mapping[tuple[int, int], Assignment]:
        """Each pair of positions where the first can fire at ``time_class`` while the second
        holds too, with a case (see :meth:`Cases.both`)."""
        try:
            return self._cases.overlapping(time_class)
        except _TooManyCases:
            raise self._too_many() from None

    def moves(self, time_class: int) -> tuple[tuple[str | None, Assignment], ...]:
        """Per outcome at ``time_class``: the target state (``None``: nothing fires), a case."""
        found = self._moves.get(time_class)
        if found is None:
            targets = self.targets
            found = self._moves[time_class] = tuple(
                (None if fired is None else targets[fired], case)
                for fired, case in self.outcomes(time_class).items())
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
            cases = self._cases[key] = Cases(
                tuple(self.compiled(t) for t in transitions), thresholds,
                self._domains[mode], self._random_names)
        return StateTable(self.machine, state, cases, thresholds)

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
        witness_cache: what :mod:`.witness` memoises along the tree.
        memo: results of the checks computed once per graph (see :mod:`.findings`).
    """

    machine: Machine
    mode: Mode
    tables: dict[str, StateTable]
    guards: Guards
    parents: dict[Configuration, tuple[Configuration, Assignment] | None]
    tried: dict[str, dict[int, Configuration]]
    depth: dict[Configuration, int]
    entries: dict[str, Configuration]
    leaving: set[str]
    witness_cache: dict[Configuration, Any] = field(default_factory=dict, repr=False)
    memo: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def reachable_states(self) -> Mapping[str, Configuration]:
        """States of every reachable configuration (a mapping, so ``in`` is fast)."""
        return self.entries

    def next_class(self, config: Configuration) -> int:
        """The time class of the tick after ``config``."""
        table = self.tables[config.state]
        return table.time_class(min(config.ticks + 1, table.cap))

    def successor(self, config: Configuration, fired: int | None) -> Configuration:
        """The configuration after ``config`` when ``fired`` fires (``None``: nothing)."""
        table = self.tables[config.state]
        if fired is None:
            return Configuration(config.state, min(config.ticks + 1, table.cap))
        return Configuration(table.targets[fired], 0)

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
        cases = self.tables[before.state].cases(self.next_class(before))
        return [a for a in cases if a.fired == assignment.fired]


def explore(machine: Machine, mode: Mode, guards: Guards | None = None,
            progress: Progress | None = None) -> Exploration:
    """Breadth-first search of every configuration reachable over all input sequences.

    Raises:
        TooLargeError: a state's ``after`` is longer than :data:`MAX_TICKS_IN_STATE` ticks, its
            guards distinguish more than :data:`MAX_CASES` cases, or more than
            :data:`MAX_CONFIGURATIONS` configurations are reachable (E405).
    """
    if machine.variables:
        # Not yet: a variable's value is memory the configuration graph does not hold, and an
        # analysis that ignored it would be wrong. Refused, never half supported.
        raise too_large(machine, machine.variables[0].location,
                        "check does not analyse variables yet: the exploration would not be "
                        "exact", "run the machine with `fsm-engine run` meanwhile")
    guards = guards if guards is not None else Guards(machine)
    guards.check_limits()
    tables = {state.name: guards.table(state.name, mode) for state in machine.states}
    start = Configuration(machine.initial, 0)
    parents: dict[Configuration, tuple[Configuration, Assignment] | None] = {start: None}
    tried: dict[str, dict[int, Configuration]] = {}
    depth = {start: 0}
    entries = {start.state: start}
    leaving: set[str] = set()
    queue = deque([start])
    new = Configuration._make
    popped = 0
    while queue:
        config = queue.popleft()
        popped += 1
        state, ticks = config
        table = tables[state]
        if ticks < table.cap:
            ticks += 1
        time_class = table.time_class(ticks) if table.cap else 0
        classes = tried.get(state)
        if classes is None:
            classes = tried[state] = {}
        if time_class not in classes:
            classes[time_class] = config
        next_depth = depth[config] + 1
        for target, case in table.moves(time_class):
            # A plain tuple equals (and hashes like) the Configuration: build one only when new.
            key = (state, ticks) if target is None else (target, 0)
            if target is not None and target != state:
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
    return Exploration(machine, mode, tables, guards, parents, tried, depth, entries, leaving)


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
