"""Shared pieces of the navigation controllers: the goal, the give-up bound and steering.

Every navigation controller knows its own pose from a ``pose`` sensor and its goal from
the scenario (McGough §4.2's assumptions: the robot knows its pose and the direction of,
and distance to, the goal). :func:`steer_twist` turns a desired world-frame direction of
motion into an :class:`arena.Twist` for any drive: a holonomic (Mecanum) robot moves
along it directly, a differential robot turns towards it and slows while turning, and a
car-like (Ackermann) robot keeps a minimum speed so that it can steer at all.

>>> import math
>>> t = steer_twist(math.pi / 2, 0.3, 0.0, "holonomic")
>>> round(t.v, 6), round(t.vy, 6)
(0.0, 0.3)
>>> steer_twist(0.0, 0.3, 0.0, "differential").v
0.3
"""

from __future__ import annotations

import math
from typing import Any

import arena
from arena.drives import DRIVES
from arena.geometry import Pose, wrap_angle

__all__ = ["NavController", "steer_twist", "drive_kind"]


def drive_kind(drive: dict[str, Any]) -> str:
    """``"holonomic"``, ``"car"`` or ``"differential"``: the motion the drive class declares
    (:attr:`arena.drives.Drive.motion`) for a drive's validated parameters."""
    return DRIVES.get(drive["type"]).motion


def steer_twist(heading: float, speed: float, theta: float, kind: str, k_heading: float = 3.0,
                max_omega: float = 2.5, min_car_speed: float = 0.35, touching: bool = False) -> arena.Twist:
    """A Twist that moves along world ``heading`` [rad] at up to ``speed`` [m/s].

    ``theta`` is the robot's heading. The yaw rate is the P law ω = k·e of §10.1 on the
    heading error e, clipped to ``max_omega``. A differential robot's forward speed is
    scaled by max(0, cos e) (it turns in place when the target is behind); a holonomic
    robot moves along ``heading`` at once and turns towards it meanwhile; a car-like
    robot keeps ``min_car_speed`` × speed so it can steer. ``touching``: the robot is in
    contact with a wall; a differential robot that must turn far then backs off a little
    while it turns, so that friction at the contact cannot pin it.
    """
    err = wrap_angle(heading - theta)
    omega = max(-max_omega, min(max_omega, k_heading * err))
    if kind == "holonomic":
        return arena.Twist(speed * math.cos(err), omega, speed * math.sin(err))
    if kind == "car":
        return arena.Twist(speed * max(min_car_speed, math.cos(err)), omega)
    if touching and abs(err) > 1.0:
        return arena.Twist(-0.15 * speed, omega)
    return arena.Twist(speed * max(0.0, math.cos(err)) ** 2, omega)


class NavController(arena.Controller):
    """Base of the goal-seeking controllers: pose sensor, goal, time bound, drive kind.

    Params (every subclass accepts them): ``speed`` [m/s] cruise speed; ``max_time`` [s]
    of controller time after which it gives up with ``Done("gave_up")``; ``goal``
    ``[x, y]`` overriding the scenario's goal; ``pose_sensor``: the name of the pose
    sensor (default: the first of type ``pose``).
    """

    rate = 50
    needs_goal = True

    def __init__(self, *, speed: float = 0.3, max_time: float = 600.0, goal: Any = None,
                 pose_sensor: str | None = None) -> None:
        if speed <= 0 or max_time <= 0:
            raise arena.ControllerError(f"{type(self).__name__}: speed and max_time must be > 0")
        self.speed = float(speed)
        self.max_time = float(max_time)
        self.goal_param = (float(goal[0]), float(goal[1])) if goal is not None else None
        self.pose_sensor = pose_sensor

    def reset(self, robot: arena.RobotInfo) -> None:
        self.robot = robot
        self.pose_name = robot.sensor_of_type("pose", name=self.pose_sensor)
        self.goal = self.goal_param or robot.goal
        if self.goal is None and self.needs_goal:
            raise arena.ControllerError(f"{type(self).__name__}: robot {robot.name!r} has no goal")
        self.kind = drive_kind(robot.drive)
        self.radius = robot.radius
        self.t0: float | None = None

    def step(self, obs: arena.Observation) -> Any:
        if self.t0 is None:
            self.t0 = obs.t
        if obs.t - self.t0 > self.max_time:
            return arena.Done("gave_up", f"{type(self).__name__}: no arrival within max_time "
                                         f"{self.max_time:g} s")
        return self.navigate(obs, Pose(*obs[self.pose_name]))

    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        """One control step with the robot's pose; return a command or Done."""
        raise NotImplementedError

    # helpers -------------------------------------------------------------------------------
    def goal_distance(self, pose: Pose) -> float:
        return math.hypot(self.goal[0] - pose.x, self.goal[1] - pose.y)

    def goal_heading(self, pose: Pose) -> float:
        return math.atan2(self.goal[1] - pose.y, self.goal[0] - pose.x)

    def toward(self, heading: float, pose: Pose, speed: float | None = None,
               touching: bool = False) -> arena.Twist:
        return steer_twist(heading, self.speed if speed is None else speed, pose.theta, self.kind,
                           touching=touching)

    def toward_point(self, point: tuple[float, float], pose: Pose, slow_down: bool = True) -> arena.Twist:
        """Head for ``point``, slowing within a metre of it when ``slow_down``."""
        dx, dy = point[0] - pose.x, point[1] - pose.y
        dist = math.hypot(dx, dy)
        speed = self.speed * (min(1.0, max(0.3, dist)) if slow_down else 1.0)
        return self.toward(math.atan2(dy, dx), pose, speed)
