"""The strict reader's fast path: LibYAML's events straight into data, for a clean file.

Most files have nothing to report, and a large one has hundreds of thousands of events: the
general reader (:mod:`~fsm_engine.documents.strict_yaml`) spends about 3 µs on each, keeping the
state it needs to report every problem at once. This reader keeps only what a clean file
needs, and gives up (returns ``None``) at the first event that is anything else — an anchor,
alias or tag, a duplicate or non-text key, a collection as a key, nesting deeper than
:data:`MAX_DEPTH`, a number that is not finite, a lone surrogate, a second document — and
wherever LibYAML and the pure-Python parser are not known to read the same (see
:func:`read_clean`). The general reader then reads the file again and reports. So it changes
no diagnostic, and what it returns is what the general reader returns: the same data,
positions and scalar styles (``tests/test_loader_fuzz.py`` compares them over its corpus).

Imports PyYAML, :mod:`fsm_engine.errors` and the document types.
"""

from __future__ import annotations

import math
import re
from typing import Any

import yaml

from ..errors import lone_surrogate
from .source import Source
from .yaml_document import (
    MAX_DEPTH,
    DataPath,
    Positions,
    ScalarInfo,
    Scalars,
    YamlDocument,
    resolve_scalar,
)

__all__ = ["FLOW_STOPS", "PURE_ONLY", "read_clean"]

PURE_ONLY = re.compile("[^\x0a\x0d\x20-\x7e\x85\xa0-\ud7ff\ue000-\ufffd"
                       "\U00010000-\U0010ffff]")
"""Characters that keep a text from LibYAML's parser: those PyYAML's reader refuses (its
NON_PRINTABLE; LibYAML checks differently), and tabs, which LibYAML accepts in places PyYAML
refuses (a plain scalar like "f<TAB>ormat" at the start of a line). Rare in real files."""

FLOW_STOPS = frozenset(",:?[]{}")
"""In a flow collection PyYAML ends a plain scalar at any of these; LibYAML reads on
(``a?b``). A plain scalar in a flow collection holding one is left to the pure parser."""

# One ScalarInfo per (style, verbatim): there are ten, and a large file has 300,000 scalars.
_STYLES = (None, "'", '"', "|", ">")
_VERBATIM = {style: ScalarInfo(style, True) for style in _STYLES}
_REWRITTEN = {style: ScalarInfo(style, False) for style in _STYLES}


class _GiveUpError(Exception):
    """The file is not a clean one, or not one both parsers read alike."""


def read_clean(source: Source) -> YamlDocument | None:
    """``source`` read with LibYAML's parser, or ``None`` if it needs the general reader.

    ``None`` for a text with a character of :data:`PURE_ONLY`, an empty plain value, or a
    plain scalar in a flow collection holding one of :data:`FLOW_STOPS`, as well as for every
    construct the strict reader refuses. Requires PyYAML built with LibYAML.
    """
    text = source.text
    if PURE_ONLY.search(text) is not None:
        return None
    parser = yaml.CSafeLoader(text)
    try:
        return _read(parser, source)
    except (_GiveUpError, yaml.YAMLError):
        return None
    finally:
        parser.dispose()


def _read(parser: Any, source: Source) -> YamlDocument:
    # One loop, no call per event: the calls are what this saves over the general reader.
    text = source.text
    get = parser.get_event
    values: dict[DataPath, int] = {}
    keys: dict[DataPath, int] = {}
    others: dict[DataPath, ScalarInfo] = {}  # the scalars not plain and verbatim (Scalars)
    collections: set[DataPath] = {()}
    resolved: dict[str, Any] = {}  # plain scalar text -> its value, for this file
    scalar, mapping, sequence = yaml.ScalarEvent, yaml.MappingStartEvent, yaml.SequenceStartEvent
    ends = (yaml.MappingEndEvent, yaml.SequenceEndEvent)
    if type(get()) is not yaml.StreamStartEvent or type(get()) is not yaml.DocumentStartEvent:
        raise _GiveUpError
    event = get()
    if type(event) is not mapping or event.anchor is not None or event.tag is not None:
        raise _GiveUpError
    root: dict[str, Any] = {}
    values[()] = event.start_mark.index if event.start_mark is not None else -1
    # The open collection: the container, its data path, whether it is a mapping, whether it
    # is inside a flow collection, and (a mapping's) the key whose value comes next. The stack
    # holds the same for each enclosing collection, but the key, which its value consumed.
    container: Any = root
    path: DataPath = ()
    is_map = True
    flow = bool(event.flow_style)
    key: Any = None  # the open mapping's key, None while the next scalar is a key
    where: DataPath
    key_where: DataPath = ()  # the open mapping key's path, while ``key`` is not None
    stack: list[tuple[Any, DataPath, bool, bool]] = []
    while True:
        event = get()
        kind = type(event)
        if kind is scalar:
            if event.anchor is not None or event.tag is not None:
                raise _GiveUpError
            raw = event.value
            style = event.style or None  # LibYAML says "" for plain
            if style is None:
                if not raw or (flow and not FLOW_STOPS.isdisjoint(raw)):
                    raise _GiveUpError  # the two parsers place or split these differently
                value = resolved.get(raw, resolved)
                if value is resolved:
                    value = resolve_scalar(raw)
                    if isinstance(value, float) and not math.isfinite(value):
                        raise _GiveUpError
                    resolved[raw] = value
            else:
                value = raw
                if style == '"' and lone_surrogate(raw) is not None:  # only an escape makes one
                    raise _GiveUpError
            start = event.start_mark
            if is_map and key is None:
                if type(value) is not str or value in container:
                    raise _GiveUpError
                key = value
                # The value's path too: made once, for the key and its value.
                key_where = path + (value,)  # noqa: RUF005 - faster than (*path, x) in this loop
                keys[key_where] = start.index
                continue
            end = event.end_mark
            infos = _REWRITTEN
            if start.line == end.line:
                if style is None:
                    if text[start.index:end.index] == raw:
                        infos = _VERBATIM
                elif (style == "'" or style == '"') and text[start.index + 1:end.index - 1] == raw:
                    infos = _VERBATIM
            if is_map:
                where = key_where
                container[key] = value
                key = None
            else:
                where = path + (len(container),)  # noqa: RUF005 - faster than (*path, x) in this loop
                container.append(value)
            values[where] = start.index
            if style is not None or infos is _REWRITTEN:
                others[where] = infos[style]
        elif kind is mapping or kind is sequence:
            if event.anchor is not None or event.tag is not None or len(stack) + 1 >= MAX_DEPTH:
                raise _GiveUpError
            new: Any = {} if kind is mapping else []
            if is_map:
                if key is None:
                    raise _GiveUpError  # a collection as a mapping key
                where = key_where
                container[key] = new
            else:
                where = path + (len(container),)  # noqa: RUF005 - faster than (*path, x) in this loop
                container.append(new)
            values[where] = event.start_mark.index
            collections.add(where)
            stack.append((container, path, is_map, flow))
            container, path, is_map, key = new, where, kind is mapping, None
            flow = flow or bool(event.flow_style)
        elif kind in ends:
            if not stack:
                break
            container, path, is_map, flow = stack.pop()
            key = None
        else:
            raise _GiveUpError  # an alias, or an event a clean file does not have here
    if type(get()) is not yaml.DocumentEndEvent or type(get()) is not yaml.StreamEndEvent:
        raise _GiveUpError  # a second document
    name, lines = source.name, source.lines
    return YamlDocument(root, name, Positions(values, name, lines), Positions(keys, name, lines),
                        Scalars(values, collections, others))
