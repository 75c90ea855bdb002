"""Kinematics and collisions of the simulated world."""

from __future__ import annotations

import math

import pytest

from fsm_engine.sim.world import Arena, Body, Box, Circle, Pose, World, clearance, gap

BODY = Body(radius=0.1, wheel_base=0.2)


HOME = Pose(1.0, 1.0, 0.0)


def _arena(*obstacles: Box | Circle, start: Pose = HOME) -> Arena:
    return Arena("test", 4.0, 3.0, obstacles, start)


def test_equal_wheel_speeds_drive_a_straight_line_along_the_heading() -> None:
    world = World(_arena(start=Pose(1.0, 1.0, math.pi / 2)), BODY)
    world.set_wheels(0.2, 0.2)
    moved = world.advance(2.0)
    assert world.pose.x == pytest.approx(1.0)
    assert world.pose.y == pytest.approx(1.4)
    assert moved.distance == pytest.approx(0.4)
    assert moved.contact is None


def test_opposite_wheel_speeds_turn_in_place_at_two_v_over_wheel_base() -> None:
    world = World(_arena(), BODY)
    world.set_wheels(-0.1, 0.1)  # omega = 0.2 / 0.2 = 1 rad/s, counter-clockwise
    moved = world.advance(1.0)
    assert (world.pose.x, world.pose.y) == pytest.approx((1.0, 1.0))
    assert world.pose.heading == pytest.approx(1.0)
    assert moved.distance == pytest.approx(0.0, abs=1e-12)


def test_unequal_speeds_follow_the_exact_arc() -> None:
    world = World(_arena(), BODY)
    world.set_wheels(0.05, 0.15)  # v = 0.1, omega = 0.5: a circle of radius 0.2
    world.advance(math.pi / 0.5)  # half a turn
    assert (world.pose.x, world.pose.y) == pytest.approx((1.0, 1.4), abs=1e-9)


def test_driving_into_a_wall_stops_at_the_wall_and_reports_contact() -> None:
    world = World(_arena(start=Pose(3.5, 1.0, 0.0)), BODY)
    world.set_wheels(0.5, 0.5)
    moved = world.advance(2.0)
    assert world.pose.x == pytest.approx(3.9)
    assert moved.contact is not None
    assert moved.distance == pytest.approx(0.4)
    assert clearance(world.arena, BODY.radius, world.pose.x, world.pose.y) >= -1e-9


@pytest.mark.parametrize("obstacle", [Box(2.0, 1.0, 0.4, 0.4), Circle(2.0, 1.0, 0.2)])
def test_obstacles_are_never_entered(obstacle: Box | Circle) -> None:
    world = World(_arena(obstacle), BODY)
    world.set_wheels(1.0, 1.0)
    touched = False
    for _ in range(30):
        touched |= world.advance(0.1).contact is not None
        assert clearance(world.arena, BODY.radius, world.pose.x, world.pose.y) >= -1e-9
    assert touched
    assert world.pose.x == pytest.approx(1.7, abs=1e-6)


def test_a_glancing_contact_slides_along_the_obstacle() -> None:
    world = World(_arena(Box(2.0, 1.0, 0.4, 0.4), start=Pose(1.0, 1.25, 0.0)), BODY)
    world.set_wheels(0.5, 0.5)
    world.advance(4.0)
    assert world.pose.x > 2.5  # it got past the box's corner instead of sticking to it
    assert clearance(world.arena, BODY.radius, world.pose.x, world.pose.y) >= -1e-9


def test_a_start_inside_an_obstacle_is_moved_out() -> None:
    world = World(_arena(Box(1.0, 1.0, 0.4, 0.4)), BODY)
    assert clearance(world.arena, BODY.radius, world.pose.x, world.pose.y) >= -1e-9


def test_gap_is_the_distance_to_an_obstacle_and_negative_inside_it() -> None:
    box, post = Box(2.0, 1.0, 0.4, 0.2), Circle(1.0, 1.0, 0.1)
    assert box.bounds == pytest.approx((1.8, 0.9, 2.2, 1.1))
    assert gap(box, 1.5, 1.0) == pytest.approx(0.3)
    assert gap(box, 2.5, 1.5) == pytest.approx(0.5)  # to the corner (2.2, 1.1)
    assert gap(box, 2.0, 1.05) == pytest.approx(-0.05)  # inside, 5 cm from the top side
    assert gap(post, 1.0, 1.5) == pytest.approx(0.4)
    assert gap(post, 1.0, 1.0) == pytest.approx(-0.1)
