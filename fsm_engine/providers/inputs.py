"""Input providers: constant raw values, and a time-ordered script (from rows or a CSV file).

The CSV reader is the one place that parses input scripts; it reports every problem with
file, line and column and never guesses a value.
"""

from __future__ import annotations

import bisect
import csv
import io
import os
from collections.abc import Iterable, Mapping, Sequence
from decimal import Decimal, InvalidOperation
from types import MappingProxyType

from ..codes import E510, E511, E512, E513, E514, E515, E516, E517, E518
from ..errors import Diagnostic, Location, ScriptError, did_you_mean
from ..model import Input, Machine, RawValue

__all__ = ["MAX_SCRIPT_BYTES", "ConstantInputs", "ScriptedInputs", "seconds_to_ms"]

MAX_SCRIPT_BYTES = 16 * 1024 * 1024
"""Input scripts larger than this are refused: a bigger file is not a hand-written scenario."""


class ConstantInputs:
    """The same raw values at every tick; inputs left out keep their declared default."""

    returns_immutable_rows = True

    def __init__(self, values: Mapping[str, RawValue]) -> None:
        self._values: Mapping[str, RawValue] = MappingProxyType(dict(values))

    def read(self, time_ms: int) -> Mapping[str, RawValue]:
        """The constant values."""
        return self._values

    def read_held(self, time_ms: int) -> tuple[Mapping[str, RawValue], int | None]:
        """The constant values, which hold for ever."""
        return self._values, None

    def __repr__(self) -> str:
        return f"ConstantInputs({dict(self._values)!r})"


class ScriptedInputs:
    """Raw values that change at given times: each row holds from its time on.

    Before the first row, inputs hold their declared default. ``rows`` are
    ``(time_ms, values)`` pairs with strictly increasing times; a row may set only some inputs,
    the others keep their value from the row before.
    """

    returns_immutable_rows = True

    def __init__(
        self, rows: Iterable[tuple[int, Mapping[str, RawValue]]], source: str = "<rows>"
    ) -> None:
        self.source = source
        self._times: list[int] = []
        self._values: list[Mapping[str, RawValue]] = []
        merged: dict[str, RawValue] = {}
        for time_ms, values in rows:
            if self._times and time_ms <= self._times[-1]:
                raise ValueError(
                    f"row times must increase: {time_ms} ms after {self._times[-1]} ms"
                )
            merged.update(values)
            self._times.append(time_ms)
            self._values.append(MappingProxyType(dict(merged)))
        self._empty: Mapping[str, RawValue] = MappingProxyType({})

    @property
    def times_ms(self) -> tuple[int, ...]:
        """The time of each row, in milliseconds."""
        return tuple(self._times)

    def read(self, time_ms: int) -> Mapping[str, RawValue]:
        """The values of the last row at or before ``time_ms``."""
        index = bisect.bisect_right(self._times, time_ms) - 1
        return self._values[index] if index >= 0 else self._empty

    def read_held(self, time_ms: int) -> tuple[Mapping[str, RawValue], int | None]:
        """:meth:`read`, and the next row's time (until which it holds), ``None`` after the last."""
        times = self._times
        index = bisect.bisect_right(times, time_ms)
        until = times[index] if index < len(times) else None
        return (self._values[index - 1] if index > 0 else self._empty), until

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str], machine: Machine) -> ScriptedInputs:
        """Read a CSV script (header ``t`` plus one column per input, raw values).

        Raises:
            ScriptError: with every problem found, each at its line and column.
        """
        name = os.fspath(path)
        try:
            with open(path, "rb") as handle:
                data = handle.read(MAX_SCRIPT_BYTES + 1)
        except OSError as exc:
            raise ScriptError(
                [Diagnostic(E510, f"cannot read input script: {exc.strerror}", Location(name))]
            ) from exc
        if len(data) > MAX_SCRIPT_BYTES:
            raise ScriptError(
                [
                    Diagnostic(
                        E510,
                        f"input script is larger than {MAX_SCRIPT_BYTES} bytes",
                        Location(name),
                    )
                ]
            )
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            line = data.count(b"\n", 0, exc.start) + 1
            col = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
            raise ScriptError(
                [
                    Diagnostic(
                        E511,
                        "input script is not UTF-8 text",
                        Location(name, line, col),
                        hint="save the file as UTF-8",
                    )
                ]
            ) from exc
        return cls.from_csv_text(text, machine, source=name)

    @classmethod
    def from_csv_text(cls, text: str, machine: Machine, source: str = "<string>") -> ScriptedInputs:
        """Like :meth:`from_csv`, from text already read."""
        parser = _CsvScript(machine, source)
        rows = parser.parse(text)
        if parser.problems:
            raise ScriptError(parser.problems)
        return cls(rows, source=source)


def _cell_columns(cells: Sequence[str]) -> list[int]:
    # csv gives no offsets; for the unquoted cells input scripts have, this is exact.
    columns, col = [], 1
    for cell in cells:
        columns.append(col)
        col += len(cell) + 1
    return columns


def seconds_to_ms(text: str) -> int | None:
    """Seconds written as text (``"2.5"``) as whole milliseconds, or ``None`` if it is not a
    number >= 0 in whole milliseconds. Exact: decimal arithmetic, never a float."""
    try:
        seconds = Decimal(text.strip())
    except InvalidOperation:
        return None
    if not seconds.is_finite() or seconds < 0:
        return None
    millis = seconds * 1000
    if millis != millis.to_integral_value():
        return None
    return int(millis)


def _match_raw(item: Input, cell: str) -> RawValue | None:
    wanted = cell.strip()
    for raw in item.raw_values:
        if str(raw) == wanted:
            return raw
    return None


class _CsvScript:
    def __init__(self, machine: Machine, source: str) -> None:
        self.inputs = {item.name: item for item in machine.inputs}
        self.source = source
        self.problems: list[Diagnostic] = []

    def problem(
        self, code: str, message: str, line: int, col: int, hint: str | None = None
    ) -> None:
        self.problems.append(Diagnostic(code, message, Location(self.source, line, col), hint=hint))

    def parse(self, text: str) -> list[tuple[int, dict[str, RawValue]]]:
        try:
            records = list(csv.reader(io.StringIO(text, newline=""), strict=True))
        except csv.Error as exc:
            self.problem(E512, f"not a CSV file: {exc}", 1, 1)
            return []
        numbered = [
            (n, rec) for n, rec in enumerate(records, start=1) if any(c.strip() for c in rec)
        ]
        if not numbered:
            self.problem(
                E512, "input script is empty", 1, 1, hint="start with a header: t,<input>,..."
            )
            return []
        header_line, header = numbered[0]
        columns = self.parse_header(header_line, header)
        if columns is None:
            return []
        rows: list[tuple[int, dict[str, RawValue]]] = []
        for line, record in numbered[1:]:
            row = self.parse_row(line, record, columns, rows[-1][0] if rows else None)
            if row is not None:
                rows.append(row)
        return rows

    def parse_header(self, line: int, header: list[str]) -> list[str] | None:
        names = [cell.strip() for cell in header]
        cols = _cell_columns(header)
        if not names or names[0] != "t":
            self.problem(
                E513,
                f"the first column must be 't' (time in seconds), not {names[0]!r}",
                line,
                1,
                hint="header: t," + ",".join(self.inputs),
            )
            return None
        ok = True
        for name, col in zip(names[1:], cols[1:], strict=True):
            if name not in self.inputs:
                hint = did_you_mean(name, self.inputs)
                self.problem(
                    E514,
                    f"unknown input column {name!r}",
                    line,
                    col,
                    hint=hint or "columns: " + ", ".join(self.inputs),
                )
                ok = False
        duplicates = {n for n in names if names.count(n) > 1}
        for name in sorted(duplicates):
            self.problem(E514, f"column {name!r} appears twice", line, cols[names.index(name)])
            ok = False
        return names if ok else None

    def parse_row(
        self, line: int, record: list[str], columns: list[str], previous_ms: int | None
    ) -> tuple[int, dict[str, RawValue]] | None:
        cols = _cell_columns(record)
        if len(record) != len(columns):
            self.problem(
                E515, f"row has {len(record)} cells, the header has {len(columns)}", line, 1
            )
            return None
        time_ms = seconds_to_ms(record[0])
        if time_ms is None:
            self.problem(
                E516,
                f"time {record[0].strip()!r} is not a number of seconds >= 0 in whole milliseconds",
                line,
                1,
                hint="e.g. 0.5",
            )
            return None
        if previous_ms is not None and time_ms <= previous_ms:
            self.problem(
                E517,
                f"time {record[0].strip()} s is not after the previous row's "
                f"{Decimal(previous_ms) / 1000} s",
                line,
                1,
                hint="rows must be in increasing time order",
            )
            return None
        values: dict[str, RawValue] = {}
        for name, cell, col in zip(columns[1:], record[1:], cols[1:], strict=True):
            if not cell.strip():
                continue  # an empty cell keeps the value from the row before
            raw = _match_raw(self.inputs[name], cell)
            if raw is None:
                domain = ", ".join(str(r) for r in self.inputs[name].raw_values)
                self.problem(
                    E518,
                    f"{cell.strip()!r} is not a raw value of {name}",
                    line,
                    col,
                    hint=f"raw values: {domain}",
                )
                continue
            values[name] = raw
        return time_ms, values
