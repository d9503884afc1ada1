"""Wall following (McGough §4.5.1): keep one hand on the wall.

Drive straight (along ``heading_deg``, default the start heading) until the bump ring
touches a wall, then follow it with the wall on the right (``hand: right``) or the left,
using the shared touch follower (:mod:`controllers._boundary`). In a simply connected maze
this reaches the exit; started beside an island (a wall not joined to the outer wall) it
circles the island for ever: when the robot is back where it first touched the wall,
moving the same way, it stops with ``Done("gave_up")``.

Sensing: a bump ring and the robot's own pose (to notice that it closed a loop).

Params: ``hand`` (``"right"``), ``heading_deg`` (start heading), ``speed`` [m/s] (0.25),
``max_time`` [s] (600, then ``Done("gave_up")``), ``loop_tolerance`` [m] (0.1),
``bump_sensor``, ``pose_sensor``, ``goal`` (the exit: reaching it ends the run).
"""

from __future__ import annotations

import math
from typing import Any

import arena
from arena.geometry import Pose

from ._boundary import BoundaryFollower, contact_of
from ._nav import NavController

__all__ = ["WallFollow", "HandOnWall"]


class HandOnWall(NavController):
    """Straight along a heading until a wall, then follow it by one hand (shared base of
    :class:`WallFollow` and :class:`controllers.pledge.Pledge`)."""

    rate = 50
    needs_goal = False

    def __init__(self, *, hand: str = "right", heading_deg: float | None = None, speed: float = 0.25,
                 bump_sensor: str | None = None, **params: Any) -> None:
        super().__init__(speed=speed, **params)
        if hand not in ("right", "left"):
            raise arena.ControllerError(f"{type(self).__name__}: hand must be 'right' or 'left', got {hand!r}")
        self.hand = hand
        self.heading_param = math.radians(heading_deg) if heading_deg is not None else None
        self.bump_sensor = bump_sensor

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        self.bump_name = robot.sensor_of_type("bump_ring", name=self.bump_sensor)
        self.heading = self.heading_param if self.heading_param is not None else robot.start.theta
        self.use_sense(self.bump_name)
        self.follower = BoundaryFollower(-1 if self.hand == "right" else 1, robot.radius, sense=self.sense)
        self.mode = "forward"

    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        bump = obs[self.bump_name]
        if self.mode == "forward":
            touch = contact_of(bump, (pose.x, pose.y), pose.theta, self.radius)
            hx, hy = math.cos(self.heading), math.sin(self.heading)
            if touch is None or touch[1][0] * hx + touch[1][1] * hy > -0.2:
                return self.toward(self.heading, pose)
            self.follower.start(*touch)
            self.mode = "follow"
            self.event("hit_point", x=round(pose.x, 4), y=round(pose.y, 4))
            self.event("mode", mode="boundary_following", x=round(pose.x, 4), y=round(pose.y, 4))
            done = self.on_wall(pose)
            if done is not None:
                return done
        direction = self.follower.update((pose.x, pose.y), heading=pose.theta, t=obs.t)
        if self.follower.recovering:
            return self.toward(math.atan2(direction[1], direction[0]), pose, speed=0.5 * self.speed, reverse=True)
        done = self.on_follow(pose, direction)
        if done is not None:
            return done
        if self.mode == "forward":
            return self.toward(self.heading, pose)
        return self.toward(math.atan2(direction[1], direction[0]), pose)

    def on_wall(self, pose: Pose) -> Any:
        """Called when a wall is first touched in forward mode."""
        return None

    def on_follow(self, pose: Pose, direction: tuple[float, float]) -> Any:
        """Called every following step; may set ``self.mode = "forward"`` or return Done."""
        return None


class WallFollow(HandOnWall):
    """Left- or right-hand wall following (McGough §4.5.1), with loop detection.

    Senses: bump ring, own pose. Params: ``hand``, ``heading_deg``, ``speed``,
    ``loop_tolerance``, ``max_time``, ``bump_sensor``, ``pose_sensor``, ``goal``.
    """

    def __init__(self, *, loop_tolerance: float = 0.1, **params: Any) -> None:
        super().__init__(**params)
        self.loop_tolerance = float(loop_tolerance)

    def on_wall(self, pose: Pose) -> Any:
        self.first = (pose.x, pose.y)
        self.first_dir: tuple[float, float] | None = None
        self.away = False
        return None

    def on_follow(self, pose: Pose, direction: tuple[float, float]) -> Any:
        if self.first_dir is None and self.follower.arc_length > 0.05:
            self.first_dir = direction
        d = math.hypot(pose.x - self.first[0], pose.y - self.first[1])
        if d > 4 * self.loop_tolerance:
            self.away = True
        elif self.away and d < self.loop_tolerance and self.first_dir is not None and \
                direction[0] * self.first_dir[0] + direction[1] * self.first_dir[1] > 0.5:
            return arena.Done("gave_up", f"WallFollow: closed a loop of {self.follower.arc_length:.1f} m "
                                         "round the same wall (an island)")
        return None
