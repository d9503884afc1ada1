"""Tangent bug (McGough §4.3.4, after Choset et al.): bug navigation with a range sensor.

The lidar gives the range map ρ_R(x, θ) of eq. (4.3): ranges beyond the finite range R
(``range``, default the lidar's maximum) count as ∞. Its discontinuities, neighbouring
beams whose ranges differ by more than ``delta`` or where one is ∞, give the points
O_1 ... O_n (the near end of each jump).

*Motion to goal*: if the straight way to the goal is free within R (no range point within
the robot radius + ``margin`` of the segment x → T), move to the goal (n = T); otherwise
move towards the O_i minimising the heuristic d(x, O_i) + d(O_i, q_goal) (aiming
``margin`` + R_robot beside it so the robot clears the corner). The chosen O_i are
recorded as ``discontinuity`` events (the chosen O_i is kept, rounded the same way, unless
another is better by ``epsilon``: the two corners of a wall's end have nearly equal
heuristics; a holonomic robot keeps the corner it rounds after passing it, where it is no
longer a jump). When the heuristic stops decreasing (it rises ``epsilon`` above its best value,
or two metres go by without lowering it) the robot switches to *boundary following*, in the
direction it was turning round the obstacle.

*Boundary following*: the shared follower (:mod:`controllers._boundary`) on the range
points keeps ``follow_distance`` from the boundary (§4.4.2: the travel direction is
orthogonal to the direction of the nearest point; a passage narrower than twice that is
followed down its middle), updating d_followed (the least distance to the goal reached
while following) and d_reach (the least distance to the goal of a free point in view that
the robot can drive to). Leave when d_reach < d_followed − ``epsilon``, and (``leave_to:
reach``, the default, as in Choset et al.) head for the point that achieves d_reach before
resuming motion to goal, so that the progress made is kept; ``leave_to: heuristic`` resumes
the heuristic motion to goal at once, as the book's algorithm box reads, and can cycle
(worlds/nav/tangent_cycle.yaml, Fig. 4.39). A full cycle round the obstacle (back where
following began after a closed loop: the boundary tangent turned a full turn) means the
goal is unreachable: ``Done("unreachable")``, once the loop was followed 3 cm beyond R. A
loop at the preferred distance is gone round again that close first (a ``follow_closer``
event): at ``follow_distance`` the follower passes by a door the robot fits through.

Cycles: starting boundary following again where it started before (the cycle of Fig.
4.39) ends the run with ``Done("gave_up")`` for ``leave_to: heuristic``. With ``reach`` the
robot goes round the other way the second time (a ``cycle`` event); the third time it
follows Bug 1's rule (a ``fallback`` event): round the whole boundary, then to the point
closest to the goal, where it leaves, or (the goal direction entering the obstacle there)
reports ``unreachable``; a fourth start there is ``gave_up``. The lidar's points are placed
from where the robot stood when the scan was taken (it may have turned since); single and
double dropouts between agreeing beams are filled; the bump ring, if any, guards every
command; and the robot backs off when it makes no progress (``max_stalls``, then
``gave_up``).

Sensing: a lidar (type ``lidar``), the robot's pose and the goal.

Params: ``speed`` [m/s] (0.3), ``range`` [m] (R, default the lidar's range_max),
``delta`` [m] (0.4), ``margin`` [m] (0.12), ``follow_distance`` [m] (R_robot + 0.1),
``epsilon`` [m] (0.1), ``leave_to`` (``"reach"`` | ``"heuristic"``), ``max_stalls`` (40),
``max_time`` [s] (600, then ``Done("gave_up")``), ``lidar_sensor``, ``pose_sensor``, ``goal``.
The range map's jumps are read by :mod:`controllers._scan`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import arena
from arena.geometry import Pose

from ._boundary import BoundaryFollower
from ._nav import NavController
from ._scan import discontinuities, fill_dropouts, followed_run

__all__ = ["TangentBug", "discontinuities"]

# [m] beyond R: how close the follower goes round a loop again before the loop counts as
# proof (the preferred distance is follow_distance - R)
_CLOSE_GAP = 0.03


def _round_from(p: tuple[float, float], d_goal: float) -> dict[str, Any]:
    """Bug 1's round of the whole boundary (the fallback), begun at ``p``, ``d_goal`` from the goal."""
    return {"phase": "round", "best": p, "best_d": d_goal, "min": math.inf}


class TangentBug(NavController):
    """Tangent bug (McGough §4.3.4) with a lidar of finite range R.

    Senses: lidar (range map and its discontinuities), own pose, goal. Params: ``speed``,
    ``range``, ``delta``, ``margin``, ``follow_distance``, ``epsilon``, ``leave_to``, ``max_time``,
    ``lidar_sensor``, ``pose_sensor``, ``goal`` (see the module docstring).
    """

    rate = 20

    def __init__(self, *, range: float | None = None, delta: float = 0.4, margin: float = 0.12,
                 follow_distance: float | None = None, epsilon: float = 0.1, leave_to: str = "reach",
                 max_stalls: int = 40, lidar_sensor: str | None = None, **params: Any) -> None:
        super().__init__(**params)
        self.max_stalls = int(max_stalls)
        if leave_to not in ("reach", "heuristic"):
            raise arena.ControllerError(f"TangentBug: leave_to must be 'reach' or 'heuristic', got {leave_to!r}")
        self.leave_to = leave_to
        self.range_param, self.delta, self.margin = range, float(delta), float(margin)
        self.follow_param, self.epsilon = follow_distance, float(epsilon)
        self.lidar_sensor = lidar_sensor

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        self.lidar_name = robot.sensor_of_type("lidar", name=self.lidar_sensor)
        spec = robot.sensors[self.lidar_name]
        self.R = float(self.range_param if self.range_param is not None else spec["range"][1])
        self.wrap = spec.get("fov", 2 * math.pi) >= 2 * math.pi - 1e-6
        self.clear = robot.radius + self.margin
        self.follow_distance = self.follow_param or robot.radius + 0.1
        bump = next((n for n, sp in robot.sensors.items() if sp["type"] == "bump_ring"), None)
        self.use_sense(bump, self.lidar_name, range_look=self.follow_distance + 1.0)
        self.follower = BoundaryFollower(1, robot.radius, range_gap=self.follow_distance - robot.radius,
                                         sense=self.sense)
        self.mode = "motion_to_goal"
        self.h_best = math.inf
        self.improved_at = 0.0
        self.follow_starts: list[tuple[tuple[float, float], float, int]] = []
        self.chosen: tuple[float, float] | None = None
        self.heading_side: int | None = None
        self.odometer = 0.0
        self.rise_from: float | None = None
        self.leave_target: tuple[float, float] | None = None
        self.exhaustive: dict | None = None
        self._last_pos: tuple[float, float] | None = None
        self._started = False

    # sensing --------------------------------------------------------------------------------
    def _points(self, scan: Any, pose: Pose) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Ranges (inf beyond R), world beam angles and hit points, from where the robot
        stood when the scan was taken."""
        ranges = fill_dropouts(np.asarray(scan.ranges, dtype=float), self.delta, self.wrap)
        ranges = np.where(ranges < self.R, ranges, np.inf)
        x, y, theta = self.scan_pose if self.scan_pose is not None else (pose.x, pose.y, pose.theta)
        ang = theta + scan.angle_min + scan.angle_increment * np.arange(len(ranges))
        finite = np.isfinite(ranges)
        pts = np.c_[x + np.where(finite, ranges, 0) * np.cos(ang),
                    y + np.where(finite, ranges, 0) * np.sin(ang)]
        return ranges, ang, pts

    def _free_length(self, pose: Pose, pts: np.ndarray, finite: np.ndarray, heading: float,
                     length: float) -> float:
        """How far the robot can go along ``heading`` (up to ``length``) before a range point
        comes within the clearance of its centre line (none, when it touches something that
        way)."""
        ux, uy = math.cos(heading), math.sin(heading)
        if self._contacts is not None and len(self._contacts) and \
                float((self._contacts @ np.array([ux, uy])).min()) < -0.05:
            return 0.0
        if not finite.any():
            return length
        d = pts[finite] - (pose.x, pose.y)
        along = d[:, 0] * ux + d[:, 1] * uy
        across = np.abs(-d[:, 0] * uy + d[:, 1] * ux)
        near = (across < self.clear) & (along > 0)
        if not near.any():
            return length
        hit = along[near] - np.sqrt(np.maximum(self.clear ** 2 - across[near] ** 2, 0.0))
        return float(max(0.0, min(length, hit.min())))

    # control --------------------------------------------------------------------------------
    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        if not self._started:
            self._started = True
            self.event("mode", mode="motion_to_goal", x=round(pose.x, 4), y=round(pose.y, 4))
        ranges, ang, pts = self._points(obs[self.lidar_name], pose)
        self.odometer += math.dist((pose.x, pose.y), self._last_pos) if self._last_pos else 0.0
        self._last_pos = (pose.x, pose.y)
        finite = np.isfinite(ranges)
        d_goal = self.goal_distance(pose)
        g_head = self.goal_heading(pose)
        reach = min(self.R, d_goal)
        free = self._free_length(pose, pts, finite, g_head, reach)
        if self.mode == "motion_to_goal":
            return self._motion_to_goal(pose, ranges, ang, pts, finite, d_goal, g_head, free, reach)
        return self._boundary(pose, ranges, ang, pts, finite, d_goal, g_head, free)

    def _motion_to_goal(self, pose, ranges, ang, pts, finite, d_goal, g_head, free, reach):
        if self.leave_target is not None:
            lx, ly = self.leave_target
            if free < reach - 1e-9 and math.dist((pose.x, pose.y), self.leave_target) > 0.25 and \
                    not self._blocked(ranges, ang, math.atan2(ly - pose.y, lx - pose.x)):
                return self.toward_point(self.leave_target, pose, slow_down=False)
            self.leave_target = None
        if free >= reach - 1e-9:
            self.h_best = min(self.h_best, d_goal)
            self.improved_at = self.odometer
            self.chosen = None
            return self.toward_point(self.goal, pose) if d_goal < 1.0 else self.toward(g_head, pose)
        if self.odometer > 0.3 and self.kind != "holonomic" and self._blocked(ranges, ang, pose.theta):
            # §4.3.4: "once close enough [to the boundary] ... just switch to boundary following"
            # (a holonomic robot does not move where it faces: its aim is checked below)
            return self._switch(pose, pts, finite, g_head, motion=pose.theta)
        def heuristic(k: int, side: int) -> tuple[float, int, int]:   # d(x, O_i) + d(O_i, q_goal)
            return math.dist((pose.x, pose.y), pts[k]) + math.dist(pts[k], self.goal), k, side
        cands = [heuristic(k, side) for k, side in discontinuities(ranges, self.delta, self.wrap)]
        same = None   # the O_i we head for, seen again: the candidate nearest it, rounded the same way
        if self.chosen is not None:
            if kept := [c for c in cands if c[2] == self.heading_side]:
                same = min(kept, key=lambda c: math.dist(pts[c[1]], self.chosen))
                if math.dist(pts[same[1]], self.chosen) >= 0.3:
                    same = None
            if same is None and self.kind == "holonomic" and finite.any():
                # the corner rounded stays the O_i past it, where the face beyond comes into view
                # and it is no jump any more (else the wall's other end wins: a holonomic robot
                # goes back and forth below a wall's end), while the way round it is open
                near = np.where(finite, np.hypot(pts[:, 0] - self.chosen[0], pts[:, 1] - self.chosen[1]), np.inf)
                k = int(np.argmin(near))
                if near[k] < 0.1 and not self._blocked(ranges, ang, self._aim(ranges, ang, k, self.heading_side)):
                    same = heuristic(k, self.heading_side)
                    cands.append(same)
        if not cands:
            # the goal direction is blocked by an obstacle with no visible end: follow it
            return self._switch(pose, pts, finite, g_head)
        best = min(cands)
        if same is not None and same[0] < best[0] + self.epsilon:
            # hysteresis: two corners of one wall end can have nearly equal heuristics, and
            # flipping between them stalls the robot
            best = same
        h, k, side = best
        if h > self.h_best + self.epsilon:
            # the heuristic rises: switch once it has kept rising over a short stretch
            # (beam quantisation makes single readings jump by a few cm)
            if self.rise_from is None:
                self.rise_from = self.odometer
            elif self.odometer - self.rise_from > 0.5:
                return self._switch(pose, pts, finite, g_head)
        else:
            self.rise_from = None
        if h < self.h_best - 0.05:
            self.improved_at = self.odometer
        elif self.odometer - self.improved_at > 2.0:
            # two metres without lowering the heuristic: it "can no longer decrease" (§4.3.4)
            return self._switch(pose, pts, finite, g_head)
        self.h_best = min(self.h_best, h)
        o = pts[k]
        aim = self._aim(ranges, ang, k, side)
        if self.chosen is None or math.dist(self.chosen, o) > 0.3:
            self.event("discontinuity", x=round(float(o[0]), 4), y=round(float(o[1]), 4),
                       heuristic=round(h, 4))
        self.chosen = (float(o[0]), float(o[1]))
        self.heading_side = side
        if self.odometer > 0.3 and self._blocked(ranges, ang, aim):
            return self._switch(pose, pts, finite, g_head, motion=aim)
        return self.toward(aim, pose)

    def _aim(self, ranges: np.ndarray, ang: np.ndarray, k: int, side: int) -> float:
        """The heading that passes the range point of beam ``k`` at the clearance, on ``side``."""
        return float(ang[k] + side * math.asin(min(1.0, self.clear / max(ranges[k], 1e-6))))

    def _blocked(self, ranges: np.ndarray, ang: np.ndarray, heading: float) -> bool:
        """Is the nearest boundary point within R + 0.1 of the robot and does moving along
        ``heading`` close in on it (by more than 0.3 of the speed)?"""
        if not np.isfinite(ranges).any():
            return False
        k = int(np.argmin(ranges))
        if ranges[k] >= self.radius + 0.1:
            return False
        return math.cos(ang[k] - heading) > 0.3

    def _switch(self, pose, pts, finite, g_head, motion: float | None = None):
        p = (pose.x, pose.y)
        before = [side for q, odo, side in self.follow_starts if math.dist(p, q) < 0.5 and self.odometer - odo > 3.0]
        if before and (self.leave_to == "heuristic" or len(before) > 2):
            return arena.Done("gave_up", "TangentBug: boundary following began here before (a cycle)")
        self.follow_start = p
        self._anchor = None
        self.away = False
        self.arc = 0.0
        self.last = p
        self.d_followed = math.inf
        # follow in the direction we were turning: the obstacle on the side away from the gap
        c = pts[finite][np.argmin(np.linalg.norm(pts[finite] - p, axis=1))] if finite.any() else None
        if motion is None and getattr(self, "heading_side", None) is not None:
            # we were rounding the obstacle towards the jump on that side: keep going that way
            self.side = -self.heading_side
        elif c is not None:
            # blocked while moving along `motion` (or the goal direction): keep that direction
            m = g_head if motion is None else motion
            cross = math.cos(m) * (c[1] - p[1]) - math.sin(m) * (c[0] - p[0])
            self.side = 1 if cross > 0 else -1      # +1: obstacle on the left
        else:
            self.side = -1
        self.exhaustive = None
        if len(before) == 1:
            # a cycle (Fig. 4.39): the way round taken from here led back here: the other way
            self.side = -before[0]
            self.event("cycle", x=round(p[0], 4), y=round(p[1], 4))
        elif len(before) == 2:
            # both ways round led back here: go round the whole boundary, as Bug 1 does, and
            # leave where it comes closest to the goal (or prove the goal unreachable there)
            self.exhaustive = _round_from(p, self.goal_distance(pose))
            self.event("fallback", rule="bug1", x=round(p[0], 4), y=round(p[1], 4))
        self.follow_starts.append((p, self.odometer, self.side))
        self.mode = "boundary_following"
        self.rise_from = None
        near = self.sense.nearest(p)
        self.follower.side = self.side
        self.follower.start(None, near[1] if near is not None else (-math.cos(g_head), -math.sin(g_head)))
        self.event("mode", mode="boundary_following", x=round(p[0], 4), y=round(p[1], 4))
        return arena.Twist(0.0, 0.0)

    def _exhaustive(self, pose: Pose, ex: dict, d_goal: float, g_head: float) -> Any:
        """Bug 1's rule on the boundary (after two cycles): record the point closest to the
        goal while going round, then leave there, or report the goal unreachable."""
        p = (pose.x, pose.y)
        if ex["phase"] == "round":
            if d_goal < ex["best_d"]:
                ex["best"], ex["best_d"] = p, d_goal
            return None
        passed = ex["min"] <= ex["best_d"] + 0.3 and d_goal > ex["min"] + 0.005
        ex["min"] = min(ex["min"], d_goal)
        if d_goal > ex["best_d"] + 0.02 and not passed:
            return None
        if not self.sense.swept_clear(p, (math.cos(g_head), math.sin(g_head))):
            done = self._unreachable_or_closer(p, "TangentBug: round the whole boundary, the goal direction "
                                                  "at its point closest to the goal enters the obstacle")
            if done is None:     # round again, closer
                self.exhaustive = _round_from(p, d_goal)
            return done
        self.exhaustive = None
        self.mode = "motion_to_goal"
        self.h_best = math.inf
        self.leave_target = None
        self.event("leave_point", x=round(p[0], 4), y=round(p[1], 4))
        self.event("mode", mode="motion_to_goal", x=round(p[0], 4), y=round(p[1], 4))
        return self.toward(g_head, pose)

    def _unreachable_or_closer(self, p: tuple[float, float], reason: str) -> Any:
        """``Done("unreachable")`` for a loop followed at the closest distance; else follow
        closer and go round again, returning None. At the preferred distance the follower
        passes by any opening narrower than 2 ``follow_distance`` (a door the robot fits
        through), so a loop there proves nothing (§4.3.4 assumes the boundary itself)."""
        if self.follower.range_gap <= _CLOSE_GAP + 1e-9:
            return arena.Done("unreachable", reason)
        self.follower.range_gap = _CLOSE_GAP
        self.away = False
        self._anchor = (p, self.follower.turning)
        self.event("follow_closer", gap=_CLOSE_GAP, x=round(p[0], 4), y=round(p[1], 4))
        return None

    def _d_reach(self, pose: Pose, ranges: np.ndarray, ang: np.ndarray) -> tuple[float, tuple[float, float]]:
        """Least distance to the goal of a point the robot can reach in straight line
        within the range R (the book's d_reach over the visible region Λ), and that point."""
        length = np.maximum(np.where(np.isfinite(ranges), ranges, self.R) - self.clear, 0.0)
        gx, gy = self.goal[0] - pose.x, self.goal[1] - pose.y
        ux, uy = np.cos(ang), np.sin(ang)
        t = np.clip(gx * ux + gy * uy, 0.0, length)
        d = np.hypot(gx - t * ux, gy - t * uy)
        k = int(np.argmin(d))
        return float(d[k]), (pose.x + float(t[k] * ux[k]), pose.y + float(t[k] * uy[k]))

    def _boundary(self, pose, ranges, ang, pts, finite, d_goal, g_head, free):
        p = (pose.x, pose.y)
        self.arc += math.dist(p, self.last)
        self.last = p
        if finite.any():
            run = followed_run(ranges, self.delta, self.wrap)
            self.d_followed = min(self.d_followed,
                                  float(np.min(np.hypot(pts[run, 0] - self.goal[0], pts[run, 1] - self.goal[1]))))
        d_reach, reach_point = self._d_reach(pose, ranges, ang)
        ex = self.exhaustive
        if ex is not None:
            done = self._exhaustive(pose, ex, d_goal, g_head)
            if done is not None:
                return done
        # follow for a little way before judging, so the two modes cannot chatter
        elif self.arc > 0.3 and d_reach < self.d_followed - self.epsilon:
            self.mode = "motion_to_goal"
            self.h_best = math.inf
            # head for the point that achieves d_reach first: it is closer to the goal than
            # anything on the followed boundary, so progress is kept (Choset's leave rule)
            self.leave_target = reach_point if self.leave_to == "reach" else None
            self.event("leave_point", x=round(p[0], 4), y=round(p[1], 4))
            self.event("mode", mode="motion_to_goal", x=round(p[0], 4), y=round(p[1], 4))
            return self.toward(g_head, pose)
        direction = self.follower.update(p, heading=pose.theta, t=self.now)
        if self.follower.stalls > self.max_stalls:
            return arena.Done("gave_up", f"TangentBug: stuck {self.follower.stalls} times near "
                                         f"({p[0]:.2f}, {p[1]:.2f})")
        if self._anchor is None and self.arc >= 0.5:
            # the loop closes where the robot passes again on the followed curve: anchor it
            # once the robot has settled on the curve (not where it left motion to goal)
            self._anchor = (p, self.follower.turning)
        d_start = math.dist(p, self._anchor[0]) if self._anchor is not None else 0.0
        if d_start > 1.0:
            self.away = True
        elif self.away and d_start < 0.4 and abs(self.follower.turning - self._anchor[1]) > 1.5 * math.pi:
            # a closed loop (the boundary tangent turned a full turn): §4.3.4's full cycle
            if ex is None:
                done = self._unreachable_or_closer(p, "TangentBug: a full cycle round the obstacle")
                if done is not None:
                    return done
            elif ex["phase"] == "round":
                ex["phase"] = "to_best"
                self.away = False
                self._anchor = (p, self.follower.turning)
        heading = math.atan2(direction[1], direction[0])
        if self.follower.recovering:
            return self.toward(heading, pose, speed=0.5 * self.speed, reverse=True)
        return self.toward(heading, pose)
