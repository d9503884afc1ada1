"""GPS (McGough §8.3.2; Veranda's GPS with drift, noise and fix probability, §22.6.3).

Each sample the receiver's error is a random walk (``drift`` [m/√s]: the walk's step has
std ``drift·√period``) plus white noise (``sigma`` [m]); with probability
``1 - probability`` there is no fix this sample (``valid`` False, x and y NaN).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..config.schema import Field, Mapping, Number
from ..config.defaults import DEFAULTS
from ..config.registry import SENSORS
from .base import Sensor, common_fields
from .readings import GPSFix

__all__ = ["GPS"]

SCHEMA = Mapping({
    **common_fields(DEFAULTS["rate_gps"]),
    "sigma": Field(Number(ge=0, le="1 km"), 0.0, "[m] std of the white position noise (per axis)"),
    "drift": Field(Number(ge=0, le=1000), 0.0, "[m/sqrt(s)] random-walk error growth (per axis)"),
    "probability": Field(Number(ge=0, le=1), 1.0, "probability of a valid fix per sample"),
}, name="gps")


@SENSORS.register("gps", SCHEMA)
class GPS(Sensor):
    """Reading: :class:`~arena.sensors.readings.GPSFix` ``(x, y, valid)`` of the mount
    point in world metres."""

    def __init__(self, name: str, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(name, params, rng)
        self.bias = np.zeros(2)
        self._walk_sigma = 0.0

    def attach(self, robot: Any, dt: float) -> None:
        super().attach(robot, dt)
        self._walk_sigma = self.params["drift"] * math.sqrt(self.period_steps * dt)

    def sample(self, frame: Any) -> GPSFix:
        # fixed draws per sample (walk, noise, fix) so the stream does not depend on outcomes
        walk = self.rng.standard_normal(2)
        noise = self.rng.standard_normal(2)
        fix = self.rng.random()
        self.bias = self.bias + self._walk_sigma * walk
        x, y, _ = self.mount_pose(frame)
        if fix >= self.params["probability"]:
            return GPSFix(math.nan, math.nan, False)
        sigma = self.params["sigma"]
        return GPSFix(x + float(self.bias[0] + sigma * noise[0]), y + float(self.bias[1] + sigma * noise[1]),
                      True)
