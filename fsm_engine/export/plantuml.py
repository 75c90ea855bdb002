"""Graph → PlantUML state diagram text (``@startuml`` … ``@enduml``).

States are declared by ASCII key with their name as a quoted display name; label characters
PlantUML or its Creole markup might read (quotes, <, >, &, ~, *, /, \\ …) are written as
``&#NN;`` character references, which PlantUML decodes. Imports only :mod:`.graph`.
"""

from __future__ import annotations

import re

from .graph import Graph

__all__ = ["escape_plantuml", "render_plantuml"]

# Runs of '_' or '-' are Creole underline / strike-through; a lone one is literal. A backslash
# is doubled, because this PlantUML (1.2020) fails on '&#92;' but reads '\\' as one backslash.
_UNSAFE = re.compile(r"_{2,}|-{2,}|\\|[^\w .,=()+!$\-]", re.ASCII)
# Never '$' or '\\' as '&#NN;': PlantUML 1.2020 puts the decoded character into a Java regex
# replacement and fails ("Illegal group reference"); both read fine as they are.
_LEADING = frozenset(".,=()+!-")


def escape_plantuml(text: str) -> str:
    """``text`` safe for a PlantUML state name or label."""
    escaped = _UNSAFE.sub(_escape_match, text)
    # A leading '=' reads as a heading and a leading '-' can vanish: escape any leading sign.
    if escaped[:1] in _LEADING:
        escaped = f"&#{ord(escaped[0])};{escaped[1:]}"
    return escaped


def _escape_match(match: re.Match[str]) -> str:
    found = match.group()
    if found == "\\":
        return "\\\\"
    if not found.isascii() and found.isalnum():
        return found  # non-ASCII letters read fine in UTF-8 PlantUML source
    return "".join(f"&#{ord(char)};" for char in found)


def render_plantuml(graph: Graph) -> str:
    """The PlantUML text of ``graph``: states with their outputs, ``[*]`` to the initial state,
    one arrow per edge labelled with its guard (priority-prefixed)."""
    lines = ["@startuml", "hide empty description", "left to right direction"]
    for node in graph.nodes:
        lines.append(f'state "{escape_plantuml(node.name)}" as {node.key}')
        lines.extend(f"{node.key} : {escape_plantuml(text)}" for text in node.output_lines)
    start = graph.initial_label
    lines.append(f"[*] --> {graph.initial.key}"
                 + (f" : {escape_plantuml(start)}" if start else ""))
    lines.extend(f"{edge.source.key} --> {edge.target.key} : {escape_plantuml(edge.label)}"
                 for edge in graph.edges)
    lines.extend(f"{node.key} --> [*]" for node in graph.nodes if node.final)
    lines.append("@enduml")
    return "\n".join(lines) + "\n"
