"""The spec's two tables — state → outputs, and from → to → rule — as Markdown or CSV.

Rows follow the file: states in declared order, transitions in declared (priority) order.
Markdown cells are escaped so that any text survives GitHub's and Python-Markdown's table
parsers. Imports only :mod:`fsm_engine.model` and :mod:`.graph`.
"""

from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass

from ..model import Machine
from .graph import one_line

__all__ = [
    "Table",
    "drop_empty_last_column",
    "escape_markdown",
    "render_csv",
    "render_markdown",
    "state_table",
    "transition_table",
]


@dataclass(frozen=True, slots=True)
class Table:
    """A header and rows of plain (unescaped) one-line text."""

    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


def state_table(machine: Machine) -> Table:
    """State → one column per output (→ description, when any state has one); a Mealy
    machine's states have no outputs, so its table has no output columns."""
    outputs = () if machine.is_mealy else machine.outputs
    header = ("State", *(o.name for o in outputs))
    rows = [(f"{s.name} (final)" if s.final else s.name,
             *(s.outputs.get(o.name, "") for o in outputs),
             one_line(s.description)) for s in machine.states]
    return drop_empty_last_column(Table((*header, "Description"), tuple(rows)))


def transition_table(machine: Machine) -> Table:
    """From state → to state → rule (the guard as written, then ``/`` and its actions, if any)
    (→ one column per output for a Mealy machine: the value the transition sets, blank where
    the output holds) (→ description, when any)."""
    outputs = machine.outputs if machine.is_mealy else ()
    rows = [(t.source, t.target, one_line(t.guard_and_actions),
             *(t.outputs.get(o.name, "") for o in outputs), one_line(t.description))
            for t in machine.transitions]
    header = ("From state", "To state", "Rule", *(o.name for o in outputs), "Description")
    return drop_empty_last_column(Table(header, tuple(rows)))


def drop_empty_last_column(table: Table) -> Table:
    """``table`` without its last column when every row leaves it empty (e.g. no descriptions)."""
    if any(row[-1] for row in table.rows):
        return table
    return Table(table.header[:-1], tuple(row[:-1] for row in table.rows))


# Entities work the same in GitHub Markdown and Python-Markdown (outside code spans), and a
# cell is never a code span, so every character with a meaning in a table cell becomes one.
_ENTITY = {"&": "&amp;", "<": "&lt;", ">": "&gt;", "|": "&#124;", "\\": "&#92;", "`": "&#96;",
           "*": "&#42;", "[": "&#91;", "]": "&#93;", "~": "&#126;", "$": "&#36;", "!": "&#33;"}
# '_' only makes emphasis at a word boundary; inside an identifier (Move_forward) it is literal.
_EDGE_UNDERSCORE = re.compile(r"(?<![^\W_])_|_(?![^\W_])")


def escape_markdown(text: str) -> str:
    """``text`` for a Markdown table cell: renders as exactly ``text``."""
    escaped = "".join(_ENTITY.get(char, char) for char in text)
    return _EDGE_UNDERSCORE.sub("&#95;", escaped)


def render_markdown(table: Table) -> str:
    """A GitHub-flavoured Markdown table."""
    lines = [_md_row(table.header), "|" + "|".join("---" for _ in table.header) + "|"]
    lines += [_md_row(row) for row in table.rows]
    return "\n".join(lines) + "\n"


def _md_row(cells: tuple[str, ...]) -> str:
    return "| " + " | ".join(escape_markdown(cell) for cell in cells) + " |"


def render_csv(table: Table) -> str:
    """RFC 4180 CSV with a header row; ``\\n`` line ends."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(table.header)
    writer.writerows(table.rows)
    return buffer.getvalue()
