"""Circles: ``{type: circle, center: [x, y], radius: r}`` (a robot's circle has no centre)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

import shapely
from shapely.geometry import Point
from shapely.geometry import Polygon as ShapelyPolygon

from ..config.generate import Draw
from ..config.registry import SHAPES
from ..config.schema import Field, Mapping, Number, Vec
from .base import Shape

__all__ = ["Circle"]

SCHEMA = Mapping({
    "center": Field(Vec(2), doc="[x, y] m"),
    "radius": Field(Number(ge="1 mm", le="100 m"), doc="[m]"),
}, name="circle")


@SHAPES.register("circle", SCHEMA)
@dataclass(frozen=True)
class Circle(Shape):
    """A disk; exact in the physics and the ray casters, a polygon of ``segments`` sides in
    shapely geometry (free-space checks, zones).

    >>> c = Circle((1.0, 2.0), 0.5)
    >>> c.circle(), round(c.area, 6), c.to_dict()
    ((1.0, 2.0, 0.5), 0.785398, {'type': 'circle', 'center': [1.0, 2.0], 'radius': 0.5})
    """

    center: tuple[float, float]
    radius: float

    generate_rank = 1

    @classmethod
    def random(cls, draw: Draw) -> "Circle":
        """A circle of diameter ``draw.size`` (no more draws)."""
        return cls(draw.center, draw.size / 2.0)

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> "Circle":
        cx, cy = cfg.get("center", (0.0, 0.0))
        return cls((float(cx), float(cy)), float(cfg["radius"]))

    def to_dict(self) -> dict[str, Any]:
        return {"type": "circle", "center": list(self.center), "radius": self.radius}

    def circle(self) -> tuple[float, float, float]:
        return (self.center[0], self.center[1], self.radius)

    def geometry(self, segments: int = 64) -> ShapelyPolygon:
        cx, cy = self.center
        return Point(cx, cy).buffer(self.radius, quad_segs=max(4, segments // 4))

    def centred(self) -> tuple[tuple[float, float], "Circle"]:
        return self.center, Circle((0.0, 0.0), self.radius)

    def point_test(self, geometry: ShapelyPolygon) -> Callable[[float, float], bool]:
        # The zone is the inscribed polygon: accept inside its inscribed circle and reject
        # outside the circle analytically, so shapely is asked only in the band between them.
        if geometry.is_empty or len(geometry.exterior.coords) < 4:   # lost to rounding far out
            return super().point_test(geometry)
        shapely.prepare(geometry)
        x0, y0, x1, y1 = geometry.bounds
        (cx, cy), r = self.center, self.radius
        ring = shapely.get_coordinates(geometry.exterior)
        mid = 0.5 * (ring[1:] + ring[:-1])
        r_in = float(min(math.hypot(x - cx, y - cy) for x, y in mid.tolist()))
        r_in2, r_out2 = (r_in - 1e-9) ** 2, (r + 1e-9) ** 2
        contains_xy = shapely.contains_xy

        def contains(x: float, y: float) -> bool:
            if x < x0 or x > x1 or y < y0 or y > y1:
                return False
            d2 = (x - cx) ** 2 + (y - cy) ** 2
            if d2 < r_in2:
                return True
            if d2 > r_out2:
                return False
            return bool(contains_xy(geometry, x, y))
        return contains
