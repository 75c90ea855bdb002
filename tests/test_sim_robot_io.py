"""fsm_engine.sim.robot_io: the simulated robot's providers — sensors read the cone from the
current pose and report the robot file's raw values; motors set wheel speeds from outputs. A
latched input sees a true reading at any sub-step since the previous tick (S35), a range sensor
reads a distance in its input's unit (S36), a line sensor sees the tape on the floor."""

from __future__ import annotations

import math

import pytest

from fsm_engine import load_machine, load_machine_text
from fsm_engine.model import Machine
from fsm_engine.sim import Robot, World, load_arena_text, load_robot_text, robot_for, simulate
from fsm_engine.sim.robot_io import SimMotors, SimSensors
from fsm_engine.sim.sensor import Cone, nearest_hit
from fsm_engine.sim.world import Pose
from tests.machine_texts import LINE_FOLLOWER, LINE_ROBOT, sonar_with_range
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


# -- S35: latched inputs -----------------------------------------------------------------------

GLIMPSE = """\
format: 1
name: glimpse
tick: 100ms
initial: Go
inputs:
  Post: {type: bool, latched: LATCH, default: 1, encoding: [{raw: 0, value: true},
                                                          {raw: 1, value: false}]}
outputs:
  Wheels: {values: [Fast, Stop]}
states:
  Go: {outputs: {Wheels: Fast}}
  Seen: {outputs: {Wheels: Stop}, final: true}
transitions:
  - {from: Go, to: Seen, guard: Post}
"""
# A thin post beside the path: at 2 m/s the cone's edge ray crosses it in about 40 ms, between
# the ticks at 0.3 s and 0.4 s (the premise is checked below, not assumed).
POST_ARENA = """\
format: 1
name: post
size: {width: 3.0, height: 1.0}
start: {x: 0.3, y: 0.5}
obstacles:
  - {circle: {x: 1.15, y: 0.65, radius: 0.03}}
"""
FAST_ROBOT = """\
format: 1
body: {radius: 0.1, wheel_base: 0.16}
wheels:
  left: {output: Wheels, speeds: {Fast: 2.0, Stop: 0.0}}
  right: {output: Wheels, speeds: {Fast: 2.0, Stop: 0.0}}
sensors:
  Post: {type: obstacle_cone, range: 0.15, cone: 90, rays: 5, obstacle: 0, clear: 1}
"""


def glimpse(latched: bool) -> list[tuple[str, float]]:
    machine = load_machine_text(GLIMPSE.replace("LATCH", str(latched).lower()), "g.yaml")
    done = simulate(machine, load_arena_text(POST_ARENA), load_robot_text(FAST_ROBOT),
                    seconds=1.0)
    return [(s.state, round(s.x, 3)) for s in done.samples]


def test_the_post_is_seen_only_between_two_ticks() -> None:
    arena, cone = load_arena_text(POST_ARENA), Cone(0.15, math.radians(90), 5)

    def sees(x: float) -> bool:
        return nearest_hit(arena, Pose(x, 0.5, 0.0), 0.1, cone) is not None

    assert not any(sees(0.3 + 0.2 * tick) for tick in range(11))  # never at a tick's pose
    assert any(sees(0.9 + 0.2 * step / 8) for step in range(8))  # at a sub-step after 0.3 s


def test_s35_a_latched_sensor_catches_what_a_sub_step_saw() -> None:
    samples = glimpse(latched=True)
    assert [state for state, _ in samples[:4]] == ["Go"] * 4
    assert samples[4] == ("Seen", 1.1)  # tick 4 reads what a sub-step after tick 3 saw
    assert len(samples) == 5  # Seen is final


def test_s35_without_latching_the_glimpse_is_lost() -> None:
    samples = glimpse(latched=False)
    assert [state for state, _ in samples] == ["Go"] * 11


def test_s35_a_latched_reading_counts_for_one_tick_only() -> None:
    machine = load_machine_text(GLIMPSE.replace("LATCH", "true"), "g.yaml")
    robot = load_robot_text(FAST_ROBOT)
    world = World(load_arena_text(POST_ARENA), robot.body)
    sensors = SimSensors(world, robot, machine)
    assert sensors.latching
    world.set_wheels(2.0, 2.0)
    rows = []
    for tick in range(1, 7):
        world.advance(0.1, sensors.observe)
        rows.append(sensors.read(tick * 100)["Post"])
    assert rows == [1, 1, 1, 0, 1, 1]


@pytest.mark.parametrize("latched", [True, False])
def test_the_simulated_trace_records_what_the_tick_read(latched: bool) -> None:
    machine = load_machine_text(GLIMPSE.replace("LATCH", str(latched).lower()), "g.yaml")
    seen: list[object] = []
    simulate(machine, load_arena_text(POST_ARENA), load_robot_text(FAST_ROBOT), seconds=0.5,
             on_tick=lambda snap, tick, last: seen.append(
                 None if snap is None else snap.raw_inputs["Post"]), snapshots=True)
    assert seen == ([1, 1, 1, 1, 0] if latched else [1, 1, 1, 1, 1, 1])


# -- S36: a range sensor reads its input's unit; a line sensor sees the floor -------------------

WALLED = "format: 1\nname: hall\nsize: {width: 3.0, height: 1.0}\nstart: {x: 1.0, y: 0.5}\n"


def range_robot(most: float, near: str = "") -> Robot:
    speeds = "speeds: {Forward: 0.2, Slow: 0.1, Reverse: -0.2, Stop: 0}"
    return load_robot_text(
        "format: 1\nbody: {radius: 0.1, wheel_base: 0.16}\nwheels:\n"
        f"  left: {{output: Left_motor, {speeds}}}\n  right: {{output: Right_motor, {speeds}}}\n"
        f"sensors:\n  Distance: {{type: range, max: {most}{near}}}\n")


@pytest.mark.parametrize(("unit", "high", "factor"), [("cm", 400, 100), ("mm", 4000, 1000),
                                                      ("m", 400, 1)])
def test_s36_a_range_sensor_reads_the_distance_from_its_front_edge_in_the_unit(
        unit: str, high: int, factor: int) -> None:
    machine, robot = sonar_with_range(unit, 0, high), range_robot(4.0)
    world = World(load_arena_text(WALLED), robot.body)  # facing the wall at x = 3 from x = 1
    reading = SimSensors(world, robot, machine).read(0)["Distance"]
    assert reading == pytest.approx((3.0 - 1.0 - 0.1) * factor)


def test_s36_nothing_within_the_maximum_reads_exactly_the_top_of_the_range() -> None:
    machine, robot = sonar_with_range("cm", 0, 150), range_robot(1.5)
    world = World(load_arena_text(WALLED), robot.body)
    assert SimSensors(world, robot, machine).read(0) == {"Distance": 150.0}
    assert SimSensors(world, robot).read(0) == {"Distance": 1.5}  # without the machine: metres


def test_a_range_sensor_sees_an_obstacle_for_the_summary_only_under_near() -> None:
    machine = sonar_with_range()
    world = World(load_arena_text(WALLED), range_robot(4.0).body)
    sensors = SimSensors(world, range_robot(4.0, ", near: 2.0"), machine)
    sensors.read(0)
    assert sensors.seen  # the wall is 1.9 m ahead
    blind = SimSensors(world, range_robot(4.0), machine)
    blind.read(0)
    assert not blind.seen


def test_a_line_sensor_reports_on_line_over_the_tape() -> None:
    machine, robot = load_machine_text(LINE_FOLLOWER), load_robot_text(LINE_ROBOT)
    arena = load_arena_text(WALLED + "lines:\n  - {points: [[1.07, 0.2], [1.07, 0.51]]}\n")
    world = World(arena, robot.body)
    sensors = SimSensors(world, robot, machine)
    # The tape ends at y = 0.51: under the right eye (y = 0.48), short of the left (y = 0.52).
    assert sensors.read(0) == {"Left_eye": 0, "Right_eye": 1}
    assert not sensors.seen  # a line is not an obstacle
