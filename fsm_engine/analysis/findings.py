"""The checks: what the configuration graphs say about a machine, as findings with codes.

Codes are stable and documented in docs/analysis.md: E4xx errors, W4xx warnings, I4xx info.
Reachability-type problems (E401-E403) are judged with the RNG enabled, where every random
value is possible; with ``--rng disabled`` what is lost only because the RNG is disabled is
info (I401-I403). Imports the model, the codes, :mod:`.explore`, :mod:`.stall`
and :mod:`.witness`; never the CLI.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

from ..codes import (
    E401,
    E402,
    E403,
    E404,
    E406,
    I401,
    I402,
    I403,
    I404,
    I416,
    W405,
    W406,
    W407,
    W408,
    W409,
    W410,
    W411,
    W412,
    W413,
    W414,
    W415,
)
from ..errors import Location, Severity, file_order
from ..expr.ast import Const, expression_names
from ..expr.render import value_text
from ..model import Machine, RawValue, Transition, Value
from .explore import (
    Assignment,
    Configuration,
    Exploration,
    Situation,
    readable_values,
    ticks_until,
)
from .graph import bottom_components
from .held import explore_held
from .stall import stalls
from .witness import Witness, build_witness, seconds_text

__all__ = [
    "Finding",
    "dead_transitions",
    "find_all",
    "nondeterminism",
    "overlaps",
    "random_decides",
]

ERROR, WARNING, INFO = Severity.ERROR, Severity.WARNING, Severity.INFO


@dataclass(frozen=True)
class Finding:
    """One result of the analysis.

    Attributes:
        code: stable code, e.g. ``E401``.
        location: where in the YAML file the finding points.
        build: how to build the witness; it is built on first use of :attr:`witness`, so a
            report with thousands of findings builds only the witnesses someone reads.
        overlap: for an overlap (W415, E404, I404), the indexes of the transition that wins
            (fires at the witness's last tick) and of the one that holds too; else ``None``.
    """

    severity: Severity
    code: str
    message: str
    location: Location
    build: Callable[[], Witness] | None = field(default=None, repr=False, compare=False)
    overlap: tuple[int, int] | None = None

    @property
    def has_witness(self) -> bool:
        """Whether the finding comes with a witness (without building it)."""
        return self.build is not None

    @cached_property
    def witness(self) -> Witness | None:
        """A run that shows the finding, when there is one."""
        return None if self.build is None else self.build()

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dictionary."""
        where = self.location
        data: dict[str, Any] = {
            "severity": self.severity.value,
            "code": self.code,
            "message": self.message,
            "location": {"file": where.file, "line": where.line, "col": where.col,
                         "path": where.json_path},
            "witness": None if self.witness is None else self.witness.to_json(),
        }
        if self.overlap is not None:
            data["overlap"] = {"wins": self.overlap[0], "holds_too": self.overlap[1]}
        return data


def _witness(exploration: Exploration, config: Configuration, last: Assignment | None = None,
             cycle: Sequence[tuple[Configuration, Assignment]] = ()) -> Callable[[], Witness]:
    return lambda: build_witness(exploration, config, last, cycle=cycle)


def find_all(checked: Exploration, enabled: Exploration, disabled: Exploration) -> list[Finding]:
    """Every finding for the mode of ``checked``, in file order."""
    found = [
        *_reachability(checked, enabled, disabled),
        *_dead(checked, enabled, disabled),
        *_traps(checked, enabled, disabled),
        *_nondeterminism(checked, enabled),
        *_sink_sets(checked),
        *_may_stall(checked),
        *_always_true(checked),
        *_declarations(checked),
        *_overflows(checked, enabled),
        *_redundant_outputs(checked),
    ]
    return sorted(found, key=file_order)


def _where(machine: Machine, location: Location | None) -> Location:
    return location if location is not None else Location(machine.source)


def _mode_note(checked: Exploration) -> str:
    return f"(rng {checked.mode})"


def _reachability(checked: Exploration, enabled: Exploration,
                  disabled: Exploration) -> Iterator[Finding]:
    machine = checked.machine
    for state in machine.states:
        where = _where(machine, state.location)
        if state.name not in enabled.reachable_states:
            yield Finding(ERROR, E401, f"state '{state.name}' is unreachable: no input "
                          "sequence and no random values lead to it", where)
        elif checked.mode == "disabled" and state.name not in disabled.reachable_states:
            yield Finding(INFO, I401, f"state '{state.name}' is reachable only with the RNG "
                          "enabled; a test with the RNG disabled never gets there", where,
                          _witness(enabled, enabled.entries[state.name]))


def fired_indexes(exploration: Exploration) -> set[int]:
    """Indexes of every transition that fires at some reachable configuration."""
    found: set[int] | None = exploration.memo.get("fired")
    if found is None:
        found = exploration.memo["fired"] = set()
        for state, classes in exploration.tried.items():
            table = exploration.tables[state]
            for situation in classes:
                found.update(table.transitions[p].index
                             for p in table.outcomes(*situation) if p is not None)
    return found


def dead_transitions(exploration: Exploration) -> list[Transition]:
    """Transitions that fire at no reachable configuration, in file order."""
    fired = fired_indexes(exploration)
    return [t for t in exploration.machine.transitions if t.index not in fired]


def _tried_false(exploration: Exploration,
                 transition: Transition) -> tuple[Configuration, Assignment] | None:
    """The shallowest configuration and assignment where ``transition`` is evaluated."""
    table = exploration.tables[transition.source]
    position = table.transitions.index(transition)
    best: tuple[Configuration, Assignment] | None = None
    for situation, config in exploration.tried.get(transition.source, {}).items():
        for assignment in table.cases(*situation):
            if assignment.fired is None or assignment.fired > position:
                if best is None or exploration.depth[config] < exploration.depth[best[0]]:
                    best = (config, assignment)
                break
    return best


def _dead(checked: Exploration, enabled: Exploration,
          disabled: Exploration) -> Iterator[Finding]:
    machine = checked.machine
    dead_enabled = {t.index for t in dead_transitions(enabled)}
    dead_checked = {t.index for t in dead_transitions(checked)}
    for transition in machine.transitions:
        if transition.index not in dead_checked:
            continue
        error = transition.index in dead_enabled
        code, severity = (E402, ERROR) if error else (I402, INFO)
        tried = _tried_false(checked, transition)
        if transition.source not in checked.reachable_states:
            why = f"its state '{transition.source}' is unreachable"
        elif tried is None:
            why = f"an earlier transition of '{transition.source}' always fires first"
        else:
            why = "its guard is false wherever it is evaluated"
        if not error:
            why += " with the RNG disabled; it can fire with the RNG enabled"
        witness = None if tried is None else _witness(checked, *tried)
        yield Finding(severity, code, f"transition {transition.label} [{transition.guard_text}] "
                      f"never fires: {why}", _where(machine, transition.location), witness)


def _traps(checked: Exploration, enabled: Exploration,
           disabled: Exploration) -> Iterator[Finding]:
    machine = checked.machine
    for state in machine.states:
        if state.final:
            continue  # S16: ending the run there is the design, not a trap
        name, where = state.name, _where(machine, state.location)
        if name in enabled.reachable_states and name not in enabled.leaving:
            yield Finding(ERROR, E403, f"state '{name}' is a trap: once entered, no "
                          "transition ever leaves it", where,
                          _witness(enabled, enabled.entries[name]))
        elif (checked.mode == "disabled" and name in disabled.reachable_states
              and name not in disabled.leaving):
            yield Finding(INFO, I403, f"state '{name}' is a trap with the RNG disabled: no "
                          "transition leaves it unless random values vary", where,
                          _witness(disabled, disabled.entries[name]))


def overlaps(exploration: Exploration) -> list[tuple[Transition, Transition, Configuration,
                                                     Assignment]]:
    """Each pair of transitions of a state where the first fires while the second holds too
    (the declared order decides between them), with the shallowest configuration and a case
    of that tick, in file order.

    A tick where an earlier transition fires is no overlap of two later ones: the order never
    picks between them there. Two or more guards hold at some tick exactly when some pair is
    found, so "no overlap" is "no two guards ever hold at once".
    """
    memo: list[tuple[Transition, Transition, Configuration, Assignment]] | None = (
        exploration.memo.get("overlaps"))
    if memo is not None:
        return memo
    found: list[tuple[Transition, Transition, Configuration, Assignment]] = []
    for state, classes in exploration.tried.items():
        table = exploration.tables[state]
        if len(table.transitions) < 2:
            continue
        pairs: dict[tuple[int, int], Assignment] = {}
        where: dict[tuple[int, int], Configuration] = {}
        for situation, config in sorted(classes.items(),
                                        key=lambda item: exploration.depth[item[1]]):
            for pair, case in table.overlapping(*situation).items():
                if pair not in pairs:
                    pairs[pair], where[pair] = case, config
        found.extend((table.transitions[a], table.transitions[b], where[a, b], case)
                     for (a, b), case in pairs.items())
    found.sort(key=lambda item: (item[0].index, item[1].index))
    exploration.memo["overlaps"] = found
    return found


def nondeterminism(exploration: Exploration) -> list[tuple[Transition, Transition, Witness]]:
    """Each overlap (see :func:`overlaps`) with a shortest witness whose last tick fires the
    first transition while the second holds too, in file order."""
    return [(a, b, build_witness(exploration, config, assignment))
            for a, b, config, assignment in overlaps(exploration)]


def random_decides(exploration: Exploration) -> list[str]:
    """Reachable states where a random value decides what fires, in declared order.

    That is where the run is not a function of the inputs alone (the spec's footnote 1: the
    transition rule is generated randomly). The cases of a tick are the leaves of one decision
    tree, so two of them differ only in random values exactly when their inputs agree on every
    name both fix; both then read a random source (the tree split on it), so only cases that
    read one are compared. With the RNG disabled each source has one value, the tree never
    splits on it, and the answer is none: the run is a pure function of the inputs.
    """
    found: list[str] | None = exploration.memo.get("random_decides")
    if found is None:
        decided: set[str] = set()
        done: dict[tuple[int, tuple[int, tuple[int, ...]]], bool] = {}
        for state, classes in exploration.tried.items():
            table = exploration.tables[state]
            for situation in classes:
                key = (id(table.shared), situation)
                if key not in done:
                    done[key] = _random_decides(table.cases(*situation))
                if done[key]:
                    decided.add(state)
        found = exploration.memo["random_decides"] = [
            s for s in exploration.machine.state_names if s in decided]
    return found


def _random_decides(cases: Sequence[Assignment]) -> bool:
    drawing = [(dict(case.inputs), case.fired) for case in cases if case.randoms]
    for position, (inputs, fired) in enumerate(drawing):
        for other, other_fired in drawing[position + 1:]:
            if other_fired != fired and all(other.get(n, v) == v for n, v in inputs.items()):
                return True
    return False


def _values_text(assignment: tuple[tuple[str, Value | RawValue], ...]) -> str:
    shown = [f"{name}={value_text(value)}" for name, value in assignment]
    return ", ".join(shown) if shown else "any inputs"


def _overlap_text(checked: Exploration, config: Configuration, case: Assignment) -> str:
    """The overlap as a concrete valuation: inputs, draws and the time in state of the tick."""
    parts = [f"{name}={value_text(value)}" for name, value in case.inputs] or ["any inputs"]
    if case.randoms:
        parts.append("random " + ", ".join(f"{n}={value_text(v)}" for n, v in case.randoms))
    # The witness reaches ``config`` by a shortest path, so the ticks in state are exact.
    ms = (config.ticks + 1) * checked.machine.tick_ms
    parts.append(f"{seconds_text(ms)} s in state")
    if config.memory:  # S20: what the guards read of the variables
        parts.append(", ".join(f"{n}={v}" for n, v in checked.variables(config).items()))
    return ", ".join(parts)


def _nondeterminism(checked: Exploration, enabled: Exploration) -> Iterator[Finding]:
    """Overlaps: W415 where the declared order decides by design; E404 where the machine
    declares ``exclusive_guards``; I404 (with ``--rng disabled``) for those only random
    values give."""
    machine = checked.machine
    pairs = overlaps(checked)
    seen = {(a.index, b.index) for a, b, _, _ in pairs}
    extra = [] if checked.mode == "enabled" else [
        p for p in overlaps(enabled) if (p[0].index, p[1].index) not in seen]
    main = (E404, ERROR) if machine.exclusive_guards else (W415, WARNING)
    for (code, severity), found, items in ((main, checked, pairs), ((I404, INFO), enabled, extra)):
        note = _mode_note(checked) if found is checked else "(only with the RNG enabled)"
        for a, b, config, case in items:
            when = _overlap_text(found, config, case)
            pair = f"{a.label} [{a.guard_text}] and {b.label} [{b.guard_text}]"
            if code == E404:
                message = (f"nondeterministic {note}: {pair} both hold when {when}, but the "
                           f"machine declares exclusive_guards; the declared order picks "
                           f"{a.label}")
            else:
                message = (f"{pair} overlap {note} when {when}: the declared order decides, "
                           f"{a.label} wins")
            yield Finding(severity, code, message, _where(machine, b.location),
                          _witness(found, config, case), (a.index, b.index))


def _sink_sets(checked: Exploration) -> Iterator[Finding]:
    machine = checked.machine
    graph = _state_graph(checked)
    components = bottom_components(graph)
    cyclic = {s for comp in components.all for s in comp if len(comp) > 1 or s in graph[s]}
    order = {name: i for i, name in enumerate(machine.state_names)}
    for component in components.bottom:
        if len(component) < 2:
            continue  # a single state that is never left is a trap (E403)
        lost = sorted(cyclic - set(component), key=order.__getitem__)
        if not lost:
            continue
        first = min(component, key=order.__getitem__)
        names = ", ".join(sorted(component, key=order.__getitem__))
        yield Finding(WARNING, W405, f"states {{{names}}} form a sink set {_mode_note(checked)}: "
                      f"once entered, {', '.join(repr(s) for s in lost)} can never be reached "
                      "again", _where(machine, machine.state(first).location),
                      _witness(checked, checked.entries[first]))


def _state_graph(exploration: Exploration) -> dict[str, set[str]]:
    """Per reachable state, the states its transitions lead to (a firing self-loop counts)."""
    graph: dict[str, set[str]] = {s: set() for s in exploration.reachable_states}
    for state, targets in exploration.edges.items():
        graph[state].update(targets)
    return graph


def _may_stall(checked: Exploration) -> Iterator[Finding]:
    """W406 where the machine can get stuck in a state whatever the inputs do; I416 where it
    only waits there for as long as its inputs (or random values) keep every way out false."""
    machine = checked.machine
    # A state no transition leaves is a trap, reported as E403.
    found = stalls(checked, (s for s in checked.reachable_states if s in checked.leaving))
    for state in machine.state_names:
        stall = found.get(state)
        if stall is None:
            continue
        if stall.constant is not None:
            how = f"while {_values_text(tuple(stall.constant.items()))}"
        else:
            each = "; ".join(_values_text((*case.inputs, *case.randoms))
                             for _, case in stall.ticks)
            how = f"with values that repeat every {len(stall.ticks)} ticks ({each})"
        loop = next((t for _, case in stall.ticks if case.fired is not None
                     for t in [checked.tables[state].transitions[case.fired]]), None)
        also = "" if loop is None else f"; its self-loop {loop.label} [{loop.guard_text}] fires"
        if stall.stuck_from is not None:
            # The first tick that cannot leave; a state stuck from its entry is a trap (E403).
            ms = (stall.stuck_from + 1) * machine.tick_ms
            code, severity = W406, WARNING
            message = (f"the machine may stay in '{state}' forever {_mode_note(checked)}: "
                       f"from {seconds_text(ms)} s in it on, no input and no random value "
                       f"leads out{also}")
        else:
            code, severity = I416, INFO
            held = ("inputs and random values" if any(case.randoms for _, case in stall.ticks)
                    else "inputs")
            message = (f"the machine waits in '{state}' as long as its {held} keep it there "
                       f"{_mode_note(checked)}: {how}, no transition leaves it{also}")
        yield Finding(severity, code, message, _where(machine, machine.state(state).location),
                      _witness(checked, stall.start, cycle=stall.ticks))


def _always_true(checked: Exploration) -> Iterator[Finding]:
    machine = checked.machine
    # Depends only on the state's guards and the time classes tried: shared by similar states.
    done: dict[tuple[int, tuple[Situation, ...]], list[int]] = {}
    for state, classes in checked.tried.items():
        table = checked.tables[state]
        key = (id(table.shared), tuple(sorted(classes)))
        positions = done.get(key)
        if positions is None:
            cases = [case for c in classes for case in table.cases(*c)]
            positions = done[key] = [
                p for p in range(len(table.transitions))
                if _holds_where_evaluated(cases, p)]
        for position in positions:
            transition = table.transitions[position]
            if transition.guard != Const(True, transition.guard.span):
                yield Finding(WARNING, W407, f"the guard of {transition.label} "
                              f"[{transition.guard_text}] holds wherever it is evaluated "
                              f"{_mode_note(checked)}: it could be written 'true'",
                              _where(machine, transition.guard_location or transition.location))


def _holds_where_evaluated(cases: list[Assignment], position: int) -> bool:
    evaluated = [case.fired == position for case in cases
                 if case.fired is None or case.fired >= position]
    return bool(evaluated) and all(evaluated)


MAX_HELD_PAIRS = 10_000
"""W414 is looked for only while a Mealy machine reaches at most this many (state, held
outputs) pairs (docs/analysis.md)."""


def _redundant_outputs(checked: Exploration) -> Iterator[Finding]:
    """W414: a Mealy transition sets an output to the value it holds every time it fires
    (S27: leaving it out would change nothing), over the exact search with held outputs."""
    machine = checked.machine
    if not any(t.outputs for t in machine.transitions):
        return
    # Over every draw whatever the report's mode: with the RNG disabled a value may be held
    # at each firing only because the disabled value always picks the same way.
    found = explore_held(machine, "enabled", checked.guards, max_pairs=MAX_HELD_PAIRS)
    if found.stopped is not None:
        return
    index = {o.name: k for k, o in enumerate(machine.outputs)}
    for transition in machine.transitions:
        before = found.before.get(transition.index)
        if not before:
            continue  # it never fires: E402 says so
        same = [f"{name}={value}" for name, value in transition.outputs.items()
                if all(held[index[name]] == value for held in before)]
        if same:
            yield Finding(WARNING, W414, f"{transition.label} sets {', '.join(same)}, already "
                          "held every time it fires: leaving it out changes nothing (S27)",
                          _where(machine, transition.location))


def _declarations(checked: Exploration) -> Iterator[Finding]:
    machine, guards = checked.machine, checked.guards
    used_names = {name for t in machine.transitions for name in guards.info(t).names}
    for transition in machine.transitions:
        for ms in guards.info(transition).thresholds:
            if ms % machine.tick_ms:
                yield Finding(WARNING, W408, f"'after {ms}ms' in {transition.label} is not "
                              f"a multiple of the tick ({machine.tick_ms}ms): it holds from "
                              f"{ticks_until(ms, machine.tick_ms) * machine.tick_ms}ms",
                              _where(machine, transition.guard_location or transition.location))
    for item in machine.inputs:
        if item.name not in used_names:
            yield Finding(WARNING, W409, f"input '{item.name}' is never read by a guard",
                          _where(machine, item.location))
        unread = [v for v in item.values if v not in readable_values(item)]
        if unread:
            shown = ", ".join(value_text(v) for v in unread)
            yield Finding(WARNING, W412, f"input '{item.name}' can never read {shown}: no raw "
                          "value of its encoding gives it (S4), so check assumes it never occurs",
                          _where(machine, item.location))
    read_by_actions = {name for t in machine.transitions for a in t.actions
                       for name in expression_names(a.value)}
    for variable in machine.variables:
        if variable.name not in used_names:
            also = " (only actions read it)" if variable.name in read_by_actions else ""
            yield Finding(WARNING, W413, f"variable '{variable.name}' is never read by a "
                          f"guard{also}: it changes no transition, and can only stop the run "
                          "when an action leaves its range", _where(machine, variable.location))
    for source in machine.random_sources:
        if source.name not in used_names:
            yield Finding(WARNING, W410, f"random source '{source.name}' is never read by a "
                          "guard", _where(machine, source.location))
    # A Mealy machine drives its initial outputs and what its transitions set (S26, S27).
    owners = ([machine.start_outputs, *(t.outputs for t in machine.transitions)]
              if machine.is_mealy else [s.outputs for s in machine.states])
    used_values = {(o, v) for outputs in owners for o, v in outputs.items()}
    # A value the machine drives when something goes wrong is used, though no state sets it.
    used_values.update((machine.safe_outputs or {}).items())
    driver = "transition, by initial_outputs" if machine.is_mealy else "state"
    for output in machine.outputs:
        for value in output.values:
            if (output.name, value) not in used_values:
                yield Finding(WARNING, W411, f"output value {output.name}={value} is never "
                              f"driven by any {driver} nor by safe_outputs",
                              _where(machine, output.location))


def _overflows(checked: Exploration, enabled: Exploration) -> Iterator[Finding]:
    """E406: an action that a run can drive out of its variable's range (S22), with the
    shallowest run to the tick where it happens; judged with the RNG enabled too, since an
    overflow a random value leads to is a crash on the robot."""
    machine = checked.machine
    found = dict(enabled.overflows) if checked.mode == "disabled" else {}
    found.update(checked.overflows)
    for index in sorted(found):
        overflow = found[index]
        exploration = checked if index in checked.overflows else enabled
        transition = machine.transitions[index]
        error = overflow.error
        action = transition.actions[error.action]
        low, high = machine.variable(action.target).range
        note = _mode_note(checked) if exploration is checked else "(with the RNG enabled)"
        before = ", ".join(f"{n}={v}" for n, v in exploration.variables(overflow.before).items())
        yield Finding(ERROR, E406, f"an action can leave its variable's range {note}: "
                      f"{transition.label} [{transition.guard_and_actions}] sets "
                      f"{action.target} to {error.value}, outside [{low}, {high}], when it "
                      f"fires with {before}; the run stops there (S22)",
                      _where(machine, transition.location),
                      _witness(exploration, overflow.before, overflow.case))
