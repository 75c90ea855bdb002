"""Whole simulation runs: determinism, the obstacle-avoider's and the sonar avoider's behaviour,
golden numbers, a line follower on the track, and the pictures."""

from __future__ import annotations

import math
from itertools import pairwise

import pytest

from fsm_engine import load_machine, load_machine_text
from fsm_engine.model import Machine
from fsm_engine.providers import SeededRandom
from fsm_engine.providers.base import InputProvider, OutputProvider
from fsm_engine.sim import (
    DEFAULT_ARENA,
    World,
    load_arena,
    load_robot_text,
    robot_for,
    simulate,
    summarize,
)
from fsm_engine.sim.robot_io import SimMotors, SimSensors
from fsm_engine.sim.scene import PALETTE, build_scene
from fsm_engine.sim.svg import render_svg
from fsm_engine.sim.world import clearance
from tests.machine_texts import LINE_FOLLOWER, LINE_ROBOT
from tests.paths import MACHINES, ROOT

MACHINE = ROOT / "machines" / "obstacle_avoider.yaml"


@pytest.fixture(scope="module")
def machine() -> Machine:
    """The shipped obstacle-avoider."""
    return load_machine(MACHINE)


def test_the_simulated_robot_uses_the_real_robots_provider_protocols(machine: Machine) -> None:
    """The simulated sensors and motors are providers a real run could take, and behave so."""
    robot = robot_for(machine)
    world = World(load_arena("open"), robot.body)
    sensors: InputProvider = SimSensors(world, robot)
    motors: OutputProvider = SimMotors(world, robot)
    row = sensors.read(0)
    assert set(row) == {input_.name for input_ in machine.inputs}
    assert all(value in input_.raw_values for input_ in machine.inputs
               for value in [row[input_.name]])
    forward = machine.state("Move_forward").outputs
    motors.write(forward)
    assert world.left > 0
    assert world.right > 0
    motors.write(machine.state("Turn_right").outputs)
    assert world.left > 0 > world.right
    motors.write(machine.state("Start").outputs)
    assert world.left == world.right == 0


def test_the_same_seed_gives_the_same_run_and_another_seed_another(machine: Machine) -> None:
    arena, robot = load_arena(DEFAULT_ARENA), robot_for(machine)
    first = simulate(machine, arena, robot, seconds=60, rng=SeededRandom(3))
    again = simulate(machine, arena, robot, seconds=60, rng=SeededRandom(3))
    other = simulate(machine, arena, robot, seconds=60, rng=SeededRandom(4))
    assert first.samples == again.samples
    assert first.samples != other.samples


def test_the_avoider_drives_forward_most_of_the_time_and_never_enters_a_wall(
        machine: Machine) -> None:
    arena, robot = load_arena(DEFAULT_ARENA), robot_for(machine)
    run = simulate(machine, arena, robot, seconds=120, rng=SeededRandom(1))
    summary = summarize(run)
    assert summary.share("Move_forward") > 0.5
    assert summary.encounters >= 10  # the default arena makes it turn
    worst = min(clearance(arena, robot.body.radius, s.x, s.y) for s in run.samples)
    assert worst >= -1e-9


def test_golden_summary_for_seed_1(machine: Machine) -> None:
    run = simulate(machine, load_arena(DEFAULT_ARENA), robot_for(machine), seconds=120,
                   rng=SeededRandom(1))
    summary = summarize(run)
    assert len(run.samples) == 1201
    assert round(summary.distance, 2) == 16.30
    assert dict(summary.time_in_state) == pytest.approx({
        "Start": 3.0, "Move_forward": 63.8, "Move_back": 17.7, "Obstacle": 18.0,
        "Turn_left": 8.0, "Turn_right": 9.5})
    assert (summary.collisions, summary.encounters) == (0, 36)
    assert summary.stuck_seconds == pytest.approx(40.3)


def test_a_robot_driven_into_walls_counts_contact_episodes_not_ticks(machine: Machine) -> None:
    # With the sensor's obstacle value never reported, the robot drives straight into a wall
    # and stays pressed against it: one collision however long it pushes.
    robot = robot_for(machine)
    blind = type(robot)(robot.body, robot.left, robot.right, (), source="blind")
    run = simulate(machine, load_arena("open"), blind, seconds=60)
    summary = summarize(run)
    assert summary.collisions == 1
    assert summary.contact_seconds > 10
    assert summary.stuck_seconds > 10


def test_the_picture_has_title_legend_path_and_markers(machine: Machine) -> None:
    run = simulate(machine, load_arena(DEFAULT_ARENA), robot_for(machine), seconds=30,
                   rng=SeededRandom(1), seed_label="seed 1")
    svg = render_svg(build_scene(run, summarize(run)))
    assert svg.startswith("<svg")
    assert svg.rstrip().endswith("</svg>")
    assert "obstacle_avoider in arena clutter, seed 1, 30 s" in svg
    for state in machine.state_names:
        assert state in svg
    for part in ("<polyline", ">start<", ">end<"):
        assert part in svg


def test_a_machine_with_more_states_than_colours_reuses_the_palette(machine: Machine) -> None:
    names = [f"S{i}" for i in range(45)]
    text = ("format: 1\nname: many\ntick: 100ms\ninitial: S0\n"
            "outputs: {Left_motor: {values: [Stop, Forward, Reverse]},\n"
            "          Right_motor: {values: [Stop, Forward, Reverse]}}\n"
            "states:\n"
            + "".join(f"  {n}: {{outputs: {{Left_motor: Forward, Right_motor: Forward}}}}\n"
                      for n in names)
            + "transitions:\n"
            + "".join(f"  - {{from: {a}, to: {b}, guard: after 0.1s}}\n"
                      for a, b in pairwise(names)))
    robot = robot_for(machine)
    blind = type(robot)(robot.body, robot.left, robot.right, (), source="blind")
    run = simulate(load_machine_text(text), load_arena("open"), blind, seconds=5)
    scene = build_scene(run, summarize(run))
    colours = {entry.state: entry.colour for entry in scene.legend}
    assert colours["S0"] == colours["S10"] == colours["S40"] == PALETTE[0]
    assert colours["S44"] == PALETTE[4]


def test_s16_a_final_state_ends_the_simulation(machine: Machine) -> None:
    done = "  Done: {final: true, outputs: {Left_motor: Stop, Right_motor: Stop}}\n"
    text = MACHINE.read_text().replace("  Move_forward: {", done + "  Move_forward: {", 1)
    text = text.replace("transitions:\n", "transitions:\n  - {from: Move_forward, to: Done, "
                        "guard: after 2s}\n", 1)
    ending = load_machine_text(text, "<ending>")
    assert ending.state("Done").final
    run = simulate(ending, load_arena(DEFAULT_ARENA), robot_for(machine), seconds=60)
    states = [sample.state for sample in run.samples]
    assert states.index("Done") == len(states) - 1  # nothing after the final tick
    assert run.samples[-1].tick < 600


# -- the sonar avoider (a range sensor) and a line follower (line sensors) ----------------------

@pytest.fixture(scope="module")
def sonar() -> Machine:
    """The shipped sonar avoider."""
    return load_machine(MACHINES / "sonar_avoider.yaml")


def test_golden_summary_of_the_sonar_avoider_for_seed_1(sonar: Machine) -> None:
    """Item 8 of issue #12: the sonar avoider simulates with its shipped robot file; these are
    the numbers docs/simulation.md shows."""
    run = simulate(sonar, load_arena(DEFAULT_ARENA), robot_for(sonar), seconds=120,
                   rng=SeededRandom(1))
    summary = summarize(run)
    assert round(summary.distance, 2) == 15.88
    assert dict(summary.time_in_state) == pytest.approx({
        "Start": 3.0, "Move_forward": 51.4, "Slow_down": 39.0, "Obstacle": 8.5,
        "Move_back": 8.5, "Turn_left": 6.1, "Turn_right": 3.5})
    assert (summary.collisions, summary.encounters) == (1, 19)
    assert summary.stuck_seconds == pytest.approx(11.9)


def test_the_sonar_avoider_slows_down_before_it_stops(sonar: Machine) -> None:
    """Every stop (Obstacle) comes from Slow_down or a turn, and the distances the trace
    records are the sensor's centimetres that decided it."""
    records: list[tuple[str, object]] = []
    simulate(sonar, load_arena(DEFAULT_ARENA), robot_for(sonar), seconds=60, rng=SeededRandom(1),
             on_tick=lambda snap, tick, last: records.append(
                 ("", None) if snap is None else (snap.state, snap.raw_inputs["Distance"])),
             snapshots=True)
    for (before, _), (state, distance) in pairwise(records):
        assert isinstance(distance, float)
        assert 0 <= distance <= 400
        if state == "Obstacle" and before != "Obstacle":
            assert before in ("Slow_down", "Move_forward")
            assert distance < 20
        if state == "Slow_down" and before == "Move_forward":
            assert 20 <= distance < 40


def test_the_line_follower_keeps_to_the_track() -> None:
    machine, robot = load_machine_text(LINE_FOLLOWER), load_robot_text(LINE_ROBOT)
    arena = load_arena("track")
    run = simulate(machine, arena, robot, seconds=60)
    (loop,) = arena.lines
    off = max(min(math.hypot(s.x - x, s.y - y) for x, y in _dense(loop.points))
              for s in run.samples)
    assert summarize(run).distance > sum(math.dist(a, b) for a, b in pairwise(loop.points))
    assert off < 0.03  # the robot's centre never strays 3 cm from the tape, a lap and more
    assert {s.state for s in run.samples} == {"Straight", "Steer_left", "Steer_right"}


def _dense(points: tuple[tuple[float, float], ...]) -> list[tuple[float, float]]:
    """Points every centimetre along a polyline."""
    out = []
    for (ax, ay), (bx, by) in pairwise(points):
        steps = max(1, math.ceil(math.dist((ax, ay), (bx, by)) / 0.01))
        out += [(ax + (bx - ax) * k / steps, ay + (by - ay) * k / steps) for k in range(steps)]
    return out
