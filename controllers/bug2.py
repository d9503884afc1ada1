"""Bug 2 (McGough §4.3.2, after Choset et al. / Lumelsky & Stepanov): the m-line.

The m-line joins the start and the goal. Motion to goal along the m-line until a hit
point q_H; then follow the boundary until the m-line is met again at a point m with
d(m, goal) < d(q_H, goal) from which moving towards the goal does not enter the obstacle;
leave there along the m-line. Back at q_H without such a point: ``Done("unreachable")``.

``leave_rule``: ``"closer"`` (default: the condition above, which makes Bug 2 complete)
or ``"any"``, the §4.3.2 prose ("continue until the m-line is re-encountered; if the bug
can depart in the direction of the goal, it proceeds"), which has no memory of the hit
distance and can cycle (worlds/nav/bug2_fails.yaml, Fig. 4.20); a hit point met twice is
then reported as ``Done("gave_up")``.

Sensing: a bump ring, the robot's own pose, the goal and its start (for the m-line).

Params: those of :mod:`controllers._bug` (``turn`` defaults to ``"travel"``, the book's
"in the direction of travel") plus ``leave_rule``.
"""

from __future__ import annotations

import math
from typing import Any

import arena
from arena.geometry import Pose

from ._bug import BugBase

__all__ = ["Bug2"]

_AWAY = 0.05     # [m] of boundary followed before a crossing counts as m != q_H
_CLOSER = 0.02   # [m] d(m, goal) must be this much below d(q_H, goal)


class Bug2(BugBase):
    """Bug 2 (McGough §4.3.2): leave the boundary where it meets the m-line closer to the
    goal; ``Done("unreachable")`` back at the hit point.

    Senses: bump ring, own pose, goal, start. Params: ``speed``, ``turn`` ("travel"),
    ``leave_rule`` ("closer" | "any"), ``max_time``, ``max_boundary``, ``hit_tolerance``,
    ``bump_sensor``, ``pose_sensor``, ``goal``.
    """

    def __init__(self, *, leave_rule: str = "closer", turn: str = "travel", **params: Any) -> None:
        super().__init__(turn=turn, **params)
        if leave_rule not in ("closer", "any"):
            raise arena.ControllerError(f"Bug2: leave_rule must be 'closer' or 'any', got {leave_rule!r}")
        self.leave_rule = leave_rule

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        self.start = (robot.start.x, robot.start.y)
        dx, dy = self.goal[0] - self.start[0], self.goal[1] - self.start[1]
        self.m_len = math.hypot(dx, dy) or 1.0
        self.m_dir = (dx / self.m_len, dy / self.m_len)
        self.hits: list[tuple[float, float]] = []
        self._last_side: float | None = None

    def m_line_offset(self, pose: Pose) -> tuple[float, float]:
        """(signed distance from the m-line, position along it) of the robot."""
        px, py = pose.x - self.start[0], pose.y - self.start[1]
        return (self.m_dir[0] * py - self.m_dir[1] * px, self.m_dir[0] * px + self.m_dir[1] * py)

    def motion_heading(self, pose: Pose) -> float:
        # Hold the m-line: aim at a point on it half a metre ahead of the robot's projection.
        _, along = self.m_line_offset(pose)
        ahead = min(self.m_len, along + 0.5)
        return math.atan2(self.start[1] + ahead * self.m_dir[1] - pose.y,
                          self.start[0] + ahead * self.m_dir[0] - pose.x)

    def on_hit(self, pose: Pose) -> Any:
        if self.leave_rule == "any":
            for hx, hy in self.hits:
                if math.hypot(pose.x - hx, pose.y - hy) < self.tol:
                    return arena.Done("gave_up", "Bug2: the same hit point again (a cycle)")
        self.hits.append((pose.x, pose.y))
        self._last_side = None
        self.hit_dist = self.goal_distance(pose)
        return None

    def leave_now(self, pose: Pose, direction: tuple[float, float]) -> bool:
        side, along = self.m_line_offset(pose)
        crossed = self._last_side is not None and (side == 0.0 or (side > 0) != (self._last_side > 0))
        self._last_side = side
        if not crossed or not (0.0 < along <= self.m_len + self.tol):
            return False
        # m != q_H: the robot has moved along the boundary since the hit (by arc length: a
        # leave point may lie within centimetres of q_H where the m-line clips a corner)
        if self.follower.arc_length < _AWAY:
            return False
        if self.leave_rule == "closer" and self.goal_distance(pose) >= self.hit_dist - _CLOSER:
            return False
        if self.leave_rule == "any" and math.hypot(pose.x - self.hit[0], pose.y - self.hit[1]) < self.tol:
            return False
        return self.free_towards_goal(pose)
