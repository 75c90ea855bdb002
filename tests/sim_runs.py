"""Hand-made simulation runs: samples written out tick by tick, so that what a run amounts to
(summary, scene, pictures) can be worked out by hand in the tests of those modules."""

from __future__ import annotations

from fsm_engine import load_machine
from fsm_engine.sim import Run, Sample, load_arena_text, robot_for
from tests.paths import MACHINES

ARENA = """\
format: 1
name: small
size: {width: 3, height: 2}
start: {x: 1, y: 1, heading: 0}
obstacles:
  - {box: {x: 2.5, y: 0.3, width: 0.4, height: 0.2}}
  - {circle: {x: 2.5, y: 1.5, radius: 0.2}}
"""

# tick: state after the tick, position, distance in the period before, contact, seen
SCRIPT = [
    (0, "Start", 1.0, 1.0, 0.0, None, False),
    (1, "Start", 1.0, 1.0, 0.0, None, False),         # standing still in Start
    (2, "Move_forward", 1.0, 1.0, 0.0, None, False),
    (3, "Move_forward", 1.1, 1.0, 0.1, None, False),  # driven by Move_forward
    (4, "Obstacle", 1.2, 1.0, 0.1, (1.3, 1.0), True),  # touches something, sees it
    (5, "Obstacle", 1.2, 1.0, 0.0, (1.3, 1.0), True),  # still touching: the same collision
    (6, "Move_back", 1.2, 1.0, 0.0, None, False),
    (7, "Move_back", 1.1, 1.0, 0.1, None, False),     # driven back by Move_back
]


def hand_run(script: list[tuple[int, str, float, float, float, tuple[float, float] | None,
                                bool]] | None = None, seed_label: str = "seed 1") -> Run:
    """The obstacle avoider's run in the small arena along ``script`` (default :data:`SCRIPT`)."""
    machine = load_machine(MACHINES / "obstacle_avoider.yaml")
    samples = tuple(Sample(tick, tick * machine.tick_ms, x, y, 0.0, state, distance, contact,
                           seen)
                    for tick, state, x, y, distance, contact, seen in script or SCRIPT)
    return Run(machine, load_arena_text(ARENA, "small.yaml"), robot_for(machine), seed_label,
               samples)


def still_run(ticks: int) -> Run:
    """A run that stands in Start at one spot for ``ticks`` ticks."""
    return hand_run([(k, "Start", 1.0, 1.0, 0.0, None, False) for k in range(ticks + 1)], "")
