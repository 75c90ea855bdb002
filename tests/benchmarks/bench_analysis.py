"""Seconds `fsm_engine.analysis.analyse` takes on generated machines of growing size.

Run: ``python tests/benchmarks/bench_analysis.py [--sizes 1000,2500,5000,10000] [--repeat 3]``

Each machine has N states, 4 transitions per state (4N in all) and 3 bool inputs; every state
has `after` guards on and off its first tick, and a ring of transitions makes every state
reachable. Prints, per size, the reachable configurations and the best of ``--repeat`` wall
and CPU (``time.thread_time_ns``) times for one mode and for ``analyse`` (which explores both
modes and runs every check; witnesses are built when read, so none here), then for building
every finding's witness (what ``--format json`` needs). Load time is not included: the
machines are built from the model (see bench_scale.py for load, tick and the CLI).
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fsm_engine.analysis import analyse  # noqa: E402
from fsm_engine.analysis.explore import explore  # noqa: E402
from fsm_engine.expr.parser import parse_guard  # noqa: E402
from fsm_engine.model import Input, Machine, Output, State, Transition, frozen_mapping  # noqa: E402

# Disjoint guards, as a careful author writes them: the machine is deterministic.
DISJOINT = ["a and not b", "b and not a and after 300ms", "c and not a and not b",
            "a and b and after 250ms"]
# Overlapping guards: thousands of nondeterminism findings, each with a witness (worst case).
OVERLAPPING = ["a and not b", "after 300ms and c", "b or (c and not a)", "after 200ms and not c",
               "a and b and c", "after 500ms", "not a or b"]


def generated_machine(states: int, seed: int = 1, overlapping: bool = False) -> Machine:
    """A machine with ``states`` states, 4 transitions each and inputs a, b, c.

    Built directly from the model (with the real guard parser): the loader refuses files over
    1 MB, and a 10,000-state table is larger than that.
    """
    chooser = random.Random(seed)  # noqa: S311 - reproducible benchmark input
    inputs = tuple(Input(name, "bool", (False, True), ((0, False), (1, True)), 0) for name in "abc")
    names = [f"S{i}" for i in range(states)]
    transitions = []
    for i, name in enumerate(names):
        if overlapping:
            guards = ["after 100ms and a", *chooser.sample(OVERLAPPING, 3)]
        else:
            guards = chooser.sample(DISJOINT, 4)
        # The first target makes a ring, so every state is reachable.
        targets = [(i + 1) % states] + [chooser.randrange(states) for _ in range(3)]
        for target, guard in zip(targets, guards, strict=True):
            transitions.append(Transition(len(transitions), name, names[target], guard,
                                          parse_guard(guard)))
    return Machine(
        name=f"generated_{states}", description="", tick_ms=100, initial="S0", inputs=inputs,
        random_sources=(), outputs=(Output("Motor", ("Stop", "Go")),),
        states=tuple(State(n, frozen_mapping({"Motor": "Go" if i % 2 else "Stop"}))
                     for i, n in enumerate(names)),
        transitions=tuple(transitions))


def best_of(repeat: int, function: object) -> tuple[float, float]:
    """The fastest of ``repeat`` runs: wall and CPU seconds (the CPU of the fastest wall)."""
    times = []
    for _ in range(repeat):
        start, cpu = time.perf_counter(), time.thread_time_ns()
        function()  # type: ignore[operator]
        times.append((time.perf_counter() - start, (time.thread_time_ns() - cpu) / 1e9))
    return min(times)


def main() -> None:
    """Print one line per size."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sizes", default="1000,2500,5000,10000")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--overlapping", action="store_true",
                        help="overlapping guards: a nondeterministic machine (worst case)")
    args = parser.parse_args()
    print("wall/CPU seconds")
    print(f"{'states':>7} {'transitions':>11} {'configs':>8} {'findings':>8} {'explore':>11} "
          f"{'analyse':>11} {'witnesses':>11}")
    for size in (int(s) for s in args.sizes.split(",")):
        machine = generated_machine(size, overlapping=args.overlapping)
        configs = len(explore(machine, "enabled").parents)
        one = best_of(args.repeat, lambda m=machine: explore(m, "enabled"))
        full = best_of(args.repeat, lambda m=machine: analyse(m))
        report = analyse(machine)
        every = best_of(1, lambda r=report: [f.witness for f in r.findings])
        print(f"{size:>7} {len(machine.transitions):>11} {configs:>8} {len(report.findings):>8} "
              f"{one[0]:>5.2f}/{one[1]:<5.2f} {full[0]:>5.2f}/{full[1]:<5.2f} "
              f"{every[0]:>5.2f}/{every[1]:<5.2f}")


if __name__ == "__main__":
    main()
