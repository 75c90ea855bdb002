"""Stalls: cycles of ticks in which the machine stays in one state for ever (W406, I416).

Staying means no transition to another state fires: every guard is false, or a self-loop
fires (time in state back to 0). A stall is a cycle of such ticks among the reachable
configurations of the state. The cycle named is, when there is one, a cycle that one set of
values held constant keeps repeating (its cases agree on every name they fix); only when no
such cycle exists is it a cycle whose values change from tick to tick.

A stall is *stuck* when the machine reaches a configuration of the state from which no
input and no random value ever leads out (W406: a design fault, like a trap that opens only
early); otherwise the machine only *waits*: it stays as long as its inputs (or random values)
keep every way out false, and other values would let it leave (I416: reactive design, e.g. a
crossing that shows green until the button is pressed).

Imports the model and :mod:`.explore`; never the CLI.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace

from ..model import Value
from .explore import Assignment, Configuration, Exploration

__all__ = ["Stall", "stalls"]

_SEARCH_BUDGET = 20_000
"""Search steps per state for a cycle with constant values, before settling for any cycle."""

Edge = tuple[Assignment, Configuration]


@dataclass(frozen=True, slots=True)
class Stall:
    """A cycle of ticks in one state that repeats for ever.

    Attributes:
        start: the configuration the cycle starts from and comes back to.
        ticks: each tick of the cycle: the configuration before it and its case.
        constant: the values that, held constant, repeat the cycle; ``None`` when the values
            must change from tick to tick.
        stuck_from: for a stuck stall, the fewest ticks in the state from which no input and
            no random value ever leads out (the tick after it is the first that cannot
            leave); ``None`` when some values at every time in the state would leave it.
    """

    start: Configuration
    ticks: tuple[tuple[Configuration, Assignment], ...]
    constant: dict[str, Value] | None
    stuck_from: int | None = None

    def moved(self, state: str) -> Stall:
        """The same stall in another state with the same guards and self-loops."""
        return Stall(self.start._replace(state=state),
                     tuple((c._replace(state=state), case) for c, case in self.ticks),
                     self.constant, self.stuck_from)


def stalls(exploration: Exploration, states: Iterable[str]) -> dict[str, Stall]:
    """A stall for each of ``states`` that has one.

    Every entry into a state is at time in state 0, so what happens inside a state depends
    only on its guards and on which of its transitions are self-loops: states that share both
    share the search, done once with the state left out. With variables, what happens also
    depends on the values a state is entered with: each state is searched on its own.
    """
    found = {}
    done: dict[tuple[object, ...], Stall | None] = {}
    for state in states:
        table = exploration.tables[state]
        loops = tuple(p for p, target in enumerate(table.targets) if target == state)
        # With variables or edges, what happens inside a state also depends on the memories it
        # is entered with, which are the state's own: no sharing.
        shared = not exploration.machine.variables and not exploration.guards.edge_inputs
        key: tuple[object, ...] = (id(table.shared), loops) if shared else (state,)
        if key not in done:
            done[key] = _search(exploration, state)
        stall = done[key]
        if stall is not None:
            found[state] = stall if stall.start.state == state else stall.moved(state)
    return found


def _search(exploration: Exploration, state: str) -> Stall | None:
    """The stall of ``state``: every configuration of it is reached from time in state 0 (with
    the memory of some reachable entry: the variables' values and, with edges, the values of
    the edge inputs it is entered with).

    A stuck stall is named first: it is the one worth a warning.
    """
    edges: dict[Configuration, list[Edge]] = {}
    exits: set[Configuration] = set()
    pending = list(_entries(exploration, state))
    while pending:
        config = pending.pop()
        if config in edges:
            continue
        edges[config], leaves = _stays(exploration, config)
        if leaves:
            exits.add(config)
        pending.extend(succ for _, succ in edges[config] if succ not in edges)
    # Every case of a stuck configuration stays, and leads to a stuck one: a cycle for ever.
    stuck = set(edges) - _escapable(edges, exits)
    if stuck:
        return replace(_cycle(edges, stuck), stuck_from=min(c.ticks for c in stuck))
    forever = _forever(edges)
    return _cycle(edges, forever) if forever else None


def _entries(exploration: Exploration, state: str) -> list[Configuration]:
    """The configurations ``state`` is entered in: time in state 0, and without variables or
    edges just that; with them, each reachable memory it is entered with."""
    if not exploration.machine.variables and not exploration.guards.edge_inputs:
        return [Configuration(state, 0)]
    index: dict[str, list[Configuration]] | None = exploration.memo.get("entered")
    if index is None:
        index = exploration.memo["entered"] = {}
        for config in exploration.parents:
            if config.ticks == 0:
                index.setdefault(config.state, []).append(config)
    return index.get(state, [])


def _stays(exploration: Exploration, config: Configuration) -> tuple[list[Edge], bool]:
    """The cases of the tick after ``config`` that stay in its state, with where they lead,
    and whether some other case leaves the state (a tick whose actions would leave a
    variable's range stops the run, S22: it stays nowhere, and counts as a way out)."""
    table = exploration.tables[config.state]
    out = []
    leaves = False
    for case in table.cases(*exploration.next_class(config)):
        if case.fired is None or table.targets[case.fired] == config.state:
            successor = exploration.successor(config, case)
            if successor is not None:
                out.append((case, successor))
            else:
                leaves = True
        else:
            leaves = True
    return out, leaves


def _escapable(edges: dict[Configuration, list[Edge]],
               exits: set[Configuration]) -> set[Configuration]:
    """Configurations from which some values, tick after tick, lead out of the state."""
    before: dict[Configuration, set[Configuration]] = {}
    for config, out in edges.items():
        for _, succ in out:
            before.setdefault(succ, set()).add(config)
    found = set(exits)
    pending = list(exits)
    while pending:
        for config in before.get(pending.pop(), ()):
            if config not in found:
                found.add(config)
                pending.append(config)
    return found


def _forever(edges: dict[Configuration, list[Edge]]) -> set[Configuration]:
    """Configurations from which the machine can stay in the state for ever."""
    alive = set(edges)
    changed = True
    while changed:
        changed = False
        for config in list(alive):
            if not any(succ in alive for _, succ in edges[config]):
                alive.discard(config)
                changed = True
    return alive


def _cycle(edges: dict[Configuration, list[Edge]], forever: set[Configuration]) -> Stall:
    # Shallowest first, for a short witness: a configuration k ticks into a state is k ticks
    # deeper than the state's entry. Ties in the order the search found them: a set's order
    # follows the string hashes, which change from run to run (PYTHONHASHSEED), and so would
    # the witness and the docs pages that show it.
    searched = {config: rank for rank, config in enumerate(edges)}
    starts = sorted(forever, key=lambda c: (c.ticks, searched[c]))
    budget = [_SEARCH_BUDGET]
    for start in starts:
        found = _constant_cycle(start, edges, forever, budget)
        if found is not None:
            ticks, values = found
            return Stall(start, tuple(ticks), values)
        if budget[0] <= 0:
            break
    return _any_cycle(starts[0], edges, forever)


def _constant_cycle(start: Configuration, edges: dict[Configuration, list[Edge]],
                    forever: set[Configuration], budget: list[int],
                    ) -> tuple[list[tuple[Configuration, Assignment]], dict[str, Value]] | None:
    """Depth first from ``start``, keeping only cases that agree with the values so far."""
    seen: set[tuple[Configuration, frozenset[tuple[str, Value]]]] = set()
    stack: list[tuple[Configuration, dict[str, Value], list[tuple[Configuration, Assignment]],
                      Iterator[Edge]]] = [(start, {}, [], iter(edges[start]))]
    while stack:
        node, values, path, pending = stack[-1]
        for case, succ in pending:
            if succ not in forever:
                continue
            merged = _merge(values, case.values)
            if merged is None:
                continue
            steps = [*path, (node, case)]
            if succ == start:
                return steps, merged
            key = (succ, frozenset(merged.items()))
            if key in seen:
                continue
            seen.add(key)
            budget[0] -= 1
            if budget[0] <= 0:
                return None
            stack.append((succ, merged, steps, iter(edges[succ])))
            break
        else:
            stack.pop()
    return None


def _merge(values: dict[str, Value], more: dict[str, Value]) -> dict[str, Value] | None:
    """``values`` and ``more`` together, or ``None`` where they disagree on a name."""
    for name, value in more.items():
        if name in values and values[name] != value:
            return None
    return {**values, **more}


def _any_cycle(start: Configuration, edges: dict[Configuration, list[Edge]],
               forever: set[Configuration]) -> Stall:
    """Follow staying ticks from ``start`` until a configuration repeats; that is a cycle."""
    order: dict[Configuration, int] = {}
    walked: list[tuple[Configuration, Assignment]] = []
    node = start
    while node not in order:
        order[node] = len(walked)
        case, succ = next((c, s) for c, s in edges[node] if s in forever)
        walked.append((node, case))
        node = succ
    cycle = walked[order[node]:]
    return Stall(node, tuple(cycle), None)
