"""Colours and marks of every picture: the semantic palette, robot and series colours, the
marker of each event kind, fonts and the contrast rules.

One table serves every back end (the live view, videos, run plots, batch figures), so a
robot, a controller or an event kind looks the same everywhere:

- :data:`PALETTE`: semantic colour names (``"obstacle"``, ``"bump_lit"``) a canvas resolves,
  so a theme is one dict;
- :data:`ROBOT_COLORS`: the colour-blind-safe Okabe-Ito palette (Okabe and Ito, *Color
  Universal Design*, 2002), one colour per robot in file order, and per controller in batch
  figures (:func:`series_color`);
- :data:`EVENT_STYLES`: the :class:`Mark` (marker, colour, size, legend label) of each
  controller event kind, plus :data:`GOAL_MARK`, :data:`START_MARK`, :data:`WAYPOINT_MARK`;
- :func:`beam_color`: a robot's lidar beams, thin and translucent in its own colour;
- :func:`contrast_text`: black or white text on a background, by its WCAG luminance.

>>> series_color(0), series_color(1), series_color(len(ROBOT_COLORS))
('#0072b2', '#e69f00', '#0072b2')
>>> EVENT_STYLES["hit_point"].marker, EVENT_STYLES["hit_point"].label
('x', 'hit point')
>>> contrast_text("#006837"), contrast_text("#fee08b")   # dark green, pale yellow
('#ffffff', '#000000')
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING, NamedTuple

if TYPE_CHECKING:  # pragma: no cover
    from ..robot import Robot

__all__ = ["RGBA", "PALETTE", "ROBOT_COLORS", "EVENT_STYLES", "TOP_MARKERS", "Mark", "GOAL_MARK", "START_MARK",
           "WAYPOINT_MARK", "MARKER_KINDS", "FONT_FAMILIES", "HUD_FONT_PX", "LABEL_FONT_PX", "BEAM_ALPHA",
           "resolve_color", "robot_color", "series_color", "shade", "beam_color", "event_mark", "luminance",
           "contrast_text", "contrast_ratio", "legible_on", "with_alpha"]

RGBA = tuple[int, int, int, int]

#: The Okabe-Ito palette without its black: distinct for the common colour-vision
#: deficiencies; one colour per robot (file order) and per controller in batch figures.
ROBOT_COLORS: tuple[str, ...] = ("#0072b2",   # blue
                                 "#e69f00",   # orange
                                 "#009e73",   # bluish green
                                 "#d55e00",   # vermillion
                                 "#cc79a7",   # reddish purple
                                 "#56b4e9",   # sky blue
                                 "#f0e442",   # yellow (last: faint on the light floor)
                                 "#000000")   # black

# Semantic colours: the canvas resolves names through this table, so a theme is one dict.
PALETTE: dict[str, RGBA] = {
    "background": (46, 48, 56, 255),      # outside the world rectangle
    "free": (248, 248, 244, 255),
    "obstacle": (92, 94, 106, 255),
    "obstacle_edge": (52, 54, 64, 255),
    "border": (30, 32, 38, 255),
    "movable": (214, 176, 122, 255),
    "movable_edge": (140, 98, 52, 255),
    "moving": (178, 160, 214, 255),        # an obstacle a behaviour moves: lavender
    "moving_edge": (98, 76, 150, 255),
    "zone": (86, 180, 233, 60),            # sky blue, translucent
    "zone_edge": (0, 114, 178, 255),
    "goal": (240, 228, 66, 255),           # Okabe-Ito yellow, dark-edged stars
    "ray": (230, 159, 0, 90),              # a beam of a sensor without a robot colour
    "hit": (213, 94, 0, 255),
    "cone": (230, 159, 0, 70),
    "cone_edge": (200, 120, 0, 255),
    "cone_empty": (200, 170, 120, 255),
    "bump_off": (70, 70, 78, 255),
    "bump_lit": (240, 228, 66, 255),
    "contact": (204, 121, 167, 255),
    "wheel": (24, 24, 28, 255),
    "wheel_steered": (40, 40, 150, 255),
    "wheel_edge": (200, 200, 210, 255),
    "axle": (60, 60, 66, 255),
    "heading": (16, 16, 20, 255),          # on a light body
    "heading_light": (250, 250, 250, 255),  # on a dark body
    "robot_edge": (20, 20, 24, 255),
    "selected": (204, 121, 167, 255),
    "gps": (0, 140, 140, 255),
    "grid_line": (120, 124, 136, 70),
    # event kinds (Okabe-Ito hues; the marker shape tells them apart too)
    "event": (120, 120, 130, 255),
    "hit_point": (213, 94, 0, 255),        # vermillion
    "leave_point": (0, 158, 115, 255),     # bluish green
    "discontinuity": (230, 159, 0, 255),   # orange
    "local_minimum": (204, 121, 167, 255),  # reddish purple
    "collision": (20, 20, 24, 255),        # near black
    "mode": (0, 114, 178, 255),            # blue
    "path": (0, 114, 178, 255),
    "m_line": (120, 120, 130, 255),
    "waypoint": (0, 114, 178, 255),
    "text": (20, 20, 24, 255),
    "hud_text": (240, 240, 240, 255),
    "hud_bg": (20, 22, 28, 200),
}

#: marker shapes a canvas draws: cross, plus, disk, down / up triangle, square, diamond,
#: star, small dot
MARKER_KINDS = ("x", "+", "o", "v", "^", "s", "d", "*", ".")


class Mark(NamedTuple):
    """How one kind of point is marked, in every picture.

    Attributes:
        marker: one of :data:`MARKER_KINDS`; ``""`` for a line event (``points``: planned
            paths, m-lines), drawn as a polyline.
        color: palette name or ``#rrggbb``.
        label: the legend and key text.
        size: marker size [px] in the view; plots scale it to points.
        top: drawn above the other markers (where a navigation algorithm decides).
    """

    marker: str
    color: str
    label: str
    size: int = 8
    top: bool = False


#: event kind -> its :class:`Mark`; kinds not listed get :func:`event_mark`'s default.
EVENT_STYLES: dict[str, Mark] = {
    "hit_point": Mark("x", "hit_point", "hit point", 11, True),
    "leave_point": Mark("+", "leave_point", "leave point", 12, True),
    "discontinuity": Mark("d", "discontinuity", "discontinuity", 8, True),
    "local_minimum": Mark("v", "local_minimum", "local minimum", 10, True),
    "collision": Mark("s", "collision", "collision", 6),
    "mode": Mark("^", "mode", "mode switch", 7),
    "waypoint": Mark(".", "waypoint", "waypoint", 6),
    "path": Mark("", "path", "planned path"),
    "m_line": Mark("", "m_line", "m-line"),
    "mline": Mark("", "m_line", "m-line"),
}

#: the goal (a star in the robot's colour), the start (a disk) and a planned path's vertices
GOAL_MARK = Mark("*", "goal", "goal", 14)
START_MARK = Mark("o", "text", "start", 7)   # in the robot's colour
WAYPOINT_MARK = EVENT_STYLES["waypoint"]

#: event kinds whose markers are drawn on top of the others
TOP_MARKERS = frozenset(kind for kind, m in EVENT_STYLES.items() if m.top)

#: fonts of every picture: matplotlib's default family, found by pygame among the system's
#: fonts (else pygame's own bundled font)
FONT_FAMILIES = ("DejaVu Sans", "Liberation Sans", "Arial", "Helvetica", "FreeSans")
#: the live view's HUD and key text height [px]; labels in the picture
HUD_FONT_PX = 16
LABEL_FONT_PX = 14

#: opacity of lidar beams (0-255): thin, translucent, so beams of several robots stay apart
BEAM_ALPHA = 70

_NAMED_CACHE: dict[str, RGBA] = {}


def event_mark(kind: str) -> Mark:
    """The :class:`Mark` of an event kind (a small grey disk for kinds without one).

    >>> event_mark("collision").marker, event_mark("my_event")
    ('s', Mark(marker='o', color='event', label='my event', size=5, top=False))
    """
    mark = EVENT_STYLES.get(kind)
    return mark if mark is not None else Mark("o", "event", kind.replace("_", " "), 5)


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


def series_color(i: int) -> str:
    """Colour of the ``i``-th robot, controller or series (the palette repeats)."""
    return ROBOT_COLORS[i % len(ROBOT_COLORS)]


def robot_color(robot: "Robot") -> str:
    """The robot's ``color`` from its YAML, else its place in :data:`ROBOT_COLORS`."""
    return robot.color or series_color(robot.index)


def with_alpha(color: str, alpha: int) -> str:
    """``#rrggbbaa`` of a colour with opacity ``alpha`` (0-255).

    >>> with_alpha("#0072b2", 80)
    '#0072b250'
    """
    r, g, b, _ = resolve_color(color)
    return f"#{r:02x}{g:02x}{b:02x}{max(0, min(255, int(alpha))):02x}"


def beam_color(color: str) -> str:
    """A lidar beam of a robot of ``color``: the same hue, translucent (:data:`BEAM_ALPHA`)."""
    return with_alpha(color, BEAM_ALPHA)


def shade(color: str, factor: float) -> str:
    """A lighter (factor > 1: towards white) or darker (factor < 1) hex colour."""
    r, g, b, _ = resolve_color(color)
    if factor >= 1.0:
        t = min(1.0, factor - 1.0)
        r, g, b = (int(c + (255 - c) * t) for c in (r, g, b))
    else:
        r, g, b = (int(c * factor) for c in (r, g, b))
    return f"#{r:02x}{g:02x}{b:02x}"


def luminance(color: str | tuple[float, ...]) -> float:
    """Relative luminance (WCAG 2.x) of a colour name, hex or ``(r, g, b)`` in 0-1.

    >>> luminance("#ffffff"), luminance("#000000")
    (1.0, 0.0)
    """
    if isinstance(color, str):
        rgb = [c / 255.0 for c in resolve_color(color)[:3]]
    else:
        rgb = [float(c) for c in color[:3]]
    lin = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in rgb]
    return 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2]


def contrast_ratio(a: str, b: str) -> float:
    """WCAG contrast ratio of two colours (1 to 21).

    >>> round(contrast_ratio("#000000", "#ffffff"), 1)
    21.0
    """
    la, lb = sorted((luminance(a), luminance(b)))
    return (lb + 0.05) / (la + 0.05)


@lru_cache(maxsize=1024)
def legible_on(color: str, background: str, ratio: float = 4.5) -> str:
    """``color``, lightened or darkened just enough to reach a WCAG contrast ``ratio`` (4.5:
    body text) with ``background`` -- a robot's colour as text on the HUD.

    >>> legible_on("#000000", "hud_bg") != "#000000", legible_on("#56b4e9", "hud_bg")
    (True, '#56b4e9')
    """
    lighten = luminance(background) < 0.5
    hexed = shade(color, 1.0)
    for step in range(21):
        candidate = shade(color, 1.0 + 0.05 * step) if lighten else shade(color, 1.0 - 0.05 * step)
        if contrast_ratio(candidate, background) >= ratio:
            return candidate if step else hexed
    return "#ffffff" if lighten else "#000000"


@lru_cache(maxsize=1024)
def contrast_text(background: str | tuple[float, ...]) -> str:
    """Black or white, whichever contrasts more with ``background`` (WCAG contrast ratio)."""
    lum = luminance(background)
    # contrast with black: (L + 0.05) / 0.05; with white: 1.05 / (L + 0.05)
    return "#000000" if (lum + 0.05) / 0.05 >= 1.05 / (lum + 0.05) else "#ffffff"
