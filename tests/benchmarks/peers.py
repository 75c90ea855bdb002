"""The obstacle-avoider in other Python FSM libraries, for bench_tick.py; each is optional.

Each peer is written the way its documentation suggests: one ``tick`` event per period, guards
as conditions, time in state reset on entry, the turn direction drawn lazily once per tick.
"""

from __future__ import annotations

import importlib.util
import time
from collections.abc import Callable
from typing import Any

from fsm_engine.model import Machine
from fsm_engine.providers import ScriptedInputs, SeededRandom

Runner = Callable[[Machine, int], tuple[float, float, str, int]]
"""CPU ns per tick, wall ns per tick, the final state, transitions taken."""
Scenario = Callable[[int], ScriptedInputs]

PEERS = {"transitions": "transitions", "python-statemachine": "statemachine", "sismic": "sismic"}

STATES = ["Start", "Move_forward", "Move_back", "Obstacle", "Turn_left", "Turn_right"]


def missing() -> list[str]:
    """Peer libraries that are not installed."""
    return [name for name, module in PEERS.items() if importlib.util.find_spec(module) is None]


class _World:
    """Inputs, draws and time in state, shared by the peers' guard callbacks."""

    def __init__(self, machine: Machine, inputs: ScriptedInputs, seed: int) -> None:
        self.inputs = inputs
        self.rng = SeededRandom(seed)
        self.source = machine.random_source("Rnd_num_generator")
        self.tick = 0
        self.time_in_state = 0
        self.obstacle = False
        self.drawn: object = None
        self.transitions = 0

    def advance(self) -> None:
        self.tick += 1
        self.time_in_state += 100
        self.obstacle = self.inputs.read(self.tick * 100).get("Obstacle_detector", 1) == 0
        self.drawn = None

    def rnd(self) -> object:
        if self.drawn is None:
            self.drawn = self.rng.draw(self.source)
        return self.drawn

    def entered(self) -> None:
        self.time_in_state = 0
        self.transitions += 1


class _Conditions:
    """The guards of the spec's rules, as the peers' condition callbacks."""

    world: _World

    def t3s(self) -> bool:
        return self.world.time_in_state >= 3000

    def t05(self) -> bool:
        return self.world.time_in_state >= 500

    def obstacle(self) -> bool:
        return self.world.obstacle

    def clear(self) -> bool:
        return not self.world.obstacle

    def rnd1(self) -> bool:
        return self.world.rnd() == 1

    def rnd0(self) -> bool:
        return self.world.rnd() == 0


def _measure(step: Callable[[], object], ticks: int) -> tuple[float, float]:
    cpu, start = time.thread_time_ns(), time.perf_counter_ns()
    for _ in range(ticks):
        step()
    return (time.thread_time_ns() - cpu) / ticks, (time.perf_counter_ns() - start) / ticks


def _transitions_runner(scenario: Scenario, seed: int) -> Runner:
    from transitions import Machine as TMachine

    def run(machine: Machine, ticks: int) -> tuple[float, str, int]:
        world = _World(machine, scenario(ticks), seed)

        class Model(_Conditions):
            def entered(self) -> None:
                world.entered()

        model = Model()
        model.world = world
        rules: list[dict[str, Any]] = [
            {"source": "Start", "dest": "Move_forward", "conditions": "t3s"},
            {"source": "Move_forward", "dest": "Obstacle", "conditions": "obstacle"},
            {"source": "Obstacle", "dest": "Move_back", "conditions": "t05"},
            {"source": "Move_back", "dest": "Turn_left", "conditions": ["t05", "rnd1"]},
            {"source": "Move_back", "dest": "Turn_right", "conditions": ["t05", "rnd0"]},
            {"source": "Turn_left", "dest": "Move_forward", "conditions": ["t05", "clear"]},
            {"source": "Turn_right", "dest": "Move_forward", "conditions": ["t05", "clear"]},
        ]
        TMachine(
            model=model,
            states=STATES,
            initial="Start",
            auto_transitions=False,
            transitions=[{"trigger": "tick", **rule} for rule in rules],
            after_state_change="entered",
        )

        def step() -> None:
            world.advance()
            model.tick()  # type: ignore[attr-defined]

        return (*_measure(step, ticks), model.state, world.transitions)  # type: ignore[attr-defined]

    return run


def _statemachine_runner(scenario: Scenario, seed: int) -> Runner:
    from statemachine import State, StateMachine

    def run(machine: Machine, ticks: int) -> tuple[float, str, int]:
        world = _World(machine, scenario(ticks), seed)

        class Robot(_Conditions, StateMachine):  # type: ignore[misc]
            allow_event_without_transition = True
            Start = State(initial=True)
            Move_forward = State()
            Move_back = State()
            Obstacle = State()
            Turn_left = State()
            Turn_right = State()
            tick = (
                Start.to(Move_forward, cond="t3s")
                | Move_forward.to(Obstacle, cond="obstacle")
                | Obstacle.to(Move_back, cond="t05")
                | Move_back.to(Turn_left, cond=["t05", "rnd1"])
                | Move_back.to(Turn_right, cond=["t05", "rnd0"])
                | Turn_left.to(Move_forward, cond=["t05", "clear"])
                | Turn_right.to(Move_forward, cond=["t05", "clear"])
            )

            def after_transition(self) -> None:
                world.entered()

        robot = Robot()
        robot.world = world

        def step() -> None:
            world.advance()
            robot.tick()

        return (*_measure(step, ticks), robot.current_state.id, world.transitions)

    return run


_SISMIC_CHART = """
statechart:
  name: obstacle_avoider
  root state:
    name: root
    initial: Start
    states:
      - name: Start
        transitions: [{target: Move_forward, event: tick, guard: after(3000)}]
      - name: Move_forward
        transitions: [{target: Obstacle, event: tick, guard: obstacle()}]
      - name: Obstacle
        transitions: [{target: Move_back, event: tick, guard: after(500)}]
      - name: Move_back
        transitions:
          - {target: Turn_left, event: tick, guard: after(500) and rnd() == 1, priority: 2}
          - {target: Turn_right, event: tick, guard: after(500) and rnd() == 0, priority: 1}
      - name: Turn_left
        transitions: [{target: Move_forward, event: tick, guard: after(500) and not obstacle()}]
      - name: Turn_right
        transitions: [{target: Move_forward, event: tick, guard: after(500) and not obstacle()}]
"""


def _sismic_runner(scenario: Scenario, seed: int) -> Runner:
    from sismic.clock import SimulatedClock
    from sismic.interpreter import Interpreter as SismicInterpreter
    from sismic.io import import_from_yaml

    chart = import_from_yaml(_SISMIC_CHART)

    def run(machine: Machine, ticks: int) -> tuple[float, str, int]:
        world = _World(machine, scenario(ticks), seed)
        clock = SimulatedClock()
        interpreter = SismicInterpreter(
            chart,
            clock=clock,
            initial_context={"obstacle": lambda: world.obstacle, "rnd": world.rnd},
        )
        interpreter.execute_once()
        transitions = 0

        def step() -> None:
            nonlocal transitions
            world.advance()
            clock.time = world.tick * 100  # integer milliseconds: no float drift in after()
            macro = interpreter.queue("tick").execute_once()
            if macro is not None and macro.transitions:
                transitions += 1

        cpu, wall = _measure(step, ticks)
        leaf = next(s for s in interpreter.configuration if s != "root")
        return cpu, wall, leaf, transitions

    return run


def available(scenario: Scenario, seed: int) -> dict[str, Runner]:
    """Runners for the installed peers."""
    makers = {
        "transitions": _transitions_runner,
        "python-statemachine": _statemachine_runner,
        "sismic": _sismic_runner,
    }
    return {name: maker(scenario, seed) for name, maker in makers.items() if name not in missing()}
