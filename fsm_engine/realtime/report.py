"""What a real-time run measured: per-tick lateness, overruns, faults, and why it stopped.

Plain data and arithmetic; imports nothing from fsm_engine but :mod:`.faults`.
"""

from __future__ import annotations

import math
from array import array
from collections.abc import Mapping
from dataclasses import dataclass, field

from .faults import Fault

__all__ = ["LatenessStats", "RunReport", "TimingLog"]


@dataclass(frozen=True, slots=True)
class LatenessStats:
    """Lateness of the ticks' wake-ups after their deadlines, in milliseconds.

    Attributes:
        count: ticks measured.
        drift_ms: lateness of the last tick minus that of the first: with absolute deadlines it
            stays within one tick's jitter however long the run.
    """

    count: int
    mean_ms: float
    p99_ms: float
    max_ms: float
    drift_ms: float

    def __str__(self) -> str:
        return (f"lateness mean {self.mean_ms:.3f} ms, p99 {self.p99_ms:.3f} ms, "
                f"max {self.max_ms:.3f} ms over {self.count} ticks; drift {self.drift_ms:+.3f} ms")


class TimingLog:
    """Lateness samples in nanoseconds (8 bytes a tick: a day at 100 ms is under 7 MB)."""

    def __init__(self) -> None:
        self._late_ns = array("q")

    def add(self, late_ns: int) -> None:
        """Record one tick's lateness."""
        self._late_ns.append(late_ns)

    def stats(self) -> LatenessStats:
        """Mean, 99th percentile (nearest rank), maximum and drift of what was recorded."""
        samples = self._late_ns
        if not samples:
            return LatenessStats(0, 0.0, 0.0, 0.0, 0.0)
        ordered = sorted(samples)
        rank = max(0, math.ceil(0.99 * len(ordered)) - 1)
        return LatenessStats(
            count=len(samples),
            mean_ms=sum(samples) / len(samples) / 1e6,
            p99_ms=ordered[rank] / 1e6,
            max_ms=ordered[-1] / 1e6,
            drift_ms=(samples[-1] - samples[0]) / 1e6,
        )


@dataclass(frozen=True, slots=True)
class RunReport:
    """The end-of-run report.

    Attributes:
        ticks: runner ticks after tick 0 (wall-clock ticks, stepped or not).
        steps: ticks at which the machine stepped (faulty ticks do not step it).
        lateness: wake-up lateness figures.
        overruns: ticks whose outputs were ready after the next tick's deadline.
        faults: every fault, in order.
        reason: why the run ended: ``"done"``, ``"final"`` (a final state was entered),
            ``"fault"``, ``"SIGINT"``, ``"SIGTERM"`` ...
        final_outputs: what the actuators were left with (the safe outputs).
    """

    ticks: int
    steps: int
    lateness: LatenessStats
    overruns: int
    faults: tuple[Fault, ...]
    reason: str
    final_outputs: Mapping[str, str] = field(default_factory=dict)

    def lines(self) -> list[str]:
        """The report as text lines, for people."""
        lines = [f"realtime: {self.ticks} ticks ({self.steps} stepped), stopped: {self.reason}",
                 f"realtime: {self.lateness}",
                 f"realtime: {self.overruns} overruns, {len(self.faults)} faults"]
        lines += [f"realtime: fault: {fault}" for fault in self.faults]
        shown = ", ".join(f"{name}={value}" for name, value in self.final_outputs.items())
        lines.append(f"realtime: outputs left at safe values: {shown}")
        return lines
