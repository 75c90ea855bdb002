"""Strict YAML reading: a machine file → plain data plus where every value and key was written.

The data is built from PyYAML *events* (``yaml.parse``), never from ``yaml.load`` or
``yaml.compose``, so nothing here recurses and every construct we refuse is refused with a
position before any data exists: duplicate keys, anchors and aliases (no alias bombs), nesting
deeper than :data:`MAX_DEPTH`, non-text keys, explicit tags, several documents. Plain scalars
resolve by the YAML 1.2 core schema, so ``on``/``off``/``yes``/``no`` stay text.

Imports only :mod:`fsm_engine.errors` from the package; never the loader, the interpreter, the
cli or the exporters.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

import yaml

from .codes import E001, E002, E003, E004, E005, E006, E007, E008, E009, E010, E011, E012
from .errors import Diagnostic, Location, MachineError, clip, file_order, lone_surrogate

__all__ = [
    "MAX_DEPTH",
    "MAX_FILE_BYTES",
    "DataPath",
    "ScalarInfo",
    "YamlDocument",
    "read_yaml_bytes",
    "read_yaml_file",
    "read_yaml_text",
    "resolve_scalar",
]

MAX_FILE_BYTES = 1024 * 1024
"""Largest machine file accepted (E002); a machine is a few kilobytes."""

MAX_DEPTH = 20
"""Deepest nesting of mappings and sequences accepted (E007); the format needs four."""

_MAX_DIAGNOSTICS = 100
"""Stop collecting after this many problems: a garbled file would otherwise bury the first one."""

DataPath = tuple[str | int, ...]
"""Keys and indices from the document root to a value: ``("transitions", 3, "guard")``."""

_BOM = "\ufeff"
_INT_DEC = re.compile(r"[-+]?[0-9]+")
_INT_OCT = re.compile(r"0o[0-7]+")
_INT_HEX = re.compile(r"0x[0-9a-fA-F]+")
_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")
_INF = re.compile(r"[-+]?\.(inf|Inf|INF)")
_NAN = re.compile(r"\.(nan|NaN|NAN)")
_NULLS = frozenset({"", "~", "null", "Null", "NULL"})
_TRUES = frozenset({"true", "True", "TRUE"})
_FALSES = frozenset({"false", "False", "FALSE"})


class _Mark(Protocol):
    """What PyYAML's pure and C marks share."""

    line: int
    column: int
    index: int


@dataclass(frozen=True, slots=True)
class ScalarInfo:
    """How a scalar was written, so positions inside it (a guard's columns) can be mapped back.

    Attributes:
        style: ``None`` for plain, ``"'"`` or ``'"'`` for quoted, ``"|"`` or ``">"`` for block.
        verbatim: the value is exactly the characters of one source line (inside the quotes,
            if any): no folding, no escapes. Only then is ``column + offset`` exact.
    """

    style: str | None
    verbatim: bool

    @property
    def value_offset(self) -> int | None:
        """Columns from the scalar's first character to the value's first, when ``verbatim``."""
        if not self.verbatim:
            return None
        return 1 if self.style in ("'", '"') else 0


@dataclass(frozen=True, slots=True)
class YamlDocument:
    """A document read strictly: the data and where each part of it was written.

    Attributes:
        data: the top-level mapping (``dict``/``list``/``str``/``int``/``float``/``bool``/``None``).
        source: the file name as the caller gave it, used in every Location.
        values: Location of every value, by data path (the root is ``()``).
        keys: Location of every mapping key, by the data path of its value.
        scalars: how every scalar value was written, by data path.
    """

    data: dict[str, Any]
    source: str
    values: Mapping[DataPath, Location] = field(default_factory=dict)
    keys: Mapping[DataPath, Location] = field(default_factory=dict)
    scalars: Mapping[DataPath, ScalarInfo] = field(default_factory=dict)

    def value_location(self, path: DataPath) -> Location:
        """Where the value at ``path`` is, or its nearest written ancestor for a missing one."""
        for cut in range(len(path), -1, -1):
            found = self.values.get(path[:cut])
            if found is not None:
                return Location(self.source, found.line, found.col, tuple(path))
        return Location(self.source, path=tuple(path))

    def key_location(self, path: DataPath) -> Location:
        """Where the key of the value at ``path`` is; the value's location if it has no key."""
        found = self.keys.get(path)
        return found if found is not None else self.value_location(path)


def resolve_scalar(text: str) -> str | int | float | bool | None:
    """Resolve a *plain* scalar by the YAML 1.2 core schema.

    Only ``true``/``True``/``TRUE`` and the ``false`` forms are booleans; ``on``, ``yes``, ``n``
    and the like stay text. Integers too long to convert stay text as well.
    """
    if text in _NULLS:
        return None
    if text in _TRUES:
        return True
    if text in _FALSES:
        return False
    try:
        if _INT_DEC.fullmatch(text):
            return int(text, 10)
        if _INT_OCT.fullmatch(text):
            return int(text[2:], 8)
        if _INT_HEX.fullmatch(text):
            return int(text[2:], 16)
    except ValueError:  # beyond Python's int-from-text digit limit
        return text
    if _FLOAT.fullmatch(text):
        return float(text)
    if _INF.fullmatch(text):
        return -math.inf if text.startswith("-") else math.inf
    if _NAN.fullmatch(text):
        return math.nan
    return text


def read_yaml_file(path: str | os.PathLike[str]) -> YamlDocument:
    """Read a file strictly. Raises :class:`MachineError` (E001-E010) on any problem."""
    source = str(os.fspath(path))
    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_FILE_BYTES + 1)
    except (OSError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise MachineError(
            [Diagnostic(E001, f"cannot read the file: {reason}", Location(source))]
        ) from exc
    return read_yaml_bytes(data, source)


def read_yaml_bytes(data: bytes, source: str) -> YamlDocument:
    """Decode UTF-8 (a BOM is allowed) and read strictly. Raises :class:`MachineError`."""
    if len(data) > MAX_FILE_BYTES:
        raise MachineError([_too_big(source)])
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise MachineError([_bad_utf8(data, exc, source)]) from exc
    return read_yaml_text(text, source)


def read_yaml_text(text: str, source: str) -> YamlDocument:
    """Read YAML text strictly. Raises :class:`MachineError` with every problem found."""
    if len(text) > MAX_FILE_BYTES or len(text.encode("utf-8", "surrogatepass")) > MAX_FILE_BYTES:
        raise MachineError([_too_big(source)])
    if text.startswith(_BOM):
        text = text[1:]
    builder = _Builder(text, source)
    try:
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            builder.feed(event)
            if builder.fatal:
                break
    except yaml.MarkedYAMLError as exc:
        builder.syntax_error(exc)
    except yaml.reader.ReaderError as exc:
        builder.reader_error(exc)
    except yaml.YAMLError as exc:
        builder.add(E004, f"YAML syntax error: {exc}", Location(source))
    if builder.diagnostics:
        raise MachineError(sorted(builder.diagnostics, key=file_order))
    return YamlDocument(builder.root, source, builder.values, builder.keys, builder.scalars)


def _too_big(source: str) -> Diagnostic:
    return Diagnostic(
        E002,
        f"the file is larger than {MAX_FILE_BYTES} bytes; a machine file is a few kilobytes",
        Location(source),
    )


def _bad_utf8(data: bytes, exc: UnicodeDecodeError, source: str) -> Diagnostic:
    start = exc.start
    line_start = data.rfind(b"\n", 0, start) + 1
    prefix = data[line_start:start].decode("utf-8", "replace")
    if data.startswith(b"\xef\xbb\xbf") and line_start == 0:
        prefix = prefix[1:]
    line = data.count(b"\n", 0, start) + 1
    return Diagnostic(
        E003,
        f"the file is not UTF-8: byte 0x{data[start]:02x} cannot be decoded",
        Location(source, line, len(prefix) + 1),
        hint="save the file as UTF-8",
    )


@dataclass(slots=True)
class _Frame:
    """An open mapping or sequence while events stream in."""

    value: dict[str, Any] | list[Any]
    path: DataPath | None  # None: a discarded subtree (bad key, or duplicate): record nothing
    is_key: bool = False  # this collection is itself used as a mapping key (E008)
    key: str | None = None
    have_key: bool = False
    skip_value: bool = False
    seen: dict[str, int] = field(default_factory=dict)


class _Builder:
    """Turns the event stream into data with an explicit stack, so depth costs no recursion."""

    def __init__(self, text: str, source: str) -> None:
        self.text = text
        self.source = source
        self.root: dict[str, Any] = {}
        self.values: dict[DataPath, Location] = {}
        self.keys: dict[DataPath, Location] = {}
        self.scalars: dict[DataPath, ScalarInfo] = {}
        self.diagnostics: list[Diagnostic] = []
        self.stack: list[_Frame] = []
        self.documents = 0
        self.have_root = False
        self.fatal = False

    def add(self, code: str, message: str, location: Location, hint: str | None = None) -> None:
        if len(self.diagnostics) < _MAX_DIAGNOSTICS:
            self.diagnostics.append(Diagnostic(code, message, location, hint=hint))
        else:
            self.fatal = True

    def at(self, mark: _Mark | None, path: DataPath = ()) -> Location:
        if mark is None:
            return Location(self.source, path=path)
        return Location(self.source, mark.line + 1, mark.column + 1, path)

    def feed(self, event: yaml.Event) -> None:
        if isinstance(event, yaml.StreamStartEvent | yaml.DocumentEndEvent):
            return
        if isinstance(event, yaml.StreamEndEvent):
            if self.documents == 0:
                self.add(E010, "the file is empty; expected a mapping of keys", self.at(None))
            return
        if isinstance(event, yaml.DocumentStartEvent):
            self.documents += 1
            if self.documents > 1:
                self.add(
                    E010,
                    "more than one YAML document; a machine file holds exactly one",
                    self.at(event.start_mark),
                    hint="remove the '---' or '...' separator",
                )
                self.fatal = True
            return
        if isinstance(event, yaml.CollectionEndEvent):
            frame = self.stack.pop()
            if frame.is_key and self.stack:
                self.stack[-1].have_key = True
                self.stack[-1].skip_value = True
            return
        if isinstance(event, yaml.NodeEvent):
            self.node(event)

    def node(self, event: yaml.NodeEvent) -> None:
        mark = event.start_mark
        if not self.have_root:
            self.have_root = True
            if not isinstance(event, yaml.MappingStartEvent):
                self.add(
                    E010,
                    "the top level must be a mapping of keys (format:, name:, states: ...)",
                    self.at(mark),
                )
                self.fatal = True
                return
        is_alias = isinstance(event, yaml.AliasEvent)
        if event.anchor is not None:  # an alias's anchor is the name it refers to
            what = f"aliases (*{event.anchor})" if is_alias else f"anchors (&{event.anchor})"
            self.add(
                E006,
                f"{what} are not supported",
                self.at(mark),
                hint="write the value out where it is used",
            )
        if is_alias:
            self.place_scalar(None, event, None)
            return
        tag = getattr(event, "tag", None)
        if tag is not None:
            self.add(
                E009,
                f"explicit tags ({tag}) are not supported",
                self.at(mark),
                hint="remove the tag; quote the value if it must be text",
            )
        if isinstance(event, yaml.ScalarEvent):
            value = resolve_scalar(event.value) if event.style is None else event.value
            self.refuse_unusable(value, event)
            self.place_scalar(value, event, self.scalar_info(event))
        elif isinstance(event, yaml.CollectionStartEvent):
            self.open(event)

    def refuse_unusable(self, value: object, event: yaml.ScalarEvent) -> None:
        """Refuse the two scalars no file kind can use, whatever the key: a number that is not
        finite (``.nan``, ``.inf``, ``1e999``: no schema bound catches NaN) and text holding a
        lone surrogate (a ``"\\ud800"`` escape: it cannot be printed or written as UTF-8)."""
        if isinstance(value, float) and not math.isfinite(value):
            self.add(
                E011,
                f"{clip(event.value)} is not a finite number",
                self.at(event.start_mark),
                hint="write a number such as 0.5; quote it if you mean the text",
            )
        elif isinstance(value, str):
            bad = lone_surrogate(value)
            if bad is not None:
                self.add(
                    E012,
                    f"the text contains the lone surrogate U+{ord(bad):04X}, "
                    "which is not a character",
                    self.at(event.start_mark),
                    hint="write the character itself, or a \\U00XXXXXX escape for it",
                )

    def scalar_info(self, event: yaml.ScalarEvent) -> ScalarInfo:
        start, end = event.start_mark, event.end_mark
        verbatim = False
        if start is not None and end is not None and start.line == end.line:
            raw = self.text[start.index : end.index]
            if event.style is None:
                verbatim = raw == event.value
            elif event.style in ("'", '"'):
                verbatim = raw[1:-1] == event.value
        return ScalarInfo(event.style, verbatim)

    def child_path(self, frame: _Frame) -> DataPath | None:
        if frame.path is None:
            return None
        if isinstance(frame.value, list):
            return (*frame.path, len(frame.value))
        if frame.skip_value or frame.key is None:
            return None
        return (*frame.path, frame.key)

    def attach(self, frame: _Frame, value: Any) -> None:
        if isinstance(frame.value, list):
            frame.value.append(value)
            return
        if not frame.skip_value and frame.key is not None:
            frame.value[frame.key] = value
        frame.key, frame.have_key, frame.skip_value = None, False, False

    def take_key(self, frame: _Frame, value: Any, event: yaml.NodeEvent) -> None:
        location = self.at(event.start_mark)
        frame.have_key = True
        if not isinstance(value, str):
            shown = "nothing (null)" if value is None else repr(value)
            kind = "a boolean" if isinstance(value, bool) else "not text"
            self.add(
                E008,
                f"mapping key {shown} is {kind}; keys must be text",
                location,
                hint=f"quote it: '{event.value}'" if isinstance(event, yaml.ScalarEvent) else None,
            )
            frame.skip_value = True
            return
        if value in frame.seen:
            self.add(
                E005,
                f"duplicate key '{value}'",
                location,
                hint=f"first written at line {frame.seen[value]}; each key may appear once",
            )
            frame.skip_value = True
            return
        frame.seen[value] = location.line or 0
        frame.key = value
        if frame.path is not None:
            path = (*frame.path, value)
            self.keys[path] = self.at(event.start_mark, path)

    def place_scalar(self, value: Any, event: yaml.NodeEvent, info: ScalarInfo | None) -> None:
        frame = self.stack[-1]  # the root is always a mapping, so a scalar always has a parent
        if isinstance(frame.value, dict) and not frame.have_key:
            self.take_key(frame, value, event)
            return
        path = self.child_path(frame)
        if path is not None:
            self.values[path] = self.at(event.start_mark, path)
            if info is not None:
                self.scalars[path] = info
        self.attach(frame, value)

    def open(self, event: yaml.CollectionStartEvent) -> None:
        if len(self.stack) >= MAX_DEPTH:
            self.add(
                E007,
                f"nesting is deeper than {MAX_DEPTH} levels",
                self.at(event.start_mark),
                hint="a machine file needs at most four levels",
            )
            self.fatal = True
            return
        value: dict[str, Any] | list[Any] = {} if isinstance(event, yaml.MappingStartEvent) else []
        if not self.stack:
            assert isinstance(value, dict)  # guaranteed by the root check in node()
            self.root = value
            self.values[()] = self.at(event.start_mark)
            self.stack.append(_Frame(value, ()))
            return
        parent = self.stack[-1]
        if isinstance(parent.value, dict) and not parent.have_key:
            kind = "mapping" if isinstance(value, dict) else "sequence"
            self.add(E008, f"a {kind} cannot be a mapping key", self.at(event.start_mark))
            self.stack.append(_Frame(value, None, is_key=True))
            return
        path = self.child_path(parent)
        if path is not None:
            self.values[path] = self.at(event.start_mark, path)
        self.attach(parent, value)
        self.stack.append(_Frame(value, path))

    def syntax_error(self, exc: yaml.MarkedYAMLError) -> None:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or "invalid YAML"
        context = f" ({exc.context})" if exc.context else ""
        self.add(E004, f"YAML syntax error: {problem}{context}", self.at(mark))

    def reader_error(self, exc: yaml.reader.ReaderError) -> None:
        position = exc.position if isinstance(exc.position, int) else 0
        before = self.text[:position]
        line = before.count("\n") + 1
        col = position - (before.rfind("\n") + 1) + 1
        char = exc.character
        code = ord(char) if isinstance(char, str) and len(char) == 1 else char
        shown = f"U+{code:04X}" if isinstance(code, int) else repr(code)
        self.add(
            E004,
            f"the file contains the unprintable character {shown}",
            Location(self.source, line, col),
            hint="remove it; YAML allows only printable characters",
        )
