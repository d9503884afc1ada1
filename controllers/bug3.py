"""Bug 3 (McGough §4.3.3): leave as soon as the boundary's tangent line points at the goal.

Motion to goal (straight for the goal) until a hit point q_H; turn left (or right) and
follow the boundary until, at a point m, the tangent line of the followed curve passes
through the goal (within ``leave_angle_deg``), with d(m, goal) < d(q_H, goal) and the goal
direction free of the obstacle; then leave straight for the goal.

Back at q_H without such a point the book concludes the goal is unreachable, but that is
not proven: where every tangent point from the goal lies farther from it than q_H (a cup
that opens away from the goal, hit deep inside) no point qualifies although the goal can
be reached. Having gone round the whole boundary, Bug 3 knows what Bug 1 knows, so it
switches to Bug 1's rule (a ``fallback`` event): it follows the boundary, the shorter way,
to the point q_L closest to the goal and leaves there; only if moving towards the goal
from q_L enters the obstacle is the goal unreachable, which the circumnavigation proves.

The tangent is that of the followed curve (the obstacle grown by the robot radius), i.e.
the boundary normal turned by 90°, not the follower's steering direction, which round a
corner carries a correction back onto the orbit of up to ~15°.

``tangent``: ``"line"`` (default) reads the book's "tangent line at m points towards the
goal" as a line: either way along it. On a convex obstacle the line through the goal
touches the boundary at two points, where the goal comes into and goes out of view (the
§4.3.2 prose: leave "when the obstacle no longer blocks the goal"). ``"forward"`` accepts
only the tangent in the direction of travel, i.e. only the point where the goal comes into
view; when that point is farther from the goal than q_H (a thin obstacle hit near the
end nearer the goal and followed the long way round: worlds/nav/open_02, open_03, open_11)
no point qualifies: the book's Bug 3 would conclude the goal is unreachable (see below).

Sensing: a bump ring, the robot's own pose and the goal.

Params: those of :mod:`controllers._bug` plus ``leave_angle_deg`` (10), ``tangent``
(``"line"``), ``fallback`` (True: Bug 1's rule back at q_H; False: stop there with
``Done("gave_up")``) and ``shortest_way`` (as Bug 1's, for the fallback).
"""

from __future__ import annotations

import math
from typing import Any

import arena
from arena.geometry import Pose

from .bug1 import Bug1

__all__ = ["Bug3"]


class Bug3(Bug1):
    """Bug 3 (McGough §4.3.3): leave where the boundary's tangent line points at the goal
    (closer than the hit point, goal direction free); back at the hit point, Bug 1's rule
    (leave at the closest point, or ``Done("unreachable")`` if the goal direction there
    enters the obstacle).

    Senses: bump ring, own pose, goal. Params: ``speed``, ``turn``, ``leave_angle_deg``,
    ``tangent`` ("line" | "forward"), ``max_time``, ``max_boundary``, ``hit_tolerance``,
    ``bump_sensor``, ``pose_sensor``, ``goal``.
    """

    def __init__(self, *, leave_angle_deg: float = 10.0, tangent: str = "line", fallback: bool = True,
                 **params: Any) -> None:
        super().__init__(**params)
        self.fallback = bool(fallback)
        if tangent not in ("line", "forward"):
            raise arena.ControllerError(f"Bug3: tangent must be 'line' or 'forward', got {tangent!r}")
        self.tangent = tangent
        self.leave_cos = math.cos(math.radians(leave_angle_deg))

    def on_hit(self, pose: Pose) -> Any:
        self.hit_dist = self.goal_distance(pose)
        return super().on_hit(pose)

    def on_return_to_hit(self, pose: Pose) -> Any:
        if self.phase == "circumnavigate":
            if not self.fallback:
                return arena.Done("gave_up", "Bug3: back at the hit point without a leave point "
                                             "(the book concludes unreachable; not proven)")
            self.event("fallback", rule="bug1", x=round(pose.x, 4), y=round(pose.y, 4))
        return super().on_return_to_hit(pose)

    def leave_now(self, pose: Pose, direction: tuple[float, float]) -> bool:
        if self.phase != "circumnavigate":
            return super().leave_now(pose, direction)
        n = self.follower.estimated_normal((pose.x, pose.y))
        if n is None:
            return False
        side = self.follower.side
        gx, gy = self.goal_unit(pose)
        along = -side * n[1] * gx + side * n[0] * gy       # tangent in the travel direction · goal
        if (abs(along) if self.tangent == "line" else along) < self.leave_cos:
            return False
        if self.goal_distance(pose) >= self.hit_dist - 0.5 * self.tol:
            return False
        return self.free_towards_goal(pose)
