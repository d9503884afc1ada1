"""Shared pieces of the navigation controllers: the goal, the give-up bound and steering.

Every navigation controller knows its own pose from a ``pose`` sensor and its goal from
the scenario (McGough §4.2's assumptions: the robot knows its pose and the direction of,
and distance to, the goal). :func:`steer_twist` turns a desired world-frame direction of
motion into an :class:`arena.Twist` for any drive: a holonomic (Mecanum) robot moves
along it directly, a differential robot turns towards it and slows while turning, and a
car-like (Ackermann) robot keeps a minimum speed so that it can steer at all.

Touch is a guard for every drive: given the normals of the points the body touches
(:class:`controllers._boundary.BoundarySense`), :func:`steer_twist` never moves the body
into one of them. Pressed into a wall, a bumper with friction rolls the robot into it and
pins it there; a robot that only ever moves along or away from what it touches slides
whatever its friction. A differential robot facing a wall therefore turns in place (and
backs off a little while it turns far) before it drives on.

>>> import math
>>> t = steer_twist(math.pi / 2, 0.3, 0.0, "holonomic")
>>> round(t.v, 6), round(t.vy, 6)
(0.0, 0.3)
>>> steer_twist(0.0, 0.3, 0.0, "differential").v
0.3
>>> import numpy as np                       # a wall straight ahead: turn, do not push
>>> t = steer_twist(0.0, 0.3, 0.0, "differential", contacts=np.array([[-1.0, 0.0]]))
>>> t.v <= 0.0 < abs(t.omega)
True
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import arena
from arena.drives import DRIVES
from arena.config.schema import Number
from arena.geometry import Pose, wrap_angle

from ._boundary import BoundarySense, guard_direction

__all__ = ["NavController", "steer_twist", "drive_kind"]

#: Heading components into a touched point below this count as none (numerical noise).
_INTO = 0.004
#: A touched point this nearly straight behind (h · n above it) stops a back-off.
_BEHIND = 0.95


def drive_kind(drive: dict[str, Any]) -> str:
    """``"holonomic"``, ``"car"`` or ``"differential"``: the motion the drive class declares
    (:attr:`arena.drives.Drive.motion`) for a drive's validated parameters."""
    return DRIVES.get(drive["type"]).motion


def steer_twist(heading: float, speed: float, theta: float, kind: str, k_heading: float = 3.0,
                max_omega: float = 2.5, min_car_speed: float = 0.35, touching: bool = False,
                contacts: np.ndarray | None = None, reverse: bool = False,
                omega: float | None = None) -> arena.Twist:
    """A Twist that moves along world ``heading`` [rad] at up to ``speed`` [m/s].

    ``theta`` is the robot's heading. The yaw rate is the P law ω = k·e of §10.1 on the
    heading error e, clipped to ``max_omega``. A differential robot's forward speed is
    scaled by max(0, cos e)² (it turns in place when the target is behind); a holonomic
    robot moves along ``heading`` at once and turns towards it meanwhile; a car-like
    robot keeps ``min_car_speed`` × speed so it can steer.

    ``contacts`` (K, 2): unit normals (towards the robot) of the points the body touches.
    The heading is first turned off every contact (:func:`guard_direction`), then the
    speed is limited so the body does not move into any of them. ``touching`` (without
    normals) only lets a differential robot back off while it turns far. ``reverse``: a
    differential or car-like robot may drive backwards to a heading behind it. ``omega``:
    a yaw rate from the caller's own law on the same error (a PID) instead of k·e, clipped
    alike.
    """
    has_contacts = contacts is not None and len(contacts) > 0
    if has_contacts:
        dx, dy = guard_direction((math.cos(heading), math.sin(heading)), contacts)
        if dx or dy:
            heading = math.atan2(dy, dx)
    err = wrap_angle(heading - theta)
    backwards = reverse and kind != "holonomic" and abs(err) > math.pi / 2 + 0.2
    if backwards:
        err = wrap_angle(err + math.pi)
    omega = max(-max_omega, min(max_omega, k_heading * err if omega is None else omega))
    if kind == "holonomic":
        vx, vy = speed * math.cos(err), speed * math.sin(err)
        if has_contacts:
            # move off what it touches at least a little (a pressed body cannot turn)
            mx, my = (float(v) for v in contacts.mean(axis=0))
            m = math.hypot(mx, my)
            if m > 1e-9:
                bx, by = (mx * math.cos(theta) + my * math.sin(theta)) / m, (-mx * math.sin(theta) + my * math.cos(theta)) / m
                lack = 0.02 - (vx * bx + vy * by)
                if lack > 0.0:
                    vx, vy = vx + lack * bx, vy + lack * by
        return arena.Twist(vx, omega, vy)
    if kind == "car":
        v = speed * max(min_car_speed, math.cos(err))
    else:
        v = speed * max(0.0, math.cos(err)) ** 2
    if backwards:
        v = -v
    if has_contacts:
        into = contacts[:, 0] * math.cos(theta) + contacts[:, 1] * math.sin(theta)  # h · n
        front, back = float(into.min()), float(into.max())
        # Moving off a touched point releases the contact: a body at rest against a wall
        # stays pressed to it (and cannot turn) until it moves away from it.
        release = max(0.02, (0.15 if abs(err) > 0.6 else 0.07) * speed)
        if front < -_INTO and v >= 0.0:
            # facing a touched point: back off while turning. In a concave corner backing off
            # may press the other wall a little; friction there then rolls the robot the way
            # it turns off the wall ahead. Only a contact right behind stops it.
            v = -release if back <= _BEHIND else 0.0
            if kind == "car" and back <= _BEHIND:
                v = -min_car_speed * speed      # reversing with the same yaw rate: a 3-point turn
        elif v < 0.0 and back > _INTO:
            v = 0.0
        elif v < release and back > _INTO and front >= -_INTO:
            v = release     # the contact is behind: creep forward, away from it, while turning
        if v <= release and abs(err) > 0.02:
            # turning on the spot at a wall: do not creep towards the heading exponentially
            omega = math.copysign(max(abs(omega), min(max_omega, 0.8)), omega)
    elif touching and kind == "differential" and abs(err) > 1.0:
        v = -0.15 * speed
    return arena.Twist(v, omega)


class NavController(arena.Controller):
    """Base of the goal-seeking controllers: pose sensor, goal, time bound, drive kind.

    Params (every subclass accepts them): ``speed`` [m/s] cruise speed; ``max_time`` [s]
    of controller time after which it gives up with ``Done("gave_up")``; ``goal``
    ``[x, y]`` overriding the scenario's goal; ``pose_sensor``: the name of the pose
    sensor (default: the first of type ``pose``).

    :attr:`sense` holds the boundary points the robot's bump ring (the first, by default)
    and, after :meth:`use_sense` with a lidar, its scan report
    (:class:`controllers._boundary.BoundarySense`), updated before each :meth:`navigate`;
    every :meth:`toward` is guarded against pushing into what the robot touches.
    """

    # bounds of the parameters every subclass takes (the others are read from the signatures)
    param_specs = {"speed": Number(gt=0, le="100 m/s"), "max_time": Number(gt=0, le="1e9 s")}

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
        self.sense: BoundarySense | None = None
        self._sense_bump: str | None = None
        self._sense_scan: str | None = None
        self._scan_mount = (0.0, 0.0, 0.0)
        self._contacts: np.ndarray | None = None
        self._last_scan: Any = None
        self.scan_pose: tuple[float, float, float] | None = None
        bump = next((n for n, spec in robot.sensors.items() if spec["type"] == "bump_ring"), None)
        if bump is not None:   # every controller of a robot with a bump ring is guarded by it
            self.use_sense(bump)

    def use_sense(self, bump: str | None, scan: str | None = None, **params: Any) -> BoundarySense:
        """Track boundary points from the sensors named ``bump`` (bump ring) and ``scan``
        (lidar), either may be None; returns the :class:`BoundarySense`."""
        self.sense = BoundarySense(self.radius, **params)
        self._sense_bump, self._sense_scan = bump, scan
        if scan is not None:
            m = self.robot.sensors[scan].get("mount", (0.0, 0.0, 0.0))
            self._scan_mount = (float(m[0]), float(m[1]), float(m[2]))
        return self.sense

    def step(self, obs: arena.Observation) -> Any:
        if self.t0 is None:
            self.t0 = obs.t
        if obs.t - self.t0 > self.max_time:
            return arena.Done("gave_up", f"{type(self).__name__}: no arrival within max_time "
                                         f"{self.max_time:g} s")
        pose = Pose(*obs[self.pose_name])
        self.now = obs.t
        if self.sense is not None:
            scan = obs[self._sense_scan] if self._sense_scan else None
            if scan is not None and scan is not self._last_scan:
                # a new scan, taken since the last step: where the robot stood for it
                self._last_scan, self.scan_pose = scan, (pose.x, pose.y, pose.theta)
            self.sense.update((pose.x, pose.y), pose.theta,
                              obs[self._sense_bump] if self._sense_bump else None,
                              scan, self._scan_mount, scan_pose=self.scan_pose)
            self._contacts = self.sense.contact_normals((pose.x, pose.y))
        return self.navigate(obs, pose)

    def navigate(self, obs: arena.Observation, pose: Pose) -> Any:
        """One control step with the robot's pose; return a command or Done."""
        raise NotImplementedError

    # helpers -------------------------------------------------------------------------------
    def goal_distance(self, pose: Pose) -> float:
        return math.hypot(self.goal[0] - pose.x, self.goal[1] - pose.y)

    def goal_heading(self, pose: Pose) -> float:
        return math.atan2(self.goal[1] - pose.y, self.goal[0] - pose.x)

    def toward(self, heading: float, pose: Pose, speed: float | None = None,
               touching: bool = False, reverse: bool = False) -> arena.Twist:
        """Steer along world ``heading``, guarded against pushing into touched points."""
        twist = steer_twist(heading, self.speed if speed is None else speed, pose.theta, self.kind,
                            touching=touching, contacts=self._contacts, reverse=reverse)
        return self._unlock(twist, pose)

    def _unlock(self, twist: arena.Twist, pose: Pose) -> arena.Twist:
        """Free a robot that is pressed against what it touches and cannot turn.

        A body once pushed into a wall stays pressed to it while it is held still, and
        friction there stops it turning on the spot (in a corner the back-off that frees
        one wall may press the other). When a commanded turn does not happen for a few
        steps, the robot moves a little along its heading, the way that enters the touched
        points least, which frees it.
        """
        contacts = self._contacts
        now = getattr(self, "now", 0.0)
        last = getattr(self, "_last_turn", None)
        self._last_turn = (now, pose.theta, twist)
        if contacts is None or not len(contacts) or self.kind == "holonomic":
            self._locked = 0
            return twist
        release = getattr(self, "_release", 0)
        if release > 0:
            self._release = release - 1
            return arena.Twist(self._release_v, twist.omega, twist.vy)
        locked = getattr(self, "_locked", 0)
        if last is not None and now > last[0]:
            t0, th0, cmd = last
            turned = abs(wrap_angle(pose.theta - th0))
            if abs(cmd.omega) >= 0.5 and abs(cmd.v) < 0.06 and turned < 0.25 * abs(cmd.omega) * (now - t0):
                locked += 1
            else:
                locked = 0
        self._locked = locked
        if locked < 3:
            return twist
        hx, hy = math.cos(pose.theta), math.sin(pose.theta)
        into = contacts[:, 0] * hx + contacts[:, 1] * hy
        sign = 1.0 if float(into.min()) > float((-into).min()) else -1.0
        self._release, self._locked = 4, 0
        self._release_v = sign * max(0.03, 0.1 * self.speed)
        return arena.Twist(self._release_v, twist.omega, twist.vy)

    def toward_point(self, point: tuple[float, float], pose: Pose, slow_down: bool = True) -> arena.Twist:
        """Head for ``point``, slowing within a metre of it when ``slow_down``."""
        dx, dy = point[0] - pose.x, point[1] - pose.y
        dist = math.hypot(dx, dy)
        speed = self.speed * (min(1.0, max(0.3, dist)) if slow_down else 1.0)
        return self.toward(math.atan2(dy, dx), pose, speed)
