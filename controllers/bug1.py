"""Bug 1 (McGough §4.3.1, after Choset et al. / Lumelsky & Stepanov): exhaustive search.

Motion to goal until a hit point q_H; then follow the whole boundary back to q_H,
remembering the point q_L closest to the goal and the boundary length to it; then follow
the boundary again, the shorter way round, to q_L and leave towards the goal. If the goal
direction at q_L points into the obstacle (judged by touch: the boundary normal there),
the goal is unreachable: ``Done("unreachable")``.

Sensing: a bump ring (type ``bump_ring``), the robot's own pose (``pose``) and the goal;
nothing else about the world.

Params: those of :mod:`controllers._bug` (``speed``, ``turn``, ``max_time``,
``max_boundary``, ``hit_tolerance``, ``bump_sensor``, ``pose_sensor``, ``goal``), plus
``shortest_way`` (True: go to q_L the shorter way round, reversing if needed).
"""

from __future__ import annotations

import math
from typing import Any

import arena
from arena.geometry import Pose

from ._bug import BugBase

__all__ = ["Bug1"]


class Bug1(BugBase):
    """Bug 1 (McGough §4.3.1): circumnavigate, then leave at the boundary point closest to
    the goal; ``Done("unreachable")`` when the goal direction there enters the obstacle.

    Senses: bump ring, own pose, goal. Params: ``speed``, ``turn``, ``shortest_way``,
    ``max_time``, ``max_boundary``, ``hit_tolerance``, ``bump_sensor``, ``pose_sensor``,
    ``goal`` (see the module docstring and :mod:`controllers._bug`).
    """

    def __init__(self, *, shortest_way: bool = True, **params: Any) -> None:
        super().__init__(**params)
        self.shortest_way = bool(shortest_way)

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        self.phase = "circumnavigate"
        self.best: tuple[float, float] | None = None
        self.best_dist = math.inf
        self.best_arc = 0.0

    def on_hit(self, pose: Pose) -> Any:
        self.phase = "circumnavigate"
        self.best, self.best_dist, self.best_arc = (pose.x, pose.y), self.goal_distance(pose), 0.0
        return None

    def on_boundary_step(self, pose: Pose) -> Any:
        if self.phase == "circumnavigate":
            d = self.goal_distance(pose)
            if d < self.best_dist:
                self.best, self.best_dist, self.best_arc = (pose.x, pose.y), d, self.follower.arc_length
        return None

    def on_return_to_hit(self, pose: Pose) -> Any:
        if self.phase != "circumnavigate":
            return None
        perimeter = self.follower.arc_length
        self.phase = "to_leave"
        self.phase_min = math.inf
        if self.shortest_way and self.best_arc > perimeter / 2:
            self.follower.flip()
        return None

    def leave_now(self, pose: Pose, direction: tuple[float, float]) -> bool:
        if self.phase != "to_leave":
            return False
        d = self.goal_distance(pose)
        # The way back may pass q_L a few cm off (the offset curve depends on the direction
        # of travel): leave at q_L, or at the closest pass near it once it is behind us.
        passed = self.phase_min <= self.best_dist + self.tol and d > self.phase_min + 0.005
        self.phase_min = min(self.phase_min, d)
        if d > self.best_dist + 0.02 and not passed:
            return False
        if not self.free_towards_goal(pose):
            self._unreachable = True
        return True

    def depart(self, pose: Pose) -> None:
        super().depart(pose)
        self.phase = "leaving"

    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        command = super().navigate(obs, pose)
        if getattr(self, "_unreachable", False):
            return arena.Done("unreachable", f"{type(self).__name__}: moving towards the goal from the "
                                             "closest boundary point enters the obstacle")
        return command
