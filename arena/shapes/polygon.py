"""Polygons: ``{type: polygon, points: [[x, y], ...]}``, simple with positive area."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from shapely.geometry import Polygon as ShapelyPolygon

from ..config.generate import Draw
from ..config.registry import SHAPES
from ..config.schema import Ctx, Field, ListOf, Mapping, Vec
from .base import Shape

__all__ = ["Polygon"]


#: [m] the thinnest polygon accepted (its narrowest width): thinner ones make the physics
#: engine divide by nearly zero (it aborts the process), so they are refused at load
MIN_WIDTH = 1e-3


def _check(out: dict, ctx: Ctx) -> None:
    poly = ShapelyPolygon(out["points"])
    if not poly.is_valid or poly.area <= 0:
        raise ctx.error("polygon points must describe a simple polygon with positive area "
                        "(no self-intersections)")
    box = poly.minimum_rotated_rectangle.exterior.coords
    width = min(math.dist(box[0], box[1]), math.dist(box[1], box[2]))
    if width < MIN_WIDTH or poly.area < MIN_WIDTH ** 2:
        raise ctx.error(f"polygon is too thin: {width:.3g} m at its narrowest, "
                        f"area {poly.area:.3g} m^2 (at least {MIN_WIDTH * 1e3:g} mm wide and "
                        f"{MIN_WIDTH ** 2 * 1e6:g} mm^2)")


SCHEMA = Mapping({
    "points": Field(ListOf(Vec(2), min_len=3, max_len=10_000), doc="[[x, y], ...] m, in order around the polygon"),
}, name="polygon", check_extra=_check)


@SHAPES.register("polygon", SCHEMA)
@dataclass(frozen=True)
class Polygon(Shape):
    """A simple polygon through ``points`` (concave ones are split into convex pieces for
    the physics).

    >>> Polygon(((0.0, 0.0), (2.0, 0.0), (0.0, 1.0))).area
    1.0
    """

    corners: tuple[tuple[float, float], ...]

    generate_rank = 2

    @classmethod
    def random(cls, draw: Draw) -> "Polygon":
        """A convex polygon of 3 to 7 corners on the circle of diameter ``draw.size``, the
        first ``draw.heading`` plus a random share of a turn."""
        rng, (cx, cy), r = draw.rng, draw.center, draw.size / 2.0
        n = int(rng.integers(3, 8))
        # corners at sorted angles, no two more than a half-turn apart, so the polygon is
        # convex, holds its centre and has an area
        gaps = rng.uniform(0.2, 1.0, n)
        angles = draw.heading + np.cumsum(gaps / gaps.sum() * 2.0 * math.pi)
        return cls(tuple((cx + r * math.cos(a), cy + r * math.sin(a)) for a in angles.tolist()))

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> "Polygon":
        return cls(tuple((float(x), float(y)) for x, y in cfg["points"]))

    def to_dict(self) -> dict[str, Any]:
        return {"type": "polygon", "points": [list(p) for p in self.corners]}

    def geometry(self, segments: int = 64) -> ShapelyPolygon:
        return ShapelyPolygon(self.corners)

    @property
    def points(self) -> tuple[tuple[float, float], ...]:
        return self.corners

    def centred(self) -> tuple[tuple[float, float], "Polygon"]:
        c = self._polygon.centroid
        cx, cy = c.x, c.y
        return (cx, cy), Polygon(tuple((x - cx, y - cy) for x, y in list(self._polygon.exterior.coords)[:-1]))
