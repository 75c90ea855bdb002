"""Lengths in a number input's unit: metres converted, scaled readings kept in the range, and
the one rule that says whether a distance sensor fits the input it feeds (S36)."""

from __future__ import annotations

import math

import pytest

from fsm_engine import load_machine
from fsm_engine.units import LENGTH_UNITS, distance_problem, metres_to, scale_to_range
from tests.machine_texts import sonar_with_range
from tests.paths import MACHINES


@pytest.mark.parametrize("unit", sorted(LENGTH_UNITS))
def test_metres_convert_to_every_length_unit(unit: str) -> None:
    one_inch = metres_to(unit, 0.0254)
    assert math.isclose(metres_to(unit, 1.0) * 0.0254, one_inch)
    assert math.isclose(metres_to("in", 1.0) * 0.0254, 1.0)
    assert metres_to("cm", 2.5) == 250.0


def test_scaling_stays_in_the_range_despite_rounding() -> None:
    assert 0.3 + 1.0 * (0.9 - 0.3) > 0.9  # what the clamp is for
    assert scale_to_range(1.0, 0.3, 0.9) == 0.9
    assert scale_to_range(0.0, -5, 5) == -5
    assert scale_to_range(0.25, 0, 400) == 100.0


def test_e616_is_decided_by_the_shared_rule() -> None:
    (item,) = load_machine(MACHINES / "sonar_avoider.yaml").inputs
    assert distance_problem(item, 4.0) is None
    assert distance_problem(item, None) is None
    problem = distance_problem(item, 4.01)
    assert problem is not None
    assert "401" in problem[2]


def test_a_unit_that_is_not_a_length_and_a_range_above_zero_are_named() -> None:
    (lux,) = sonar_with_range("lux").inputs
    (raised,) = sonar_with_range("cm", 2, 400).inputs
    assert distance_problem(lux, None) == (
        "E615", "input Distance has unit 'lux', which is not a length; a distance sensor measures "
        "metres", "declare unit: one of m, cm, mm, in, ft")
    problem = distance_problem(raised, None)
    assert problem is not None
    assert problem[0] == "E616"
    assert problem[1].startswith("the sensor reads 0 to 400 cm, but Distance's range is [2, 400]")
