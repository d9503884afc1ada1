"""Basic motions: constant twists, the book's figure-8 by inverse kinematics, and the
§4.1.2 basic motion algorithm.

McGough §3.12.2 (IK, eq. 3.5) and §22.4 (the figure-8 demo): the path
x(t) = A sin(t/T), y(t) = B sin(2t/T) is turned into wheel speeds with
φ1 = v/r (κL + 1), φ2 = v/r (−κL + 1) by :class:`controllers.path_ik.PathIK`. Sensing:
none (open loop), or the pose with a feedback ``gain``.

:class:`BasicMotion` is §4.1.2's "dark room" algorithm: head for the goal; when an
obstacle is in front, turn right until the way is clear, move forward, N times; then set
the heading towards the goal again. Sensing: a bump ring and the robot's pose.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import arena
from arena.errors import ControllerError
from arena.geometry import Pose, wrap_angle

from ._nav import NavController
from .path_ik import PathIK, curvature

__all__ = ["Constant", "Figure8", "BasicMotion"]


class Constant(arena.Controller):
    """Drive a constant twist. Params: ``v`` [m/s], ``omega`` [rad/s], ``vy`` [m/s]."""

    def __init__(self, v: float = 0.0, omega: float = 0.0, vy: float = 0.0) -> None:
        self.command = arena.Twist(v, omega, vy)

    def step(self, obs: arena.Observation) -> arena.Twist:
        return self.command

    @classmethod
    def step_many(cls, controllers: Sequence["Constant"], observations: arena.Observations) -> list[arena.Twist]:
        """The batched :meth:`step`: each controller's constant command."""
        return [c.command for c in controllers]


def figure8_twist(t: float, a: float, b: float, period: float) -> tuple[float, float]:
    """(v, ω) along x = a sin(2πt/P), y = b sin(4πt/P) at time t (closed-form derivatives).

    >>> v, omega = figure8_twist(0.0, 2.0, 1.0, 2 * math.pi)   # at the centre: straight through
    >>> round(v, 12), omega                                     # v = sqrt(a² + (2b)²)
    (2.828427124746, 0.0)
    """
    p, d1, d2 = figure8_derivatives(t, a, b, period)
    v, kappa = curvature(d1, d2)
    return v, kappa * v


def figure8_derivatives(t: float, a: float, b: float, period: float):
    """p, p', p'' of the 8 x = a sin(ωt), y = b sin(2ωt), ω = 2π/P, in closed form."""
    w = 2.0 * math.pi / period
    xd, xdd = a * w * math.cos(w * t), -a * w * w * math.sin(w * t)
    yd, ydd = 2 * b * w * math.cos(2 * w * t), -4 * b * w * w * math.sin(2 * w * t)
    return (a * math.sin(w * t), b * math.sin(2 * w * t)), (xd, yd), (xdd, ydd)


class Figure8(PathIK):
    """The §22.4 figure-8, driven by IK (:class:`controllers.path_ik.PathIK`), ``loops`` times.

    The 8 is x = a sin(2πt/P), y = b sin(4πt/P) about ``center``, turned by ``rotation_deg``;
    it crosses its centre at t = 0 heading atan2(2b, a) + rotation, which is where and how
    the robot should start. Params: ``a``, ``b`` [m] half-width and half-height of the 8,
    ``period`` [s] per loop, ``loops``, ``center`` ``[x, y]`` (default: the robot's start),
    ``rotation_deg`` (0), ``gain`` (0: open loop; > 0 corrects from a ``pose`` sensor) and
    ``pose_sensor``. On a differential drive it commands :class:`arena.Wheels` from
    eq. (3.5), on a Mecanum drive the wheel speeds of eq. (5.6), on other drives the Twist.
    """

    rate = 50

    def __init__(self, a: float = 2.0, b: float = 1.0, period: float = 20.0, loops: float = 1.0,
                 center: Any = "start", rotation_deg: float = 0.0, gain: float = 0.0,
                 pose_sensor: str | None = None) -> None:
        if not (a > 0 and b > 0 and period > 0 and loops > 0):
            raise ControllerError("Figure8 needs a, b, period and loops > 0")
        self.a, self.b, self.period_s, self.loops = float(a), float(b), float(period), float(loops)
        super().__init__(t_end=self.loops * self.period_s, origin=center, rotation_deg=rotation_deg, gain=gain,
                         pose_sensor=pose_sensor)

    def closed_form(self):
        a, b, period = self.a, self.b, self.period_s
        return lambda t: figure8_derivatives(t, a, b, period)

    @property
    def start_heading(self) -> float:
        """The heading [rad] the robot should start with: along the 8 at its centre."""
        return math.atan2(2 * self.b, self.a) + self.rotation


class BasicMotion(NavController):
    """McGough §4.1.2, the basic motion algorithm. Senses: bump ring, own pose, goal.

    ::

        set heading towards goal
        while not arrived: move forward while nothing is in front;
            N times: turn right while an obstacle is in front, then move forward
            set heading towards goal

    "Obstacle in front" is a pressed bump switch within ±60° of the heading (with touch
    only, "turn right until clear" means: turn ``turn_deg``, try to move, and turn again
    if the bumper is pressed at once). Params: ``speed`` [m/s] (0.3), ``turn_deg`` (30)
    the right turn per try, ``forward`` [m] (0.5) each forward move, ``count`` N (3),
    ``max_time`` [s] (600, then ``Done("gave_up")``), ``bump_sensor``, ``pose_sensor``,
    ``goal``.
    """

    rate = 50

    def __init__(self, *, turn_deg: float = 30.0, forward: float = 0.5, count: int = 3,
                 bump_sensor: str | None = None, **params) -> None:
        super().__init__(**params)
        if turn_deg <= 0 or forward <= 0 or count < 1:
            raise ControllerError("BasicMotion needs turn_deg > 0, forward > 0 and count >= 1")
        self.turn = math.radians(turn_deg)
        self.forward, self.count = float(forward), int(count)
        self.bump_sensor = bump_sensor

    def reset(self, robot: arena.RobotInfo) -> None:
        super().reset(robot)
        self.bump_name = robot.sensor_of_type("bump_ring", name=self.bump_sensor)
        self.state = "to_goal"
        self.n = 0
        self.target_heading = 0.0
        self.mark = (robot.start.x, robot.start.y)

    @staticmethod
    def _blocked(bump) -> bool:
        """A pressed switch within ±60° of the front (switch angles are body-frame)."""
        if bump is None:
            return False
        return any(p and abs(wrap_angle(a)) <= math.radians(60) for a, p in zip(bump.angles, bump.pressed))

    def navigate(self, obs: arena.Observation, pose: Pose):
        blocked = self._blocked(obs[self.bump_name])
        if self.state == "to_goal":
            if not blocked:
                return self.toward(self.goal_heading(pose), pose)
            self.event("hit_point", x=round(pose.x, 4), y=round(pose.y, 4))
            self.state, self.n = "turn", 0
            self.target_heading = pose.theta - self.turn
        if self.state == "forward":
            if blocked:
                self.state = "turn"
                self.target_heading = pose.theta - self.turn
            elif math.hypot(pose.x - self.mark[0], pose.y - self.mark[1]) >= self.forward:
                self.n += 1
                if self.n >= self.count:
                    self.state = "to_goal"
                    self.event("mode", mode="motion_to_goal", x=round(pose.x, 4), y=round(pose.y, 4))
                    return self.toward(self.goal_heading(pose), pose)
                self.mark = (pose.x, pose.y)
            else:
                return self.toward(self.target_heading, pose)
        if self.state == "turn":
            if abs(wrap_angle(self.target_heading - pose.theta)) > math.radians(4):
                return self.toward(self.target_heading, pose, speed=0.0 if self.kind != "car" else self.speed)
            self.state = "forward"
            self.mark = (pose.x, pose.y)
        return self.toward(self.target_heading, pose)
