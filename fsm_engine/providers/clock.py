"""Clocks: a virtual clock (the default, instant) and the monotonic wall clock.

Both implement :class:`~fsm_engine.providers.base.Clock`: integer nanoseconds since the clock
started.
"""

from __future__ import annotations

import time

__all__ = ["MonotonicClock", "VirtualClock"]

# A sleep returns this long before the deadline at most, then the clock is read again; so an
# oversleeping time.sleep never makes a deadline late by its whole request.
_SLEEP_SLICE_NS = 50_000_000


class VirtualClock:
    """Simulated time: ``sleep_until_ns`` jumps there at once, so runs are as fast as the CPU."""

    def __init__(self) -> None:
        self._now_ns = 0

    def now_ns(self) -> int:
        """The time last slept until."""
        return self._now_ns

    def sleep_until_ns(self, deadline_ns: int) -> None:
        """Advance to ``deadline_ns`` (never backwards)."""
        self._now_ns = max(self._now_ns, deadline_ns)


class MonotonicClock:
    """Wall-clock time from :func:`time.monotonic_ns`, counted from construction."""

    def __init__(self) -> None:
        self._start_ns = time.monotonic_ns()

    def now_ns(self) -> int:
        """Nanoseconds since the clock was made."""
        return time.monotonic_ns() - self._start_ns

    def sleep_until_ns(self, deadline_ns: int) -> None:
        """Sleep until ``deadline_ns`` after the start; absolute, so delays do not accumulate."""
        while (remaining := deadline_ns - self.now_ns()) > 0:
            time.sleep(min(remaining, _SLEEP_SLICE_NS) / 1e9)
