"""Compass (McGough §8.2.5): the heading with Gaussian noise and a fixed bias."""

from __future__ import annotations

import math
from typing import Any

from ..config.schema import Field, Mapping, Number, angle_deg
from ..config.registry import SENSORS
from .base import Sensor, common_fields
from .readings import Heading

__all__ = ["Compass"]

SCHEMA = Mapping({
    **common_fields(None),
    "sigma_deg": Field(Number(ge=0, le="360 deg"), 0.0, "std of the heading noise"),
    "bias_deg": Field(angle_deg(), 0.0, "constant heading error"),
}, name="compass")


def wrap(angle: float) -> float:
    """``angle`` wrapped to [-π, π).

    >>> round(wrap(3 * math.pi / 2), 6)
    -1.570796
    """
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@SENSORS.register("compass", SCHEMA)
class Compass(Sensor):
    """Reading: :class:`~arena.sensors.readings.Heading` ``(theta)``, the mount's world
    heading [rad] in [-π, π), counter-clockwise from +x."""

    def sample(self, frame: Any) -> Heading:
        _, _, th = self.mount_pose(frame)
        noise = self.params["sigma"] * float(self.rng.standard_normal())
        return Heading(wrap(th + self.params["bias"] + noise))
