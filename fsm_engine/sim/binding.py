"""Robot files: the simulated robot's size and how a machine's signals connect to it.

A robot file (``schemas/robot.schema.json``) declares which output drives which wheel and the
wheel speed of each output value, and which inputs its sensors drive: an obstacle cone or a
line sensor with the raw values it reports, or a range sensor feeding a number input.
:func:`check_binding` holds the file against a machine, so a machine of the same
shape with other signal names is simulated with its own robot file, and the machine file itself
never changes. Touches files; never imports the interpreter or the cli.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from ..codes import E604, E605, E606, E607, E608, E613, E617
from ..documents import YamlDocument, shipped_names
from ..errors import Diagnostic, Location, ScriptError, did_you_mean, listed
from ..model import Input, Machine, RawValue
from ..units import distance_problem
from ._files import read_checked, read_shipped, read_user_file
from .sensor import Cone
from .world import MAX_SUBSTEPS, Body, substeps

__all__ = ["AnySensor", "LineBinding", "RangeBinding", "Robot", "SensorBinding", "WheelBinding",
           "check_binding", "load_robot", "load_robot_text", "robot_for"]


@dataclass(frozen=True, slots=True)
class WheelBinding:
    """One wheel: the output that drives it and its speed (m/s) for each output value."""

    output: str
    speeds: Mapping[str, float]
    location: Location | None = field(default=None, compare=False)


@dataclass(frozen=True, slots=True)
class SensorBinding:
    """An input driven by a ray-cone detector, and the raw values it reports."""

    input: str
    cone: Cone
    obstacle: RawValue
    clear: RawValue
    location: Location | None = field(default=None, compare=False)


@dataclass(frozen=True, slots=True)
class RangeBinding:
    """A number input driven by a range sensor: the distance from the robot's front edge to
    the nearest surface its rays meet, capped at ``cone.range`` (its ``max``), in metres
    before the input's unit is applied.

    Attributes:
        near: metres under which the summary counts an obstacle as seen; ``None``: never.
    """

    input: str
    cone: Cone
    near: float | None = None
    location: Location | None = field(default=None, compare=False)


@dataclass(frozen=True, slots=True)
class LineBinding:
    """An input driven by a floor sensor at ``(forward, left)`` metres from the robot's centre,
    in the robot's frame: ``on_line`` over a line of the arena, ``off_line`` elsewhere."""

    input: str
    forward: float
    left: float
    on_line: RawValue
    off_line: RawValue
    location: Location | None = field(default=None, compare=False)


AnySensor = SensorBinding | RangeBinding | LineBinding
"""A sensor of a robot file, by its ``type``: obstacle_cone, range or line."""


@dataclass(frozen=True, slots=True)
class Robot:
    """A simulated differential-drive robot and its binding to a machine's signals."""

    body: Body
    left: WheelBinding
    right: WheelBinding
    sensors: tuple[AnySensor, ...]
    description: str = ""
    source: str = "<robot>"
    body_location: Location | None = field(default=None, compare=False)


def load_robot(path: str | os.PathLike[str]) -> Robot:
    """Load a robot file.

    Raises:
        ScriptError: it cannot be read or is not a valid robot file.
    """
    return _build(read_user_file(path, "robot"))


def load_robot_text(text: str, source: str = "<string>") -> Robot:
    """Load a robot from YAML text; ``source`` names it in diagnostics."""
    return _build(read_checked(text.encode("utf-8"), source, "robot"))


def robot_for(machine: Machine) -> Robot:
    """The shipped robot file named after ``machine`` (``robots/<name>.yaml``).

    Raises:
        ScriptError: fsm-engine ships no robot for this machine.
    """
    if machine.name not in shipped_names("robots"):
        raise ScriptError([Diagnostic(
            E604, f"no simulated robot is shipped for machine {machine.name!r}",
            Location(machine.source),
            hint="write a robot file that binds its outputs to wheels and its inputs to "
            "sensors, and pass it with --robot (see docs/simulation.md)")])
    return _build(read_shipped(f"robots/{machine.name}.yaml", f"robot {machine.name}", "robot"))


def _wheel(doc: YamlDocument, side: str) -> WheelBinding:
    entry = doc.data["wheels"][side]
    speeds = {name: float(v) for name, v in entry["speeds"].items()}
    return WheelBinding(entry["output"], MappingProxyType(speeds),
                        doc.value_location(("wheels", side)))


def _sensor(doc: YamlDocument, name: str, entry: Mapping[str, Any]) -> AnySensor:
    where = doc.key_location(("sensors", name))
    if entry["type"] == "range":
        near = entry.get("near")
        return RangeBinding(name, Cone(float(entry["max"]),
                                       math.radians(float(entry.get("cone", 0))),
                                       entry.get("rays", 1)),
                            None if near is None else float(near), where)
    if entry["type"] == "line":
        return LineBinding(name, float(entry["forward"]), float(entry.get("left", 0)),
                           entry["on_line"], entry["off_line"], where)
    return SensorBinding(
        name, Cone(float(entry["range"]), math.radians(float(entry["cone"])), entry["rays"]),
        entry["obstacle"], entry["clear"], where)


def _build(doc: YamlDocument) -> Robot:
    data = doc.data
    body = data["body"]
    sensors = tuple(_sensor(doc, name, entry) for name, entry in data["sensors"].items())
    return Robot(Body(float(body["radius"]), float(body["wheel_base"])),
                 _wheel(doc, "left"), _wheel(doc, "right"), sensors,
                 data.get("description", ""), doc.source, doc.value_location(("body", "radius")))


def _where(location: Location | None, source: str) -> Location:
    return location if location is not None else Location(source)


def _unknown(code: str, machine: Machine, kind: str, name: str, names: list[str],
             where: Location) -> Diagnostic:
    """A robot file binds ``name``, which is no ``kind`` (input, output) of ``machine``."""
    return Diagnostic(code, f"machine {machine.name!r} has no {kind} {name!r}", where,
                      hint=did_you_mean(name, names) or f"{kind}s: {', '.join(names) or 'none'}")


def _wheel_problems(robot: Robot, wheel: WheelBinding, machine: Machine) -> list[Diagnostic]:
    where = _where(wheel.location, robot.source)
    names = [o.name for o in machine.outputs]
    if wheel.output not in names:
        return [_unknown(E605, machine, "output", wheel.output, names, where)]
    values = machine.output(wheel.output).values
    missing = [v for v in values if v not in wheel.speeds]
    extra = [v for v in wheel.speeds if v not in values]
    found = []
    if missing:
        found.append(Diagnostic(E606, f"no speed for {wheel.output} = {', '.join(missing)}",
                                where, hint="give every output value a speed in m/s"))
    if extra:
        found.append(Diagnostic(E606, f"{wheel.output} has no value {', '.join(extra)}", where,
                                hint=f"values: {', '.join(values)}"))
    return found


def _raw_problems(sensor: SensorBinding | LineBinding, item: Input,
                  where: Location) -> list[Diagnostic]:
    keys = ("obstacle", "clear") if isinstance(sensor, SensorBinding) else ("on_line",
                                                                            "off_line")
    domain = item.raw_values
    found = []
    for key in keys:
        raw = getattr(sensor, key)
        if not any(raw == r and type(raw) is type(r) for r in domain):
            found.append(Diagnostic(
                E608, f"{key}: {raw!r} is not a raw value of {sensor.input}", where,
                hint=f"raw values: {listed(repr(r) for r in domain)}"))
    return found


def _sensor_problems(robot: Robot, sensor: AnySensor, machine: Machine) -> list[Diagnostic]:
    where = _where(sensor.location, robot.source)
    names = [i.name for i in machine.inputs]
    if sensor.input not in names:
        return [_unknown(E607, machine, "input", sensor.input, names, where)]
    item = machine.input(sensor.input)
    if isinstance(sensor, RangeBinding):
        problem = distance_problem(item, sensor.cone.range)
        if problem is None:
            return []
        code, message, hint = problem
        return [Diagnostic(code, message, where, hint=hint)]
    if item.range is not None:
        kind = "an obstacle_cone" if isinstance(sensor, SensorBinding) else "a line"
        return [Diagnostic(E617, f"input {sensor.input!r} is a number input; {kind} sensor "
                           "reports one of two raw values", where,
                           hint="feed a number input with a sensor of type: range (a distance)")]
    return _raw_problems(sensor, item, where)


def _substep_problems(robot: Robot, machine: Machine) -> list[Diagnostic]:
    fastest = max(abs(v) for wheel in (robot.left, robot.right) for v in wheel.speeds.values())
    steps = substeps(fastest * machine.tick_ms / 1000, robot.body.radius)
    if steps <= MAX_SUBSTEPS:
        return []
    return [Diagnostic(
        E613, f"radius {robot.body.radius:g} m is too small for this robot's speed: "
        f"{fastest:g} m/s for a {machine.tick_ms} ms tick needs {steps} sub-steps per tick, "
        f"more than {MAX_SUBSTEPS}", _where(robot.body_location, robot.source),
        hint="a sub-step moves at most a quarter of the radius; make the robot larger or "
        "slower, or the tick shorter (see docs/limits.md)")]


def check_binding(robot: Robot, machine: Machine) -> None:
    """Check that ``robot`` fits ``machine``: every bound signal exists with every value, and
    one tick's travel needs at most :data:`~fsm_engine.sim.world.MAX_SUBSTEPS` sub-steps.

    Raises:
        ScriptError: listing every mismatch, at its place in the robot file.
    """
    found = _wheel_problems(robot, robot.left, machine)
    found += _wheel_problems(robot, robot.right, machine)
    for sensor in robot.sensors:
        found += _sensor_problems(robot, sensor, machine)
    if not found:  # speeds are only known once every output value has one
        found += _substep_problems(robot, machine)
    if found:
        raise ScriptError(found)
