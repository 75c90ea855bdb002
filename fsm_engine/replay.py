"""Replay: re-run a machine on the inputs and random draws recorded in a trace and compare.

Each tick gets exactly the raw inputs recorded for it, and each random source the value recorded
for that tick and source; a draw the recording does not have is itself a divergence. Compared
per tick: state, outputs, the variables (when the trace records them, S24) and the fired
transition (by source and target, so reordering or rewording a guard without changing behaviour
is not a divergence). Imports the interpreter, the
model and the trace reader; never the CLI.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from .actions import VariableRangeError
from .errors import ProviderError
from .interpreter import Interpreter, Snapshot
from .model import Machine, RandomSource, RawValue
from .trace import Trace, TraceTick, file_sha256

__all__ = ["Divergence", "ReplayResult", "replay"]


@dataclass(frozen=True, slots=True)
class Divergence:
    """The first tick where the re-run differs from the recording.

    Attributes:
        line: the tick's line in the trace file.
        what: ``"state"``, ``"outputs"``, ``"variables"``, ``"fired"``,
            ``"draws"`` (a draw the trace does not
            record, or a recorded value the source does not have), ``"inputs"`` (a recorded raw
            value the machine does not accept), or ``"tick"`` (tick lines are missing).
    """

    tick: int
    line: int
    what: str
    expected: Any
    got: Any

    def __str__(self) -> str:
        return (f"tick {self.tick} (trace line {self.line}): {self.what}: "
                f"expected {self.expected!r}, got {self.got!r}")


@dataclass(frozen=True, slots=True)
class ReplayResult:
    """What :func:`replay` found.

    Attributes:
        ticks: ticks compared.
        divergence: the first divergence, or ``None`` if the runs are identical.
        same_file: the machine file's SHA-256 equals the recorded one (``None``: unknown).
    """

    ticks: int
    divergence: Divergence | None
    same_file: bool | None


class _NotRecordedError(Exception):
    pass


def _recorded_draws(recorded: TraceTick) -> Callable[[RandomSource], RawValue]:
    """A tick's draw function: the value the trace recorded for each source, or refusal."""

    def draw(source: RandomSource) -> RawValue:
        if source.name not in recorded.draws:
            raise _NotRecordedError(source.name)
        return recorded.draws[source.name]

    return draw


def _fired(value: Mapping[str, Any] | None) -> str | None:
    return None if value is None else f"{value['from']} -> {value['to']}"


def _compare(recorded: TraceTick, got: Snapshot) -> Divergence | None:
    fired = None if got.fired is None else got.fired.label
    pairs = (("state", recorded.state, got.state),
             ("outputs", dict(recorded.outputs), dict(got.outputs)),
             ("variables", None if recorded.variables is None else dict(recorded.variables),
              dict(got.variables) if got.variables or recorded.variables is not None
              else None),
             ("fired", _fired(recorded.fired), fired))
    for what, expected, actual in pairs:
        if expected != actual:
            return Divergence(recorded.tick, recorded.line, what, expected, actual)
    return None


def _step_failure(recorded: TraceTick, exc: ProviderError) -> Divergence:
    cause = exc.__cause__
    if isinstance(cause, _NotRecordedError):
        return Divergence(recorded.tick, recorded.line, "draws", dict(recorded.draws),
                          f"a draw of {cause.args[0]}, which the trace does not record")
    if exc.provider == "random":  # a recorded draw the machine does not accept
        return Divergence(recorded.tick, recorded.line, "draws", dict(recorded.draws), str(exc))
    return Divergence(recorded.tick, recorded.line, "inputs", dict(recorded.inputs), str(exc))


def replay(trace: Trace, machine: Machine) -> ReplayResult:
    """Re-run ``machine`` on ``trace``'s recorded inputs and draws; stop at the first divergence.

    Ticks where a real-time run did not step the machine (faults) are skipped.
    """
    recorded_hash = trace.header.get("sha256")
    current_hash = file_sha256(machine.source)
    same = None if recorded_hash is None or current_hash is None else recorded_hash == current_hash
    interpreter = Interpreter(machine)
    compared = 0
    for recorded in (t for t in trace.ticks if t.stepped):
        if recorded.tick != interpreter.tick:
            if recorded.tick != interpreter.tick + 1:
                gap = Divergence(recorded.tick, recorded.line, "tick", interpreter.tick + 1,
                                 recorded.tick)
                return ReplayResult(compared, gap, same)
            try:
                interpreter.step_with(recorded.inputs, _recorded_draws(recorded))
            except ProviderError as exc:
                return ReplayResult(compared, _step_failure(recorded, exc), same)
            except VariableRangeError as exc:  # the recording went on; this machine cannot
                expected = None if recorded.variables is None else dict(recorded.variables)
                return ReplayResult(compared, Divergence(recorded.tick, recorded.line,
                                                         "variables", expected, str(exc)), same)
        divergence = _compare(recorded, interpreter.snapshot)
        if divergence is not None:
            return ReplayResult(compared, divergence, same)
        compared += 1
    return ReplayResult(compared, None, same)
