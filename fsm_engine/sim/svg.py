"""The picture of a run as SVG text: no dependency, a few kilobytes, readable in any browser.

Draws a :class:`~fsm_engine.sim.scene.Scene`; decides only pixels and fonts. Pure (returns
text); never imports the cli.
"""

from __future__ import annotations

import math
from html import escape

from .scene import LINE_COLOUR, Scene
from .world import Box, Pose

__all__ = ["render_svg"]

_FIT_W, _FIT_H = 760.0, 540.0  # the arena is scaled to fit this box, in pixels
_MARGIN = 24.0
_TOP = 74.0  # room for the title and subtitle
_LEGEND_W = 250.0
_FONT = "font-family='Helvetica, Arial, sans-serif'"


class _Frame:
    """Arena metres → SVG pixels (y flipped: the arena's y points up)."""

    def __init__(self, scene: Scene) -> None:
        self.scale = min(_FIT_W / scene.width, _FIT_H / scene.height)
        self.height = scene.height

    def x(self, metres: float) -> float:
        return _MARGIN + metres * self.scale

    def y(self, metres: float) -> float:
        return _TOP + (self.height - metres) * self.scale

    def point(self, x: float, y: float) -> str:
        return f"{self.x(x):.1f},{self.y(y):.1f}"


def _arena(scene: Scene, f: _Frame) -> list[str]:
    w, h = scene.width * f.scale, scene.height * f.scale
    out = [f"<rect x='{_MARGIN}' y='{_TOP}' width='{w:.1f}' height='{h:.1f}' fill='#fbfbf6'/>"]
    for metre in range(1, math.ceil(scene.width)):
        out.append(f"<line x1='{f.x(metre):.1f}' y1='{_TOP}' x2='{f.x(metre):.1f}' "
                   f"y2='{_TOP + h:.1f}' stroke='#ececec'/>")
    for metre in range(1, math.ceil(scene.height)):
        out.append(f"<line x1='{_MARGIN}' y1='{f.y(metre):.1f}' x2='{_MARGIN + w:.1f}' "
                   f"y2='{f.y(metre):.1f}' stroke='#ececec'/>")
    for line in scene.lines:
        points = " ".join(f.point(x, y) for x, y in line.points)
        out.append(f"<polyline class='line' points='{points}' fill='none' stroke='{LINE_COLOUR}' "
                   f"stroke-width='{max(line.width * f.scale, 1.0):.1f}' "
                   "stroke-linejoin='round'/>")
    for item in scene.obstacles:
        if isinstance(item, Box):
            xmin, _, _, ymax = item.bounds
            out.append(f"<rect x='{f.x(xmin):.1f}' y='{f.y(ymax):.1f}' "
                       f"width='{item.width * f.scale:.1f}' height='{item.height * f.scale:.1f}' "
                       "fill='#b9b9b9' stroke='#555' stroke-width='1.5'/>")
        else:
            out.append(f"<circle cx='{f.x(item.x):.1f}' cy='{f.y(item.y):.1f}' "
                       f"r='{item.radius * f.scale:.1f}' fill='#b9b9b9' stroke='#555' "
                       "stroke-width='1.5'/>")
    out.append(f"<rect x='{_MARGIN}' y='{_TOP}' width='{w:.1f}' height='{h:.1f}' fill='none' "
               "stroke='#333' stroke-width='4'/>")
    return out


def _path(scene: Scene, f: _Frame) -> list[str]:
    out = ["<g fill='none' stroke-width='2.2' stroke-linejoin='round' stroke-linecap='round' "
           "opacity='0.85'>"]
    for stroke in scene.strokes:
        points = " ".join(f.point(x, y) for x, y in stroke.points)
        out.append(f"<polyline stroke='{stroke.colour}' points='{points}'/>")
    out.append("</g><g stroke='white' stroke-width='0.8'>")
    for spot in scene.spots:
        (x, y), = spot.points
        out.append(f"<circle cx='{f.x(x):.1f}' cy='{f.y(y):.1f}' r='3.2' fill='{spot.colour}'/>")
    out.append("</g>")
    return out


def _robot(pose: Pose, radius: float, f: _Frame, filled: bool, label: str) -> list[str]:
    cx, cy, r = f.x(pose.x), f.y(pose.y), max(radius * f.scale, 6.0)
    # "start" goes below the robot and "end" above, so they stay readable when close.
    label_y = cy + r + 15 if not filled else cy - r - 5
    nose_x, nose_y = cx + r * math.cos(pose.heading), cy - r * math.sin(pose.heading)
    fill = "#222" if filled else "white"
    line = "white" if filled else "#222"
    return [f"<circle cx='{cx:.1f}' cy='{cy:.1f}' r='{r:.1f}' fill='{fill}' stroke='#222' "
            "stroke-width='2' fill-opacity='0.85'/>",
            f"<line x1='{cx:.1f}' y1='{cy:.1f}' x2='{nose_x:.1f}' y2='{nose_y:.1f}' "
            f"stroke='{line}' stroke-width='2.5'/>",
            f"<text x='{cx:.1f}' y='{label_y:.1f}' text-anchor='middle' font-size='13' "
            f"font-weight='bold' {_FONT} fill='#222' stroke='white' stroke-width='3' "
            f"paint-order='stroke'>{label}</text>"]


def _collision(x: float, y: float) -> list[str]:
    return [f"<circle cx='{x:.1f}' cy='{y:.1f}' r='7' fill='#ffe600' stroke='#c00' "
            "stroke-width='2'/>",
            f"<path d='M{x - 4:.1f},{y - 4:.1f} L{x + 4:.1f},{y + 4:.1f} M{x - 4:.1f},"
            f"{y + 4:.1f} L{x + 4:.1f},{y - 4:.1f}' stroke='#c00' stroke-width='2'/>"]


def _legend(scene: Scene, left: float) -> list[str]:
    out = [f"<text x='{left}' y='{_TOP + 12}' font-size='14' font-weight='bold' {_FONT}>"
           "Path by state (time in state)</text>"]
    y = _TOP + 36
    for entry in scene.legend:
        out.append(f"<line x1='{left}' y1='{y - 4}' x2='{left + 26}' y2='{y - 4}' "
                   f"stroke='{entry.colour}' stroke-width='4' stroke-linecap='round'/>")
        out.append(f"<text x='{left + 34}' y='{y}' font-size='13' {_FONT}>{escape(entry.state)}"
                   f"  {entry.seconds:.1f} s ({100 * entry.share:.0f} %)</text>")
        y += 22
    y += 10
    out.append(f"<circle cx='{left + 13}' cy='{y - 4}' r='3.2' fill='#555'/>")
    out.append(f"<text x='{left + 34}' y='{y}' font-size='13' {_FONT}>dot: stopped or turning "
               "on the spot</text>")
    y += 24
    out += _collision(left + 13, y - 4)
    out.append(f"<text x='{left + 34}' y='{y}' font-size='13' {_FONT}>collision "
               "(start of a contact)</text>")
    return out


def _scale_bar(scene: Scene, f: _Frame) -> str:
    y = _TOP + scene.height * f.scale + 22
    x1, x2 = _MARGIN, _MARGIN + f.scale
    return (f"<path d='M{x1},{y - 5} V{y} H{x2:.1f} V{y - 5}' fill='none' stroke='#333' "
            f"stroke-width='1.5'/><text x='{x2 + 6:.1f}' y='{y + 4}' font-size='12' {_FONT}>"
            "1 m (grid lines every metre)</text>")


def render_svg(scene: Scene) -> str:
    """The scene as a standalone SVG document."""
    f = _Frame(scene)
    arena_w, arena_h = scene.width * f.scale, scene.height * f.scale
    legend_left = _MARGIN + arena_w + 24
    width = legend_left + _LEGEND_W
    height = max(_TOP + arena_h + 40, _TOP + 40 + 22 * len(scene.legend) + 70)
    body = [
        f"<svg xmlns='http://www.w3.org/2000/svg' width='{width:.0f}' height='{height:.0f}' "
        f"viewBox='0 0 {width:.0f} {height:.0f}'>",
        f"<title>{escape(scene.title)}</title>",
        "<rect width='100%' height='100%' fill='white'/>",
        f"<text x='{_MARGIN}' y='30' font-size='20' font-weight='bold' {_FONT}>"
        f"{escape(scene.title)}</text>",
        f"<text x='{_MARGIN}' y='54' font-size='14' fill='#444' {_FONT}>"
        f"{escape(scene.subtitle)}</text>",
        *_arena(scene, f),
        *_path(scene, f),
    ]
    for x, y in scene.collisions:
        body += _collision(f.x(x), f.y(y))
    body += _robot(scene.start, scene.robot_radius, f, False, "start")
    body += _robot(scene.end, scene.robot_radius, f, True, "end")
    body.append(_scale_bar(scene, f))
    body += _legend(scene, legend_left)
    body.append("</svg>")
    return "\n".join(body) + "\n"
