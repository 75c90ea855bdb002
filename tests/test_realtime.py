"""The real-time runner against a fake clock: deadlines, faults, the fail-safe policy, report."""

from __future__ import annotations

import threading
import time
from collections.abc import Mapping
from types import MappingProxyType

import pytest

from fsm_engine import Machine, load_machine
from fsm_engine.model import RandomSource, RawValue
from fsm_engine.providers.base import InputsLike, as_input_provider
from fsm_engine.realtime import (
    DeadlineReader,
    FaultKind,
    ReadTimeoutError,
    RealtimeRunner,
    TickRecord,
    TimingLog,
)
from tests.paths import ROOT

ROBOT = ROOT / "machines" / "obstacle_avoider.yaml"
MS = 1_000_000
SAFE = {"Left_motor": "Stop", "Right_motor": "Stop"}
FORWARD = {"Left_motor": "Forward", "Right_motor": "Forward"}


class FakeTime:
    """A monotonic clock that only moves when slept on or told to."""

    def __init__(self) -> None:
        self.now = 1_000 * MS
        self.sleeps: list[int] = []

    def now_ns(self) -> int:
        return self.now

    def sleep_until_ns(self, deadline_ns: int) -> None:
        duration_ns = max(0, deadline_ns - self.now_ns())
        self.sleeps.append(duration_ns)
        self.now += duration_ns


@pytest.fixture(scope="module")
def robot() -> Machine:
    return load_machine(ROBOT)


class Actuator:
    def __init__(self) -> None:
        self.written: list[dict[str, str]] = []

    def write(self, outputs: Mapping[str, str]) -> None:
        self.written.append(dict(outputs))


def make(robot: Machine, inputs: InputsLike = None, clock: FakeTime | None = None,
         **options: object) -> tuple[RealtimeRunner, FakeTime, Actuator, list[TickRecord]]:
    clock = clock or FakeTime()
    actuator, records = Actuator(), []
    options.setdefault("threaded_providers", False)
    runner = RealtimeRunner(robot, inputs=inputs, outputs=[actuator], clock=clock,
                            on_tick=records.append, **options)  # type: ignore[arg-type]
    return runner, clock, actuator, records


def test_ticks_wake_on_absolute_deadlines_even_when_each_tick_takes_time(robot: Machine) -> None:
    clock = FakeTime()

    def slow_read(time_ms: int) -> Mapping[str, RawValue]:
        clock.now += 30 * MS + 123  # work inside the tick must not push later deadlines
        return {}

    wakes: list[int] = []
    runner = RealtimeRunner(robot, inputs=slow_read, clock=clock, threaded_providers=False,
                            on_tick=lambda r: wakes.append(clock.now))
    start = clock.now
    report = runner.run(50)
    assert report.ticks == 50
    # The record is emitted after the read: wake = start + k * 100 ms, plus the 30 ms of work.
    assert [w - start for w in wakes[1:]] == [k * 100 * MS + 30 * MS + 123 for k in range(1, 51)]
    assert report.lateness.max_ms == 0.0
    assert report.lateness.drift_ms == 0.0


def test_a_late_tick_runs_at_once_and_later_ticks_stay_on_the_grid(robot: Machine) -> None:
    clock = FakeTime()
    start = clock.now
    lateness: dict[int, float] = {}

    def read(time_ms: int) -> Mapping[str, RawValue]:
        if time_ms == 300:
            clock.now += 250 * MS  # tick 3 stalls for 2.5 ticks
        return {}

    runner = RealtimeRunner(robot, inputs=read, clock=clock, threaded_providers=False,
                            overrun_limit_ms=1000, on_tick=lambda r: lateness.update(
                                {r.tick: r.late_ms}))
    report = runner.run(8)
    assert lateness[4] == pytest.approx(150.0)
    assert lateness[5] == pytest.approx(50.0)
    assert lateness[6] == 0.0
    assert lateness[8] == 0.0
    assert report.overruns == 2  # ticks 3 and 4 both finished after the next tick was due
    assert clock.now - start >= 800 * MS


def test_an_overrun_beyond_the_limit_applies_the_safe_outputs_in_that_tick(robot: Machine) -> None:
    clock = FakeTime()

    def read(time_ms: int) -> Mapping[str, RawValue]:
        if time_ms == 3200:
            clock.now += 120 * MS
        return {}

    runner, _, actuator, records = make(robot, read, clock, policy="hold-safe", resume_after=2)
    runner.run(34)
    overrun = next(r for r in records if r.faults)
    assert overrun.tick == 32
    assert overrun.faults[0].kind is FaultKind.OVERRUN
    assert overrun.stepped
    assert overrun.snapshot.state == "Move_forward"
    assert overrun.applied == SAFE
    assert actuator.written[32] == SAFE


def test_a_provider_that_raises_gives_safe_outputs_at_once_and_stops(robot: Machine) -> None:
    def read(time_ms: int) -> Mapping[str, RawValue]:
        if time_ms >= 3500:
            raise OSError("sensor unplugged")
        return {}

    runner, _, actuator, records = make(robot, read)
    report = runner.run(100)
    assert report.reason == "fault"
    assert report.ticks == 35
    assert records[34].applied == FORWARD
    assert records[35].applied == SAFE
    assert not records[35].stepped
    assert records[35].faults[0].kind is FaultKind.INPUT_ERROR
    assert "sensor unplugged" in records[35].faults[0].message
    assert actuator.written[-1] == SAFE
    assert [f.tick for f in report.faults] == [35]


def test_a_raw_value_outside_the_domain_is_a_fault_not_a_guess(robot: Machine) -> None:
    runner, _, actuator, records = make(robot, lambda t: {"Obstacle_detector": 7 if t > 3100
                                                          else 1})
    report = runner.run(100)
    assert report.faults[0].kind is FaultKind.INPUT_DOMAIN
    assert report.faults[0].tick == 32
    assert records[-1].applied == SAFE
    assert records[-1].snapshot.tick == 31
    assert actuator.written[-1] == SAFE


def test_a_bad_random_draw_is_a_fault(robot: Machine) -> None:
    def rng(source: RandomSource) -> RawValue:
        return 5

    clock = FakeTime()
    runner = RealtimeRunner(robot, inputs=lambda t: {"Obstacle_detector": 0 if t > 3000 else 1},
                            rng=rng, clock=clock, threaded_providers=False)
    report = runner.run(100)
    assert report.faults[0].kind is FaultKind.RANDOM_ERROR


def test_hold_safe_resumes_after_n_sane_ticks(robot: Machine) -> None:
    def read(time_ms: int) -> Mapping[str, RawValue]:
        if 3500 <= time_ms < 3700:  # machine ticks 35 and 36 fail
            raise OSError("glitch")
        return {}

    runner, _, _, records = make(robot, read, policy="hold-safe", resume_after=3)
    report = runner.run(45)
    assert report.reason == "done"
    assert [r.tick for r in records if r.faults] == [35, 36]
    assert [r.applied == SAFE for r in records[35:41]] == [True] * 4 + [False, False]
    assert records[40].applied == FORWARD
    assert report.steps == 43  # two faulty ticks did not step the machine


def test_stop_ends_the_run_before_the_next_tick_and_leaves_safe_outputs(robot: Machine) -> None:
    runner, _, actuator, records = make(robot)

    def on_tick(record: TickRecord) -> None:
        records.append(record)
        if record.tick == 33:
            runner.stop("SIGTERM")

    runner._on_tick = on_tick
    report = runner.run()
    assert report.reason == "SIGTERM"
    assert report.ticks == 33
    assert actuator.written[-2] == FORWARD
    assert actuator.written[-1] == SAFE


def test_an_actuator_that_raises_stops_the_run(robot: Machine) -> None:
    calls: list[dict[str, str]] = []

    def broken(outputs: Mapping[str, str]) -> None:
        calls.append(dict(outputs))
        if outputs == FORWARD:
            raise OSError("driver board gone")

    runner = RealtimeRunner(robot, outputs=[broken], clock=FakeTime(),
                            threaded_providers=False)
    report = runner.run(100)
    assert report.reason == "fault"
    assert report.faults[0].kind is FaultKind.OUTPUT_ERROR
    assert calls[-1] == SAFE


def test_a_machine_without_safe_outputs_is_refused(robot: Machine) -> None:
    import dataclasses

    bare = dataclasses.replace(robot, safe_outputs=None)
    with pytest.raises(ValueError, match="declares no safe_outputs"):
        RealtimeRunner(bare)
    with pytest.raises(ValueError, match="not one of"):
        RealtimeRunner(robot, safe_outputs={"Left_motor": "Brake", "Right_motor": "Stop"})


def test_a_read_that_hangs_past_the_deadline_is_a_fault_within_that_tick(robot: Machine) -> None:
    release = threading.Event()

    def read(time_ms: int) -> Mapping[str, RawValue]:
        if 3300 <= time_ms <= 3400:
            release.wait(5)
        return {}

    runner, _, actuator, records = make(robot, read, threaded_providers=True, input_deadline_ms=20,
                                        policy="hold-safe", resume_after=2)

    def on_tick(record: TickRecord) -> None:
        records.append(record)
        if record.tick == 35:
            release.set()  # the hung read answers late; its answer is dropped
            time.sleep(0.1)  # real time for the worker to post it (the clock here is fake)

    runner._on_tick = on_tick
    report = runner.run(40)
    timeouts = [r.tick for r in records if r.faults]
    assert timeouts == [33, 34, 35]
    assert all(f.kind is FaultKind.INPUT_TIMEOUT for f in report.faults)
    assert records[33].applied == SAFE
    assert actuator.written[33] == SAFE
    assert records[-1].applied == FORWARD


def test_the_deadline_reader_passes_errors_through_and_drops_late_answers() -> None:
    gate = threading.Event()
    answers = iter([{"x": 1}, {"x": 2}])

    def read(time_ms: int) -> Mapping[str, RawValue]:
        if time_ms == 1:
            gate.wait(5)
        if time_ms == 3:
            raise KeyError("boom")
        return next(answers)

    reader = DeadlineReader(as_input_provider(read), 0.02)
    with pytest.raises(ReadTimeoutError, match="no answer"):
        reader.read(1)
    with pytest.raises(ReadTimeoutError, match="still hanging"):
        reader.read(2)
    gate.set()
    for _ in range(100):
        try:
            assert reader.read(2) == {"x": 2}
            break
        except ReadTimeoutError:
            time.sleep(0.01)
    with pytest.raises(KeyError):
        reader.read(3)
    reader.close()


def test_timing_stats_are_mean_nearest_rank_p99_max_and_drift() -> None:
    log = TimingLog()
    for late in [1 * MS] * 99 + [50 * MS]:
        log.add(late)
    stats = log.stats()
    assert stats.count == 100
    assert stats.mean_ms == pytest.approx(1.49)
    assert stats.p99_ms == 1.0
    assert stats.max_ms == 50.0
    assert stats.drift_ms == 49.0
    assert TimingLog().stats().count == 0


def test_the_deadline_reader_hands_on_what_the_provider_returned_as_it_is() -> None:
    """Even ``None``: judging the row is the interpreter's job, as without the thread."""
    row = MappingProxyType({"x": 1})
    answers = iter([row, None])
    reader = DeadlineReader(as_input_provider(lambda t: next(answers)), 1.0)
    assert reader.read(1) is row
    assert reader.read(2) is None
    reader.close()


def test_a_provider_returning_no_mapping_is_a_fault_on_the_worker_thread_too(
        robot: Machine) -> None:
    """A read that forgets to return (``None``) must not pass for "no change"."""
    for threaded in (False, True):
        runner, _, actuator, _ = make(robot, lambda t: None, threaded_providers=threaded)
        report = runner.run(5)
        assert report.reason == "fault"
        assert [(f.tick, f.kind) for f in report.faults] == [(1, FaultKind.INPUT_DOMAIN)]
        assert actuator.written[-1] == SAFE


@pytest.mark.parametrize("policy", ["stop", "hold-safe"])
def test_an_actuator_failing_in_a_tick_counts_that_tick_and_always_stops(
        robot: Machine, policy: str) -> None:
    def broken(outputs: Mapping[str, str]) -> None:
        if outputs == FORWARD:
            raise OSError("driver board gone")

    runner = RealtimeRunner(robot, outputs=[broken], clock=FakeTime(),
                            threaded_providers=False, policy=policy)
    report = runner.run(100)
    assert report.reason == "fault"
    assert (report.ticks, report.steps) == (30, 30)  # tick 30 stepped, then its write failed
    assert [(f.tick, f.kind) for f in report.faults] == [(30, FaultKind.OUTPUT_ERROR)]


def test_every_actuator_gets_the_safe_outputs_even_if_one_refuses_them(robot: Machine) -> None:
    moved: list[bool] = []

    def refuses_safe(outputs: Mapping[str, str]) -> None:
        moved.append(outputs == FORWARD)
        if any(moved) and outputs == SAFE:
            raise OSError("stuck relay")

    after = Actuator()
    runner = RealtimeRunner(robot, outputs=[refuses_safe, after], clock=FakeTime(),
                            threaded_providers=False)
    report = runner.run(32)
    assert report.reason == "done"
    assert after.written[-2:] == [FORWARD, SAFE]
    assert [(f.tick, f.kind) for f in report.faults] == [(32, FaultKind.OUTPUT_ERROR)]
    assert "writing the safe outputs raised OSError('stuck relay')" in report.faults[0].message


def test_an_unexpected_error_still_leaves_the_safe_outputs(robot: Machine) -> None:
    def on_tick(record: TickRecord) -> None:
        if record.tick == 31:
            raise RuntimeError("bug in the caller")

    runner, _, actuator, _ = make(robot)
    runner._on_tick = on_tick
    with pytest.raises(RuntimeError, match="bug in the caller"):
        runner.run(100)
    assert actuator.written[-2] == FORWARD
    assert actuator.written[-1] == SAFE


def test_until_ms_ends_the_run_at_the_last_tick_due_by_then(robot: Machine) -> None:
    runner, clock, _, records = make(robot)
    start = clock.now
    report = runner.run(until_ms=350)
    assert report.reason == "done"
    assert report.ticks == 3
    assert [r.tick for r in records] == [0, 1, 2, 3]
    assert clock.now - start == 300 * MS


@pytest.mark.parametrize("value", [[1], {"raw": 1}])
def test_an_unhashable_input_value_is_a_fault_with_a_record_and_a_report(
        robot: Machine, value: object) -> None:
    runner, _, actuator, records = make(robot, lambda t: {"Obstacle_detector": value})
    report = runner.run(10)
    assert report.reason == "fault"
    assert report.faults[0].kind is FaultKind.INPUT_DOMAIN
    assert records[-1].faults == report.faults
    assert "outside its raw values" in report.faults[0].message
    assert actuator.written[-1] == SAFE


def _obstacle_at_3s(time_ms: int) -> Mapping[str, RawValue]:
    return {"Obstacle_detector": 0 if time_ms > 3000 else 1}


def test_a_random_draw_that_hangs_past_the_deadline_is_a_fault(robot: Machine) -> None:
    release = threading.Event()

    def rng(source: RandomSource) -> RawValue:
        release.wait(5)
        return 0

    runner, _, actuator, records = make(robot, _obstacle_at_3s, rng=rng, threaded_providers=True,
                                        input_deadline_ms=20)
    try:
        report = runner.run(100)
    finally:
        release.set()
    assert report.reason == "fault"
    assert report.faults[0].kind is FaultKind.RANDOM_TIMEOUT
    assert report.faults[0].tick == records[-1].tick  # the tick that drew (Move_back's end)
    assert records[-1].snapshot.state == "Move_back"  # the interpreter did not step
    assert actuator.written[-1] == SAFE


def test_an_actuator_that_hangs_is_a_fault_and_the_others_still_get_the_safe_outputs(
        robot: Machine) -> None:
    release = threading.Event()
    other = Actuator()

    def hangs_on_forward(outputs: Mapping[str, str]) -> None:
        if outputs == FORWARD:
            release.wait(5)

    runner = RealtimeRunner(robot, outputs=[hangs_on_forward, other], clock=FakeTime(),
                            input_deadline_ms=20)
    try:
        report = runner.run(100)
    finally:
        release.set()
    assert report.reason == "fault"
    kinds = [f.kind for f in report.faults]
    # The hung write, then its safe write refused at once (that worker is still hanging).
    assert kinds == [FaultKind.OUTPUT_TIMEOUT, FaultKind.OUTPUT_TIMEOUT]
    assert report.faults[0].tick == 30
    assert other.written[-1] == SAFE
