"""Exporters: machine → neutral graph (:mod:`.graph`) → Mermaid, DOT, PlantUML text; the spec's
tables as Markdown/CSV; SVG/PNG through Graphviz; the docs page of a machine.

Nothing here prints or exits (that is :mod:`fsm_engine.cli`); only :mod:`.render` runs a program.
"""

from .dot import render_dot
from .graph import Edge, Graph, Node, from_machine
from .markdown import render_csv, render_markdown, state_table, transition_table
from .mermaid import render_mermaid
from .page import build_page
from .plantuml import render_plantuml
from .render import render_with_dot

__all__ = [
    "Edge",
    "Graph",
    "Node",
    "build_page",
    "from_machine",
    "render_csv",
    "render_dot",
    "render_markdown",
    "render_mermaid",
    "render_plantuml",
    "render_with_dot",
    "state_table",
    "transition_table",
]
