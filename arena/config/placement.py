"""Where the static map is: an index of a world's static obstacles and bitmap cells.

Placement checks (is a robot's disk clear of the map?) and occupancy grids ask the same
question of every static thing in a world: the obstacles (each its shapely geometry, a circle
as the 256-gon the free space uses) and the occupied cells of a bitmap map (as the solid
rectangles that cover them, :meth:`~arena.grid.OccupancyGrid.rectangles`). Nothing is merged:
a shapely STRtree of their bounding boxes finds the few candidates near a query, and each is
tested exactly, so the answer is the one the union of everything gives (tests/test_world.py
checks that on random worlds), at a cost that does not grow with the size of the map. An
obstacle's geometry is made only when a query reaches it.

>>> from arena.shapes import Circle, Rect
>>> index = StaticIndex([Circle((2.0, 1.5), 0.5), Rect((4.0, 1.0), (1.0, 1.0))], None)
>>> index.hits_disk(2.0, 2.2, 0.25), index.hits_disk(2.0, 2.3, 0.25), index.hits_point(4.5, 1.5)
(True, False, True)
>>> index.raster(np.array([1.75, 2.25, 4.25]), np.array([1.25, 1.75])).astype(int).tolist()
[[1, 1, 1], [1, 1, 0]]
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..grid import OccupancyGrid

__all__ = ["StaticIndex", "static_geometry", "shape_box", "DISK_QUAD_SEGS"]

#: a robot's disk in a placement check: a polygon of 4 x 16 sides inscribed in the circle
DISK_QUAD_SEGS = 16


def static_geometry(shape: Any) -> Polygon:
    """A static obstacle's shapely geometry for the free space (a circle as a 256-gon)."""
    return shape.geometry(segments=256) if shape.circle() is not None else shape.geometry()


def shape_box(shape: Any) -> tuple[float, float, float, float]:
    """A box ``(x0, y0, x1, y1)`` holding a shape's :func:`static_geometry` (a circle's own
    box, a polygonal shape's corners' box), without making the geometry when it can."""
    c = shape.circle()
    if c is not None:
        return (c[0] - c[2], c[1] - c[2], c[0] + c[2], c[1] + c[2])
    points = shape.points
    if points:
        xs, ys = [p[0] for p in points], [p[1] for p in points]
        return (min(xs), min(ys), max(xs), max(ys))
    return tuple(static_geometry(shape).bounds)


class StaticIndex:
    """The static obstacles ``shapes`` and the occupied cells of ``grid`` (or None), indexed.

    Items are the shapes in order, then the grid's rectangles; :meth:`hits` and the
    helpers answer whether anything static meets a geometry, :meth:`raster` which cell
    centres of a grid lie in (or on) something static.
    """

    def __init__(self, shapes: Sequence[Any], grid: OccupancyGrid | None) -> None:
        self.shapes = list(shapes)
        self.grid = grid
        n = len(self.shapes)
        boxes = np.array([shape_box(s) for s in self.shapes], dtype=np.float64).reshape(-1, 4)
        if grid is not None and grid.rectangles().size:
            res, (ox, oy) = grid.resolution, grid.origin
            r = grid.rectangles()
            # the same arithmetic as the union it replaces: ox + i * res
            rects = np.column_stack([ox + r[:, 0] * res, oy + r[:, 1] * res, ox + r[:, 2] * res, oy + r[:, 3] * res])
            boxes = np.vstack([boxes, rects])
        self.boxes = boxes
        self._n_shapes = n
        self._geoms: list[Any] = [None] * n
        self.tree = shapely.STRtree(shapely.box(boxes[:, 0], boxes[:, 1], boxes[:, 2], boxes[:, 3]))

    def __len__(self) -> int:
        return len(self.boxes)

    def geometry(self, i: int) -> Any:
        """Item ``i``'s exact geometry (an obstacle's made on first use; a cell rectangle is its box)."""
        if i >= self._n_shapes:
            return self.tree.geometries[i]
        g = self._geoms[i]
        if g is None:
            g = self._geoms[i] = static_geometry(self.shapes[i])
        return g

    def geometries(self) -> list[Any]:
        """Every obstacle's geometry, in order (the grid's rectangles not included)."""
        return [self.geometry(i) for i in range(self._n_shapes)]

    def hits(self, geom: Any) -> bool:
        """Whether ``geom`` meets (intersects) anything static."""
        # the tree holds boxes: exact for a cell rectangle, a first sieve for an obstacle
        for i in self.tree.query(geom, predicate="intersects").tolist():
            if i >= self._n_shapes or self.geometry(i).intersects(geom):
                return True
        return False

    def hits_point(self, x: float, y: float) -> bool:
        """Whether the point (x, y) lies in or on anything static."""
        return self.hits(shapely.Point(x, y))

    def hits_disk(self, x: float, y: float, radius: float) -> bool:
        """Whether a disk of ``radius`` at (x, y) (a polygon of :data:`DISK_QUAD_SEGS` per
        quarter, as the placement checks have always used) meets anything static."""
        if radius <= 0.0:
            return self.hits_point(x, y)
        return self.hits(shapely.Point(x, y).buffer(radius, quad_segs=DISK_QUAD_SEGS))

    def raster(self, xs: np.ndarray, ys: np.ndarray, cells: bool = True) -> np.ndarray:
        """``out[iy, ix]``: whether the point ``(xs[ix], ys[iy])`` lies in or on anything
        static (``xs`` and ``ys`` ascending; the grid's cells left out unless ``cells``),
        item by item over its box's window."""
        xs, ys = np.asarray(xs, dtype=np.float64), np.asarray(ys, dtype=np.float64)
        out = np.zeros((len(ys), len(xs)), dtype=bool)
        b = self.boxes if cells else self.boxes[:self._n_shapes]
        if not len(b) or not out.size:
            return out
        ix0, ix1 = np.searchsorted(xs, b[:, 0], "left"), np.searchsorted(xs, b[:, 2], "right")
        iy0, iy1 = np.searchsorted(ys, b[:, 1], "left"), np.searchsorted(ys, b[:, 3], "right")
        live = np.flatnonzero((ix1 > ix0) & (iy1 > iy0))
        for i, a0, a1, c0, c1 in zip(live.tolist(), ix0[live].tolist(), ix1[live].tolist(),
                                     iy0[live].tolist(), iy1[live].tolist()):
            if i >= self._n_shapes:   # a cell rectangle: every centre in its closed box
                out[c0:c1, a0:a1] = True
                continue
            gx, gy = np.meshgrid(xs[a0:a1], ys[c0:c1])
            out[c0:c1, a0:a1] |= shapely.intersects_xy(self.geometry(i), gx, gy)
        return out
