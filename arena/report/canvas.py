"""The draw protocol on matplotlib: report pictures show a scenario as the live view does.

:class:`MatplotlibCanvas` implements :class:`arena.draw.Canvas` on a matplotlib ``Axes`` in
metres, so a :class:`~arena.draw.Scene` draws the same world, robots and event markers on a
report plot as on the screen (one renderer, one palette, one marker per event type). Calls
stack in the order they come (each one above the last), as they do on a pygame surface.
matplotlib is an optional import here (extra-heavy): it is loaded when a canvas is made.

>>> import arena
>>> from arena.draw import Layers, Scene
>>> fig, ax = figure((4, 3))
>>> sim = arena.load_text('''
... world: {size: [4, 3], obstacles: [{type: rect, center: [3, 1.5], size: [0.4, 1]}]}
... robots:
...   - {name: r1, pose: [1, 1.5, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15}}}
... ''')
>>> Scene(sim).draw(MatplotlibCanvas(ax))
>>> len(ax.patches) > 2, [float(v) for v in ax.get_xlim()]
(True, [-0.08, 4.08])
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..draw import Canvas, resolve_color

__all__ = ["MatplotlibCanvas", "figure", "frame", "PIXEL", "MPL_MARKERS", "marker_style", "mpl_color", "save_figure"]

#: one pixel of the draw protocol's widths and sizes, in matplotlib points
PIXEL = 0.75

#: the draw protocol's marker kinds as matplotlib markers
MPL_MARKERS = {"x": "x", "+": "P", "o": "o", "v": "v", "^": "^", "s": "s", "d": "D", "*": "*", ".": "."}
#: filled markers get a dark edge (strokes do not)
_STROKES = frozenset({"x"})


def _pyplot():
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    return plt


def figure(world_size: tuple[float, float], inches: float = 8.0, origin: tuple[float, float] = (0.0, 0.0)):
    """A figure and axes sized for a world of ``world_size`` metres (its long side ``inches``)
    whose lower-left corner is ``origin``."""
    w, h = world_size
    scale = inches / max(w, h)
    fig, ax = _pyplot().subplots(figsize=(max(3.0, w * scale) + 0.5, max(3.0, h * scale) + 0.5))
    frame(ax, world_size, origin)
    return fig, ax


def save_figure(fig: Any, path: Path, formats: Sequence[str] | None = ("png", "svg"), dpi: int = 150) -> list[Path]:
    """Write ``fig`` as ``path`` (``formats=None``: in its own suffix's format) or as
    ``path`` with each of ``formats`` (PNG for pages and slides, SVG or PDF for papers),
    cropped to what is drawn (legends outside the axes included). Returns the files."""
    import matplotlib
    path = Path(path)
    targets = [path] if not formats else [path.with_suffix("." + f.lstrip(".")) for f in formats]
    with matplotlib.rc_context({"svg.hashsalt": "arena"}):   # the same SVG text for the same figure
        for target in targets:
            target.parent.mkdir(parents=True, exist_ok=True)
            fig.savefig(target, dpi=dpi, bbox_inches="tight", pad_inches=0.08,
                        metadata={"Date": None} if target.suffix == ".svg" else None)
    return targets


def frame(ax: Any, world_size: tuple[float, float], origin: tuple[float, float] = (0.0, 0.0)) -> None:
    """Metres on both axes, equal aspect, the world rectangle (``world_size`` from its
    lower-left corner ``origin``) and a small margin in view."""
    (w, h), (x0, y0) = world_size, origin
    pad = 0.02 * max(w, h)
    ax.set_xlim(x0 - pad, x0 + w + pad)
    ax.set_ylim(y0 - pad, y0 + h + pad)
    ax.set_aspect("equal")


def _rgba(color: str | None) -> Any:
    if color is None:
        return "none"
    return tuple(c / 255.0 for c in resolve_color(color))


def mpl_color(color: str) -> tuple[float, float, float, float]:
    """A palette name or hex colour as a matplotlib RGBA tuple."""
    return _rgba(color)


def marker_style(kind: str, color: str, size: int) -> dict[str, Any]:
    """matplotlib ``plot`` keywords of a draw-protocol marker (the same glyph as the view):
    ``marker``, ``color``, ``ms`` [pt], edge colour and width."""
    mk = MPL_MARKERS.get(kind, "o")
    style = {"marker": mk, "color": _rgba(color), "ms": size * PIXEL * 1.1, "ls": ""}
    if kind in _STROKES:
        style["mew"] = 1.8
    else:
        style.update(mec=_rgba("robot_edge"), mew=0.6)
    return style


class MatplotlibCanvas(Canvas):
    """The canvas protocol on a matplotlib ``Axes`` (geometry in world metres)."""

    def __init__(self, ax: Any) -> None:
        import matplotlib.collections as collections
        import matplotlib.patches as patches
        self.ax = ax
        self._patches = patches
        self._collections = collections
        self._z = 1.0

    def _next(self) -> float:
        self._z += 0.01
        return self._z

    def polygon(self, points, *, fill, outline=None, width=1):
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(pts) < 3:
            return
        self.ax.add_patch(self._patches.Polygon(pts, closed=True, fc=_rgba(fill), ec=_rgba(outline),
                                                lw=width * PIXEL if outline else 0, zorder=self._next()))

    def circle(self, center, radius, *, fill, outline=None, width=1):
        self.ax.add_patch(self._patches.Circle(tuple(center), radius, fc=_rgba(fill), ec=_rgba(outline),
                                               lw=width * PIXEL if outline else 0, zorder=self._next()))

    def segments(self, segs, *, color, width=1):
        segs = np.asarray(segs, dtype=float).reshape(-1, 2, 2)
        self.ax.add_collection(self._collections.LineCollection(segs, colors=[_rgba(color)], linewidths=width * PIXEL,
                                                                zorder=self._next()))

    def fan(self, origin, ends, *, color, width=1):
        ends = np.asarray(ends, dtype=float).reshape(-1, 2)
        segs = np.stack([np.broadcast_to(np.asarray(origin, dtype=float), ends.shape), ends], axis=1)
        self.segments(segs, color=color, width=width)

    def polyline(self, points, *, color, width=1, closed=False, dashed=False):
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        if closed and len(pts):
            pts = np.vstack((pts, pts[:1]))
        self.ax.plot(pts[:, 0], pts[:, 1], "--" if dashed else "-", color=_rgba(color), lw=width * PIXEL,
                     zorder=self._next())

    def points(self, pts, *, color, size=2):
        pts = np.asarray(pts, dtype=float).reshape(-1, 2)
        self.ax.plot(pts[:, 0], pts[:, 1], "s", color=_rgba(color), ms=size * PIXEL, mew=0, zorder=self._next())

    def marker(self, x, y, kind, *, color, size=6):
        self.ax.plot([x], [y], zorder=self._next(), **marker_style(kind, color, size))

    def text(self, x, y, text, *, color="text", size=14, anchor="center"):
        offset = {"above": (0, 2), "below": (0, -2), "right": (3, 0)}.get(anchor, (0, 0))
        va = {"above": "bottom", "below": "top"}.get(anchor, "center")
        ha = "left" if anchor == "right" else "center"
        self.ax.annotate(text, (x, y), xytext=offset, textcoords="offset points", ha=ha, va=va,
                         color=_rgba(color), fontsize=size * 0.6, zorder=self._next())

    def grid(self, cells, origin, resolution, *, color):
        ny, nx = cells.shape
        rgba = np.zeros((ny, nx, 4))
        rgba[np.asarray(cells, dtype=bool)] = _rgba(color)
        x0, y0 = origin
        self.ax.imshow(rgba, origin="lower", extent=(x0, x0 + nx * resolution, y0, y0 + ny * resolution),
                       interpolation="nearest", zorder=self._next())
