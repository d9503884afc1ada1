"""Ground-truth pose sensor: a localisation stand-in, sampled every step by default."""

from __future__ import annotations

from ..config.schema import Mapping
from ..geometry import Pose
from ..config.registry import SENSORS
from .base import Sensor, common_fields

__all__ = ["PoseSensor"]


@SENSORS.register("pose", Mapping(common_fields(None), name="pose sensor"))
class PoseSensor(Sensor):
    """Reading: :class:`~arena.Pose` ``(x, y, theta)`` of the robot centre, exact."""

    def sample(self, frame) -> Pose:
        x, y, th = frame.poses[self.index]
        return Pose(x, y, th)
