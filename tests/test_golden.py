"""Golden traces: the CLI's output for fixed scenarios, byte for byte.

After a deliberate change, regenerate with ``python tests/golden/regenerate.py`` and review
the diff (see tests/golden/regenerate.py).
"""

from __future__ import annotations

import json

import pytest

from tests.golden.regenerate import GOLDEN, HERE, produce

GOLDEN_DIR = HERE


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_output_matches_the_golden_file(name: str) -> None:
    expected = (GOLDEN_DIR / name).read_text(encoding="utf-8")
    assert produce(GOLDEN[name]) == expected


def test_the_demo_golden_trace_follows_the_spec() -> None:
    """Checked by hand against docs/semantics.md: which transition fires at which tick."""
    lines = (GOLDEN_DIR / "obstacle_avoider_demo.jsonl").read_text(encoding="utf-8").splitlines()
    records = [json.loads(line) for line in lines]
    assert [r["tick"] for r in records] == list(range(101))
    fired = {r["tick"]: (r["fired"]["from"], r["fired"]["to"]) for r in records if r["fired"]}
    assert fired == {
        30: ("Start", "Move_forward"),
        40: ("Move_forward", "Obstacle"),
        45: ("Obstacle", "Move_back"),
        50: ("Move_back", "Turn_right"),
        58: ("Turn_right", "Move_forward"),
        80: ("Move_forward", "Obstacle"),
        85: ("Obstacle", "Move_back"),
        90: ("Move_back", "Turn_right"),
        95: ("Turn_right", "Move_forward"),
    }
    assert {r["tick"]: r["draws"] for r in records if r["draws"]} == {
        50: {"Rnd_num_generator": 0},
        90: {"Rnd_num_generator": 0},
    }
