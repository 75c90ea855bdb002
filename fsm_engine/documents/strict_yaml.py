"""Strict YAML reading: a user file → plain data plus where every value and key was written.

The data is built from PyYAML *events*, never from ``yaml.load`` or ``yaml.compose``, so nothing
here recurses and every construct we refuse is refused with a position before any data exists:
duplicate keys, anchors and aliases (no alias bombs), nesting deeper than :data:`MAX_DEPTH`,
non-text keys, explicit tags, several documents. Plain scalars resolve by the YAML 1.2 core
schema, so ``on``/``off``/``yes``/``no`` stay text.

A clean file is read by LibYAML's C parser when PyYAML has it
(:mod:`~fsm_engine.documents.fast_yaml`, about ten times faster), which gives up on the first
thing to report or the first construct the two parsers are not known to read alike; every
other file is read here with the pure-Python parser, whose wording the plain-words translation
below knows. Positions are computed from each mark's character offset (:class:`LineIndex`), so
they are the same for both and count lines as editors do. ``tests/test_loader_fuzz.py`` proves
the two paths equal on its corpus. The document types are in
:mod:`~fsm_engine.documents.yaml_document`.

Imports only :mod:`fsm_engine.errors`, :mod:`fsm_engine.codes`, the source reader and the
document types.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any, Protocol

import yaml

from ..codes import E004, E005, E006, E007, E008, E009, E010, E011, E012
from ..errors import Diagnostic, Location, clip, document_error, file_order, lone_surrogate
from .fast_yaml import read_clean
from .source import (
    KINDS,
    LineIndex,
    Source,
    decode_source,
    paused_gc,
    read_source,
    text_source,
)
from .yaml_document import (
    MAX_DEPTH,
    DataPath,
    Positions,
    ScalarInfo,
    YamlDocument,
    resolve_scalar,
)

__all__ = [
    "HAVE_LIBYAML",
    "MAX_DEPTH",
    "DataPath",
    "ScalarInfo",
    "YamlDocument",
    "read_yaml_bytes",
    "read_yaml_file",
    "read_yaml_text",
    "resolve_scalar",
]

HAVE_LIBYAML: bool = bool(getattr(yaml, "__with_libyaml__", False))
"""PyYAML was built with LibYAML, so the fast C parser is used."""

_MAX_DIAGNOSTICS = 100
"""Stop collecting after this many problems: a garbled file would otherwise bury the first one."""


class _Mark(Protocol):
    """What PyYAML's pure and C marks share."""

    line: int
    column: int
    index: int




def read_yaml_file(path: str | os.PathLike[str], kind: str = "machine", *,
                   max_bytes: int | None = None) -> YamlDocument:
    """Read a ``kind`` file (see :data:`~fsm_engine.documents.KINDS`) strictly.

    Raises:
        DocumentError: E001-E010, every problem found (a ``MachineError`` for a machine file,
            a ``ScriptError`` carrying ``kind`` for the others).
    """
    return read_yaml_source(read_source(path, kind, max_bytes=max_bytes))


def read_yaml_bytes(data: bytes, source: str, kind: str = "machine", *,
                    max_bytes: int | None = None) -> YamlDocument:
    """Decode UTF-8 (a BOM is allowed) and read strictly. Raises ``DocumentError``."""
    return read_yaml_source(decode_source(data, source, kind, max_bytes=max_bytes))


def read_yaml_text(text: str, source: str, kind: str = "machine", *,
                   max_bytes: int | None = None) -> YamlDocument:
    """Read YAML text strictly. Raises ``DocumentError`` with every problem found."""
    return read_yaml_source(text_source(text, source, kind, max_bytes=max_bytes))


def read_yaml_source(source: Source, *, fast: bool | None = None) -> YamlDocument:
    """Read an already decoded :class:`Source` strictly.

    Args:
        source: the text and its name and kind.
        fast: use LibYAML's parser; ``None`` (the default) when it is available. Tests pass
            ``False`` to compare with the pure-Python path.

    Raises:
        DocumentError: with every problem found, in file order.
    """
    with paused_gc():
        return _read(source, HAVE_LIBYAML if fast is None else fast and HAVE_LIBYAML)


def _read(source: Source, use_c: bool) -> YamlDocument:
    if use_c:
        clean = read_clean(source)
        if clean is not None:
            return clean
        # Not a clean file, or not one both parsers read alike: read it below with the
        # pure-Python parser, for its positions and words.
    builder = _Builder(source)
    try:
        _feed(builder, yaml.SafeLoader(source.text))
    except yaml.MarkedYAMLError as exc:
        builder.syntax_error(exc)
    except yaml.reader.ReaderError as exc:
        builder.reader_error(exc)
    except yaml.YAMLError as exc:
        builder.add(E004, f"YAML syntax error: {exc}", Location(source.name))
    return _finish(builder)


def _feed(builder: _Builder, loader: Any) -> None:
    try:
        while loader.check_event():
            builder.feed(loader.get_event())
            if builder.fatal:
                break
    finally:
        loader.dispose()


def _finish(builder: _Builder) -> YamlDocument:
    if builder.diagnostics:
        raise document_error(builder.kind, sorted(builder.diagnostics, key=file_order))
    positions = builder.lines
    return YamlDocument(builder.root, builder.name,
                        Positions(builder.values, builder.name, positions),
                        Positions(builder.keys, builder.name, positions), builder.scalars)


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


def _offset(mark: _Mark | None) -> int:
    return -1 if mark is None else mark.index


class _Builder:
    """Turns the event stream into data with an explicit stack, so depth costs no recursion."""

    def __init__(self, source: Source) -> None:
        self.text = source.text
        self.source = source.name
        self.name = source.name
        self.kind = source.kind
        self.lines: LineIndex = source.lines
        self.root: dict[str, Any] = {}
        self.values: dict[DataPath, int] = {}  # character offsets; see Positions
        self.keys: dict[DataPath, int] = {}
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
        # From the character offset, not mark.line: PyYAML and LibYAML count U+2028 and U+0085
        # as line breaks, editors do not.
        line, col = self.lines.position(mark.index)
        return Location(self.source, line, col, path)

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
                    f"more than one YAML document; a {KINDS[self.kind]} holds exactly one",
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
            # LibYAML reports a plain scalar's style as "", PyYAML as None.
            value = resolve_scalar(event.value) if not event.style else event.value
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
        style = event.style or None
        verbatim = False
        if start is not None and end is not None and start.line == end.line:
            raw = self.text[start.index : end.index]
            if style is None:
                verbatim = raw == event.value
            elif style in ("'", '"'):
                verbatim = raw[1:-1] == event.value
        return ScalarInfo(style, verbatim)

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
        frame.have_key = True
        if not isinstance(value, str) or value in frame.seen:
            self.refuse_key(frame, value, event)
            return
        offset = _offset(event.start_mark)
        frame.seen[value] = offset
        frame.key = value
        if frame.path is not None:
            path = (*frame.path, value)
            self.keys[path] = offset

    def refuse_key(self, frame: _Frame, value: Any, event: yaml.NodeEvent) -> None:
        location = self.at(event.start_mark)
        frame.skip_value = True
        if not isinstance(value, str):
            shown = "nothing (null)" if value is None else repr(value)
            kind = "a boolean" if isinstance(value, bool) else "not text"
            self.add(
                E008,
                f"mapping key {shown} is {kind}; keys must be text",
                location,
                hint=f"quote it: '{event.value}'" if isinstance(event, yaml.ScalarEvent) else None,
            )
            return
        first = frame.seen[value]
        first_line = self.lines.position(first)[0] if first >= 0 else 0
        self.add(
            E005,
            f"duplicate key '{value}'",
            location,
            hint=f"first written at line {first_line}; each key may appear once",
        )

    def place_scalar(self, value: Any, event: yaml.NodeEvent, info: ScalarInfo | None) -> None:
        frame = self.stack[-1]  # the root is always a mapping, so a scalar always has a parent
        if isinstance(frame.value, dict) and not frame.have_key:
            self.take_key(frame, value, event)
            return
        path = self.child_path(frame)
        if path is not None:
            self.values[path] = _offset(event.start_mark)
            if info is not None:
                self.scalars[path] = info
        self.attach(frame, value)

    def open(self, event: yaml.CollectionStartEvent) -> None:
        if len(self.stack) >= MAX_DEPTH:
            self.add(
                E007,
                f"nesting is deeper than {MAX_DEPTH} levels",
                self.at(event.start_mark),
                hint=f"a {KINDS[self.kind]} needs at most four levels",
            )
            self.fatal = True
            return
        value: dict[str, Any] | list[Any] = {} if isinstance(event, yaml.MappingStartEvent) else []
        if not self.stack:
            assert isinstance(value, dict)  # guaranteed by the root check in node()
            self.root = value
            self.values[()] = _offset(event.start_mark)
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
            self.values[path] = _offset(event.start_mark)
        self.attach(parent, value)
        self.stack.append(_Frame(value, path))

    def syntax_error(self, exc: yaml.MarkedYAMLError) -> None:
        mark = exc.problem_mark or exc.context_mark
        where = self.at(mark)
        plain = _plain_words(exc, self.text, self.lines) if mark is not None else None
        if plain is not None:
            message, line, hint = plain
            self.add(E004, message, Location(self.source, line, _indent(self.text, self.lines,
                                                                        line) + 1), hint)
            return
        problem = exc.problem or "invalid YAML"
        context = f" ({exc.context})" if exc.context else ""
        self.add(E004, f"YAML syntax error: {problem}{context}", where)

    def reader_error(self, exc: yaml.reader.ReaderError) -> None:
        position = exc.position if isinstance(exc.position, int) else 0
        line, col = self.lines.position(position)
        char = exc.character
        code = ord(char) if isinstance(char, str) and len(char) == 1 else char
        shown = f"U+{code:04X}" if isinstance(code, int) else repr(code)
        self.add(
            E004,
            f"the file contains the unprintable character {shown}",
            Location(self.source, line, col),
            hint="remove it; YAML allows only printable characters",
        )


def _line_text(text: str, lines: LineIndex, line: int) -> str:
    start = lines.start(line)
    end = lines.start(line + 1) if line < lines.count else len(text)
    return text[start:end].rstrip("\r\n")


def _indent(text: str, lines: LineIndex, line: int) -> int:
    content = _line_text(text, lines, line)
    return len(content) - len(content.lstrip(" "))


def _content_lines_before(text: str, lines: LineIndex, line: int) -> list[int]:
    """The lines before ``line`` that hold more than blanks or a comment, nearest first."""
    found = []
    for number in range(line - 1, 0, -1):
        content = _line_text(text, lines, number).strip()
        if content and not content.startswith("#"):
            found.append(number)
    return found


def _plain_words(exc: yaml.MarkedYAMLError, text: str,
                 lines: LineIndex) -> tuple[str, int, str] | None:
    """The common YAML mistakes in plain words: ``(message, line, hint)``, or ``None``.

    PyYAML's wording ("found character '\\t' that cannot start any token", "expected <block
    end>, but found ...") names the parser's state, not the mistake; and for a line indented
    too deeply it points at the ':' of the line, as if the ':' were the problem.
    """
    mark = exc.problem_mark
    if mark is None:
        return None
    line, col = lines.position(mark.index)
    problem = exc.problem or ""
    if "'\\t'" in problem or "\t" in problem:
        return ("a tab is not allowed here: YAML is indented with spaces", line,
                "indent with spaces, not tabs")
    indent = _indent(text, lines, line)
    before = _content_lines_before(text, lines, line)
    if problem.startswith("expected <block end>") and before:
        previous = before[0]
        if _indent(text, lines, previous) < indent:
            return _deeper(text, lines, line, previous)
        sibling = next((n for n in before if _indent(text, lines, n) > indent), previous)
        return (f"this line is indented shallower than its siblings on line {sibling}", line,
                f"indent it by {_indent(text, lines, sibling)} spaces like line {sibling}, "
                "or by as many as the key it belongs to")
    if problem == "mapping values are not allowed here" and before:
        previous = before[0]
        if _indent(text, lines, previous) < indent and col > indent + 1:
            return _deeper(text, lines, line, previous)
    return None


def _deeper(text: str, lines: LineIndex, line: int, previous: int) -> tuple[str, int, str]:
    return (f"this line is indented deeper than its siblings on line {previous}", line,
            f"indent it by {_indent(text, lines, previous)} spaces like line {previous}")
