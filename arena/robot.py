"""A robot: its pymunk body, drive, sensors and controller.

The body is moved by a kinematic *control body* joined to it by a PivotJoint and a
GearJoint whose forces are capped at ``mass × max_accel`` (and ``moment ×
max_angular_accel``): in free space the robot follows the drive's twist, walls stop it
(no tunnelling, DESIGN §7) and it pushes movable objects and other robots. When the twist
asks for more than those caps in free space the shortfall is counted in the drive's
:class:`~arena.drives.limits.Limits` (``max_accel``, ``max_angular_accel``). With
``drive.ideal`` the body takes the twist exactly (the book's discrete model, McGough eq. 3.3):
its velocity is set each step while it touches nothing, and in contact the capped coupling
acts, so walls and other bodies still hold it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pymunk

from .config.robot import RobotSpec, SensorSpec
from .controller import Controller
from .observations import Observation
from .drives import DRIVES, Drive
from .sensors import SENSORS, Sensor
from .shapes import Shape
from .world import COLLISION_ROBOT, World

__all__ = ["Robot"]


# pymunk's cffi functions, called directly on the per-step path: the Body properties cost 2-3x
# as much (a Vec2d per read, a checked __setattr__ per write) for the very same values.
try:
    from pymunk._chipmunk_cffi import lib as _cp
    _get_pos, _get_angle = _cp.cpBodyGetPosition, _cp.cpBodyGetAngle
    _set_vel, _set_angvel = _cp.cpBodySetVelocity, _cp.cpBodySetAngularVelocity
except (ImportError, AttributeError):  # pragma: no cover - another pymunk layout
    _cp = None
_cos, _sin = math.cos, math.sin   # (a global each: ``math.cos`` is two lookups per call)


class _SwarmField:
    """A robot attribute its swarm keeps in arrays: read from ``_<name>`` (the hot loops read
    that directly), and setting it tells the swarm, if any, that the robot changed."""

    def __init__(self, name: str, doc: str) -> None:
        self.slot, self.__doc__ = f"_{name}", doc

    def __get__(self, robot: Any, owner: type | None = None) -> Any:
        return self if robot is None else getattr(robot, self.slot)

    def __set__(self, robot: Any, value: Any) -> None:
        setattr(robot, self.slot, value)
        if robot._swarm is not None:
            robot._swarm.changed(robot.index)


class Robot:
    """One robot in a :class:`~arena.world.World`, built from its :class:`~arena.config.robot.RobotSpec`."""

    def __init__(self, index: int, spec: RobotSpec, world: World,
                 sensor_rngs: list[np.random.Generator]) -> None:
        model = spec.model
        self.index = index
        self.spec = spec
        self.name: str = spec.name
        self.model = model
        self.team: str | None = spec.team
        self.color: str | None = spec.color or model.color
        #: every goal, reached in order; ``goal`` is the current one (None once all are reached
        #: or when there is none), ``goal_times[k]`` the time goal ``k`` was reached
        self.goals: tuple[tuple[float, float], ...] = spec.goal_sequence
        #: the swarm keeping this robot's state in arrays (arena.sim.swarm), or None
        self._swarm: Any = None
        self._goal: tuple[float, float] | None = self.goals[0] if self.goals else None
        self.goal_index = 0
        self.goal_times: list[float | None] = [None] * len(self.goals)
        self.start = spec.pose
        self.world = world

        mass = model.mass
        outline: Shape = model.shape    # in the body frame, convex
        self.outline = outline
        self.radius, self.inner_radius = outline.bounding_radius, outline.inscribed_radius
        moment = outline.moment(mass)
        self.body = pymunk.Body(mass, moment)
        self.body.position = (self.start.x, self.start.y)
        self.body.angle = self.start.theta
        (self.shape,) = outline.pymunk_shapes(self.body)
        self.shape.friction = model.friction
        self.shape.collision_type = COLLISION_ROBOT
        # A robot's own group keeps its ray casts off its own shape (DESIGN §7).
        self.shape.filter = pymunk.ShapeFilter(group=index + 1)
        self.control_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.control_body.position = self.body.position
        pivot = pymunk.PivotJoint(self.control_body, self.body, (0, 0), (0, 0))
        gear = pymunk.GearJoint(self.control_body, self.body, 0.0, 1.0)
        for joint, limit in ((pivot, mass * model.max_accel), (gear, moment * model.max_angular_accel)):
            joint.max_bias = 0.0  # velocity coupling only: the control body's position is irrelevant
            joint.max_force = limit
        world.space.add(self.body, self.shape, self.control_body, pivot, gear)
        # the bodies' cffi handles, for the per-step reads and writes (fixed for the body's life)
        self._cbody = self.body._body if _cp is not None else None
        self._ccontrol = self.control_body._body if _cp is not None else None
        #: the pose read once after a physics step, while the simulation processes that step
        #: (sensors, recording, goal, zones); ``None`` everywhere else (see :meth:`read_pose`)
        self._pose_cache: tuple[float, float, float] | None = None
        world.shape_owner[self.shape] = ("robot", self.name)

        self.drive: Drive = DRIVES.get(model.drive.type)(model.drive)
        self.ideal = self.drive.ideal
        self.max_accel = model.max_accel
        self.max_angular_accel = model.max_angular_accel
        # the world-frame velocity last commanded with a step, when the body took it (inf: unknown)
        self._last_wx, self._last_wy, self._last_w = math.inf, 0.0, 0.0
        # The control body's angular velocity as last written (NaN: not yet). It is kinematic:
        # pymunk never integrates its velocity, and the joints' impulses reach it multiplied
        # by its zero inverse moment, which leaves any non-zero value as it is, bit for bit
        # (a -0.0 may come back as +0.0: zero is always written). So a command turning at the
        # rate already written is not written again, on the scalar path, where only this
        # class writes it (a swarm's BodyBatch writes its robots' control bodies itself).
        self._control_w = math.nan
        self.sensors: list[Sensor] = [
            SENSORS.get(sensor.type)(sensor.name, sensor.params, rng)
            for sensor, rng in zip(model.sensors, sensor_rngs)
        ]
        self._controller: Controller | None = None
        self._spare_obs: Any = None   # an observation nobody kept, reused for the next call
        self._controller_period = 1
        # outcome bookkeeping
        self._status = "running"
        self.reason = ""
        self.time_to_goal: float | None = None
        self._path_length = 0.0
        self.collisions = 0
        self.error: str | None = None
        self.last_command: Any = None
        self._last_finite_pose = (self.start.x, self.start.y, self.start.theta)

    @property
    def pose(self) -> tuple[float, float, float]:
        cached = self._pose_cache
        return cached if cached is not None else self.read_pose()

    def read_pose(self) -> tuple[float, float, float]:
        """The body's pose ``(x, y, theta)`` read from pymunk now (``pose`` may be the copy
        the simulation took right after this step's physics, which is the same value)."""
        body = self._cbody
        if body is not None:
            p = _get_pos(body)
            return (p.x, p.y, _get_angle(body))
        p = self.body.position
        return (p.x, p.y, self.body.angle)

    @staticmethod
    def read_poses(robots: "list[Robot]") -> list[tuple[float, float, float]]:
        """:meth:`read_pose` of each of ``robots``, in order (the step reads them all at once)."""
        poses = []
        for robot in robots:
            body = robot._cbody
            if body is not None:
                p = _get_pos(body)
                poses.append((p.x, p.y, _get_angle(body)))
            else:
                poses.append(robot.read_pose())
        return poses

    def observe(self, t: float) -> Observation:
        """A lazy :class:`~arena.Observation` of this robot at ``t`` for its controller's call:
        the robot's spare (one no controller kept, left in ``_spare_obs`` after its call)
        made anew, else a new one; either is the same to the controller."""
        obs = self._spare_obs
        if obs is None:
            return Observation.lazy(t, self._goal, self.name, self.sensors, self.drive)
        self._spare_obs = None
        obs.t, obs.goal, obs._readings, obs._drive, obs._sensors = t, self._goal, None, None, self.sensors
        return obs

    @property
    def running(self) -> bool:
        return self.status == "running"

    def apply_twist(self, vx: float, vy: float, omega: float, dt: float | None = None) -> None:
        """Drive the control body with a body-frame twist.

        ``dt``: the twist is the drive's for a step of ``dt`` seconds: with ``drive.ideal``
        the body takes it exactly, otherwise a twist beyond what ``max_accel`` and
        ``max_angular_accel`` reach in ``dt`` is counted as limited. ``None`` (a halt): neither.
        """
        self.drive_body((vx, vy, omega), dt)

    def drive_body(self, twist: tuple[float, float, float], dt: float | None = None) -> None:
        """:meth:`apply_twist` with the twist ``(vx, vy, omega)`` as one tuple, as
        :meth:`Drive.update <arena.drives.base.Drive.update>` returns it (the step's call:
        a call with ``*twist`` costs more than this whole method's arithmetic)."""
        vx, vy, omega = twist
        body = self._cbody
        th = _get_angle(body) if body is not None else self.body.angle
        c, s = _cos(th), _sin(th)
        wx, wy = c * vx - s * vy, s * vx + c * vy
        if body is not None:
            control = self._ccontrol
            _set_vel(control, (wx, wy))
            if omega != self._control_w or omega == 0.0 or self._swarm is not None:
                _set_angvel(control, omega)
                self._control_w = omega
        else:
            self.control_body.velocity = (wx, wy)
            self.control_body.angular_velocity = omega
        if dt is None:
            self._last_wx = math.inf
        elif self.ideal:
            # free space: the body takes the twist exactly; in contact the force-capped
            # coupling acts, so what it touches holds it (a set velocity would push through)
            if not self._touching():
                self.body.velocity = (wx, wy)
                self.body.angular_velocity = omega
        else:
            # A body that took the last step's command moves at it: the change is measured
            # from it (reading the body's velocity through pymunk costs about a microsecond).
            dvx, dvy, dw = wx - self._last_wx, wy - self._last_wy, omega - self._last_w
            self._last_wx, self._last_wy, self._last_w = wx, wy, omega
            cap = self.max_accel * dt
            if dvx * dvx + dvy * dvy > cap * cap or abs(dw) > self.max_angular_accel * dt:
                self._check_accel(wx, wy, omega, dt)

    def _check_accel(self, wx: float, wy: float, omega: float, dt: float) -> None:
        """Count a velocity change the body's force caps cannot make in one step, in free
        space (a body in contact is held by what it touches, not by its caps)."""
        cap, cap_w = self.max_accel * dt, self.max_angular_accel * dt
        v = self.body.velocity
        dvx, dvy, dw = wx - v.x, wy - v.y, omega - self.body.angular_velocity
        dv2 = dvx * dvx + dvy * dvy
        over = dv2 > cap * cap * (1.0 + 1e-9) + 1e-18
        over_w = abs(dw) > cap_w * (1.0 + 1e-9) + 1e-12
        if not (over or over_w) or self._touching():
            # in contact the body is held by what it touches: its lag is the contact's, and
            # the change is measured from this command again (its recovery is not counted)
            return
        self._last_wx = math.inf   # the body lags its command: measure from its velocity next step
        limits = self.drive.limits
        if over:
            limits.hit("max_accel", math.sqrt(dv2) / dt - self.max_accel, "m/s^2")
        if over_w:
            limits.hit("max_angular_accel", abs(dw) / dt - self.max_angular_accel, "rad/s^2")

    def _touching(self) -> bool:
        """Whether the body is in contact with anything (after the last physics step)."""
        found: list[bool] = []
        self.body.each_arbiter(lambda arbiter: found.append(True))
        return bool(found)

    def halt(self) -> None:
        self.drive.stop()
        self.apply_twist(0.0, 0.0, 0.0)

    # what a swarm (arena.sim.swarm) keeps in arrays: set through these, which tell it
    status = _SwarmField("status", '``"running"`` or how the robot\'s run ended (:data:`arena.controller.STATUSES`).')
    goal = _SwarmField("goal", "The current goal ``(x, y)`` (None: none, or all reached).")
    controller = _SwarmField("controller", "The controller called at its rate (None: none; an agent or teleop drives it).")
    controller_period = _SwarmField("controller_period",
                                    "Steps between the controller's calls (it is called when ``steps % period == 0``).")

    @property
    def path_length(self) -> float:
        """[m] the distance travelled: the sum of the steps between the poses read after each step."""
        swarm = self._swarm
        return self._path_length if swarm is None else float(swarm.path[self.index])

    @path_length.setter
    def path_length(self, value: float) -> None:
        if self._swarm is None:
            self._path_length = value
        else:
            self._swarm.path[self.index] = value

    @property
    def last_finite_pose(self) -> tuple[float, float, float]:
        """The pose at the end of the last step (finite: the simulation checks every pose it
        reads); ``path_length`` grows by the distance from it to each new pose."""
        swarm = self._swarm
        if swarm is None:
            return self._last_finite_pose
        x, y, th = swarm.last[:, self.index].tolist()
        return (x, y, th)

    @last_finite_pose.setter
    def last_finite_pose(self, value: tuple[float, float, float]) -> None:
        if self._swarm is None:
            self._last_finite_pose = value
        else:
            self._swarm.last[:, self.index] = value

    def sensor_specs(self) -> dict[str, SensorSpec]:
        """Sensor name -> its spec (a read-only mapping of its keys, ``type`` among them)."""
        return {s.name: s for s in self.model.sensors}
