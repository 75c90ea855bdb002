"""What a simulation run amounts to: distance, time per state, collisions, stuck time, encounters.

Reads a :class:`~fsm_engine.sim.simulation.Run` only; pure. Never imports the cli.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from itertools import pairwise
from types import MappingProxyType

from .simulation import Run, Sample

__all__ = ["STUCK_WINDOW_MS", "Summary", "format_summary", "summarize"]

STUCK_WINDOW_MS = 5000
"""A stretch this long in which the robot stays within one body radius of where it was counts
as stuck. Longer than the obstacle-avoider's 3 s wait in Start, which is not being stuck."""


@dataclass(frozen=True, slots=True)
class Summary:
    """The numbers ``fsm-engine simulate`` prints.

    Attributes:
        time_in_state: seconds spent in each state, in the machine's declared order.
        collisions: contact episodes: touching a wall or obstacle after not touching one.
        contact_seconds: time spent touching something.
        stuck_seconds: time in stretches of :data:`STUCK_WINDOW_MS` or more without progress.
        encounters: times the obstacle sensor went from clear to seeing something.
    """

    seconds: float
    distance: float
    time_in_state: Mapping[str, float]
    collisions: int
    contact_seconds: float
    stuck_seconds: float
    encounters: int

    def share(self, state: str) -> float:
        """The fraction of the run spent in ``state``."""
        return self.time_in_state.get(state, 0.0) / self.seconds if self.seconds else 0.0


def _stuck_periods(samples: Sequence[Sample], period_ms: int, radius: float) -> int:
    window = max(1, STUCK_WINDOW_MS // period_ms)
    stuck = [False] * len(samples)
    limit = radius * radius
    for end in range(window, len(samples)):
        first = samples[end - window]
        if all((s.x - first.x) ** 2 + (s.y - first.y) ** 2 <= limit
               for s in samples[end - window + 1: end + 1]):
            for k in range(end - window + 1, end + 1):
                stuck[k] = True
    return sum(stuck)


def summarize(run: Run) -> Summary:
    """Add up a run; period (k-1, k] counts for the state of tick k-1, which drove it."""
    period_ms = run.machine.tick_ms
    ticks = dict.fromkeys(run.machine.state_names, 0)
    samples = run.samples
    collisions = contact = encounters = 0
    for before, sample in pairwise(samples):
        ticks[before.state] += 1
        if sample.contact is not None:
            contact += 1
            collisions += before.contact is None
        encounters += sample.seen and not before.seen
    seconds = period_ms / 1000
    return Summary(
        seconds=run.seconds,
        distance=sum(s.distance for s in samples),
        time_in_state=MappingProxyType({n: c * seconds for n, c in ticks.items()}),
        collisions=collisions,
        contact_seconds=contact * seconds,
        stuck_seconds=_stuck_periods(samples, period_ms, run.robot.body.radius) * seconds,
        encounters=encounters,
    )


def format_summary(run: Run, summary: Summary) -> str:
    """The summary as aligned lines for a terminal."""
    title = f"{run.machine.name} in arena {run.arena.name}, {summary.seconds:g} s"
    if run.seed_label:
        title += f", {run.seed_label}"
    width = max(len(n) for n in summary.time_in_state)
    lines = [title,
             f"  distance travelled   {summary.distance:.2f} m",
             "  time per state"]
    for name, secs in summary.time_in_state.items():
        lines.append(f"    {name:<{width}}  {secs:6.1f} s  {100 * summary.share(name):5.1f} %")
    lines += [f"  collisions           {summary.collisions} "
              f"({summary.contact_seconds:.1f} s in contact)",
              f"  time stuck           {summary.stuck_seconds:.1f} s "
              f"(>= {STUCK_WINDOW_MS / 1000:g} s within {run.robot.body.radius:g} m)",
              f"  obstacle encounters  {summary.encounters}"]
    return "\n".join(lines) + "\n"
