"""The simulated robot's sensors and motors, behind the provider Protocols a real robot uses.

:class:`SimSensors` is an :class:`~fsm_engine.providers.base.InputProvider` and
:class:`SimMotors` an :class:`~fsm_engine.providers.base.OutputProvider`; the interpreter cannot
tell them from hardware. Imports the world, the sensor geometry and the binding; never the
interpreter or the cli.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from ..model import Machine, RawValue
from ..units import distance_top, scale_to_range
from .binding import AnySensor, LineBinding, RangeBinding, Robot
from .sensor import nearest_hit, on_line
from .world import World

__all__ = ["SimMotors", "SimSensors"]


class SimSensors:
    """Reads every bound sensor from the robot's current pose in ``world``.

    The world must already be at the time asked for: the simulation advances it first, and
    calls :meth:`observe` after each of its sub-steps so that a latched input sees a true
    reading at any sub-step since the previous tick (docs/semantics.md S35). A range sensor
    reads in its input's unit (S36).

    Args:
        machine: the machine ``robot`` is bound to (:func:`check_binding` passed): it says
            which inputs are latched and each number input's unit. Without it nothing latches
            and a range sensor reads metres.
    """

    returns_immutable_rows = True

    def __init__(self, world: World, robot: Robot, machine: Machine | None = None) -> None:
        self.world = world
        self.robot = robot
        self.seen = False
        """Whether any sensor saw an obstacle at the last reading."""
        self._rows: dict[tuple[RawValue, ...], Mapping[str, RawValue]] = {}
        inputs = {item.name: item for item in machine.inputs} if machine is not None else {}
        # Per latched sensor: its index and its raw value that reads true.
        self._latched = tuple(
            (index, next(raw for raw, value in inputs[sensor.input].encoding if value is True))
            for index, sensor in enumerate(robot.sensors)
            if sensor.input in inputs and inputs[sensor.input].latched)
        self._caught: list[bool] = [False] * len(robot.sensors)
        # Per range sensor, its max in the input's unit: a reading of max metres reads this.
        self._tops = {sensor.input: (distance_top(inputs[sensor.input], sensor.cone.range)
                                     if sensor.input in inputs else sensor.cone.range)
                      for sensor in robot.sensors if isinstance(sensor, RangeBinding)}
        # Distances are floats: every reading would be a row of its own, so none is kept.
        self._keep_rows = not self._tops

    @property
    def latching(self) -> bool:
        """Whether any sensor is latched, so :meth:`observe` has work to do."""
        return bool(self._latched)

    def _raw(self, sensor: AnySensor) -> tuple[RawValue, bool]:
        """The sensor's raw value at the current pose, and whether it sees an obstacle."""
        world = self.world
        if isinstance(sensor, LineBinding):
            over = on_line(world.arena, world.pose, sensor.forward, sensor.left)
            return (sensor.on_line if over else sensor.off_line), False
        hit = nearest_hit(world.arena, world.pose, self.robot.body.radius, sensor.cone)
        if isinstance(sensor, RangeBinding):
            most = sensor.cone.range
            metres = most if hit is None else min(hit, most)
            seen = sensor.near is not None and metres < sensor.near
            return scale_to_range(metres / most, 0, self._tops[sensor.input]), seen
        return (sensor.obstacle if hit is not None else sensor.clear), hit is not None

    def observe(self) -> None:
        """Look with each latched sensor at the current pose (a sub-step of the world)."""
        sensors, caught = self.robot.sensors, self._caught
        for index, true_raw in self._latched:
            if not caught[index]:
                caught[index] = self._raw(sensors[index])[0] == true_raw

    def read(self, time_ms: int) -> Mapping[str, RawValue]:
        """Raw values for the current pose (``time_ms`` is the world's time); a latched input
        reads true if it did at any sub-step since the last read."""
        raws: list[RawValue] = []
        seen = False
        for sensor in self.robot.sensors:
            raw, hit = self._raw(sensor)
            seen |= hit
            raws.append(raw)
        for index, true_raw in self._latched:
            if self._caught[index]:
                raws[index] = true_raw
                self._caught[index] = False
        self.seen = seen
        names = (s.input for s in self.robot.sensors)
        if not self._keep_rows:
            return MappingProxyType(dict(zip(names, raws, strict=True)))
        key = tuple(raws)
        row = self._rows.get(key)
        if row is None:
            # One object per distinct reading, so the interpreter decodes each reading once.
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
