"""Rectangles: ``{type: rect, center: [x, y], size: [w, h], heading_deg: a}``."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Callable

import numpy as np
from shapely.geometry import Polygon as ShapelyPolygon

from ..config.generate import Draw
from ..config.registry import SHAPES
from ..config.schema import Field, Mapping, Number, Vec, angle_deg
from .base import Shape
from .polygon import Polygon

__all__ = ["Rect"]

SCHEMA = Mapping({
    "center": Field(Vec(2), doc="[x, y] m"),
    "size": Field(Vec(2, Number(ge="1 mm", le="1 km")), doc="[w, h] m"),
    "heading_deg": Field(angle_deg(), 0.0, "[deg] rotation about the centre"),
}, name="rect")


@SHAPES.register("rect", SCHEMA)
@dataclass(frozen=True)
class Rect(Shape):
    """A rectangle of ``size`` centred at ``center``, turned by ``heading`` [rad].

    >>> r = Rect((1.0, 1.0), (2.0, 1.0))
    >>> r.points, r.area
    (((2.0, 0.5), (2.0, 1.5), (0.0, 1.5), (0.0, 0.5)), 2.0)
    """

    center: tuple[float, float]
    size: tuple[float, float]
    heading: float = 0.0

    generate_rank = 0

    @classmethod
    def random(cls, draw: Draw) -> "Rect":
        """A rectangle of sides ``draw.size`` and a second extent drawn likewise, turned by
        ``draw.heading``."""
        return cls(draw.center, (draw.size, draw.another_size()), draw.heading)

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> "Rect":
        cx, cy = cfg.get("center", (0.0, 0.0))
        w, h = cfg["size"]
        return cls((float(cx), float(cy)), (float(w), float(h)), float(cfg.get("heading", 0.0)))

    def to_dict(self) -> dict[str, Any]:
        return {"type": "rect", "center": list(self.center), "size": list(self.size),
                "heading_deg": math.degrees(self.heading)}

    def geometry(self, segments: int = 64) -> ShapelyPolygon:
        return ShapelyPolygon(self.points)

    @cached_property
    def points(self) -> tuple[tuple[float, float], ...]:
        """The corners, counter-clockwise from (+w/2, -h/2) before the turn: the floats of
        shapely's ``box`` turned by ``affinity.rotate`` about the centre, to the last bit (the
        same arithmetic, without making two geometries per rectangle: a world of 10,000 boxes
        loads that much faster)."""
        (cx, cy), (w, h) = self.center, self.size
        x0, y0, x1, y1 = cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2
        c, s = math.cos(self.heading), math.sin(self.heading)
        c = 0.0 if abs(c) < 2.5e-16 else c     # as affinity.rotate rounds them
        s = 0.0 if abs(s) < 2.5e-16 else s
        xoff, yoff = cx - cx * c + cy * s, cy - cx * s - cy * c
        return tuple((c * x + -s * y + xoff, s * x + c * y + yoff) for x, y in ((x1, y0), (x1, y1), (x0, y1), (x0, y0)))

    def convex_parts(self) -> list[list[tuple[float, float]]]:
        return [list(self.points)]

    def ray_segments(self) -> np.ndarray:
        p = self.points
        return np.array([(*p[0], *p[1]), (*p[1], *p[2]), (*p[2], *p[3]), (*p[3], *p[0])], dtype=np.float64)

    def centred(self) -> tuple[tuple[float, float], Polygon]:
        return Polygon(self.points).centred()

    def point_test(self, geometry: ShapelyPolygon) -> Callable[[float, float], bool]:
        if self.heading != 0.0:
            return super().point_test(geometry)
        x0, y0, x1, y1 = geometry.bounds   # an axis-aligned box: the bounds are exact

        def contains(x: float, y: float) -> bool:
            return x0 < x < x1 and y0 < y < y1
        return contains
