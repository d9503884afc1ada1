"""Wave-front planner (McGough §4.6) on the world's occupancy grid, then path following.

The robot is *given the map* (the book's wave-front assumes it): ``RobotInfo.world_map``,
the world's occupancy grid, which no other controller here reads. The grid is inflated
by the robot radius plus ``margin`` (§4.4.4: grow the obstacles, plan for a point), the
world's border counting as an obstacle. *Fill*: starting from the goal cell the wave
labels every reachable free cell with its travel distance to the goal (8 neighbours, a
diagonal step costing √2, no corner cutting between two occupied cells). *Descent*: from
the start cell, step to the neighbour that lowers the label most until the goal; the
result is a shortest path on the grid. The robot then tracks the path by pure pursuit
(a look-ahead point on the path, heading control for any drive).

If the goal cell is not labelled from the start (not connected, or inside an obstacle),
the controller finishes at once with ``Done("unreachable")``.

:func:`brushfire` is the same wave started from every obstacle cell (§17.2): the
distance-to-obstacle labels that grid potentials use.

Events: ``path`` with ``points=[[x, y], ...]`` (the planned path) and ``length`` [m].

Params: ``speed`` [m/s] (0.3), ``resolution`` [m] (grid cell; default the world's, 0.05
for polygon worlds), ``margin`` [m] (0.05), ``lookahead`` [m] (0.35), ``max_time`` [s]
(600, then ``Done("gave_up")``), ``goal``, ``pose_sensor``.

>>> import numpy as np
>>> from arena.grid import OccupancyGrid
>>> free = OccupancyGrid(np.zeros((3, 4), dtype=bool), 1.0, (0.0, 0.0))
>>> dist = wave_fill(free.cells, (0, 3))
>>> round(float(dist[2, 0]), 3)          # 3 steps: two diagonal, one straight
3.828
>>> descend(dist, (2, 0))
[(2, 0), (1, 1), (0, 2), (0, 3)]
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import arena
from arena.geometry import Pose
from arena.grid import OccupancyGrid

from ._nav import NavController

__all__ = ["Wavefront", "wave_fill", "descend", "plan_on_grid", "path_length", "brushfire"]

_SQRT2 = math.sqrt(2.0)
_STEPS = [(-1, 0, 1.0), (1, 0, 1.0), (0, -1, 1.0), (0, 1, 1.0),
          (-1, -1, _SQRT2), (-1, 1, _SQRT2), (1, -1, _SQRT2), (1, 1, _SQRT2)]


def _shift(a: np.ndarray, dy: int, dx: int, fill: Any) -> np.ndarray:
    """``out[iy, ix] = a[iy + dy, ix + dx]`` (``fill`` outside)."""
    out = np.full_like(a, fill)
    h, w = a.shape
    ys, yd = (slice(dy, h), slice(0, h - dy)) if dy >= 0 else (slice(0, h + dy), slice(-dy, h))
    xs, xd = (slice(dx, w), slice(0, w - dx)) if dx >= 0 else (slice(0, w + dx), slice(-dx, w))
    out[yd, xd] = a[ys, xs]
    return out


def wave_fill(occupied: np.ndarray, goal: tuple[int, int]) -> np.ndarray:
    """Travel distance (in cells) from every free cell to ``goal`` (iy, ix); inf if cut off.

    The §4.6 fill with Euclidean step costs, computed as repeated relaxation of all cells
    at once until nothing changes (each sweep advances the wave by at least one cell).
    """
    free = ~occupied
    dist = np.full(occupied.shape, np.inf)
    if not free[goal]:
        return dist
    dist[goal] = 0.0
    # a diagonal step is allowed only when both cells beside it are free (no corner cutting)
    allowed = {}
    for dy, dx, _ in _STEPS:
        ok = free & _shift(free, dy, dx, False)
        if dy and dx:
            ok &= _shift(free, dy, 0, False) & _shift(free, 0, dx, False)
        allowed[(dy, dx)] = ok
    while True:
        best = dist
        for dy, dx, cost in _STEPS:
            cand = np.where(allowed[(dy, dx)], _shift(dist, dy, dx, np.inf) + cost, np.inf)
            best = np.minimum(best, cand)
        if np.array_equal(best, dist):
            return dist
        dist = best


def brushfire(occupied: np.ndarray, connectivity: int = 8) -> np.ndarray:
    """The §17.2 brushfire labels: occupied cells 1, their free neighbours 2, theirs 3, ...

    The same wave as the fill, started from every obstacle cell at once ("it is not a
    planner": it gives the distance to the nearest obstacle, for repulsive potentials).
    Free cells no wave reaches (no obstacle at all) stay 0.

    >>> occ = np.zeros((3, 5), dtype=bool); occ[1, 0] = True
    >>> brushfire(occ, connectivity=4).tolist()
    [[2, 3, 4, 5, 6], [1, 2, 3, 4, 5], [2, 3, 4, 5, 6]]
    >>> brushfire(occ, connectivity=8)[0].tolist()
    [2, 2, 3, 4, 5]
    """
    if connectivity not in (4, 8):
        raise ValueError("connectivity must be 4 or 8")
    steps = _STEPS[:4] if connectivity == 4 else _STEPS
    label = np.where(occupied, 1, 0).astype(np.int64)
    front = occupied.copy()
    k = 1
    while front.any():
        grown = np.zeros_like(front)
        for dy, dx, _ in steps:
            grown |= _shift(front, dy, dx, False)
        front = grown & (label == 0)
        k += 1
        label[front] = k
    return label


def descend(dist: np.ndarray, start: tuple[int, int]) -> list[tuple[int, int]]:
    """The §4.6 descent: from ``start`` step to the neighbour with the smallest label."""
    if not np.isfinite(dist[start]):
        return []
    h, w = dist.shape
    path = [start]
    cur = start
    while dist[cur] > 0.0:
        best, best_val = None, dist[cur] - 1e-9
        for dy, dx, cost in _STEPS:
            ny, nx = cur[0] + dy, cur[1] + dx
            if 0 <= ny < h and 0 <= nx < w:
                val = dist[ny, nx] + cost
                # the neighbour on a shortest path satisfies dist[cur] = dist[n] + cost
                if abs(val - dist[cur]) < 1e-6 and dist[ny, nx] < best_val:
                    best, best_val = (ny, nx), dist[ny, nx]
        if best is None:
            break
        cur = best
        path.append(cur)
    return path


def _padded_inflated(grid: OccupancyGrid, radius: float) -> OccupancyGrid:
    """The grid inflated by ``radius``, with everything outside the grid occupied."""
    k = int(math.ceil(radius / grid.resolution)) + 1
    cells = np.pad(grid.cells, k, constant_values=True)
    ox, oy = grid.origin
    padded = OccupancyGrid(cells, grid.resolution, (ox - k * grid.resolution, oy - k * grid.resolution))
    grown = padded.inflated(radius)
    return OccupancyGrid(grown.cells[k:-k, k:-k].copy(), grid.resolution, grid.origin)


def plan_on_grid(grid: OccupancyGrid, start: tuple[float, float], goal: tuple[float, float],
                 radius: float) -> list[tuple[float, float]]:
    """World-frame wave-front path from ``start`` to ``goal`` for a disk of ``radius``;
    [] when the goal is not connected to the start."""
    inflated = _padded_inflated(grid, radius)
    g, s = inflated.cell_of(*goal), inflated.cell_of(*start)
    if not (inflated.in_bounds(*g) and inflated.in_bounds(*s)):
        return []
    cells = inflated.cells.copy()
    cells[s] = False   # the robot's own cell: it stands there, whatever the rounding says
    dist = wave_fill(cells, g)
    return [inflated.center_of(iy, ix) for iy, ix in descend(dist, s)]


def path_length(points: list[tuple[float, float]]) -> float:
    return float(sum(math.dist(a, b) for a, b in zip(points, points[1:])))


class Wavefront(NavController):
    """Wave-front planner (McGough §4.6): plan on the given map, then follow the path.

    Senses: *the world map* (``RobotInfo.world_map``, as the book's wave-front is given
    it), own pose, goal. Params: ``speed``, ``resolution``, ``margin``, ``lookahead``,
    ``max_time``, ``pose_sensor``, ``goal``.
    """

    rate = 20

    def __init__(self, *, resolution: float | None = None, margin: float = 0.05,
                 lookahead: float = 0.35, **params: Any) -> None:
        super().__init__(**params)
        self.resolution, self.margin, self.lookahead = resolution, float(margin), float(lookahead)

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        if robot.world_map is None:
            raise arena.ControllerError("Wavefront needs the world map (RobotInfo.world_map)")
        grid = robot.world_map(self.resolution)
        start = (robot.start.x, robot.start.y)
        self.path = plan_on_grid(grid, start, self.goal, robot.radius + self.margin)
        if self.path:
            self.path[0] = start
            self.path.append(tuple(self.goal))
        self.index = 0
        self._announced = False

    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        if not self._announced:
            self._announced = True
            if not self.path:
                return arena.Done("unreachable", "Wavefront: the goal is not connected to the start on the map")
            pts = self.path[:: max(1, len(self.path) // 200)] + [self.path[-1]]
            self.event("path", points=[[round(x, 3), round(y, 3)] for x, y in pts],
                       length=round(path_length(self.path), 4))
        # pure pursuit: the first path point beyond the look-ahead distance
        p = (pose.x, pose.y)
        n = len(self.path)
        while self.index < n - 1 and math.dist(p, self.path[self.index]) < self.lookahead:
            self.index += 1
        return self.toward_point(self.path[self.index], pose, slow_down=self.index == n - 1)
