"""The one bounded reader of user files: regular files only, a size limit per kind, UTF-8.

Every user file kind (machine, wiring, arena, robot, input script, trace) is read here, so
each gets the same refusals with the same codes and words: E001 when the file cannot be read
or is not a regular file (a FIFO, a device such as ``/dev/zero``, a directory: refused before
reading, so nothing blocks), E002 when it is larger than its kind's limit, E003 at the line and
column of the first byte that is not UTF-8. Lines are counted as editors count them: a line
ends at ``\\n``, ``\\r\\n`` or a lone ``\\r``, never at U+2028 or U+0085.

Imports only :mod:`fsm_engine.errors` and :mod:`fsm_engine.codes`.
"""

from __future__ import annotations

import bisect
import contextlib
import gc
import os
import re
import stat
from collections.abc import Iterator, Mapping
from contextvars import ContextVar
from dataclasses import dataclass, field
from types import MappingProxyType

from ..codes import E001, E002, E003
from ..errors import Diagnostic, DocumentError, Location, document_error

__all__ = ["KINDS", "MAX_BYTES", "LineIndex", "Source", "decode_source", "limit_for", "paused_gc",
           "read_source", "size_limit", "text_source"]

_MIB = 1024 * 1024

MAX_BYTES: Mapping[str, int] = MappingProxyType({
    "machine": 8 * _MIB,  # a 10,000-state / 40,000-transition machine is about 2.6 MB
    "wiring": _MIB,
    "arena": _MIB,
    "robot": _MIB,
    "script": 16 * _MIB,
    "trace": 256 * _MIB,  # about a million ticks: a day of running at 100 ms
})
"""The largest file accepted of each kind, in bytes (E002); see docs/errors.md#e002."""

KINDS: Mapping[str, str] = MappingProxyType({
    "machine": "machine file", "wiring": "wiring file", "arena": "arena file",
    "robot": "robot file", "script": "input script", "trace": "trace",
})
"""Every user file kind, with the words diagnostics use for it."""

_LIMIT: ContextVar[int | None] = ContextVar("fsm_engine_max_bytes", default=None)
_BREAK = re.compile(r"\r\n|\r|\n")
_BOM = "\ufeff"


@contextlib.contextmanager
def size_limit(max_bytes: int | None) -> Iterator[None]:
    """Within the block, read every kind of file with the limit ``max_bytes`` (``None``: each
    kind's own :data:`MAX_BYTES`). The CLI's ``--max-file-size`` uses this."""
    token = _LIMIT.set(max_bytes)
    try:
        yield
    finally:
        _LIMIT.reset(token)


def limit_for(kind: str, max_bytes: int | None = None) -> int:
    """The size limit for a file of ``kind``: ``max_bytes`` if given, else the one set by
    :func:`size_limit`, else :data:`MAX_BYTES`."""
    if max_bytes is not None:
        return max_bytes
    override = _LIMIT.get()
    return override if override is not None else MAX_BYTES[kind]


@contextlib.contextmanager
def paused_gc() -> Iterator[None]:
    """Pause Python's cyclic garbage collector within the block.

    Reading a large file builds hundreds of thousands of small containers, none of them in a
    cycle; each would otherwise trigger collections that walk all the others (for a
    10,000-state machine, 60 % of the YAML reading time). Nests, and restores the collector
    only if it was on.
    """
    was_on = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_on:
            gc.enable()


class LineIndex:
    """Line and column of a character offset, counting lines as editors do."""

    def __init__(self, text: str) -> None:
        self._starts = [0, *(m.end() for m in _BREAK.finditer(text))]

    def position(self, offset: int) -> tuple[int, int]:
        """The 1-based ``(line, column)`` of the character at ``offset``."""
        line = bisect.bisect_right(self._starts, offset) - 1
        return line + 1, offset - self._starts[line] + 1

    def start(self, line: int) -> int:
        """The offset of the first character of the 1-based ``line``."""
        return self._starts[line - 1]

    @property
    def count(self) -> int:
        """How many lines the text has (a final line break starts no new line of content)."""
        return len(self._starts)


@dataclass(frozen=True, slots=True)
class Source:
    """A user file read and decoded: its text (without a BOM), as the caller named it."""

    name: str
    kind: str
    text: str
    _lines: list[LineIndex] = field(default_factory=list, repr=False, compare=False)

    @property
    def lines(self) -> LineIndex:
        """The line index of :attr:`text`, built on first use."""
        if not self._lines:
            self._lines.append(LineIndex(self.text))
        return self._lines[0]

    def location(self, offset: int, path: tuple[str | int, ...] = ()) -> Location:
        """The :class:`Location` of the character at ``offset``."""
        line, col = self.lines.position(offset)
        return Location(self.name, line, col, path)


def _fail(kind: str, code: str, message: str, where: Location,
          hint: str | None = None) -> DocumentError:
    return document_error(kind, [Diagnostic(code, message, where, hint=hint)])


def _special(mode: int) -> str | None:
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "not a regular file"


def read_source(path: str | os.PathLike[str], kind: str, *,
                max_bytes: int | None = None) -> Source:
    """Read the user file at ``path`` as a ``kind`` file (a key of :data:`KINDS`).

    Never blocks: a FIFO, device, socket or directory is refused before anything is read.

    Raises:
        DocumentError: E001 unreadable or not a regular file, E002 too large, E003 not UTF-8
            (a :class:`~fsm_engine.errors.MachineError` for a machine file, else a
            :class:`~fsm_engine.errors.ScriptError`).
    """
    name = os.fspath(path)
    limit = limit_for(kind, max_bytes)
    noun = KINDS[kind]
    try:
        special = _special(os.stat(name).st_mode)
        if special is None:
            # O_NONBLOCK: should the file be swapped for a FIFO after stat, open still returns.
            fd = os.open(name, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0)
                         | getattr(os, "O_BINARY", 0))
            with os.fdopen(fd, "rb") as handle:
                special = _special(os.fstat(handle.fileno()).st_mode)
                data = b"" if special else handle.read(limit + 1)
    except (OSError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise _fail(kind, E001, f"cannot read the {noun}: {reason}", Location(name)) from exc
    if special is not None:
        raise _fail(kind, E001, f"cannot read the {noun}: it is {special}, not a regular file",
                    Location(name), hint="give the path of a regular file")
    return decode_source(data, name, kind, max_bytes=limit)


def decode_source(data: bytes, name: str, kind: str, *,
                  max_bytes: int | None = None) -> Source:
    """Check the size of ``data`` and decode it as UTF-8 (a BOM is allowed and dropped).

    Raises:
        DocumentError: E002 or E003, as :func:`read_source`.
    """
    _check_size(len(data), name, kind, max_bytes)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        before = data[:exc.start].decode("utf-8-sig")  # valid up to the bad byte
        line, col = LineIndex(before).position(len(before))
        raise _fail(kind, E003, f"the {KINDS[kind]} is not UTF-8: byte 0x{data[exc.start]:02x} "
                    "cannot be decoded", Location(name, line, col),
                    hint="save the file as UTF-8") from exc
    return Source(name, kind, text)


def text_source(text: str, name: str, kind: str, *, max_bytes: int | None = None) -> Source:
    """A :class:`Source` from text already in memory (a BOM is dropped), size-checked.

    Raises:
        DocumentError: E002 when the text is larger than the limit once encoded.
    """
    limit = limit_for(kind, max_bytes)
    if len(text) > limit:
        _check_size(len(text), name, kind, limit)
    _check_size(len(text.encode("utf-8", "surrogatepass")), name, kind, limit)
    return Source(name, kind, text.removeprefix(_BOM))


def _check_size(size: int, name: str, kind: str, max_bytes: int | None) -> None:
    limit = limit_for(kind, max_bytes)
    if size > limit:
        raise _fail(kind, E002, f"the {KINDS[kind]} is larger than {limit} bytes",
                    Location(name), hint="raise the size limit if the file is meant to be "
                    "this large; see docs/errors.md#e002")
