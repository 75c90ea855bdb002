"""The sensors' geometry: a cone of rays cast forward from the robot, and a floor point.

A real IR or ultrasonic module sees a cone, not a line; a few rays spread evenly across the
cone (the outermost exactly on its edges) catch corners a single ray would miss. The obstacle
detector and the range sensor both cast it (:func:`nearest_hit`); a line sensor looks at one
point of the floor (:func:`on_line`). Pure geometry: imports only :mod:`fsm_engine.sim.world`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .world import Arena, Box, Pose, gap

__all__ = ["Cone", "nearest_hit", "on_line", "ray_directions"]

_MARGIN = 1e-9  # metres: skipping an obstacle must never hide one a ray meets right at range


@dataclass(frozen=True, slots=True)
class Cone:
    """The detector's field of view.

    Attributes:
        range: how far it sees, in metres, measured from the robot's front edge.
        width: full opening angle in radians (0 for a single ray straight ahead).
        rays: how many rays cover the cone (1 means one ray straight ahead).
    """

    range: float
    width: float
    rays: int


def ray_directions(cone: Cone, heading: float) -> tuple[float, ...]:
    """The rays' absolute angles, from the right edge of the cone to the left edge."""
    if cone.rays == 1:
        return (heading,)
    half = cone.width / 2
    gap = cone.width / (cone.rays - 1)
    return tuple(heading - half + i * gap for i in range(cone.rays))


def _ray_box(ox: float, oy: float, dx: float, dy: float, box: Box) -> float | None:
    # Slab method: the ray's entry distance into the box, if it enters at t >= 0.
    xmin, ymin, xmax, ymax = box.bounds
    near, far = -math.inf, math.inf
    for origin, direction, low, high in ((ox, dx, xmin, xmax), (oy, dy, ymin, ymax)):
        if abs(direction) < 1e-12:
            if origin < low or origin > high:
                return None
            continue
        t1, t2 = (low - origin) / direction, (high - origin) / direction
        if t1 > t2:
            t1, t2 = t2, t1
        near, far = max(near, t1), min(far, t2)
        if near > far:
            return None
    if far < 0:
        return None
    return max(near, 0.0)


def _ray_circle(ox: float, oy: float, dx: float, dy: float, cx: float, cy: float,
                radius: float) -> float | None:
    fx, fy = ox - cx, oy - cy
    b = fx * dx + fy * dy
    c = fx * fx + fy * fy - radius * radius
    disc = b * b - c
    if disc < 0:
        return None
    root = math.sqrt(disc)
    for t in (-b - root, -b + root):
        if t >= 0:
            return t
    return None


def _ray_walls(ox: float, oy: float, dx: float, dy: float, arena: Arena) -> float:
    # From inside the arena, the distance to where the ray leaves it.
    exits = []
    if dx > 1e-12:
        exits.append((arena.width - ox) / dx)
    elif dx < -1e-12:
        exits.append(-ox / dx)
    if dy > 1e-12:
        exits.append((arena.height - oy) / dy)
    elif dy < -1e-12:
        exits.append(-oy / dy)
    return max(0.0, min(exits))


def nearest_hit(arena: Arena, pose: Pose, body_radius: float, cone: Cone) -> float | None:
    """Distance from the robot's edge to the nearest surface any ray meets within range.

    Rays start at the robot's centre; a surface counts when it is at most
    ``body_radius + cone.range`` from the centre. ``None`` means the cone is clear.
    """
    reach = body_radius + cone.range
    x, y = pose.x, pose.y
    rays = [(math.cos(angle), math.sin(angle)) for angle in ray_directions(cone, pose.heading)]
    best = min(_ray_walls(x, y, dx, dy, arena) for dx, dy in rays)
    for item in arena.obstacles:
        if gap(item, x, y) > reach + _MARGIN:
            continue  # out of every ray's reach, so it cannot be the nearest hit in range
        for dx, dy in rays:
            if isinstance(item, Box):
                t = _ray_box(x, y, dx, dy, item)
            else:
                t = _ray_circle(x, y, dx, dy, item.x, item.y, item.radius)
            if t is not None and t < best:
                best = t
    if best > reach:
        return None
    return max(0.0, best - body_radius)


def on_line(arena: Arena, pose: Pose, forward: float, left: float) -> bool:
    """Whether the floor point ``forward`` metres ahead of the robot's centre and ``left``
    metres to its left lies on one of the arena's lines."""
    cos, sin = math.cos(pose.heading), math.sin(pose.heading)
    x = pose.x + forward * cos - left * sin
    y = pose.y + forward * sin + left * cos
    return any(line.covers(x, y) for line in arena.lines)
