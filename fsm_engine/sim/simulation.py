"""One simulation run: the interpreter, the world and the robot's providers, tick by tick.

Order within tick k >= 1 (time k x tick):

1. the world integrates from (k-1) x tick to k x tick at the wheel speeds set at tick k-1
   (latched sensors look after every sub-step, docs/semantics.md S35);
2. the sensors are read at the pose at k x tick and handed to the interpreter, which steps
   (``docs/semantics.md``) and takes at most one transition;
3. the new state's outputs set the wheel speeds for the next period.

At tick 0 the initial state's outputs set the wheels; nothing is read. Deterministic: the only
randomness is the RNG handed in. Imports the interpreter and the sim modules; never the cli.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..interpreter import Interpreter, Snapshot
from ..model import Machine
from ..providers.base import RandomLike
from .binding import Robot, check_binding
from .robot_io import SimMotors, SimSensors
from .world import Arena, World

__all__ = ["Run", "Sample", "simulate"]


@dataclass(frozen=True, slots=True)
class Sample:
    """The robot at tick ``tick``, and what happened in the period that ended there.

    Attributes:
        state: the machine's state after this tick's transition (it drives the next period).
        distance: metres travelled in the period before this tick.
        contact: where the robot touched something in that period, or ``None``.
        seen: whether a sensor saw an obstacle at this tick's reading.
    """

    tick: int
    time_ms: int
    x: float
    y: float
    heading: float
    state: str
    distance: float
    contact: tuple[float, float] | None
    seen: bool


@dataclass(frozen=True, slots=True)
class Run:
    """A finished simulation: what ran where, and one :class:`Sample` per tick (0..n)."""

    machine: Machine
    arena: Arena
    robot: Robot
    seed_label: str
    samples: tuple[Sample, ...]

    @property
    def seconds(self) -> float:
        """Simulated time of the last tick."""
        return self.samples[-1].time_ms / 1000


MAX_SIMULATED_SECONDS = 3600
"""Longest simulation (``--seconds``, E502): an hour of simulated time takes about a minute of
CPU in the cluttered arena and keeps one sample per tick for the picture."""


def simulate(machine: Machine, arena: Arena, robot: Robot, *, seconds: float,
             rng: RandomLike = None, seed_label: str = "",
             on_tick: Callable[[Snapshot | None, int, int], None] | None = None,
             snapshots: bool = False) -> Run:
    """Run ``machine`` on ``robot`` in ``arena`` for ``seconds`` of simulated time.

    Args:
        rng: the machine's random sources (see :class:`~fsm_engine.Interpreter`).
        seed_label: how the RNG was chosen, for titles (``"seed 1"``).
        on_tick: called after every tick with ``(snapshot, tick, last_tick)``; the snapshot is
            ``None`` unless ``snapshots`` is true (building one costs time).

    Raises:
        ValueError: ``seconds`` is not from 0 to :data:`MAX_SIMULATED_SECONDS`.
        ScriptError: ``robot`` does not fit ``machine``.
        ProviderError: a provider failed (see ``docs/semantics.md`` S12).
    """
    if not 0 <= seconds <= MAX_SIMULATED_SECONDS:
        raise ValueError(f"seconds must be from 0 to {MAX_SIMULATED_SECONDS}, not {seconds}")
    check_binding(robot, machine)
    world = World(arena, robot.body)
    sensors, motors = SimSensors(world, robot, machine), SimMotors(world, robot)
    observe = sensors.observe if sensors.latching else None
    interpreter = Interpreter(machine, rng=rng)
    period_ms = machine.tick_ms
    period_s = period_ms / 1000
    last = round(seconds * 1000) // period_ms
    motors.write(interpreter.outputs)
    pose = world.pose
    samples = [Sample(0, 0, pose.x, pose.y, pose.heading, interpreter.state, 0.0, None, False)]
    if on_tick is not None:
        on_tick(interpreter.snapshot if snapshots else None, 0, last)
    for tick in range(1, last + 1):
        if interpreter.finished:
            break  # S16: a final state ends the run; the summary covers the ticks run
        moved = world.advance(period_s, observe)
        interpreter.step_with(sensors.read(tick * period_ms))
        motors.write(interpreter.outputs)
        pose = world.pose
        samples.append(Sample(tick, tick * period_ms, pose.x, pose.y, pose.heading,
                              interpreter.state, moved.distance, moved.contact, sensors.seen))
        if on_tick is not None:
            on_tick(interpreter.snapshot if snapshots else None, tick, last)
    return Run(machine, arena, robot, seed_label, tuple(samples))
