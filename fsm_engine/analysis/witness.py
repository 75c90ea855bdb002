"""Witnesses: an input script and an RNG sequence that drive the interpreter to a configuration.

A witness replays with ``fsm-engine run FILE --inputs W.csv --rng SPEC --ticks N``. Its CSV holds
raw values (what ``--inputs`` reads); the RNG sequence lists the values in the order the
interpreter draws them. Imports the model and :mod:`.explore`; never the CLI.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

from ..model import Machine, RawValue, Value
from .explore import Assignment, Configuration, Exploration, raw_for

__all__ = ["Witness", "build_witness", "seconds_text"]


@dataclass(frozen=True, slots=True)
class Witness:
    """A shortest run that shows a finding.

    Attributes:
        target: the configuration reached after ``ticks`` ticks (before the last tick for a
            witness with ``final``).
        ticks: how many ticks to run after tick 0.
        inputs: the input names, in the CSV's column order.
        changes: ``(tick, row)`` for tick 1 and each later tick whose raw input values differ
            from the tick before; a row holds until the next change (see :attr:`rows`).
        rng: random values in draw order; empty when the run draws nothing.
        disabled: the run was found with the RNG disabled (replay with ``--rng disabled``).
        final: the logical input and random values of the last tick, for findings about that
            tick (nondeterminism, a guard evaluated false, a stall).
        cycle: the last ``cycle`` ticks come back to the configuration they start from and
            repeat for ever (a stall, W406); 0 for other witnesses.
        variables: the variables' values at ``target``, by name (empty without variables).
    """

    target: Configuration
    ticks: int
    tick_ms: int
    inputs: tuple[str, ...]
    changes: tuple[tuple[int, tuple[RawValue, ...]], ...]
    defaults: tuple[RawValue, ...]
    rng: tuple[RawValue, ...]
    disabled: bool
    final: tuple[tuple[str, Value | RawValue], ...] | None = None
    cycle: int = 0
    variables: tuple[tuple[str, int], ...] = ()

    @property
    def rng_spec(self) -> str:
        """The ``--rng`` option that replays the draws."""
        if self.disabled or not self.rng:
            return "disabled"
        return "sequence:" + ",".join(str(value) for value in self.rng)

    @property
    def rows(self) -> tuple[tuple[RawValue, ...], ...]:
        """Raw input values read at ticks 1..``ticks``, one tuple per tick."""
        rows: list[tuple[RawValue, ...]] = []
        for position, (tick, row) in enumerate(self.changes):
            until = (self.changes[position + 1][0] if position + 1 < len(self.changes)
                     else self.ticks + 1)
            rows.extend([row] * (until - tick))
        return tuple(rows)

    def csv_text(self) -> str:
        """The input script: a row at time 0, then a row at each tick where a value changes."""
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["t", *self.inputs])
        for tick, row in self.changes:
            # Row times are the read times; the first row is at 0 so it holds from tick 1.
            writer.writerow([seconds_text(0 if tick == 1 else tick * self.tick_ms), *row])
        if not self.changes:
            writer.writerow(["0", *self.defaults])
        return out.getvalue()

    def command(self, machine_path: str, csv_path: str = "WITNESS.csv") -> str:
        """The ``fsm-engine run`` command line that replays this witness."""
        return (f"fsm-engine run {machine_path} --inputs {csv_path} --rng {self.rng_spec} "
                f"--ticks {self.ticks}")

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dictionary: the CSV text, the RNG option and the configuration."""
        data: dict[str, Any] = {
            "state": self.target.state,
            "ticks_in_state": self.target.ticks,
            "ticks": self.ticks,
            "inputs_csv": self.csv_text(),
            "rng": self.rng_spec,
            "rng_sequence": list(self.rng),
        }
        if self.variables:
            data["variables"] = dict(self.variables)
        if self.final is not None:
            data["last_tick"] = dict(self.final)
        if self.cycle:
            data["cycle_ticks"] = self.cycle
        return data


def build_witness(exploration: Exploration, config: Configuration,
                  last: Assignment | None = None, *,
                  cycle: Sequence[tuple[Configuration, Assignment]] = ()) -> Witness:
    """The witness of a shortest run to ``config``.

    Args:
        exploration: the graph ``config`` is in.
        config: the configuration to reach (by the breadth-first tree's parent links).
        last: a case of the tick after ``config`` to end with (the tick a finding is about).
        cycle: ticks (each with its configuration before) that start at ``config`` and come
            back to it; the witness runs them once and they repeat for ever.
    """
    machine = exploration.machine
    tail = list(cycle) if cycle else ([] if last is None else [(config, last)])
    prefix = _prefix(exploration, config)
    logical = dict(zip(_names(machine), prefix.logical, strict=True))
    raw = dict(zip(_names(machine), prefix.raw, strict=True))
    changes = _unlink(prefix.changes)
    rng = [value for chunk in _unlink(prefix.draws) for value in chunk]
    final = None
    previous, ticks = prefix.raw, prefix.ticks
    for before, step in tail:
        _apply(machine, step, logical, raw)
        drawn = _draws(exploration, before, step, logical)
        rng.extend(drawn.values())
        ticks += 1
        row = tuple(raw.values())
        if ticks == 1 or row != previous:
            changes.append((ticks, row))
        previous = row
        final = (*step.inputs, *{**dict(step.randoms), **drawn}.items())
    return Witness(config, ticks, machine.tick_ms, _names(machine), tuple(changes),
                   tuple(i.default for i in machine.inputs), tuple(rng),
                   exploration.mode == "disabled", final, len(cycle),
                   tuple(exploration.variables(config).items()))


class _Link(NamedTuple):
    """A persistent list, newest first: witnesses that share a path share its links."""

    item: Any
    previous: _Link | None


@dataclass(frozen=True, slots=True)
class _Prefix:
    """The script of the shortest run to one configuration, shared with its descendants."""

    ticks: int
    logical: tuple[Value, ...]
    raw: tuple[RawValue, ...]
    changes: _Link | None  # (tick, raw row) at tick 1 and at each change
    draws: _Link | None  # the values drawn at a tick, per tick that draws


def _prefix(exploration: Exploration, config: Configuration) -> _Prefix:
    """The run's script up to ``config``, computed once per configuration of the tree.

    Inputs keep their value unless a tick needs another one: a case fixes only what the
    guards read, and an equivalent case (same transition) that keeps the current values is
    taken. That makes the CSV short and easy to read. Memoised along the breadth-first tree,
    so every witness of a report together cost the size of the tree, not of each path.
    """
    cache: dict[Configuration, _Prefix] = exploration.witness_cache
    machine = exploration.machine
    chain = []
    node = config
    while node not in cache:
        link = exploration.parents[node]
        if link is None:
            defaults = tuple(i.default for i in machine.inputs)
            cache[node] = _Prefix(0, tuple(i.decode(i.default) for i in machine.inputs),
                                  defaults, None, None)
            break
        chain.append((node, link))
        node = link[0]
    names = _names(machine)
    for node, (before, step) in reversed(chain):
        known = cache[before]
        logical = dict(zip(names, known.logical, strict=True))
        raw = dict(zip(names, known.raw, strict=True))

        # Plain == is exact here: all logical values of one input have the same type.
        def changes(case: Assignment, logical: dict[str, Value] = logical) -> int:
            return sum(logical[name] != value for name, value in case.inputs)

        if changes(step):
            step = min(exploration.equivalents(before, step), key=changes)
        _apply(machine, step, logical, raw)
        row = tuple(raw.values())
        ticks = known.ticks + 1
        cache[node] = _Prefix(
            ticks, tuple(logical.values()), row,
            _Link((ticks, row), known.changes) if ticks == 1 or row != known.raw
            else known.changes,
            _Link(tuple(v for _, v in step.randoms), known.draws) if step.randoms
            else known.draws)
    return cache[config]


def _names(machine: Machine) -> tuple[str, ...]:
    return tuple(i.name for i in machine.inputs)


def _unlink(link: _Link | None) -> list[Any]:
    items = []
    while link is not None:
        items.append(link.item)
        link = link.previous
    items.reverse()
    return items


def _apply(machine: Machine, step: Assignment, logical: dict[str, Value],
           raw: dict[str, RawValue]) -> None:
    """Set the inputs ``step`` fixes (raw: the first raw value that decodes to each)."""
    for name, value in step.inputs:
        if logical[name] != value:
            logical[name], raw[name] = value, raw_for(machine, name, value)


class _ConcreteView:
    """A tick with every value known, as the interpreter sees it; records draws in order."""

    __slots__ = ("draws", "inputs", "randoms", "time_in_state_ms")

    def __init__(self, time_in_state_ms: int, inputs: dict[str, Value],
                 randoms: dict[str, RawValue]) -> None:
        self.time_in_state_ms = time_in_state_ms
        self.inputs = inputs
        self.randoms = randoms
        self.draws: dict[str, RawValue] = {}

    def draw(self, name: str) -> RawValue:
        value = self.randoms[name]
        self.draws.setdefault(name, value)
        return value


def _draws(exploration: Exploration, before: Configuration, step: Assignment,
           logical: dict[str, Value]) -> dict[str, RawValue]:
    """What the interpreter draws at the tick after ``before`` with these values, in order.

    A random source the case leaves free takes its first possible value.
    """
    machine = exploration.machine
    table = exploration.tables[before.state]
    randoms = {r.name: r.values[0] if exploration.mode == "enabled" else r.disabled
               for r in machine.random_sources}
    randoms.update(step.randoms)
    ticks = min(before.ticks + 1, table.cap)
    # S20: the guards read the variables as they were before the tick.
    values = {**logical, **exploration.variables(before)} if before.memory else logical
    view = _ConcreteView(ticks * machine.tick_ms, values, randoms)
    for transition in table.transitions:
        if exploration.guards.compiled(transition)(view):
            break
    return view.draws


def seconds_text(ms: int) -> str:
    """Milliseconds as seconds for a CSV cell: ``1500`` → ``1.5``, ``3000`` → ``3``."""
    whole, rest = divmod(ms, 1000)
    return f"{whole}.{rest:03d}".rstrip("0").rstrip(".")
