"""Traces: a run's ticks as JSON Lines — record dicts, a durable file writer, a tolerant reader.

A trace file is a header line (machine, SHA-256 of the machine file, providers, start time,
versions), one ``"tick"`` line per tick, and an ``"end"`` line when the run ended cleanly. Every
line is flushed as it is written, so a killed process loses at most the line being written; the
reader accepts such a truncated last line with a warning. Imports the model and the
interpreter's Snapshot; never the CLI.
"""

from __future__ import annotations

import contextlib
import datetime
import hashlib
import json
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, TextIO

from ._version import __version__
from .codes import E701, E703, W701
from .documents.source import read_source
from .errors import Diagnostic, Location, ScriptError, Severity, clip, lone_surrogate
from .interpreter import Snapshot
from .model import Machine, Transition

__all__ = [
    "MAX_TRACE_LINE",
    "TRACE_FORMAT",
    "Trace",
    "TraceTick",
    "TraceWriter",
    "file_sha256",
    "read_trace",
    "record_line",
    "snapshot_record",
    "transition_record",
]

TRACE_FORMAT = 1
"""The version of the trace file layout, in every header."""


def transition_record(transition: Transition | None) -> dict[str, Any] | None:
    """``{"index", "from", "to", "guard"}`` for a transition, ``None`` for none."""
    if transition is None:
        return None
    return {
        "index": transition.index,
        "from": transition.source,
        "to": transition.target,
        "guard": transition.guard_text,
    }


def snapshot_record(snapshot: Snapshot) -> dict[str, Any]:
    """The JSON object of one tick: tick, t (seconds), state, outputs, inputs, draws, fired.

    The tick that enters a final state also has ``"final": true`` (only then, so traces of
    machines without final states keep their exact layout). A machine with variables has
    ``"variables"`` after ``"inputs"``: every variable's value after the tick (S24); a machine
    without has no such key.
    """
    record = {
        "tick": snapshot.tick,
        "t": snapshot.time_ms / 1000,
        "state": snapshot.state,
        "time_in_state": snapshot.time_in_state_ms / 1000,
        "outputs": dict(snapshot.outputs),
        "inputs": dict(snapshot.raw_inputs),
        "draws": dict(snapshot.draws),
        "fired": transition_record(snapshot.fired),
    }
    if snapshot.variables:
        record = _with_variables(record, snapshot.variables)
    if snapshot.final:
        record["final"] = True
    return record


def _with_variables(record: dict[str, Any], variables: Mapping[str, int]) -> dict[str, Any]:
    """``record`` with ``"variables"`` placed right after ``"inputs"``."""
    placed: dict[str, Any] = {}
    for key, value in record.items():
        placed[key] = value
        if key == "inputs":
            placed["variables"] = dict(variables)
    return placed


def record_line(record: dict[str, Any]) -> str:
    """One JSON Lines line (no newline): compact, keys in insertion order, non-ASCII kept."""
    return json.dumps(record, ensure_ascii=False, separators=(",", ":"))


def file_sha256(path: str | os.PathLike[str]) -> str | None:
    """Hex SHA-256 of a file's bytes, or ``None`` if it cannot be read (e.g. ``<string>``)."""
    try:
        with open(path, "rb") as handle:
            return hashlib.sha256(handle.read()).hexdigest()
    except OSError:
        return None


class TraceWriter:
    """Writes a trace file line by line, flushing each line.

    Args:
        out: the open text stream to write to (closed by :meth:`close`).
        machine: the machine being run; its ``source`` file is hashed into the header.
        providers: how inputs, random values and the clock were provided, for the header.
    """

    def __init__(self, out: TextIO, machine: Machine, providers: Mapping[str, Any]) -> None:
        self._out = out
        self._write({
            "type": "header",
            "format": TRACE_FORMAT,
            "machine": machine.name,
            "machine_file": machine.source,
            "sha256": file_sha256(machine.source),
            "tick_ms": machine.tick_ms,
            "providers": dict(providers),
            "started": datetime.datetime.now(datetime.timezone.utc).isoformat(),
            "fsm_engine": __version__,
        })

    @classmethod
    def open(cls, path: str | os.PathLike[str], machine: Machine,
             providers: Mapping[str, Any]) -> TraceWriter:
        """A writer on a new file at ``path``.

        Raises:
            ScriptError: the file cannot be created.
        """
        try:
            # backslashreplace: a file name Python could only decode with surrogate escapes
            # (bytes that are not UTF-8) is written as a JSON \udcXX escape, not refused.
            out = open(path, "w", encoding="utf-8",  # noqa: SIM115 - closed by close()
                       errors="backslashreplace")
        except OSError as exc:
            raise ScriptError([Diagnostic(E701, f"cannot write the trace: {exc.strerror}",
                                          Location(os.fspath(path)))]) from exc
        try:
            return cls(out, machine, providers)
        except OSError as exc:  # the header did not fit (a full disk, /dev/full)
            with contextlib.suppress(OSError):
                out.close()
            raise ScriptError([Diagnostic(E701, f"cannot write the trace: {exc.strerror}",
                                          Location(os.fspath(path)))]) from exc

    def _write(self, record: dict[str, Any]) -> None:
        self._out.write(record_line(record) + "\n")
        self._out.flush()

    def tick(self, snapshot: Snapshot, faults: Iterable[Mapping[str, Any]] = (),
             **extra: Any) -> None:
        """Write one tick: the snapshot's record, its faults and any ``extra`` fields."""
        self._write({"type": "tick", **snapshot_record(snapshot),
                     "faults": [dict(f) for f in faults], **extra})

    def close(self, **end: Any) -> None:
        """Write the ``"end"`` line with ``end``'s fields, sync to disk and close."""
        self._write({"type": "end", **end})
        # Not a real file (a StringIO in tests): nothing to sync.
        with contextlib.suppress(OSError, ValueError):
            os.fsync(self._out.fileno())
        self._out.close()

    def close_quietly(self, **end: Any) -> bool:
        """:meth:`close`, but a failing write (a full disk) is swallowed; ``False`` if it was.

        For the end of a run that is already ending because the trace (or stdout) failed.
        """
        try:
            self.close(**end)
        except OSError:
            with contextlib.suppress(OSError):
                self._out.close()
            return False
        return True


@dataclass(frozen=True, slots=True)
class TraceTick:
    """One tick line of a trace file.

    Attributes:
        line: its line number in the file.
        stepped: the machine stepped at this tick (``False``: a faulty real-time tick).
        record: the whole JSON object, for fields not listed here.
    """

    line: int
    tick: int
    state: str
    outputs: Mapping[str, str]
    inputs: Mapping[str, int | str]
    draws: Mapping[str, int | str]
    fired: Mapping[str, Any] | None
    faults: tuple[Mapping[str, Any], ...]
    stepped: bool
    record: Mapping[str, Any] = field(repr=False)
    variables: Mapping[str, int] | None = None
    """The recorded variables (S24), or ``None`` for a trace without them."""


@dataclass(frozen=True, slots=True)
class Trace:
    """A trace file as read: header, ticks, the end line if any, and warnings."""

    source: str
    header: Mapping[str, Any]
    ticks: tuple[TraceTick, ...]
    end: Mapping[str, Any] | None
    warnings: tuple[Diagnostic, ...]


def read_trace(path: str | os.PathLike[str]) -> Trace:
    """Read a trace file written by :class:`TraceWriter`.

    A last line cut short (no newline, not JSON) is dropped with a warning (W701).

    Raises:
        ScriptError: the file cannot be read, or a line is not a trace record; each problem
            names the file and line.
    """
    source = read_source(path, "trace")
    # Only \n ends a JSON Lines record: a lone \r or U+2028 may sit inside a JSON string.
    lines = source.text.split("\n")
    return _TraceParser(source.name).parse(lines)


MAX_TRACE_LINE = 1_000_000
"""Longest trace line read (E703), in characters: a tick record is a few hundred."""

_MAX_INT_DIGITS = 30


class _RefusedNumberError(ValueError):
    pass


def _bounded_int(text: str) -> int:
    if len(text.lstrip("-")) > _MAX_INT_DIGITS:
        raise _RefusedNumberError(f"a number of {len(text)} digits; at most {_MAX_INT_DIGITS}")
    return int(text)


def _no_constant(text: str) -> Any:
    raise _RefusedNumberError(f"{text} is not a finite number")


def _has_surrogate(value: object) -> bool:
    # An explicit stack: a record is already decoded, but its depth is the file's choice.
    stack = [value]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            if lone_surrogate(item) is not None:
                return True
        elif isinstance(item, dict):
            stack.extend(item)
            stack.extend(item.values())
        elif isinstance(item, list):
            stack.extend(item)
    return False


_TICK_FIELDS: dict[str, tuple[type, ...]] = {
    "tick": (int,), "state": (str,), "outputs": (dict,), "inputs": (dict,), "draws": (dict,),
    "fired": (dict, type(None)), "faults": (list,),
}


class _TraceParser:
    def __init__(self, source: str) -> None:
        self.source = source
        self.problems: list[Diagnostic] = []
        self.warnings: list[Diagnostic] = []

    def problem(self, line: int, message: str, col: int | None = None,
                hint: str | None = None) -> None:
        self.problems.append(Diagnostic(E703, message, Location(self.source, line, col),
                                        hint=hint))

    def parse(self, lines: list[str]) -> Trace:
        truncated = lines[-1] != ""  # a complete file ends with a newline
        if not truncated:
            lines = lines[:-1]
        header: dict[str, Any] = {}
        ticks: list[TraceTick] = []
        end: dict[str, Any] | None = None
        last_stepped: TraceTick | None = None
        for number, text in enumerate(lines, start=1):
            record = self.decode(number, text, last=truncated and number == len(lines))
            if record is None:
                continue
            kind = record.get("type")
            if number == 1:
                header = self.header(record)
            elif kind == "tick":
                tick = self.tick(number, record)
                if tick is not None and self.in_order(tick, last_stepped):
                    ticks.append(tick)
                    if tick.stepped:
                        last_stepped = tick
            elif kind == "end":
                end = record
            else:
                self.problem(number, f"unknown record type {kind!r}", hint="expected tick or end")
            if len(self.problems) >= 20:
                break
        if not lines:
            self.problem(1, "the trace is empty; expected a header line")
        if self.problems:
            raise ScriptError(self.problems, "trace")
        return Trace(self.source, header, tuple(ticks), end, tuple(self.warnings))

    def decode(self, number: int, text: str, *, last: bool) -> dict[str, Any] | None:
        if len(text) > MAX_TRACE_LINE:
            self.problem(number, f"the line is longer than {MAX_TRACE_LINE} characters",
                         hint="a tick record is a few hundred characters")
            return None
        try:
            record = json.loads(text, parse_int=_bounded_int, parse_constant=_no_constant)
        except json.JSONDecodeError as exc:
            if last:
                self.warnings.append(Diagnostic(
                    W701, "the last line is cut short (the run was killed while writing it); "
                    "ignored", Location(self.source, number), Severity.WARNING))
            else:
                self.problem(number, f"not JSON: {exc.msg}", exc.colno)
            return None
        except _RefusedNumberError as exc:
            self.problem(number, str(exc), hint="a trace records whole numbers and text only")
            return None
        except RecursionError:  # json's own recursion limit: [[[[... a hundred thousand deep
            self.problem(number, "the JSON is nested too deeply to be a trace record")
            return None
        if not isinstance(record, dict):
            self.problem(number, "not a trace record (a JSON object)")
            return None
        # Only file names in a header may hold surrogate escapes (undecodable bytes of a path).
        if "\\u" in text and record.get("type") != "header" and _has_surrogate(record):
            self.problem(number, "the line holds a lone surrogate (a \\udXXX escape), which is "
                         "not a character")
            return None
        return record

    def in_order(self, tick: TraceTick, previous: TraceTick | None) -> bool:
        """A stepped tick comes after the previous stepped one (a real-time run repeats the
        machine's tick number only on ticks it did not step)."""
        if previous is None or not tick.stepped or tick.tick > previous.tick:
            return True
        again = "is recorded again" if tick.tick == previous.tick else "comes after tick " \
            f"{previous.tick}"
        self.problem(tick.line, f"tick {tick.tick} {again} (line {previous.line})",
                     hint="each tick has one line, in increasing order; was the file edited?")
        return False

    def header(self, record: dict[str, Any]) -> dict[str, Any]:
        if record.get("type") != "header":
            self.problem(1, "the first line is not a trace header",
                         hint="is this a trace written by fsm-engine run --trace?")
        elif record.get("format") != TRACE_FORMAT:
            self.problem(1, f"trace format {record.get('format')!r} is not supported",
                         hint=f"this fsm-engine reads format {TRACE_FORMAT}")
        return record

    def tick(self, number: int, record: dict[str, Any]) -> TraceTick | None:
        for name, types in _TICK_FIELDS.items():
            value = record.get(name)
            if not isinstance(value, types) or isinstance(value, bool):
                self.problem(number, f"tick record has no valid {name!r} "
                             f"(got {clip(repr(value))})")
                return None
        for name, allowed in (("outputs", (str,)), ("inputs", (int, float, str)),
                              ("draws", (int, str))):
            for key, value in record[name].items():
                if not isinstance(value, allowed) or isinstance(value, bool):
                    kind = "an output value" if name == "outputs" else "a raw value"
                    self.problem(number, f"{name}: {clip(key)!r} is {clip(repr(value))}, "
                                 f"not {kind}")
                    return None
        variables = record.get("variables")
        if variables is not None and not (
                isinstance(variables, dict)
                and all(isinstance(v, int) and not isinstance(v, bool)
                        for v in variables.values())):
            self.problem(number, f"'variables' is {clip(repr(variables))}, not a mapping of "
                         "variable names to integers")
            return None
        fired = record["fired"]
        if fired is not None and not (isinstance(fired.get("from"), str)
                                      and isinstance(fired.get("to"), str)):
            self.problem(number, "'fired' needs 'from' and 'to' state names")
            return None
        return TraceTick(number, record["tick"], record["state"], record["outputs"],
                         record["inputs"], record["draws"], fired, tuple(record["faults"]),
                         record.get("stepped", True) is not False, record, variables)
