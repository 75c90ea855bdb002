"""Clocks: a virtual clock (the default, instant) and the monotonic wall clock."""

from __future__ import annotations

import time

__all__ = ["MonotonicClock", "VirtualClock"]


class VirtualClock:
    """Simulated time: ``sleep_until`` jumps there at once, so runs are as fast as the CPU."""

    def __init__(self) -> None:
        self._now_ms = 0

    def now_ms(self) -> int:
        """The time last slept until."""
        return self._now_ms

    def sleep_until(self, time_ms: int) -> None:
        """Advance to ``time_ms`` (never backwards)."""
        self._now_ms = max(self._now_ms, time_ms)


class MonotonicClock:
    """Wall-clock time from :func:`time.monotonic_ns`, counted from construction."""

    def __init__(self) -> None:
        self._start_ns = time.monotonic_ns()

    def now_ms(self) -> int:
        """Whole milliseconds since the clock was made."""
        return (time.monotonic_ns() - self._start_ns) // 1_000_000

    def sleep_until(self, time_ms: int) -> None:
        """Sleep until ``time_ms`` after the start; absolute, so delays do not accumulate."""
        deadline_ns = self._start_ns + time_ms * 1_000_000
        while (remaining := deadline_ns - time.monotonic_ns()) > 0:
            time.sleep(remaining / 1e9)
