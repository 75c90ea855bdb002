"""Strongly connected components of a small directed graph, iteratively (no recursion limit).

Plain algorithms on ``dict[node, set[node]]``; imports nothing from fsm_engine.
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Set
from dataclasses import dataclass
from typing import Generic, TypeVar

__all__ = ["Components", "bottom_components", "strongly_connected"]

N = TypeVar("N", bound=Hashable)


@dataclass(frozen=True, slots=True)
class Components(Generic[N]):
    """Every strongly connected component, and those no edge leaves (the bottom ones)."""

    all: tuple[frozenset[N], ...]
    bottom: tuple[frozenset[N], ...]


def strongly_connected(graph: Mapping[N, Set[N]]) -> list[frozenset[N]]:
    """Tarjan's algorithm with an explicit stack; every successor must be a key of ``graph``."""
    index: dict[N, int] = {}
    low: dict[N, int] = {}
    on_stack: set[N] = set()
    stack: list[N] = []
    found: list[frozenset[N]] = []
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(graph[root]))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, successors = work[-1]
            for succ in successors:
                if succ not in index:
                    index[succ] = low[succ] = len(index)
                    stack.append(succ)
                    on_stack.add(succ)
                    work.append((succ, iter(graph[succ])))
                    break
                if succ in on_stack:
                    low[node] = min(low[node], index[succ])
            else:
                work.pop()
                if work:
                    parent = work[-1][0]
                    low[parent] = min(low[parent], low[node])
                if low[node] == index[node]:
                    component = set()
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        component.add(member)
                        if member == node:
                            break
                    found.append(frozenset(component))
    return found


def bottom_components(graph: Mapping[N, Set[N]]) -> Components[N]:
    """The components of ``graph`` and the bottom ones (self-loops do not count as leaving)."""
    components = strongly_connected(graph)
    bottom = tuple(c for c in components if all(s in c for n in c for s in graph[n]))
    return Components(tuple(components), bottom)
