"""Graph → PlantUML state diagram text (``@startuml`` … ``@enduml``).

States are declared by ASCII key with their name as a quoted display name; label characters
PlantUML or its Creole markup might read (quotes, <, >, &, ~, *, /, \\ …) are written as
``&#NN;`` character references, which PlantUML decodes. Imports only :mod:`.graph`.
"""

from __future__ import annotations

import re

from .graph import Graph

__all__ = ["escape_plantuml", "render_plantuml"]

_UNSAFE = re.compile(r"[^\w .,=()+\-!]", re.ASCII)


def escape_plantuml(text: str) -> str:
    """``text`` safe for a PlantUML state name or label."""
    return _UNSAFE.sub(lambda m: f"&#{ord(m.group())};", text)


def render_plantuml(graph: Graph) -> str:
    """The PlantUML text of ``graph``: states with their outputs, ``[*]`` to the initial state,
    one arrow per edge labelled with its guard (priority-prefixed)."""
    lines = ["@startuml", "hide empty description", "left to right direction"]
    for node in graph.nodes:
        lines.append(f'state "{escape_plantuml(node.name)}" as {node.key}')
        lines.extend(f"{node.key} : {escape_plantuml(text)}" for text in node.output_lines)
    lines.append(f"[*] --> {graph.initial.key}")
    lines.extend(f"{edge.source.key} --> {edge.target.key} : {escape_plantuml(edge.label)}"
                 for edge in graph.edges)
    lines.append("@enduml")
    return "\n".join(lines) + "\n"
