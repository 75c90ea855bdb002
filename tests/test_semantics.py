"""Every clause of docs/semantics.md, tested on small machines (clause number in each name)."""

from __future__ import annotations

import dataclasses
import io
import json
import math
import re
from collections.abc import Mapping
from pathlib import Path

import pytest
from gpiozero.pins.mock import MockFactory
from hypothesis import given, settings
from hypothesis import strategies as st

from fsm_engine import (
    Interpreter,
    Machine,
    MachineError,
    ProviderError,
    RunError,
    ScriptError,
    TickInputs,
    initial_snapshot,
    load_machine,
    load_machine_text,
    step,
)
from fsm_engine.analysis import analyse
from fsm_engine.analysis.explore import input_domain
from fsm_engine.cli import main
from fsm_engine.model import RandomSource
from fsm_engine.providers import ScriptedInputs, SeededRandom, SequenceRandom, VirtualClock
from fsm_engine.realtime import RealtimeRunner, TickRecord
from fsm_engine.reference import reference_initial_snapshot, reference_step
from tests.machine_texts import PULSE, TEMPLATE, mealy_text_of, pulse, small_machine
from tests.paths import MACHINES, ROOT


def test_s1_tick_k_is_at_k_times_the_period() -> None:
    interpreter = Interpreter(small_machine([], tick="250ms"))
    times = [snapshot.time_ms for snapshot in interpreter.run(4)]
    assert times == [0, 250, 500, 750, 1000]


def test_s2_tick_0_is_the_initial_state_with_its_outputs_and_nothing_read() -> None:
    reads: list[int] = []

    def inputs(time_ms: int) -> dict[str, int]:
        reads.append(time_ms)
        return {"Button": 1}

    machine = small_machine([("B", "C", "after 0ms")], initial="B")
    interpreter = Interpreter(machine, inputs=inputs)
    assert (interpreter.tick, interpreter.state, interpreter.time_in_state_ms) == (0, "B", 0)
    assert interpreter.outputs == {"Lamp": "On"}
    assert interpreter.raw_inputs == {"Button": 0, "Mode": "Slow"}
    assert interpreter.fired is None
    assert reads == []


def test_s3_time_in_state_advances_one_period_per_tick() -> None:
    interpreter = Interpreter(small_machine([], tick="100ms"))
    seen = []
    for _ in range(3):
        interpreter.step()
        seen.append(interpreter.time_in_state_ms)
    assert seen == [100, 200, 300]
    assert interpreter.time_in_state == pytest.approx(0.3)


def test_s4_inputs_are_read_once_per_tick_at_the_tick_time() -> None:
    reads: list[int] = []

    def inputs(time_ms: int) -> dict[str, int]:
        reads.append(time_ms)
        return {}

    interpreter = Interpreter(small_machine([("A", "B", "Button")]), inputs=inputs)
    for _ in range(3):
        interpreter.step()
    assert reads == [100, 200, 300]


def test_s4_an_input_left_out_keeps_its_previous_raw_value() -> None:
    script = ScriptedInputs([(100, {"Button": 1}), (200, {"Mode": "Fast"})])
    interpreter = Interpreter(small_machine([]), inputs=script)
    interpreter.step()
    assert interpreter.raw_inputs == {"Button": 1, "Mode": "Slow"}
    interpreter.step()
    assert interpreter.raw_inputs == {"Button": 1, "Mode": "Fast"}
    assert interpreter.inputs == {"Button": True, "Mode": "Fast"}


@pytest.mark.parametrize(
    ("returned", "message"),
    [
        ({"Button": 2}, "outside its raw values"),
        ({"Button": True}, "outside its raw values"),
        ({"Buton": 1}, "unknown input 'Buton'"),
        ({"Mode": "fast"}, "outside its raw values"),
    ],
)
def test_s4_a_raw_value_outside_the_domain_or_an_unknown_input_stops_the_run(
    returned: dict[str, object], message: str
) -> None:
    interpreter = Interpreter(small_machine([]), inputs=lambda t: returned)  # type: ignore[arg-type,return-value]
    with pytest.raises(ProviderError, match=message) as caught:
        interpreter.step()
    assert (caught.value.provider, caught.value.tick) == ("inputs", 1)


@pytest.mark.parametrize("returned", [None, 42, ["Button"]])
def test_s4_a_provider_that_returns_no_mapping_stops_the_run(returned: object) -> None:
    interpreter = Interpreter(small_machine([]), inputs=lambda t: returned)  # type: ignore[arg-type,return-value]
    with pytest.raises(ProviderError, match="not a mapping of input names") as caught:
        interpreter.step()
    assert (caught.value.provider, interpreter.tick) == ("inputs", 0)


def test_s5_transitions_are_tried_in_declared_order() -> None:
    machine = small_machine([("A", "C", "Button"), ("A", "B", "Button or Mode == Fast")])
    interpreter = Interpreter(machine, inputs={"Button": 1})
    interpreter.step()
    assert interpreter.state == "C"
    assert interpreter.fired is machine.transitions[0]


def test_s5_and_short_circuits_so_a_random_source_is_not_drawn() -> None:
    draws: list[str] = []

    def rng(source: RandomSource) -> int:
        draws.append(source.name)
        return 1

    machine = small_machine([("A", "B", "Button and Coin == 1")])
    interpreter = Interpreter(machine, inputs={"Button": 0}, rng=rng)
    interpreter.step()
    assert draws == []
    assert interpreter.state == "A"


def test_s5_or_short_circuits_left_to_right() -> None:
    draws: list[str] = []

    def rng(source: RandomSource) -> int:
        draws.append(source.name)
        return 0

    machine = small_machine([("A", "B", "Button or Coin == 1")])
    interpreter = Interpreter(machine, inputs={"Button": 1}, rng=rng)
    interpreter.step()
    assert draws == []
    assert interpreter.state == "B"


def test_s6_firing_resets_time_in_state_and_no_chaining() -> None:
    machine = small_machine([("A", "B", "after 100ms"), ("B", "C", "true")])
    interpreter = Interpreter(machine)
    interpreter.step()
    assert (interpreter.state, interpreter.time_in_state_ms) == ("B", 0)
    interpreter.step()
    assert (interpreter.state, interpreter.time_in_state_ms) == ("C", 0)


def test_s6_no_guard_holds_so_the_state_stays_and_time_keeps_counting() -> None:
    interpreter = Interpreter(small_machine([("A", "B", "Button")]))
    assert [interpreter.step() for _ in range(3)] == [None, None, None]
    assert (interpreter.state, interpreter.time_in_state_ms) == ("A", 300)


def test_s7_outputs_are_those_of_the_current_state() -> None:
    machine = small_machine([("A", "B", "after 200ms")], lamp={"A": "Off", "B": "On", "C": "Off"})
    lamps = [snapshot.outputs["Lamp"] for snapshot in Interpreter(machine).run(3)]
    assert lamps == ["Off", "Off", "On", "On"]


@pytest.mark.parametrize(
    ("duration", "fires_at_tick"),
    [("300ms", 3), ("0.3s", 3), ("250ms", 3), ("301ms", 4), ("0ms", 1), ("100ms", 1)],
)
def test_s8_after_holds_at_the_first_tick_with_time_in_state_at_least_d(
    duration: str, fires_at_tick: int
) -> None:
    interpreter = Interpreter(small_machine([("A", "B", f"after {duration}")]))
    fired_at = next(s.tick for s in interpreter.run(10) if s.fired is not None)
    assert fired_at == fires_at_tick


def test_s8_after_counts_from_the_last_entry() -> None:
    machine = small_machine([("A", "B", "Button"), ("B", "A", "true"), ("A", "C", "after 300ms")])
    script = ScriptedInputs([(100, {"Button": 0}), (200, {"Button": 1}), (300, {"Button": 0})])
    states = [s.state for s in Interpreter(machine, inputs=script).run(8)]
    # Entered A again at tick 3: its 300 ms are up at tick 6, not at tick 3.
    assert states == ["A", "A", "B", "A", "A", "A", "C", "C", "C"]


def test_s9_bool_input_alone_and_negated_read_the_logical_value() -> None:
    machine = small_machine([("A", "B", "not Button"), ("B", "C", "Button")])
    interpreter = Interpreter(machine, inputs={"Button": 0})
    interpreter.step()
    assert interpreter.state == "B"


def test_s9_enum_comparisons_use_logical_values() -> None:
    machine = small_machine([("A", "B", "Mode == Fast"), ("B", "C", "Mode != Fast")])
    script = ScriptedInputs([(100, {"Mode": "Fast"}), (200, {"Mode": "Slow"})])
    states = [s.state for s in Interpreter(machine, inputs=script).run(2)]
    assert states == ["A", "B", "C"]


def test_s10_a_random_source_is_drawn_once_per_tick_and_shared_by_guards() -> None:
    machine = small_machine([("A", "B", "Coin == 1"), ("A", "C", "Coin == 0")])
    rng = SequenceRandom([0, 1])
    interpreter = Interpreter(machine, rng=rng)
    interpreter.step()
    # One draw (0): the first guard read it, the second saw the same value and fired.
    assert interpreter.state == "C"
    assert interpreter.draws == {"Coin": 0}


def test_s10_each_tick_draws_afresh() -> None:
    machine = small_machine([("A", "B", "Coin == 1")])
    interpreter = Interpreter(machine, rng=SequenceRandom([0, 0, 1]))
    draws = [dict(s.draws) for s in interpreter.run(3)]
    assert draws == [{}, {"Coin": 0}, {"Coin": 0}, {"Coin": 1}]
    assert interpreter.state == "B"


def test_s11_the_rng_disabled_gives_the_declared_value() -> None:
    machine = small_machine([("A", "B", "Coin == 0")])
    interpreter = Interpreter(machine)
    interpreter.step()
    assert interpreter.draws == {"Coin": 0}
    assert interpreter.state == "B"


@pytest.mark.parametrize("value", [2, True, "1"])
def test_s11_a_random_value_outside_the_domain_stops_the_run(value: object) -> None:
    machine = small_machine([("A", "B", "Coin == 1")])
    interpreter = Interpreter(machine, rng=lambda source: value)  # type: ignore[arg-type,return-value]
    with pytest.raises(ProviderError, match="not one of") as caught:
        interpreter.step()
    assert caught.value.provider == "random"


def test_s12_a_provider_that_raises_leaves_the_interpreter_at_the_tick_before() -> None:
    calls = 0

    def inputs(time_ms: int) -> dict[str, int]:
        nonlocal calls
        calls += 1
        if calls == 3:
            raise OSError("sensor unplugged")
        return {"Button": 1}

    machine = small_machine([("A", "B", "Button"), ("B", "C", "Mode == Fast")])
    interpreter = Interpreter(machine, inputs=inputs)
    interpreter.step()
    interpreter.step()
    before = interpreter.snapshot
    with pytest.raises(ProviderError, match="sensor unplugged") as caught:
        interpreter.step()
    assert isinstance(caught.value.__cause__, OSError)
    assert interpreter.snapshot == before


def test_s12_a_failed_draw_leaves_inputs_unchanged_too() -> None:
    def rng(source: RandomSource) -> int:
        raise RuntimeError("no entropy")

    machine = small_machine([("A", "B", "Button and Coin == 1")])
    interpreter = Interpreter(machine, inputs=ScriptedInputs([(100, {"Button": 1})]), rng=rng)
    with pytest.raises(ProviderError, match="no entropy"):
        interpreter.step()
    assert interpreter.raw_inputs == {"Button": 0, "Mode": "Slow"}
    assert interpreter.tick == 0


def test_s13_run_n_yields_ticks_0_to_n_and_until_stops_at_the_last_tick_time() -> None:
    ticks = [s.tick for s in Interpreter(small_machine([])).run(3)]
    assert ticks == [0, 1, 2, 3]
    until = [s.time_ms for s in Interpreter(small_machine([])).run(until_ms=350)]
    assert until == [0, 100, 200, 300]


def test_s14_run_sleeps_the_clock_until_each_tick_time() -> None:
    class RecordingClock:
        def __init__(self) -> None:
            self.slept: list[int] = []

        def now_ns(self) -> int:
            return self.slept[-1] if self.slept else 0

        def sleep_until_ns(self, deadline_ns: int) -> None:
            self.slept.append(deadline_ns)

    clock = RecordingClock()
    list(Interpreter(small_machine([]), clock=clock).run(3))
    assert clock.slept == [100_000_000, 200_000_000, 300_000_000]


# -- S16: final states ---------------------------------------------------------------------------

_FINAL = [("A", "B", "Button"), ("B", "C", "after 200ms")]


def test_s16_the_tick_that_enters_a_final_state_is_the_last_tick_of_run() -> None:
    machine = small_machine(_FINAL, final=("C",))
    snapshots = list(Interpreter(machine, inputs={"Button": 1}).run(10))
    assert [(s.tick, s.state, s.final) for s in snapshots] == [
        (0, "A", False), (1, "B", False), (2, "B", False), (3, "C", True)]


def test_s16_stepping_a_final_state_is_a_run_error_and_changes_nothing() -> None:
    machine = small_machine(_FINAL, final=("C",))
    interpreter = Interpreter(machine, inputs={"Button": 1})
    for _ in range(3):
        interpreter.step()
    assert interpreter.finished
    before = interpreter.snapshot
    for attempt in (interpreter.step, lambda: interpreter.step_with({})):
        with pytest.raises(RunError, match="the run has ended: state 'C' is final"):
            attempt()
        assert interpreter.snapshot == before
    with pytest.raises(RunError, match="final"):
        step(machine, before, TickInputs({}, lambda source: 0))
    with pytest.raises(RunError, match="final"):
        reference_step(machine, before, TickInputs({}, lambda source: 0))


def test_s16_an_initial_final_state_ends_the_run_at_tick_0() -> None:
    machine = small_machine([], final=("A",))
    assert [s.tick for s in Interpreter(machine).run(5)] == [0]
    assert initial_snapshot(machine).final
    assert reference_initial_snapshot(machine).final


def test_s16_a_final_state_has_no_transitions_e211() -> None:
    with pytest.raises(MachineError) as caught:
        small_machine([("A", "B", "Button"), ("B", "A", "Button")], final=("B",))
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == "E213"
    assert diagnostic.location.path == ("transitions", 1, "from")


def test_s16_check_does_not_call_a_final_state_a_trap_but_a_dead_end_stays_e403() -> None:
    machine = small_machine([("A", "B", "Button"), ("A", "C", "not Button")], final=("C",))
    codes = [(f.code, f.message) for f in analyse(machine).findings if f.code == "E403"]
    assert codes == [("E403", "state 'B' is a trap: once entered, no transition ever leaves it")]


def test_s16_fsm_engine_run_exits_0_and_the_last_record_and_trace_end_say_final(
        tmp_path: Path) -> None:
    machine = tmp_path / "m.yaml"
    machine.write_text(TEMPLATE.format(
        name="m", tick="100ms", initial="A",
        states="  A: {outputs: {Lamp: Off}}\n  B: {final: true, outputs: {Lamp: On}}",
        transitions="  - {from: A, to: B, guard: 'after 200ms'}"))
    trace = tmp_path / "t.jsonl"
    out, err = io.StringIO(), io.StringIO()
    code = main(["run", str(machine), "--ticks", "50", "--format", "jsonl",
                 "--trace", str(trace)], stdout=out, stderr=err)
    assert code == 0, err.getvalue()
    records = [json.loads(line) for line in out.getvalue().splitlines()]
    assert [r["tick"] for r in records] == [0, 1, 2]
    assert records[-1]["final"] is True
    assert "final" not in records[0]
    lines = [json.loads(line) for line in trace.read_text().splitlines()]
    assert lines[-1] == {"type": "end", "reason": "final"}
    table = io.StringIO()
    assert main(["run", str(machine), "--ticks", "50", "--format", "table"], stdout=table,
                stderr=err) == 0
    assert table.getvalue().rstrip().endswith("final state B: the run ends")


def test_s16_the_realtime_runner_stops_with_reason_final() -> None:
    machine = small_machine(_FINAL, final=("C",))
    written: list[dict[str, str]] = []

    class Lamp:
        def write(self, outputs: Mapping[str, str]) -> None:
            written.append(dict(outputs))

    runner = RealtimeRunner(machine, inputs={"Button": 1}, outputs=[Lamp()],
                            clock=VirtualClock(), threaded_providers=False,
                            safe_outputs={"Lamp": "Off"})
    report = runner.run(100)
    assert (report.reason, report.ticks) == ("final", 3)
    assert written[-2:] == [{"Lamp": "On"}, {"Lamp": "Off"}]  # C's outputs, then the safe ones


# -- S17: number inputs --------------------------------------------------------------------------

SONAR = """\
format: 1
name: sonar
tick: 100ms
initial: Go
inputs:
  Distance: {type: number, unit: cm, range: [0, 400], default: 400}
outputs:
  Motor: {values: [Stop, Slow, Run]}
states:
  Go: {outputs: {Motor: Run}}
  Careful: {outputs: {Motor: Slow}}
  Halt: {outputs: {Motor: Stop}}
transitions:
  - {from: Go, to: Halt, guard: Distance < 20}
  - {from: Go, to: Careful, guard: Distance < 40.5}
  - {from: Careful, to: Go, guard: Distance >= 40.5}
  - {from: Careful, to: Halt, guard: Distance <= 20}
  - {from: Halt, to: Careful, guard: Distance > 25 and Distance != 30}
"""


@pytest.fixture(scope="module")
def sonar() -> Machine:
    return load_machine_text(SONAR, "sonar.yaml")


def test_s17_a_number_input_is_compared_with_constants_in_plain_arithmetic(
        sonar: Machine) -> None:
    readings = [40.5, 40.4999, 20.0, 20, 30, 30.0001, 399.9, 400]
    interpreter = Interpreter(sonar, inputs=ScriptedInputs(
        [(100 * (k + 1), {"Distance": d}) for k, d in enumerate(readings)]))
    states = [s.state for s in interpreter.run(len(readings))]
    assert states == ["Go", "Go", "Careful", "Halt", "Halt", "Halt", "Careful", "Go", "Go"]
    assert interpreter.raw_inputs["Distance"] == 400


@pytest.mark.parametrize("reading", [400.5, -1, float("nan"), float("inf"), -float("inf"),
                                     True, False, "20", None, [20]])
def test_s17_a_reading_outside_the_range_or_not_a_number_stops_the_run(
        sonar: Machine, reading: object) -> None:
    interpreter = Interpreter(sonar, inputs={"Distance": reading})  # type: ignore[dict-item]
    with pytest.raises(ProviderError, match="not a number in its range"):
        interpreter.step()
    assert interpreter.tick == 0
    with pytest.raises(ProviderError):
        reference_step(sonar, reference_initial_snapshot(sonar),
                       TickInputs({"Distance": reading}, lambda source: 0))  # type: ignore[dict-item]


@pytest.mark.parametrize("reading", [0, 0.0, 400, 400.0, 123.456])
def test_s17_the_range_is_closed_and_the_number_is_kept_as_read(
        sonar: Machine, reading: float) -> None:
    interpreter = Interpreter(sonar, inputs={"Distance": reading})
    interpreter.step()
    assert interpreter.raw_inputs["Distance"] == reading
    assert type(interpreter.raw_inputs["Distance"]) is type(reading)
    assert type(interpreter.inputs["Distance"]) is type(reading)


@pytest.mark.parametrize(("cell", "ok"), [("25", 25), ("12.5", 12.5), ("-0", 0), ("400", 400),
                                          ("400.5", None), ("nan", None), ("inf", None),
                                          ("1e2", None), ("0x10", None), ("true", None)])
def test_s17_csv_cells_are_decimal_numbers_in_range(sonar: Machine, cell: str,
                                                    ok: float | None) -> None:
    text = f"t,Distance\n0.1,{cell}\n"
    if ok is None:
        with pytest.raises(ScriptError) as caught:
            ScriptedInputs.from_csv_text(text, sonar, "s.csv")
        (diagnostic,) = caught.value.diagnostics
        assert (diagnostic.code, diagnostic.location.line, diagnostic.location.col) == \
            ("E518", 2, 5)
        assert "a number from 0 to 400 cm" in (diagnostic.hint or "")
    else:
        value = ScriptedInputs.from_csv_text(text, sonar, "s.csv").read(100)["Distance"]
        assert value == ok
        assert type(value) is type(ok)


def test_s17_a_script_keeps_negative_zero_as_read_after_a_row_of_zero(sonar: Machine) -> None:
    """-0.0 equals 0.0 (and hashes alike), but the trace shows the number as it was read."""
    script = ScriptedInputs.from_csv_text("t,Distance\n0.1,0.0\n0.2,5\n0.3,-0.0\n", sonar)
    value = script.read(300)["Distance"]
    assert (value, math.copysign(1.0, value)) == (0.0, -1.0)
    assert math.copysign(1.0, script.read(100)["Distance"]) == 1.0


@pytest.mark.parametrize(("guard", "code"), [
    ("Distance < 500", "E308"), ("Distance == -1", "E308"), ("Distance != 401", "E308"),
    ("Distance >= 0", "E309"), ("Distance < 0", "E309"), ("Distance <= 400", "E309"),
    ("Distance > 400", "E309"), ("Distance", "E304"), ("Distance == Near", "E304"),
])
def test_s17_a_constant_outside_the_range_or_an_always_decided_comparison_is_refused(
        guard: str, code: str) -> None:
    with pytest.raises(MachineError) as caught:
        load_machine_text(SONAR.replace("Distance < 20}", f"{guard}}}"), "sonar.yaml")
    assert [(d.code, d.location.line) for d in caught.value.diagnostics] == [(code, 14)]


def test_s17_traces_record_the_numbers_and_replay_reproduces_the_run(
        tmp_path: Path) -> None:
    machine = tmp_path / "sonar.yaml"
    machine.write_text(SONAR)
    script = tmp_path / "d.csv"
    script.write_text("t,Distance\n0.1,35.25\n0.3,19\n0.6,27.5\n")
    trace = tmp_path / "t.jsonl"
    out, err = io.StringIO(), io.StringIO()
    assert main(["run", str(machine), "--inputs", str(script), "--ticks", "8", "--format",
                 "jsonl", "--trace", str(trace)], stdout=out, stderr=err) == 0, err.getvalue()
    records = [json.loads(line) for line in out.getvalue().splitlines()]
    assert [r["inputs"]["Distance"] for r in records] == [400, 35.25, 35.25, 19, 19, 19, 27.5,
                                                          27.5, 27.5]
    assert [r["state"] for r in records][-1] == "Careful"
    assert main(["replay", str(trace), str(machine)], stdout=io.StringIO(), stderr=err) == 0


def test_s17_check_cuts_the_range_at_the_constants_and_its_witnesses_replay(
        sonar: Machine) -> None:
    (distance,) = sonar.inputs
    domain = input_domain(sonar, distance)
    cuts = [0, 20, 25, 30, 40.5, 400]
    assert list(domain[::2]) == cuts  # each cut point, then one number inside the next piece
    assert all(a < b < c for a, b, c in zip(domain[::2], domain[1::2], domain[2::2],
                                             strict=False))
    assert domain[-2] == 400 or 40.5 < domain[-2] < 400  # the default when it lies there
    report = analyse(sonar)
    assert report.reachable == ("Go", "Careful", "Halt")
    for state in report.reachable:
        witness = report.witness(state)
        script = ScriptedInputs.from_csv_text(witness.csv_text(), sonar, "w.csv")
        interpreter = Interpreter(sonar, inputs=script)
        assert [s.state for s in interpreter.run(witness.ticks)][-1] == state


# -- S18: latched inputs -------------------------------------------------------------------------

LATCHED = """\
format: 1
name: crossing
tick: 100ms
initial: Green
inputs:
  Button: {type: bool, latched: LATCH, default: 0}
  Plain: {type: bool, default: 0}
outputs:
  Lamp: {values: [Green, Red]}
states:
  Green: {outputs: {Lamp: Green}}
  Red: {outputs: {Lamp: Red}}
transitions:
  - {from: Green, to: Red, guard: Button or Plain}
  - {from: Red, to: Green, guard: after 200ms}
"""

# A press of Button from 0.23 s to 0.26 s, between the ticks at 0.2 s and 0.3 s; Plain the same
# at 0.63-0.66 s.
_PRESSES = "t,Button,Plain\n0.23,1,\n0.26,0,\n0.63,,1\n0.66,,0\n"


@pytest.mark.parametrize("latched", [True, False])
def test_s18_a_press_between_two_ticks_counts_for_the_next_tick_only_when_latched(
        latched: bool) -> None:
    machine = load_machine_text(LATCHED.replace("LATCH", str(latched).lower()), "x.yaml")
    script = ScriptedInputs.from_csv_text(_PRESSES, machine, "p.csv")
    snapshots = list(Interpreter(machine, inputs=script).run(9))
    buttons = [s.raw_inputs["Button"] for s in snapshots]
    states = [s.state for s in snapshots]
    if latched:
        assert buttons == [0, 0, 0, 1, 0, 0, 0, 0, 0, 0]  # tick 3 (0.3 s) reads the press
        assert states[3:6] == ["Red", "Red", "Green"]
    else:
        assert buttons == [0] * 10
        assert "Red" not in states
    assert [s.raw_inputs["Plain"] for s in snapshots] == [0] * 10  # never latched


def test_s18_a_press_before_the_first_tick_counts_for_tick_1_and_ticks_see_the_rest() -> None:
    machine = load_machine_text(LATCHED.replace("LATCH", "true"), "x.yaml")
    script = ScriptedInputs.from_csv_text("t,Button\n0,1\n0.05,0\n0.3,1\n0.4,1\n", machine)
    assert [script.read(100 * k)["Button"] for k in range(1, 6)] == [1, 0, 1, 1, 1]


@pytest.mark.parametrize("where", ["enum", "number"])
def test_s18_only_a_bool_input_can_be_latched(where: str) -> None:
    declaration = ("{type: enum, values: [A, B], latched: true, default: A}" if where == "enum"
                   else "{type: number, range: [0, 9], latched: true, default: 0}")
    text = LATCHED.replace("{type: bool, latched: LATCH, default: 0}", declaration).replace(
        "guard: Button or Plain", "guard: Plain")
    with pytest.raises(MachineError) as caught:
        load_machine_text(text, "x.yaml")
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == "E102"
    assert "only a bool input can be latched" in (diagnostic.hint or "")


def test_s18_the_trace_records_what_the_tick_read_and_replays(tmp_path: Path) -> None:
    machine = tmp_path / "x.yaml"
    machine.write_text(LATCHED.replace("LATCH", "true"))
    script = tmp_path / "p.csv"
    script.write_text(_PRESSES)
    trace = tmp_path / "t.jsonl"
    err = io.StringIO()
    assert main(["run", str(machine), "--inputs", str(script), "--ticks", "9", "--format",
                 "jsonl", "--trace", str(trace)], stdout=io.StringIO(), stderr=err) == 0
    ticks = [json.loads(line) for line in trace.read_text().splitlines()[1:-1]]
    assert [t["inputs"]["Button"] for t in ticks][3] == 1
    assert main(["replay", str(trace), str(machine)], stdout=io.StringIO(), stderr=err) == 0


def test_s18_of_several_true_rows_between_two_ticks_the_tick_reads_the_last() -> None:
    text = LATCHED.replace(
        "{type: bool, latched: LATCH, default: 0}",
        "{type: bool, latched: true, default: 0, encoding: [{raw: 0, value: false},"
        " {raw: 1, value: true}, {raw: 2, value: true}]}")
    machine = load_machine_text(text, "x.yaml")
    script = ScriptedInputs.from_csv_text("t,Button\n0.23,1\n0.25,2\n0.27,0\n", machine)
    assert [script.read(100 * k).get("Button", 0) for k in range(1, 5)] == [0, 0, 2, 0]


@settings(max_examples=60)
@given(st.lists(st.tuples(st.integers(0, 1200), st.sampled_from([0, 1])), max_size=12,
                unique_by=lambda row: row[0]))
def test_s18_a_latched_tick_reads_true_when_any_row_since_the_tick_before_was_true(
        rows: list[tuple[int, int]]) -> None:
    """Against the obvious reading of S18: tick k (at k x 100 ms) reads 1 if some row in
    (tick k-1, tick k] (from 0 for tick 1) sets Button to 1, else the script's value then."""
    machine = load_machine_text(LATCHED.replace("LATCH", "true"), "x.yaml")
    rows = sorted(rows)
    text = "t,Button\n" + "".join(f"{t / 1000},{v}\n" for t, v in rows)
    script = ScriptedInputs.from_csv_text(text, machine)
    for k in range(1, 15):
        start, end = (k - 1) * 100, k * 100
        pressed = any(v == 1 and (start < t <= end or (k == 1 and t == 0)) for t, v in rows)
        plain = next((v for t, v in reversed(rows) if t <= end), 0)
        assert script.read(end).get("Button", 0) == (1 if pressed else plain), (k, rows)


# -- S25-S29: Mealy outputs ---------------------------------------------------------------------

MEALY_AVOIDER_SOURCE = MACHINES / "obstacle_avoider.yaml"

def codes_of(text: str) -> list[tuple[str, tuple[object, ...] | None]]:
    with pytest.raises(MachineError) as caught:
        load_machine_text(text, "m.yaml")
    return [(d.code, d.location.path) for d in caught.value.diagnostics]


# -- S25: the kind, and what each kind may carry -------------------------------------------------

def test_s25_a_file_without_kind_is_a_moore_machine() -> None:
    machine = load_machine(MEALY_AVOIDER_SOURCE)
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
    text = MEALY_AVOIDER_SOURCE.read_text(encoding="utf-8").replace(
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
    moore = MEALY_AVOIDER_SOURCE.read_text(encoding="utf-8").replace(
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

    moore = pins_by_tick(load_machine(MEALY_AVOIDER_SOURCE))
    mealy = pins_by_tick(load_machine_text(mealy_text_of(MEALY_AVOIDER_SOURCE), "<mealy>"))
    assert mealy == moore
    assert {pins for _, pins in mealy} >= {(1, 0, 1, 0), (0, 1, 0, 1), (1, 0, 0, 1)}


def test_s28_the_mealy_avoider_simulates_like_the_moore_one() -> None:
    from fsm_engine.sim import DEFAULT_ARENA, load_arena, robot_for, simulate

    moore = load_machine(MEALY_AVOIDER_SOURCE)
    mealy = load_machine_text(mealy_text_of(MEALY_AVOIDER_SOURCE), "<mealy>")
    arena = load_arena(DEFAULT_ARENA)
    first = simulate(moore, arena, robot_for(moore), seconds=40, rng=SeededRandom(2))
    second = simulate(mealy, arena, robot_for(mealy), seconds=40, rng=SeededRandom(2))
    assert second.samples == first.samples
    assert len({round(s.x, 3) for s in second.samples}) > 10  # it really drove


def test_s28_check_counts_transition_and_initial_outputs_as_driven_w411() -> None:
    findings = analyse(pulse()).findings
    unused = sorted(f.message for f in findings if f.code == "W411")
    assert unused == ["output value Right=Rev is never driven by any transition, by "
                      "initial_outputs nor by safe_outputs"]
    mealy_avoider = load_machine_text(mealy_text_of(MEALY_AVOIDER_SOURCE), "<mealy>")
    assert not [f for f in analyse(mealy_avoider).findings if f.code == "W411"]


def test_the_mealy_example_of_docs_format_md_loads_and_turns_as_described() -> None:
    page = (ROOT / "docs" / "format.md").read_text(encoding="utf-8")
    text = next(block for block in re.findall(r"```yaml\n(.*?)```", page, re.S)
                if "kind: mealy" in block)
    machine = load_machine_text(text, "<format.md>")
    snapshots = list(Interpreter(machine, inputs={"Go": 1}).run(21))
    assert dict(snapshots[1].outputs) == {"Left_motor": "Forward", "Right_motor": "Forward"}
    assert dict(snapshots[21].outputs) == {"Left_motor": "Reverse", "Right_motor": "Forward"}


def test_s29_convert_to_moore_splits_states_and_keeps_every_tick() -> None:
    from fsm_engine.convert import split_to_moore
    from fsm_engine.documents import read_yaml_text
    from fsm_engine.loader import load_document

    document = read_yaml_text(PULSE, "pulse.yaml", "machine")
    mealy = load_document(document)
    split = split_to_moore(mealy, document.data, "pulse.yaml")
    moore = load_machine_text(split.text, "<moore>")
    assert [s.name for s in moore.states] == ["Wait__Stop_Stop", "Drive__Fwd_Fwd",
                                              "Drive__Rev_Fwd"]
    go = [1, 1, 1, 1, 1, 0, 1, 1, 1, 1, 1, 1]

    def run(machine: Machine) -> list[tuple[str, dict[str, str], int | None]]:
        def inputs(time_ms: int) -> dict[str, int]:
            return {"Go": go[time_ms // 100 - 1]}

        return [(s.state.split("__")[0], dict(s.outputs), s.tick if s.fired else None)
                for s in Interpreter(machine, inputs=inputs).run(len(go))]

    assert run(moore) == run(mealy)
EDGES = """\
format: 1
name: toggle
tick: 100ms
initial: Off
inputs:
  Button: {type: bool, DEFAULT}
  Dark: {type: bool, default: 1, encoding: [{raw: 0, value: true}, {raw: 1, value: false}]}
outputs:
  Lamp: {values: [Off, On]}
states:
  Off: {outputs: {Lamp: Off}}
  On: {outputs: {Lamp: On}}
  Night: {outputs: {Lamp: On}}
transitions:
  - {from: Off, to: On, guard: rose(Button)}
  - {from: Off, to: Night, guard: rose(Dark)}
  - {from: On, to: Off, guard: rose(Button) or fell(Dark)}
  - {from: Night, to: Off, guard: fell(Dark)}
"""


def _edge_machine(default: str = "default: 0", latched: bool = False) -> Machine:
    text = EDGES.replace("DEFAULT", default + (", latched: true" if latched else ""))
    return load_machine_text(text, "toggle.yaml")


def _three_ways(machine: Machine, rows: list[dict[str, int]]) -> list[str]:
    """The states of ticks 0..n, by the interpreter, the pure step() and the reference, which
    must agree."""
    pulled = Interpreter(machine, inputs=lambda t: rows[t // 100 - 1])
    states = [s.state for s in pulled.run(len(rows))]
    snapshot, reference = initial_snapshot(machine), reference_initial_snapshot(machine)
    pure, slow = [snapshot.state], [reference.state]
    for row in rows:
        snapshot = step(machine, snapshot, TickInputs(row, lambda source: 0))
        reference = reference_step(machine, reference, TickInputs(row, lambda source: 0))
        pure.append(snapshot.state)
        slow.append(reference.state)
    assert states == pure == slow
    return states


def test_s30_rose_holds_at_the_tick_a_bool_input_goes_from_false_to_true() -> None:
    rows = [{"Button": b} for b in (0, 1, 1, 1, 0, 1, 1)]
    # Holding the button toggles once: On at tick 2, Off again only at the next press (6).
    assert _three_ways(_edge_machine(), rows) == [
        "Off", "Off", "On", "On", "On", "On", "Off", "Off"]


def test_s30_at_tick_1_the_value_before_is_the_defaults() -> None:
    assert _three_ways(_edge_machine("default: 0"), [{"Button": 1}])[1] == "On"
    assert _three_ways(_edge_machine("default: 1"), [{"Button": 1}])[1] == "Off"


def test_s30_edges_compare_logical_values_so_an_active_low_input_rises_on_raw_1_to_0() -> None:
    # Dark is active low: raw 1 (its default) is false, raw 0 true.
    states = _three_ways(_edge_machine(), [{"Dark": 1}, {"Dark": 0}, {"Dark": 0}, {"Dark": 1}])
    assert states == ["Off", "Off", "Night", "Night", "Off"]


@pytest.mark.parametrize(("guard", "code"), [
    ("rose(Mode)", "E315"), ("fell(Coin)", "E316"), ("rose(Buton)", "E317")])
def test_s30_only_bool_inputs_have_edges(guard: str, code: str) -> None:
    with pytest.raises(MachineError) as caught:
        small_machine([("A", "B", guard)])
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == code
    if code == "E317":
        assert diagnostic.hint == "did you mean 'Button'?"


def test_s30_an_input_named_like_an_edge_function_is_e225() -> None:
    text = TEMPLATE.format(name="m", tick="100ms", initial="A",
                           states="  A: {outputs: {Lamp: Off}}",
                           transitions="  []").replace("Button:", "fell:")
    with pytest.raises(MachineError) as caught:
        load_machine_text(text.replace("transitions:\n  []", "transitions: []"), "m.yaml")
    assert [d.code for d in caught.value.diagnostics] == ["E225"]


def test_s31_an_edge_lasts_one_tick_and_the_state_it_enters_does_not_see_it() -> None:
    # Off -> On on rose(Button); On -> Off on rose(Button): one press enters On and stays.
    machine = _edge_machine()
    states = _three_ways(machine, [{"Button": 1}] * 5)
    assert states == ["Off", "On", "On", "On", "On", "On"]
    fell = small_machine([("A", "B", "fell(Button)"), ("B", "A", "not fell(Button)")])
    rows = [{"Button": 1}, {"Button": 0}, {"Button": 0}]
    # fell at tick 2 enters B; at tick 3 fell no longer holds, so 'not fell' takes it back.
    assert _three_ways(fell, rows) == ["A", "A", "B", "A"]


def test_s31_an_omitted_input_keeps_its_value_and_has_no_edge() -> None:
    rows: list[dict[str, int]] = [{"Button": 1}, {}, {}, {"Button": 1}, {"Button": 0}, {}]
    # On at tick 1; a press is needed again to go back: none comes (omitted = still 1, then 0).
    assert _three_ways(_edge_machine(), rows) == ["Off", "On", "On", "On", "On", "On", "On"]


def test_s31_a_change_undone_between_two_ticks_is_not_seen() -> None:
    machine = _edge_machine()
    script = ScriptedInputs.from_csv_text("t,Button\n0.13,1\n0.16,0\n", machine)
    assert [s.state for s in Interpreter(machine, inputs=script).run(4)] == ["Off"] * 5


def test_s32_a_latched_press_shorter_than_a_tick_rises_then_falls() -> None:
    machine = load_machine_text(
        EDGES.replace("DEFAULT", "default: 0, latched: true").replace(
            "guard: rose(Button) or fell(Dark)", "guard: fell(Button)"), "toggle.yaml")
    script = ScriptedInputs.from_csv_text("t,Button\n0.13,1\n0.16,0\n", machine)
    snapshots = list(Interpreter(machine, inputs=script).run(4))
    assert [s.raw_inputs["Button"] for s in snapshots] == [0, 0, 1, 0, 0]
    # rose at tick 2 (it reads the latched press), fell at tick 3.
    assert [s.state for s in snapshots] == ["Off", "Off", "On", "Off", "Off"]


def test_s32_a_release_and_press_between_two_true_ticks_is_no_edge() -> None:
    machine = _edge_machine(latched=True)
    script = ScriptedInputs.from_csv_text("t,Button\n0.1,1\n0.13,0\n0.16,1\n", machine)
    # On at tick 1; ticks 1 and 2 both read true, so the release between them is no edge.
    assert [s.state for s in Interpreter(machine, inputs=script).run(3)] == ["Off", "On", "On",
                                                                              "On"]


def test_s33_a_snapshot_is_all_step_needs_the_value_before_is_its_raw_inputs() -> None:
    machine = _edge_machine()
    start = initial_snapshot(machine)
    pressed = step(machine, start, TickInputs({"Button": 1}, lambda source: 0))
    held = dataclasses.replace(start, raw_inputs={"Button": 1, "Dark": 1})
    # The same tick inputs from a snapshot whose Button was already 1: no edge.
    assert pressed.state == "On"
    assert step(machine, held, TickInputs({"Button": 1}, lambda source: 0)).state == "Off"
    assert reference_step(machine, held, TickInputs({"Button": 1}, lambda s: 0)).state == "Off"


def test_s33_a_trace_replays_edges(tmp_path: Path) -> None:
    machine = tmp_path / "toggle.yaml"
    machine.write_text(EDGES.replace("DEFAULT", "default: 0"))
    script = tmp_path / "p.csv"
    script.write_text("t,Button\n0.1,1\n0.3,0\n0.5,1\n")
    trace = tmp_path / "t.jsonl"
    out, err = io.StringIO(), io.StringIO()
    assert main(["run", str(machine), "--inputs", str(script), "--ticks", "6", "--format",
                 "jsonl", "--trace", str(trace)], stdout=out, stderr=err) == 0, err.getvalue()
    states = [json.loads(line)["state"] for line in out.getvalue().splitlines()]
    assert states == ["Off", "On", "On", "On", "On", "Off", "Off"]
    assert main(["replay", str(trace), str(machine)], stdout=io.StringIO(), stderr=err) == 0


def test_s33_check_is_exact_with_edges_and_its_witnesses_replay() -> None:
    machine = small_machine([("A", "B", "rose(Button) and fell(Button)"),
                             ("A", "C", "rose(Button)"), ("C", "A", "fell(Button)"),
                             ("C", "B", "Button and not rose(Button) and after 300ms")])
    report = analyse(machine)
    assert report.reachable == ("A", "B", "C")
    assert [t.index for t in report.dead] == [0]  # never both edges at one tick
    witness = report.witness("B")
    # Into C on the press, then the button held three ticks: no new edge, so C -> B.
    inputs = ScriptedInputs.from_csv_text(witness.csv_text(), machine)
    interpreter = Interpreter(machine, inputs=inputs)
    states = [s.state for s in interpreter.run(witness.ticks)]
    assert states[-1] == "B"
    assert states[1] == "C"
    held = small_machine([("A", "B", "rose(Button)"), ("B", "C", "rose(Button)")])
    # B is entered on a press; C needs another press, so a release in between.
    witness = analyse(held).witness("C")
    buttons = [row[0] for row in witness.rows]
    assert buttons == [1, 0, 1]


def test_s30_diagrams_and_tables_show_edges_as_written() -> None:
    from fsm_engine.export import from_machine, render_dot, render_mermaid, render_plantuml
    from fsm_engine.export.markdown import render_markdown, transition_table

    machine = _edge_machine()
    graph = from_machine(machine)
    for text in (render_mermaid(graph), render_dot(graph), render_plantuml(graph)):
        assert "rose(Button)" in text
        assert "rose(Button) or fell(Dark)" in text
    assert "rose(Button) or fell(Dark)" in render_markdown(transition_table(machine))
