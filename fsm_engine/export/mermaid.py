"""Graph → Mermaid ``stateDiagram-v2`` text (GitHub renders it inside a ```` ```mermaid ```` block).

States are declared by ASCII key (``state "Turn_left" as s4``) so any Unicode name is safe;
every label character outside a small safe set is written as a Mermaid numeric entity
(``#35;``), which Mermaid decodes when it draws. Imports only :mod:`.graph`.
"""

from __future__ import annotations

import re

from .graph import Graph

__all__ = ["escape_mermaid", "render_mermaid"]

# Characters Mermaid's state grammar gives no meaning to inside a label; everything else
# ('#', ';', ':', quotes, <, >, &, |, braces, '%' …) becomes an entity.
_UNSAFE = re.compile(r"[^\w .,=!()+\-/*']", re.ASCII)


def escape_mermaid(text: str) -> str:
    """``text`` safe for a Mermaid state name or label; non-ASCII letters are kept as they are."""
    return _UNSAFE.sub(lambda m: m.group() if _is_letter(m.group()) else f"#{ord(m.group())};",
                       text)


def _is_letter(char: str) -> bool:
    # Non-ASCII letters and digits read fine in Mermaid; other non-ASCII (symbols, marks,
    # exotic spaces) go through as entities so the grammar never sees them.
    return not char.isascii() and char.isalnum()


def render_mermaid(graph: Graph) -> str:
    """The Mermaid text of ``graph``: one state per node with its outputs, the initial arrow
    from ``[*]``, and one arrow per edge labelled with its guard (priority-prefixed)."""
    lines = ["stateDiagram-v2"]
    for node in graph.nodes:
        lines.append(f'    state "{escape_mermaid(node.name)}" as {node.key}')
        lines.extend(f"    {node.key} : {escape_mermaid(text)}" for text in node.output_lines)
    start = graph.initial_label
    lines.append(f"    [*] --> {graph.initial.key}"
                 + (f" : {escape_mermaid(start)}" if start else ""))
    lines.extend(f"    {edge.source.key} --> {edge.target.key} : {escape_mermaid(edge.label)}"
                 for edge in graph.edges)
    lines.extend(f"    {node.key} --> [*]" for node in graph.nodes if node.final)
    return "\n".join(lines) + "\n"
