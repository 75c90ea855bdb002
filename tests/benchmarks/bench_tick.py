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
- ``transitions``, ``python-statemachine`` and ``sismic`` where installed;
- for each of ``machines/sonar_avoider.yaml`` (a number input), ``escape_avoider.yaml`` (a
  variable and actions) and ``traffic_light.yaml`` (a latched button, a lamp fault), with its
  own input script (``shipped.py``): its hand-written switch reading a list, ``Interpreter`` +
  ``ScriptedInputs`` and the pure ``step()``, each as a ratio to its own switch and to the
  robot's same row. ``--shipped-only`` runs these and the robot rows they are compared with.

Every implementation reads the same scenario and draws the turn direction from an equally
seeded PRNG, and every one must end in the same state (the 10,000-state machine in its copy of
it) with the same number of transitions, or the benchmark refuses to print its numbers. Each
shipped machine's three rows must agree with each other in the same way; before they are timed,
its script must visit every state and its switch must take the interpreter's path tick by tick.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from types import MappingProxyType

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
from fsm_engine.compiled import compile_machine  # noqa: E402
from fsm_engine.model import Machine, State, Transition  # noqa: E402
from fsm_engine.providers import ScriptedInputs, SeededRandom  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import peers  # noqa: E402
import shipped  # noqa: E402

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
    return run_script(machine, lambda: scenario(ticks, machine.tick_ms), ticks)


def run_script(machine: Machine, script: Callable[[], ScriptedInputs], ticks: int) -> Result:
    """``Interpreter`` + a fresh ``ScriptedInputs`` from ``script`` on every run."""
    def make() -> tuple[Interpreter, Callable[[], object]]:
        interpreter = Interpreter(machine, inputs=script(), rng=SeededRandom(SEED))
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
    rng = SeededRandom(SEED)
    by_raw = {raw: TickInputs({"Obstacle_detector": raw}, rng.draw) for raw in (0, 1)}
    return _pure_run(machine, [by_raw[raw] for raw in scenario_list(ticks, machine.tick_ms)],
                     ticks)


def run_pure_script(machine: Machine, script: ScriptedInputs, ticks: int) -> Result:
    """The pure ``step()`` handed each tick's row of ``script``, as :func:`run_pure` is handed
    the robot's: one ``TickInputs`` per distinct row."""
    rng, period = SeededRandom(SEED), machine.tick_ms
    by_row: dict[int, TickInputs] = {}
    per_tick = []
    for k in range(ticks + 1):
        row = script.read(k * period)  # one object per distinct row, kept alive by the script
        per_tick.append(by_row.setdefault(id(row), TickInputs(row, rng.draw)))
    return _pure_run(machine, per_tick, ticks)


def _pure_run(machine: Machine, per_tick: list[TickInputs], ticks: int) -> Result:
    """``ticks`` pure ``step()`` calls, tick ``k`` handed ``per_tick[k]``."""
    snapshot: Snapshot = initial_snapshot(machine)
    fired = 0

    def advance() -> None:
        nonlocal snapshot, fired
        snapshot = step(machine, snapshot, per_tick[snapshot.tick + 1])
        if snapshot.fired is not None:
            fired += 1

    cpu, wall = measure(advance, ticks)
    return cpu, wall, snapshot.state, fired


def run_shipped(item: shipped.Shipped, rows: shipped.Rows, ticks: int) -> dict[str, Result]:
    """One run of each of a shipped machine's three rows, in the order printed."""
    machine = item.machine
    switch = item.switch(machine, ScriptedInputs(rows), ticks, SEED)
    return {
        "switch (list)": (*measure(switch.step, ticks), switch.state, switch.transitions),
        "+ScriptedInputs": run_script(machine, lambda: ScriptedInputs(rows), ticks),
        "pure step()": run_pure_script(machine, ScriptedInputs(rows), ticks),
    }


def decode_ns(machine: Machine, rows: Sequence[tuple[int, Mapping[str, object]]],
              calls: int) -> float:
    """CPU ns of one decode of a new answer (S4), the part of a tick that depends on the input
    types: the script's first two answers, each naming every input, in turn."""
    compiled = compile_machine(machine)
    defaults = dict(compiled.default_raw)
    answers: list[dict[str, object]] = []
    for _, values in rows:
        answer = {**(answers[-1] if answers else defaults), **values}
        if not answers or answer != answers[-1]:
            answers.append(answer)
        if len(answers) == 2:
            break
    previous, decode = MappingProxyType(defaults), compiled.decode
    cpu = time.thread_time_ns()
    for k in range(calls):
        decode(previous, answers[k & 1], k)
    return (time.thread_time_ns() - cpu) / calls


SHIPPED_BESIDE = {"switch (list)": "minimal switch (list)",
                  "+ScriptedInputs": "Interpreter+ScriptedInputs", "pure step()": "pure step()"}
"""Each shipped-machine row and the robot's row it is compared with."""


def big_machine(robot: Machine, states: int) -> Machine:
    """Copies of the robot in a ring: copy i's turns lead to copy i+1's Move_forward."""
    copies = -(-states // len(robot.states))

    def name(state: str, i: int) -> str:
        return f"{state}_{i}"

    new_states: list[State] = []
    new_transitions: list[Transition] = []
    for i in range(copies):
        new_states += [State(name(s.name, i), s.outputs) for s in robot.states]
        for t in robot.transitions:
            to = (i + 1) % copies if t.target == "Move_forward" and t.source != "Start" else i
            new_transitions.append(Transition(len(new_transitions), name(t.source, i),
                                              name(t.target, to), t.guard_text, t.guard))
    return Machine(f"{robot.name}_x{copies}", "", robot.tick_ms, name(robot.initial, 0),
                   robot.inputs, robot.random_sources, robot.outputs, tuple(new_states),
                   tuple(new_transitions), robot.safe_outputs, "<generated>")


def median(samples: list[tuple[float, float]]) -> tuple[float, float]:
    """The median CPU and the median wall time of ``samples``."""
    return (statistics.median(c for c, _ in samples), statistics.median(w for _, w in samples))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=200_000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--shipped-only", action="store_true",
                        help="only the shipped machines' rows and the robot rows beside them")
    args = parser.parse_args()
    machine = load_machine(MACHINE)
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
    if args.shipped_only:
        runners = {name: runners[name] for name in SHIPPED_BESIDE.values()}
    else:
        runners.update(peers.available(lambda ticks: scenario(ticks, machine.tick_ms), SEED))
    big = None if args.shipped_only else big_machine(machine, BIG_STATES)
    big_row = "" if big is None else f"{len(big.states)} states+Scripted"
    mealy = load_machine(MEALY)
    # Each Mealy row, its runner and the robot's row it is compared with.
    mealy_rows: dict[str, tuple[Callable[[Machine, int], Result], str]] = {}
    if not args.shipped_only:
        mealy_rows = {"Mealy avoider+Scripted": (run_scripted, "Interpreter+ScriptedInputs"),
                      "Mealy avoider pure step()": (run_pure, "pure step()")}
    # Each shipped machine's script, checked to exercise it before anything is timed.
    machines = shipped.shipped_machines()
    scripts = {item.name: item.rows(args.ticks) for item in machines}
    try:
        covered = [shipped.exercise(item, scripts[item.name], args.ticks, SEED)
                   for item in machines]
    except shipped.ExerciseError as exc:
        print(f"bench_tick: {exc}", file=sys.stderr)
        return 1
    results: dict[str, list[tuple[float, float]]] = {
        name: [] for name in [*runners, *([big_row] if big else []), *mealy_rows]}
    outcomes: dict[str, tuple[str, int]] = {}
    shipped_results: dict[str, dict[str, list[tuple[float, float]]]] = {
        item.name: {row: [] for row in SHIPPED_BESIDE} for item in machines}
    shipped_outcomes: dict[str, dict[str, tuple[str, int]]] = {item.name: {} for item in machines}
    decodes: dict[str, list[float]] = {name: [] for name in ["obstacle_avoider", *scripts]}
    for _ in range(args.repeat):
        for name, runner in runners.items():
            cpu, wall, state, fired = runner(machine, args.ticks)
            results[name].append((cpu, wall))
            outcomes[name] = (state, fired)
        if big is not None:
            cpu, wall, state, fired = run_scripted(big, args.ticks)
            results[big_row].append((cpu, wall))
            outcomes[big_row] = (state.rsplit("_", 1)[0], fired)
        for name, (runner, _) in mealy_rows.items():
            cpu, wall, state, fired = runner(mealy, args.ticks)
            results[name].append((cpu, wall))
            # One Turn state where the spec's machine has Turn_left and Turn_right.
            outcomes[name] = (state, fired)
        robot_rows = scenario_rows(args.ticks, machine.tick_ms)
        decodes["obstacle_avoider"].append(decode_ns(machine, robot_rows, args.ticks))
        for item in machines:
            decodes[item.name].append(decode_ns(item.machine, scripts[item.name], args.ticks))
            for row, (cpu, wall, state, fired) in run_shipped(
                    item, scripts[item.name], args.ticks).items():
                shipped_results[item.name][row].append((cpu, wall))
                shipped_outcomes[item.name][row] = (state, fired)
    reference = outcomes[baseline]
    for name in mealy_rows:
        turn = reference[0].split("_")[0]
        if outcomes[name] == (turn, reference[1]):
            outcomes[name] = reference
    for name, outcome in outcomes.items():
        if outcome != reference:
            print(f"{name} disagrees: ends {outcome}, the minimal switch ends {reference}")
            return 1
    for item in machines:
        own = shipped_outcomes[item.name]["switch (list)"]
        for row, outcome in shipped_outcomes[item.name].items():
            if outcome != own:
                print(f"{item.name} {row} disagrees: ends {outcome}, its switch ends {own}")
                return 1
    base_cpu, base_wall = median(results[baseline])
    robot_cpu = statistics.median(cpu for cpu, _ in results["Interpreter+ScriptedInputs"])
    print(f"obstacle_avoider, {args.ticks} ticks, median of {args.repeat}, "
          f"Python {sys.version.split()[0]}; all end in {reference[0]} after {reference[1]} "
          "transitions")
    print(f"{'implementation':<28} {'CPU ns':>8} {'x base':>7} {'wall ns':>8} {'x base':>7}")
    for name, samples in results.items():
        cpu, wall = median(samples)
        print(f"{name:<28} {cpu:>8.0f} {cpu / base_cpu:>7.2f} {wall:>8.0f} "
              f"{wall / base_wall:>7.2f}")
    if big is not None:
        big_cpu = statistics.median(c for c, _ in results[big_row])
        print(f"{len(big.states)}-state tick / robot tick (CPU): {big_cpu / robot_cpu:.2f}")
    for name, (_, robot_row) in mealy_rows.items():
        mealy_cpu = statistics.median(c for c, _ in results[name])
        robot_row_cpu = statistics.median(c for c, _ in results[robot_row])
        print(f"{name} / {robot_row} (CPU): {mealy_cpu / robot_row_cpu:.2f}")
    # The pure step() is handed its inputs and returns a Snapshot: like for like, that is
    # step_with() plus the .snapshot it builds; beside it, against the bare pulled step().
    pure_cpu = statistics.median(c for c, _ in results["pure step()"])
    for row in ("step_with+.snapshot", "Interpreter+callable", "Interpreter+ScriptedInputs"):
        if row in results:
            row_cpu = statistics.median(c for c, _ in results[row])
            print(f"pure step() / {row} (CPU): {pure_cpu / row_cpu:.2f}")
    print()
    print("the shipped machines, each on its own script; x switch: to its own hand switch, "
          "x robot: to the robot's same row above")
    print(f"obstacle_avoider: {len(scenario_rows(args.ticks, machine.tick_ms))} script rows")
    for line in covered:
        print(line)
    print("one decode of a new answer (CPU ns): " + ", ".join(
        f"{name} {statistics.median(samples):.0f}" for name, samples in decodes.items()))
    print(f"{'machine':<15} {'row':<16} {'CPU ns':>7} {'x switch':>8} {'x robot':>7} "
          f"{'wall ns':>7} {'x switch':>8} {'x robot':>7}")
    for item in machines:
        rows = shipped_results[item.name]
        own_cpu, own_wall = median(rows["switch (list)"])
        for row, samples in rows.items():
            cpu, wall = median(samples)
            robot_row_cpu, robot_row_wall = median(results[SHIPPED_BESIDE[row]])
            print(f"{item.name:<15} {row:<16} {cpu:>7.0f} {cpu / own_cpu:>8.2f} "
                  f"{cpu / robot_row_cpu:>7.2f} {wall:>7.0f} {wall / own_wall:>8.2f} "
                  f"{wall / robot_row_wall:>7.2f}")
    missing = peers.missing()
    if missing and not args.shipped_only:
        print("not installed (skipped): " + ", ".join(missing))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
