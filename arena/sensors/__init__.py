"""Sensors, one registry keyed by the YAML sensor ``type``.

Types: ``pose`` (ground truth), ``lidar``, ``sonar``, ``ir`` (range sensors on the one
batched ray caster, :mod:`arena.sensors.raycast`), ``bump_ring``, ``encoders``, ``gps``,
``compass``, ``imu``; ``objects`` (the game layer's ground-truth tracker); ``fov`` (an object
detector limited by range, field of view and occlusion). Every sensor
samples a :class:`~arena.sensors.frame.SensingFrame`, the world as the simulation sees it
in one step; no sensor imports the simulation or the robot modules.
"""

from __future__ import annotations

from ..config.registry import SENSORS

from .base import Sensor  # noqa: E402
from .frame import SensingFrame  # noqa: E402
from .pose import PoseSensor  # noqa: E402
from .range import IR, Lidar, Sonar  # noqa: E402
from .bump import BumpRing  # noqa: E402
from .odometry import WheelEncoders  # noqa: E402
from .gps import GPS  # noqa: E402
from .compass import Compass  # noqa: E402
from .imu import IMU  # noqa: E402
from .objects import ObjectsSensor  # noqa: E402  (the game layer's ground-truth sensor)
from .fov import FOVSensor  # noqa: E402

__all__ = ["SENSORS", "Sensor", "SensingFrame", "PoseSensor", "Lidar", "Sonar", "IR", "BumpRing", "WheelEncoders",
           "GPS", "Compass", "IMU", "ObjectsSensor", "FOVSensor"]
