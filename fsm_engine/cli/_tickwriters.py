"""Writers for a run's ticks: ``table`` for people, ``jsonl`` and ``csv`` for programs."""

from __future__ import annotations

import csv
from typing import Protocol, TextIO

from ..interpreter import Snapshot
from ..model import Machine
from ..trace import record_line, snapshot_record


class TickWriter(Protocol):
    """Writes snapshots as they come; ``close`` is called once after the last."""

    def write(self, snapshot: Snapshot) -> None:
        """Write one tick."""
        ...

    def close(self) -> None:
        """Finish the output."""
        ...


class JsonlWriter:
    """One JSON object per tick, flushed per line."""

    def __init__(self, out: TextIO) -> None:
        self.out = out

    def write(self, snapshot: Snapshot) -> None:
        """Write and flush one line."""
        self.out.write(record_line(snapshot_record(snapshot)) + "\n")
        self.out.flush()

    def close(self) -> None:
        """Nothing to finish."""


class CsvWriter:
    """One CSV row per tick: tick, t, state, outputs, raw inputs, variables (if the machine
    declares any), draws, fired."""

    def __init__(self, out: TextIO, machine: Machine) -> None:
        self.out = out
        self.machine = machine
        self.writer = csv.writer(out, lineterminator="\n")
        self.writer.writerow(
            ["tick", "t", "state"]
            + [o.name for o in machine.outputs]
            + [i.name for i in machine.inputs]
            + [v.name for v in machine.variables]
            + [r.name for r in machine.random_sources]
            + ["fired"]
        )

    def write(self, snapshot: Snapshot) -> None:
        """Write one row; a random source not drawn at this tick is an empty cell."""
        fired = snapshot.fired
        self.writer.writerow(
            [snapshot.tick, snapshot.time_ms / 1000, snapshot.state]
            + [snapshot.outputs[o.name] for o in self.machine.outputs]
            + [snapshot.raw_inputs[i.name] for i in self.machine.inputs]
            + [snapshot.variables[v.name] for v in self.machine.variables]
            + [snapshot.draws.get(r.name, "") for r in self.machine.random_sources]
            + [f"{fired.source} -> {fired.target}" if fired else ""]
        )
        self.out.flush()

    def close(self) -> None:
        """Nothing to finish."""


class TableWriter:
    """Aligned columns; only the ticks where something happens, plus the first and the last.

    Column widths come from the declarations, so rows stream out as they are computed.
    """

    def __init__(self, out: TextIO, machine: Machine) -> None:
        self.out = out
        self.machine = machine
        self.previous: Snapshot | None = None
        self.pending: Snapshot | None = None
        self.columns = self._columns()
        self._emit(
            ["tick", "t (s)", "state"]
            + [o.name for o in machine.outputs]
            + [i.name for i in machine.inputs]
            + [v.name for v in machine.variables]
            + ["event"]
        )

    def _columns(self) -> list[int]:
        machine = self.machine
        widths = [6, 8, max([5] + [len(s.name) for s in machine.states])]
        widths += [max([len(o.name)] + [len(v) for v in o.values]) for o in machine.outputs]
        widths += [max([len(i.name)] + [len(str(r)) for r in i.raw_values]) for i in machine.inputs]
        widths += [max(len(v.name), *(len(str(b)) for b in v.range)) for v in machine.variables]
        return widths

    def _emit(self, cells: list[str]) -> None:
        padded = [
            cell.rjust(width) if index < 2 else cell.ljust(width)
            for index, (cell, width) in enumerate(zip(cells, self.columns, strict=False))
        ]
        self.out.write("  ".join(padded + cells[len(self.columns) :]).rstrip() + "\n")

    def _event(self, snapshot: Snapshot) -> str:
        parts = [f"drew {name}={value}" for name, value in snapshot.draws.items()]
        if snapshot.fired is not None:
            fired = snapshot.fired
            parts.append(f"{fired.source} -> {fired.target} [{fired.guard_and_actions}]")
        if snapshot.final:
            parts.append(f"final state {snapshot.state}: the run ends")
        return "; ".join(parts)

    def _row(self, snapshot: Snapshot) -> None:
        self._emit(
            [str(snapshot.tick), f"{snapshot.time_ms / 1000:.3f}", snapshot.state]
            + [snapshot.outputs[o.name] for o in self.machine.outputs]
            + [str(snapshot.raw_inputs[i.name]) for i in self.machine.inputs]
            + [str(snapshot.variables[v.name]) for v in self.machine.variables]
            + [self._event(snapshot)]
        )
        self.out.flush()

    def write(self, snapshot: Snapshot) -> None:
        """Print the tick if something changed; otherwise hold it in case it is the last."""
        previous = self.previous
        interesting = (
            previous is None
            or snapshot.fired is not None
            or bool(snapshot.draws)
            or snapshot.raw_inputs != previous.raw_inputs
        )
        if interesting:
            self._row(snapshot)
            self.pending = None
        else:
            self.pending = snapshot
        self.previous = snapshot

    def close(self) -> None:
        """Print the last tick if it was held back."""
        if self.pending is not None:
            self._row(self.pending)
            self.pending = None


def make_writer(kind: str, out: TextIO, machine: Machine) -> TickWriter:
    """The writer for ``--format kind``."""
    if kind == "jsonl":
        return JsonlWriter(out)
    if kind == "csv":
        return CsvWriter(out, machine)
    return TableWriter(out, machine)
