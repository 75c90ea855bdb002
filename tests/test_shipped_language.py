"""The shipped machines that use number inputs, latched inputs, edges and Mealy outputs: they
validate,
check clean, run their scenarios as documented, and the wiring says clearly what it cannot do
yet."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from fsm_engine import Interpreter, Machine, ScriptError, load_machine, load_machine_text
from fsm_engine.analysis import analyse
from fsm_engine.cli import main
from fsm_engine.errors import Severity
from fsm_engine.providers import ScriptedInputs, SeededRandom, SequenceRandom
from fsm_engine.wiring import load_wiring
from tests.paths import ROOT

MACHINES = ROOT / "machines"


def _run(name: str, seconds: int) -> list[tuple[float, str]]:
    machine = load_machine(MACHINES / f"{name}.yaml")
    script = ScriptedInputs.from_csv(MACHINES / "scenarios" / f"{name}.csv", machine)
    changes, last = [], None
    for snapshot in Interpreter(machine, inputs=script).run(until_ms=seconds * 1000):
        if snapshot.state != last:
            changes.append((snapshot.time_ms / 1000, snapshot.state))
            last = snapshot.state
    return changes


@pytest.mark.parametrize("mode", ["enabled", "disabled"])
@pytest.mark.parametrize("path", sorted(MACHINES.glob("*.yaml")), ids=lambda p: p.stem)
def test_every_shipped_machine_checks_clean_without_a_warning(path: Path, mode: str) -> None:
    """Every machines/*.yaml: no error, no warning (`check --strict` exits 0), nothing
    disabled; with the RNG disabled a pure function of its inputs."""
    assert "exclusive_guards: false" not in path.read_text(encoding="utf-8")
    report = analyse(load_machine(path), mode)  # type: ignore[arg-type]
    assert [f for f in report.findings if f.severity is not Severity.INFO] == []
    assert report.deterministic["disabled"] is True
    out, err = io.StringIO(), io.StringIO()
    assert main(["check", str(path), "--strict", "--rng", mode], out, err) == 0, out.getvalue()


def test_the_traffic_light_declares_and_keeps_exclusive_guards() -> None:
    machine = load_machine(MACHINES / "traffic_light.yaml")
    assert machine.exclusive_guards is True
    assert analyse(machine).overlap_count == {"enabled": 0, "disabled": 0}
    page = (ROOT / "docs" / "machines" / "traffic_light.md").read_text(encoding="utf-8")
    assert "Guards: declared exclusive (`exclusive_guards: true`)" in page


@pytest.mark.parametrize("name", ["sonar_avoider", "traffic_light", "mealy_avoider"])
def test_the_machine_checks_without_errors_and_is_deterministic(name: str) -> None:
    report = analyse(load_machine(MACHINES / f"{name}.yaml"))
    assert not [f for f in report.findings if f.severity is Severity.ERROR]
    assert report.unreachable == ()
    assert report.deterministic["disabled"] is True
    assert report.overlap_count == {"enabled": 0, "disabled": 0}


def test_the_sonar_avoider_slows_under_40_cm_and_turns_under_20_cm() -> None:
    assert _run("sonar_avoider", 10) == [
        (0.0, "Start"), (3.0, "Move_forward"), (4.5, "Slow_down"), (5.0, "Obstacle"),
        (5.5, "Move_back"), (6.0, "Turn_right"), (6.5, "Move_forward")]


def test_the_traffic_light_remembers_a_press_shorter_than_a_tick() -> None:
    changes = _run("traffic_light", 30)
    assert changes[:3] == [(0.0, "Green_min"), (2.1, "Green_asked"), (7.1, "Yellow")]
    assert (10.1, "Walk") in changes
    assert (20.0, "Fault") in changes
    assert (23.0, "All_red") in changes


def _walks(script: str, seconds: int) -> list[float]:
    """The times (s) the traffic light lets the walkers walk, on the Button column ``script``."""
    machine = load_machine(MACHINES / "traffic_light.yaml")
    inputs = ScriptedInputs.from_csv_text("t,Button,Lamp_fault\n" + script, machine)
    walks, last = [], None
    for snapshot in Interpreter(machine, inputs=inputs).run(until_ms=seconds * 1000):
        if snapshot.state == "Walk" != last:
            walks.append(snapshot.time_ms / 1000)
        last = snapshot.state
    return walks


def test_the_traffic_light_gives_a_held_button_one_crossing() -> None:
    """S30: the request is rose(Button), so a button held down (or stuck) for a minute asks
    once; Green then waits for a new press however long the button stays down."""
    assert _walks("0,0,0\n1.0,1,\n", 60) == [9.0]
    assert _walks("0,1,0\n", 60) == [8.1]  # down from the start: its edge is at tick 1


def test_the_traffic_light_gives_a_released_and_pressed_button_another_crossing() -> None:
    """A release then a new press is a new edge: from Green (the first 5 s are long over) it
    goes straight to Yellow."""
    assert _walks("0,0,0\n1.0,1,\n30.0,0,\n40.0,1,\n", 60) == [9.0, 43.0]


def test_the_traffic_light_sees_a_latched_press_shorter_than_a_tick_as_an_edge() -> None:
    """S32: the press between 30.13 s and 30.16 s is read by the tick at 30.2 s, whose rose()
    holds, though no tick saw the button down in the script; a second one, in Green, gives a
    second crossing, each press one."""
    assert _walks("0,0,0\n2.03,1,\n2.06,0,\n30.13,1,\n30.16,0,\n", 60) == [10.1, 33.2]


def test_a_number_input_cannot_be_wired_to_a_digital_pin(tmp_path: Path) -> None:
    wiring = tmp_path / "w.yaml"
    actions = ("pwm: false, actions: {Forward: forward, Slow: forward, Reverse: backward, "
               "Stop: stop}")
    wiring.write_text(
        "format: 1\nmachine: sonar_avoider\ninputs:\n  Distance: {pin: 17}\noutputs:\n"
        f"  Left_motor: {{motor: {{forward: 5, backward: 6}}, {actions}}}\n"
        f"  Right_motor: {{motor: {{forward: 13, backward: 19}}, {actions}}}\n")
    machine = load_machine(MACHINES / "sonar_avoider.yaml")
    with pytest.raises(ScriptError) as caught:
        load_wiring(wiring, machine)
    (problem,) = caught.value.diagnostics
    assert problem.code == "E617"
    assert "is a number input; a digital pin reads 0 or 1" in problem.message


def _spec_and_mealy() -> tuple[Machine, Machine]:
    return (load_machine(MACHINES / "obstacle_avoider.yaml"),
            load_machine(MACHINES / "mealy_avoider.yaml"))


def test_the_mealy_avoider_drives_the_motors_as_the_spec_machine_does() -> None:
    """One Turn state, its direction an output of the transition into it (S27): on the
    scenario and on draws that turn both ways, the motors follow the spec's machine."""
    spec, mealy = _spec_and_mealy()
    assert len(mealy.states) == len(spec.states) - 1
    for draws in ([0], [1], [1, 0, 0, 1]):
        runs = []
        for machine in (spec, mealy):
            script = ScriptedInputs.from_csv(MACHINES / "scenarios" / "obstacle_avoider.csv",
                                             machine)
            runs.append([dict(s.outputs) for s in Interpreter(
                machine, inputs=script, rng=SequenceRandom(draws)).run(400)])
        assert runs[1] == runs[0]
        assert {"Left_motor": "Reverse", "Right_motor": "Forward"} in runs[1] or draws == [0]


def test_the_mealy_avoider_converts_back_to_the_spec_machines_states() -> None:
    from fsm_engine.convert import split_to_moore
    from fsm_engine.documents import read_yaml_file
    from fsm_engine.loader import load_document

    document = read_yaml_file(MACHINES / "mealy_avoider.yaml", "machine")
    split = split_to_moore(load_document(document), document.data, "machines/mealy_avoider.yaml")
    spec = load_machine(MACHINES / "obstacle_avoider.yaml")
    moore = load_machine_text(split.text, "<converted>")
    # The spec's six states, each with its outputs: Turn split into the two turns.
    assert sorted(tuple(s.outputs.values()) for s in moore.states) == sorted(
        tuple(s.outputs.values()) for s in spec.states)
    assert len(moore.states) == len(spec.states)
    assert {s.name for s in moore.states} >= {"Turn__Reverse_Forward", "Turn__Forward_Reverse"}


def test_the_mealy_avoider_simulates_like_the_spec_machine() -> None:
    from fsm_engine.sim import DEFAULT_ARENA, load_arena, robot_for, simulate

    spec, mealy = _spec_and_mealy()
    arena = load_arena(DEFAULT_ARENA)
    first = simulate(spec, arena, robot_for(spec), seconds=60, rng=SeededRandom(1))
    second = simulate(mealy, arena, robot_for(mealy), seconds=60, rng=SeededRandom(1))
    assert [(s.x, s.y, s.heading) for s in second.samples] == [
        (s.x, s.y, s.heading) for s in first.samples]
