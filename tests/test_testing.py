"""fsm_engine.testing: its strategies respect the machine, run_script runs it, and the user's
property test of docs/testing.md holds for the shipped robot (the suite runs that exact code)."""

from __future__ import annotations

import re
import subprocess
import sys
from collections.abc import Callable
from itertools import pairwise
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsm_engine import Interpreter, Machine, Snapshot, load_machine, load_machine_text
from fsm_engine.actions import VariableRangeError
from fsm_engine.analysis import analyse
from fsm_engine.providers import ScriptedInputs
from fsm_engine.testing import (
    DrawSequence,
    InputScript,
    MachineSpec,
    draw_sequences,
    input_scripts,
    machine_specs,
    machines,
    run_script,
)
from tests.paths import ROOT

ROBOT = load_machine(ROOT / "machines" / "obstacle_avoider.yaml")


def page_tests(monkeypatch: pytest.MonkeyPatch) -> dict[str, Callable[..., Any]]:
    """The test functions docs/testing.md defines, run from the repository root as a user's."""
    page = (ROOT / "docs" / "testing.md").read_text(encoding="utf-8")
    (code,) = re.findall(r"```python\n(.*?)```", page, flags=re.DOTALL)
    monkeypatch.chdir(ROOT)
    namespace: dict[str, Any] = {}
    exec(compile(code, "docs/testing.md", "exec"), namespace)  # noqa: S102 - our own docs page
    return {name: f for name, f in namespace.items() if name.startswith("test_")}


def test_the_users_property_test_from_the_docs_holds(monkeypatch: pytest.MonkeyPatch) -> None:
    tests = page_tests(monkeypatch)
    assert list(tests) == ["test_never_forward_into_a_seen_obstacle"]
    tests["test_never_forward_into_a_seen_obstacle"]()


def test_the_tighter_property_fails_at_the_start_tick_as_the_docs_say() -> None:
    """docs/testing.md: 'never forward after two ticks of obstacle' is broken by Start's 3 s."""
    detector = ROBOT.input("Obstacle_detector")
    failures: list[int] = []

    @settings(max_examples=300, database=None, derandomize=True)
    @given(input_scripts(ROBOT, max_ticks=60), draw_sequences(ROBOT))
    def tighter(script: InputScript, draws: DrawSequence) -> None:
        snapshots = run_script(ROBOT, script, draws)
        for before, now in pairwise(snapshots):
            seen = all(detector.decode(s.raw_inputs["Obstacle_detector"]) for s in (before, now))
            if seen and now.outputs["Left_motor"] == now.outputs["Right_motor"] == "Forward":
                failures.append(now.tick)
                raise AssertionError(script.csv(ROBOT))

    with pytest.raises(AssertionError) as caught:
        tighter()
    assert failures[-1] == 30  # Start -> Move_forward at 3 s, blind to the sensor
    assert str(caught.value) == "t,Obstacle_detector\n0.1,0\n"  # shrunk: seen from tick 1 on


@given(st.data())
def test_input_scripts_use_raw_values_on_ticks_and_end_after_the_last_row(data: st.DataObject
                                                                          ) -> None:
    machine = data.draw(machines())
    script = data.draw(input_scripts(machine, max_ticks=40))
    raw = {i.name: i for i in machine.inputs}
    times = [t for t, _ in script.rows]
    assert times == sorted(set(times))
    for time_ms, values in script.rows:
        assert time_ms % machine.tick_ms == 0
        assert 0 < time_ms <= script.ticks * machine.tick_ms
        assert set(values) == set(raw)
        for name, value in values.items():
            raw[name].decode(value)  # a raw value of the input (in range, for a number)
    assert 1 <= script.ticks <= 40


@given(st.data())
def test_draw_sequences_take_each_sources_declared_values(data: st.DataObject) -> None:
    machine = data.draw(machines())
    draws = data.draw(draw_sequences(machine, max_length=5))
    assert set(draws.values) == {s.name for s in machine.random_sources}
    for source in machine.random_sources:
        assert 1 <= len(draws.values[source.name]) <= 5
        assert set(draws.values[source.name]) <= set(source.values)


def test_a_draw_sequence_cycles_and_each_provider_starts_afresh() -> None:
    (source,) = ROBOT.random_sources
    draws = DrawSequence({source.name: (1, 0, 0)})
    first = draws.provider()
    assert [first.draw(source) for _ in range(4)] == [1, 0, 0, 1]
    assert draws.provider().draw(source) == 1
    assert DrawSequence({}).provider().draw(source) == source.disabled


@given(st.data())
def test_run_script_equals_an_interpreter_on_the_same_providers(data: st.DataObject) -> None:
    machine: Machine = data.draw(machines(variables=True))
    script = data.draw(input_scripts(machine, max_ticks=30))
    draws = data.draw(draw_sequences(machine))
    robot = Interpreter(machine, inputs=ScriptedInputs(script.rows), rng=draws.provider())
    failed: VariableRangeError | None = None
    try:
        snapshots = run_script(machine, script, draws)
    except VariableRangeError as exc:  # S22: both stop at the same tick, with the same error
        failed = exc
    if failed is not None:
        ran: list[Snapshot] = []
        with pytest.raises(VariableRangeError) as caught:
            ran.extend(robot.run(script.ticks))
        assert str(caught.value) == str(failed)
        assert ran[-1].tick == failed.tick - 1
        return
    assert snapshots == list(robot.run(script.ticks))
    # Every tick, or up to the tick that enters a final state (S16).
    last = next((s.tick for s in snapshots if s.final), script.ticks)
    assert [s.tick for s in snapshots] == list(range(last + 1))
    assert run_script(machine, script, draws) == snapshots  # draws start afresh on each call


def test_a_scripts_csv_is_an_input_scenario_the_cli_runs(tmp_path: Path) -> None:
    script = InputScript(((400, {"Obstacle_detector": 0}), (600, {"Obstacle_detector": 1})), 40)
    text = script.csv(ROBOT)
    assert text == "t,Obstacle_detector\n0.4,0\n0.6,1\n"
    scenario = tmp_path / "fail.csv"
    scenario.write_text(text, encoding="utf-8")
    assert ScriptedInputs.from_csv(scenario, ROBOT).read(500) == {"Obstacle_detector": 0}


def test_importing_fsm_engine_does_not_import_hypothesis() -> None:
    probe = "import sys, fsm_engine, fsm_engine.cli; print('hypothesis' in sys.modules)"
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                            check=True, cwd=ROOT)
    assert result.stdout.strip() == "False"


def test_without_hypothesis_the_testing_package_names_the_extra() -> None:
    probe = ("import sys; sys.modules['hypothesis'] = None\n"
             "try:\n    import fsm_engine.testing\nexcept ImportError as exc:\n    print(exc)")
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                            check=True, cwd=ROOT)
    assert "pip install 'robot-fsm-engine[testing]'" in result.stdout


_KINDS: dict[str, Callable[[MachineSpec], bool]] = {
    "an enum encoding that covers only some values":
        lambda s: bool(s.enum_encoding) and {v for _, v in s.enum_encoding} < set(s.enum_values),
    "several raw values for one enum value":
        lambda s: len(s.enum_encoding) > len({v for _, v in s.enum_encoding}),
    "text raw values of an enum": lambda s: any(isinstance(r, str) for r, _ in s.enum_encoding),
    "text raw values of a bool":
        lambda s: any(isinstance(r, str) for _, rows in s.bool_encodings for r, _ in rows),
    "several raw values for one bool value":
        lambda s: any(len(rows) > 2 for _, rows in s.bool_encodings),
    "input names like keywords": lambda s: any(n in ("notX", "AND", "On") for n, _ in s.bools),
    "enum values like keywords": lambda s: bool({"notX", "On", "NOT"} & set(s.enum_values)),
    "state names like keywords": lambda s: any(n in ("On", "yes", "AND") for n, _ in s.states),
    "random values that are names": lambda s: any(isinstance(v, str) for v in s.random_values),
    "self-loops": lambda s: any(a == b for a, b, _ in s.transitions),
    "a value only safe_outputs drives": lambda s: s.safe_motor == "Slow",
    "exclusive_guards": lambda s: s.exclusive_guards,
    "a latched bool (S18)": lambda s: bool(s.latched),
    "a latched bool with two raws that read true":
        lambda s: any(name in s.latched and sum(v for _, v in rows) > 1
                      for name, rows in s.bool_encodings),
    "an edge of a latched bool (S32)":
        lambda s: any(f"{op}({name})" in g for name in s.latched for op in ("rose", "fell")
                      for _, _, g in s.transitions),
}

# What the cross-checks against brute force (tests/test_analysis_properties.py) must meet.
_FINDINGS = ("W415", "E404", "W406", "I416", "W412", "W411")


def test_the_machine_strategies_generate_what_real_files_hold() -> None:
    """Among 400 generated machines of at most 3 states (what the brute-force checks run on)
    each thing real files hold occurs, and so does every finding those checks compare: issue
    #12's enum bug lived where the strategies never went. Every one of them loads."""
    kinds: set[str] = set()
    codes: set[str] = set()

    @settings(max_examples=400, database=None, derandomize=True)
    @given(machine_specs(max_states=3))
    def sweep(spec: MachineSpec) -> None:
        kinds.update(kind for kind, holds in _KINDS.items() if holds(spec))
        codes.update(f.code for f in analyse(load_machine_text(spec.yaml(), "m.yaml")).findings)

    sweep()
    assert sorted(set(_KINDS) - kinds) == []
    assert sorted(set(_FINDINGS) - codes) == []
