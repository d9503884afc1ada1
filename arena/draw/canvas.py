"""The canvas protocol of every picture, and the camera that maps metres to pixels.

A :class:`~arena.draw.scene.Scene` calls the methods of a :class:`Canvas` with geometry in
world metres and semantic colours; the live view implements it with pygame
(:class:`arena.view.PygameCanvas`), the reports with matplotlib
(:class:`arena.report.canvas.MatplotlibCanvas`), and :class:`RecordingCanvas` keeps the calls
for tests.

>>> Camera.fit((4, 3), 420, 320, margin=10).to_screen(0.0, 0.0)
(10.0, 310.0)
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

__all__ = ["Camera", "Canvas", "RecordingCanvas", "Call"]


class Camera:
    """World metres <-> screen pixels: ``scale`` px/m about ``center``; y grows up in the world
    and down on the screen.

    >>> cam = Camera(200, 100, scale=10.0, center=(5.0, 5.0))
    >>> cam.to_screen(5.0, 5.0), cam.to_screen(6.0, 6.0)
    ((100.0, 50.0), (110.0, 40.0))
    >>> cam.zoom_at(2.0, 150, 50); cam.to_screen(10.0, 5.0)   # the point under the cursor stays
    (150.0, 50.0)
    >>> cam.pan(-20, 0); cam.to_screen(10.0, 5.0)
    (130.0, 50.0)
    """

    MIN_SCALE = 1e-3
    MAX_SCALE = 1e5

    def __init__(self, width: int, height: int, scale: float = 50.0,
                 center: tuple[float, float] = (0.0, 0.0)) -> None:
        self.width, self.height = int(width), int(height)
        self.scale = float(scale)
        self.center = (float(center[0]), float(center[1]))

    @classmethod
    def fit(cls, world_size: tuple[float, float], width: int, height: int, margin: float = 12.0,
            origin: tuple[float, float] = (0.0, 0.0)) -> "Camera":
        """A camera showing the whole world rectangle (``world_size`` from its lower-left
        corner ``origin``) with ``margin`` pixels around it."""
        w, h = float(world_size[0]), float(world_size[1])
        scale = min((width - 2 * margin) / max(w, 1e-9), (height - 2 * margin) / max(h, 1e-9))
        return cls(width, height, max(scale, cls.MIN_SCALE), (origin[0] + w / 2, origin[1] + h / 2))

    def key(self) -> tuple:
        """Hashable state: a cached drawing is valid while the key is unchanged."""
        return (self.width, self.height, self.scale, self.center)

    def to_screen(self, x: float, y: float) -> tuple[float, float]:
        return (self.width / 2 + (x - self.center[0]) * self.scale,
                self.height / 2 - (y - self.center[1]) * self.scale)

    def to_screen_array(self, pts: np.ndarray) -> np.ndarray:
        """``(N, 2)`` world points to ``(N, 2)`` screen points (floats)."""
        pts = np.asarray(pts, dtype=float).reshape(-1, 2)
        out = np.empty_like(pts)
        out[:, 0] = self.width / 2 + (pts[:, 0] - self.center[0]) * self.scale
        out[:, 1] = self.height / 2 - (pts[:, 1] - self.center[1]) * self.scale
        return out

    def to_world(self, sx: float, sy: float) -> tuple[float, float]:
        return (self.center[0] + (sx - self.width / 2) / self.scale,
                self.center[1] - (sy - self.height / 2) / self.scale)

    def zoom_at(self, factor: float, sx: float, sy: float) -> None:
        """Multiply the scale by ``factor`` keeping the world point under (sx, sy) fixed."""
        wx, wy = self.to_world(sx, sy)
        self.scale = min(self.MAX_SCALE, max(self.MIN_SCALE, self.scale * factor))
        self.center = (wx - (sx - self.width / 2) / self.scale, wy + (sy - self.height / 2) / self.scale)

    def pan(self, dx: float, dy: float) -> None:
        """Move the picture by (dx, dy) pixels (as a mouse drag does)."""
        self.center = (self.center[0] - dx / self.scale, self.center[1] + dy / self.scale)

    def resize(self, width: int, height: int) -> None:
        self.width, self.height = int(width), int(height)

    def visible_rect(self) -> tuple[float, float, float, float]:
        """World ``(xmin, ymin, xmax, ymax)`` on screen."""
        x0, y1 = self.to_world(0, 0)
        x1, y0 = self.to_world(self.width, self.height)
        return (x0, y0, x1, y1)


# canvas protocol --------------------------------------------------------------------------------
class Canvas:
    """What a Scene draws on. Geometry in world metres, widths and sizes in pixels.

    Every method does nothing here, so a back end implements only what it can show.
    """

    def polygon(self, points: Any, *, fill: str | None, outline: str | None = None, width: int = 1) -> None:
        """A closed polygon ``(N, 2)``."""

    def circle(self, center: tuple[float, float], radius: float, *, fill: str | None,
               outline: str | None = None, width: int = 1) -> None:
        """A disk of ``radius`` metres."""

    def segments(self, segs: np.ndarray, *, color: str, width: int = 1) -> None:
        """Independent segments ``(N, 4)``: x0, y0, x1, y1."""

    def fan(self, origin: tuple[float, float], ends: np.ndarray, *, color: str, width: int = 1) -> None:
        """Segments from one origin to each of ``ends`` ``(N, 2)`` (lidar rays)."""

    def polyline(self, points: np.ndarray, *, color: str, width: int = 1, closed: bool = False,
                 dashed: bool = False) -> None:
        """A connected line through ``points`` ``(N, 2)``; ``dashed`` for plans (not tracks)."""

    def points(self, pts: np.ndarray, *, color: str, size: int = 2) -> None:
        """Square dots of ``size`` pixels at ``pts`` ``(N, 2)``."""

    def marker(self, x: float, y: float, kind: str, *, color: str, size: int = 6) -> None:
        """A screen-sized marker of ``size`` pixels, one of
        :data:`~arena.draw.style.MARKER_KINDS` (``"x"``, ``"+"``, ``"o"``, ``"v"``, ``"^"``,
        ``"s"``, ``"d"``, ``"*"``, ``"."``), filled shapes edged in dark grey."""

    def text(self, x: float, y: float, text: str, *, color: str = "text", size: int = 14,
             anchor: str = "center") -> None:
        """Text of ``size`` pixels at a world point: centred on it (``"center"``), centred
        above it (``"above"``: its bottom edge a few pixels over the point) or below it, or
        right of it (``"right"``: its left edge a few pixels past the point, centred in height)."""

    def grid(self, cells: np.ndarray, origin: tuple[float, float], resolution: float, *,
             color: str) -> None:
        """Occupancy cells ``cells[iy, ix]`` (row 0 at the bottom) filled with ``color``."""

    def flush(self) -> None:
        """Finish what is pending (a back end may gather translucent lines into one layer)."""


class Call(NamedTuple):
    """One recorded canvas call."""

    kind: str
    args: tuple
    kwargs: dict


class RecordingCanvas(Canvas):
    """A canvas that keeps every call (for tests and non-pygame back ends)."""

    def __init__(self) -> None:
        self.calls: list[Call] = []

    def of_kind(self, kind: str) -> list[Call]:
        return [c for c in self.calls if c.kind == kind]


def _recorder(name: str):
    def record(self: RecordingCanvas, *args: Any, **kwargs: Any) -> None:
        self.calls.append(Call(name, args, kwargs))
    record.__name__ = name
    return record


for _name in [n for n in vars(Canvas) if not n.startswith("_")]:
    setattr(RecordingCanvas, _name, _recorder(_name))

