"""The real-time runner: ticks a machine against the monotonic clock and drives actuators.

Deadlines are absolute (tick k is due at start + k x period), so lateness never accumulates; a
tick that is late runs at once and the ones after it are still due on the original grid. The
runner reads the inputs itself (bounded by a deadline), hands what it read to the interpreter,
and writes the interpreter's outputs — or the machine's safe outputs after a fault — to every
output provider. The interpreter's semantics are untouched (``docs/semantics.md``).

Imports the interpreter, the model and the providers; never the loader, the CLI or gpiozero.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from types import FrameType, MappingProxyType

from ..actions import VariableRangeError
from ..errors import ProviderError
from ..interpreter import Interpreter, Snapshot
from ..model import Machine, RandomSource, RawValue
from ..providers.base import (
    Clock,
    InputProvider,
    InputsLike,
    OutputProvider,
    OutputsLike,
    RandomLike,
    as_input_provider,
    as_output_provider,
    as_random_provider,
)
from ..providers.clock import MonotonicClock
from .faults import DeadlineCaller, DeadlineReader, Fault, FaultKind, Policy, ReadTimeoutError
from .report import RunReport, TimingLog

__all__ = ["OutputsLike", "RealtimeRunner", "TickRecord", "handle_signals"]


@dataclass(frozen=True, slots=True)
class TickRecord:
    """One runner tick, as handed to ``on_tick``.

    Attributes:
        tick: the runner's tick number k (due at start + k x period).
        snapshot: the machine after this tick; the previous one again if it did not step.
        stepped: the machine stepped at this tick (tick 0 counts as stepped).
        applied: what the actuators were given: the machine's outputs, or the safe outputs.
        faults: faults found at this tick.
        late_ms: how late the tick woke after its deadline.
        holding: the runner is holding the safe outputs (a fault now or recently).
    """

    tick: int
    snapshot: Snapshot
    stepped: bool
    applied: Mapping[str, str]
    faults: tuple[Fault, ...]
    late_ms: float
    holding: bool


class _ActuatorFailedError(Exception):
    """An actuator failed: no tick can be trusted any more."""


class RealtimeRunner:
    """Runs ``machine`` in real time.

    Args:
        machine: the machine to run.
        inputs: the input provider (anything ``Interpreter(inputs=...)`` accepts).
        rng: the random provider (anything ``Interpreter(rng=...)`` accepts).
        outputs: actuators, written after every tick in order.
        safe_outputs: outputs driven on a fault and at the end; ``machine.safe_outputs`` by
            default. Required: a machine without them cannot be run safely.
        policy: after a fault, ``stop`` or ``hold-safe``.
        resume_after: with ``hold-safe``, sane ticks in a row before the machine's outputs are
            applied again.
        input_deadline_ms: how long a read of the inputs, a draw of the RNG or a write to an
            actuator may take; default: half the tick period.
        threaded_providers: call the input provider, the RNG and each actuator on a worker
            thread of its own, so a call that hangs past the deadline is a fault (the safe
            outputs still reach every other actuator); ``False`` calls them in the runner's
            thread with no deadline (for fake clocks).
        overrun_limit_ms: a tick whose outputs are ready more than this after its deadline is a
            fault. Default: one tick period.
        clock: the clock; a :class:`~fsm_engine.providers.MonotonicClock` by default.
        on_tick: called with every :class:`TickRecord`, tick 0 included.

    Raises:
        ValueError: no safe outputs, safe outputs that are not the machine's output values, an
            unknown policy, or ``resume_after`` below 1.
    """

    def __init__(self, machine: Machine, *, inputs: InputsLike = None, rng: RandomLike = None,
                 outputs: Sequence[OutputsLike] = (), safe_outputs: Mapping[str, str] | None = None,
                 policy: Policy | str = Policy.STOP, resume_after: int = 10,
                 input_deadline_ms: float | None = None, threaded_providers: bool = True,
                 overrun_limit_ms: float | None = None, clock: Clock | None = None,
                 on_tick: Callable[[TickRecord], None] | None = None) -> None:
        self.machine = machine
        self.safe_outputs = _checked_safe_outputs(machine, safe_outputs)
        self.policy = Policy(policy)
        if resume_after < 1:
            raise ValueError(f"resume_after must be at least 1, not {resume_after}")
        self.resume_after = resume_after
        self._provider: InputProvider = as_input_provider(inputs)
        self._rng = as_random_provider(rng)
        self._outputs = [as_output_provider(o) for o in outputs]
        period_ms = machine.tick_ms
        self.input_deadline_ms = period_ms / 2 if input_deadline_ms is None else input_deadline_ms
        self.threaded_providers = threaded_providers
        self.overrun_limit_ms = period_ms if overrun_limit_ms is None else overrun_limit_ms
        self._time = clock if clock is not None else MonotonicClock()
        self._on_tick = on_tick
        self._stop_reason: str | None = None
        self._period_ns = period_ms * 1_000_000

    def stop(self, reason: str = "stopped") -> None:
        """Ask the run to end before its next tick; safe to call from a signal handler."""
        if self._stop_reason is None:
            self._stop_reason = reason

    def run(self, ticks: int | None = None, *, until_ms: int | None = None) -> RunReport:
        """Tick until ``ticks`` ticks after tick 0, the tick time passes ``until_ms``, a fault
        (with ``stop``) or :meth:`stop`; then drive the safe outputs and report.
        """
        state = self._start()
        start = self._time.now_ns()
        try:
            self._apply(state, 0, (), 0, stepped=True)
            if state.interpreter.finished:
                self.stop("final")  # S16: the run ends at the tick that enters a final state
            k = 0
            while self._stop_reason is None and (ticks is None or k < ticks):
                k += 1
                if until_ms is not None and k * self.machine.tick_ms > until_ms:
                    break
                deadline = start + k * self._period_ns
                self._sleep_until(deadline)
                if self._stop_reason is not None:
                    break  # stop asked while sleeping: no new tick
                state.ticks = k  # counted before it runs: an actuator failing in it ends the run
                self._tick(state, k, deadline)
                if state.interpreter.finished:
                    self.stop("final")
                if state.faults and state.faults[-1].tick == k and self.policy is Policy.STOP:
                    self.stop("fault")
        except _ActuatorFailedError:
            self.stop("fault")
        finally:
            self._drive_safe(state)
            state.close()
        return RunReport(state.ticks, state.steps, state.timing.stats(), state.overruns,
                         tuple(state.faults), self._stop_reason or "done",
                         MappingProxyType(dict(self.safe_outputs)))

    def _start(self) -> _RunState:
        interpreter = Interpreter(self.machine, rng=self._rng)
        if not self.threaded_providers:
            return _RunState(interpreter, None, None, [None] * len(self._outputs))
        deadline_s = self.input_deadline_ms / 1000
        rng = DeadlineCaller(deadline_s, "fsm-engine-random")
        state = _RunState(interpreter, DeadlineReader(self._provider, deadline_s), rng,
                          [DeadlineCaller(deadline_s, f"fsm-engine-output-{n}")
                           for n in range(len(self._outputs))])
        draw = self._rng.draw
        state.draw = lambda source: rng.call(draw, source)  # a draw bounded like a read
        return state

    def _sleep_until(self, deadline_ns: int) -> None:
        # Sleep in slices so a stop() from a signal handler ends the wait within ~50 ms.
        while self._stop_reason is None:
            now = self._time.now_ns()
            if now >= deadline_ns:
                return
            self._time.sleep_until_ns(min(deadline_ns, now + 50_000_000))

    def _read(self, state: _RunState, k: int, time_ms: int) -> Mapping[str, RawValue] | Fault:
        try:
            if state.reader is not None:
                return state.reader.read(time_ms)
            return self._provider.read(time_ms)
        except ReadTimeoutError as exc:
            return Fault(k, FaultKind.INPUT_TIMEOUT, str(exc))
        except Exception as exc:  # any provider failure is a fault, never a crash
            return Fault(k, FaultKind.INPUT_ERROR, f"reading inputs raised {exc!r}")

    def _tick(self, state: _RunState, k: int, deadline_ns: int) -> None:
        late_ns = self._time.now_ns() - deadline_ns
        state.timing.add(late_ns)
        faults: list[Fault] = []
        stepped = False
        # The world's time, not the machine's: after faulty ticks the machine is behind.
        got = self._read(state, k, k * self.machine.tick_ms)
        if isinstance(got, Fault):
            faults.append(got)
        else:
            try:
                state.interpreter.step_with(got, state.draw)
                stepped = True
                state.steps += 1
            except ProviderError as exc:
                faults.append(Fault(k, _provider_fault_kind(exc), str(exc)))
            except VariableRangeError as exc:  # S22: the machine cannot go on
                faults.append(Fault(k, FaultKind.VARIABLE_RANGE, str(exc)))
                self.stop("fault")
        done_ns = self._time.now_ns() - deadline_ns
        if done_ns > self._period_ns:
            state.overruns += 1
        if done_ns > self.overrun_limit_ms * 1_000_000:
            faults.append(Fault(k, FaultKind.OVERRUN, f"outputs ready {done_ns / 1e6:.1f} ms after "
                                f"the deadline (limit {self.overrun_limit_ms:g} ms)"))
        self._apply(state, k, tuple(faults), late_ns, stepped=stepped)

    def _apply(self, state: _RunState, k: int, faults: tuple[Fault, ...], late_ns: int,
               *, stepped: bool) -> None:
        state.faults.extend(faults)
        if faults:
            state.sane = 0
            state.holding = True
        elif state.holding:
            state.sane += 1
            state.holding = state.sane < self.resume_after
        interpreter = state.interpreter
        applied = self.safe_outputs if state.holding else interpreter.outputs
        self._write(state, k, applied)
        if self._on_tick is not None:
            self._on_tick(TickRecord(k, interpreter.snapshot, stepped, applied, faults,
                                     late_ns / 1e6, state.holding))

    def _write(self, state: _RunState, k: int, outputs: Mapping[str, str]) -> None:
        for output, caller in zip(self._outputs, state.writers, strict=True):
            fault = _written(output, caller, outputs, k, "outputs")
            if fault is not None:  # an actuator that fails ends the run, safely
                state.faults.append(fault)
                raise _ActuatorFailedError

    def _drive_safe(self, state: _RunState) -> None:
        # Every actuator gets the safe outputs, even if another one fails or hangs meanwhile.
        for output, caller in zip(self._outputs, state.writers, strict=True):
            fault = _written(output, caller, self.safe_outputs, state.ticks, "the safe outputs")
            if fault is not None:
                state.faults.append(fault)


def _provider_fault_kind(exc: ProviderError) -> FaultKind:
    if exc.provider == "inputs":
        return FaultKind.INPUT_DOMAIN
    if isinstance(exc.__cause__, ReadTimeoutError):
        return FaultKind.RANDOM_TIMEOUT
    return FaultKind.RANDOM_ERROR


def _written(output: OutputProvider, caller: DeadlineCaller | None, outputs: Mapping[str, str],
             k: int, what: str) -> Fault | None:
    """Write ``outputs`` to one actuator (bounded by its caller's deadline); the fault, if any."""
    try:
        if caller is None:
            output.write(outputs)
        else:
            caller.call(output.write, outputs)
    except ReadTimeoutError as exc:
        return Fault(k, FaultKind.OUTPUT_TIMEOUT, f"writing {what}: {exc}")
    except Exception as exc:
        return Fault(k, FaultKind.OUTPUT_ERROR, f"writing {what} raised {exc!r}")
    return None


class _RunState:
    """What changes during one :meth:`RealtimeRunner.run`."""

    def __init__(self, interpreter: Interpreter, reader: DeadlineReader | None,
                 rng: DeadlineCaller | None, writers: list[DeadlineCaller | None]) -> None:
        self.interpreter = interpreter
        self.reader = reader
        self.rng = rng
        self.writers = writers
        self.draw: Callable[[RandomSource], RawValue] | None = None  # None: the interpreter's
        self.timing = TimingLog()
        self.faults: list[Fault] = []
        self.ticks = 0
        self.steps = 0
        self.overruns = 0
        self.sane = 0
        self.holding = False

    def close(self) -> None:
        """Let every worker thread end once its current call (if any) returns."""
        for caller in (self.reader, self.rng, *self.writers):
            if caller is not None:
                caller.close()


def _checked_safe_outputs(machine: Machine,
                          safe_outputs: Mapping[str, str] | None) -> Mapping[str, str]:
    safe = safe_outputs if safe_outputs is not None else machine.safe_outputs
    if safe is None:
        raise ValueError(f"machine {machine.name!r} declares no safe_outputs; a real-time run "
                         "needs them to stop the actuators on a fault")
    for item in machine.outputs:
        if safe.get(item.name) not in item.values:
            raise ValueError(f"safe output {item.name}={safe.get(item.name)!r} is not one of "
                             f"{list(item.values)!r}")
    return MappingProxyType({item.name: safe[item.name] for item in machine.outputs})


STOP_SIGNALS = ("SIGINT", "SIGTERM", "SIGHUP", "SIGPIPE")
"""The signals :func:`handle_signals` turns into a clean stop (those the platform has)."""


@contextmanager
def on_signals(names: Sequence[str], callback: Callable[[str], None]) -> Iterator[None]:
    """While inside, each of the signals ``names`` (those the platform has) calls ``callback``
    with the signal's name; the previous handlers come back on leaving. Main thread only:
    elsewhere Python cannot install handlers, and nothing is changed.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_signal(signum: int, frame: FrameType | None) -> None:
        callback(signal.Signals(signum).name)

    signals = [getattr(signal, name) for name in names if hasattr(signal, name)]
    previous = {sig: signal.signal(sig, on_signal) for sig in signals}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


@contextmanager
def handle_signals(runner: RealtimeRunner) -> Iterator[None]:
    """While inside, SIGINT, SIGTERM, SIGHUP and SIGPIPE stop ``runner`` cleanly (main thread
    only): the run ends before its next tick on the safe outputs, its reason the signal's name.

    SIGHUP is what a robot's run gets when the ssh session closes; SIGPIPE when the program
    reading its output (``| head``) exits. Left to their defaults they would kill the process
    with the motors as they were.
    """
    with on_signals(STOP_SIGNALS, runner.stop):
        yield
