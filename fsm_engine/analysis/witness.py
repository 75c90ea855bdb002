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
from typing import Any

from ..model import RawValue, Value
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
        rows: raw input values read at ticks 1..``ticks``, one tuple per tick.
        rng: random values in draw order; empty when the run draws nothing.
        disabled: the run was found with the RNG disabled (replay with ``--rng disabled``).
        final: the logical input and random values of the last tick, for findings about that
            tick (nondeterminism, a guard evaluated false, a stall).
        cycle: the last ``cycle`` ticks come back to the configuration they start from and
            repeat for ever (a stall, W406); 0 for other witnesses.
    """

    target: Configuration
    ticks: int
    tick_ms: int
    inputs: tuple[str, ...]
    rows: tuple[tuple[RawValue, ...], ...]
    defaults: tuple[RawValue, ...]
    rng: tuple[RawValue, ...]
    disabled: bool
    final: tuple[tuple[str, Value | RawValue], ...] | None = None
    cycle: int = 0

    @property
    def rng_spec(self) -> str:
        """The ``--rng`` option that replays the draws."""
        if self.disabled or not self.rng:
            return "disabled"
        return "sequence:" + ",".join(str(value) for value in self.rng)

    def csv_text(self) -> str:
        """The input script: a row at time 0, then a row at each tick where a value changes."""
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["t", *self.inputs])
        previous: tuple[RawValue, ...] | None = None
        for tick, row in enumerate(self.rows, start=1):
            if row != previous:
                # Row times are the read times; the first row is at 0 so it holds from tick 1.
                when = 0 if previous is None else tick * self.tick_ms
                writer.writerow([seconds_text(when), *row])
                previous = row
        if previous is None:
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
    path: list[tuple[Configuration, Assignment]] = exploration.path(config)
    tail = list(cycle) if cycle else ([] if last is None else [(config, last)])
    count, rows, rng, final = _script(exploration, path, tail)
    return Witness(config, count, machine.tick_ms, tuple(i.name for i in machine.inputs),
                   rows, tuple(i.default for i in machine.inputs), tuple(rng),
                   exploration.mode == "disabled", final, len(cycle))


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


def _script(
    exploration: Exploration, path: Sequence[tuple[Configuration, Assignment]],
    tail: Sequence[tuple[Configuration, Assignment]],
) -> tuple[int, tuple[tuple[RawValue, ...], ...], list[RawValue],
           tuple[tuple[str, Value | RawValue], ...] | None]:
    """The run's raw input rows (one per tick), its draws in order and its last tick's values.

    Inputs keep their value unless a tick needs another one: a case fixes only what the
    guards read, and on the path to the target an equivalent case (same transition) that
    keeps the current values is taken. That makes the CSV short and easy to read. The
    ``tail`` ticks are taken exactly as given, and decided on the concrete values, so their
    draws are what the interpreter draws.
    """
    machine = exploration.machine
    raw = {i.name: i.default for i in machine.inputs}
    logical: dict[str, Value] = {i.name: i.decode(i.default) for i in machine.inputs}

    # Plain == is exact here: all logical values of one input have the same type.
    def changes(step: Assignment) -> int:
        return sum(logical[name] != value for name, value in step.inputs)

    def apply(step: Assignment) -> None:
        for name, value in step.inputs:
            if logical[name] != value:
                logical[name], raw[name] = value, raw_for(machine, name, value)

    rows: list[tuple[RawValue, ...]] = []
    rng: list[RawValue] = []
    for before, step in path:
        if changes(step):
            step = min(exploration.equivalents(before, step), key=changes)
        apply(step)
        rng.extend(value for _, value in step.randoms)
        rows.append(tuple(raw.values()))
    final = None
    for before, step in tail:
        apply(step)
        drawn = _draws(exploration, before, step, logical)
        rng.extend(drawn.values())
        rows.append(tuple(raw.values()))
        final = (*step.inputs, *{**dict(step.randoms), **drawn}.items())
    return len(rows), tuple(rows), rng, final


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
    view = _ConcreteView(ticks * machine.tick_ms, logical, randoms)
    for transition in table.transitions:
        if exploration.guards.compiled(transition)(view):
            break
    return view.draws


def seconds_text(ms: int) -> str:
    """Milliseconds as seconds for a CSV cell: ``1500`` → ``1.5``, ``3000`` → ``3``."""
    whole, rest = divmod(ms, 1000)
    return f"{whole}.{rest:03d}".rstrip("0").rstrip(".")
