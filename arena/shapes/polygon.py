"""Polygons: ``{type: polygon, points: [[x, y], ...]}``, simple with positive area."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from shapely.geometry import Polygon as ShapelyPolygon

from ..config.registry import SHAPES
from ..config.schema import Ctx, Field, ListOf, Mapping, Vec
from .base import Shape

__all__ = ["Polygon"]


def _check(out: dict, ctx: Ctx) -> None:
    poly = ShapelyPolygon(out["points"])
    if not poly.is_valid or poly.area <= 0:
        raise ctx.error("polygon points must describe a simple polygon with positive area "
                        "(no self-intersections)")


SCHEMA = Mapping({
    "points": Field(ListOf(Vec(2), min_len=3), doc="[[x, y], ...] m, in order around the polygon"),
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
