"""The :class:`Shape` base class: one planar shape, with the geometry everyone needs.

A shape is what an obstacle, a zone or a robot is made of. Its YAML keys are registered by
each shape class (``@SHAPES.register("circle", schema)``, keys in the world frame); a robot's
shape is the same shape in its body frame, centred on the body origin, so it has no
``center`` or ``heading_deg`` (:class:`arena.config.scenario.ShapeOf`). The physics (pymunk shapes, moment of
inertia), the ray casters (exact circles, polygon edges), the zone test, the free-space
checks (shapely geometry) and the pictures (:meth:`Shape.draw`) all ask the shape, so a new
shape is one new module and no other code tests a shape's ``type``. A shape that a world's
``generate:`` section may draw sets :attr:`Shape.generate_rank` and :meth:`Shape.random`.

>>> from arena.shapes import Circle, Polygon
>>> square = Polygon(((1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)))
>>> square.bounding_radius, square.inscribed_radius, square.area
(1.4142135623730951, 1.0, 4.0)
>>> [round(v, 9) for v in Circle((0.0, 0.0), 0.5).perimeter_point(math.pi / 2)]
[0.0, 0.5]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Callable, ClassVar

import numpy as np
import pymunk
import shapely
from shapely.geometry import Point
from shapely.geometry import Polygon as ShapelyPolygon

from ..config.generate import Draw
from ..geometry import body_to_world_array, polygon_rings

__all__ = ["Shape", "convex_pieces"]

def convex_pieces(poly: ShapelyPolygon) -> list[list[tuple[float, float]]]:
    """Convex pieces of a polygon (itself when convex, else a constrained triangulation)."""
    if poly.convex_hull.area - poly.area <= 1e-12 * max(1.0, poly.area) and not poly.interiors:
        return [list(poly.exterior.coords)[:-1]]
    tris = shapely.constrained_delaunay_triangles(poly)
    return [list(t.exterior.coords)[:-1] for t in tris.geoms if t.area > 1e-14]


@dataclass(frozen=True)
class Shape:
    """Base of every shape; subclasses are frozen dataclasses of their YAML keys.

    Subclasses implement :meth:`geometry` and :meth:`to_dict`; a shape that is exactly a
    circle overrides :meth:`circle`, and a polygonal one :attr:`points`.
    """

    type_name: ClassVar[str] = "shape"
    #: where ``world.generate`` puts this kind among the kinds it draws (lowest first, the
    #: order a weighted draw lays them out in: rect 0, circle 1, polygon 2, line 3; a new
    #: kind takes a free rank, which changes no world that does not ask for it); None: the
    #: generator does not draw it (:mod:`arena.config.generate`)
    generate_rank: ClassVar[int | None] = None

    # construction ---------------------------------------------------------------------------
    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> "Shape":
        """The shape of a validated mapping (the keys of its schema, angles in radians)."""
        raise NotImplementedError

    @classmethod
    def random(cls, draw: Draw) -> "Shape":
        """A shape of this kind for ``world.generate``: centred at ``draw.center``, of extent
        ``draw.size``, turned by ``draw.heading``, drawing anything else it needs from
        ``draw.rng`` (the order of those draws is part of every world generated with it)."""
        raise NotImplementedError(f"the generator does not draw {cls.type_name} shapes")

    def to_dict(self) -> dict[str, Any]:
        """The shape's YAML keys (``type`` first; angles in degrees, as in the files)."""
        raise NotImplementedError

    # geometry ------------------------------------------------------------------------------
    def geometry(self, segments: int = 64) -> ShapelyPolygon:
        """The shape as a shapely polygon (a circle as a ``segments``-gon inscribed in it)."""
        raise NotImplementedError

    def circle(self) -> tuple[float, float, float] | None:
        """``(cx, cy, r)`` when the shape is exactly a circle (physics and ray casts then
        treat it exactly), else ``None``."""
        return None

    @property
    def points(self) -> tuple[tuple[float, float], ...]:
        """The corners of a polygonal shape, in order (empty for a circle)."""
        return ()

    @cached_property
    def _polygon(self) -> ShapelyPolygon:
        return self.geometry()

    @property
    def area(self) -> float:
        c = self.circle()
        return math.pi * c[2] ** 2 if c is not None else float(self._polygon.area)

    @property
    def convex(self) -> bool:
        poly = self._polygon
        return self.circle() is not None or (
            poly.convex_hull.area - poly.area <= 1e-12 * max(1.0, poly.area) and not poly.interiors)

    @property
    def bounding_radius(self) -> float:
        """The largest distance from the origin (a robot's centre) to the shape [m]."""
        c = self.circle()
        if c is not None:
            return math.hypot(c[0], c[1]) + c[2]
        return max(math.hypot(x, y) for x, y in self.points)

    @property
    def inscribed_radius(self) -> float:
        """The distance from the origin (a robot's centre) to the shape's boundary [m]."""
        c = self.circle()
        if c is not None:
            return c[2] - math.hypot(c[0], c[1])
        return self._polygon.exterior.distance(Point(0.0, 0.0))

    def perimeter_point(self, angle: float) -> tuple[float, float]:
        """Where a ray from the origin at ``angle`` leaves the shape (the farthest crossing)."""
        dx, dy = math.cos(angle), math.sin(angle)
        c = self.circle()
        if c is not None and c[0] == 0.0 and c[1] == 0.0:
            return (c[2] * dx, c[2] * dy)
        best = 0.0
        pts = list(self.points) if c is None else [tuple(p) for p in self._polygon.exterior.coords[:-1]]
        for (ax, ay), (bx, by) in zip(pts, pts[1:] + pts[:1]):
            ex, ey = bx - ax, by - ay
            den = dx * ey - dy * ex
            if abs(den) < 1e-15:
                continue
            t = (ax * ey - ay * ex) / den          # distance along the ray
            u = (ax * dy - ay * dx) / den          # position along the edge
            if t > 0 and -1e-12 <= u <= 1 + 1e-12:
                best = max(best, t)
        return (best * dx, best * dy)

    def centred(self) -> tuple[tuple[float, float], "Shape"]:
        """The shape's centre (a circle's centre, else the centroid) and the shape moved so
        that its centre is the origin (a movable object's body frame)."""
        raise NotImplementedError

    # physics --------------------------------------------------------------------------------
    def moment(self, mass: float) -> float:
        """Moment of inertia of a solid shape of ``mass`` [kg] (pymunk's formulas)."""
        c = self.circle()
        if c is not None:
            return pymunk.moment_for_circle(mass, 0.0, c[2], (c[0], c[1]))
        return pymunk.moment_for_poly(mass, list(self.points))

    def pymunk_shapes(self, body: pymunk.Body) -> list[pymunk.Shape]:
        """Shapes on ``body`` covering this shape (its coordinates are the body's frame):
        one circle, or the convex pieces of the polygon."""
        c = self.circle()
        if c is not None:
            if c[0] == 0.0 and c[1] == 0.0:
                return [pymunk.Circle(body, c[2])]
            return [pymunk.Circle(body, c[2], offset=(c[0], c[1]))]
        return [pymunk.Poly(body, piece, radius=0.0) for piece in self.convex_parts()]

    def convex_parts(self) -> list[list[tuple[float, float]]]:
        """The corners of the convex pieces of a polygonal shape (:func:`convex_pieces`; a
        shape known to be convex may give its corners without the test)."""
        return convex_pieces(self._polygon)

    def ray_segments(self) -> np.ndarray:
        """``(N, 4)`` boundary segments for ray casting (none for an exact circle)."""
        if self.circle() is not None:
            return np.zeros((0, 4))
        ring = np.asarray(self._polygon.exterior.coords)
        return np.hstack([ring[:-1], ring[1:]])

    # zones ----------------------------------------------------------------------------------
    def point_test(self, geometry: ShapelyPolygon) -> Callable[[float, float], bool]:
        """A fast ``contains(x, y)`` that gives the same answer as shapely on ``geometry``
        (this shape's :meth:`geometry`): a bounding-box reject, then shapely."""
        if geometry.is_empty:
            return lambda x, y: False
        shapely.prepare(geometry)
        x0, y0, x1, y1 = geometry.bounds
        contains_xy = shapely.contains_xy

        def contains(x: float, y: float) -> bool:
            if x < x0 or x > x1 or y < y0 or y > y1:
                return False
            return bool(contains_xy(geometry, x, y))
        return contains

    # pictures -------------------------------------------------------------------------------
    def draw(self, canvas: Any, pose: tuple[float, float, float] | None = None, **style: Any) -> None:
        """Draw the shape on a canvas of the draw protocol (:class:`arena.draw.Canvas`), in the
        world frame or placed at ``pose``; ``style`` is ``fill``, ``outline`` and ``width``."""
        c = self.circle()
        if c is not None:
            center = (c[0], c[1]) if pose is None else tuple(body_to_world_array(pose, [c[:2]])[0])
            canvas.circle((float(center[0]), float(center[1])), float(c[2]), **style)
            return
        if pose is not None and self.points:
            canvas.polygon(body_to_world_array(pose, self.points), **style)
            return
        for ring in polygon_rings(self._polygon):
            pts = np.asarray(ring)[:-1]
            canvas.polygon(pts if pose is None else body_to_world_array(pose, pts), **style)
