"""Arena files: YAML (strict, with positions) → ``schemas/arena.schema.json`` → :class:`Arena`.

The shipped arenas live in ``fsm_engine/sim/arenas/`` and are found by
:func:`fsm_engine.documents.shipped_file`, from a checkout and from an installed wheel. Touches
files; never imports the interpreter or the cli.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any

from ..codes import E603, E612, E621
from ..documents import YamlDocument, shipped_names
from ..errors import Diagnostic, Location, ScriptError, clip, did_you_mean
from ._files import problem, read_checked, read_shipped, read_user_file
from .world import Arena, Box, Circle, Line, Obstacle, Pose, clearance

__all__ = ["DEFAULT_ARENA", "load_arena", "load_arena_text", "shipped_arenas"]

DEFAULT_ARENA = "clutter"
"""The arena ``fsm-engine simulate`` uses without ``--arena``: one where the robot must turn."""


def shipped_arenas() -> tuple[str, ...]:
    """Names of the arenas shipped with fsm-engine, sorted."""
    return shipped_names("arenas")


def load_arena(name_or_path: str | os.PathLike[str]) -> Arena:
    """Load a shipped arena by name (``"corridor"``) or an arena file by path.

    Raises:
        ScriptError: the file cannot be read or is not a valid arena; every problem is listed.
    """
    text = os.fspath(name_or_path)
    if text in shipped_arenas():
        return _build(read_shipped(f"arenas/{text}.yaml", f"arena {text}", "arena"))
    # os.path.exists, not Path.exists: it is False (not OSError) for a name too long to exist.
    if not os.path.exists(text) and os.sep not in text and not text.endswith((".yaml", ".yml")):
        raise ScriptError([Diagnostic(E612, f"no shipped arena called {clip(text)!r}",
                                      Location(clip(text)),
                                      hint=did_you_mean(text, shipped_arenas())
                                      or f"shipped: {', '.join(shipped_arenas())}; "
                                      "or give the path of an arena file")])
    return _build(read_user_file(text, "arena"))


def load_arena_text(text: str, source: str = "<string>") -> Arena:
    """Load an arena from YAML text; ``source`` names it in diagnostics.

    Raises:
        ScriptError: the text is not a valid arena.
    """
    return _build(read_checked(text.encode("utf-8"), source, "arena"))


def _obstacle(entry: dict[str, dict[str, float]]) -> Obstacle:
    if "box" in entry:
        box = entry["box"]
        return Box(float(box["x"]), float(box["y"]), float(box["width"]),
                   float(box["height"]))
    circle = entry["circle"]
    return Circle(float(circle["x"]), float(circle["y"]), float(circle["radius"]))


LINE_WIDTH = 0.02
"""Metres: a line's width when the arena leaves it out (electrical tape is 19 mm)."""


def _line(entry: Mapping[str, Any]) -> Line:
    points = tuple((float(x), float(y)) for x, y in entry["points"])
    if entry.get("closed", False) is True:
        points += points[:1]
    return Line(points, float(entry.get("width", LINE_WIDTH)))


def _line_problems(doc: YamlDocument) -> list[Diagnostic]:
    data = doc.data
    width, height = float(data["size"]["width"]), float(data["size"]["height"])
    found = []
    for i, entry in enumerate(data.get("lines", [])):
        for j, (x, y) in enumerate(entry["points"]):
            if not (0 <= x <= width and 0 <= y <= height):
                found.append(problem(doc, E621, f"line point ({x:g}, {y:g}) is outside the "
                                     f"walls (0 to {width:g}, 0 to {height:g})",
                                     ("lines", i, "points", j),
                                     hint="a line is drawn on the floor inside the arena"))
    return found


def _build(doc: YamlDocument) -> Arena:
    data = doc.data
    found = _line_problems(doc)
    if found:
        raise ScriptError(found)
    start = data["start"]
    arena = Arena(
        name=data["name"],
        width=float(data["size"]["width"]),
        height=float(data["size"]["height"]),
        obstacles=tuple(_obstacle(entry) for entry in data.get("obstacles", [])),
        start=Pose(float(start["x"]), float(start["y"]),
                   math.radians(float(start.get("heading", 0)))),
        description=data.get("description", ""),
        source=doc.source,
        lines=tuple(_line(entry) for entry in data.get("lines", [])),
    )
    if clearance(arena, 0.0, arena.start.x, arena.start.y) < 0:
        raise ScriptError([problem(doc, E603, "the start point is inside an obstacle or "
                                   "outside the walls", ("start",),
                                   hint="move start to free floor")])
    return arena
