"""What the strict YAML reader makes of a file: the data, and where each part was written.

:class:`YamlDocument` holds the plain data and, by data path, the position of every value and
key (kept as character offsets and made into :class:`~fsm_engine.errors.Location` objects only
when asked for: a large file has hundreds of thousands, and only a few are ever shown) and how
every scalar was written. :func:`resolve_scalar` is the YAML 1.2 core schema rule for plain
scalars. Both readers — :mod:`~fsm_engine.documents.strict_yaml` (either parser, every
diagnostic) and :mod:`~fsm_engine.documents.fast_yaml` (LibYAML, clean files) — build these.

Imports only :mod:`fsm_engine.errors` and the source's line index.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import Location
from .source import LineIndex

__all__ = ["MAX_DEPTH", "DataPath", "Positions", "ScalarInfo", "Scalars", "YamlDocument",
           "resolve_scalar"]

MAX_DEPTH = 20
"""Deepest nesting of mappings and sequences accepted (E007); the format needs four."""

DataPath = tuple[str | int, ...]
"""Keys and indices from the document root to a value: ``("transitions", 3, "guard")``."""

_INT_DEC = re.compile(r"[-+]?[0-9]+")
_INT_OCT = re.compile(r"0o[0-7]+")
_INT_HEX = re.compile(r"0x[0-9a-fA-F]+")
_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")
_INF = re.compile(r"[-+]?\.(inf|Inf|INF)")
_NAN = re.compile(r"\.(nan|NaN|NAN)")
_NULLS = frozenset({"", "~", "null", "Null", "NULL"})
_TRUES = frozenset({"true", "True", "TRUE"})
_FALSES = frozenset({"false", "False", "FALSE"})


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


PLAIN_VERBATIM = ScalarInfo(None, True)
"""A plain scalar written on one line: nearly every scalar of a machine file."""


class Positions(Mapping[DataPath, Location]):
    """Locations by data path, made on lookup from the character offsets the reader kept: a
    large file has hundreds of thousands of them, and only a few are ever shown."""

    __slots__ = ("_lines", "_offsets", "_source")

    def __init__(self, offsets: dict[DataPath, int], source: str, lines: LineIndex) -> None:
        self._offsets, self._source, self._lines = offsets, source, lines

    def __getitem__(self, path: DataPath) -> Location:
        offset = self._offsets[path]
        if offset < 0:
            return Location(self._source, path=path)
        line, col = self._lines.position(offset)
        return Location(self._source, line, col, path)

    def __iter__(self) -> Iterator[DataPath]:
        return iter(self._offsets)

    def __len__(self) -> int:
        return len(self._offsets)

    def __contains__(self, path: object) -> bool:
        return path in self._offsets


class Scalars(Mapping[DataPath, ScalarInfo]):
    """How every scalar value was written, by data path, kept compactly: a large file's
    scalars are nearly all plain and verbatim, so only the others are stored, and a scalar is
    any value path that is not a collection's.

    Args:
        values: the character offset of every value, by data path (as :class:`Positions`).
        collections: the data paths of the mappings and sequences among them.
        others: the :class:`ScalarInfo` of every scalar that is not plain and verbatim.
    """

    __slots__ = ("_collections", "_others", "_values")

    def __init__(self, values: Mapping[DataPath, int], collections: set[DataPath],
                 others: dict[DataPath, ScalarInfo]) -> None:
        self._values, self._collections, self._others = values, collections, others

    def __getitem__(self, path: DataPath) -> ScalarInfo:
        found = self._others.get(path)
        if found is not None:
            return found
        if path in self._values and path not in self._collections:
            return PLAIN_VERBATIM
        raise KeyError(path)

    def __iter__(self) -> Iterator[DataPath]:
        collections = self._collections
        return (path for path in self._values if path not in collections)

    def __len__(self) -> int:
        return len(self._values) - len(self._collections)

    def __contains__(self, path: object) -> bool:
        return path in self._others or (path in self._values and path not in self._collections)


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
        values = self.values
        if type(values) is Positions:  # the readers' (the loader asks for 90,000 at scale)
            offsets, lines = values._offsets, values._lines
            for cut in range(len(path), -1, -1):
                offset = offsets.get(path[:cut])
                if offset is not None:
                    if offset < 0:
                        break
                    line, col = lines.position(offset)
                    return Location(self.source, line, col, tuple(path))
            return Location(self.source, path=tuple(path))
        for cut in range(len(path), -1, -1):
            found = self.values.get(path[:cut])
            if found is not None:
                return Location(self.source, found.line, found.col, tuple(path))
        return Location(self.source, path=tuple(path))

    def value_locations(self, paths: Iterable[DataPath]) -> list[Location]:
        """:meth:`value_location` of each of ``paths``, in one pass: for a path that was written
        (the loader asks for 80,000 transitions and guards at scale), no per-path call."""
        values = self.values
        if type(values) is not Positions:
            return [self.value_location(path) for path in paths]
        offsets, position, source = values._offsets, values._lines.position, self.source
        found: list[Location] = []
        for path in paths:
            offset = offsets.get(path, -1)
            if offset < 0:
                found.append(self.value_location(path))
                continue
            line, col = position(offset)
            found.append(Location(source, line, col, path))
        return found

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
