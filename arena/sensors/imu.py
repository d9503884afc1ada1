"""IMU (McGough §8.2.6-8.2.7): gyro z-rate and body-frame accelerations, noisy and biased.

The acceleration is the body's velocity change over the last physics step (so it includes
the centripetal term v·ω of a turning robot), rotated into the body frame; the gyro reads
the body's angular velocity. Each channel adds its ``bias`` and Gaussian noise ``sigma``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..config.schema import Field, Mapping, Number
from ..config.registry import SENSORS
from .base import Sensor, common_fields
from .readings import IMUReading

__all__ = ["IMU"]

_CHANNEL = Mapping({
    "sigma": Field(Number(ge=0, le=1e6), 0.0, "std of the white noise"),
    "bias": Field(Number(ge=-1e6, le=1e6), 0.0, "constant offset"),
}, name="IMU channel")
_ZERO = {"sigma": 0.0, "bias": 0.0}

SCHEMA = Mapping({
    **common_fields(None),
    "gyro": Field(_CHANNEL, dict(_ZERO), "{sigma, bias} [rad/s]"),
    "accel": Field(_CHANNEL, dict(_ZERO), "{sigma, bias} [m/s^2], same for both axes"),
}, name="imu")


@SENSORS.register("imu", SCHEMA)
class IMU(Sensor):
    """Reading: :class:`~arena.sensors.readings.IMUReading` ``(gyro_z, accel_x, accel_y)``:
    yaw rate [rad/s] and forward/leftward acceleration [m/s²] of the body."""

    def __init__(self, name: str, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(name, params, rng)
        self._prev_v: tuple[float, float] | None = None
        self._accel_world = (0.0, 0.0)
        self._dt = 0.0

    def attach(self, robot: Any, dt: float) -> None:
        super().attach(robot, dt)
        self._dt = dt
        v = robot.body.velocity
        self._prev_v = (v.x, v.y)

    def after_physics(self, frame: Any) -> None:
        v = self.robot.body.velocity
        px, py = self._prev_v
        self._accel_world = ((v.x - px) / self._dt, (v.y - py) / self._dt)
        self._prev_v = (v.x, v.y)

    def sample(self, frame: Any) -> IMUReading:
        th = frame.poses[self.index][2] + self.mount[2]
        ax, ay = self._accel_world
        c, s = math.cos(th), math.sin(th)
        z = self.rng.standard_normal(3)
        g, a = self.params["gyro"], self.params["accel"]
        return IMUReading(
            float(self.robot.body.angular_velocity + g["bias"] + g["sigma"] * z[0]),
            float(c * ax + s * ay + a["bias"] + a["sigma"] * z[1]),
            float(-s * ax + c * ay + a["bias"] + a["sigma"] * z[2]))
