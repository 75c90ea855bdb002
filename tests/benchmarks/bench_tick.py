"""ns/tick of the interpreter on the obstacle-avoider, beside the same machine written by hand
and, where installed, in `transitions`, `python-statemachine` and `sismic`.

Run: ``python tests/benchmarks/bench_tick.py [--ticks 200000] [--repeat 5]``

Every implementation reads the same scripted inputs (the same ScriptedInputs object) and draws
the turn direction from an equally seeded PRNG, and every one must end in the same state with
the same number of transitions, or the benchmark refuses to print its numbers.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fsm_engine import Interpreter, load_machine  # noqa: E402
from fsm_engine.model import Machine  # noqa: E402
from fsm_engine.providers import ScriptedInputs, SeededRandom  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import peers  # noqa: E402

MACHINE = ROOT / "machines" / "obstacle_avoider.yaml"
SEED = 7


def scenario(ticks: int, period_ms: int) -> ScriptedInputs:
    """Obstacles that come and go at irregular times over the whole run."""
    rng = random.Random(SEED)  # noqa: S311 - a reproducible scenario, not security
    rows, t, raw = [], 0, 1
    end = ticks * period_ms
    while t <= end:
        rows.append((t, {"Obstacle_detector": raw}))
        t += rng.randrange(3, 40) * period_ms
        raw = 1 - raw
    return ScriptedInputs(rows)


class HandWritten:
    """The obstacle-avoider as the spec suggests: one big if/elif on the state."""

    def __init__(self, machine: Machine, inputs: ScriptedInputs, rng: SeededRandom) -> None:
        self.inputs = inputs
        self.rng = rng
        self.source = machine.random_source("Rnd_num_generator")
        self.state = "Start"
        self.tick = 0
        self.time_in_state = 0
        self.transitions = 0

    def step(self) -> None:
        self.tick += 1
        self.time_in_state += 100
        obstacle = self.inputs.read(self.tick * 100).get("Obstacle_detector", 1) == 0
        state, tis, target = self.state, self.time_in_state, None
        if state == "Start":
            if tis >= 3000:
                target = "Move_forward"
        elif state == "Move_forward":
            if obstacle:
                target = "Obstacle"
        elif state == "Obstacle":
            if tis >= 500:
                target = "Move_back"
        elif state == "Move_back":
            if tis >= 500:
                target = "Turn_left" if self.rng.draw(self.source) == 1 else "Turn_right"
        elif state in ("Turn_left", "Turn_right"):  # noqa: SIM102 - mirrors the table's rows
            if tis >= 500 and not obstacle:
                target = "Move_forward"
        if target is not None:
            self.state, self.time_in_state = target, 0
            self.transitions += 1


def measure(step: Callable[[], object], ticks: int) -> float:
    """ns per call of ``step`` over ``ticks`` calls."""
    start = time.perf_counter_ns()
    for _ in range(ticks):
        step()
    return (time.perf_counter_ns() - start) / ticks


def run_fsm_engine(machine: Machine, ticks: int) -> tuple[float, str, int]:
    interpreter = Interpreter(
        machine, inputs=scenario(ticks, machine.tick_ms), rng=SeededRandom(SEED)
    )
    fired = 0

    def step() -> None:
        nonlocal fired
        if interpreter.step() is not None:
            fired += 1

    return measure(step, ticks), interpreter.state, fired


def run_hand_written(machine: Machine, ticks: int) -> tuple[float, str, int]:
    robot = HandWritten(machine, scenario(ticks, machine.tick_ms), SeededRandom(SEED))
    return measure(robot.step, ticks), robot.state, robot.transitions


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=200_000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    machine = load_machine(MACHINE)
    runners: dict[str, Callable[[Machine, int], tuple[float, str, int]]] = {
        "hand-written if/elif": run_hand_written,
        "fsm-engine Interpreter": run_fsm_engine,
    }
    runners.update(peers.available(lambda ticks: scenario(ticks, machine.tick_ms), SEED))
    results: dict[str, list[float]] = {name: [] for name in runners}
    outcomes: dict[str, tuple[str, int]] = {}
    for _ in range(args.repeat):
        for name, runner in runners.items():
            ns, state, fired = runner(machine, args.ticks)
            results[name].append(ns)
            outcomes[name] = (state, fired)
    reference = outcomes["hand-written if/elif"]
    for name, outcome in outcomes.items():
        if outcome != reference:
            print(f"{name} disagrees: ends {outcome}, hand-written ends {reference}")
            return 1
    base = statistics.median(results["hand-written if/elif"])
    print(
        f"obstacle_avoider, {args.ticks} ticks, median of {args.repeat}, "
        f"Python {sys.version.split()[0]}; all end in {reference[0]} after {reference[1]} "
        "transitions"
    )
    print(f"{'implementation':<26} {'ns/tick':>10} {'x hand-written':>15}")
    for name, samples in results.items():
        median = statistics.median(samples)
        print(f"{name:<26} {median:>10.0f} {median / base:>15.2f}")
    missing = peers.missing()
    if missing:
        print("not installed (skipped): " + ", ".join(missing))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
