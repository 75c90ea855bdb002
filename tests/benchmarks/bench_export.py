"""Time the exporters on the shipped obstacle_avoider: text renderers, and SVG through dot.

Run: PYTHONPATH=. python tests/benchmarks/bench_export.py  (prints one line per measurement)
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from fsm_engine import load_machine
from fsm_engine.export import (
    from_machine,
    render_dot,
    render_mermaid,
    render_plantuml,
    render_with_dot,
)

MACHINE = Path(__file__).resolve().parents[2] / "machines" / "obstacle_avoider.yaml"


def _per_call_us(action: Callable[[], object], repeat: int) -> float:
    start = time.perf_counter()
    for _ in range(repeat):
        action()
    return (time.perf_counter() - start) / repeat * 1e6


def main() -> None:
    """Print microseconds per call for each exporter."""
    machine = load_machine(str(MACHINE))
    graph = from_machine(machine)
    print(f"from_machine      {_per_call_us(lambda: from_machine(machine), 2000):9.1f} us")
    for name, render in (("mermaid", render_mermaid), ("dot", render_dot),
                         ("plantuml", render_plantuml)):
        cost = _per_call_us(lambda r=render: r(graph), 2000)  # type: ignore[misc]
        print(f"render_{name:<10} {cost:9.1f} us")
    dot_text = render_dot(graph)
    cost = _per_call_us(lambda: render_with_dot(dot_text, "svg"), 20)
    print(f"dot -Tsvg          {cost:9.1f} us")


if __name__ == "__main__":
    main()
