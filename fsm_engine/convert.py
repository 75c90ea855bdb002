"""A Mealy machine → the equivalent Moore machine, by state splitting, as machine-file text.

One Moore state for every (state, held outputs) pair the Mealy machine can reach, found by the
exact exploration of :mod:`fsm_engine.analysis.explore` with the held outputs added to each
configuration (outputs never decide a guard, so they only ride along); each transition of a
state is copied to every split of that state, in the same order, with the same guard (so the
same random sources are drawn in the same order, S10), entering the split of its target that
holds what it leaves behind (docs/semantics.md S29). Pure text: the CLI writes the file.
Imports the model, the errors, the code registry, the checks' name limit, the guard AST, the
analysis and the diagram graph's ``one_line``; never the loader, the interpreter or the CLI.
"""

from __future__ import annotations

import json
import re
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .analysis.explore import MAX_CONFIGURATIONS, too_large
from .analysis.held import Held, explore_held, outputs_after, start_outputs
from .checks import MAX_NAME_LENGTH
from .codes import E524, E525
from .errors import Diagnostic, Location, MachineError
from .export.graph import one_line
from .expr.ast import After, BoolOp, Compare, Const, Name, Not, Order, walk
from .model import Machine, Transition

__all__ = ["MAX_SPLIT_STATES", "MooreSplit", "SplitState", "split_to_moore"]

MAX_SPLIT_STATES = 10_000
"""The most Moore states a conversion may write (E525 past it)."""

# What a conversion knows how to carry; anything else (a construct added to the language
# later) is refused by name rather than copied without being understood (E524).
_TOP_KEYS = frozenset({"format", "name", "description", "kind", "tick", "initial", "inputs",
                       "random", "outputs", "initial_outputs", "safe_outputs", "states",
                       "transitions", "exclusive_guards"})
_STATE_KEYS = frozenset({"description", "final", "outputs"})
_TRANSITION_KEYS = frozenset({"from", "to", "guard", "description", "outputs"})
_GUARD_NODES = (After, BoolOp, Compare, Const, Name, Not, Order)
_PLAIN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_DURATION = re.compile(r"[0-9]+(\.[0-9]+)?(ms|s)")
# Words a YAML 1.1 reader would take for something other than text: quoted, for other tools.
_YAML11_WORDS = frozenset({"y", "yes", "n", "no", "true", "false", "on", "off", "null"})


@dataclass(frozen=True, slots=True)
class SplitState:
    """One state of the Moore machine: the Mealy state it copies and the outputs it holds."""

    name: str
    state: str
    held: Mapping[str, str]
    reachable: bool


@dataclass(frozen=True, slots=True)
class MooreSplit:
    """The result of a conversion.

    Attributes:
        text: the Moore machine as a machine file (it loads, and ``check`` runs on it).
        states: the Moore states in written order, the initial one first.
        transitions: per written transition, the index of the Mealy transition it copies.
    """

    text: str
    states: tuple[SplitState, ...]
    transitions: tuple[int, ...]

    def origin(self, name: str) -> SplitState:
        """The split state called ``name``. Raises ``KeyError`` if there is none."""
        for state in self.states:
            if state.name == name:
                return state
        raise KeyError(name)


def split_to_moore(machine: Machine, data: Mapping[str, Any], source: str, *,
                   max_states: int = MAX_SPLIT_STATES) -> MooreSplit:
    """The Moore machine equivalent to the Mealy ``machine`` (S29).

    Args:
        machine: the loaded Mealy machine.
        data: the plain data of its file (inputs, random sources and outputs are copied from
            it as written).
        source: the file's name, quoted in the header comment.
        max_states: refuse to write more Moore states than this (E525).

    Raises:
        MachineError: the machine is not a Mealy machine (E524), would split into more than
            ``max_states`` states (E525), holds a construct the conversion does not
            carry (E524 too), or is too large to explore (E405).
    """
    _refuse_unknown(machine, data)
    outputs = [o.name for o in machine.outputs]
    found = explore_held(machine, "enabled", max_pairs=max_states)
    if found.stopped == "configurations":
        raise too_large(machine, None, f"machine '{machine.name}' is too large to convert: "
                        f"more than {MAX_CONFIGURATIONS:,} configurations (state, ticks in "
                        "state, held outputs) are reachable", "keep it a Mealy machine")
    reachable = set(found.pairs)
    order = {state.name: i for i, state in enumerate(machine.states)}
    # Grouped by state in declared order; within a state, in the order the search met them.
    pairs = dict.fromkeys(sorted(_closed(machine, found.pairs), key=lambda p: order[p[0]]))
    if found.stopped == "pairs" or len(pairs) > max_states:
        raise MachineError([Diagnostic(
            E525, f"machine '{machine.name}' would split into more than {max_states:,} Moore "
            "states (one per reachable state and held outputs)", Location(machine.source),
            hint="keep it a Mealy machine, or give fewer outputs fewer values")])
    names = _names(machine, pairs, outputs)
    by_state: dict[str, list[tuple[str, Held]]] = {}
    for pair in pairs:
        by_state.setdefault(pair[0], []).append(pair)
    lines = _head(machine, data, source, names[(machine.initial, start_outputs(machine))])
    lines.append("states:")
    states = []
    for pair in pairs:
        state = machine.state(pair[0])
        held = dict(zip(outputs, pair[1], strict=True))
        entry: dict[str, Any] = {}
        if state.final:
            entry["final"] = True
        entry["outputs"] = held
        if state.description:
            entry["description"] = state.description
        lines.append(f"  {_key(names[pair])}: {_flow(entry)}")
        states.append(SplitState(names[pair], pair[0], held, pair in reachable))
    copies: list[int] = []
    lines.append("transitions:" if any(machine.transitions_from(p[0]) for p in pairs)
                 else "transitions: []")
    for pair in pairs:
        for transition in machine.transitions_from(pair[0]):
            target = _target(machine, transition, pair[1], pairs, by_state)
            entry = {"from": names[pair], "to": names[target], "guard": transition.guard_text}
            if transition.description:
                entry["description"] = transition.description
            lines.append(f"  - {_flow(entry)}")
            copies.append(transition.index)
    return MooreSplit("\n".join(lines) + "\n", tuple(states), tuple(copies))


def _closed(machine: Machine,
            pairs: dict[tuple[str, Held], None]) -> dict[tuple[str, Held], None]:
    """``pairs`` plus, for a transition into a state with no reachable split (the Mealy
    machine never enters it either), the pair it would enter: every copy needs a target."""
    result = dict(pairs)
    queue = deque(result)
    while queue:
        state, held = queue.popleft()
        for transition in machine.transitions_from(state):
            if any(p[0] == transition.target for p in result):
                continue
            pair = (transition.target, outputs_after(machine, held, transition))
            result[pair] = None
            queue.append(pair)
    return result


def _target(machine: Machine, transition: Transition, held: Held,
            pairs: Mapping[tuple[str, Held], None],
            by_state: Mapping[str, list[tuple[str, Held]]]) -> tuple[str, Held]:
    """The split a copy enters: its target holding what it leaves behind, or, for a copy that
    can never fire from this split (so where it leads changes nothing), the target's first."""
    pair = (transition.target, outputs_after(machine, held, transition))
    return pair if pair in pairs else by_state[transition.target][0]


def _names(machine: Machine, pairs: Mapping[tuple[str, Held], None],
           outputs: list[str]) -> dict[tuple[str, Held], str]:
    """``Turn__Reverse_Forward``: the state, two underscores, the held values; made unique
    (``_2``, ``_3``, …) and at most :data:`MAX_NAME_LENGTH` characters."""
    names: dict[tuple[str, Held], str] = {}
    taken: set[str] = set()
    for pair in pairs:
        base = f"{pair[0]}__{'_'.join(pair[1])}" if outputs else pair[0]
        name, count = base[:MAX_NAME_LENGTH], 1
        while name in taken:
            count += 1
            suffix = f"_{count}"
            name = base[:MAX_NAME_LENGTH - len(suffix)] + suffix
        taken.add(name)
        names[pair] = name
    return names


def _refuse_unknown(machine: Machine, data: Mapping[str, Any]) -> None:
    where = Location(machine.source)
    if not machine.is_mealy:
        raise MachineError([Diagnostic(
            E524, f"machine '{machine.name}' is already a Moore machine", where,
            hint="convert --to moore takes a machine with kind: mealy")])
    problems = [f"the top-level key '{key}'" for key in data if key not in _TOP_KEYS]
    problems += [f"the key '{key}' of state '{name}'"
                 for name, entry in data.get("states", {}).items()
                 for key in entry if key not in _STATE_KEYS]
    problems += [f"the key '{key}' of transitions[{i}]"
                 for i, entry in enumerate(data.get("transitions", []))
                 for key in entry if key not in _TRANSITION_KEYS]
    problems += [f"the guard construct {type(node).__name__} in '{t.guard_text}'"
                 for t in machine.transitions for node in walk(t.guard)
                 if not isinstance(node, _GUARD_NODES)]
    if problems:
        raise MachineError([Diagnostic(
            E524, f"convert --to moore does not carry {what} yet", where,
            hint="convert the machine by hand, or leave that construct out")
            for what in dict.fromkeys(problems)])


def _head(machine: Machine, data: Mapping[str, Any], source: str, initial: str) -> list[str]:
    lines = [f"# Generated by `fsm-engine convert --to moore` from {one_line(source)}: the",
             "# Moore machine equivalent to that Mealy machine, one state per reachable state",
             "# and held outputs (docs/semantics.md S29). Change the Mealy machine, not this.",
             "format: 1", f"name: {_scalar(machine.name)}"]
    if machine.description:
        lines.append(f"description: {_scalar(machine.description)}")
    tick = data["tick"]  # a duration such as 100ms: plain YAML text
    lines += [f"tick: {tick if _DURATION.fullmatch(tick) else _scalar(tick)}",
              f"initial: {_key(initial)}"]
    for section in ("inputs", "random", "outputs"):
        entries = data.get(section)
        if entries:
            lines.append(f"{section}:")
            lines += [f"  {_key(name)}: {_flow(entry)}" for name, entry in entries.items()]
    for key in ("safe_outputs", "exclusive_guards"):
        if key in data:
            lines.append(f"{key}: {_flow(data[key])}")
    return lines


def _key(name: str) -> str:
    return name if _PLAIN.fullmatch(name) and name.lower() not in _YAML11_WORDS else \
        json.dumps(name, ensure_ascii=False)


def _scalar(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, str):
        return _key(value)  # a name as it is, anything else YAML double-quoted
    raise TypeError(f"not a machine-file scalar: {value!r}")


def _flow(value: object) -> str:
    """``value`` as YAML flow text: mappings ``{k: v}``, lists ``[a, b]``, quoted text."""
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_key(k)}: {_flow(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    return _scalar(value)
