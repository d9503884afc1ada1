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

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(xmin, xmax, ymin, ymax) in metres."""
        h, w = self.cells.shape
        return (self.origin[0], self.origin[0] + w * self.resolution,
                self.origin[1], self.origin[1] + h * self.resolution)


def _runs(row: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) index pairs of True runs in a 1-D boolean array."""
    padded = np.concatenate(([False], row, [False])).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return list(zip(edges[0::2].tolist(), edges[1::2].tolist()))


def grid_rectangles(cells: np.ndarray) -> np.ndarray:
    """Cover occupied cells with axis-aligned rectangles ``[ix0, iy0, ix1, iy1)``.

    Runs of occupied cells in each row are extended upwards while the row above has the
    identical run, so a wall of any thickness becomes a few solid boxes.
    """
    open_runs: dict[tuple[int, int], int] = {}
    rects: list[tuple[int, int, int, int]] = []
    for iy in range(cells.shape[0]):
        runs = set(_runs(cells[iy]))
        for run in list(open_runs):
            if run not in runs:
                rects.append((run[0], open_runs.pop(run), run[1], iy))
        for run in runs:
            open_runs.setdefault(run, iy)
    for run, y0 in open_runs.items():
        rects.append((run[0], y0, run[1], cells.shape[0]))
    rects.sort(key=lambda r: (r[1], r[0]))
    return np.array(rects, dtype=np.int64).reshape(-1, 4)


def grid_boundary_segments(grid: OccupancyGrid) -> np.ndarray:
    """World segments ``(x0, y0, x1, y1)`` along every occupied/free cell boundary.

    Collinear unit edges are merged, so a straight wall is one segment. Outside the grid
    counts as free, so obstacles touching the image border get their outer face too.
    """
    cells = np.pad(grid.cells, 1, constant_values=False)
    res, (ox, oy) = grid.resolution, grid.origin
    segs: list[tuple[float, float, float, float]] = []
    horizontal = cells[1:, :] != cells[:-1, :]   # boundary y-lines between rows
    for k in range(horizontal.shape[0]):
        for a, b in _runs(horizontal[k, 1:-1]):
            y = oy + k * res
            segs.append((ox + a * res, y, ox + b * res, y))
    vertical = cells[:, 1:] != cells[:, :-1]     # boundary x-lines between columns
    for k in range(vertical.shape[1]):
        for a, b in _runs(vertical[1:-1, k]):
            x = ox + k * res
            segs.append((x, oy + a * res, x, oy + b * res))
    return np.array(segs, dtype=np.float64).reshape(-1, 4)
