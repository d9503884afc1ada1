"""Trémaux's algorithm (McGough §4.5): a maze walk that marks passages.

The maze is seen as a graph of cells (§4.5, Fig. 4.52: the coarse maze map, corridors one
cell wide): the robot is told the cell size ``cell`` and takes its start as a cell centre,
but it is not told where the walls are. It drives from cell centre to cell centre; a bump
on the way (a contact against the direction of travel) means a wall between the two
cells, and the robot returns to the centre it came from. The marks are the robot's
"lines on the floor", kept in its memory with its pose: every passage between two cells
counts how often it was walked (0, 1 or 2). At a cell:

- arriving at a cell visited before through a passage marked once: turn back;
- otherwise take the passage with the fewest marks (never one marked twice), a random
  one (``self.rng``, seeded) among equals, not the one just used unless it is the only
  way (a dead end).

The exit is the goal (the run ends there). Back at the start with every passage out of
it marked twice, there is no exit: ``Done("unreachable")``.

Sensing: a bump ring and the robot's pose.

Events: ``mark`` (``x``, ``y`` of the passage's midpoint, ``marks``) and ``wall``.

Params: ``cell`` [m] (0.6), ``speed`` [m/s] (0.25), ``max_time`` [s] (900, then
``Done("gave_up")``), ``bump_sensor``, ``pose_sensor``, ``goal``.
"""

from __future__ import annotations

import math
from typing import Any

import arena
from arena.config.schema import Number
from arena.geometry import Pose

from ._boundary import contact_of
from ._nav import NavController

__all__ = ["Tremaux"]

_DIRS = ((1, 0), (0, 1), (-1, 0), (0, -1))   # E, N, W, S


class Tremaux(NavController):
    """Trémaux's algorithm (McGough §4.5) on a lattice of cells, walls found by touch.

    Senses: bump ring, own pose. Params: ``cell``, ``speed``, ``max_time`` (900),
    ``bump_sensor``, ``pose_sensor``, ``goal``.
    """

    rate = 50
    param_specs = {"cell": Number(ge="1 cm", le="100 m")}    # the grid of junctions it marks

    def __init__(self, *, cell: float = 0.6, speed: float = 0.25, max_time: float = 900.0,
                 bump_sensor: str | None = None, **params: Any) -> None:
        super().__init__(speed=speed, max_time=max_time, **params)
        if cell <= 0:
            raise arena.ControllerError("Tremaux: cell must be > 0")
        self.cell = float(cell)
        self.bump_sensor = bump_sensor

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        self.bump_name = robot.sensor_of_type("bump_ring", name=self.bump_sensor)
        self.use_sense(self.bump_name)
        self.origin = (robot.start.x, robot.start.y)
        self.here = (0, 0)
        self.walls: set[tuple[tuple[int, int], tuple[int, int]]] = set()
        self.marks: dict[frozenset, int] = {}
        self.visited = {self.here}
        self.came: tuple[int, int] | None = None      # the cell we arrived from
        self.target: tuple[int, int] | None = None
        self.mode = "decide"

    def centre(self, c: tuple[int, int]) -> tuple[float, float]:
        return (self.origin[0] + c[0] * self.cell, self.origin[1] + c[1] * self.cell)

    def _choose(self) -> Any:
        here = self.here
        options = []
        for d in _DIRS:
            n = (here[0] + d[0], here[1] + d[1])
            if (here, n) in self.walls:
                continue
            m = self.marks.get(frozenset((here, n)), 0)
            if m < 2:
                options.append((m, n))
        if not options:
            return None
        back = [o for o in options if o[1] == self.came]
        ahead = [o for o in options if o[1] != self.came]
        if self.came is not None and back and self.returning_junction:
            return self.came
        if not ahead:
            return back[0][1] if back else None
        fewest = min(m for m, _ in ahead)
        ties = [n for m, n in ahead if m == fewest]
        return ties[int(self.rng.integers(len(ties)))] if len(ties) > 1 else ties[0]

    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        if self.mode == "decide":
            nxt = self._choose()
            if nxt is None:
                return arena.Done("unreachable", "Tremaux: every passage is marked twice, no exit")
            self.target = nxt
            self.mode = "go"
        goal_c = self.centre(self.target if self.mode == "go" else self.here)
        if self.mode == "go":
            bump = obs[self.bump_name]
            touch = contact_of(bump, (pose.x, pose.y), pose.theta, self.radius)
            here_c = self.centre(self.here)
            ux, uy = goal_c[0] - here_c[0], goal_c[1] - here_c[1]
            norm = math.hypot(ux, uy)
            if touch is not None and (touch[1][0] * ux + touch[1][1] * uy) / norm < -0.5:
                self.walls.add((self.here, self.target))
                self.walls.add((self.target, self.here))
                self.event("wall", x=round((here_c[0] + goal_c[0]) / 2, 4), y=round((here_c[1] + goal_c[1]) / 2, 4))
                self.mode = "back"
                goal_c = here_c
            elif math.dist((pose.x, pose.y), goal_c) < 0.06:
                edge = frozenset((self.here, self.target))
                self.marks[edge] = self.marks.get(edge, 0) + 1
                self.event("mark", x=round((here_c[0] + goal_c[0]) / 2, 4),
                           y=round((here_c[1] + goal_c[1]) / 2, 4), marks=self.marks[edge])
                # a junction seen before, reached by a fresh passage: Trémaux turns back
                self.returning_junction = self.target in self.visited and self.marks[edge] == 1
                self.came, self.here = self.here, self.target
                self.visited.add(self.here)
                self.mode = "decide"
                return arena.Twist(0.0, 0.0)
        if self.mode == "back" and math.dist((pose.x, pose.y), goal_c) < 0.06:
            self.mode = "decide"
            return arena.Twist(0.0, 0.0)
        return self.toward_point(goal_c, pose)

    returning_junction = False
