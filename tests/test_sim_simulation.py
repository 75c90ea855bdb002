"""Whole simulation runs: determinism, the obstacle-avoider's behaviour, golden numbers."""

from __future__ import annotations

from itertools import pairwise

import pytest

from fsm_engine import load_machine, load_machine_text
from fsm_engine.model import Machine
from fsm_engine.providers import SeededRandom
from fsm_engine.providers.base import InputProvider, OutputProvider
from fsm_engine.sim import DEFAULT_ARENA, World, load_arena, robot_for, simulate, summarize
from fsm_engine.sim.robot_io import SimMotors, SimSensors
from fsm_engine.sim.scene import PALETTE, build_scene
from fsm_engine.sim.svg import render_svg
from fsm_engine.sim.world import clearance
from tests.paths import ROOT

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
