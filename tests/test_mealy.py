"""Mealy machines (docs/semantics.md S25-S29): loading, the tick, traces, replay and the
consumers that drive outputs (real-time runner, GPIO wiring, simulation)."""

from __future__ import annotations

import io
import json
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pytest
import yaml
from gpiozero.pins.mock import MockFactory

from fsm_engine import (
    Interpreter,
    Machine,
    MachineError,
    ProviderError,
    TickInputs,
    initial_snapshot,
    load_machine,
    load_machine_text,
    step,
)
from fsm_engine.analysis import analyse
from fsm_engine.cli import main
from fsm_engine.providers import SeededRandom, VirtualClock
from fsm_engine.realtime import RealtimeRunner, TickRecord
from fsm_engine.reference import reference_initial_snapshot, reference_step

ROOT = Path(__file__).resolve().parents[1]
AVOIDER = ROOT / "machines" / "obstacle_avoider.yaml"

PULSE = """\
format: 1
name: pulse
kind: mealy
tick: 100ms
initial: Wait
inputs:
  Go: {type: bool, default: 0}
outputs:
  Left: {values: [Stop, Fwd, Rev]}
  Right: {values: [Stop, Fwd, Rev]}
initial_outputs: {Left: Stop, Right: Stop}
states:
  Wait: {}
  Drive: {}
transitions:
  - {from: Wait, to: Drive, guard: Go, outputs: {Left: Fwd, Right: Fwd}}
  - {from: Drive, to: Drive, guard: after 300ms, outputs: {Left: Rev}}
  - {from: Drive, to: Wait, guard: not Go, outputs: {Right: Stop, Left: Stop}}
"""


def pulse() -> Machine:
    return load_machine_text(PULSE, "<pulse>")


def mealy_text_of(path: Path) -> str:
    """A Moore machine file rewritten as the Mealy machine that behaves the same: each
    transition sets every output of its target, and the initial outputs are the initial
    state's (S26, S27). JSON, which is YAML."""
    data: dict[str, Any] = yaml.safe_load(path.read_text(encoding="utf-8"))
    states = data["states"]
    data["kind"] = "mealy"
    data["initial_outputs"] = states[data["initial"]]["outputs"]
    for transition in data["transitions"]:
        transition["outputs"] = states[transition["to"]]["outputs"]
    data["states"] = {name: {k: v for k, v in state.items() if k != "outputs"}
                      for name, state in states.items()}
    return json.dumps(data, indent=1)


def codes_of(text: str) -> list[tuple[str, tuple[object, ...] | None]]:
    with pytest.raises(MachineError) as caught:
        load_machine_text(text, "m.yaml")
    return [(d.code, d.location.path) for d in caught.value.diagnostics]


# -- S25: the kind, and what each kind may carry -------------------------------------------------

def test_s25_a_file_without_kind_is_a_moore_machine() -> None:
    machine = load_machine(AVOIDER)
    assert (machine.kind, machine.is_mealy, machine.initial_outputs) == ("moore", False, None)
    assert all(not t.outputs for t in machine.transitions)


def test_s25_a_mealy_machine_keeps_transition_outputs_in_declared_output_order() -> None:
    machine = pulse()
    assert machine.kind == "mealy"
    assert machine.is_mealy
    assert all(not s.outputs for s in machine.states)
    back = machine.transitions[2]
    assert list(back.outputs.items()) == [("Left", "Stop"), ("Right", "Stop")]  # file: Right 1st
    assert dict(machine.transitions[1].outputs) == {"Left": "Rev"}


def test_s25_a_mealy_state_with_outputs_is_e220_with_position_and_hint() -> None:
    text = PULSE.replace("  Wait: {}", "  Wait: {outputs: {Left: Stop, Right: Stop}}")
    with pytest.raises(MachineError) as caught:
        load_machine_text(text, "m.yaml")
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == "E220"
    assert (diagnostic.location.line, diagnostic.location.col) == (13, 10)
    assert "Wait" in diagnostic.message
    assert "transitions" in (diagnostic.hint or "")


def test_s25_a_moore_transition_with_outputs_is_e221() -> None:
    text = AVOIDER.read_text(encoding="utf-8").replace(
        "guard: after 3s}", "guard: after 3s, outputs: {Left_motor: Forward}}")
    with pytest.raises(MachineError) as caught:
        load_machine_text(text, "m.yaml")
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == "E221"
    assert diagnostic.location.path == ("transitions", 0, "outputs")
    assert "Start -> Move_forward" in diagnostic.message
    assert "kind: mealy" in (diagnostic.hint or "")


def test_s25_missing_initial_outputs_is_e222_and_moore_initial_outputs_e223() -> None:
    without = PULSE.replace("initial_outputs: {Left: Stop, Right: Stop}\n", "")
    assert codes_of(without) == [("E222", ("kind",))]
    moore = AVOIDER.read_text(encoding="utf-8").replace(
        "safe_outputs:", "initial_outputs: {Left_motor: Stop, Right_motor: Stop}\nsafe_outputs:")
    assert codes_of(moore) == [("E223", ("initial_outputs",))]


def test_s25_transition_and_initial_outputs_are_checked_against_the_declared_outputs() -> None:
    text = (PULSE.replace("outputs: {Left: Rev}", "outputs: {Left: Revv, Horn: Loud}")
            .replace("initial_outputs: {Left: Stop, Right: Stop}", "initial_outputs: {Left: Stop}"))
    with pytest.raises(MachineError) as caught:
        load_machine_text(text, "m.yaml")
    found = {(d.code, d.location.path): d for d in caught.value.diagnostics}
    assert set(found) == {("E204", ("initial_outputs",)),
                          ("E203", ("transitions", 1, "outputs", "Left")),
                          ("E202", ("transitions", 1, "outputs", "Horn"))}
    assert found[("E203", ("transitions", 1, "outputs", "Left"))].hint == "did you mean 'Rev'?"
    rendered = str(caught.value)
    assert re.search(r"m\.yaml:\d+:\d+: E203", rendered)


def test_s25_a_mealy_transition_need_set_no_output_and_the_schema_knows_kind() -> None:
    text = PULSE.replace("outputs: {Left: Rev}", "outputs: {}")
    assert dict(load_machine_text(text).transitions[1].outputs) == {}
    assert codes_of(PULSE.replace("kind: mealy", "kind: melay"))[0][0] == "E104"


# -- S26: tick 0 ---------------------------------------------------------------------------------

def test_s26_tick_0_outputs_are_the_initial_outputs_on_every_entry() -> None:
    machine = pulse()
    expected = {"Left": "Stop", "Right": "Stop"}
    assert dict(Interpreter(machine).outputs) == expected
    assert dict(Interpreter(machine).snapshot.outputs) == expected
    assert dict(initial_snapshot(machine).outputs) == expected
    assert dict(reference_initial_snapshot(machine).outputs) == expected


# -- S27, S28: a transition sets what it names; everything else holds -----------------------------

def _outputs_by_tick(machine: Machine, go: Mapping[int, int], ticks: int) -> list[tuple[str, str]]:
    def inputs(time_ms: int) -> dict[str, int]:
        return {"Go": go.get(time_ms // machine.tick_ms, 1)}

    return [(s.outputs["Left"], s.outputs["Right"])
            for s in Interpreter(machine, inputs=inputs).run(ticks)]


def test_s27_a_transition_sets_the_outputs_it_names_and_the_others_hold() -> None:
    got = _outputs_by_tick(pulse(), {6: 0, 7: 0}, 7)
    assert got == [("Stop", "Stop"),  # tick 0: initial outputs
                   ("Fwd", "Fwd"),  # tick 1: Wait -> Drive sets both
                   ("Fwd", "Fwd"), ("Fwd", "Fwd"),
                   ("Rev", "Fwd"),  # tick 4: the self-loop sets Left only; Right holds Fwd
                   ("Rev", "Fwd"),
                   ("Stop", "Stop"),  # tick 6: not Go, back to Wait
                   ("Stop", "Stop")]  # tick 7: no transition fires, every output holds


def test_s27_a_self_loop_sets_its_outputs_each_time_it_fires_and_restarts_time() -> None:
    machine = pulse()
    snapshots = list(Interpreter(machine, inputs={"Go": 1}).run(10))
    loops = [s.tick for s in snapshots if s.fired is not None and s.fired.source == s.fired.target]
    assert loops == [4, 7, 10]  # after 300ms, restarted by each firing
    assert all(s.outputs["Left"] == "Rev" for s in snapshots[4:])


def test_s28_outputs_depend_on_the_path_not_on_the_state() -> None:
    machine = pulse()
    first = _outputs_by_tick(machine, {1: 1}, 2)  # Drive, just entered
    later = _outputs_by_tick(machine, {}, 5)  # Drive, after the self-loop
    assert first[-1] == ("Fwd", "Fwd")
    assert later[-1] == ("Rev", "Fwd")


def test_s28_a_refused_tick_changes_no_output() -> None:
    machine = pulse()
    interpreter = Interpreter(machine, inputs={"Go": 1})
    for _ in range(4):
        interpreter.step()
    before = interpreter.snapshot
    with pytest.raises(ProviderError):
        interpreter.step_with({"Go": 5})
    assert interpreter.snapshot == before
    assert dict(interpreter.outputs) == {"Left": "Rev",
                                                                            "Right": "Fwd"}


def test_s28_the_pure_step_and_the_reference_hold_outputs_alike() -> None:
    machine = pulse()
    pure, reference = initial_snapshot(machine), reference_initial_snapshot(machine)
    for k in range(1, 12):
        tick = TickInputs({"Go": 0 if k in (6, 9) else 1}, lambda source: 0)
        pure, reference = step(machine, pure, tick), reference_step(machine, reference, tick)
        assert pure == reference
        assert dict(pure.outputs) == dict(reference.outputs)


def test_s28_run_jsonl_carries_the_held_outputs_and_replay_accepts_the_trace(
        tmp_path: Path) -> None:
    machine = tmp_path / "pulse.yaml"
    machine.write_text(PULSE, encoding="utf-8")
    script = tmp_path / "in.csv"
    script.write_text("t,Go\n0,0\n0.1,1\n0.9,0\n", encoding="utf-8")
    trace = tmp_path / "t.jsonl"
    out, err = io.StringIO(), io.StringIO()
    assert main(["run", str(machine), "--inputs", str(script), "--ticks", "10",
                 "--format", "jsonl", "--trace", str(trace)], out, err) == 0, err.getvalue()
    records = [json.loads(line) for line in out.getvalue().splitlines()]
    assert [r["outputs"]["Left"] for r in records] == [
        "Stop", "Fwd", "Fwd", "Fwd", "Rev", "Rev", "Rev", "Rev", "Rev", "Stop", "Stop"]
    assert records[5]["outputs"] == {"Left": "Rev", "Right": "Fwd"}
    out, err = io.StringIO(), io.StringIO()
    assert main(["replay", str(trace), str(machine)], out, err) == 0, err.getvalue()
    # A trace whose held outputs were written wrong is caught by replay.
    lines = trace.read_text(encoding="utf-8").splitlines()
    broken = [line.replace('"Right":"Fwd"', '"Right":"Rev"', 1) if '"tick":5' in line else line
              for line in lines]
    assert broken != lines
    trace.write_text("\n".join(broken) + "\n", encoding="utf-8")
    assert main(["replay", str(trace), str(machine)], io.StringIO(), io.StringIO()) == 1


def test_s28_the_run_table_shows_the_held_outputs(tmp_path: Path) -> None:
    machine = tmp_path / "pulse.yaml"
    machine.write_text(PULSE, encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    assert main(["run", str(machine), "--ticks", "0", "--format", "csv"], out, err) == 0, \
        err.getvalue()
    header, first = out.getvalue().splitlines()[:2]
    assert "Left" in header.split(",")
    assert first.split(",")[header.split(",").index("Left")] \
        == "Stop"


# -- S28: the consumers that drive outputs ---------------------------------------------------------

def test_s28_the_realtime_runner_drives_the_held_outputs_then_the_safe_ones() -> None:
    machine = pulse()
    written: list[tuple[str, str]] = []

    class Motors:
        def write(self, outputs: Mapping[str, str]) -> None:
            written.append((outputs["Left"], outputs["Right"]))

    runner = RealtimeRunner(machine, inputs={"Go": 1}, outputs=[Motors()], clock=VirtualClock(),
                            threaded_providers=False, safe_outputs={"Left": "Stop",
                                                                    "Right": "Stop"})
    runner.run(5)
    assert written[:6] == [("Stop", "Stop"), ("Fwd", "Fwd"), ("Fwd", "Fwd"), ("Fwd", "Fwd"),
                           ("Rev", "Fwd"), ("Rev", "Fwd")]  # ticks 0-5: the held outputs
    assert written[-1] == ("Stop", "Stop")  # the end of the run: the safe outputs


def test_s28_without_safe_outputs_the_realtime_cli_falls_back_to_initial_outputs(
        tmp_path: Path) -> None:
    machine = tmp_path / "pulse.yaml"
    machine.write_text(PULSE, encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    assert main(["run", str(machine), "--realtime", "--ticks", "2"], out, err) == 0, \
        err.getvalue()
    assert "using the initial_outputs (Stop, Stop) as safe" in err.getvalue()


def test_s28_the_mealy_avoider_drives_mock_gpio_motors_like_the_moore_one() -> None:
    from fsm_engine.gpio import GpioInputs, GpioOutputs
    from fsm_engine.wiring import load_wiring

    wiring_file = ROOT / "machines" / "wiring" / "obstacle_avoider.wiring.yaml"

    def pins_by_tick(machine: Machine) -> list[tuple[str, tuple[int, ...]]]:
        factory = MockFactory()
        try:
            wiring = load_wiring(wiring_file, machine)
            inputs, outputs = GpioInputs(wiring, factory), GpioOutputs(wiring, factory)
            seen: list[tuple[str, tuple[int, ...]]] = []

            def on_tick(record: TickRecord) -> None:
                seen.append((record.snapshot.state, tuple(
                    int(factory.pin(p).state) for p in (5, 6, 13, 19))))
                if record.tick == 35:
                    factory.pin(17).drive_low()
                if record.tick == 40:
                    factory.pin(17).drive_high()

            runner = RealtimeRunner(machine, inputs=inputs, outputs=[outputs],
                                    clock=VirtualClock(), threaded_providers=False,
                                    on_tick=on_tick)
            runner.run(55)
            inputs.close()
            outputs.close()
            return seen
        finally:
            factory.reset()

    moore = pins_by_tick(load_machine(AVOIDER))
    mealy = pins_by_tick(load_machine_text(mealy_text_of(AVOIDER), "<mealy>"))
    assert mealy == moore
    assert {pins for _, pins in mealy} >= {(1, 0, 1, 0), (0, 1, 0, 1), (1, 0, 0, 1)}


def test_s28_the_mealy_avoider_simulates_like_the_moore_one() -> None:
    from fsm_engine.sim import DEFAULT_ARENA, load_arena, robot_for, simulate

    moore = load_machine(AVOIDER)
    mealy = load_machine_text(mealy_text_of(AVOIDER), "<mealy>")
    arena = load_arena(DEFAULT_ARENA)
    first = simulate(moore, arena, robot_for(moore), seconds=40, rng=SeededRandom(2))
    second = simulate(mealy, arena, robot_for(mealy), seconds=40, rng=SeededRandom(2))
    assert second.samples == first.samples
    assert len({round(s.x, 3) for s in second.samples}) > 10  # it really drove


def test_s28_check_counts_transition_and_initial_outputs_as_driven_w411() -> None:
    findings = analyse(pulse()).findings
    unused = sorted(f.message for f in findings if f.code == "W411")
    assert unused == ["output value Right=Rev is never driven by any transition nor by "
                      "initial_outputs"]
    mealy_avoider = load_machine_text(mealy_text_of(AVOIDER), "<mealy>")
    assert not [f for f in analyse(mealy_avoider).findings if f.code == "W411"]


def test_the_mealy_example_of_docs_format_md_loads_and_turns_as_described() -> None:
    page = (ROOT / "docs" / "format.md").read_text(encoding="utf-8")
    text = next(block for block in re.findall(r"```yaml\n(.*?)```", page, re.S)
                if "kind: mealy" in block)
    machine = load_machine_text(text, "<format.md>")
    snapshots = list(Interpreter(machine, inputs={"Go": 1}).run(21))
    assert dict(snapshots[1].outputs) == {"Left_motor": "Forward", "Right_motor": "Forward"}
    assert dict(snapshots[21].outputs) == {"Left_motor": "Reverse", "Right_motor": "Forward"}
