"""Differential tests: generated C and generated Python print exactly the JSON Lines of
``fsm-engine run --format jsonl``, for the shipped machines and for generated ones.

The C runs through tests/c/harness.h, compiled with gcc -std=c99 -Wall -Wextra -Werror
-pedantic (a failure, not a skip, when gcc is missing). Many machines share one
gcc call: the machine has few cores.
"""

from __future__ import annotations

import dataclasses
import io
import subprocess
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from fsm_engine import load_machine, load_machine_text
from fsm_engine.cli import main
from tests.generate_strategies import Case, cases
from tests.generate_tools import (
    build_c_harness,
    c_trace,
    interpreter_trace,
    load_module,
    machine_trace,
    python_trace,
    write_python,
)
from tests.paths import MACHINES, SHIPPED_MACHINES

SCENARIOS = sorted((MACHINES / "scenarios").glob("*.csv"))
SEQUENCES = ("disabled", "sequence:1", "sequence:0,1", "sequence:1,1,0", "sequence:0,0,1,0,1,1")


def _scenarios(machine_file: Path) -> list[Path]:
    return [s for s in SCENARIOS if s.stem.startswith(machine_file.stem)]


def test_every_shipped_machine_is_tested_with_every_feature_it_shows() -> None:
    """The robot, a number input (sonar_avoider, S17) and a latched input read as an edge
    (traffic_light, S18, S30) are all among the machines below: every shipped machine
    generates."""
    from fsm_engine.expr.ast import edge_names

    machines = {path.stem: load_machine(str(path)) for path in SHIPPED_MACHINES}
    assert "obstacle_avoider" in machines
    assert any(item.range is not None for m in machines.values() for item in m.inputs)
    assert any(item.latched for m in machines.values() for item in m.inputs)
    assert any(edge_names(t.guard) for m in machines.values() for t in m.transitions)


@pytest.mark.parametrize("machine_file", SHIPPED_MACHINES, ids=lambda p: p.stem)
def test_shipped_machines_give_the_interpreters_trace(machine_file: Path, tmp_path: Path) -> None:
    """Every shipped machine x its scenarios x draw sequences: C, Python and the
    interpreter print byte-identical traces (the robot turns both ways on these draws)."""
    machine = load_machine(str(machine_file))
    binary = build_c_harness([("shipped", machine)], tmp_path)
    module = load_module(write_python(machine, "shipped_py", tmp_path))
    scenarios = _scenarios(machine_file)
    assert scenarios, "every shipped machine has a scenario"
    runs = 0
    for scenario in scenarios:
        for rng in SEQUENCES:
            expected = interpreter_trace(machine_file, scenario, 200, rng)
            assert expected[0].count("\n") == 201
            assert c_trace(binary, "shipped", scenario, 200, rng) == expected
            assert python_trace(module, machine, scenario, 200, rng) == expected
            runs += 1
    assert runs >= len(SEQUENCES)


def test_a_bad_draw_stops_both_at_the_same_tick(obstacle_avoider_path: Path,
                                                tmp_path: Path) -> None:
    """A draw outside the source's values stops the run (exit 3) after the same ticks."""
    machine = load_machine(str(obstacle_avoider_path))
    binary = build_c_harness([("bad", machine)], tmp_path)
    module = load_module(write_python(machine, "bad_py", tmp_path))
    scenario = _scenarios(obstacle_avoider_path)[0]
    # The interpreter itself: `fsm-engine run` refuses a value of no source before tick 0.
    expected = machine_trace(machine, scenario, 200, "sequence:7")
    assert expected[1] == 3
    assert 0 < expected[0].count("\n") < 201
    assert c_trace(binary, "bad", scenario, 200, "sequence:7") == expected
    assert python_trace(module, machine, scenario, 200, "sequence:7") == expected


def _run_batch(batch: list[Case]) -> None:
    with tempfile.TemporaryDirectory() as directory:
        root = Path(directory)
        machines = []
        for k, case in enumerate(batch):
            (root / f"m{k}.yaml").write_text(case.yaml, "utf-8")
            (root / f"m{k}.csv").write_text(case.csv, "utf-8")
            machines.append((f"m{k}", load_machine(str(root / f"m{k}.yaml"))))
        binary = build_c_harness(machines, root)
        for k, case in enumerate(batch):
            machine_file, csv = root / f"m{k}.yaml", root / f"m{k}.csv"
            expected = interpreter_trace(machine_file, csv, case.ticks, case.rng)
            assert expected[1] in (0, 3), expected
            assert c_trace(binary, f"m{k}", csv, case.ticks, case.rng) == expected, case
            module = load_module(write_python(machines[k][1], f"m{k}_py", root))
            assert python_trace(module, machines[k][1], csv, case.ticks, case.rng) == expected, \
                case


# No shrinking: a batch of eight compiled machines shrinks for minutes, and the failing
# assertion already names its case.
@settings(max_examples=12, deadline=None, phases=[Phase.explicit, Phase.reuse, Phase.generate],
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                 HealthCheck.filter_too_much])
@given(st.lists(cases(), min_size=8, max_size=8))
def test_generated_machines_give_the_interpreters_trace(batch: list[Case]) -> None:
    """Random machines (every construct, hostile names) x input scripts x draw sequences:
    eight machines per gcc call, each run by C, Python and the interpreter."""
    _run_batch(batch)


FAILED_DRAW_THEN_PLAIN_GUARD = Case(
    yaml="""format: 1
name: failing
tick: 50ms
initial: A
inputs:
  b: {type: bool, encoding: [{raw: HIGH, value: true}, {raw: LOW, value: false}], default: LOW}
random:
  r: {values: [h, F], disabled: h}
  s: {values: [h, F, zz], disabled: zz}
outputs:
  o: {values: [x, y]}
states:
  A: {outputs: {o: x}}
  B: {outputs: {o: y}}
transitions:
  - {from: A, to: B, guard: "not ((r != F) or (not b))"}
  - {from: A, to: B, guard: "not b"}
  - {from: B, to: A, guard: "r == h or after 100ms"}
""", csv="t,b\n0,LOW\n", rng="sequence:F,h,zz", ticks=12)

HOSTILE = Case(
    yaml="""format: 1
name: "int main(void) { return 0; } /* ?? */"
tick: 100ms
initial: "int"
inputs:
  "switch": {type: bool, encoding: [{raw: 0, value: true}, {raw: 1, value: false}], default: 1}
  "class": {type: enum, values: ["None", "none", "é"], encoding: [{raw: -1, value: "None"},
            {raw: 0, value: "none"}, {raw: 5, value: "é"}], default: 0}
  "HIGH": {type: bool, encoding: [{raw: "HIGH", value: true}, {raw: "LOW", value: false}],
           default: "LOW"}
random:
  "True": {values: [-3, 0, 7], disabled: 0}
  "ﬁ": {values: ["fi", "U_x", "_"], disabled: "_"}
outputs:
  "bool": {values: ["Stop", "stop", "STOP"]}
  "名前": {values: ["a__b", "x_"]}
safe_outputs: {"bool": "Stop", "名前": "a__b"}
states:
  "int": {outputs: {"bool": "Stop", "名前": "a__b"}}
  "Int": {outputs: {"bool": "stop", "名前": "x_"}}
  "self": {outputs: {"bool": "STOP", "名前": "a__b"}}
  "state_int": {outputs: {"bool": "Stop", "名前": "x_"}}
transitions:
  - {from: "int", to: "Int", guard: "switch and class != none"}
  - {from: "int", to: "self", guard: "after 200ms and True == 7"}
  - {from: "Int", to: "self", guard: "ﬁ == U_x or (HIGH and True != -3)"}
  - {from: "self", to: "state_int", guard: "not switch or class == é"}
  - {from: "state_int", to: "int", guard: "after 0ms and ﬁ != _"}
""", csv="t,switch,class,HIGH\n0,1,0,LOW\n0.3,0,-1,HIGH\n0.75,,5,\n1.2,1,0,LOW\n1.5,0,,HIGH\n",
    rng="sequence:7,-3,U_x,0,_,fi", ticks=40)


def test_a_failed_draw_stops_the_step_even_if_a_later_guard_holds() -> None:
    """S12: once a draw fails the step fails; a later guard that needs no draw is no way out."""
    _run_batch([FAILED_DRAW_THEN_PLAIN_GUARD])


def test_hostile_but_valid_names_compile_and_run_like_the_interpreter() -> None:
    """Keywords of C, C++ and Python, case-only twins, unicode (ﬁ folds to fi in Python),
    names that look generated, a machine name full of C."""
    _run_batch([HOSTILE])


SHORT_PRESSES_AND_FRACTIONS = Case(
    yaml="""format: 1
name: presses
tick: 100ms
initial: Idle
inputs:
  Button: {type: bool, latched: true, default: HIGH,
           encoding: [{raw: LOW, value: true}, {raw: HIGH, value: false}]}
  Level: {type: number, unit: V, range: [-0.5, 3.3], default: 0.0}
outputs:
  Lamp: {values: [Off, On]}
states:
  Idle: {outputs: {Lamp: Off}}
  Lit: {outputs: {Lamp: On}}
transitions:
  - {from: Idle, to: Lit, guard: "Button or Level > 2.5"}
  - {from: Lit, to: Idle, guard: "after 200ms and not Button and Level <= 0.1"}
""",
    csv="t,Button,Level\n0,HIGH,0.0\n0.01,LOW,-0\n0.02,HIGH,\n0.33,,2.5000000000000001\n"
        "0.41,,2.50000000000001\n0.6,LOW,0.1\n0.61,HIGH,0.10\n0.9,,-0.0\n1.25,LOW,3.3\n"
        "1.26,HIGH,-0.5\n1.5,,0.30000000000000004\n",
    rng="disabled", ticks=25)


def test_s17_s18_short_presses_and_fractional_readings_run_like_the_interpreter() -> None:
    """A press shorter than a tick counts (latched, S18, active low, text raws) and number
    readings keep their form in the trace: -0 is 0, -0.0 stays -0.0, 0.10 is 0.1, 17+ digits
    round as Python rounds them (S17)."""
    machine = load_machine_text(SHORT_PRESSES_AND_FRACTIONS.yaml, "presses.yaml")
    assert machine.inputs[0].latched
    _run_batch([SHORT_PRESSES_AND_FRACTIONS])


COUNTER = Case(
    yaml="""format: 1
name: counter
tick: 100ms
initial: Idle
inputs:
  Button: {type: bool, default: 0}
variables:
  presses: {range: [0, 3], initial: 1}
  last: {range: [-2147483648, 10], initial: 0}
outputs:
  Lamp: {values: [Off, On]}
states:
  Idle: {outputs: {Lamp: Off}}
  Lit: {outputs: {Lamp: On}}
transitions:
  - {from: Idle, to: Lit, guard: Button and presses < 3,
     actions: [last = presses, presses = presses + 1, last = last - presses * 2]}
  - {from: Idle, to: Idle, guard: Button and presses >= 3 and last != -1,
     actions: presses = presses + 1}
  - {from: Lit, to: Idle, guard: not Button}
""", csv="t,Button\n0.1,1\n0.2,0\n0.3,1\n0.4,0\n0.5,1\n", rng="disabled", ticks=20)


def test_s19_s22_variables_and_actions_run_like_the_interpreter(tmp_path: Path) -> None:
    """C and Python carry the variables in every record and stop, as run does, at the tick an
    action would leave its range: the same records, exit 3, and (C) the same E521 message."""
    _run_batch([COUNTER, dataclasses.replace(COUNTER, csv="t,Button\n0.1,1\n0.2,0\n",
                                             ticks=8)])
    machine_file, csv = tmp_path / "counter.yaml", tmp_path / "in.csv"
    machine_file.write_text(COUNTER.yaml, "utf-8")
    csv.write_text(COUNTER.csv, "utf-8")
    machine = load_machine(str(machine_file))
    out, err = io.StringIO(), io.StringIO()
    status = main(["run", str(machine_file), "--inputs", str(csv), "--ticks", "20",
                   "--rng", "disabled", "--format", "jsonl"], out, err)
    assert status == 3
    assert '"variables":{"presses":3,"last":-4}' in out.getvalue()
    binary = build_c_harness([("counter", machine)], tmp_path)
    result = subprocess.run([str(binary), "counter", str(csv), "20", "disabled"],
                            capture_output=True, text=True, check=False)
    assert (result.stdout, result.returncode) == (out.getvalue(), 3)
    assert result.stderr == err.getvalue()
    assert "E521 transition Idle -> Idle (action 'presses = presses + 1')" in result.stderr


MEALY_TURNS = Case(
    yaml="""format: 1
name: mealy_turns
kind: mealy
tick: 100ms
initial: Wait
inputs:
  Go: {type: bool, default: 0}
random:
  Coin: {values: [0, 1], disabled: 0}
outputs:
  Left: {values: [Stop, Fwd, Rev]}
  Right: {values: [Stop, Fwd, Rev]}
  Lamp: {values: ['Off', 'On']}
initial_outputs: {Left: Stop, Right: Stop, Lamp: 'Off'}
states:
  Wait: {}
  Drive: {}
transitions:
  - {from: Wait, to: Drive, guard: Go, outputs: {Left: Fwd, Right: Fwd}}
  - {from: Drive, to: Drive, guard: "after 300ms and Go and Coin == 1", outputs: {Left: Rev}}
  - {from: Drive, to: Drive, guard: "after 300ms and Go", outputs: {Right: Rev, Lamp: 'On'}}
  - {from: Drive, to: Wait, guard: not Go, outputs: {Left: Stop, Right: Stop}}
""", csv="t,Go\n0,0\n0.2,1\n1.9,0\n2.3,1\n3.5,0\n", rng="sequence:1,0,0,1", ticks=45)


def test_s27_mealy_outputs_run_like_the_interpreter() -> None:
    """A Mealy machine (S25-S27): transitions set some outputs and the others hold, a
    self-loop sets outputs each time it fires, a transition may set none."""
    machine = load_machine_text(MEALY_TURNS.yaml, "mealy_turns.yaml")
    assert machine.is_mealy
    _run_batch([MEALY_TURNS])
EDGES_AND_SHORT_PRESSES = Case(
    yaml="""format: 1
name: toggle
tick: 100ms
initial: Off
inputs:
  Button: {type: bool, latched: true, default: 0}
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
  - {from: Night, to: Off, guard: "fell(Dark) and not Button"}
""",
    csv="t,Button,Dark\n0,1,1\n0.15,0,\n0.23,1,\n0.26,0,\n0.5,1,0\n0.8,0,\n0.85,1,1\n1.2,0,0\n"
        "1.5,,1\n",
    rng="disabled", ticks=20)


def test_s30_s32_edges_and_latched_presses_run_like_the_interpreter() -> None:
    """rose() / fell() in both generators: the inputs of the tick before kept by the
    generated machine (from the defaults at tick 1), a latched short press rising and
    falling, an active-low input's logical edges (S30-S32)."""
    _run_batch([EDGES_AND_SHORT_PRESSES])
