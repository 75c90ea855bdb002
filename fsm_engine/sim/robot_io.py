"""The simulated robot's sensors and motors, behind the provider Protocols a real robot uses.

:class:`SimSensors` is an :class:`~fsm_engine.providers.base.InputProvider` and
:class:`SimMotors` an :class:`~fsm_engine.providers.base.OutputProvider`; the interpreter cannot
tell them from hardware. Imports the world, the sensor geometry and the binding; never the
interpreter or the cli.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from ..model import RawValue
from .binding import Robot
from .sensor import nearest_hit
from .world import World

__all__ = ["SimMotors", "SimSensors"]


class SimSensors:
    """Reads every bound sensor from the robot's current pose in ``world``.

    The world must already be at the time asked for: the simulation advances it first.
    """

    returns_immutable_rows = True

    def __init__(self, world: World, robot: Robot) -> None:
        self.world = world
        self.robot = robot
        self.seen = False
        """Whether any sensor saw an obstacle at the last reading."""
        self._rows: dict[tuple[RawValue, ...], Mapping[str, RawValue]] = {}

    def read(self, time_ms: int) -> Mapping[str, RawValue]:
        """Raw values for the current pose (``time_ms`` is the world's time)."""
        world, radius = self.world, self.robot.body.radius
        raws: list[RawValue] = []
        seen = False
        for sensor in self.robot.sensors:
            hit = nearest_hit(world.arena, world.pose, radius, sensor.cone) is not None
            seen |= hit
            raws.append(sensor.obstacle if hit else sensor.clear)
        self.seen = seen
        key = tuple(raws)
        row = self._rows.get(key)
        if row is None:
            # One object per distinct reading, so the interpreter decodes each reading once.
            names = (s.input for s in self.robot.sensors)
            row = self._rows[key] = MappingProxyType(dict(zip(names, raws, strict=True)))
        return row


class SimMotors:
    """Sets the wheel speeds of ``world`` from the machine's outputs, as the binding says."""

    def __init__(self, world: World, robot: Robot) -> None:
        self.world = world
        self.robot = robot

    def write(self, outputs: Mapping[str, str]) -> None:
        """Look up each wheel's speed for its output's value and apply both."""
        left, right = self.robot.left, self.robot.right
        self.world.set_wheels(left.speeds[outputs[left.output]],
                              right.speeds[outputs[right.output]])
