"""Wave-front planner (McGough §4.6) on the world's occupancy grid, then path following.

The robot is *given the map* (the book's wave-front assumes it): ``RobotInfo.world_map``,
the world's occupancy grid, which no other controller here reads. The grid is inflated
by the robot radius plus ``margin`` (§4.4.4: grow the obstacles, plan for a point), the
world's border counting as an obstacle. *Fill*: starting from the goal cell the wave
labels reachable free cells with their travel distance to the goal (8 neighbours, a
diagonal step costing √2, no corner cutting between two occupied cells), nearest first,
and stops once it labels the start (:func:`controllers._grid.wave_fill`). *Descent*: from
the start cell, step to the neighbour that lowers the label most until the goal; the
result is a shortest path on the grid. The robot then tracks the path by pure pursuit:
it heads for the farthest path point within ``lookahead`` that it can reach in a straight
line without coming closer to an obstacle than R + margin/2, so it does not cut corners.

A passage narrower than 2 (R + margin) closes on the inflated grid: the planner then
tries a smaller margin, down to none, and finally R less one cell (the grid cannot resolve
better). Only when the goal is not connected to the start even then does the controller
finish with ``Done("unreachable")`` (§4.6: the wave never reaches the start), at once.

:func:`brushfire` is the same wave started from every obstacle cell (§17.2): the
distance-to-obstacle labels that grid potentials use (see :mod:`controllers._grid` for
the nearest-obstacle ids and the equidistance cells).

Events: ``path`` with ``points=[[x, y], ...]`` (the planned path), ``length`` [m] and
``margin`` [m] (the margin it was planned with).

Params: ``speed`` [m/s] (0.3), ``resolution`` [m] (grid cell; default the world's, 0.05
for polygon worlds), ``margin`` [m] (0.12), ``lookahead`` [m] (0.35), ``max_time`` [s]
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
from arena.config.schema import Nullable, Number
from arena.grid import OccupancyGrid

from ._grid import brushfire, descend, inflate, wave_fill
from ._nav import NavController

__all__ = ["Wavefront", "wave_fill", "descend", "plan_on_grid", "path_length", "brushfire",
           "inflated_grid"]


def inflated_grid(grid: OccupancyGrid, radius: float) -> OccupancyGrid:
    """The grid inflated by ``radius`` [m], everything outside the grid counting as occupied."""
    res = grid.resolution
    k = int(math.ceil(max(radius, 0.0) / res)) + 1
    cells = np.pad(grid.cells, k, constant_values=True)
    grown = inflate(cells, max(radius, 0.0) / res)
    return OccupancyGrid(grown[k:-k, k:-k].copy(), res, grid.origin)


def plan_on_grid(grid: OccupancyGrid, start: tuple[float, float], goal: tuple[float, float],
                 radius: float, backend: str = "auto") -> list[tuple[float, float]]:
    """World-frame wave-front path from ``start`` to ``goal`` for a disk of ``radius``;
    [] when the goal is not connected to the start. ``backend``: :func:`wave_fill`'s."""
    inflated = inflated_grid(grid, radius)
    g, s = inflated.cell_of(*goal), inflated.cell_of(*start)
    if not (inflated.in_bounds(*g) and inflated.in_bounds(*s)):
        return []
    cells = inflated.cells.copy()
    cells[s] = False   # the robot's own cell: it stands there, whatever the rounding says
    dist = wave_fill(cells, g, stop=s, backend=backend)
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
    # a finer plan grid than 5 mm would not fit in memory for any but the smallest worlds
    param_specs = {"resolution": Nullable(Number(ge="5 mm", le="10 m")), "margin": Number(ge=0, le="100 m"),
                   "lookahead": Number(gt=0, le="100 m")}

    def __init__(self, *, resolution: float | None = None, margin: float = 0.12,
                 lookahead: float = 0.35, **params: Any) -> None:
        super().__init__(**params)
        if margin < 0 or lookahead <= 0:
            raise arena.ControllerError("Wavefront: margin must be >= 0 and lookahead > 0")
        self.resolution, self.margin, self.lookahead = resolution, float(margin), float(lookahead)

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        if robot.world_map is None:
            raise arena.ControllerError("Wavefront needs the world map (RobotInfo.world_map)")
        # a bump ring or lidar, if the robot has one, guards the tracking: a sliver thinner than
        # a cell is missing from the grid, and pressing into its tip would pin the robot
        bump = next((n for n, sp in robot.sensors.items() if sp["type"] == "bump_ring"), None)
        if bump is not None:
            self.use_sense(bump)
        grid = robot.world_map(self.resolution)
        start = (robot.start.x, robot.start.y)
        self.path: list[tuple[float, float]] = []
        self.planned_margin: float | None = None
        m = self.margin
        for margin in (m, m / 2, 0.0, -grid.resolution):
            self.path = plan_on_grid(grid, start, self.goal, robot.radius + margin)
            if self.path:
                self.planned_margin = margin
                break
        if self.path:
            self.path[0] = start
            self.path.append(tuple(self.goal))
            clear = robot.radius + max(0.0, self.planned_margin) / 2
            self._clear_grid = inflated_grid(grid, clear)
        self.index = 0
        self._announced = False

    def _visible(self, p: tuple[float, float], q: tuple[float, float]) -> bool:
        """Does the straight segment p → q keep R + margin/2 from every obstacle (grid)?"""
        g = self._clear_grid
        length = math.dist(p, q)
        n = max(2, int(length / (0.5 * g.resolution)) + 1)
        for k in range(1, n + 1):
            t = k / n
            if t * length < 0.1:
                continue        # the robot's own neighbourhood: it is there already
            iy, ix = g.cell_of(p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))
            if not g.in_bounds(iy, ix) or g.cells[iy, ix]:
                return False
        return True

    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        if not self._announced:
            self._announced = True
            if not self.path:
                return arena.Done("unreachable", "Wavefront: the goal is not connected to the start on the map")
            pts = self.path[:: max(1, len(self.path) // 200)] + [self.path[-1]]
            self.event("path", points=[[round(x, 3), round(y, 3)] for x, y in pts],
                       length=round(path_length(self.path), 4), margin=round(self.planned_margin, 4))
        p = (pose.x, pose.y)
        n = len(self.path)
        # the path point nearest the robot, among the next few metres of path
        window = self.path[self.index:self.index + 60]
        self.index += min(range(len(window)), key=lambda k: math.dist(p, window[k]))
        # pure pursuit: the farthest point within the look-ahead that is in clear view
        target = min(self.index + 2, n - 1)
        k = self.index + 1
        while k < n and math.dist(p, self.path[k]) <= self.lookahead:
            if k > target and self._visible(p, self.path[k]):
                target = k
            k += 1
        return self.toward_point(self.path[target], pose, slow_down=target == n - 1)
