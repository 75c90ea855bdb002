"""The import graph of fsm_engine points down the layers of docs/architecture.md, without cycles.

The graph is computed from the source with :mod:`ast`: every ``import`` / ``from … import``
anywhere in a module (module level, inside functions, under ``if TYPE_CHECKING:`` — none is
exempt), relative imports resolved. The layer list is parsed from the ``layers`` fenced block of
docs/architecture.md, the one place it is written.
"""

from __future__ import annotations

import ast
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import pytest

from tests.paths import ROOT

PACKAGE = ROOT / "fsm_engine"
ARCHITECTURE = ROOT / "docs" / "architecture.md"


@dataclass(frozen=True)
class Layer:
    """One line of the layer list: its rank (0 = top), name, modules and independence."""

    rank: int
    name: str
    modules: tuple[str, ...]
    independent: bool


def _full(name: str) -> str:
    """``cli.run`` → ``fsm_engine.cli.run``; ``fsm_engine`` stays the package root."""
    return name if name == "fsm_engine" else f"fsm_engine.{name}"


def parse_layers(markdown: str) -> list[Layer]:
    """The layers of the first ``layers`` fenced block, top first (indented lines continue)."""
    found = re.search(r"^```layers\n(.*?)^```", markdown, re.MULTILINE | re.DOTALL)
    assert found, "docs/architecture.md has no ```layers block"
    lines: list[str] = []
    for line in found.group(1).splitlines():
        if line.startswith((" ", "\t")) and lines:
            lines[-1] += " " + line.strip()
        elif line.strip():
            lines.append(line.strip())
    layers = []
    for rank, line in enumerate(lines):
        head, sep, body = line.partition(":")
        assert sep, f"layer line without ':': {line!r}"
        name, _, flags = head.strip().partition(" ")
        assert flags.strip() in ("", "(independent)"), f"unknown flag in {line!r}"
        layers.append(Layer(rank, name, tuple(_full(m) for m in body.split()),
                            flags.strip() == "(independent)"))
    return layers


def package_modules(package: Path = PACKAGE) -> dict[str, tuple[Path, bool]]:
    """Every module of the package: dotted name → (file, is a package ``__init__``)."""
    modules = {}
    for path in sorted(package.rglob("*.py")):
        parts = list(path.relative_to(package.parent).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        if is_package:
            parts.pop()
        modules[".".join(parts)] = (path, is_package)
    return modules


def _owner(name: str, modules: Mapping[str, object]) -> str | None:
    """The module ``name`` is, or lives in (``a.b.C`` → ``a.b``); None outside the package."""
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def import_graph(modules: Mapping[str, tuple[Path, bool]]) -> dict[str, set[str]]:
    """Module → the package modules it imports, from every import statement in its source."""
    graph: dict[str, set[str]] = {}
    for name, (path, is_package) in modules.items():
        here = name.split(".") if is_package else name.split(".")[:-1]
        targets: set[str | None] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if isinstance(node, ast.Import):
                targets.update(_owner(alias.name, modules) for alias in node.names)
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = here[: len(here) - node.level + 1]
                    source = ".".join([*base, *([node.module] if node.module else [])])
                else:
                    source = node.module or ""
                for alias in node.names:
                    # ``from pkg import sub`` imports the submodule when there is one.
                    target = f"{source}.{alias.name}"
                    targets.add(target if target in modules else _owner(source, modules))
        graph[name] = {t for t in targets if t is not None and t != name}
    return graph


def find_cycles(graph: Mapping[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    cycles.append(sorted(component))
    return cycles


def layer_violations(graph: Mapping[str, set[str]], layers: list[Layer]) -> list[str]:
    """Each edge that points up the layers, or joins two modules of an independent layer."""
    where = {module: layer for layer in layers for module in layer.modules}
    problems = []
    for source in sorted(graph):
        for target in sorted(graph[source]):
            if source not in where or target not in where:
                continue  # an unplaced module: test_every_module_is_placed… names it
            a, b = where[source], where[target]
            if b.rank < a.rank:
                problems.append(f"{source} ({a.name}) imports {target} ({b.name}), a higher layer")
            elif b is a and a.independent:
                problems.append(f"{source} imports {target}: {a.name} modules are independent")
    return problems


LAYERS = parse_layers(ARCHITECTURE.read_text(encoding="utf-8"))
MODULES = package_modules()
GRAPH = import_graph(MODULES)


def test_every_module_is_placed_in_exactly_one_layer() -> None:
    """A new module fails until it is added to the list in docs/architecture.md."""
    listed = [module for layer in LAYERS for module in layer.modules]
    twice = sorted({m for m in listed if listed.count(m) > 1})
    assert not twice, f"listed in more than one place: {twice}"
    assert sorted(set(MODULES) - set(listed)) == [], "modules missing from docs/architecture.md"
    assert sorted(set(listed) - set(MODULES)) == [], "listed modules that do not exist"


def test_no_import_points_up_a_layer() -> None:
    """Imports go to the same layer or a lower one; independent layers import no sibling."""
    assert layer_violations(GRAPH, LAYERS) == []


def test_no_import_cycle() -> None:
    """No two modules import each other, directly or round a loop."""
    assert find_cycles(GRAPH) == []


def test_the_diagram_draws_the_layers_of_the_list_in_order() -> None:
    """The Mermaid drawing's node ids, in order of appearance, are the layer names."""
    drawing = re.search(r"^```mermaid\n(.*?)^```", ARCHITECTURE.read_text(encoding="utf-8"),
                        re.MULTILINE | re.DOTALL)
    assert drawing, "docs/architecture.md has no Mermaid drawing"
    ids = re.findall(r"(\w+)\[", drawing.group(1))
    assert ids == [layer.name for layer in LAYERS]


def test_the_graph_sees_function_level_relative_and_type_checking_imports(
        tmp_path: Path) -> None:
    """The edges a checker that only read module-level absolute imports would miss."""
    package = tmp_path / "fsm_engine"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text("from .low import x\n")
    (package / "low.py").write_text("x = 1\n")
    (package / "high.py").write_text("def f():\n    from . import low\n")
    (package / "sub" / "__init__.py").write_text("")
    (package / "sub" / "leaf.py").write_text(
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n    from ..high import f\n"
        "from .. import low\nimport fsm_engine.sub\nimport json\n")
    graph = import_graph(package_modules(package))
    assert graph == {
        "fsm_engine": {"fsm_engine.low"},
        "fsm_engine.low": set(),
        "fsm_engine.high": {"fsm_engine.low"},
        "fsm_engine.sub": set(),
        "fsm_engine.sub.leaf": {"fsm_engine.high", "fsm_engine.low", "fsm_engine.sub"},
    }


def test_an_upward_edge_a_sibling_edge_and_a_cycle_are_reported() -> None:
    """The checks fail on what they guard against (not only pass on today's graph)."""
    layers = parse_layers("```layers\ntop (independent): a b\n    c\nbottom: d\n```\n")
    assert [layer.modules for layer in layers] == [
        ("fsm_engine.a", "fsm_engine.b", "fsm_engine.c"), ("fsm_engine.d",)]
    graph = {"fsm_engine.a": {"fsm_engine.d"}, "fsm_engine.b": {"fsm_engine.c"},
             "fsm_engine.c": set(), "fsm_engine.d": {"fsm_engine.a"}}
    assert layer_violations(graph, layers) == [
        "fsm_engine.b imports fsm_engine.c: top modules are independent",
        "fsm_engine.d (bottom) imports fsm_engine.a (top), a higher layer",
    ]
    assert find_cycles(graph) == [["fsm_engine.a", "fsm_engine.d"]]


@pytest.mark.parametrize("text", [
    "no block here\n",
    "```layers\nnocolon\n```\n",
    "```layers\ntop (sideways): a\n```\n",
])
def test_a_malformed_layer_list_is_refused(text: str) -> None:
    """A typo in the list fails loudly instead of silently assigning nothing."""
    with pytest.raises(AssertionError):
        parse_layers(text)
