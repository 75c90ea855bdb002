"""fsm_engine.sim.robot_io: the simulated robot's providers — sensors read the cone from the
current pose and report the robot file's raw values; motors set wheel speeds from outputs."""

from __future__ import annotations

import pytest

from fsm_engine import load_machine
from fsm_engine.model import Machine
from fsm_engine.sim import Robot, World, load_arena_text, robot_for
from fsm_engine.sim.robot_io import SimMotors, SimSensors
from fsm_engine.sim.world import Pose
from tests.paths import MACHINES

# A 1 m wide wall-free strip of floor with one post at x = 2 m on the robot's line.
ARENA = """\
format: 1
name: strip
size: {width: 4, height: 1}
start: {x: 0.5, y: 0.5, heading: 0}
obstacles:
  - {circle: {x: 2.0, y: 0.5, radius: 0.1}}
"""


@pytest.fixture(scope="module")
def machine() -> Machine:
    return load_machine(MACHINES / "obstacle_avoider.yaml")


@pytest.fixture
def robot(machine: Machine) -> Robot:
    return robot_for(machine)


def world_at(robot: Robot, x: float, heading: float = 0.0) -> World:
    return World(load_arena_text(ARENA, "strip.yaml"), robot.body, Pose(x, 0.5, heading))


def test_a_clear_view_reports_the_clear_raw_value(robot: Robot) -> None:
    sensors = SimSensors(world_at(robot, 0.5), robot)
    assert dict(sensors.read(0)) == {"Obstacle_detector": 1}  # active low: 1 is clear
    assert sensors.seen is False


def test_an_obstacle_in_the_cone_reports_the_obstacle_raw_value(robot: Robot) -> None:
    # The post's near edge is 1.9 m; the robot's front edge at 1.7 m is 0.2 m from it, within
    # the 0.25 m range.
    sensors = SimSensors(world_at(robot, 1.6), robot)
    assert dict(sensors.read(0)) == {"Obstacle_detector": 0}
    assert sensors.seen is True


def test_facing_away_the_same_spot_is_clear(robot: Robot) -> None:
    sensors = SimSensors(world_at(robot, 1.6, heading=3.14159), robot)
    assert dict(sensors.read(0)) == {"Obstacle_detector": 1}


def test_the_reading_follows_the_world_and_repeats_the_same_row_object(robot: Robot) -> None:
    world = world_at(robot, 0.5)
    sensors = SimSensors(world, robot)
    clear = sensors.read(0)
    world.pose = Pose(1.6, 0.5, 0.0)
    seen = sensors.read(100)
    world.pose = Pose(0.6, 0.5, 0.0)
    assert sensors.read(200) is clear  # one object per distinct reading: decoded once
    assert seen["Obstacle_detector"] == 0
    with pytest.raises(TypeError):
        clear["Obstacle_detector"] = 0  # type: ignore[index]


@pytest.mark.parametrize(("left", "right", "speeds"), [
    ("Forward", "Forward", (0.2, 0.2)),
    ("Reverse", "Forward", (-0.2, 0.2)),
    ("Stop", "Reverse", (0.0, -0.2)),
])
def test_the_motors_set_each_wheel_from_its_output(robot: Robot, left: str, right: str,
                                                   speeds: tuple[float, float]) -> None:
    world = world_at(robot, 0.5)
    SimMotors(world, robot).write({"Left_motor": left, "Right_motor": right})
    assert (world.left, world.right) == speeds


def test_forward_for_a_second_drives_the_robot_forward(robot: Robot) -> None:
    world = world_at(robot, 0.5)
    SimMotors(world, robot).write({"Left_motor": "Forward", "Right_motor": "Forward"})
    world.advance(1.0)
    assert world.pose.x == pytest.approx(0.7)
    assert world.pose.y == pytest.approx(0.5)
