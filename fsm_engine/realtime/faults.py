"""Faults of a real-time run, the fail-safe policy, and provider calls bounded by a deadline.

A call that hangs cannot be killed in Python: :class:`DeadlineCaller` runs calls on one daemon
worker thread, gives up on a call after the deadline (a fault) and abandons it; while it is still
hanging every later call fails at once too, and its late answer is thrown away. The runner gives
the input provider, the random provider and each actuator a caller of its own, so one that hangs
cannot block the others (the safe outputs reach every actuator that still answers).
:class:`DeadlineReader` is the input provider's. Imports only the model and the provider
Protocols.
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from enum import Enum
from typing import Any, TypeVar

from ..model import RawValue
from ..providers.base import InputProvider

_A = TypeVar("_A")
_R = TypeVar("_R")

__all__ = ["DeadlineCaller", "DeadlineReader", "Fault", "FaultKind", "Policy", "ReadTimeoutError"]


class FaultKind(str, Enum):
    """What went wrong at a tick."""

    INPUT_ERROR = "input-error"
    """The input provider raised."""
    INPUT_DOMAIN = "input-domain"
    """The input provider returned something outside the declared raw domain (or no mapping)."""
    INPUT_TIMEOUT = "input-timeout"
    """The input provider did not answer within the deadline."""
    RANDOM_ERROR = "random-error"
    """The random provider raised or returned a value outside the source's values."""
    RANDOM_TIMEOUT = "random-timeout"
    """The random provider did not answer a draw within the deadline."""
    OVERRUN = "overrun"
    """The tick's outputs were ready longer after its deadline than the overrun limit allows."""
    OUTPUT_ERROR = "output-error"
    """An actuator raised while being written; the run always stops."""
    OUTPUT_TIMEOUT = "output-timeout"
    """An actuator did not return from a write within the deadline; the run always stops."""
    VARIABLE_RANGE = "variable-range"
    """An action would put a variable outside its range (S22); the run always stops."""


class Policy(str, Enum):
    """What the runner does after a fault (it always drives the safe outputs first)."""

    STOP = "stop"
    """End the run."""
    HOLD_SAFE = "hold-safe"
    """Keep ticking with the safe outputs until N ticks in a row are sane, then resume."""


@dataclass(frozen=True, slots=True)
class Fault:
    """One fault: the runner tick it happened at, its kind and what happened."""

    tick: int
    kind: FaultKind
    message: str

    def __str__(self) -> str:
        return f"tick {self.tick}: {self.kind.value}: {self.message}"

    def record(self) -> dict[str, object]:
        """The fault as a JSON-ready dict for traces."""
        return {"tick": self.tick, "kind": self.kind.value, "message": self.message}


class ReadTimeoutError(Exception):
    """A provider (inputs, random or an actuator) did not answer within the deadline."""


_Result = tuple[int, object]
"""A call's request number and what the function returned or raised."""
_Request = tuple[int, Callable[[Any], object], object]


class DeadlineCaller:
    """Calls functions on a worker thread, waiting at most ``deadline_s`` for each call.

    Args:
        deadline_s: seconds to wait for an answer.
        name: the worker thread's name.
    """

    def __init__(self, deadline_s: float, name: str = "fsm-engine-provider") -> None:
        self._deadline_s = deadline_s
        self._requests: queue.SimpleQueue[_Request | None] = queue.SimpleQueue()
        self._results: queue.SimpleQueue[_Result] = queue.SimpleQueue()
        self._sequence = 0
        self._hanging: int | None = None
        # A daemon: a call that never returns must not keep the process alive at exit.
        self._thread = threading.Thread(target=self._work, name=name, daemon=True)
        self._thread.start()

    def _work(self) -> None:
        while (request := self._requests.get()) is not None:
            sequence, function, argument = request
            try:
                got: object = function(argument)
            except BaseException as exc:  # handed to the caller, which reports it
                got = exc
            self._results.put((sequence, got))

    def _still_hanging(self) -> bool:
        while self._hanging is not None:
            try:
                sequence, _ = self._results.get_nowait()
            except queue.Empty:
                return True
            if sequence == self._hanging:
                self._hanging = None  # it answered at last; the answer is stale, dropped
        return False

    def call(self, function: Callable[[_A], _R], argument: _A) -> _R:
        """``function(argument)``, run on the worker.

        Raises:
            ReadTimeoutError: no answer within the deadline, or an earlier call is still hanging.
            Exception: whatever ``function`` raised.
        """
        if self._still_hanging():
            raise ReadTimeoutError(f"an earlier call (request {self._hanging}) is still hanging")
        self._sequence += 1
        self._requests.put((self._sequence, function, argument))
        try:
            _, got = self._results.get(timeout=self._deadline_s)
        except queue.Empty:
            self._hanging = self._sequence
            raise ReadTimeoutError(f"no answer within {self._deadline_s * 1000:g} ms; "
                                   "the call is abandoned") from None
        # One request is in flight at a time, so the answer is ours. Whatever the function
        # returned goes on as it is: the interpreter refuses a bad answer, as without a thread.
        if isinstance(got, BaseException):
            raise got
        return got  # type: ignore[return-value]

    def close(self) -> None:
        """Let the worker end once its current call (if any) returns."""
        self._requests.put(None)


class DeadlineReader:
    """Reads an input provider through a :class:`DeadlineCaller` of its own.

    Args:
        provider: the input provider to read.
        deadline_s: seconds to wait for an answer.
    """

    def __init__(self, provider: InputProvider, deadline_s: float) -> None:
        self._read = provider.read
        self._caller = DeadlineCaller(deadline_s, "fsm-engine-inputs")

    def read(self, time_ms: int) -> Mapping[str, RawValue]:
        """What the provider returns for ``time_ms``.

        Raises:
            ReadTimeoutError: no answer within the deadline, or an earlier read is still hanging.
            Exception: whatever the provider raised.
        """
        return self._caller.call(self._read, time_ms)

    def close(self) -> None:
        """Let the worker end once its current read (if any) returns."""
        self._caller.close()
