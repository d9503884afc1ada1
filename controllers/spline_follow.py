"""Cubic-spline guidance (McGough §4.7): a spline through waypoints, tracked by IK.

Between consecutive waypoints p_k, p_{k+1} the path is the book's cubic Hermite piece
(§4.7.1, z = (t − t0)/(t1 − t0)):

    x(z) = (1 − z) x0 + z x1 + z (1 − z) [a (1 − z) + b z],  a = ẋ0 Δt − Δx,  b = −ẋ1 Δt + Δx

(and y alike), with the derivative at each inner waypoint along the chord of its two
neighbours (Catmull-Rom), at the first waypoint along the robot's start heading and at
the last along the last chord. The curve is sampled into a fine list of points that the
speed and heading controller follows (§4.7: "a finer grid of points ... handed to the
speed and heading controller"): a look-ahead point on the curve sets the heading, the
curvature κ of the curve there feeds forward ω = v κ, and on a differential drive the
command is the wheel speeds of the IK (eq. 3.5) φ1,2 = v/r (1 ± κ L).

Sensing: the robot's own pose; no obstacle sensing (the path must be free).

Events: ``path`` with ``points`` (the sampled spline).

The end is the last waypoint: within ``tolerance`` of it the controller finishes with
``Done("done")``. Towards it the look-ahead point stops at the end of the curve and the
speed falls with the distance left (to a quarter of ``speed`` in the last metre), so the
robot arrives there rather than short of it; with the scenario's goal as the last point
the run records ``reached_goal`` once the robot is within the scenario's ``goal_tolerance``.

Params: ``waypoints`` ``[[x, y], ...]`` (default: start, then the goal; the goal, if the
robot has one, is appended when the list does not end there), ``speed`` [m/s] (0.3),
``lookahead`` [m] (0.3), ``spacing`` [m] between samples (0.05), ``tolerance`` [m] (0.05)
at the last point, ``max_time`` [s] (600, then ``Done("gave_up")``), ``goal``,
``pose_sensor``.

>>> x, y = hermite((1, -1), (3, 4), (1, -3), (0, 2), 0.5)   # the §4.7.1 worked example
>>> round(x, 6), round(y, 6)          # x = -3t^3 + 4t^2 + t + 1, y = -11t^3 + 19t^2 - 3t - 1
(2.125, 0.875)
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

import arena
from arena.config.schema import ListOf, Nullable, Number, Vec
from arena.geometry import Pose, wrap_angle
from arena.kinematics import diff_ik

from ._nav import NavController

__all__ = ["SplineFollow", "hermite", "spline_points"]


def hermite(p0: Sequence[float], p1: Sequence[float], d0: Sequence[float], d1: Sequence[float],
            z: Any) -> tuple[Any, Any]:
    """The §4.7.1 cubic piece from p0 to p1 with end derivatives d0, d1 (Δt = 1) at z."""
    out = []
    for i in range(2):
        dx = p1[i] - p0[i]
        a = d0[i] - dx
        b = -d1[i] + dx
        out.append((1 - z) * p0[i] + z * p1[i] + z * (1 - z) * (a * (1 - z) + b * z))
    return out[0], out[1]


def spline_points(waypoints: Sequence[Sequence[float]], start_heading: float | None = None,
                  spacing: float = 0.05) -> np.ndarray:
    """(N, 2) samples, about ``spacing`` apart, of the spline through ``waypoints``."""
    pts = np.asarray(waypoints, dtype=float)
    n = len(pts)
    if n < 2:
        return pts.copy()
    derivs = np.zeros_like(pts)
    for k in range(n):
        if 0 < k < n - 1:
            derivs[k] = 0.5 * (pts[k + 1] - pts[k - 1])
        elif k == 0:
            chord = np.linalg.norm(pts[1] - pts[0])
            derivs[0] = (chord * np.array([math.cos(start_heading), math.sin(start_heading)])
                         if start_heading is not None else pts[1] - pts[0])
        else:
            derivs[k] = pts[k] - pts[k - 1]
    out = [pts[:1]]
    for k in range(n - 1):
        m = max(2, int(math.ceil(np.linalg.norm(pts[k + 1] - pts[k]) * 1.5 / spacing)))
        z = np.linspace(0.0, 1.0, m + 1)[1:]
        x, y = hermite(pts[k], pts[k + 1], derivs[k], derivs[k + 1], z)
        out.append(np.c_[x, y])
    return np.vstack(out)


def _curvature(points: np.ndarray, i: int) -> float:
    """Signed curvature of the sampled curve at sample i (three-point circle)."""
    if i <= 0 or i >= len(points) - 1:
        return 0.0
    a, b, c = points[i - 1], points[i], points[i + 1]
    cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
    denom = np.linalg.norm(b - a) * np.linalg.norm(c - b) * np.linalg.norm(c - a)
    return 0.0 if denom < 1e-12 else 2.0 * cross / denom


class SplineFollow(NavController):
    """Cubic-spline guidance (McGough §4.7): track a spline through waypoints by IK.

    Senses: own pose (no obstacles). Params: ``waypoints``, ``speed``, ``lookahead``,
    ``spacing``, ``max_time``, ``pose_sensor``, ``goal``.
    """

    rate = 50
    # a spline through more points than this is a long computation at reset, not a path
    param_specs = {"waypoints": Nullable(ListOf(Vec(2, Number(ge="-10 km", le="10 km")), min_len=1, max_len=1_000)),
                   "spacing": Number(ge="1 mm", le="100 m")}
    needs_goal = False

    def __init__(self, *, waypoints: Sequence[Sequence[float]] | None = None, lookahead: float = 0.3,
                 spacing: float = 0.05, tolerance: float = 0.05, **params: Any) -> None:
        super().__init__(**params)
        self.waypoints = [tuple(map(float, w)) for w in waypoints] if waypoints else None
        if self.waypoints is not None and not all(map(math.isfinite, sum(self.waypoints, ()))):
            raise arena.ControllerError(f"SplineFollow: waypoints must be finite, got {waypoints!r}")
        self.lookahead, self.spacing = float(lookahead), float(spacing)
        if not (self.lookahead > 0 and self.spacing > 0 and tolerance > 0):
            raise arena.ControllerError("SplineFollow: lookahead, spacing and tolerance must be > 0")
        self.tolerance = float(tolerance)

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        start = (robot.start.x, robot.start.y)
        wps = list(self.waypoints or [])
        if self.goal is None and not wps:
            raise arena.ControllerError(f"SplineFollow: robot {robot.name!r} has no waypoints and no goal")
        if not wps or math.dist(wps[0], start) > 1e-9:
            wps.insert(0, start)
        if self.goal is not None and math.dist(wps[-1], self.goal) > 1e-9:
            wps.append(tuple(self.goal))
        self.points = spline_points(wps, robot.start.theta, self.spacing)
        self.index = 0
        self._announced = False

    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        if not self._announced:
            self._announced = True
            pts = self.points[:: max(1, len(self.points) // 200)].tolist() + [self.points[-1].tolist()]
            self.event("path", points=[[round(x, 3), round(y, 3)] for x, y in pts])
        n = len(self.points)
        p = np.array([pose.x, pose.y])
        # advance along the curve (never back): nearest sample ahead, then the look-ahead one
        window = self.points[self.index:min(n, self.index + 200)]
        self.index += int(np.argmin(np.linalg.norm(window - p, axis=1)))
        target = self.index
        while target < n - 1 and np.linalg.norm(self.points[target] - p) < self.lookahead:
            target += 1
        tx, ty = self.points[target]
        dist_end = math.hypot(self.points[-1][0] - pose.x, self.points[-1][1] - pose.y)
        if dist_end <= self.tolerance:
            ex, ey = self.points[-1]
            return arena.Done("done", f"at the last point ({ex:g}, {ey:g}), {dist_end:.3f} m away")
        v = self.speed * min(1.0, max(0.25, dist_end))
        err = wrap_angle(math.atan2(ty - pose.y, tx - pose.x) - pose.theta)
        if self.kind == "holonomic":
            return arena.Twist(v * math.cos(err), 3.0 * err, v * math.sin(err))
        v *= max(0.35 if self.kind == "car" else 0.0, math.cos(err))
        omega = v * _curvature(self.points, self.index) + 3.0 * err
        if self.robot.drive.get("type") == "differential":
            right, left = diff_ik(self.robot.drive["wheel_radius"], self.robot.drive["axle_half_length"], v, omega)
            return arena.Wheels(right=right, left=left)
        return arena.Twist(v, omega)
