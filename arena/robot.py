"""A robot: its pymunk body, drive, sensors and controller.

The body is moved by a kinematic *control body* joined to it by a PivotJoint and a
GearJoint whose forces are capped at ``mass × max_accel`` (and ``moment ×
max_angular_accel``): in free space the robot follows the drive's twist, walls stop it
(no tunnelling, DESIGN §7) and it pushes movable objects and other robots.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pymunk

from .config.robot import RobotSpec, SensorSpec
from .controller import Controller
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
        self.goal: tuple[float, float] | None = self.goals[0] if self.goals else None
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
        #: the pose read once after a physics step, while the simulation processes that step
        #: (sensors, recording, goal, zones); ``None`` everywhere else (see :meth:`read_pose`)
        self._pose_cache: tuple[float, float, float] | None = None
        world.shape_owner[self.shape] = ("robot", self.name)

        self.drive: Drive = DRIVES.get(model.drive.type)(model.drive)
        self.sensors: list[Sensor] = [
            SENSORS.get(sensor.type)(sensor.name, sensor.params, rng)
            for sensor, rng in zip(model.sensors, sensor_rngs)
        ]
        self.controller: Controller | None = None
        self.controller_period = 1
        # outcome bookkeeping
        self.status = "running"
        self.reason = ""
        self.time_to_goal: float | None = None
        self.path_length = 0.0
        self.collisions = 0
        self.error: str | None = None
        self.last_command: Any = None
        self._last_xy = (self.start.x, self.start.y)

    @property
    def pose(self) -> tuple[float, float, float]:
        cached = self._pose_cache
        return cached if cached is not None else self.read_pose()

    def read_pose(self) -> tuple[float, float, float]:
        """The body's pose ``(x, y, theta)`` read from pymunk now (``pose`` may be the copy
        the simulation took right after this step's physics, which is the same value)."""
        if _cp is not None:
            body = self.body._body
            p = _get_pos(body)
            return (p.x, p.y, _get_angle(body))
        p = self.body.position
        return (p.x, p.y, self.body.angle)

    @property
    def running(self) -> bool:
        return self.status == "running"

    def apply_twist(self, vx: float, vy: float, omega: float) -> None:
        """Drive the control body with a body-frame twist."""
        if _cp is not None:
            th = _get_angle(self.body._body)
            c, s = math.cos(th), math.sin(th)
            control = self.control_body._body
            _set_vel(control, (c * vx - s * vy, s * vx + c * vy))
            _set_angvel(control, omega)
            return
        th = self.body.angle
        c, s = math.cos(th), math.sin(th)
        self.control_body.velocity = (c * vx - s * vy, s * vx + c * vy)
        self.control_body.angular_velocity = omega

    def halt(self) -> None:
        self.drive.stop()
        self.apply_twist(0.0, 0.0, 0.0)

    def track_path(self) -> None:
        x, y, _ = self.pose
        self.path_length += math.hypot(x - self._last_xy[0], y - self._last_xy[1])
        self._last_xy = (x, y)

    def sensor_specs(self) -> dict[str, SensorSpec]:
        """Sensor name -> its spec (a read-only mapping of its keys, ``type`` among them)."""
        return {s.name: s for s in self.model.sensors}
