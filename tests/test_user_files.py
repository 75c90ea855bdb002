"""Every kind of user file (machine, arena, robot) reports schema problems the same way."""

from __future__ import annotations

import pytest

from fsm_engine import FsmError, load_machine_text
from fsm_engine.schema import load_schema, schema_validator
from fsm_engine.sim import load_arena_text, load_robot_text


@pytest.mark.parametrize("name", ["machine", "wiring", "arena", "robot"])
def test_each_shipped_schema_loads_once(name: str) -> None:
    assert load_schema(name)["$schema"].endswith("2020-12/schema")
    assert schema_validator(name) is schema_validator(name)


@pytest.mark.parametrize("load", [load_machine_text, load_arena_text, load_robot_text])
def test_missing_properties_are_each_reported_once_about_the_file(load: object) -> None:
    with pytest.raises(FsmError) as caught:
        load("format: 1\n", source="f.yaml")  # type: ignore[operator]
    lines = [str(d) for d in caught.value.diagnostics]  # type: ignore[attr-defined]
    assert len(lines) == len(set(lines)) >= 2
    assert all(line.startswith("f.yaml:1:1: E101 the file is missing the required property")
               for line in lines)
