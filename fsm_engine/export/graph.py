"""The neutral diagram graph: what every renderer draws, extracted once from a machine.

A :class:`Graph` is plain, frozen data — states with their Moore outputs, guarded edges in
priority order (with a Mealy machine's transition outputs), the initial state — with labels
already flattened to one line. Renderers
(:mod:`.mermaid`, :mod:`.dot`, :mod:`.plantuml`) only escape and lay out text; they never look
at the machine. Imports only :mod:`fsm_engine.model`; no I/O, no rendering.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass

from ..model import Machine

__all__ = ["Edge", "Graph", "Node", "from_machine", "one_line", "output_text"]

_SPACE = re.compile(r"\s+")


def one_line(text: str) -> str:
    """``text`` with every run of whitespace (newlines too) as one space, stripped."""
    return _SPACE.sub(" ", text).strip()


def output_text(outputs: tuple[tuple[str, str], ...]) -> str:
    """``Left=Fwd, Right=Fwd``: output assignments on one line."""
    return ", ".join(f"{output}={value}" for output, value in outputs)


@dataclass(frozen=True, slots=True)
class Node:
    """A state as drawn.

    Attributes:
        key: a short ASCII identifier (``s0``, ``s1`` …) for formats whose ids are restricted.
        name: the state name.
        outputs: ``(output, value)`` pairs in declared output order.
        initial: whether this is the machine's initial state.
        final: whether the state is final (entering it ends the run).
    """

    key: str
    name: str
    outputs: tuple[tuple[str, str], ...]
    description: str
    initial: bool
    final: bool = False

    @property
    def output_lines(self) -> tuple[str, ...]:
        """``Left_motor=Stop``, one per output."""
        return tuple(f"{output}={value}" for output, value in self.outputs)


@dataclass(frozen=True, slots=True)
class Edge:
    """A transition as drawn.

    Attributes:
        priority: 1-based rank among the transitions leaving ``source`` (1 is tried first).
        siblings: how many transitions leave ``source``.
        guard: the guard exactly as written, on one line.
        actions: the transition's actions as written, each on one line, in order.
        outputs: the ``(output, value)`` pairs a Mealy transition sets.
    """

    source: Node
    target: Node
    guard: str
    priority: int
    siblings: int
    description: str
    actions: tuple[str, ...] = ()
    outputs: tuple[tuple[str, str], ...] = ()

    @property
    def effect(self) -> str:
        """What firing does: the actions in order, then the outputs a Mealy transition sets,
        ``; `` between them: ``n = n + 1; Left=Fwd, Right=Fwd``."""
        outputs = (output_text(self.outputs),) if self.outputs else ()
        return "; ".join((*self.actions, *outputs))

    @property
    def rule(self) -> str:
        """The guard, then one ``/`` and the effect when there is one (UML's
        ``guard / effect``): ``n < 3 / n = n + 1; Left=Fwd``."""
        return f"{self.guard} / {self.effect}" if self.actions or self.outputs else self.guard

    @property
    def label(self) -> str:
        """The rule, prefixed by its priority (``2. …``) when its state has several edges."""
        return f"{self.priority}. {self.rule}" if self.siblings > 1 else self.rule


@dataclass(frozen=True, slots=True)
class Graph:
    """A machine as a diagram: nodes in declared order, edges in file (priority) order."""

    name: str
    description: str
    nodes: tuple[Node, ...]
    edges: tuple[Edge, ...]
    initial_outputs: tuple[tuple[str, str], ...] = ()

    @property
    def initial_label(self) -> str:
        """The label of the arrow into the initial state: ``/ Left=Stop, Right=Stop`` for a
        Mealy machine's initial outputs, else empty."""
        return f"/ {output_text(self.initial_outputs)}" if self.initial_outputs else ""

    @property
    def initial(self) -> Node:
        """The initial state's node."""
        return next(node for node in self.nodes if node.initial)


def from_machine(machine: Machine) -> Graph:
    """The diagram graph of ``machine``."""
    nodes = {
        state.name: Node(
            key=f"s{index}",
            name=state.name,
            outputs=tuple((o.name, state.outputs[o.name]) for o in machine.outputs
                          if o.name in state.outputs),
            description=one_line(state.description),
            initial=state.name == machine.initial,
            final=state.final,
        )
        for index, state in enumerate(machine.states)
    }
    counts = Counter(t.source for t in machine.transitions)
    seen: Counter[str] = Counter()
    edges: list[Edge] = []
    # File order, so the drawing follows the table a reader compares it with.
    for t in machine.transitions:
        seen[t.source] += 1
        edges.append(Edge(source=nodes[t.source], target=nodes[t.target],
                          guard=one_line(t.guard_text), priority=seen[t.source],
                          siblings=counts[t.source], description=one_line(t.description),
                          actions=tuple(one_line(text) for text in t.action_texts),
                          outputs=tuple(t.outputs.items())))
    first = machine.initial_outputs
    return Graph(name=machine.name, description=one_line(machine.description),
                 nodes=tuple(nodes.values()), edges=tuple(edges),
                 initial_outputs=() if first is None else tuple(first.items()))
