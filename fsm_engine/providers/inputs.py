"""Input providers: constant raw values, and a time-ordered script (from rows or a CSV file).

The CSV reader is the one place that parses input scripts; it reports every problem with
file, line and column and never guesses a value.
"""

from __future__ import annotations

import bisect
import collections
import csv
import io
import math
import os
import re
from collections.abc import Iterable, Iterator, Mapping, Sequence
from decimal import Decimal
from types import MappingProxyType
from typing import Any

from ..codes import E512, E513, E514, E515, E516, E517, E518
from ..documents.source import MAX_BYTES, read_source
from ..errors import Diagnostic, Location, ScriptError, clip, did_you_mean, listed
from ..model import Input, Machine, RawValue

__all__ = ["MAX_SCRIPT_BYTES", "MAX_SECONDS", "ConstantInputs", "ScriptedInputs", "seconds_to_ms"]

MAX_SCRIPT_BYTES = MAX_BYTES["script"]
"""Input scripts larger than this are refused (E002): a bigger file is not a scenario."""


MAX_SECONDS = 10_000_000
"""Most seconds any time in a script or option accepts (about 115 days; E502, E516): a run is
counted in milliseconds, and no scenario is longer. Some options accept less."""

_MAX_SECONDS_CHARS = 40
_SECONDS = re.compile(r"\+?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][-+]?[0-9]+)?", re.ASCII)
_MILLISECOND = Decimal("0.001")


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
        # Rows that merge to the same values (exactly: names, values, value types and the sign
        # of a float zero, since -0.0 == 0.0 but a trace shows it as read) share one
        # mapping: a long script of a few readings costs a pointer per row, not a dict per row
        # (1M rows: ~600 MB before), and a reader that decodes each object once decodes each
        # distinct row once.
        shared: dict[tuple[tuple[str, type, RawValue, bool], ...], Mapping[str, RawValue]] = {}
        merged: dict[str, RawValue] = {}
        for time_ms, values in rows:
            if self._times and time_ms <= self._times[-1]:
                raise ValueError(
                    f"row times must increase: {time_ms} ms after {self._times[-1]} ms"
                )
            merged.update(values)
            try:
                key = tuple(sorted(((n, type(v), v, _zero_sign(v)) for n, v in merged.items()),
                                   key=_by_name))
                row = shared.get(key)
                if row is None:
                    row = shared[key] = MappingProxyType(dict(merged))
            except TypeError:  # an unhashable value: not shared; the interpreter refuses it
                row = MappingProxyType(dict(merged))
            self._times.append(time_ms)
            self._values.append(row)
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
        return (self._values[index - 1] if index else self._empty), until

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str], machine: Machine) -> ScriptedInputs:
        """Read a CSV script (header ``t`` plus one column per input, raw values).

        Raises:
            ScriptError: with every problem found, each at its line and column.
        """
        source = read_source(path, "script")
        return cls.from_csv_text(source.text, machine, source=source.name)

    @classmethod
    def from_csv_text(cls, text: str, machine: Machine, source: str = "<string>") -> ScriptedInputs:
        """Like :meth:`from_csv`, from text already read."""
        parser = _CsvScript(machine, source)
        rows: Iterable[tuple[int, Mapping[str, RawValue]]] = parser.parse(text)
        if any(item.latched for item in machine.inputs):
            rows = latch_rows(list(rows), machine)
        script = cls(rows, source=source)
        if parser.problems:
            raise ScriptError(parser.problems, "script")
        return script


def latch_rows(rows: Sequence[tuple[int, Mapping[str, RawValue]]],
               machine: Machine) -> list[tuple[int, Mapping[str, RawValue]]]:
    """``rows`` with every true reading of a latched input held until the tick after it (S18).

    A row between two ticks that makes a latched input true, overwritten by another row before
    the next tick, would be lost: the tick at or after it reads the true raw value instead, and
    from one millisecond later the input reads what the script says again (ticks fall on whole
    periods, so no tick sees that instant but the next one).
    """
    latched = [item for item in machine.inputs if item.latched]
    tick = machine.tick_ms
    times = [time_ms for time_ms, _ in rows]
    merged: list[dict[str, RawValue]] = []
    current: dict[str, RawValue] = {}
    for _, values in rows:
        current = {**current, **values}
        merged.append(current)

    def plain(item: Input, time_ms: int) -> RawValue:
        index = bisect.bisect_right(times, time_ms) - 1
        return merged[index].get(item.name, item.default) if index >= 0 else item.default

    def is_true(item: Input, raw: RawValue) -> bool:
        try:
            return item.decode(raw) is True
        except (KeyError, TypeError):  # not a raw value: the interpreter refuses it
            return False

    extra: dict[int, dict[str, RawValue]] = {}
    for time_ms, values in rows:
        for item in latched:
            raw = values.get(item.name)
            if raw is None or not is_true(item, raw):
                continue
            seen_at = max(tick, -(-time_ms // tick) * tick)  # the tick that reads it
            if is_true(item, plain(item, seen_at)):
                continue  # the tick sees it anyway
            extra.setdefault(seen_at, {})[item.name] = raw
            extra.setdefault(seen_at + 1, {}).setdefault(item.name, plain(item, seen_at + 1))
    if not extra:
        return list(rows)
    by_time = dict(rows)
    return [(time_ms, {**by_time.get(time_ms, {}), **extra.get(time_ms, {})})
            for time_ms in sorted(set(times) | set(extra))]


def _by_name(item: tuple[str, type, RawValue, bool]) -> str:
    return item[0]


def _zero_sign(value: RawValue) -> bool:
    """Whether ``value`` is the float -0.0 (equal to 0.0, and hashed alike, yet read apart)."""
    return type(value) is float and value == 0 and math.copysign(1.0, value) < 0


def _cell_columns(cells: Sequence[str]) -> list[int]:
    # csv gives no offsets; for the unquoted cells input scripts have, this is exact.
    columns, col = [], 1
    for cell in cells:
        columns.append(col)
        col += len(cell) + 1
    return columns


def seconds_to_ms(text: str, most_s: int = MAX_SECONDS) -> int | None:
    """Seconds written as text (``"2.5"``) as whole milliseconds, or ``None`` if it is not a
    number from 0 to ``most_s`` in whole milliseconds. Exact: decimal arithmetic, never a float.

    The one parser of seconds for scripts and options. Safe for any text: the digits are ASCII
    only, and the size is checked before any arithmetic, so ``1e999999`` is ``None`` (not a
    ``decimal.Overflow``) and ``1e-999999`` is not taken for 0.
    """
    stripped = text.strip()
    if len(stripped) > _MAX_SECONDS_CHARS or not _SECONDS.fullmatch(stripped):
        return None
    seconds = Decimal(stripped)
    if seconds.is_zero():
        return 0
    if seconds.adjusted() < -3 or seconds > most_s:  # below a millisecond, or too large
        return None
    millis = seconds.quantize(_MILLISECOND)  # exact: at most 8 + 3 digits
    if millis != seconds:
        return None
    return int(millis.scaleb(3))


def _numbered(records: Any) -> Iterator[tuple[int, list[str]]]:
    """Each record of a ``csv.reader`` with the line it starts on.

    Lines end at ``\n``, ``\r\n`` or ``\r`` (as editors count them, never at U+2028); a
    quoted cell spanning lines does not shift the numbers of the records after it.
    """
    line = 1
    for record in records:
        yield line, record
        line = records.line_num + 1


_NUMBER_CELL = re.compile(r"-?[0-9]{1,20}(\.[0-9]{1,20})?", re.ASCII)


def number_cell(text: str, low: int | float, high: int | float) -> int | float | None:
    """A number input's CSV cell (``25``, ``12.5``, ``-3``) within ``[low, high]``, or ``None``.

    Whole numbers stay ints; NaN, infinities, exponents and anything else are refused (S17).
    """
    if not _NUMBER_CELL.fullmatch(text):
        return None
    value: int | float = float(text) if "." in text else int(text)
    return value if low <= value <= high else None


class _CsvScript:
    def __init__(self, machine: Machine, source: str) -> None:
        self.inputs = {item.name: item for item in machine.inputs}
        # Each input's raw values by how they are written in a cell: one lookup per cell.
        self.raw_by_text = {
            item.name: {str(raw): raw for raw in item.raw_values} for item in machine.inputs
        }
        self.source = source
        self.problems: list[Diagnostic] = []

    def problem(
        self, code: str, message: str, line: int, col: int, hint: str | None = None
    ) -> None:
        self.problems.append(Diagnostic(code, message, Location(self.source, line, col), hint=hint))

    def parse(self, text: str) -> Iterator[tuple[int, dict[str, RawValue]]]:
        """The rows of ``text`` one at a time (a script is never held as a list of records);
        the problems are in :attr:`problems` once the rows are used up."""
        records = csv.reader(io.StringIO(text, newline=""), strict=True)
        columns: list[str] | None = None
        previous_ms: int | None = None
        try:
            for line, record in _numbered(records):
                if not any(cell.strip() for cell in record):
                    continue
                if columns is None:
                    columns = self.parse_header(line, record)
                    if columns is None:
                        return
                    continue
                row = self.parse_row(line, record, columns, previous_ms)
                if row is not None:
                    previous_ms = row[0]
                    yield row
        except csv.Error as exc:
            self.problem(E512, f"not a CSV file: {exc}", records.line_num or 1, 1)
            return
        if columns is None:
            self.problem(
                E512, "input script is empty", 1, 1, hint="start with a header: t,<input>,..."
            )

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
        first_col: dict[str, int] = {}
        for name, col in zip(names, cols, strict=True):
            first_col.setdefault(name, col)
        counted = collections.Counter(names)  # one pass: names.count per name was quadratic
        for name in sorted(n for n, count in counted.items() if count > 1):
            self.problem(E514, f"column {name!r} appears twice", line, first_col[name])
            ok = False
        return names if ok else None

    def parse_row(
        self, line: int, record: list[str], columns: list[str], previous_ms: int | None
    ) -> tuple[int, dict[str, RawValue]] | None:
        if len(record) != len(columns):
            self.problem(
                E515, f"row has {len(record)} cells, the header has {len(columns)}", line, 1
            )
            return None
        time_ms = seconds_to_ms(record[0])
        if time_ms is None:
            self.problem(
                E516,
                f"time {clip(record[0].strip())!r} is not a number of seconds from 0 to "
                f"{MAX_SECONDS} in whole milliseconds",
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
        for index, (name, cell) in enumerate(zip(columns, record, strict=True)):
            if index == 0 or not cell.strip():
                continue  # an empty cell keeps the value from the row before
            item = self.inputs[name]
            if item.range is not None:
                number = number_cell(cell.strip(), *item.range)
                if number is None:
                    unit = f" {item.unit}" if item.unit else ""
                    self.problem(
                        E518,
                        f"{clip(cell.strip())!r} is not a number in the range of {name}",
                        line,
                        _cell_columns(record)[index],
                        hint=f"a number from {item.range[0]} to {item.range[1]}{unit}, "
                             "e.g. 25 or 12.5",
                    )
                    continue
                values[name] = number
                continue
            raw = self.raw_by_text[name].get(cell.strip())
            if raw is None:
                domain = listed(self.inputs[name].raw_values)
                self.problem(
                    E518,
                    f"{cell.strip()!r} is not a raw value of {name}",
                    line,
                    _cell_columns(record)[index],  # only for a problem: most rows have none
                    hint=f"raw values: {domain}",
                )
                continue
            values[name] = raw
        return time_ms, values
