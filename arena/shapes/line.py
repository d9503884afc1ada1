"""Line strings: ``{type: line, points: [[x, y], ...], thickness: 0.1}``, a wall along a polyline.

The obstacle is the polyline thickened by ``thickness`` (half on each side) with flat ends
and mitred corners (bevelled where a corner is sharper than shapely's mitre limit), so it
is an exact polygon for the physics, the ray casters and the pictures. A closed polyline
(its last point on its first), or one that crosses itself, encloses holes: their edges are
walls too.

>>> wall = Line(((0.0, 0.0), (2.0, 0.0)), 0.2)
>>> wall.area, sorted(wall.points)
(0.4, [(0.0, -0.1), (0.0, 0.1), (2.0, -0.1), (2.0, 0.1)])
>>> Line(((0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0), (0.0, 0.0)), 0.2).ray_segments().shape   # a square ring
(8, 4)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from shapely.geometry import LineString
from shapely.geometry import Polygon as ShapelyPolygon

from ..config.generate import Draw
from ..config.registry import SHAPES
from ..config.schema import Ctx, Field, ListOf, Mapping, Number, Vec
from .base import Shape

__all__ = ["Line"]


def _thick(points: tuple[tuple[float, float], ...], thickness: float) -> Any:
    return LineString(points).buffer(thickness / 2.0, cap_style="flat", join_style="mitre")


def _check(out: dict, ctx: Ctx) -> None:
    points = [tuple(p) for p in out["points"]]
    if any(a == b for a, b in zip(points, points[1:])):
        raise ctx.error("line points must differ from the point before them")
    geom = _thick(tuple(points), out["thickness"])
    if not isinstance(geom, ShapelyPolygon) or geom.is_empty or not geom.is_valid:   # pragma: no cover
        raise ctx.error("the thickened line is not one polygon")


SCHEMA = Mapping({
    "points": Field(ListOf(Vec(2), min_len=2, max_len=10_000), doc="[[x, y], ...] m, the polyline's points in order"),
    "thickness": Field(Number(ge="1 mm", le="100 m"), 0.1, "[m] the wall's width across the line"),
}, name="line", check_extra=_check)


@SHAPES.register("line", SCHEMA)
@dataclass(frozen=True)
class Line(Shape):
    """A polyline wall of ``thickness``: an exact polygon (maybe with a hole, when closed)."""

    path: tuple[tuple[float, float], ...]
    thickness: float = 0.1

    generate_rank = 3

    @classmethod
    def random(cls, draw: Draw) -> "Line":
        """A wall ``draw.thickness`` wide and ``draw.size`` long through ``draw.center`` along
        ``draw.heading``: one straight segment, or (even odds) two with a bend of up to 90
        degrees at the centre."""
        rng, (cx, cy), s, heading = draw.rng, draw.center, draw.size, draw.heading
        if rng.random() < 0.5:
            d = (math.cos(heading) * s / 2.0, math.sin(heading) * s / 2.0)
            pts = ((cx - d[0], cy - d[1]), (cx + d[0], cy + d[1]))
        else:
            bend = heading + float(rng.uniform(-math.pi / 2, math.pi / 2))
            pts = ((cx - math.cos(heading) * s / 2.0, cy - math.sin(heading) * s / 2.0), (cx, cy),
                   (cx + math.cos(bend) * s / 2.0, cy + math.sin(bend) * s / 2.0))
        return cls(pts, draw.thickness)

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> "Line":
        return cls(tuple((float(x), float(y)) for x, y in cfg["points"]), float(cfg.get("thickness", 0.1)))

    def to_dict(self) -> dict[str, Any]:
        return {"type": "line", "points": [list(p) for p in self.path], "thickness": self.thickness}

    def geometry(self, segments: int = 64) -> ShapelyPolygon:
        return _thick(self.path, self.thickness)

    @property
    def points(self) -> tuple[tuple[float, float], ...]:
        return tuple((float(x), float(y)) for x, y in self._polygon.exterior.coords[:-1])

    def ray_segments(self) -> np.ndarray:
        """The outline's edges, the hole's too (a closed line seen from inside)."""
        rings = [np.asarray(r.coords) for r in (self._polygon.exterior, *self._polygon.interiors)]
        return np.vstack([np.hstack([ring[:-1], ring[1:]]) for ring in rings])

    def centred(self) -> tuple[tuple[float, float], "Line"]:
        c = self._polygon.centroid
        return (c.x, c.y), Line(tuple((x - c.x, y - c.y) for x, y in self.path), self.thickness)
