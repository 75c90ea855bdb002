"""Signals that end a plain (not real-time) run with a record of why.

The real-time runner has its own handler (:func:`fsm_engine.realtime.handle_signals`) that stops
it before the next tick with the safe outputs. A plain run has no actuators: SIGTERM and SIGHUP
raise :class:`SignalStop` (like SIGINT raises ``KeyboardInterrupt``) so that the trace's end
record names the signal instead of ``done``.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from ..realtime.runner import on_signals

STOP_SIGNALS = ("SIGTERM", "SIGHUP")


class SignalStop(Exception):  # noqa: N818 - a stop request, not an error
    """A signal asked a plain run to end; ``name`` is the signal's name (``"SIGTERM"``)."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.name = name


@contextmanager
def stop_on_signals() -> Iterator[None]:
    """While inside, SIGTERM and SIGHUP raise :class:`SignalStop` (main thread only)."""
    with on_signals(STOP_SIGNALS, _raise_stop):
        yield


def _raise_stop(name: str) -> None:
    raise SignalStop(name)
