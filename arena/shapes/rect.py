"""Rectangles: ``{type: rect, center: [x, y], size: [w, h], heading_deg: a}``."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

from shapely import affinity
from shapely.geometry import Polygon as ShapelyPolygon
from shapely.geometry import box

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

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> "Rect":
        cx, cy = cfg.get("center", (0.0, 0.0))
        w, h = cfg["size"]
        return cls((float(cx), float(cy)), (float(w), float(h)), float(cfg.get("heading", 0.0)))

    def to_dict(self) -> dict[str, Any]:
        return {"type": "rect", "center": list(self.center), "size": list(self.size),
                "heading_deg": math.degrees(self.heading)}

    def geometry(self, segments: int = 64) -> ShapelyPolygon:
        (cx, cy), (w, h) = self.center, self.size
        rect = box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
        return affinity.rotate(rect, self.heading, origin=(cx, cy), use_radians=True)

    @property
    def points(self) -> tuple[tuple[float, float], ...]:
        return tuple((float(x), float(y)) for x, y in self._polygon.exterior.coords[:-1])

    def centred(self) -> tuple[tuple[float, float], Polygon]:
        return Polygon(self.points).centred()

    def point_test(self, geometry: ShapelyPolygon) -> Callable[[float, float], bool]:
        if self.heading != 0.0:
            return super().point_test(geometry)
        x0, y0, x1, y1 = geometry.bounds   # an axis-aligned box: the bounds are exact

        def contains(x: float, y: float) -> bool:
            return x0 < x < x1 and y0 < y < y1
        return contains
