"""The sensors' geometry: the ray cone (obstacle detector, range sensor) and the line
sensor's floor point."""

from __future__ import annotations

import math

from fsm_engine.sim.sensor import Cone, nearest_hit, on_line, ray_directions
from fsm_engine.sim.world import Arena, Box, Circle, Line, Pose

CONE = Cone(range=0.3, width=math.radians(50), rays=5)
RADIUS = 0.1
ROBOT = Pose(2.0, 1.5, 0.0)


def _arena(*obstacles: Box | Circle) -> Arena:
    return Arena("test", 4.0, 3.0, obstacles, ROBOT)


def _at(angle_deg: float, distance: float, radius: float = 0.03) -> Circle:
    a = math.radians(angle_deg)
    return Circle(ROBOT.x + distance * math.cos(a), ROBOT.y + distance * math.sin(a), radius)


def test_the_outermost_rays_lie_on_the_cone_edges() -> None:
    rays = ray_directions(CONE, 0.0)
    assert rays[0] == -CONE.width / 2
    assert rays[-1] == CONE.width / 2
    assert len(rays) == 5


def test_an_obstacle_straight_ahead_in_range_is_seen_at_its_distance() -> None:
    hit = nearest_hit(_arena(Box(2.35, 1.5, 0.1, 0.4)), ROBOT, RADIUS, CONE)
    assert hit is not None
    assert abs(hit - 0.2) < 1e-9  # box face at x = 2.3, robot edge at x = 2.1


def test_an_obstacle_at_the_edge_of_the_cone_is_seen() -> None:
    assert nearest_hit(_arena(_at(25.0, 0.3)), ROBOT, RADIUS, CONE) is not None
    assert nearest_hit(_arena(_at(-25.0, 0.3)), ROBOT, RADIUS, CONE) is not None


def test_an_obstacle_behind_or_beside_the_robot_is_not_seen() -> None:
    assert nearest_hit(_arena(_at(180.0, 0.2)), ROBOT, RADIUS, CONE) is None
    assert nearest_hit(_arena(_at(90.0, 0.2)), ROBOT, RADIUS, CONE) is None


def test_an_obstacle_beyond_the_range_is_not_seen() -> None:
    assert nearest_hit(_arena(_at(0.0, 0.5)), ROBOT, RADIUS, CONE) is None


def test_walls_are_seen_like_obstacles() -> None:
    near_wall = Pose(3.7, 1.5, 0.0)
    hit = nearest_hit(_arena(), near_wall, RADIUS, CONE)
    assert hit is not None
    assert abs(hit - 0.2) < 1e-9
    assert nearest_hit(_arena(), Pose(3.7, 1.5, math.pi), RADIUS, CONE) is None


def test_an_obstacle_just_inside_the_range_is_seen_and_just_beyond_it_is_not() -> None:
    # Obstacles out of reach are skipped before any ray is cast; the edge must not move.
    reach = RADIUS + CONE.range
    inside = nearest_hit(_arena(Box(ROBOT.x + reach - 1e-6 + 0.05, 1.5, 0.1, 0.4)), ROBOT,
                         RADIUS, CONE)
    assert inside is not None
    assert abs(inside - (CONE.range - 1e-6)) < 1e-9
    beyond = _arena(Box(ROBOT.x + reach + 1e-6 + 0.05, 1.5, 0.1, 0.4))
    assert nearest_hit(beyond, ROBOT, RADIUS, CONE) is None


# -- the line sensor's floor point -------------------------------------------------------------

def test_a_line_covers_points_within_half_its_width_of_any_segment() -> None:
    line = Line(((1.0, 1.0), (3.0, 1.0), (3.0, 2.0)), 0.02)
    assert line.covers(2.0, 1.0)
    assert line.covers(2.0, 1.0099)
    assert not line.covers(2.0, 1.0101)
    assert line.covers(3.0099, 1.5)  # on the second segment
    assert not line.covers(0.985, 1.0)  # beyond the first point's end
    assert not Line(((1.0, 1.0), (1.0, 1.0)), 0.02).covers(1.02, 1.0)  # a dot, not a line


def test_the_floor_point_turns_with_the_robot() -> None:
    arena = Arena("lines", 4.0, 3.0, (), ROBOT, lines=(Line(((2.0, 1.0), (2.0, 2.0)), 0.02),))
    ahead, beside = (0.1, 0.0), (0.0, 0.1)
    assert not on_line(arena, Pose(2.0, 1.5, 0.0), *ahead)  # 10 cm ahead: x = 2.1
    assert on_line(arena, Pose(1.9, 1.5, 0.0), *ahead)
    assert on_line(arena, Pose(2.1, 1.5, 0.0), 0.0, 0.0) is False
    assert on_line(arena, Pose(2.1, 1.5, math.pi / 2), *beside)  # facing +y, left is -x
    assert not on_line(arena, Pose(2.1, 1.5, -math.pi / 2), *beside)
    assert not on_line(Arena("bare", 4.0, 3.0, (), ROBOT), Pose(2.0, 1.5, 0.0), 0.0, 0.0)
