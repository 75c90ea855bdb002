"""fsm_engine.model: the frozen machine data — lookups, decoding raw values, equality and
hashing by content (locations left out), read-only mappings."""

from __future__ import annotations

import dataclasses
import math

import pytest

from fsm_engine import load_machine
from fsm_engine.errors import Location
from fsm_engine.model import Input, Machine, State, frozen_mapping, is_number_in
from tests.machine_texts import small_machine
from tests.paths import MACHINES


@pytest.fixture(scope="module")
def robot() -> Machine:
    return load_machine(MACHINES / "obstacle_avoider.yaml")


def test_lookups_find_each_declared_name_and_refuse_others(robot: Machine) -> None:
    assert robot.state("Obstacle").outputs == {"Left_motor": "Stop", "Right_motor": "Stop"}
    assert robot.input("Obstacle_detector").type == "bool"
    assert robot.random_source("Rnd_num_generator").values == (0, 1)
    assert robot.output("Left_motor").values == ("Stop", "Forward", "Reverse")
    for lookup in (robot.state, robot.input, robot.random_source, robot.output):
        with pytest.raises(KeyError):
            lookup("Nope")


def test_transitions_from_a_state_keep_their_priority_order(robot: Machine) -> None:
    leaving = robot.transitions_from("Move_back")
    assert [t.target for t in leaving] == ["Turn_left", "Turn_right"]
    assert [t.index for t in leaving] == sorted(t.index for t in leaving)
    assert all(t.source == "Move_back" for t in leaving)
    assert robot.transitions_from("Nope") == ()
    assert leaving[0].label == "Move_back -> Turn_left"


def test_state_names_and_final_states_are_in_declared_order() -> None:
    machine = small_machine([("A", "B", "Button")], states=("A", "B", "C"), final=("C", "B"))
    assert machine.state_names == ("A", "B", "C")
    assert machine.final_states == ("B", "C")
    assert machine.state("C").final
    assert not machine.state("A").final


def test_decode_maps_raw_values_through_the_encoding(robot: Machine) -> None:
    detector = robot.input("Obstacle_detector")  # active low
    assert detector.raw_values == (0, 1)
    assert detector.decode(0) is True
    assert detector.decode(1) is False
    with pytest.raises(KeyError):
        detector.decode(2)
    with pytest.raises(KeyError):
        detector.decode("0")  # the type counts: a string is not the integer raw value
    with pytest.raises(KeyError):
        detector.decode(True)  # nor is a bool, though True == 1


def test_decode_of_a_number_input_is_the_number_within_its_closed_range() -> None:
    sonar = Input("Sonar", "number", (), (), 0, range=(0, 400), unit="cm")
    assert sonar.decode(0) == 0
    assert sonar.decode(400) == 400
    assert sonar.decode(23.5) == 23.5
    for outside in (-1, 400.5, math.nan, math.inf, True, "5"):
        with pytest.raises(KeyError):
            sonar.decode(outside)  # type: ignore[arg-type]


@pytest.mark.parametrize(("value", "inside"), [
    (0, True), (10, True), (5.5, True), (-0.1, False), (10.01, False),
    (math.nan, False), (math.inf, False), (-math.inf, False), (True, False), ("3", False),
])
def test_is_number_in_accepts_only_real_numbers_in_range(value: object, inside: bool) -> None:
    assert is_number_in(value, 0, 10) is inside


def test_machines_are_equal_and_hash_alike_by_content_not_location(robot: Machine) -> None:
    again = load_machine(MACHINES / "obstacle_avoider.yaml")
    assert again == robot
    assert hash(again) == hash(robot)
    assert {robot: 1}[again] == 1  # usable as a cache key
    moved = dataclasses.replace(robot.states[0], location=Location("elsewhere.yaml", 99, 1))
    assert moved == robot.states[0]
    assert hash(moved) == hash(robot.states[0])
    renamed = dataclasses.replace(robot, name="other")
    assert renamed != robot
    assert hash(renamed) != hash(robot)


def test_a_state_hashes_consistently_with_its_outputs() -> None:
    one = State("S", frozen_mapping({"Lamp": "On"}))
    same = State("S", {"Lamp": "On"})
    other = State("S", frozen_mapping({"Lamp": "Off"}))
    assert one == same
    assert hash(one) == hash(same)
    assert one != other


def test_the_model_is_frozen(robot: Machine) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.name = "x"  # type: ignore[misc]
    with pytest.raises(TypeError):
        robot.state("Start").outputs["Left_motor"] = "Forward"  # type: ignore[index]


def test_frozen_mapping_is_a_read_only_copy_that_keeps_order() -> None:
    source = {"b": "1", "a": "2"}
    frozen = frozen_mapping(source)
    source["c"] = "3"
    assert list(frozen) == ["b", "a"]
    with pytest.raises(TypeError):
        frozen["a"] = "x"  # type: ignore[index]
