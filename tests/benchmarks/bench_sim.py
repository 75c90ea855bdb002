"""Simulated seconds per wall second of ``fsm-engine simulate``'s core loop.

Run: ``python tests/benchmarks/bench_sim.py [--seconds 60] [--repeat 5]``

Times ``simulate()`` (world, sensor, interpreter) and, separately, the summary and the SVG,
for the shipped obstacle-avoider in each shipped arena with seed 1. Prints the best of
``--repeat`` runs.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fsm_engine import load_machine  # noqa: E402
from fsm_engine.providers import SeededRandom  # noqa: E402
from fsm_engine.sim import load_arena, robot_for, shipped_arenas, simulate, summarize  # noqa: E402
from fsm_engine.sim.scene import build_scene  # noqa: E402
from fsm_engine.sim.svg import render_svg  # noqa: E402


def main() -> None:
    """Print one line per arena."""
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    machine = load_machine(ROOT / "machines" / "obstacle_avoider.yaml")
    robot = robot_for(machine)
    print(f"obstacle_avoider, {args.seconds:g} simulated s, best of {args.repeat}")
    for name in shipped_arenas():
        arena = load_arena(name)
        best_sim = best_report = float("inf")
        for _ in range(args.repeat):
            start = time.perf_counter()
            run = simulate(machine, arena, robot, seconds=args.seconds, rng=SeededRandom(1))
            middle = time.perf_counter()
            render_svg(build_scene(run, summarize(run)))
            best_sim = min(best_sim, middle - start)
            best_report = min(best_report, time.perf_counter() - middle)
        print(f"  {name:<9} simulate {best_sim * 1000:7.1f} ms = "
              f"{args.seconds / best_sim:7.0f} simulated s per wall s; "
              f"summary + SVG {best_report * 1000:5.1f} ms")


if __name__ == "__main__":
    main()
