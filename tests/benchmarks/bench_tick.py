"""Per-tick cost of fsm-engine on the obstacle-avoider against the simplest hand-written code.

Run: ``python tests/benchmarks/bench_tick.py [--ticks 200000] [--repeat 5]``

The baseline is the minimal hand-written if/elif switch reading its inputs from a list; every
other row is a ratio to it within this one process. CPU time (``time.thread_time_ns``) is
printed beside wall time: on a shared machine CPU time is the steadier of the two. Rows:

- the same switch reading through ``ScriptedInputs`` (the old baseline);
- ``Interpreter`` + ``ScriptedInputs`` (the hold fast path: no call while a row holds);
- ``Interpreter`` + a plain callable returning a fresh dict every tick;
- ``Interpreter.step_with`` (the push entry of the real-time runner, replay and simulation);
- ``Interpreter.step_with`` and its ``.snapshot`` every tick, the work the pure ``step()`` does;
- the pure ``step()``, which builds a ``Snapshot`` every tick;
- ``Interpreter`` + ``ScriptedInputs`` on a 10,000-state machine (1,667 copies of the robot in
  a ring), as a ratio to the robot's row too;
- ``Interpreter`` + ``ScriptedInputs`` and the pure ``step()`` on ``machines/mealy_avoider.yaml``,
  the same robot as a Mealy machine (outputs set by transitions, S27), as ratios to the
  robot's rows;
- ``transitions``, ``python-statemachine`` and ``sismic`` where installed.

Every implementation reads the same scenario and draws the turn direction from an equally
seeded PRNG, and every one must end in the same state (the 10,000-state machine in its copy of
it) with the same number of transitions, or the benchmark refuses to print its numbers.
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

from fsm_engine import (  # noqa: E402
    Interpreter,
    Snapshot,
    TickInputs,
    initial_snapshot,
    load_machine,
    step,
)
from fsm_engine.model import Machine, State, Transition  # noqa: E402
from fsm_engine.providers import ScriptedInputs, SeededRandom  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import peers  # noqa: E402

MACHINE = ROOT / "machines" / "obstacle_avoider.yaml"
MEALY = ROOT / "machines" / "mealy_avoider.yaml"
SEED = 7
BIG_STATES = 10_000

Result = tuple[float, float, str, int]
"""CPU ns per tick, wall ns per tick, the final state, transitions taken."""


def scenario_rows(ticks: int, period_ms: int) -> list[tuple[int, dict[str, int]]]:
    """Obstacles that come and go at irregular times over the whole run."""
    rng = random.Random(SEED)  # noqa: S311 - a reproducible scenario, not security
    rows, t, raw = [], 0, 1
    end = ticks * period_ms
    while t <= end:
        rows.append((t, {"Obstacle_detector": raw}))
        t += rng.randrange(3, 40) * period_ms
        raw = 1 - raw
    return rows


def scenario(ticks: int, period_ms: int) -> ScriptedInputs:
    """The scenario as a ``ScriptedInputs``."""
    return ScriptedInputs(scenario_rows(ticks, period_ms))


def scenario_list(ticks: int, period_ms: int) -> list[int]:
    """The scenario as one raw value per tick (index = tick number)."""
    script = scenario(ticks, period_ms)
    return [int(script.read(k * period_ms).get("Obstacle_detector", 1)) for k in range(ticks + 1)]


class MinimalSwitch:
    """The obstacle-avoider as the spec suggests: one if/elif on the state, inputs in a list."""

    def __init__(self, machine: Machine, raws: list[int], rng: SeededRandom) -> None:
        self.raws = raws
        self.rng = rng
        self.source = machine.random_source("Rnd_num_generator")
        self.state = "Start"
        self.tick = 0
        self.time_in_state = 0
        self.transitions = 0

    def step(self) -> None:
        self.tick += 1
        self.time_in_state += 100
        obstacle = self.raws[self.tick] == 0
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


class ProviderSwitch(MinimalSwitch):
    """The same switch, reading its inputs through ``ScriptedInputs`` as the old baseline did."""

    def __init__(self, machine: Machine, inputs: ScriptedInputs, rng: SeededRandom) -> None:
        super().__init__(machine, [], rng)
        self.inputs = inputs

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


def measure(advance: Callable[[], object], ticks: int) -> tuple[float, float]:
    """CPU and wall ns per call of ``advance`` over ``ticks`` calls."""
    cpu, wall = time.thread_time_ns(), time.perf_counter_ns()
    for _ in range(ticks):
        advance()
    return (time.thread_time_ns() - cpu) / ticks, (time.perf_counter_ns() - wall) / ticks


def run_minimal(machine: Machine, ticks: int) -> Result:
    robot = MinimalSwitch(machine, scenario_list(ticks, machine.tick_ms), SeededRandom(SEED))
    return (*measure(robot.step, ticks), robot.state, robot.transitions)


def run_provider_switch(machine: Machine, ticks: int) -> Result:
    robot = ProviderSwitch(machine, scenario(ticks, machine.tick_ms), SeededRandom(SEED))
    return (*measure(robot.step, ticks), robot.state, robot.transitions)


def _timed(make: Callable[[], tuple[Interpreter, Callable[[], object]]], ticks: int) -> Result:
    """Time ``advance`` bare (as the switch's own step is timed), then count its transitions
    on a second, identical run, so counting adds nothing to the time."""
    interpreter, advance = make()
    cpu, wall = measure(advance, ticks)
    counted, advance = make()
    fired = sum(advance() is not None for _ in range(ticks))
    assert counted.state == interpreter.state
    return cpu, wall, interpreter.state, fired


def run_scripted(machine: Machine, ticks: int) -> Result:
    def make() -> tuple[Interpreter, Callable[[], object]]:
        interpreter = Interpreter(machine, inputs=scenario(ticks, machine.tick_ms),
                                  rng=SeededRandom(SEED))
        return interpreter, interpreter.step

    return _timed(make, ticks)


def run_callable(machine: Machine, ticks: int) -> Result:
    raws, period = scenario_list(ticks, machine.tick_ms), machine.tick_ms

    def make() -> tuple[Interpreter, Callable[[], object]]:
        interpreter = Interpreter(machine, rng=SeededRandom(SEED),
                                  inputs=lambda t: {"Obstacle_detector": raws[t // period]})
        return interpreter, interpreter.step

    return _timed(make, ticks)


def run_push(machine: Machine, ticks: int) -> Result:
    raws = scenario_list(ticks, machine.tick_ms)

    def make() -> tuple[Interpreter, Callable[[], object]]:
        interpreter = Interpreter(machine, rng=SeededRandom(SEED))
        step_with, ticks_done = interpreter.step_with, iter(range(1, ticks + 1))

        def advance() -> object:
            return step_with({"Obstacle_detector": raws[next(ticks_done)]})

        return interpreter, advance

    return _timed(make, ticks)


def run_snapshots(machine: Machine, ticks: int) -> Result:
    raws = scenario_list(ticks, machine.tick_ms)

    def make() -> tuple[Interpreter, Callable[[], object]]:
        interpreter = Interpreter(machine, rng=SeededRandom(SEED))
        step_with, ticks_done = interpreter.step_with, iter(range(1, ticks + 1))

        def advance() -> object:
            fired = step_with({"Obstacle_detector": raws[next(ticks_done)]})
            interpreter.snapshot  # noqa: B018 - the work measured: a Snapshot per tick
            return fired

        return interpreter, advance

    return _timed(make, ticks)


def run_pure(machine: Machine, ticks: int) -> Result:
    raws, rng = scenario_list(ticks, machine.tick_ms), SeededRandom(SEED)
    by_raw = {raw: TickInputs({"Obstacle_detector": raw}, rng.draw) for raw in (0, 1)}
    snapshot: Snapshot = initial_snapshot(machine)
    fired = 0

    def advance() -> None:
        nonlocal snapshot, fired
        snapshot = step(machine, snapshot, by_raw[raws[snapshot.tick + 1]])
        if snapshot.fired is not None:
            fired += 1

    cpu, wall = measure(advance, ticks)
    return cpu, wall, snapshot.state, fired


def big_machine(robot: Machine, states: int) -> Machine:
    """Copies of the robot in a ring: copy i's turns lead to copy i+1's Move_forward."""
    copies = -(-states // len(robot.states))

    def name(state: str, i: int) -> str:
        return f"{state}_{i}"

    new_states, new_transitions = [], []
    for i in range(copies):
        new_states += [State(name(s.name, i), s.outputs) for s in robot.states]
        for t in robot.transitions:
            to = (i + 1) % copies if t.target == "Move_forward" and t.source != "Start" else i
            new_transitions.append(Transition(len(new_transitions), name(t.source, i),
                                              name(t.target, to), t.guard_text, t.guard))
    return Machine(f"{robot.name}_x{copies}", "", robot.tick_ms, name(robot.initial, 0),
                   robot.inputs, robot.random_sources, robot.outputs, tuple(new_states),
                   tuple(new_transitions), robot.safe_outputs, "<generated>")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=200_000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    machine = load_machine(MACHINE)
    big = big_machine(machine, BIG_STATES)
    baseline = "minimal switch (list)"
    runners: dict[str, Callable[[Machine, int], Result]] = {
        baseline: run_minimal,
        "switch via ScriptedInputs": run_provider_switch,
        "Interpreter+ScriptedInputs": run_scripted,
        "Interpreter+callable": run_callable,
        "Interpreter.step_with": run_push,
        "step_with+.snapshot": run_snapshots,
        "pure step()": run_pure,
    }
    runners.update(peers.available(lambda ticks: scenario(ticks, machine.tick_ms), SEED))
    big_row = f"{len(big.states)} states+Scripted"
    mealy = load_machine(MEALY)
    mealy_rows = {"Mealy avoider+Scripted": run_scripted, "Mealy avoider pure step()": run_pure}
    results: dict[str, list[tuple[float, float]]] = {
        name: [] for name in [*runners, big_row, *mealy_rows]}
    outcomes: dict[str, tuple[str, int]] = {}
    for _ in range(args.repeat):
        for name, runner in runners.items():
            cpu, wall, state, fired = runner(machine, args.ticks)
            results[name].append((cpu, wall))
            outcomes[name] = (state, fired)
        cpu, wall, state, fired = run_scripted(big, args.ticks)
        results[big_row].append((cpu, wall))
        outcomes[big_row] = (state.rsplit("_", 1)[0], fired)
        for name, runner in mealy_rows.items():
            cpu, wall, state, fired = runner(mealy, args.ticks)
            results[name].append((cpu, wall))
            # One Turn state where the spec's machine has Turn_left and Turn_right.
            outcomes[name] = (state, fired)
    reference = outcomes[baseline]
    for name in mealy_rows:
        turn = reference[0].split("_")[0]
        if outcomes[name] == (turn, reference[1]):
            outcomes[name] = reference
    for name, outcome in outcomes.items():
        if outcome != reference:
            print(f"{name} disagrees: ends {outcome}, the minimal switch ends {reference}")
            return 1
    base_cpu = statistics.median(cpu for cpu, _ in results[baseline])
    base_wall = statistics.median(wall for _, wall in results[baseline])
    robot_cpu = statistics.median(cpu for cpu, _ in results["Interpreter+ScriptedInputs"])
    print(f"obstacle_avoider, {args.ticks} ticks, median of {args.repeat}, "
          f"Python {sys.version.split()[0]}; all end in {reference[0]} after {reference[1]} "
          "transitions")
    print(f"{'implementation':<28} {'CPU ns':>8} {'x base':>7} {'wall ns':>8} {'x base':>7}")
    for name, samples in results.items():
        cpu = statistics.median(c for c, _ in samples)
        wall = statistics.median(w for _, w in samples)
        print(f"{name:<28} {cpu:>8.0f} {cpu / base_cpu:>7.2f} {wall:>8.0f} "
              f"{wall / base_wall:>7.2f}")
    big_cpu = statistics.median(c for c, _ in results[big_row])
    print(f"{len(big.states)}-state tick / robot tick (CPU): {big_cpu / robot_cpu:.2f}")
    for name, robot_row in zip(mealy_rows, ("Interpreter+ScriptedInputs", "pure step()"),
                               strict=True):
        mealy_cpu = statistics.median(c for c, _ in results[name])
        robot_row_cpu = statistics.median(c for c, _ in results[robot_row])
        print(f"{name} / {robot_row} (CPU): {mealy_cpu / robot_row_cpu:.2f}")
    # The pure step() is handed its inputs and returns a Snapshot: like for like, that is
    # step_with() plus the .snapshot it builds; beside it, against the bare pulled step().
    pure_cpu = statistics.median(c for c, _ in results["pure step()"])
    for row in ("step_with+.snapshot", "Interpreter+callable", "Interpreter+ScriptedInputs"):
        row_cpu = statistics.median(c for c, _ in results[row])
        print(f"pure step() / {row} (CPU): {pure_cpu / row_cpu:.2f}")
    missing = peers.missing()
    if missing:
        print("not installed (skipped): " + ", ".join(missing))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
