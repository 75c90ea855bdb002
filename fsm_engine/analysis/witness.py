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
            tick (nondeterminism, a guard evaluated false).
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
        return data


def build_witness(exploration: Exploration, config: Configuration,
                  last: Assignment | None = None) -> Witness:
    """The witness of a shortest run to ``config``, plus the tick ``last`` if given."""
    machine = exploration.machine
    path: list[tuple[Configuration | None, Assignment]] = list(exploration.path(config))
    if last is not None:
        path.append((None, last))
    steps, rows = _script(exploration, path)
    rng = tuple(value for step in steps for _, value in step.draws)
    final = None if last is None else (*last.inputs, *last.randoms)
    return Witness(config, len(steps), machine.tick_ms, tuple(i.name for i in machine.inputs),
                   rows, tuple(i.default for i in machine.inputs), rng,
                   exploration.mode == "disabled", final)


def _script(
    exploration: Exploration, path: Sequence[tuple[Configuration | None, Assignment]]
) -> tuple[list[Assignment], tuple[tuple[RawValue, ...], ...]]:
    """The run's assignments and the raw input row read at each of its ticks.

    Inputs keep their value unless a tick needs another one: a state's guards may not read
    them, or may not care (a short-circuited guard); then an equivalent assignment that keeps
    the current values is taken. That makes the CSV short and easy to read.
    """
    machine = exploration.machine
    raw = {i.name: i.default for i in machine.inputs}
    logical: dict[str, Value] = {i.name: i.decode(i.default) for i in machine.inputs}

    # Plain == is exact here: all logical values of one input have the same type.
    def changes(step: Assignment) -> int:
        return sum(logical[name] != value for name, value in step.inputs)

    steps, rows = [], []
    for before, step in path:
        if before is not None and changes(step):
            step = min(exploration.equivalents(before, step), key=changes)
        for name, value in step.inputs:
            if logical[name] != value:
                logical[name], raw[name] = value, raw_for(machine, name, value)
        steps.append(step)
        rows.append(tuple(raw.values()))
    return steps, tuple(rows)


def seconds_text(ms: int) -> str:
    """Milliseconds as seconds for a CSV cell: ``1500`` → ``1.5``, ``3000`` → ``3``."""
    whole, rest = divmod(ms, 1000)
    return f"{whole}.{rest:03d}".rstrip("0").rstrip(".")
