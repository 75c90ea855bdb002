"""The picture of a run as PNG, drawn with matplotlib (the optional ``png`` extra).

Draws the same :class:`~fsm_engine.sim.scene.Scene` as ``svg``. matplotlib is imported only when
a PNG is asked for; without it :func:`write_png` raises :class:`PngUnavailableError` saying what to
install. Writes one file; never imports the cli.
"""

from __future__ import annotations

import io
import os
from typing import Any

from ..errors import FsmError
from ..output import write_output_file
from .scene import LINE_COLOUR, Scene
from .world import Box

__all__ = ["MISSING_MATPLOTLIB", "PngUnavailableError", "render_png", "write_png"]

MISSING_MATPLOTLIB = ("PNG output needs matplotlib: pip install 'robot-fsm-engine[png]' "
                      "(or write an .svg, which needs nothing)")


class PngUnavailableError(FsmError):
    """matplotlib is not installed."""


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")  # no display: render straight to a file
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise PngUnavailableError(MISSING_MATPLOTLIB) from exc
    return plt


def write_png(scene: Scene, path: str | os.PathLike[str]) -> None:
    """Render ``scene`` to a PNG file at ``path`` (whole or not at all).

    Raises:
        PngUnavailableError: matplotlib is not installed.
        OutputError: the file cannot be written (E504).
    """
    write_output_file(path, render_png(scene))


def render_png(scene: Scene) -> bytes:
    """The PNG bytes of ``scene``.

    Raises:
        PngUnavailableError: matplotlib is not installed.
    """
    plt = _pyplot()
    from matplotlib.patches import Circle as CirclePatch
    from matplotlib.patches import Rectangle

    fig, ax = plt.subplots(figsize=(10, 10 * scene.height / scene.width + 1.2), dpi=100)
    ax.add_patch(Rectangle((0, 0), scene.width, scene.height, fill=False, lw=3))
    for item in scene.obstacles:
        if isinstance(item, Box):
            xmin, ymin, _, _ = item.bounds
            ax.add_patch(Rectangle((xmin, ymin), item.width, item.height, fc="#b9b9b9",
                                   ec="#555"))
        else:
            ax.add_patch(CirclePatch((item.x, item.y), item.radius, fc="#b9b9b9", ec="#555"))
    ax.set_xlim(-0.05, scene.width + 0.05)
    ax.set_ylim(-0.05, scene.height + 0.05)
    ax.set_aspect("equal")
    ax.apply_aspect()  # so that a metre's length in points is known: a line is metres wide
    (left, _), (right, _) = ax.transData.transform([(0.0, 0.0), (1.0, 0.0)])
    points_per_metre = (right - left) * 72 / fig.dpi
    for line in scene.lines:
        xs, ys = zip(*line.points, strict=True)
        ax.plot(xs, ys, color=LINE_COLOUR, lw=max(line.width * points_per_metre, 0.5),
                solid_joinstyle="round", zorder=1.5)
    for stroke in scene.strokes:
        xs, ys = zip(*stroke.points, strict=True)
        ax.plot(xs, ys, color=stroke.colour, lw=1.8, alpha=0.85)
    for spot in scene.spots:
        ax.plot(*spot.points[0], "o", color=spot.colour, ms=4)
    for x, y in scene.collisions:
        ax.plot(x, y, "X", color="#c00", ms=10, mec="#c00", mfc="#ffe600")
    for pose, colour, label in ((scene.start, "white", "start"), (scene.end, "#222", "end")):
        ax.add_patch(CirclePatch((pose.x, pose.y), scene.robot_radius, fc=colour, ec="#222"))
        ax.annotate(label, (pose.x, pose.y + scene.robot_radius * 1.3), ha="center",
                    weight="bold")
    for entry in scene.legend:
        ax.plot([], [], color=entry.colour, lw=4,
                label=f"{entry.state} {entry.seconds:.1f} s ({100 * entry.share:.0f} %)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), title="Path by state")
    ax.set_title(f"{scene.title}\n{scene.subtitle}", loc="left")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", bbox_inches="tight")
    plt.close(fig)
    return buffer.getvalue()
