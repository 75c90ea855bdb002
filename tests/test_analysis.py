"""The analysis on the shipped robot and on small hand-written machines, one per finding."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import pytest

from fsm_engine import load_machine, load_machine_text
from fsm_engine.analysis import Report, TooLargeError, analyse, configuration_of
from fsm_engine.analysis.explore import explore
from fsm_engine.analysis.findings import nondeterminism
from fsm_engine.analysis.witness import seconds_text
from fsm_engine.errors import Severity
from fsm_engine.expr.ast import Guard
from tests.analysis_helpers import HEAD, replay

# The module, not the function fsm_engine.analysis re-exports under the same name.
explore_module = importlib.import_module("fsm_engine.analysis.explore")
T = TypeVar("T")


def machine(body: str, head: str = HEAD) -> Report:
    """Analyse HEAD + body with the RNG enabled."""
    return analyse(load_machine_text(head + body, "m.yaml"))


def codes(report: Report) -> list[str]:
    return [f.code for f in report.findings]


def test_obstacle_avoider_checks_clean(obstacle_avoider_path: Path) -> None:
    """All 6 states reachable, nothing dead, exclusive guards, no error; with the RNG disabled
    a pure function of the inputs, with it enabled the draw decides the turn (footnote 1)."""
    report = analyse(load_machine(obstacle_avoider_path))
    assert len(report.reachable) == 6
    assert not report.unreachable
    assert report.dead == ()
    assert report.deterministic == {"enabled": False, "disabled": True}
    assert report.random_states == {"enabled": ("Move_back",), "disabled": ()}
    assert report.overlap_count == {"enabled": 0, "disabled": 0}
    assert not report.has_errors
    waits = sorted(f.message.split("'")[1] for f in report.findings if f.code == "I416")
    assert waits == ["Move_forward", "Turn_left", "Turn_right"]
    assert set(codes(report)) == {"I416"}  # waiting for the obstacle sensor is the design


def test_obstacle_avoider_rng_disabled_turn_left_is_info(obstacle_avoider_path: Path) -> None:
    """With the RNG disabled Turn_left is unreachable, and that is info, not an error."""
    report = analyse(load_machine(obstacle_avoider_path), "disabled")
    assert report.unreachable == ("Turn_left",)
    assert not report.has_errors
    info = [f for f in report.findings if f.severity is Severity.INFO and f.code != "I416"]
    assert [f.code for f in info] == ["I401", "I402", "I402"]
    assert info[0].witness is not None
    assert info[0].witness.rng == (1,)


def test_obstacle_avoider_witness_reaches_turn_left(obstacle_avoider_path: Path) -> None:
    """The Turn_left witness, replayed with its RNG sequence, ends in Turn_left."""
    m = load_machine(obstacle_avoider_path)
    witness = analyse(m).witness("Turn_left")
    assert replay(m, witness).state == "Turn_left"
    assert witness.ticks == 41  # 30 ticks in Start, 5 in Obstacle, 5 in Move_back, then turn


def test_witness_scripts_change_an_input_only_when_it_matters(obstacle_avoider_path: Path) -> None:
    """Turn_left stalls while the obstacle stays: the script sets it once and keeps it."""
    report = analyse(load_machine(obstacle_avoider_path))
    (stall,) = (f for f in report.findings if f.code == "I416" and "Turn_left" in f.message)
    assert stall.witness is not None
    assert stall.witness.csv_text() == "t,Obstacle_detector\n0,1\n3.1,0\n"


def test_unreachable_state_is_error_e401() -> None:
    report = machine("""states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
  C: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: go}
  - {from: B, to: A, guard: stop}
  - {from: C, to: A, guard: go}
""")
    assert report.unreachable == ("C",)
    e401 = [f for f in report.findings if f.code == "E401"]
    assert len(e401) == 1
    assert e401[0].severity is Severity.ERROR
    assert e401[0].location.line == 13
    assert report.has_errors


OVERLAP = """states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
  C: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: go}
  - {from: A, to: C, guard: after 200ms and stop}
  - {from: B, to: A, guard: "true"}
  - {from: C, to: A, guard: "true"}
"""


@pytest.mark.parametrize("exclusive", [False, True])
def test_overlapping_guards_are_w415_or_e404_when_declared_exclusive_with_replayable_witness(
        exclusive: bool) -> None:
    """An overlap resolved by the declared order is a warning naming the winner and the
    valuation; with exclusive_guards it is an error. Both guards hold at the witness's last
    tick and the interpreter fires the winner."""
    text = HEAD + ("exclusive_guards: true\n" if exclusive else "") + OVERLAP
    m = load_machine_text(text, "m.yaml")
    report = analyse(m)
    assert report.deterministic == {"enabled": True, "disabled": True}
    assert report.overlap_count == {"enabled": 1, "disabled": 1}
    (finding,) = (f for f in report.findings if f.code in ("E404", "W415"))
    assert finding.code == ("E404" if exclusive else "W415")
    assert finding.severity is (Severity.ERROR if exclusive else Severity.WARNING)
    assert report.has_errors is exclusive
    assert "go=true, stop=true, 0.2 s in state" in finding.message
    assert ("the declared order picks A -> B" if exclusive
            else "the declared order decides, A -> B wins") in finding.message
    assert finding.witness is not None
    assert dict(finding.witness.final or ()) == {"go": True, "stop": True}
    before = replay(m, finding.witness, finding.witness.ticks - 1)
    assert configuration_of(m, before.state, before.time_in_state_ms) == finding.witness.target
    fired = before.step()
    assert fired is not None
    assert fired.target == "B"
    assert before.inputs == {"go": True, "stop": True}
    assert before.tick == 2  # 'after 200ms' first holds at the second tick


def test_trap_dead_and_always_true() -> None:
    """A trap is E403; a shadowed transition is E402; a guard that always holds is W407."""
    report = machine("""states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: go or not go}
  - {from: A, to: A, guard: stop}
""")
    assert set(codes(report)) >= {"E403", "E402", "W407", "W415"}
    assert [t.guard_text for t in report.dead] == ["stop"]
    dead = next(f for f in report.findings if f.code == "E402")
    assert "always fires first" in dead.message


def test_sink_set_w405() -> None:
    """Leaving the A/B loop for the C/D loop loses A and B for ever."""
    report = machine("""states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
  C: {outputs: {Motor: Go}}
  D: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: go}
  - {from: B, to: A, guard: go}
  - {from: B, to: C, guard: stop and not go}
  - {from: C, to: D, guard: go}
  - {from: D, to: C, guard: go}
""")
    sink = [f for f in report.findings if f.code == "W405"]
    assert len(sink) == 1
    assert "{C, D}" in sink[0].message
    assert "'A', 'B'" in sink[0].message


def test_declarations_w408_w409_w410_w411() -> None:
    head = HEAD.replace("outputs:\n  Motor: {values: [Stop, Go]}",
                        "random:\n  r: {values: [0, 1], disabled: 0}\n"
                        "outputs:\n  Motor: {values: [Stop, Go, Slow]}")
    report = machine("""states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: after 250ms}
  - {from: B, to: A, guard: go}
""", head)
    found = codes(report)
    assert {"W408", "W409", "W410", "W411"} <= set(found)
    assert "holds from 300ms" in next(f.message for f in report.findings if f.code == "W408")
    assert not report.has_errors


def test_w411_counts_a_value_safe_outputs_drives_as_used() -> None:
    """Slow is driven by no state but by safe_outputs: used. Go is driven by neither."""
    head = HEAD.replace("outputs:\n  Motor: {values: [Stop, Go]}",
                        "outputs:\n  Motor: {values: [Stop, Go, Slow]}\n"
                        "safe_outputs: {Motor: Slow}")
    report = machine("""states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Stop}}
transitions:
  - {from: A, to: B, guard: go}
  - {from: B, to: A, guard: stop}
""", head)
    unused = [f.message for f in report.findings if f.code == "W411"]
    assert unused == ["output value Motor=Go is never driven by any state nor by safe_outputs"]


def test_lazy_draws_are_listed_in_draw_order() -> None:
    """The witness's RNG sequence lists only draws the interpreter makes, in order."""
    text = """format: 1
name: m
tick: 100ms
initial: A
random:
  r: {values: [0, 1, 2], disabled: 0}
outputs:
  Motor: {values: [Stop, Go]}
states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
  C: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: r == 2}
  - {from: B, to: C, guard: after 300ms and r == 1}
  - {from: C, to: A, guard: "false"}
"""
    m = load_machine_text(text, "m.yaml")
    witness = analyse(m).witness("C")
    assert witness.rng == (2, 1)
    assert witness.rng_spec == "sequence:2,1"
    assert witness.ticks == 4
    assert replay(m, witness).state == "C"


def test_nondeterminism_with_random_only_when_enabled() -> None:
    """Two random comparisons that can both hold only for some values: per mode."""
    text = HEAD + """random:
  r: {values: [0, 1], disabled: 0}
states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: r == 1}
  - {from: A, to: B, guard: go and r != 0}
  - {from: B, to: A, guard: go}
"""
    m = load_machine_text(text, "m.yaml")
    assert not nondeterminism(explore(m, "enabled"))[0][2].disabled
    assert nondeterminism(explore(m, "disabled")) == []
    disabled = analyse(m, "disabled")
    assert "I404" in codes(disabled)
    assert "W415" not in codes(disabled)
    assert "W415" in codes(analyse(m))


@pytest.mark.parametrize(("ms", "text"), [(0, "0"), (100, "0.1"), (3000, "3"), (1250, "1.25")])
def test_seconds_text(ms: int, text: str) -> None:
    assert seconds_text(ms) == text


ENUM_HEAD = """format: 1
name: m
tick: 100ms
initial: A
inputs:
  mode: {type: enum, values: [X, Y, Z], encoding: [{raw: 0, value: X}, {raw: 1, value: Z},
         {raw: "z", value: Z}], default: 0}
outputs:
  Motor: {values: [Stop, Go]}
"""


def test_enum_value_no_raw_reading_gives_is_never_assumed() -> None:
    """By S4 only decodable values can be read: 'mode == Y' never fires, B is unreachable."""
    report = machine("""states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
  C: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: mode == Y}
  - {from: A, to: C, guard: mode == Z}
  - {from: C, to: A, guard: mode != Z}
""", ENUM_HEAD)
    assert report.unreachable == ("B",)
    assert [t.guard_text for t in report.dead] == ["mode == Y"]
    (w412,) = (f for f in report.findings if f.code == "W412")
    assert "can never read Y" in w412.message
    assert w412.location.line == 6


def test_unreadable_enum_value_trap_has_a_witness_not_a_crash() -> None:
    """The issue's crash: B has no way back; check reports and builds every witness."""
    report = machine("""states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: mode == Y}
""", ENUM_HEAD)
    assert {"E401", "E402", "E403", "W412"} <= set(codes(report))
    for finding in report.findings:
        if finding.witness is not None:
            assert finding.witness.csv_text().startswith("t,mode\n")


def test_self_loop_stall_names_values_that_really_hold_it() -> None:
    """The issue's case: go=false fires A -> B at tick 1; go=true keeps A (its self-loop)."""
    m = load_machine_text(HEAD + """states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: A, guard: after 300ms}
  - {from: A, to: B, guard: not go}
  - {from: B, to: A, guard: go}
""", "m.yaml")
    (stall,) = (f for f in analyse(m).findings if f.code == "I416" and "'A'" in f.message)
    assert "while go=true, no transition leaves it; its self-loop A -> A" in stall.message
    witness = stall.witness
    assert witness is not None
    assert witness.cycle == 3
    assert witness.csv_text() == "t,go,stop\n0,1,0\n"
    interpreter = replay(m, witness, witness.ticks + 10)  # the CSV's last row holds
    assert interpreter.state == "A"


def test_after_longer_than_the_limit_is_e405_naming_the_state() -> None:
    """`after 99999999999999999999999s` is refused before exploring, not explored for ever."""
    m = load_machine_text(HEAD + """states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: go}
  - {from: B, to: A, guard: after 99999999999999999999999s}
""", "m.yaml")
    with pytest.raises(TooLargeError) as caught:
        analyse(m)
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.code == "E405"
    assert "state 'B' is too large to check exactly" in diagnostic.message
    assert diagnostic.location.line == 15  # the guard of B -> A


def test_many_inputs_read_one_at_a_time_are_cases_not_a_product() -> None:
    """22 inputs, one per transition: 23 cases per tick, checked exactly (2**22 would not)."""
    names = [f"i{k}" for k in range(22)]
    text = ("format: 1\nname: m\ntick: 100ms\ninitial: A\ninputs:\n"
            + "".join(f"  {n}: {{type: bool, default: 0}}\n" for n in names)
            + "outputs:\n  Motor: {values: [Stop, Go]}\nstates:\n  A: {outputs: {Motor: Stop}}\n"
            + "".join(f"  S{n}: {{outputs: {{Motor: Go}}}}\n" for n in names)
            + "transitions:\n" + "".join(f"  - {{from: A, to: S{n}, guard: {n}}}\n"
                                         f"  - {{from: S{n}, to: A, guard: not {n}}}\n"
                                         for n in names))
    report = analyse(load_machine_text(text, "m.yaml"))
    assert len(report.reachable) == 23
    assert report.dead == ()
    assert report.overlap_count["enabled"] == 22 * 21 // 2  # any two can hold at once
    assert report.deterministic["enabled"] is True  # the declared order decides


def test_guards_that_distinguish_too_many_cases_are_e405_naming_the_state(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Past MAX_CASES (lowered here) the error names the state, not a MemoryError."""
    monkeypatch.setattr(explore_module, "MAX_CASES", 2)
    m = load_machine_text(HEAD + """states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: go}
  - {from: B, to: A, guard: go and stop}
""", "m.yaml")
    with pytest.raises(TooLargeError, match="state 'B' is too large to check exactly"):
        analyse(m)


def test_a_state_no_input_can_leave_after_a_while_is_stuck_w406_with_a_witness() -> None:
    """Before 2 s, go leaves A; from 2 s on nothing can: W406, naming when, and its witness
    stays in A for ever. B only waits for go to fall (I416), which is design."""
    m = load_machine_text(HEAD + """states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: go and not after 2s}
  - {from: B, to: A, guard: not go}
""", "m.yaml")
    report = analyse(m)
    (stuck,) = (f for f in report.findings if f.code == "W406")
    assert stuck.severity is Severity.WARNING
    assert stuck.message == ("the machine may stay in 'A' forever (rng enabled): from 2 s in it "
                             "on, no input and no random value leads out")
    assert stuck.location.line == 11
    witness = stuck.witness
    assert witness is not None
    assert witness.cycle == 1
    for extra in (0, 50):
        assert replay(m, witness, witness.ticks + extra).state == "A"
    (waits,) = (f for f in report.findings if f.code == "I416")
    assert "waits in 'B' as long as its inputs keep it there" in waits.message
    assert "while go=true" in waits.message


def test_w414_a_mealy_transition_that_sets_what_is_always_held() -> None:
    from tests.machine_texts import PULSE

    redundant = PULSE.replace("outputs: {Left: Rev}}", "outputs: {Left: Rev, Right: Fwd}}")
    found = [f for f in analyse(load_machine_text(redundant)).findings if f.code == "W414"]
    assert [f.message for f in found] == [
        "Drive -> Drive sets Right=Fwd, already held every time it fires: leaving it out "
        "changes nothing (S27)"]
    assert found[0].location.path == ("transitions", 1)
    assert not found[0].has_witness
    # Left=Rev is not redundant: the first time the self-loop fires, Left holds Fwd.
    assert not [f for f in analyse(load_machine_text(PULSE)).findings if f.code == "W414"]


def test_w414_needs_every_firing_to_hold_the_value_and_a_moore_machine_has_none() -> None:
    from tests.machine_texts import PULSE

    # Drive -> Wait no longer sets Right, so from the second firing on Wait -> Drive finds
    # Right=Fwd already held; at the first it holds Stop (initial_outputs): not W414.
    text = PULSE.replace("{Right: Stop, Left: Stop}", "{Left: Stop}")
    codes = [f.code for f in analyse(load_machine_text(text)).findings]
    assert "W414" not in codes
    from tests.paths import MACHINES

    robot = load_machine(MACHINES / "obstacle_avoider.yaml")
    assert "W414" not in [f.code for f in analyse(robot).findings]


def ring_text(states: int, edge: bool) -> str:
    """A ring of ``states`` states, each left on ``go`` (or ``rose(go)``) or after 1 s."""
    guard = "rose(go)" if edge else "go"
    return (HEAD + "states:\n"
            + "".join(f"  S{k}: {{outputs: {{Motor: {'Go' if k % 2 else 'Stop'}}}}}\n"
                      for k in range(states))
            + "transitions:\n"
            + "".join(f"  - {{from: S{k}, to: S{(k + 1) % states}, guard: {guard}}}\n"
                      f"  - {{from: S{k}, to: S0, guard: stop and after 1s}}\n"
                      for k in range(states))).replace("initial: A", "initial: S0")


@pytest.mark.parametrize("edge", [False, True], ids=["plain", "rose"])
def test_analysis_reads_each_guard_a_bounded_number_of_times_whatever_the_size(
        monkeypatch: pytest.MonkeyPatch, edge: bool) -> None:
    """Guard trees walked per analysis grow linearly with the machine: a scan of every guard
    for each state (once 7 s at 1,000 states in bench_analysis.py) makes 4x the states 16x."""
    ast_module = importlib.import_module("fsm_engine.expr.ast")
    walked = [0]

    def counting(real: Callable[[Guard], T]) -> Callable[[Guard], T]:
        def count(node: Guard) -> T:
            walked[0] += 1
            return real(node)
        return count

    def walks(states: int) -> int:
        loaded = load_machine_text(ring_text(states, edge), "m.yaml")
        walked[0] = 0
        with monkeypatch.context() as patch:
            patch.setattr(ast_module, "walk", counting(ast_module.walk))
            patch.setattr(explore_module, "edge_names", counting(explore_module.edge_names))
            report = analyse(loaded)
            assert len(report.reachable) == states
        return walked[0]

    small, large = walks(50), walks(200)
    assert small > 0
    assert large <= 4 * small * 1.25, (small, large)


def test_the_findings_and_witnesses_do_not_depend_on_the_string_hashes() -> None:
    """A stall's witness was picked from a set of configurations, whose order follows the
    string hashes: the traffic light's I416 said Button=true or Button=false from run to run,
    and `fsm-engine docs --check` failed at random. Three hash seeds, one report."""
    import os
    import subprocess
    import sys

    from tests.paths import MACHINES

    reports = set()
    for seed in ("1", "2", "3"):
        done = subprocess.run(
            [sys.executable, "-m", "fsm_engine", "check", str(MACHINES / "traffic_light.yaml")],
            capture_output=True, text=True, env={**os.environ, "PYTHONHASHSEED": seed},
            check=False)
        assert "I416" in done.stdout, done.stdout + done.stderr
        reports.add(done.stdout)
    assert len(reports) == 1, reports
