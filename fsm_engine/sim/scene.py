"""A run as a neutral picture: shapes in arena metres that the SVG and PNG renderers draw.

Extract once, render twice: ``svg`` and ``png`` only place what this module decides (colours,
which points make a stroke, where the markers go). Pure; never imports a renderer or the cli.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import cycle, pairwise

from .simulation import Run, Sample
from .summary import Summary
from .world import Line, Obstacle, Pose

__all__ = ["LINE_COLOUR", "PALETTE", "LegendEntry", "Scene", "Stroke", "build_scene"]

PALETTE = ("#2ca02c", "#d62728", "#ff7f0e", "#1f77b4", "#9467bd", "#8c564b", "#e377c2",
           "#17becf", "#bcbd22", "#7f7f7f")
"""State colours, in order of first use (repeating after ten); Move_forward-like states come
first in most tables."""

LINE_COLOUR = "#2b2b2b"
"""The colour of a line drawn on the floor: black tape."""

_IDLE_COLOUR = "#9a9a9a"
_STILL_M = 1e-4  # a period shorter than this is "standing still" (stopped or turning on the spot)


@dataclass(frozen=True, slots=True)
class Stroke:
    """Part of the path driven in one state: a polyline, or one point where it stood still."""

    state: str
    colour: str
    points: tuple[tuple[float, float], ...]


@dataclass(frozen=True, slots=True)
class LegendEntry:
    """A state, its colour and its share of the run's time."""

    state: str
    colour: str
    seconds: float
    share: float


@dataclass(frozen=True, slots=True)
class Scene:
    """Everything the picture shows, in arena coordinates (metres, y up)."""

    title: str
    subtitle: str
    width: float
    height: float
    obstacles: tuple[Obstacle, ...]
    strokes: tuple[Stroke, ...]
    spots: tuple[Stroke, ...]
    collisions: tuple[tuple[float, float], ...]
    start: Pose
    end: Pose
    robot_radius: float
    legend: tuple[LegendEntry, ...]
    lines: tuple[Line, ...] = ()
    """The lines drawn on the arena's floor, under the path."""


def _colours(run: Run) -> dict[str, str]:
    # The first state that only waits (no wheel turns) is grey; the rest take the palette.
    colours: dict[str, str] = {}
    robot = run.robot
    palette = cycle(PALETTE)
    for state in run.machine.states:
        left = robot.left.speeds.get(state.outputs.get(robot.left.output, ""), 0.0)
        right = robot.right.speeds.get(state.outputs.get(robot.right.output, ""), 0.0)
        idle = state.name == run.machine.initial and left == right == 0.0
        colours[state.name] = _IDLE_COLOUR if idle else next(palette)
    return colours


def _strokes(samples: tuple[Sample, ...], colours: dict[str, str]) -> tuple[
        list[Stroke], list[Stroke]]:
    # Period (k-1, k] was driven by the state of tick k-1.
    strokes: list[Stroke] = []
    spots: list[Stroke] = []
    state, points = "", list[tuple[float, float]]()
    for before, sample in pairwise(samples):
        if sample.distance <= _STILL_M:
            spot = Stroke(before.state, colours[before.state], ((before.x, before.y),))
            if not spots or spots[-1] != spot:
                spots.append(spot)
            continue
        if before.state != state or not points or points[-1] != (before.x, before.y):
            if len(points) > 1:
                strokes.append(Stroke(state, colours[state], tuple(points)))
            state, points = before.state, [(before.x, before.y)]
        points.append((sample.x, sample.y))
    if len(points) > 1:
        strokes.append(Stroke(state, colours[state], tuple(points)))
    return strokes, spots


def build_scene(run: Run, summary: Summary) -> Scene:
    """The picture of ``run``: the arena's lines, path coloured by state, collisions, start and
    end."""
    colours = _colours(run)
    strokes, spots = _strokes(run.samples, colours)
    first, last = run.samples[0], run.samples[-1]
    collisions = tuple(s.contact for before, s in pairwise(run.samples)
                       if s.contact is not None and before.contact is None)
    seed = f", {run.seed_label}" if run.seed_label else ""
    return Scene(
        title=f"{run.machine.name} in arena {run.arena.name}{seed}, {summary.seconds:g} s",
        subtitle=(f"{summary.distance:.1f} m driven, {summary.collisions} collisions, "
                  f"{summary.encounters} obstacles seen, {summary.stuck_seconds:.0f} s stuck"),
        width=run.arena.width,
        height=run.arena.height,
        obstacles=run.arena.obstacles,
        strokes=tuple(strokes),
        spots=tuple(spots),
        collisions=collisions,
        start=_pose(first),
        end=_pose(last),
        robot_radius=run.robot.body.radius,
        legend=tuple(LegendEntry(name, colours[name], secs, summary.share(name))
                     for name, secs in summary.time_in_state.items()),
        lines=run.arena.lines,
    )


def _pose(sample: Sample) -> Pose:
    return Pose(sample.x, sample.y, sample.heading)
