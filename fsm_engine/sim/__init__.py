"""A 2D simulation of a differential-drive robot, driven by a machine through its providers.

``world`` (geometry, kinematics, collisions) and ``sensor`` (the ray cone) are pure;
``arena`` and ``binding`` read the arena and robot files; ``robot_io`` holds the providers;
``simulation`` runs the ticks; ``summary``, ``scene``, ``svg`` and ``png`` report on a run.
Never imports the cli.
"""

from .arena import DEFAULT_ARENA, load_arena, load_arena_text, shipped_arenas
from .binding import Robot, check_binding, load_robot, load_robot_text, robot_for
from .simulation import MAX_SIMULATED_SECONDS, Run, Sample, simulate
from .summary import Summary, format_summary, summarize
from .world import Arena, Body, Box, Circle, Line, Pose, World

__all__ = [
    "DEFAULT_ARENA",
    "MAX_SIMULATED_SECONDS",
    "Arena",
    "Body",
    "Box",
    "Circle",
    "Line",
    "Pose",
    "Robot",
    "Run",
    "Sample",
    "Summary",
    "World",
    "check_binding",
    "format_summary",
    "load_arena",
    "load_arena_text",
    "load_robot",
    "load_robot_text",
    "robot_for",
    "shipped_arenas",
    "simulate",
    "summarize",
]
