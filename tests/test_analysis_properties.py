"""Hypothesis cross-checks of the analysis against the real interpreter and brute force.

The generated machines include variables and actions (``machines(variables=True)``): the
configurations compared hold the variables' values, and a run an action stops (S22) must be
one the analysis reports as an overflow (E406).
"""

from __future__ import annotations

import csv
import itertools
import json
import tempfile
from collections.abc import Callable, Mapping, Sequence
from io import StringIO
from pathlib import Path
from typing import NamedTuple

from hypothesis import example, given, settings
from hypothesis import strategies as st

from fsm_engine import (
    Interpreter,
    Machine,
    RandomSource,
    Snapshot,
    TickInputs,
    initial_snapshot,
    load_machine_text,
    step,
)
from fsm_engine.actions import VariableRangeError
from fsm_engine.analysis import Configuration, Witness, analyse, configuration_of
from fsm_engine.analysis.explore import Mode, explore
from fsm_engine.analysis.findings import nondeterminism, overlaps
from fsm_engine.analysis.witness import seconds_text
from fsm_engine.cli import main
from fsm_engine.expr.ast import After, Edge, walk
from fsm_engine.expr.evaluate import evaluate
from fsm_engine.model import RawValue, Transition, Value
from fsm_engine.providers import ScriptedInputs, SeededRandom
from tests.analysis_helpers import HEAD, RolledRandom, brute_raws, replay, scripted
from tests.strategies import machine_texts, machines

ROLLS = st.lists(st.integers(0, 255), min_size=1, max_size=30)
MODES = st.sampled_from(["enabled", "disabled"])


def _rng(mode: Mode, rolls: list[int]) -> RolledRandom | None:
    return RolledRandom(rolls) if mode == "enabled" else None


@given(machines(variables=True), MODES, ROLLS, ROLLS)
def test_soundness_random_runs_stay_in_the_reachable_set(
        machine: Machine, mode: Mode, inputs: list[int], draws: list[int]) -> None:
    """Every configuration of a random run is reachable; no dead transition ever fires; a run
    an action stops stops at a transition the analysis names (E406)."""
    report = analyse(machine, mode)
    dead = {t.index for t in report.dead}
    interpreter = Interpreter(machine, inputs=scripted(machine, inputs), rng=_rng(mode, draws))
    stopped: VariableRangeError | None = None
    try:
        for snapshot in interpreter.run(len(inputs)):
            config = configuration_of(machine, snapshot.state, snapshot.time_in_state_ms,
                                      snapshot.variables,
                                      raw_inputs=snapshot.raw_inputs)
            assert config in report.configurations
            assert snapshot.fired is None or snapshot.fired.index not in dead
    except VariableRangeError as exc:
        stopped = exc
    if stopped is not None:
        assert stopped.transition.index in report.exploration.overflows


@given(machines(variables=True), MODES)
def test_completeness_each_state_witness_reaches_its_state(machine: Machine, mode: Mode) -> None:
    """Replaying a reachable state's witness through the interpreter ends in that state, with
    the variables the witness claims."""
    report = analyse(machine, mode)
    for state in report.reachable:
        witness = report.witness(state)
        interpreter = replay(machine, witness)
        assert interpreter.state == state
        assert configuration_of(machine, state, interpreter.time_in_state_ms,
                                interpreter.variables,
                                raw_inputs=interpreter.raw_inputs) == witness.target
        assert dict(witness.variables) == dict(interpreter.variables)


@given(machines(variables=True), MODES)
def test_every_overflow_witness_stops_the_run_at_its_last_tick(machine: Machine,
                                                               mode: Mode) -> None:
    """An E406 witness replays to the tick before, and its last tick raises the error it
    names (S22)."""
    for finding in analyse(machine, mode).findings:
        if finding.code != "E406":
            continue
        witness = finding.witness
        assert witness is not None
        interpreter = replay(machine, witness, witness.ticks - 1)
        overflowing = [t for t in machine.transitions
                       if f"{t.label} [{t.guard_and_actions}]" in finding.message]
        stopped: VariableRangeError | None = None
        try:
            interpreter.step()
        except VariableRangeError as exc:
            stopped = exc
        assert stopped is not None, f"the witness of {finding.message!r} did not stop the run"
        assert stopped.tick == witness.ticks
        assert stopped.transition in overflowing
        assert f"to {stopped.value}, outside" in finding.message


class _View:
    """One tick as a guard sees it (a :class:`~fsm_engine.expr.evaluate.TickView`)."""

    def __init__(self, tis: int, inputs: Mapping[str, Value], randoms: Mapping[str, Value],
                 previous: Mapping[str, Value]) -> None:
        self.time_in_state_ms = tis
        self.inputs = inputs
        self.randoms = randoms
        self.previous = previous  # the tick before's logical inputs, for rose() / fell()

    def draw(self, name: str) -> Value:
        return self.randoms[name]


@given(machines(variables=True), MODES)
def test_nondeterminism_witness_enables_both_transitions(machine: Machine, mode: Mode) -> None:
    """At an overlap witness's last tick both guards hold and the first one (the winner) fires."""
    randoms = {r.name for r in machine.random_sources}
    for first, second, witness in nondeterminism(explore(machine, mode)):
        interpreter = replay(machine, witness, witness.ticks - 1)
        assert interpreter.state == first.source
        tis = interpreter.time_in_state_ms + machine.tick_ms
        previous = dict(interpreter.inputs)  # the tick before's, for rose() / fell()
        before = dict(interpreter.variables)  # S20: the guards read these
        final = dict(witness.final or ())
        stopped: VariableRangeError | None = None
        try:
            fired = interpreter.step()
        except VariableRangeError as exc:  # the winner fired, and its action stopped the run
            stopped = exc
        if stopped is None:
            inputs = dict(interpreter.inputs)
            assert all(final[name] == value for name, value in interpreter.draws.items())
        else:  # the tick was refused (S22): its inputs are the witness's last row
            fired = stopped.transition
            inputs = {**interpreter.inputs, **{i.name: final[i.name] for i in machine.inputs
                                               if i.name in final}}
        view = _View(tis, {**inputs, **before}, final, previous)
        assert evaluate(first.guard, view, randoms)
        assert evaluate(second.guard, view, randoms)
        assert fired is not None
        assert fired.index == first.index


@given(machines(), ROLLS, st.integers(0, 2**32))
def test_determinism_rng_disabled_and_seeded_runs_reproduce(
        machine: Machine, inputs: list[int], seed: int) -> None:
    """Same script and RNG disabled (or the same seed): identical traces."""
    for rng in (lambda: None, lambda: SeededRandom(seed)):
        traces = [list(Interpreter(machine, inputs=scripted(machine, inputs), rng=rng())
                       .run(len(inputs))) for _ in range(2)]
        assert traces[0] == traces[1]


class Brute(NamedTuple):
    """What a brute-force exploration found."""

    configs: set[Configuration]
    fired: set[int]
    overlaps: set[tuple[int, int]]  # (the transition that fired, another that held too)
    random_states: set[str]  # where two draws, with the same inputs, fire differently
    overflows: set[int]  # transitions whose actions stop a run (S22)


def _drawing(values: Mapping[str, RawValue]) -> Callable[[RandomSource], RawValue]:
    """A draw that gives each random source its value in ``values``."""
    def draw(source: RandomSource) -> RawValue:
        return values[source.name]
    return draw


def _every_tick_input(machine: Machine, mode: Mode
                      ) -> tuple[list[dict[str, RawValue]], list[dict[str, RawValue]]]:
    """Every raw reading of the inputs (S4) and every draw of the random sources in ``mode``
    that one tick can see."""
    raw_rows = [dict(zip([i.name for i in machine.inputs], combo, strict=True))
                for combo in itertools.product(*(brute_raws(i) for i in machine.inputs))]
    domains = [r.values if mode == "enabled" else (r.disabled,) for r in machine.random_sources]
    draws = [dict(zip([r.name for r in machine.random_sources], combo, strict=True))
             for combo in itertools.product(*domains)]
    return raw_rows, draws


def _indistinguishable(machine: Machine) -> Callable[[Snapshot], tuple[object, ...]]:
    """A key equal for two snapshots only when no guard can tell their futures apart, by the
    semantics alone (see :func:`_brute_force`), never by the analysis's configurations."""
    nodes = [node for t in machine.transitions for node in walk(t.guard)]
    longest = max((node.ms for node in nodes if isinstance(node, After)), default=0)
    cap_ms = (-(-longest // machine.tick_ms) + 1) * machine.tick_ms
    looked_back = sorted({node.name for node in nodes if isinstance(node, Edge)})

    def key(snapshot: Snapshot) -> tuple[object, ...]:
        return (snapshot.state, min(snapshot.time_in_state_ms, cap_ms),
                tuple(snapshot.variables.items()),
                tuple(snapshot.raw_inputs[name] for name in looked_back))

    return key


def _brute_force(machine: Machine, mode: Mode) -> Brute:
    """Every snapshot a run reaches, breadth first over every raw reading (S4) and draw at
    every tick, with the interpreter's own ``step``, until no new snapshot turns up.

    Two snapshots count as one only when no guard can tell their futures apart, by the
    semantics alone and not by the analysis's configurations: a time in state past the
    machine's longest ``after`` (every ``after`` holds from there on, S8; one more tick is kept
    as a margin), and the raw values of the inputs no guard reads with ``rose()`` / ``fell()``
    (only those look at the tick before, S30, S33; every tick here reads every input). So the
    search is exhaustive, with no depth to guess, and each snapshot it keeps is a real one."""
    raw_rows, draws = _every_tick_input(machine, mode)
    logical_rows = [{i.name: i.decode(raw[i.name]) for i in machine.inputs} for raw in raw_rows]
    randoms = {r.name for r in machine.random_sources}
    key = _indistinguishable(machine)
    frontier = [initial_snapshot(machine)]
    seen = {key(frontier[0]): frontier[0]}
    fired: set[int] = set()
    overflows: set[int] = set()
    overlaps: set[tuple[int, int]] = set()
    random_states: set[str] = set()
    while frontier:
        following = []
        for snapshot in frontier:
            if snapshot.final:
                continue  # S16: the run ends there
            transitions = machine.transitions_from(snapshot.state)
            # A snapshot's raw inputs are the tick before's, for this tick's rose() / fell().
            previous = {i.name: i.decode(snapshot.raw_inputs[i.name]) for i in machine.inputs}
            for raw, logical in zip(raw_rows, logical_rows, strict=True):
                outcomes: set[int | None] = set()
                for values in draws:
                    view = _View(snapshot.time_in_state_ms + machine.tick_ms,
                                 {**logical, **snapshot.variables}, values, previous)
                    holding = [t for t in transitions if evaluate(t.guard, view, randoms)]
                    overlaps |= {(holding[0].index, t.index) for t in holding[1:]}
                    try:
                        after = step(machine, snapshot, TickInputs(raw, _drawing(values)))
                    except VariableRangeError:  # S22: the first that holds fired, and stopped
                        overflows.add(holding[0].index)
                        fired.add(holding[0].index)
                        outcomes.add(holding[0].index)
                        continue
                    outcomes.add(None if after.fired is None else after.fired.index)
                    fired |= {after.fired.index} if after.fired else set()
                    # S6: the first that holds fires; none holds, none fires
                    assert after.fired == (holding[0] if holding else None)
                    if key(after) not in seen:
                        seen[key(after)] = after
                        following.append(after)
                if len(outcomes) > 1:
                    random_states.add(snapshot.state)
        frontier = following
    configs = {configuration_of(machine, s.state, s.time_in_state_ms, s.variables,
                                raw_inputs=s.raw_inputs) for s in seen.values()}
    return Brute(configs, fired, overlaps, random_states, overflows)


# The brute force costs a few ms a machine: the two tests against it afford more examples than
# the profile's (never fewer). At 60 a stale edge memory in the analysis went unseen in some runs.
_BRUTE_EXAMPLES = max(300, settings().max_examples)


@settings(max_examples=_BRUTE_EXAMPLES)
@given(machines(max_states=3, variables=True), MODES)
def test_brute_force_bounded_exploration_agrees_exactly(machine: Machine, mode: Mode) -> None:
    """Configurations, firing transitions, overlaps (which pair, who wins) and where random
    values decide all match brute force; with the RNG disabled the run is a function of the
    inputs."""
    report = analyse(machine, mode)
    brute = _brute_force(machine, mode)
    assert brute.configs == report.configurations
    assert brute.fired == {t.index for t in machine.transitions} - {t.index for t in report.dead}
    assert brute.overlaps == {(a.index, b.index) for a, b, _, _ in overlaps(report.exploration)}
    assert report.overlap_count[mode] == len(brute.overlaps)
    found = {f.overlap for f in report.findings if f.code in ("W415", "E404")}
    assert found == brute.overlaps
    assert set(report.random_states[mode]) == brute.random_states
    assert report.deterministic[mode] == (not brute.random_states)
    if mode == "disabled":
        assert report.deterministic["disabled"] is True
    assert brute.overflows == set(report.exploration.overflows)
    # With the RNG disabled, an overflow only random values lead to is still an error (it
    # happens on the robot): E406 names the RNG-enabled ones too.
    reported = set(brute.overflows)
    if mode == "disabled":
        reported |= set(analyse(machine, "enabled").exploration.overflows)
    assert {f.location for f in report.findings if f.code == "E406"} == {
        machine.transitions[i].location for i in reported}


@settings(max_examples=_BRUTE_EXAMPLES)
@given(machine_texts(max_states=3, variables=True), MODES)
def test_check_agrees_with_brute_force_on_reachable_states_and_dead_transitions(
        text: str, mode: Mode) -> None:
    """`fsm-engine check --format json` against brute force over every raw reading (S4), on
    machines with partial enum encodings, text raws, keyword-like names and self-loops."""
    machine = load_machine_text(text, "m.yaml")
    brute = _brute_force(machine, mode)
    configs, fired = brute.configs, brute.fired
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "m.yaml"
        path.write_text(text, encoding="utf-8")
        out, err = StringIO(), StringIO()
        status = main(["check", str(path), "--format", "json", "--rng", mode], out, err)
    assert status in (0, 1), err.getvalue()
    document = json.loads(out.getvalue())
    reachable = {config.state for config in configs}
    assert document["states"]["reachable"] == [s for s in machine.state_names if s in reachable]
    assert [t["index"] for t in document["transitions"]["dead"]] == [
        t.index for t in machine.transitions if t.index not in fired]
    overlaps_found = [f for f in document["findings"] if f["code"] in ("W415", "E404")]
    assert {(f["overlap"]["wins"], f["overlap"]["holds_too"]) for f in overlaps_found} == (
        brute.overlaps)
    assert document["random_decides"][f"rng_{mode}"] == [
        s for s in machine.state_names if s in brute.random_states]
    # E406 names the transitions whose actions a run drives out of range; with the RNG
    # disabled, also those only random values lead to (they happen on the robot): the
    # RNG-enabled analysis's, which the test above proves equal to brute force.
    overflows = set(brute.overflows)
    if mode == "disabled":
        overflows |= set(analyse(machine, "enabled").exploration.overflows)
    assert {f["location"]["path"] for f in document["findings"] if f["code"] == "E406"} == {
        f"$.transitions[{i}]" for i in overflows}


class _Run(NamedTuple):
    """What `fsm-engine run --format jsonl` said: exit status, one record per tick, stderr."""

    status: int
    records: list[dict[str, object]]
    err: str


def _run_cli(text: str, csv_text: str, rng: str, ticks: int) -> _Run:
    with tempfile.TemporaryDirectory() as directory:
        path, csv = Path(directory) / "m.yaml", Path(directory) / "w.csv"
        path.write_text(text, encoding="utf-8")
        csv.write_text(csv_text, encoding="utf-8")
        out, err = StringIO(), StringIO()
        status = main(["run", str(path), "--inputs", str(csv), "--rng", rng, "--ticks",
                       str(ticks), "--format", "jsonl"], out, err)
    return _Run(status, [json.loads(line) for line in out.getvalue().splitlines()],
                err.getvalue())


def _reaches(machine: Machine, witness: dict[str, object], record: dict[str, object]) -> None:
    """``record`` is in the witness's state, ticks in state (capped as the analysis counts
    them) and variables."""
    state = str(record["state"])
    ms = round(float(record["time_in_state"]) * 1000)  # type: ignore[arg-type]
    assert (state, configuration_of(machine, state, ms).ticks) == (
        witness["state"], witness["ticks_in_state"])
    assert record.get("variables", {}) == witness.get("variables", {})


def _stopped_at(run: _Run, tick: int, transition: Transition) -> None:
    """An action of ``transition`` stopped ``run`` at ``tick`` (E521, exit 3, S22)."""
    assert run.status == 3, run.err
    assert f"tick {tick}: E521 transition {transition.label} (action '" in run.err
    assert run.records[-1]["tick"] == tick - 1  # the stopped tick is not taken


def _tick_rows(witness: dict[str, object], tick_ms: int) -> list[list[str]]:
    """The raw cells the witness's CSV gives each of ticks 1..``ticks``."""
    lines = list(csv.reader(StringIO(str(witness["inputs_csv"]))))[1:]
    rows: list[list[str]] = []
    for position, (seconds, *cells) in enumerate(lines):
        tick = max(1, round(float(seconds) * 1000) // tick_ms)
        until = (max(1, round(float(lines[position + 1][0]) * 1000) // tick_ms)
                 if position + 1 < len(lines) else int(witness["ticks"]) + 1)  # type: ignore[call-overload]
        assert tick == len(rows) + 1  # a row at 0 for tick 1, then one per change, on ticks
        rows += [cells] * (until - tick)
    return rows


def _replays_its_stall(text: str, machine: Machine, witness: dict[str, object],
                       rounds: int = 3) -> None:
    """A W406 / I416 witness: its run reaches the state, and its last ``cycle_ticks`` ticks,
    written out ``rounds`` more times (inputs and draws), stay in the state and come back
    to the witness's configuration after each round."""
    ticks, cycle = int(witness["ticks"]), int(witness["cycle_ticks"])  # type: ignore[call-overload]
    once = _run_cli(text, str(witness["inputs_csv"]), str(witness["rng"]), ticks)
    assert once.status == 0, once.err
    prefix = ticks - cycle
    _reaches(machine, witness, once.records[prefix])
    rows = _tick_rows(witness, machine.tick_ms)
    rows += rows[prefix:] * rounds
    draws = [[str(v) for v in record["draws"].values()]  # type: ignore[attr-defined]
             for record in once.records[1:]]
    draws += draws[prefix:] * rounds
    drawn = [v for tick in draws for v in tick]
    rng = "disabled" if witness["rng"] == "disabled" or not drawn else (
        "sequence:" + ",".join(drawn))
    header = next(csv.reader(StringIO(str(witness["inputs_csv"]))))
    script = ",".join(header) + "\n" + "".join(
        seconds_text(0 if k == 1 else k * machine.tick_ms) + "".join(f",{c}" for c in row) + "\n"
        for k, row in enumerate(rows, start=1))
    longer = _run_cli(text, script, rng, len(rows))
    assert longer.status == 0, longer.err
    assert {r["state"] for r in longer.records[prefix:]} == {witness["state"]}
    for k in range(prefix, len(rows) + 1, cycle):
        _reaches(machine, witness, longer.records[k])


# Machines that give the findings random machines of 3 states seldom give, so that every kind
# of witness is replayed at every run; they read latched inputs and their edges too.
_RANDOM_DECIDES = HEAD.replace("stop: {type: bool,", "stop: {type: bool, latched: true,").replace(
    "outputs:", "random:\n  r: {values: [0, 1], disabled: 0}\noutputs:") + """\
states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
  C: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: rose(go)}
  - {from: A, to: C, guard: r == 1}
  - {from: B, to: A, guard: r == 1 and fell(stop)}
  - {from: C, to: A, guard: stop}
"""
"""With the RNG disabled: I401 (C), I402, I403 (B), I404; enabled: I416 with draws."""
_STUCK = HEAD.replace("stop: {type: bool,", "stop: {type: bool, latched: true,") + """\
states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
  C: {outputs: {Motor: Stop}}
  D: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: go}
  - {from: B, to: A, guard: go and not after 200ms}
  - {from: A, to: C, guard: rose(stop) and not go}
  - {from: C, to: D, guard: go}
  - {from: D, to: C, guard: go}
"""
"""W406 (B, stuck from 0.2 s on), W405 ({C, D}) and I416."""
_PRESSES = HEAD.replace("stop: {type: bool,", "stop: {type: bool, latched: true,").replace(
    "outputs:", "variables:\n  presses: {range: [0, 2], initial: 0}\noutputs:") + """\
states:
  A: {outputs: {Motor: Stop}}
  B: {outputs: {Motor: Go}}
transitions:
  - {from: A, to: B, guard: rose(stop), actions: presses = presses + 1}
  - {from: B, to: A, guard: not stop}
"""
"""E406 at the third rise of a latched input."""


# The codes whose findings carry a witness, and what each claims.
_REACHES = ("I401", "E403", "I403", "W405")  # a run to the state (the first of a sink set)
_DEAD = ("E402", "I402")  # the last tick tries the transition, and it does not fire
_OVERLAP = ("W415", "E404", "I404")  # the last tick fires the winner, the other holds too
_STALL = ("W406", "I416")  # the last cycle_ticks ticks stay, and repeat
_OVERFLOW = ("E406",)  # the last tick's action leaves its range: E521 there


@settings(max_examples=50)
@example(_RANDOM_DECIDES, "disabled")
@example(_RANDOM_DECIDES, "enabled")
@example(_STUCK, "enabled")
@example(_PRESSES, "enabled")
@given(machine_texts(max_states=3, variables=True), MODES)
def test_every_witness_check_prints_replays_through_run_to_what_it_claims(
        text: str, mode: Mode) -> None:
    """Every finding of `fsm-engine check --format json` that has a witness, replayed with
    `fsm-engine run --inputs CSV --rng RNG --ticks N --format jsonl`, shows its claim: it
    reaches the state (I401, E403, I403, W405) with the variables given; it tries a dead
    transition at its last tick, which does not fire (E402, I402); the winner of an overlap
    fires (W415, E404, I404); an overflow stops the run with E521 at its last tick (E406);
    a stall's cycle, repeated, never leaves the state (W406, I416)."""
    machine = load_machine_text(text, "m.yaml")
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "m.yaml"
        path.write_text(text, encoding="utf-8")
        out, err = StringIO(), StringIO()
        status = main(["check", str(path), "--format", "json", "--rng", mode], out, err)
    assert status in (0, 1), err.getvalue()
    for finding in json.loads(out.getvalue())["findings"]:
        witness, code = finding["witness"], finding["code"]
        if witness is None:
            continue
        if code in _STALL:
            _replays_its_stall(text, machine, witness)
            continue
        ticks = witness["ticks"]
        run = _run_cli(text, witness["inputs_csv"], witness["rng"], ticks)
        index = (int(finding["location"]["path"].removeprefix("$.transitions[").rstrip("]"))
                 if finding["location"]["path"].startswith("$.transitions[") else None)
        if code in _REACHES:
            assert run.status == 0, run.err
            _reaches(machine, witness, run.records[ticks])
        elif code in _OVERFLOW:
            assert index is not None
            _stopped_at(run, ticks, machine.transitions[index])
            claim = finding["message"].split("] sets ")[1].split(", outside")[0]
            assert f"would set {claim}, outside" in run.err  # the variable and its value
        elif code in _DEAD:
            assert index is not None
            transition = machine.transitions[index]
            assert run.records[ticks - 1]["state"] == transition.source
            if run.status == 3:  # a later transition fired and its action stopped the run
                assert transition.label not in run.err.split("E521 transition ")[1]
                continue
            assert run.status == 0, run.err
            fired = run.records[ticks]["fired"]
            assert fired is None or fired["index"] > index
        elif code in _OVERLAP:
            wins = finding["overlap"]["wins"]
            assert run.records[ticks - 1]["state"] == machine.transitions[wins].source
            if run.status == 3:  # the winner fired, and its action left its range (S22)
                _stopped_at(run, ticks, machine.transitions[wins])
                continue
            assert run.status == 0, run.err
            assert run.records[ticks]["fired"]["index"] == wins
        else:
            raise AssertionError(f"{code} has a witness this test does not replay")


@given(machines(variables=True), MODES)
def test_every_stall_witness_repeats_its_cycle_for_ever(machine: Machine, mode: Mode) -> None:
    """Replaying a W406 or I416 witness with its cycle repeated three more times never leaves
    the state, and comes back to the cycle's start after each round. From the cycle's start,
    brute force over every raw reading and draw never leaves a W406 state (stuck), and can
    leave an I416 state (it only waits for its inputs)."""
    for finding in analyse(machine, mode).findings:
        if finding.code not in ("W406", "I416"):
            continue
        witness = finding.witness
        assert witness is not None
        assert witness.cycle >= 1
        state_stall(machine, witness, rounds=3)
        start = replay(machine, witness, witness.ticks - witness.cycle).snapshot
        assert _can_leave(machine, start, mode) is (finding.code == "I416")


def _can_leave(machine: Machine, start: Snapshot, mode: Mode) -> bool:
    """Whether some inputs and draws, tick after tick, take ``start``'s state elsewhere (or
    stop the run with an action leaving its range, S22: that, too, ends the stay)."""
    raw_rows, draws = _every_tick_input(machine, mode)
    key = _indistinguishable(machine)  # the semantics', not the analysis's configurations
    seen = {key(start)}
    frontier = [start]
    while frontier:
        following = []
        for snapshot in frontier:
            for raw, values in itertools.product(raw_rows, draws):
                try:
                    after = step(machine, snapshot, TickInputs(raw, _drawing(values)))
                except VariableRangeError:
                    return True
                if after.state != start.state:
                    return True
                if key(after) not in seen:
                    seen.add(key(after))
                    following.append(after)
        frontier = following
    return False


def state_stall(machine: Machine, witness: Witness, rounds: int) -> None:
    """Run the witness's prefix, then its cycle ``rounds`` + 1 times, checking each tick."""
    prefix = witness.ticks - witness.cycle
    rows = [*witness.rows, *witness.rows[prefix:] * rounds]
    script = ScriptedInputs([(tick * machine.tick_ms if tick > 1 else 0,
                              dict(zip(witness.inputs, row, strict=True)))
                             for tick, row in enumerate(rows, start=1)])
    counting = _Draws(witness.rng)
    interpreter = Interpreter(machine, inputs=script, rng=counting if witness.rng else None)
    for _ in range(prefix):
        interpreter.step()
    counting.restart = counting.used  # the cycle's draws repeat, not the prefix's
    start = configuration_of(machine, interpreter.state, interpreter.time_in_state_ms,
                             interpreter.variables, raw_inputs=interpreter.raw_inputs)
    assert start == witness.target
    for tick in range(witness.cycle * (rounds + 1)):
        interpreter.step()
        assert interpreter.state == witness.target.state
        if (tick + 1) % witness.cycle == 0:
            assert configuration_of(machine, interpreter.state, interpreter.time_in_state_ms,
                                    interpreter.variables,
                                    raw_inputs=interpreter.raw_inputs) == witness.target


class _Draws:
    """The witness's draws in order; after the end, again from ``restart``."""

    def __init__(self, values: Sequence[RawValue]) -> None:
        self.values = list(values)
        self.used = 0
        self.restart = 0

    def draw(self, source: RandomSource) -> RawValue:
        """The next recorded draw."""
        if self.used == len(self.values):
            self.used = self.restart
        value = self.values[self.used]
        self.used += 1
        return value


@given(machines(), MODES)
def test_w411_names_the_output_values_neither_a_state_nor_safe_outputs_drives(
        machine: Machine, mode: Mode) -> None:
    """A value safe_outputs drives is used (issue #12), one no state and no safe_outputs
    drives is W411, in declaration order."""
    owners = ([machine.start_outputs, *(t.outputs for t in machine.transitions)]
              if machine.is_mealy else [state.outputs for state in machine.states])
    driven = {(o, v) for outputs in owners for o, v in outputs.items()}
    driven |= set((machine.safe_outputs or {}).items())
    unused = [f"{o.name}={v}" for o in machine.outputs for v in o.values
              if (o.name, v) not in driven]
    found = [f.message.split()[2] for f in analyse(machine, mode).findings if f.code == "W411"]
    assert found == unused
