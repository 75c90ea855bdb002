"""Clauses S19-S24 of docs/semantics.md: variables and transition actions (clause in each name),
and variables beside edges (S30-S32)."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

from fsm_engine import (
    Interpreter,
    Machine,
    MachineError,
    TickInputs,
    initial_snapshot,
    load_machine_text,
)
from fsm_engine import step as pure_step
from fsm_engine.actions import VariableRangeError
from fsm_engine.analysis import Configuration, analyse
from fsm_engine.cli import main
from fsm_engine.providers import ScriptedInputs, VirtualClock
from fsm_engine.realtime import RealtimeRunner
from fsm_engine.reference import reference_initial_snapshot, reference_step
from fsm_engine.replay import replay
from fsm_engine.trace import read_trace

COUNTER = """\
format: 1
name: counter
tick: 100ms
initial: Idle
inputs:
  Button: {type: bool, default: 0}
variables:
  presses: {range: [0, 3], initial: 1}
  last: {range: [-10, 10], initial: 0}
outputs:
  Lamp: {values: [Off, On]}
safe_outputs: {Lamp: Off}
states:
  Idle: {outputs: {Lamp: Off}}
  Lit: {outputs: {Lamp: On}}
transitions:
  - {from: Idle, to: Lit, guard: Button and presses < 3,
     actions: [last = presses, presses = presses + 1, last = last - presses * 2]}
  - {from: Idle, to: Idle, guard: Button and presses >= 3, actions: presses = presses + 1}
  - {from: Lit, to: Idle, guard: not Button}
"""


def counter() -> object:
    return load_machine_text(COUNTER, "counter.yaml")


def presses(*values: int) -> ScriptedInputs:
    """Button pressed (1) and released (0) at ticks 1, 2, …, as ``values`` say."""
    return ScriptedInputs((k * 100, {"Button": v}) for k, v in enumerate(values, start=1))


def test_s19_variables_start_at_their_initial_value_and_change_only_by_actions() -> None:
    machine = counter()
    interpreter = Interpreter(machine, inputs=presses(0, 0, 0, 1, 1, 1, 0))
    seen = [(s.state, dict(s.variables)) for s in interpreter.run(7)]
    assert seen[0] == ("Idle", {"presses": 1, "last": 0})
    # Ticks where nothing fires, and the transition without actions, leave them alone.
    assert [v for _, v in seen[:4]] == [{"presses": 1, "last": 0}] * 4
    assert seen[4] == ("Lit", {"presses": 2, "last": 1 - 2 * 2})
    assert seen[5] == seen[6] == ("Lit", {"presses": 2, "last": -3})
    assert seen[7] == ("Idle", {"presses": 2, "last": -3})
    assert initial_snapshot(machine).variables == {"presses": 1, "last": 0}


def test_s20_guards_read_the_values_from_before_the_tick_s_actions() -> None:
    text = COUNTER.replace("initial: 1}", "initial: 2}")
    machine = load_machine_text(text)
    interpreter = Interpreter(machine, inputs=presses(1))
    interpreter.step()
    # presses was 2 < 3, so Idle -> Lit fired, though its own action made it 3: the guard was
    # decided first, and the self-loop's 'presses >= 3' was not looked at again.
    assert (interpreter.state, interpreter.variables["presses"]) == ("Lit", 3)
    assert interpreter.fired is not None
    assert interpreter.fired.index == 0


def test_s20_variables_compare_like_numbers_and_constants_are_checked() -> None:
    with pytest.raises(MachineError) as caught:
        load_machine_text(COUNTER.replace("presses < 3,", "presses < 9,"))
    assert [d.code for d in caught.value.diagnostics] == ["E308"]
    with pytest.raises(MachineError) as caught:
        load_machine_text(COUNTER.replace("presses < 3,", "presses < 1.5,"))
    assert [d.code for d in caught.value.diagnostics] == ["E304"]


def test_s21_actions_run_in_order_each_seeing_the_ones_before() -> None:
    machine = counter()
    after = pure_step(machine, initial_snapshot(machine), TickInputs({"Button": 1}, lambda s: 0))
    # last = presses (1); presses = 2; last = last - presses * 2 = 1 - 4.
    assert dict(after.variables) == {"presses": 2, "last": -3}
    reference = reference_step(machine, reference_initial_snapshot(machine),
                               TickInputs({"Button": 1}, lambda s: 0))
    assert reference == after


def test_s21_a_swap_written_in_order_gives_both_the_old_value_of_the_second() -> None:
    text = COUNTER.replace(
        "actions: [last = presses, presses = presses + 1, last = last - presses * 2]",
        "actions: [last = presses, presses = last]").replace("initial: 0}", "initial: 3}")
    machine = load_machine_text(text)
    interpreter = Interpreter(machine, inputs=presses(1))
    interpreter.step()
    assert dict(interpreter.variables) == {"presses": 1, "last": 1}


def test_s21_a_firing_self_loop_runs_its_actions_each_time_and_resets_time_in_state() -> None:
    text = COUNTER.replace("range: [0, 3], initial: 1", "range: [0, 9], initial: 3")
    machine = load_machine_text(text)
    interpreter = Interpreter(machine, inputs=presses(1, 1, 1))
    values = []
    for _ in range(3):
        interpreter.step()
        values.append((interpreter.state, interpreter.variables["presses"],
                       interpreter.time_in_state_ms))
    assert values == [("Idle", 4, 0), ("Idle", 5, 0), ("Idle", 6, 0)]


def test_s22_an_action_leaving_the_range_stops_the_run_and_the_tick_is_not_taken() -> None:
    machine = counter()
    interpreter = Interpreter(machine, inputs=presses(1, 0, 1, 0, 1))
    for _ in range(4):
        interpreter.step()
    before = interpreter.snapshot
    assert dict(before.variables) == {"presses": 3, "last": -4}
    with pytest.raises(VariableRangeError) as caught:
        interpreter.step()
    assert interpreter.snapshot == before  # as S12: nothing changed
    error = caught.value
    assert (error.tick, error.value, error.transition.index) == (5, 4, 1)
    assert str(error) == ("tick 5: E521 transition Idle -> Idle (action 'presses = presses + "
                          "1') would set presses to 4, outside its range [0, 3]")
    # The reference and the pure step agree, and both leave the snapshot before untouched.
    with pytest.raises(VariableRangeError, match="would set presses to 4"):
        reference_step(machine, before, TickInputs({"Button": 1}, lambda s: 0))
    with pytest.raises(VariableRangeError, match="would set presses to 4"):
        pure_step(machine, before, TickInputs({"Button": 1}, lambda s: 0))


def test_s22_the_cli_reports_e521_and_exits_3(tmp_path: Path) -> None:
    (tmp_path / "m.yaml").write_text(COUNTER, encoding="utf-8")
    (tmp_path / "in.csv").write_text("t,Button\n0.1,1\n0.2,0\n0.3,1\n0.4,0\n0.5,1\n",
                                     encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    status = main(["run", str(tmp_path / "m.yaml"), "--inputs", str(tmp_path / "in.csv"),
                   "--until", "1", "--format", "csv"], out, err)
    assert status == 3
    assert "E521 transition Idle -> Idle" in err.getvalue()
    assert out.getvalue().splitlines()[-1].startswith("4,0.4,Idle,")


class Lamp:
    """An actuator that records what it was given."""

    def __init__(self) -> None:
        self.written: list[dict[str, str]] = []

    def write(self, outputs: dict[str, str]) -> None:
        self.written.append(dict(outputs))


def test_s22_the_realtime_runner_drives_the_safe_outputs_and_stops_on_a_range_fault() -> None:
    machine = counter()
    lamp = Lamp()
    rows = presses(1, 0, 1, 0, 1, 0, 1)
    runner = RealtimeRunner(machine, inputs=rows, outputs=[lamp], policy="hold-safe",
                            clock=VirtualClock(), threaded_providers=False)
    report = runner.run(ticks=20)
    assert report.reason == "fault"
    assert [f.kind.value for f in report.faults] == ["variable-range"]
    assert report.faults[0].tick == 5
    assert "would set presses to 4" in report.faults[0].message
    assert lamp.written[-1] == {"Lamp": "Off"}  # the safe outputs, last
    assert lamp.written[-2] == {"Lamp": "Off"}  # and at the faulty tick itself
    assert report.ticks == 5


def test_s23_the_same_inputs_give_the_same_variables() -> None:
    machine = counter()
    script = (1, 0, 1, 1, 0, 0, 0, 0)
    runs = [[dict(s.variables) for s in Interpreter(machine, inputs=presses(*script)).run(8)]
            for _ in range(2)]
    assert runs[0] == runs[1]
    assert runs[0][-1] == {"presses": 3, "last": -4}


def test_s24_snapshots_tables_csv_jsonl_and_traces_carry_the_variables(tmp_path: Path) -> None:
    (tmp_path / "m.yaml").write_text(COUNTER, encoding="utf-8")
    (tmp_path / "in.csv").write_text("t,Button\n0.1,1\n0.2,0\n", encoding="utf-8")
    base = ["run", str(tmp_path / "m.yaml"), "--inputs", str(tmp_path / "in.csv"), "--until",
            "0.2"]
    outputs = {}
    for kind in ("csv", "jsonl", "table"):
        out = io.StringIO()
        assert main([*base, "--format", kind], out, io.StringIO()) == 0
        outputs[kind] = out.getvalue().splitlines()
    assert outputs["csv"][0] == "tick,t,state,Lamp,Button,presses,last,fired"
    assert outputs["csv"][1:] == ["0,0.0,Idle,Off,0,1,0,", "1,0.1,Lit,On,1,2,-3,Idle -> Lit",
                                  "2,0.2,Idle,Off,0,2,-3,Lit -> Idle"]
    records = [json.loads(line) for line in outputs["jsonl"]]
    assert [r["variables"] for r in records] == [{"presses": 1, "last": 0},
                                                 {"presses": 2, "last": -3},
                                                 {"presses": 2, "last": -3}]
    assert list(records[0])[5:7] == ["inputs", "variables"]  # right after the inputs
    assert outputs["table"][0].split() == ["tick", "t", "(s)", "state", "Lamp", "Button",
                                           "presses", "last", "event"]
    assert "Idle -> Lit [Button and presses < 3 / last = presses; presses = presses + 1; " \
           "last = last - presses * 2]" in outputs["table"][2]
    trace = tmp_path / "run.jsonl"
    assert main([*base, "--format", "csv", "--trace", str(trace)], io.StringIO(),
                io.StringIO()) == 0
    assert [t.variables for t in read_trace(trace).ticks] == [r["variables"] for r in records]


def test_s24_a_machine_without_variables_has_none_in_its_records() -> None:
    from fsm_engine.trace import snapshot_record
    plain = "\n".join(line for line in COUNTER.splitlines()
                      if not any(word in line for word in ("presses", "actions", "variables",
                                                           "last:")))
    machine = load_machine_text(plain.replace(
        "transitions:", "transitions:\n  - {from: Idle, to: Lit, guard: Button}"))
    snapshot = initial_snapshot(machine)
    assert snapshot.variables == {}
    assert "variables" not in snapshot_record(snapshot)


def test_s24_replay_compares_the_variables(tmp_path: Path) -> None:
    (tmp_path / "m.yaml").write_text(COUNTER, encoding="utf-8")
    (tmp_path / "in.csv").write_text("t,Button\n0.1,1\n0.2,0\n", encoding="utf-8")
    trace = tmp_path / "run.jsonl"
    assert main(["run", str(tmp_path / "m.yaml"), "--inputs", str(tmp_path / "in.csv"),
                 "--until", "0.5", "--format", "csv", "--trace", str(trace)], io.StringIO(),
                io.StringIO()) == 0
    machine = load_machine_text(COUNTER, str(tmp_path / "m.yaml"))
    assert replay(read_trace(trace), machine).divergence is None
    # The same transitions, a different arithmetic: only the variables tell them apart.
    changed = load_machine_text(COUNTER.replace("last - presses * 2", "last - presses * 3"))
    divergence = replay(read_trace(trace), changed).divergence
    assert divergence is not None
    assert (divergence.tick, divergence.what) == (1, "variables")
    assert divergence.expected == {"presses": 2, "last": -3}
    assert divergence.got == {"presses": 2, "last": -5}


def test_s22_check_finds_the_overflow_and_its_witness_stops_fsm_engine_run_there(
        tmp_path: Path) -> None:
    """E406: `fsm-engine check` names the reachable overflow (presses = 3, then the self-loop
    adds one), and its witness, replayed by `fsm-engine run`, stops at its last tick (E521)."""
    machine_file = tmp_path / "m.yaml"
    machine_file.write_text(COUNTER, encoding="utf-8")
    out = io.StringIO()
    assert main(["check", str(machine_file), "--format", "json", "--witness-dir",
                 str(tmp_path / "w")], out, io.StringIO()) == 1
    findings = [f for f in json.loads(out.getvalue())["findings"] if f["code"] == "E406"]
    assert len(findings) == 1
    assert "Idle -> Idle [Button and presses >= 3 / presses = presses + 1] sets presses to 4" \
        in findings[0]["message"]
    witness = findings[0]["witness"]
    run_out, run_err = io.StringIO(), io.StringIO()
    status = main(["run", str(machine_file), "--inputs", witness["file"], "--rng",
                   witness["rng"], "--ticks", str(witness["ticks"]), "--format", "jsonl"],
                  run_out, run_err)
    assert status == 3
    assert f"tick {witness['ticks']}: E521 transition Idle -> Idle" in run_err.getvalue()
    records = [json.loads(line) for line in run_out.getvalue().splitlines()]
    assert records[-1]["tick"] == witness["ticks"] - 1  # the last tick was not taken
    assert records[-1]["variables"]["presses"] == 3


# -- S19-S22 with S30-S32: counting presses by their rising edges -------------------------------

PRESS_COUNTER = """\
format: 1
name: press_counter
tick: 100ms
initial: Counting
inputs:
  Button: {type: bool, LATCH default: 0}
variables:
  presses: {range: [0, 3], initial: 0}
outputs:
  Lamp: {values: [Off, On]}
states:
  Counting: {outputs: {Lamp: Off}}
  Done: {final: true, outputs: {Lamp: On}}
transitions:
  - {from: Counting, to: Counting, guard: rose(Button) and presses < 2,
     actions: presses = presses + 1}
  - {from: Counting, to: Done, guard: rose(Button) and presses >= 2,
     actions: presses = presses + 1}
"""


def press_counter(latched: bool = False) -> Machine:
    return load_machine_text(PRESS_COUNTER.replace("LATCH", "latched: true," if latched else ""),
                             "press_counter.yaml")


def test_s19_s30_a_held_button_is_one_press_and_the_third_press_ends_the_run() -> None:
    """Held across ticks 1-3, the button rises once (S30, S31): one press. Released at tick 4
    and pressed again at 5, it rises again; the third rise (tick 9) runs the action and
    enters Done, whose entry ends the run (S16, S21)."""
    machine = press_counter()
    script = presses(1, 1, 1, 0, 1, 1, 0, 0, 1, 1, 1)
    seen = [(s.state, s.variables["presses"]) for s in Interpreter(machine, inputs=script).run(11)]
    assert seen == [("Counting", 0), ("Counting", 1), ("Counting", 1), ("Counting", 1),
                    ("Counting", 1), ("Counting", 2), ("Counting", 2), ("Counting", 2),
                    ("Counting", 2), ("Done", 3)]


def test_s19_s32_latched_presses_shorter_than_a_tick_count_once_each() -> None:
    """S18, S32: latched, a press and release between two ticks is one rise at the tick after
    it; two presses between the same two ticks are one reading, so one press."""
    machine = press_counter(latched=True)
    script = ScriptedInputs.from_csv_text(
        "t,Button\n0.12,1\n0.13,0\n0.42,1\n0.44,0\n0.46,1\n0.48,0\n0.71,1\n0.72,0\n", machine)
    seen = [(s.state, s.variables["presses"]) for s in Interpreter(machine, inputs=script).run(9)]
    assert seen == [("Counting", 0), ("Counting", 0), ("Counting", 1), ("Counting", 1),
                    ("Counting", 1), ("Counting", 2), ("Counting", 2), ("Counting", 2),
                    ("Done", 3)]


@pytest.mark.parametrize("latched", [False, True])
def test_s19_s33_check_explores_the_presses_and_the_button_before_exactly(
        tmp_path: Path, latched: bool) -> None:
    """The configurations are (state, ticks in state, (presses, Button at the tick before)):
    exactly the six a run can be in. Counting with 3 presses is not one (the third press
    leaves), nor Done with the button released (it is entered on a rise). Both states are
    reachable, nothing is dead, no action overflows, no guards overlap; the one finding is
    true: the machine waits in Counting while the button does not rise (I416)."""
    machine = press_counter(latched)
    assert analyse(machine).configurations == {
        Configuration("Counting", 0, (0, False)),
        Configuration("Counting", 0, (1, False)), Configuration("Counting", 0, (1, True)),
        Configuration("Counting", 0, (2, False)), Configuration("Counting", 0, (2, True)),
        Configuration("Done", 0, (3, True))}
    path = tmp_path / "press_counter.yaml"
    path.write_text(PRESS_COUNTER.replace("LATCH", "latched: true," if latched else ""),
                    encoding="utf-8")
    out = io.StringIO()
    assert main(["check", str(path), "--format", "json", "--strict"], out, io.StringIO()) == 0
    document = json.loads(out.getvalue())
    assert document["states"] == {"reachable": ["Counting", "Done"], "unreachable": []}
    assert document["transitions"]["dead"] == []
    assert document["overlaps"] == {"rng_disabled": 0, "rng_enabled": 0}
    assert [(f["code"], f["location"]["path"]) for f in document["findings"]] == [
        ("I416", "$.states.Counting")]
