"""Real-time running on a robot: the runner, its faults and fail-safe policy, and its report.

:class:`RealtimeRunner` ticks a machine by the monotonic clock, drives output providers
(actuators) and, on any fault or at the end, the machine's safe outputs. Imports the
interpreter and providers; never the loader, the CLI or gpiozero.
"""

from .faults import DeadlineCaller, DeadlineReader, Fault, FaultKind, Policy, ReadTimeoutError
from .report import LatenessStats, RunReport, TimingLog
from .runner import OutputsLike, RealtimeRunner, TickRecord, handle_signals

__all__ = [
    "DeadlineCaller",
    "DeadlineReader",
    "Fault",
    "FaultKind",
    "LatenessStats",
    "OutputsLike",
    "Policy",
    "ReadTimeoutError",
    "RealtimeRunner",
    "RunReport",
    "TickRecord",
    "TimingLog",
    "handle_signals",
]
