"""The simulated world: arena geometry, differential-drive kinematics and collision resolution.

Pure and deterministic: plain floats, no randomness, no I/O, no clock. Units are metres,
seconds and radians; x points right, y up, heading 0 along +x and counter-clockwise positive.
The robot is a disc. Imports nothing from fsm_engine.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from itertools import pairwise

__all__ = [
    "CONTACT_EPSILON",
    "MAX_SUBSTEPS",
    "Advance",
    "Arena",
    "Body",
    "Box",
    "Circle",
    "Line",
    "Obstacle",
    "Pose",
    "World",
    "clearance",
    "gap",
    "substeps",
]

CONTACT_EPSILON = 1e-6
"""A robot this close to a surface (metres) touches it: resting against a wall is contact."""

_RESOLVE_PASSES = 4


@dataclass(frozen=True, slots=True)
class Box:
    """An axis-aligned rectangular obstacle, by its centre and size."""

    x: float
    y: float
    width: float
    height: float
    bounds: tuple[float, float, float, float] = field(init=False, repr=False, compare=False)
    """``(xmin, ymin, xmax, ymax)``, worked out once: every sub-step and sensor ray reads it."""

    def __post_init__(self) -> None:
        hw, hh = self.width / 2, self.height / 2
        object.__setattr__(self, "bounds", (self.x - hw, self.y - hh, self.x + hw, self.y + hh))


@dataclass(frozen=True, slots=True)
class Circle:
    """A round obstacle (a post, a bin), by its centre and radius."""

    x: float
    y: float
    radius: float


Obstacle = Box | Circle


@dataclass(frozen=True, slots=True)
class Pose:
    """Where the robot is: centre ``(x, y)`` and ``heading`` in radians."""

    x: float
    y: float
    heading: float


@dataclass(frozen=True, slots=True)
class Line:
    """A line drawn on the floor (tape for a line follower): a polyline ``width`` wide.

    It is no obstacle: the robot drives over it; only a ``line`` sensor sees it.
    """

    points: tuple[tuple[float, float], ...]
    width: float

    def covers(self, x: float, y: float) -> bool:
        """Whether the point ``(x, y)`` is on the line (within half its width of it)."""
        half = self.width / 2
        return any(_segment_distance(x, y, a, b) <= half
                   for a, b in pairwise(self.points))


def _segment_distance(x: float, y: float, a: tuple[float, float],
                      b: tuple[float, float]) -> float:
    (ax, ay), (bx, by) = a, b
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else min(1.0, max(0.0, ((x - ax) * dx + (y - ay) * dy) / length2))
    return math.hypot(x - (ax + t * dx), y - (ay + t * dy))


@dataclass(frozen=True, slots=True)
class Arena:
    """A rectangle ``width`` x ``height`` walled on all sides, with obstacles and a start pose,
    and lines drawn on the floor."""

    name: str
    width: float
    height: float
    obstacles: tuple[Obstacle, ...]
    start: Pose
    description: str = ""
    source: str = "<arena>"
    lines: tuple[Line, ...] = ()


@dataclass(frozen=True, slots=True)
class Body:
    """The robot's size: disc ``radius`` and ``wheel_base`` (distance between the wheels)."""

    radius: float
    wheel_base: float


@dataclass(frozen=True, slots=True)
class Advance:
    """What happened while the world advanced one period.

    Attributes:
        distance: path length actually travelled (pushing into a wall travels nothing).
        contact: where the robot touched a wall or obstacle, or ``None`` if it did not.
    """

    distance: float
    contact: tuple[float, float] | None


def _push_out_of_box(x: float, y: float, r: float, box: Box) -> tuple[float, float, bool]:
    xmin, ymin, xmax, ymax = box.bounds
    qx, qy = min(max(x, xmin), xmax), min(max(y, ymin), ymax)
    dx, dy = x - qx, y - qy
    dist = math.hypot(dx, dy)
    if dist >= r + CONTACT_EPSILON:
        return x, y, False
    if dist >= r:
        return x, y, True
    if dist > 1e-12:
        return qx + dx / dist * r, qy + dy / dist * r, True
    # The centre is inside the box (only from a start pose there): leave by the nearest side.
    exits = [(x - xmin, xmin - r, y), (xmax - x, xmax + r, y), (y - ymin, x, ymin - r),
             (ymax - y, x, ymax + r)]
    _, ex, ey = min(exits)
    return ex, ey, True


def _push_out_of_circle(x: float, y: float, r: float, post: Circle) -> tuple[float, float, bool]:
    dx, dy = x - post.x, y - post.y
    dist = math.hypot(dx, dy)
    reach = r + post.radius
    if dist >= reach + CONTACT_EPSILON:
        return x, y, False
    if dist >= reach:
        return x, y, True
    if dist <= 1e-12:
        dx, dy, dist = 1.0, 0.0, 1.0
    return post.x + dx / dist * reach, post.y + dy / dist * reach, True


def _push_inside_walls(x: float, y: float, r: float, arena: Arena) -> tuple[float, float, bool]:
    cx = min(max(x, r), arena.width - r)
    cy = min(max(y, r), arena.height - r)
    touching = (cx - r <= CONTACT_EPSILON or arena.width - r - cx <= CONTACT_EPSILON
                or cy - r <= CONTACT_EPSILON or arena.height - r - cy <= CONTACT_EPSILON)
    return cx, cy, touching


def gap(item: Obstacle, x: float, y: float) -> float:
    """Distance from the point ``(x, y)`` to ``item``; negative inside it, as deep as it is."""
    if isinstance(item, Box):
        xmin, ymin, xmax, ymax = item.bounds
        qx, qy = min(max(x, xmin), xmax), min(max(y, ymin), ymax)
        if qx == x and qy == y:  # inside: as deep as the nearest side is far
            return -min(x - xmin, xmax - x, y - ymin, ymax - y)
        return math.hypot(x - qx, y - qy)
    return math.hypot(x - item.x, y - item.y) - item.radius


def clearance(arena: Arena, radius: float, x: float, y: float) -> float:
    """Smallest gap between a disc at ``(x, y)`` and any wall or obstacle; negative inside one."""
    gaps = [x - radius, arena.width - radius - x, y - radius, arena.height - radius - y]
    gaps += (gap(item, x, y) - radius for item in arena.obstacles)
    return min(gaps)


def resolve(arena: Arena, radius: float, x: float, y: float) -> tuple[float, float, bool]:
    """Move a disc at ``(x, y)`` out of every wall and obstacle; also say if it touches one."""
    touched = False
    for _ in range(_RESOLVE_PASSES):
        moved = False
        for item in arena.obstacles:
            if isinstance(item, Box):
                nx, ny, hit = _push_out_of_box(x, y, radius, item)
            else:
                nx, ny, hit = _push_out_of_circle(x, y, radius, item)
            touched |= hit
            moved |= (nx, ny) != (x, y)
            x, y = nx, ny
        x, y, hit = _push_inside_walls(x, y, radius, arena)
        touched |= hit
        if not moved:
            break
    return x, y, touched


MAX_SUBSTEPS = 10_000
"""Most sub-steps one tick's travel may need (E612): each sub-step moves at most a quarter of
the robot's radius, so a tiny robot or a long tick would otherwise never finish a tick."""


def substeps(travel: float, radius: float) -> int:
    """Sub-steps for a straight move of ``travel`` metres by a robot of ``radius``: each moves
    at most a quarter of the radius, so the robot cannot tunnel through a thin obstacle."""
    quarter = radius / 4
    if travel <= quarter:
        return 1
    return math.ceil(travel / quarter) if math.isfinite(travel / quarter) else sys.maxsize


class World:
    """The one mutable thing of a simulation: the robot's pose and its wheel speeds.

    Args:
        arena: walls and obstacles.
        body: the robot's size.
        pose: where it starts; moved out of any obstacle it overlaps.
    """

    def __init__(self, arena: Arena, body: Body, pose: Pose | None = None) -> None:
        self.arena = arena
        self.body = body
        start = pose or arena.start
        x, y, _ = resolve(arena, body.radius, start.x, start.y)
        self.pose = Pose(x, y, start.heading)
        self.left = 0.0
        self.right = 0.0

    def set_wheels(self, left: float, right: float) -> None:
        """Set the wheels' ground speeds in metres per second (negative drives backwards)."""
        self.left, self.right = left, right

    def advance(self, seconds: float,
                on_substep: Callable[[], None] | None = None) -> Advance:
        """Drive for ``seconds`` at the current wheel speeds, resolving every contact.

        Sub-steps keep each straight move under a quarter of the robot's radius, so the robot
        cannot tunnel through a thin obstacle. ``on_substep`` is called after each one, at its
        pose (latched sensors look there, docs/semantics.md S35).
        """
        linear = (self.left + self.right) / 2
        angular = (self.right - self.left) / self.body.wheel_base
        steps = substeps(abs(linear) * seconds, self.body.radius)
        if steps > MAX_SUBSTEPS:  # check_binding refuses such a robot; this guards the API
            raise ValueError(f"{steps} sub-steps in one advance: more than {MAX_SUBSTEPS}")
        dt = seconds / steps
        distance, contact = 0.0, None
        for _ in range(steps):
            moved, touched = self._substep(linear, angular, dt)
            if on_substep is not None:
                on_substep()
            distance += moved
            if touched and contact is None:
                contact = (self.pose.x, self.pose.y)
        return Advance(distance, contact)

    def _substep(self, linear: float, angular: float, dt: float) -> tuple[float, bool]:
        x, y, heading = self.pose.x, self.pose.y, self.pose.heading
        turned = heading + angular * dt
        if abs(angular) < 1e-12:
            nx, ny = x + linear * dt * math.cos(heading), y + linear * dt * math.sin(heading)
        else:
            # Exact arc for constant wheel speeds.
            arc = linear / angular
            nx = x + arc * (math.sin(turned) - math.sin(heading))
            ny = y - arc * (math.cos(turned) - math.cos(heading))
        nx, ny, touched = resolve(self.arena, self.body.radius, nx, ny)
        # Without contact the disc is clear of everything; only a contact can leave it inside.
        if touched and clearance(self.arena, self.body.radius, nx, ny) < -1e-9:
            # A gap narrower than the robot: the pushes cannot agree, so it does not move.
            nx, ny, touched = x, y, True
        self.pose = Pose(nx, ny, math.remainder(turned, math.tau))
        return math.hypot(nx - x, ny - y), touched
