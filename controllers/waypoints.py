"""Follow a list of points by heading P or PID control with speed ramps (McGough §10.1).

This is the book's point-to-point controller (§10.1.4, "a simple modification can take a
sequence of points ..."; §10.1.6 with PID; exercise 10.2 #1 and #4): head for point n
with the heading error

    e = atan2(y_n − y, x_n − x) − θ   (wrapped to (−π, π], §10.1.6's signed angle)

as the input of a P or PID law for the yaw rate, ω = U(e); when the robot is within
``reach`` (the book's δ) of point n, target point n + 1. The last point is the end: the
controller returns ``Done("done")`` once the robot is within ``tolerance`` of it.

Speed ramps (§10.1.8): from rest the forward speed rises at no more than ``accel``; towards
the last point it falls so that the robot could stop at ``decel`` over the distance left
along the remaining points, v ≤ sqrt(2 · decel · s), so it slows only at the end, not at
every point. Turning is drive-agnostic through :func:`controllers._nav.steer_twist`: a
differential robot (and DDD) slows while its heading error is large and turns in place
when the point is behind, a holonomic (Mecanum) robot moves towards the point at once
while it turns, a car-like (Ackermann) robot keeps some speed so that it can steer. A
four-wheel steer robot, whose drive stops to re-align its axles whenever a Twist asks for
other angles (§13.6), crabs: it keeps its heading and sets every axle along the way to
the point, so it re-aligns only at the points.

Sensing: the robot's own pose (a ``pose`` sensor) only; no obstacle sensing.

Events: ``waypoint`` (``index``, ``x``, ``y``) when a point is passed; ``path``
(``points``) once at the start, for plots.

Params: ``points`` ``[[x, y], ...]`` (the robot's ``goal`` is appended when the list does
not end there; a first point within ``reach`` of the start is where the robot already is),
``speed`` [m/s] (0.3) cruise speed, ``kp`` (2.0), ``ki`` (0), ``kd`` (0) the PID gains on
the heading error (P control by default), ``accel`` [m/s²] (0.5) ramp up, ``decel``
[m/s²] (= accel) ramp down, ``reach`` [m] (0.15) switching distance δ, ``tolerance`` [m]
(0.05) at the last point, ``max_omega`` [rad/s] (2.5), ``max_time`` [s] (600, then
``Done("gave_up")``), ``pose_sensor``, ``goal``.

>>> pid = HeadingPID(kp=2.0)
>>> pid(0.5, dt=0.05)                 # P control: ω = Kp e
1.0
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import arena
from arena.errors import ControllerError
from arena.geometry import Pose, wrap_angle

from ._nav import NavController, steer_twist

__all__ = ["Waypoints", "HeadingPID"]


class HeadingPID:
    """The discrete PID law of McGough §10.1.5 (eq. 10.3) on a heading error [rad].

    U_n = k_P e_n + k_I Σ Δt (e_i + e_{i−1}) / 2 + k_D (e_n − e_{n−1}) / Δt: the integral
    by the trapezoidal rule, the derivative by the backward difference, exactly the sum that
    the book's recursion U_n = U_{n−1} + K_P (e_n − e_{n−1}) + K_I (e_n + e_{n−1}) +
    K_D (e_n − 2e_{n−1} + e_{n−2}) accumulates. The first sample after :meth:`reset` has no
    history: U_0 = k_P e_0. Error differences are wrapped, so crossing ±π is no jump. The
    integral term is bounded by ``limit`` (anti-windup: the output is clipped there anyway).

    >>> pid = HeadingPID(kp=1.0, ki=0.5, kd=0.1)
    >>> [round(pid(e, 0.1), 6) for e in (0.2, 0.1, 0.0)]
    [0.2, 0.0075, -0.09]
    """

    def __init__(self, kp: float = 2.0, ki: float = 0.0, kd: float = 0.0, limit: float = math.inf) -> None:
        self.kp, self.ki, self.kd, self.limit = float(kp), float(ki), float(kd), float(limit)
        self.reset()

    def reset(self) -> None:
        """Forget the history (a new set point: the next sample is U_0)."""
        self.integral = 0.0
        self.last: float | None = None

    def __call__(self, error: float, dt: float) -> float:
        out = self.kp * error
        if self.last is not None and dt > 0:
            step = wrap_angle(error - self.last)
            self.integral += dt * (self.last + 0.5 * step)      # Δt (e_n + e_{n-1}) / 2
            if self.ki:
                bound = self.limit / abs(self.ki)
                self.integral = max(-bound, min(bound, self.integral))
            out += self.ki * self.integral + self.kd * step / dt
        self.last = error
        return out


class Waypoints(NavController):
    """Follow points by heading P/PID control with speed ramps (McGough §10.1).

    Senses: own pose (no obstacles). Params: ``points``, ``speed``, ``kp``, ``ki``, ``kd``,
    ``accel``, ``decel``, ``reach``, ``tolerance``, ``max_omega``, ``max_time``,
    ``pose_sensor``, ``goal`` (see the module docstring).
    """

    rate = 20
    needs_goal = False

    def __init__(self, *, points: Sequence[Sequence[float]] | None = None, kp: float = 2.0, ki: float = 0.0,
                 kd: float = 0.0, accel: float = 0.5, decel: float | None = None, reach: float = 0.15,
                 tolerance: float = 0.05, max_omega: float = 2.5, **params: Any) -> None:
        super().__init__(**params)
        name = type(self).__name__
        try:
            self.points_param = [(float(p[0]), float(p[1])) for p in points] if points is not None else None
        except (TypeError, ValueError, IndexError):
            raise ControllerError(f"{name}: points must be a list of [x, y], got {points!r}") from None
        if self.points_param is not None and not all(map(math.isfinite, sum(self.points_param, ()))):
            raise ControllerError(f"{name}: points must be finite, got {points!r}")
        decel = accel if decel is None else decel
        for key, value in (("accel", accel), ("decel", decel), ("reach", reach), ("tolerance", tolerance),
                           ("max_omega", max_omega)):
            if not value > 0:
                raise ControllerError(f"{name}: {key} must be > 0, got {value!r}")
        if kp < 0 or ki < 0 or kd < 0:
            raise ControllerError(f"{name}: kp, ki and kd must be >= 0")
        self.accel, self.decel = float(accel), float(decel)
        self.reach, self.tolerance, self.max_omega = float(reach), float(tolerance), float(max_omega)
        self.pid = HeadingPID(kp, ki, kd, limit=self.max_omega)

    def route(self, robot: arena.RobotInfo) -> list[tuple[float, float]]:
        """The points to visit: the ``points`` param, then the goal if it is not the last."""
        pts = list(self.points_param or [])
        if self.goal is not None and (not pts or math.dist(pts[-1], self.goal) > 1e-9):
            pts.append((float(self.goal[0]), float(self.goal[1])))
        return pts

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        pts = self.route(robot)
        if not pts:
            raise ControllerError(f"{type(self).__name__}: robot {robot.name!r} has no points and no goal")
        start = (robot.start.x, robot.start.y)
        while len(pts) > 1 and math.dist(pts[0], start) < self.reach:
            pts.pop(0)                                  # "ramp up at the first point": we are on it
        self.points = pts
        # remaining[i]: path length from point i to the last point
        self.remaining = [0.0] * len(pts)
        for i in range(len(pts) - 2, -1, -1):
            self.remaining[i] = self.remaining[i + 1] + math.dist(pts[i], pts[i + 1])
        self.index = 0
        self.v = 0.0
        self.last_t: float | None = None
        self.period = robot.period or 1.0 / self.rate
        self.pid.reset()
        self._announced = False
        # A four-wheel steer robot drives a Twist as stop, align, go: a yaw rate that changes
        # every step would keep it aligning. It crabs instead (ω = 0, every axle along the
        # way), which needs a new alignment only where the direction changes: at the points.
        self.crab = robot.drive.get("type") == "fws"

    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        dt = self.period if self.last_t is None else obs.t - self.last_t
        self.last_t = obs.t
        if not self._announced:
            self._announced = True
            self.event("path", points=[[round(x, 4), round(y, 4)] for x, y in
                                       [(self.robot.start.x, self.robot.start.y), *self.points]])
        last = len(self.points) - 1
        while self.index < last and math.dist(self.points[self.index], pose[:2]) < self.reach:
            x, y = self.points[self.index]
            self.event("waypoint", index=self.index, x=round(x, 4), y=round(y, 4))
            self.index += 1
            self.pid.reset()                             # a new set point
        tx, ty = self.points[self.index]
        dist = math.hypot(tx - pose.x, ty - pose.y)
        if self.index == last and dist <= self.tolerance:
            return arena.Done("done", f"at the last point ({tx:g}, {ty:g}), {dist:.3f} m away")
        heading = math.atan2(ty - pose.y, tx - pose.x)
        omega = self.pid(wrap_angle(heading - pose.theta), dt)
        left = dist + self.remaining[self.index]
        target = min(self.speed, math.sqrt(2.0 * self.decel * left))       # ramp down (§10.1.8)
        speed = min(target, self.v + self.accel * dt)                      # ramp up
        if self.crab:     # hold the body's heading, move straight along the way to the point
            twist = steer_twist(heading, speed, pose.theta, "holonomic", omega=0.0)
        else:
            twist = steer_twist(heading, speed, pose.theta, self.kind, max_omega=self.max_omega, omega=omega)
        self.v = math.hypot(twist.v, twist.vy)
        return twist
