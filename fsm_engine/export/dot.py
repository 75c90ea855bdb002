"""Graph → Graphviz DOT text, with HTML-like labels (XML-escaped) so any text is safe.

Each state is a box: its name in bold, then one ``output=value`` row per output; the initial
state gets a bold border and an arrow from a point. Imports only :mod:`.graph`; rendering
to SVG/PNG is :mod:`.render`'s job.
"""

from __future__ import annotations

import re

from .graph import Edge, Graph, Node

__all__ = ["escape_html_label", "render_dot"]

_FONT = 'fontname="Helvetica"'
# '&' first, so the entities written by the others are not escaped again. Written out rather
# than xml.sax.saxutils.escape, which imports urllib, http, email and ssl (~40 ms at start-up).
_ESCAPES = (("&", "&amp;"), ("<", "&lt;"), (">", "&gt;"), ('"', "&quot;"), ("'", "&#39;"),
            ("]", "&#93;"))


def escape_html_label(text: str) -> str:
    """``text`` for a Graphviz HTML-like label: XML-escaped, quotes too."""
    # ']' as well: Graphviz 2.43 rejects a label ending in ']' (it reads ']>' as a token).
    # Graphviz still reads '\\' as an escaped backslash inside HTML labels, so double each one.
    text = text.replace("\\", "\\\\")
    for char, entity in _ESCAPES:
        text = text.replace(char, entity)
    return text


def _graph_id(name: str) -> str:
    # Graphviz copies the graph id into SVG comments and <title> unescaped ('&x;' stays, '--'
    # breaks the comment), so keep only word characters; the drawing does not show it.
    return '"' + (re.sub(r"\W", "_", name) or "machine") + '"'


def _node_label(node: Node) -> str:
    rows = [f"<TR><TD><B>{escape_html_label(node.name)}</B></TD></TR>"]
    rows += [f"<TR><TD>{escape_html_label(line)}</TD></TR>" for line in node.output_lines]
    return '<<TABLE BORDER="0" CELLBORDER="0" CELLSPACING="0">' + "".join(rows) + "</TABLE>>"


def _node_line(node: Node) -> str:
    style = ' penwidth="2"' if node.initial else ""
    if node.final:  # a double border, UML's "final" at a glance
        style += " peripheries=2"
    return f"  {node.key} [label={_node_label(node)}{style}];"


def _edge_line(edge: Edge) -> str:
    return (f"  {edge.source.key} -> {edge.target.key} "
            f"[label=<{escape_html_label(edge.label)}>];")


def render_dot(graph: Graph) -> str:
    """The DOT text of ``graph``: deterministic, top-to-bottom, one line per node and edge."""
    lines = [
        f"digraph {_graph_id(graph.name)} {{",
        # Top to bottom: a machine grows down the page, not across it, so its diagram stays
        # legible at the docs' column width (tests/test_docs_site.py measures it).
        "  rankdir=TB;",
        f"  graph [{_FONT}];",
        f'  node [shape=box style=rounded {_FONT} fontsize="11"];',
        f'  edge [{_FONT} fontsize="10"];',
        '  __initial [shape=point width="0.15" label=""];',
    ]
    lines += [_node_line(node) for node in graph.nodes]
    start = graph.initial_label
    lines.append(f"  __initial -> {graph.initial.key}"
                 + (f" [label=<{escape_html_label(start)}>];" if start else ";"))
    lines += [_edge_line(edge) for edge in graph.edges]
    lines.append("}")
    return "\n".join(lines) + "\n"
