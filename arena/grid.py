"""Occupancy grids: the cells of a bitmap map, and their rectangles and boundary edges.

A bitmap map (:mod:`arena.config.maps` reads ROS map_server files) is an
:class:`OccupancyGrid` (kept for planners); the world covers it with solid axis-aligned
rectangles for physics (greedy merge of occupied runs, so the edges lie exactly on the pixel
boundary) and gives its boundary segments to the ray casters.

>>> import numpy as np
>>> grid = OccupancyGrid(np.array([[0, 1], [0, 0]], dtype=bool), resolution=0.5, origin=(0.0, 0.0))
>>> grid.is_occupied_xy(0.75, 0.25), grid.is_occupied_xy(0.25, 0.25)
(True, False)
>>> grid_rectangles(grid.cells).tolist()
[[1, 0, 2, 1]]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["OccupancyGrid", "grid_rectangles", "grid_boundary_segments"]


@dataclass
class OccupancyGrid:
    """A boolean occupancy grid; ``cells[iy, ix]`` with row 0 at the *bottom* (smallest y).

    ``origin`` is the world position of the lower-left corner of cell (0, 0).
    """

    cells: np.ndarray
    resolution: float
    origin: tuple[float, float]

    @property
    def shape(self) -> tuple[int, int]:
        return self.cells.shape  # type: ignore[return-value]

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """(iy, ix) of the cell containing world point (x, y); may be outside the grid."""
        return (int(math.floor((y - self.origin[1]) / self.resolution)),
                int(math.floor((x - self.origin[0]) / self.resolution)))

    def center_of(self, iy: int, ix: int) -> tuple[float, float]:
        return (self.origin[0] + (ix + 0.5) * self.resolution,
                self.origin[1] + (iy + 0.5) * self.resolution)

    def in_bounds(self, iy: int, ix: int) -> bool:
        return 0 <= iy < self.cells.shape[0] and 0 <= ix < self.cells.shape[1]

    def is_occupied_xy(self, x: float, y: float) -> bool:
        iy, ix = self.cell_of(x, y)
        return (not self.in_bounds(iy, ix)) or bool(self.cells[iy, ix])

    def inflated(self, radius: float) -> "OccupancyGrid":
        """A copy with every occupied cell grown by ``radius`` metres (a disk)."""
        k = int(math.ceil(radius / self.resolution))
        src = self.cells
        out = src.copy()
        h, w = src.shape
        for dy in range(-k, k + 1):
            for dx in range(-k, k + 1):
                if (dx == 0 and dy == 0) or (dx * dx + dy * dy) * self.resolution ** 2 > radius ** 2 + 1e-12:
                    continue
                ys, yd = (slice(0, h - dy), slice(dy, h)) if dy >= 0 else (slice(-dy, h), slice(0, h + dy))
                xs, xd = (slice(0, w - dx), slice(dx, w)) if dx >= 0 else (slice(-dx, w), slice(0, w + dx))
                out[yd, xd] |= src[ys, xs]
        return OccupancyGrid(out, self.resolution, self.origin)

    def rectangles(self) -> np.ndarray:
        """:func:`grid_rectangles` of the cells, computed once (a grid's cells are not
        changed once it is made: :meth:`inflated` and the planners make new grids)."""
        rects = self.__dict__.get("_rectangles")
        if rects is None:
            rects = self.__dict__["_rectangles"] = grid_rectangles(self.cells)
        return rects

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(xmin, xmax, ymin, ymax) in metres."""
        h, w = self.cells.shape
        return (self.origin[0], self.origin[0] + w * self.resolution,
                self.origin[1], self.origin[1] + h * self.resolution)


def _row_runs(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(row, start, stop)`` of every run of True in each row of a 2-D boolean array
    (``[start, stop)``), in row-major order: rows ascending, then starts."""
    h, w = rows.shape
    padded = np.zeros((h, w + 2), dtype=bool)
    padded[:, 1:-1] = rows
    flips = np.flatnonzero(padded[:, 1:] != padded[:, :-1])   # a run's start, then its stop
    row, col = np.divmod(flips, w + 1)
    return row[0::2], col[0::2], col[1::2]


def grid_rectangles(cells: np.ndarray) -> np.ndarray:
    """Cover occupied cells with axis-aligned rectangles ``[ix0, iy0, ix1, iy1)``.

    Runs of occupied cells in each row are extended upwards while the row above has the
    identical run, so a wall of any thickness becomes a few solid boxes. Sorted by
    ``(iy0, ix0)``. Vectorised: the runs of every row at once, then each chain of one run in
    consecutive rows is one rectangle.
    """
    row, a, b = _row_runs(np.asarray(cells, dtype=bool))
    if row.size == 0:
        return np.zeros((0, 4), dtype=np.int64)
    order = np.lexsort((row, b, a))   # the same run in consecutive rows: adjacent
    row, a, b = row[order], a[order], b[order]
    new = np.ones(row.size, dtype=bool)
    new[1:] = (a[1:] != a[:-1]) | (b[1:] != b[:-1]) | (row[1:] != row[:-1] + 1)
    first = np.flatnonzero(new)
    last = np.append(first[1:], row.size) - 1
    rects = np.column_stack([a[first], row[first], b[first], row[last] + 1]).astype(np.int64)
    return rects[np.lexsort((rects[:, 0], rects[:, 1]))]


def grid_boundary_segments(grid: OccupancyGrid) -> np.ndarray:
    """World segments ``(x0, y0, x1, y1)`` along every occupied/free cell boundary.

    Collinear unit edges are merged, so a straight wall is one segment. Outside the grid
    counts as free, so obstacles touching the image border get their outer face too. The
    horizontal segments come first (by y, then x), then the vertical ones (by x, then y).
    """
    cells = np.asarray(grid.cells, dtype=bool)
    h, w = cells.shape
    res, (ox, oy) = grid.resolution, grid.origin
    p = np.zeros((h + 2, w + 2), dtype=bool)
    p[1:-1, 1:-1] = cells
    across = p[1:] != p[:-1]             # (h+1, w+2): boundary y-lines between rows, False at both ends
    flips = np.flatnonzero(across[:, 1:] != across[:, :-1])   # runs along x: start, stop, ...
    k, col = np.divmod(flips, w + 1)
    k, a, b = k[0::2], col[0::2], col[1::2]
    y = oy + k * res
    horizontal = np.column_stack([ox + a * res, y, ox + b * res, y])
    along = p[:, 1:] != p[:, :-1]        # (h+2, w+1): boundary x-lines between columns
    r, k = np.nonzero(along[1:] != along[:-1])                # runs along y, found row by row
    order = np.argsort(k, kind="stable")                      # by column, then row
    r, k = r[order], k[order]
    k, a, b = k[0::2], r[0::2], r[1::2]
    x = ox + k * res
    vertical = np.column_stack([x, oy + a * res, x, oy + b * res])
    return np.vstack([horizontal, vertical]).astype(np.float64).reshape(-1, 4)
