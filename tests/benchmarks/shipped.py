"""The three other shipped machines for bench_tick.py: their input scripts and hand switches.

Each machine is loaded from its file under ``machines/``. Beside it:

- an input script for a run of any length, drawn from a seeded PRNG, that makes the machine
  visit every state (:func:`exercise` refuses a run that does not) and, over the benchmark's
  200,000 ticks, fire every transition (:func:`exercise` says which never fired);
- a hand-written if/elif switch doing the same work, the floor for that machine: its inputs in
  plain lists (one raw value per tick), its turn direction from :class:`random.Random`, nothing
  of fsm-engine inside. It restates the machine file, so :func:`exercise` also checks that it
  takes the interpreter's path, tick by tick: a changed file is caught there.

The traffic light's presses are short (20-90 ms, under a tick, latched as a CSV script latches
them, S18) and at least 300 ms apart, so every press is read by one tick alone, with the tick
before it reading no press: guards reading ``Button`` or ``rose(Button)`` take the same path on
this script (``tests/test_interpreter.py`` runs both).
"""

from __future__ import annotations

import random
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

from fsm_engine import Interpreter, load_machine
from fsm_engine.model import Machine, RawValue
from fsm_engine.providers import ScriptedInputs, SeededRandom
from fsm_engine.providers.inputs import latch_rows

ROOT = Path(__file__).resolve().parents[2]
Rows = list[tuple[int, Mapping[str, RawValue]]]
TURN = (0, 1)
"""``Rnd_num_generator``'s values: ``SeededRandom`` draws ``choice`` of them, as the switches do."""


def per_tick(script: ScriptedInputs, name: str, default: RawValue, ticks: int,
             period_ms: int) -> list[RawValue]:
    """The raw value of ``name`` at each tick (index = tick number), as a hand switch reads it."""
    return [script.read(k * period_ms).get(name, default) for k in range(ticks + 1)]


class HandSwitch:
    """The state, time in state and transition count every hand-written switch keeps."""

    def __init__(self, initial: str) -> None:
        self.state = initial
        self.tick = 0
        self.time_in_state = 0
        self.transitions = 0

    def step(self) -> None:
        """One tick."""
        raise NotImplementedError

    def variables(self) -> tuple[int, ...]:
        """The machine's variables, in declared order (none but the escape avoider's)."""
        return ()


# --- sonar_avoider: a number input --------------------------------------------------------------

def sonar_rows(ticks: int, period_ms: int) -> Rows:
    """Something approaching and leaving the sonar: 400 cm down to 5 cm (now and then only to
    25 cm, the slow band) and back at a random speed each way, now and then stepping in at
    10 cm at once; a row per tick while the distance changes."""
    rng = random.Random(7)  # noqa: S311 - a reproducible scenario, not security
    rows: Rows = []
    k, last = 0, 400.0

    def put(distance: float) -> None:
        nonlocal k, last
        distance = round(distance, 1)
        if distance != last:
            rows.append((k * period_ms, {"Distance": distance}))
            last = distance
        k += 1

    def sweep(to: float) -> None:
        speed = rng.uniform(2.0, 30.0)  # cm per tick
        start = last
        steps = max(1, round(abs(to - start) / speed))
        for i in range(1, steps + 1):
            put(start + (to - start) * i / steps)

    while k <= ticks:
        for _ in range(rng.randrange(40)):
            put(400.0)
        if rng.random() < 0.2:
            for _ in range(rng.randrange(3, 20)):
                put(10.0)
        else:
            sweep(rng.choice((5.0, 5.0, 5.0, 25.0)))
            for _ in range(rng.randrange(10)):
                put(last)
        sweep(400.0)
    return rows


class SonarSwitch(HandSwitch):
    """``machines/sonar_avoider.yaml`` as one if/elif on the state, distances in a list."""

    def __init__(self, distances: list[float], seed: int) -> None:
        super().__init__("Start")
        self.distances = distances
        self.choice = random.Random(seed).choice  # noqa: S311 - SeededRandom's draws

    def step(self) -> None:
        self.tick += 1
        self.time_in_state += 100
        distance = self.distances[self.tick]
        state, tis, target = self.state, self.time_in_state, None
        if state == "Start":
            if tis >= 3000:
                target = "Move_forward"
        elif state == "Move_forward":
            if distance < 20:
                target = "Obstacle"
            elif distance < 40:
                target = "Slow_down"
        elif state == "Slow_down":
            if distance < 20:
                target = "Obstacle"
            elif distance >= 40:
                target = "Move_forward"
        elif state == "Obstacle":
            if tis >= 500:
                target = "Move_back"
        elif state == "Move_back":
            if tis >= 500:
                target = "Turn_left" if self.choice(TURN) == 1 else "Turn_right"
        elif tis >= 500:  # Turn_left, Turn_right
            if distance >= 40:
                target = "Move_forward"
            elif distance >= 20:
                target = "Slow_down"
        if target is not None:
            self.state, self.time_in_state = target, 0
            self.transitions += 1


def sonar_switch(machine: Machine, script: ScriptedInputs, ticks: int, seed: int) -> HandSwitch:
    """The sonar's switch reading ``script`` as a list."""
    distances = [float(raw) for raw in per_tick(script, "Distance", 400.0, ticks, machine.tick_ms)]
    return SonarSwitch(distances, seed)


# --- escape_avoider: a variable and actions -----------------------------------------------------

def escape_rows(ticks: int, period_ms: int) -> Rows:
    """Obstacles of 0.2-1.5 s, mostly 0.3-2.5 s apart (the count climbs to 3 and the long turn
    runs), one gap in four 5-12 s long (a clear run forgets the count)."""
    rng = random.Random(7)  # noqa: S311 - a reproducible scenario, not security
    rows: Rows = []
    t, raw, end = 0, 1, ticks * period_ms
    while t <= end:
        rows.append((t, {"Obstacle_detector": raw}))
        if raw == 0:
            t += rng.randrange(2, 16) * period_ms
        elif rng.random() < 0.25:
            t += rng.randrange(50, 120) * period_ms
        else:
            t += rng.randrange(3, 25) * period_ms
        raw = 1 - raw
    return rows


class EscapeSwitch(HandSwitch):
    """``machines/escape_avoider.yaml`` as one if/elif, the count in an attribute."""

    def __init__(self, raws: list[RawValue], seed: int) -> None:
        super().__init__("Start")
        self.raws = raws
        self.choice = random.Random(seed).choice  # noqa: S311 - SeededRandom's draws
        self.obstacles = 0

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
                self.obstacles += 1
            elif tis >= 5000 and self.obstacles > 0:
                target = "Move_forward"
                self.obstacles = 0
        elif state == "Obstacle":
            if tis >= 500:
                target = "Move_back"
        elif state == "Move_back":
            if tis >= 500:
                target = "Turn_left" if self.choice(TURN) == 1 else "Turn_right"
        elif not obstacle:  # Turn_left, Turn_right
            if self.obstacles < 3:
                if tis >= 500:
                    target = "Move_forward"
            elif tis >= 1400:
                target = "Move_forward"
                self.obstacles = 0
        if target is not None:
            self.state, self.time_in_state = target, 0
            self.transitions += 1

    def variables(self) -> tuple[int, ...]:
        return (self.obstacles,)


def escape_switch(machine: Machine, script: ScriptedInputs, ticks: int, seed: int) -> HandSwitch:
    """The escape avoider's switch reading ``script`` as a list."""
    return EscapeSwitch(per_tick(script, "Obstacle_detector", 1, ticks, machine.tick_ms), seed)


# --- traffic_light: a latched button, a lamp fault ----------------------------------------------

def traffic_rows(machine: Machine, ticks: int, period_ms: int) -> Rows:
    """Presses of 20-90 ms, 0.3-15 s apart (some within the first 5 s of green, some after);
    a lamp fault of 0.3-6 s every 3-25 s, so that it comes in every state; latched (S18)."""
    rng = random.Random(7)  # noqa: S311 - a reproducible scenario, not security
    end = ticks * period_ms
    changes: dict[int, dict[str, RawValue]] = {}
    t = 0
    while t <= end:
        t += rng.randrange(300, 15_000)
        changes.setdefault(t, {})["Button"] = 1
        changes.setdefault(t + rng.randrange(20, 90), {})["Button"] = 0
    t = 0
    while t <= end:
        t += rng.randrange(3_000, 25_000)
        changes.setdefault(t, {})["Lamp_fault"] = 1
        t += rng.randrange(300, 6_000)
        changes.setdefault(t, {})["Lamp_fault"] = 0
    return latch_rows(sorted(changes.items()), machine)


class TrafficSwitch(HandSwitch):
    """``machines/traffic_light.yaml`` as one if/elif, the button and the fault in lists; a
    press is the button's rising edge, ``rose(Button)`` (S30)."""

    def __init__(self, buttons: list[RawValue], faults: list[RawValue]) -> None:
        super().__init__("Green_min")
        self.buttons = buttons
        self.faults = faults
        self.held = False  # the button at the tick before (released before tick 1)

    def step(self) -> None:
        self.tick += 1
        self.time_in_state += 100
        down, fault = self.buttons[self.tick] == 1, self.faults[self.tick] == 1
        button, self.held = down and not self.held, down
        state, tis, target = self.state, self.time_in_state, None
        if state == "Fault":
            if not fault and tis >= 3000:
                target = "All_red"
        elif fault:
            target = "Fault"
        elif state == "Green_min":
            if button:
                target = "Yellow" if tis >= 5000 else "Green_asked"
            elif tis >= 5000:
                target = "Green"
        elif state == "Green_asked":
            if tis >= 5000:
                target = "Yellow"
        elif state == "Green":
            if button:
                target = "Yellow"
        elif state == "Yellow":
            if tis >= 2000:
                target = "All_red"
        elif state == "All_red":
            if tis >= 1000:
                target = "Walk"
        elif state == "Walk":
            if tis >= 5000:
                target = "Clear"
        elif tis >= 3000:  # Clear
            target = "Green_min"
        if target is not None:
            self.state, self.time_in_state = target, 0
            self.transitions += 1


def traffic_switch(machine: Machine, script: ScriptedInputs, ticks: int, seed: int) -> HandSwitch:
    """The traffic light's switch reading ``script`` as two lists."""
    period = machine.tick_ms
    return TrafficSwitch(per_tick(script, "Button", 0, ticks, period),
                         per_tick(script, "Lamp_fault", 0, ticks, period))


# --- the three, and the check that a run exercises its machine ----------------------------------

@dataclass(frozen=True)
class Shipped:
    """One shipped machine with its script and its hand switch."""

    name: str
    machine: Machine
    rows: Callable[[int], Rows]
    """The input script's rows for a run of that many ticks."""
    switch: Callable[[Machine, ScriptedInputs, int, int], HandSwitch]
    """The hand switch reading a script for that many ticks, its PRNG seeded by the last."""


def shipped_machines() -> list[Shipped]:
    """The sonar avoider, the escape avoider and the traffic light, loaded from their files."""
    machines = {name: load_machine(ROOT / "machines" / f"{name}.yaml")
                for name in ("sonar_avoider", "escape_avoider", "traffic_light")}
    sonar, escape, traffic = machines.values()
    return [
        Shipped("sonar_avoider", sonar, lambda ticks: sonar_rows(ticks, sonar.tick_ms),
                sonar_switch),
        Shipped("escape_avoider", escape, lambda ticks: escape_rows(ticks, escape.tick_ms),
                escape_switch),
        Shipped("traffic_light", traffic,
                lambda ticks: traffic_rows(traffic, ticks, traffic.tick_ms), traffic_switch),
    ]


class ExerciseError(Exception):
    """A run that leaves part of its machine unused, or a hand switch off the machine's path."""


def exercise(item: Shipped, rows: Rows, ticks: int, seed: int) -> str:
    """Run ``item`` on ``rows`` through ``Interpreter`` and its hand switch, untimed.

    Returns:
        A line saying what the run covered.

    Raises:
        ExerciseError: a state was never visited, or the hand switch left the interpreter's
            path (state, variables, transitions taken) at some tick.
    """
    machine = item.machine
    interpreter = Interpreter(machine, inputs=ScriptedInputs(rows), rng=SeededRandom(seed))
    switch = item.switch(machine, ScriptedInputs(rows), ticks, seed)
    visited, fired, count = {interpreter.state}, set(), 0
    for tick in range(1, ticks + 1):
        transition = interpreter.step()
        switch.step()
        if transition is not None:
            fired.add(transition.index)
            count += 1
        visited.add(interpreter.state)
        # The count catches a self-loop the state alone would not show.
        ours = (interpreter.state, tuple(interpreter.variables.values()), count)
        theirs = (switch.state, switch.variables(), switch.transitions)
        if ours != theirs:
            raise ExerciseError(f"{item.name}: the hand switch leaves the machine at tick {tick}: "
                               f"Interpreter {ours}, switch {theirs}; make the switch in "
                               "tests/benchmarks/shipped.py do what the machine file says")
    states = [state.name for state in machine.states]
    unvisited = [name for name in states if name not in visited]
    if unvisited:
        raise ExerciseError(f"{item.name}: {ticks} ticks of its script never visit "
                           f"{', '.join(unvisited)}: run more ticks, or make the script in "
                           "tests/benchmarks/shipped.py reach them")
    unfired = [f"{t.source}->{t.target} ({t.guard_text})" for t in machine.transitions
               if t.index not in fired]
    return (f"{item.name}: {len(rows)} script rows; visits {len(visited)}/{len(states)} states, "
            f"fires {len(fired)}/{len(machine.transitions)} transitions "
            f"({switch.transitions} in all)" + (f"; never {', '.join(unfired)}" if unfired else ""))
