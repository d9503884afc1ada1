"""The state machine shared by the tactile Bug algorithms (McGough §4.3.1-4.3.3).

Two behaviours: *motion to goal* (head straight for the goal) and *boundary following*
(the follower of :mod:`controllers._boundary`). A hit is a touched boundary point (or,
with a lidar, one within the follower's distance) whose normal opposes the direction of
motion; the robot's position then is the hit point q_H (the book's point robot is the
robot's centre, tracing the obstacle grown by the robot radius). Subclasses decide when to
leave the boundary (:meth:`BugBase.leave_now`) and what a return to the hit point means
(:meth:`BugBase.on_return_to_hit`).

The robot is back at its hit point when it passes the place where it started following
again after a closed loop: near it (``hit_tolerance``) with the boundary tangent turned by
a full turn (±360°) since, so that jitter near the hit point cannot pass for a loop. Only
such a loop lets a Bug conclude ``unreachable``; every other way of stopping is
``gave_up`` with its reason: ``max_time``, ``max_boundary`` metres of boundary followed,
or ``max_stalls`` times stuck (the follower backs off when it makes no progress).

Events: ``hit_point``, ``leave_point`` and ``mode`` (``mode=motion_to_goal`` /
``boundary_following``), each with ``x``, ``y``.

Params common to the family: ``speed`` [m/s] (0.3), ``turn`` (``"left"``: after a hit
the robot turns left, so the obstacle is on its right; ``"right"``; ``"travel"``: the
way whose tangent a has v·a > 0 for the direction of travel v, left on a tie, §4.3.2), ``max_time`` [s]
(600; then ``Done("gave_up")``), ``max_boundary`` [m] (300: followed boundary length
after which it gives up), ``max_stalls`` (40), ``hit_tolerance`` [m] (how close counts as
back at the hit point; default 0.75 R, at least 0.1 m), ``range_sensor`` (``"auto"``: the
robot's first lidar if it has one, so it follows at a distance instead of by touch; a
lidar's name; or ``"none"``), ``bump_sensor``, ``pose_sensor`` (names), ``goal``.
"""

from __future__ import annotations

import math
from typing import Any

import arena
from arena.geometry import Pose

from ._boundary import TOUCH_EPS, BoundaryFollower
from ._nav import NavController

__all__ = ["BugBase", "range_sensor_of"]

# A contact blocks the way to the goal when its normal is against the direction of motion.
_BLOCKED_DOT = -0.2
# The boundary tangent turns by ±2π round a closed loop; less than this is no loop.
_LOOP_TURN = 1.5 * math.pi


def range_sensor_of(robot: arena.RobotInfo, choice: str | None) -> str | None:
    """The lidar a controller should use: ``"auto"`` the first one (or None), ``"none"``
    None, else the named sensor (checked)."""
    if choice in (None, "none"):
        return None
    if choice == "auto":
        for name, spec in robot.sensors.items():
            if spec["type"] == "lidar":
                return name
        return None
    return robot.sensor_of_type("lidar", name=choice)


class BugBase(NavController):
    """Motion to goal + tactile boundary following; see the module docstring."""

    rate = 50

    def __init__(self, *, speed: float = 0.3, turn: str = "left", max_time: float = 600.0,
                 max_boundary: float = 300.0, max_stalls: int = 40, hit_tolerance: float | None = None,
                 range_sensor: str = "auto", bump_sensor: str | None = None,
                 pose_sensor: str | None = None, goal: Any = None) -> None:
        super().__init__(speed=speed, max_time=max_time, goal=goal, pose_sensor=pose_sensor)
        if turn not in ("left", "right", "travel"):
            raise arena.ControllerError(f"{type(self).__name__}: turn must be 'left', 'right' or "
                                        f"'travel', got {turn!r}")
        self.turn = turn
        self.max_boundary = float(max_boundary)
        self.max_stalls = int(max_stalls)
        self.hit_tolerance_param = hit_tolerance
        self.range_choice = range_sensor
        self.bump_sensor = bump_sensor

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        self.bump_name = robot.sensor_of_type("bump_ring", name=self.bump_sensor)
        self.use_sense(self.bump_name, range_sensor_of(robot, self.range_choice))
        self.tol = self.hit_tolerance_param or max(0.1, 0.75 * robot.radius)
        # turning left after a head-on hit puts the obstacle on the right (side -1)
        self.follower = BoundaryFollower(-1 if self.turn == "left" else 1, robot.radius, sense=self.sense)
        self.mode = "motion_to_goal"
        self.hit: tuple[float, float] | None = None
        self.leave: tuple[float, float] | None = None
        self.boundary_total = 0.0
        self._away_from_hit = False
        self._anchor: tuple[float, float, float] | None = None
        self._started = False

    # hooks ---------------------------------------------------------------------------------
    def motion_heading(self, pose: Pose) -> float:
        """Heading of motion to goal (Bug 2 overrides it to hold the m-line)."""
        return self.goal_heading(pose)

    def choose_side(self, pose: Pose, normal: tuple[float, float]) -> int:
        """Which way round to follow from a hit: -1 (obstacle on the right) or +1."""
        if self.turn == "travel":
            gx, gy = self.goal_unit(pose)
            along = -normal[1] * gx + normal[0] * gy     # v · (normal rotated +90°)
            if abs(along) > 0.1:
                return 1 if along > 0 else -1
        return 1 if self.turn == "right" else -1

    def on_hit(self, pose: Pose) -> Any:
        """Called at a new hit point; return Done to finish, else None."""
        return None

    def leave_now(self, pose: Pose, direction: tuple[float, float]) -> bool:
        """During boundary following: leave towards the goal now?"""
        return False

    def on_return_to_hit(self, pose: Pose) -> Any:
        """Back at the hit point after a closed loop round the boundary; return Done or None."""
        return arena.Done("unreachable", f"{type(self).__name__}: back at the hit point "
                                         "without a valid leave point")

    def on_boundary_step(self, pose: Pose) -> Any:
        """Called every boundary-following step (Bug 1 records distances)."""
        return None

    # helpers ---------------------------------------------------------------------------------
    def goal_unit(self, pose: Pose) -> tuple[float, float]:
        d = self.goal_distance(pose) or 1.0
        return ((self.goal[0] - pose.x) / d, (self.goal[1] - pose.y) / d)

    def free_towards_goal(self, pose: Pose) -> bool:
        """The book's "if the robot moves toward the goal it would not hit the obstacle",
        judged from the boundary points the robot knows: its disk swept a radius towards
        the goal covers none of them (:meth:`BoundarySense.swept_clear`)."""
        return self.sense.swept_clear((pose.x, pose.y), self.goal_unit(pose))

    def set_mode(self, mode: str, pose: Pose) -> None:
        self.mode = mode
        self.event("mode", mode=mode, x=round(pose.x, 4), y=round(pose.y, 4))

    def depart(self, pose: Pose) -> None:
        """Leave the boundary here, towards the goal."""
        self.leave = (pose.x, pose.y)
        self.event("leave_point", x=round(pose.x, 4), y=round(pose.y, 4))
        self.set_mode("motion_to_goal", pose)

    def blocking(self, pose: Pose, heading: float) -> tuple[tuple[float, float], tuple[float, float]] | None:
        """The known boundary point that blocks motion along ``heading`` here, as
        (point, normal), or None: touched (or, with a lidar, within the follower's distance)
        with its normal against the motion."""
        reach = self.radius + (self.follower.range_gap if self.sense.has_range else TOUCH_EPS)
        pts, d, u = self.sense.near((pose.x, pose.y), reach)
        if not len(d):
            return None
        hx, hy = math.cos(heading), math.sin(heading)
        dots = u[:, 0] * hx + u[:, 1] * hy
        k = int(dots.argmin())
        if dots[k] >= _BLOCKED_DOT:
            return None
        return ((float(pts[k, 0]), float(pts[k, 1])), (float(u[k, 0]), float(u[k, 1])))

    # the state machine ----------------------------------------------------------------------
    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        if not self._started:
            self._started = True
            self.set_mode("motion_to_goal", pose)
        if self.mode == "motion_to_goal":
            heading = self.motion_heading(pose)
            touch = self.blocking(pose, heading)
            if touch is not None:
                return self._hit(pose, touch, obs)
            return self.toward_point(self.goal, pose) if self.goal_distance(pose) < 1.0 else \
                self.toward(heading, pose)
        return self._follow(pose, obs)

    def _hit(self, pose: Pose, touch: tuple, obs: arena.Observation) -> Any:
        self.hit = (pose.x, pose.y)
        self._anchor = None
        self._away_from_hit = False
        self.event("hit_point", x=round(pose.x, 4), y=round(pose.y, 4))
        done = self.on_hit(pose)
        if done is not None:
            return done
        self.follower.side = self.choose_side(pose, touch[1])
        self.follower.start(touch[0], touch[1])
        self.set_mode("boundary_following", pose)
        return self._follow(pose, obs)

    def _follow(self, pose: Pose, obs: arena.Observation) -> Any:
        before = self.follower.arc_length
        direction = self.follower.update((pose.x, pose.y), heading=pose.theta, t=obs.t)
        self.boundary_total += self.follower.arc_length - before
        if self.boundary_total > self.max_boundary:
            return arena.Done("gave_up", f"{type(self).__name__}: followed {self.max_boundary:g} m "
                                         "of boundary without arriving")
        if self.follower.stalls > self.max_stalls:
            return arena.Done("gave_up", f"{type(self).__name__}: stuck {self.follower.stalls} times "
                                         f"near ({pose.x:.2f}, {pose.y:.2f})")
        if self.follower.recovering:
            return self.toward(math.atan2(direction[1], direction[0]), pose, speed=0.5 * self.speed,
                               reverse=True)
        done = self.on_boundary_step(pose)
        if done is not None:
            return done
        if self._anchor is None and self.follower.arc_length >= 0.3:
            # the loop is closed where the robot passes again on the followed curve: anchor
            # it a little after the hit, once the robot moves along the boundary
            self._anchor = (pose.x, pose.y, self.follower.turning)
        if self._anchor is not None:
            ax, ay, turn0 = self._anchor
            d_hit = math.hypot(pose.x - ax, pose.y - ay)
            if d_hit > 2.0 * self.tol:
                self._away_from_hit = True
            elif self._away_from_hit and d_hit < self.tol and \
                    abs(self.follower.turning - turn0) > _LOOP_TURN:
                self._away_from_hit = False
                self._anchor = (ax, ay, self.follower.turning)
                done = self.on_return_to_hit(pose)
                if done is not None:
                    return done
        if self.mode == "boundary_following" and self.leave_now(pose, direction):
            self.depart(pose)
            return self.toward(self.goal_heading(pose), pose)
        if self.mode != "boundary_following":
            return self.toward(self.goal_heading(pose), pose)
        return self.toward(math.atan2(direction[1], direction[0]), pose)
