"""Hypothesis cross-checks of the analysis against the real interpreter and brute force."""

from __future__ import annotations

import itertools

from hypothesis import given
from hypothesis import strategies as st

from fsm_engine import Interpreter, Machine, TickInputs, initial_snapshot, step
from fsm_engine.analysis import analyse, configuration_of
from fsm_engine.analysis.explore import Mode, explore
from fsm_engine.analysis.findings import nondeterminism
from fsm_engine.expr.evaluate import evaluate
from fsm_engine.providers import SeededRandom
from tests.analysis_helpers import RolledRandom, replay, scripted
from tests.strategies import machines

ROLLS = st.lists(st.integers(0, 255), min_size=1, max_size=30)
MODES = st.sampled_from(["enabled", "disabled"])


def _rng(mode: Mode, rolls: list[int]) -> RolledRandom | None:
    return RolledRandom(rolls) if mode == "enabled" else None


@given(machines(), MODES, ROLLS, ROLLS)
def test_soundness_random_runs_stay_in_the_reachable_set(
        machine: Machine, mode: Mode, inputs: list[int], draws: list[int]) -> None:
    """Every configuration of a random run is reachable; no dead transition ever fires."""
    report = analyse(machine, mode)
    dead = {t.index for t in report.dead}
    interpreter = Interpreter(machine, inputs=scripted(machine, inputs), rng=_rng(mode, draws))
    for snapshot in interpreter.run(len(inputs)):
        config = configuration_of(machine, snapshot.state, snapshot.time_in_state_ms)
        assert config in report.configurations
        assert snapshot.fired is None or snapshot.fired.index not in dead


@given(machines(), MODES)
def test_completeness_each_state_witness_reaches_its_state(machine: Machine, mode: Mode) -> None:
    """Replaying a reachable state's witness through the interpreter ends in that state."""
    report = analyse(machine, mode)
    for state in report.reachable:
        witness = report.witness(state)
        interpreter = replay(machine, witness)
        assert interpreter.state == state
        assert configuration_of(machine, state, interpreter.time_in_state_ms) == witness.target


class _View:
    def __init__(self, tis: int, inputs: dict[str, object], randoms: dict[str, object]) -> None:
        self.time_in_state_ms = tis
        self.inputs = inputs
        self.randoms = randoms

    def draw(self, name: str) -> object:
        return self.randoms[name]


@given(machines(), MODES)
def test_nondeterminism_witness_enables_both_transitions(machine: Machine, mode: Mode) -> None:
    """At a nondeterminism witness's last tick both guards hold and the first one fires."""
    randoms = {r.name for r in machine.random_sources}
    for first, second, witness in nondeterminism(explore(machine, mode)):
        interpreter = replay(machine, witness, witness.ticks - 1)
        assert interpreter.state == first.source
        tis = interpreter.time_in_state_ms + machine.tick_ms
        fired = interpreter.step()
        final = dict(witness.final or ())
        assert all(final[name] == value for name, value in interpreter.draws.items())
        view = _View(tis, dict(interpreter.inputs), final)
        assert evaluate(first.guard, view, randoms)  # type: ignore[arg-type]
        assert evaluate(second.guard, view, randoms)  # type: ignore[arg-type]
        assert fired is not None
        assert fired.index <= first.index


@given(machines(), ROLLS, st.integers(0, 2**32))
def test_determinism_rng_disabled_and_seeded_runs_reproduce(
        machine: Machine, inputs: list[int], seed: int) -> None:
    """Same script and RNG disabled (or the same seed): identical traces."""
    for rng in (lambda: None, lambda: SeededRandom(seed)):
        traces = [list(Interpreter(machine, inputs=scripted(machine, inputs), rng=rng())
                       .run(len(inputs))) for _ in range(2)]
        assert traces[0] == traces[1]


def _brute_force(machine: Machine, mode: Mode, depth: int) -> tuple[set[object], set[int], bool]:
    """Explicit snapshots (state, ms in state) within ``depth`` ticks, every input and draw."""
    raw_rows = [dict(zip([i.name for i in machine.inputs], combo, strict=True))
                for combo in itertools.product(*(i.raw_values for i in machine.inputs))]
    domains = [r.values if mode == "enabled" else (r.disabled,) for r in machine.random_sources]
    draws = [dict(zip([r.name for r in machine.random_sources], combo, strict=True))
             for combo in itertools.product(*domains)]
    randoms = {r.name for r in machine.random_sources}
    frontier = [initial_snapshot(machine)]
    seen = {(machine.initial, 0)}
    fired: set[int] = set()
    deterministic = True
    for _ in range(depth):
        following = []
        for snapshot in frontier:
            if snapshot.final:
                continue  # S16: the run ends there
            for raw, values in itertools.product(raw_rows, draws):
                after = step(machine, snapshot, TickInputs(raw, lambda s, v=values: v[s.name]))
                fired |= {after.fired.index} if after.fired else set()
                view = _View(snapshot.time_in_state_ms + machine.tick_ms,
                             {i.name: i.decode(raw[i.name]) for i in machine.inputs}, values)
                holding = [t for t in machine.transitions_from(snapshot.state)
                           if evaluate(t.guard, view, randoms)]  # type: ignore[arg-type]
                deterministic &= len(holding) < 2
                key = (after.state, after.time_in_state_ms)
                if key not in seen:
                    seen.add(key)
                    following.append(after)
        frontier = following
    return {configuration_of(machine, *key) for key in seen}, fired, deterministic


@given(machines(max_states=3), MODES)
def test_brute_force_bounded_exploration_agrees_exactly(machine: Machine, mode: Mode) -> None:
    """Configurations, firing transitions and determinism all match brute force."""
    report = analyse(machine, mode)
    depth = len(report.configurations) + 1  # a shortest path visits each configuration once
    configs, fired, deterministic = _brute_force(machine, mode, depth)
    assert configs == report.configurations
    assert fired == {t.index for t in machine.transitions} - {t.index for t in report.dead}
    assert deterministic == report.deterministic[mode]
