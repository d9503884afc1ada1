"""Wheel encoders for every drive (McGough §8.2.2; Veranda's noisy encoders, §22.6.5).

The drive integrates each wheel's angle (``drive.wheel_angles``, in its ``wheel_names``
order); the encoder counts ``ticks_per_rev`` ticks per revolution, cumulatively. Noise
models slip and miscounts: each sample's true increment is scaled by ``1 + N(0, sigma)``
(``sigma`` relative), so a wheel at rest reads no ticks. Quantisation is the integer
tick count (floor of the accumulated fractional count).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..config.schema import Field, Mapping, Number
from ..config.registry import SENSORS
from .base import Sensor, common_fields
from .readings import Encoders

__all__ = ["WheelEncoders"]

SCHEMA = Mapping({
    **common_fields(None),
    "ticks_per_rev": Field(Number(integer=True, gt=0, le=10_000_000), 360, "ticks per wheel revolution"),
    "sigma": Field(Number(ge=0, le=10), 0.0, "relative std of each sample's increment (slip)"),
}, name="encoders")


@SENSORS.register("encoders", SCHEMA)
class WheelEncoders(Sensor):
    """Reading: :class:`~arena.sensors.readings.Encoders` ``(ticks, names, ticks_per_rev)``:
    cumulative integer ticks per wheel (int64 array), in the drive's wheel order."""

    def __init__(self, name: str, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(name, params, rng)
        self.ticks_per_rev = params["ticks_per_rev"]
        self._count: np.ndarray | None = None
        self._last_angles: np.ndarray | None = None

    def sample(self, frame: Any) -> Encoders:
        drive = self.robot.drive
        angles = np.asarray(drive.wheel_angles, dtype=np.float64).copy()
        if self._count is None:
            self._count = np.zeros_like(angles)
            self._last_angles = angles
        delta = (angles - self._last_angles) * (self.ticks_per_rev / (2.0 * math.pi))
        if self.params["sigma"] > 0.0:
            delta = delta * (1.0 + self.params["sigma"] * self.rng.standard_normal(delta.shape))
        self._count = self._count + delta
        self._last_angles = angles
        return Encoders(np.floor(self._count + 1e-9).astype(np.int64), tuple(drive.wheel_names),
                        self.ticks_per_rev)
