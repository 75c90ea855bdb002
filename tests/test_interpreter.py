"""The interpreter: the spec's robot behaviours, the pure step, and properties of runs."""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys
from collections.abc import Sequence

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fsm_engine import (
    Interpreter,
    Machine,
    Snapshot,
    TickInputs,
    initial_snapshot,
    load_machine,
    load_machine_text,
    step,
)
from fsm_engine.model import RandomSource
from fsm_engine.providers import DisabledRandom, ScriptedInputs, SeededRandom, SequenceRandom
from fsm_engine.reference import reference_initial_snapshot, reference_step
from tests.benchmarks.shipped import ExerciseError, Shipped, exercise, shipped_machines
from tests.paths import ROOT

ROBOT = load_machine(ROOT / "machines" / "obstacle_avoider.yaml")
OBSTACLE, CLEAR = 0, 1


def robot_states(script: Sequence[tuple[float, int]], ticks: int, rng: object = None) -> list[str]:
    inputs = ScriptedInputs([(round(t * 1000), {"Obstacle_detector": raw}) for t, raw in script])
    interpreter = Interpreter(ROBOT, inputs=inputs, rng=rng)  # type: ignore[arg-type]
    return [s.state for s in interpreter.run(ticks)]


def first_tick_in(states: list[str], state: str, after: int = 0) -> int:
    return next(k for k, s in enumerate(states) if s == state and k >= after)


def test_robot_waits_3_seconds_in_start_then_drives_forward() -> None:
    states = robot_states([(0, CLEAR)], 40)
    assert states[:30] == ["Start"] * 30
    assert states[30:] == ["Move_forward"] * 11


def test_robot_stops_half_a_second_backs_half_a_second_then_turns() -> None:
    states = robot_states([(0, CLEAR), (4.0, OBSTACLE), (4.3, CLEAR)], 70)
    assert states[39:41] == ["Move_forward", "Obstacle"]
    assert states[40:45] == ["Obstacle"] * 5
    assert states[45:50] == ["Move_back"] * 5
    assert states[50:55] == ["Turn_right"] * 5  # RNG disabled: Rnd_num_generator = 0
    assert states[55] == "Move_forward"


def test_robot_keeps_turning_while_the_obstacle_persists() -> None:
    states = robot_states([(0, CLEAR), (4.0, OBSTACLE), (7.2, CLEAR)], 80)
    assert states[50:72] == ["Turn_right"] * 22
    assert states[72] == "Move_forward"


def test_the_random_source_picks_the_side() -> None:
    script = [(0.0, CLEAR), (4.0, OBSTACLE), (4.3, CLEAR)]
    assert robot_states(script, 52, SequenceRandom([1]))[50] == "Turn_left"
    assert robot_states(script, 52, SequenceRandom([0]))[50] == "Turn_right"


def test_one_draw_per_visit_to_move_back_at_the_tick_its_time_is_up() -> None:
    draws: list[int] = []

    def rng(source: RandomSource) -> int:
        draws.append(len(draws))
        return 1

    inputs = ScriptedInputs([(0, {"Obstacle_detector": CLEAR}), (4000, {"Obstacle_detector": 0})])
    interpreter = Interpreter(ROBOT, inputs=inputs, rng=rng)
    drawn_at = [s.tick for s in interpreter.run(60) if s.draws]
    assert drawn_at == [50]


def test_initial_snapshot_is_tick_0() -> None:
    snapshot = initial_snapshot(ROBOT)
    assert (snapshot.tick, snapshot.state, snapshot.time_in_state_ms) == (0, "Start", 0)
    assert snapshot.outputs == {"Left_motor": "Stop", "Right_motor": "Stop"}
    assert snapshot.raw_inputs == {"Obstacle_detector": 1}
    assert snapshot.fired is None
    assert Interpreter(ROBOT).snapshot == snapshot


def pure_run(machine: Machine, raws: Sequence[int], rng: SequenceRandom) -> list[Snapshot]:
    snapshots = [initial_snapshot(machine)]
    for k, raw in enumerate(raws, start=1):
        tick_inputs = TickInputs({"Obstacle_detector": raw}, rng.draw)
        assert k == snapshots[-1].tick + 1
        snapshots.append(step(machine, snapshots[-1], tick_inputs))
    return snapshots


raw_scripts = st.lists(st.sampled_from([0, 1]), min_size=1, max_size=120)
draw_lists = st.lists(st.sampled_from([0, 1]), min_size=1, max_size=5)


@given(raw_scripts, draw_lists)
def test_the_pure_step_and_the_interpreter_agree(raws: list[int], draws: list[int]) -> None:
    expected = pure_run(ROBOT, raws, SequenceRandom(draws))
    interpreter = Interpreter(
        ROBOT, inputs=lambda t: {"Obstacle_detector": raws[t // 100 - 1]}, rng=SequenceRandom(draws)
    )
    assert list(interpreter.run(len(raws))) == expected


@given(raw_scripts)
def test_with_the_rng_disabled_a_run_is_a_pure_function_of_its_script(raws: list[int]) -> None:
    """The run equals the reference semantics fed nothing but the script: no hidden state."""
    interpreter = Interpreter(
        ROBOT, rng=DisabledRandom(), inputs=lambda t: {"Obstacle_detector": raws[t // 100 - 1]}
    )
    expected = [reference_initial_snapshot(ROBOT)]
    for raw in raws:
        tick_inputs = TickInputs({"Obstacle_detector": raw}, DisabledRandom().draw)
        expected.append(reference_step(ROBOT, expected[-1], tick_inputs))
    assert list(interpreter.run(len(raws))) == expected


@given(raw_scripts, st.integers(0, 2**32))
def test_outputs_always_equal_the_current_states_row(raws: list[int], seed: int) -> None:
    interpreter = Interpreter(
        ROBOT, rng=SeededRandom(seed), inputs=lambda t: {"Obstacle_detector": raws[t // 100 - 1]}
    )
    for snapshot in interpreter.run(len(raws)):
        assert snapshot.outputs == ROBOT.state(snapshot.state).outputs


@given(st.integers(0, 2**32))
def test_seeded_runs_reproduce(seed: int) -> None:
    script = ScriptedInputs(
        [
            (0, {"Obstacle_detector": 1}),
            (3500, {"Obstacle_detector": 0}),
            (3700, {"Obstacle_detector": 1}),
            (6000, {"Obstacle_detector": 0}),
            (6300, {"Obstacle_detector": 1}),
        ]
    )

    def run() -> list[Snapshot]:
        return list(Interpreter(ROBOT, inputs=script, rng=SeededRandom(seed)).run(100))

    assert run() == run()


def test_a_mutable_mapping_returned_again_is_decoded_again() -> None:
    row = {"Obstacle_detector": 1}
    interpreter = Interpreter(ROBOT, inputs=lambda t: row)
    for _ in range(35):
        interpreter.step()
    assert interpreter.state == "Move_forward"
    row["Obstacle_detector"] = 0
    interpreter.step()
    assert interpreter.state == "Obstacle"


# --- the tick benchmark's shipped-machine rows (tests/benchmarks/bench_tick.py) ---------------
# Run on few ticks so that they cannot rot; no time is asserted (speed is the benchmark's).

SHIPPED = {item.name: item for item in shipped_machines()}


def test_the_tick_benchmark_times_each_shipped_machine_on_a_script_that_exercises_it() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "tests" / "benchmarks" / "bench_tick.py"), "--ticks", "2000",
         "--repeat", "1", "--shipped-only"], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    for name, item in SHIPPED.items():
        states = len(item.machine.states)
        assert re.search(rf"^{name}: \d+ script rows; visits {states}/{states} states",
                         done.stdout, re.MULTILINE), done.stdout
        for row in ("switch (list)", "+ScriptedInputs", "pure step()"):
            assert re.search(rf"^{name} +{re.escape(row)} +\d+ +\d+\.\d\d +\d+\.\d\d +\d+ ",
                             done.stdout, re.MULTILINE), (row, done.stdout)


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_the_tick_benchmark_refuses_a_run_that_leaves_a_state_unvisited(name: str) -> None:
    """5 s reach no obstacle turn and no fault: the benchmark says so instead of timing."""
    item = SHIPPED[name]
    with pytest.raises(ExerciseError, match=rf"^{name}: 50 ticks of its script never visit "):
        exercise(item, item.rows(50), 50, 7)


def _guards_changed(item: Shipped, pattern: str, replacement: str) -> Shipped:
    """``item`` with ``pattern`` replaced in the guards of its machine file."""
    text = (ROOT / "machines" / f"{item.name}.yaml").read_text(encoding="utf-8")
    lines = [re.sub(pattern, replacement, line) if "guard:" in line else line
             for line in text.splitlines()]
    machine = load_machine_text("\n".join(lines), f"{item.name}.yaml")
    return dataclasses.replace(item, machine=machine)


def test_the_tick_benchmark_catches_a_machine_file_its_hand_switch_no_longer_restates() -> None:
    item = _guards_changed(SHIPPED["traffic_light"], r"(not Lamp_fault and after )2s",
                           r"\g<1>3s")  # a longer yellow
    assert item.machine != SHIPPED["traffic_light"].machine, "the change no longer applies"
    with pytest.raises(ExerciseError, match="^traffic_light: the hand switch leaves the machine "
                                            r"at tick \d+: Interpreter \('Yellow'"):
        exercise(item, item.rows(2000), 2000, 7)


def test_the_traffic_light_script_takes_one_path_whether_a_press_is_button_or_rose() -> None:
    """Its presses are read by one tick each, the tick before reading none: the benchmark holds
    whether the machine's guards read ``Button`` or ``rose(Button)`` (S30)."""
    item = SHIPPED["traffic_light"]
    level = _guards_changed(item, r"rose\(Button\)", "Button")
    rose = _guards_changed(item, r"(?<!rose\()\bButton\b", "rose(Button)")
    assert not any("rose(" in t.guard_text for t in level.machine.transitions)
    assert any("rose(Button)" in t.guard_text for t in rose.machine.transitions)
    for variant in (level, rose):
        assert "visits 8/8 states" in exercise(variant, item.rows(2000), 2000, 7)
