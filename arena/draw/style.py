"""Colours and marks of every picture: the semantic palette, robot colours, event markers.

A canvas resolves colour *names* (``"obstacle"``, ``"robot"``, ``"bump_lit"``) through
:data:`PALETTE`, so a theme is one dict, and every back end (the live view, videos, report
plots) draws an event type with the one marker of :data:`EVENT_STYLES`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from ..robot import Robot

__all__ = ["RGBA", "PALETTE", "ROBOT_COLORS", "EVENT_STYLES", "TOP_MARKERS", "resolve_color", "robot_color",
           "shade"]

RGBA = tuple[int, int, int, int]

# Semantic colours: the canvas resolves names through this table, so a theme is one dict.
PALETTE: dict[str, RGBA] = {
    "background": (46, 48, 56, 255),      # outside the world rectangle
    "free": (248, 248, 244, 255),
    "obstacle": (92, 94, 106, 255),
    "obstacle_edge": (52, 54, 64, 255),
    "border": (30, 32, 38, 255),
    "movable": (214, 176, 122, 255),
    "movable_edge": (140, 98, 52, 255),
    "zone": (70, 150, 255, 56),
    "zone_edge": (40, 110, 220, 255),
    "goal": (30, 160, 70, 255),
    "ray": (255, 150, 150, 255),
    "hit": (215, 30, 30, 255),
    "cone": (255, 170, 0, 70),
    "cone_edge": (220, 130, 0, 255),
    "cone_empty": (200, 170, 120, 255),
    "bump_off": (70, 70, 78, 255),
    "bump_lit": (255, 225, 0, 255),
    "contact": (255, 0, 200, 255),
    "wheel": (24, 24, 28, 255),
    "wheel_steered": (40, 40, 150, 255),
    "wheel_edge": (200, 200, 210, 255),
    "axle": (60, 60, 66, 255),
    "heading": (16, 16, 20, 255),
    "robot_edge": (20, 20, 24, 255),
    "selected": (255, 60, 160, 255),
    "gps": (0, 140, 140, 255),
    "event": (120, 120, 130, 255),
    "hit_point": (220, 20, 20, 255),
    "leave_point": (20, 160, 40, 255),
    "discontinuity": (255, 140, 0, 255),
    "local_minimum": (140, 60, 200, 255),
    "collision": (255, 110, 0, 255),
    "mode": (0, 120, 200, 255),
    "path": (0, 150, 150, 255),
    "m_line": (150, 80, 200, 255),
    "text": (20, 20, 24, 255),
    "hud_text": (240, 240, 240, 255),
    "hud_bg": (20, 22, 28, 190),
}

# Robot colours in order of the robots in the scenario (matplotlib's tab10, which the
# report's plots use too, so pictures and the live view agree).
ROBOT_COLORS: tuple[str, ...] = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                 "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")

# event type -> (marker kind, colour); unknown types get ("o", "event"); "" draws no marker
# (a polyline event: planned paths, m-lines).
EVENT_STYLES: dict[str, tuple[str, str]] = {
    "hit_point": ("x", "hit_point"),
    "leave_point": ("+", "leave_point"),
    "discontinuity": ("o", "discontinuity"),
    "local_minimum": ("v", "local_minimum"),
    "collision": ("o", "collision"),
    "mode": ("o", "mode"),
    "path": ("", "path"),
    "m_line": ("", "m_line"),
    "mline": ("", "m_line"),
}

#: markers drawn on top of the others (the points where a navigation algorithm decides)
TOP_MARKERS = frozenset({"hit_point", "leave_point", "discontinuity", "local_minimum"})

_NAMED_CACHE: dict[str, RGBA] = {}


def resolve_color(color: str) -> RGBA:
    """RGBA of a palette name, ``#rrggbb[aa]`` or a matplotlib colour name.

    >>> resolve_color("obstacle"), resolve_color("#ff000080"), resolve_color("red")
    ((92, 94, 106, 255), (255, 0, 0, 128), (255, 0, 0, 255))
    """
    if color in PALETTE:
        return PALETTE[color]
    if color in _NAMED_CACHE:
        return _NAMED_CACHE[color]
    if color.startswith("#") and len(color) in (7, 9):
        vals = [int(color[i:i + 2], 16) for i in range(1, len(color), 2)]
        rgba = (vals[0], vals[1], vals[2], vals[3] if len(vals) == 4 else 255)
    else:
        from matplotlib.colors import to_rgba  # only for named colours given in YAML (an extra)
        rgba = tuple(int(round(255 * c)) for c in to_rgba(color))  # type: ignore[assignment]
    _NAMED_CACHE[color] = rgba
    return rgba


def robot_color(robot: "Robot") -> str:
    """The robot's ``color`` from its YAML, else its place in :data:`ROBOT_COLORS`."""
    return robot.color or ROBOT_COLORS[robot.index % len(ROBOT_COLORS)]


def shade(color: str, factor: float) -> str:
    """A lighter (factor > 1: towards white) or darker (factor < 1) hex colour."""
    r, g, b, _ = resolve_color(color)
    if factor >= 1.0:
        t = min(1.0, factor - 1.0)
        r, g, b = (int(c + (255 - c) * t) for c in (r, g, b))
    else:
        r, g, b = (int(c * factor) for c in (r, g, b))
    return f"#{r:02x}{g:02x}{b:02x}"
