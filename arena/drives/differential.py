"""Differential drive (McGough §3.12): two fixed wheels on an axle of length 2L."""

from __future__ import annotations

import numpy as np

from ..config.schema import Field, Mapping, Number
from ..controller import Twist, Wheels
from ..kinematics import diff_fk, diff_ik
from ..config.registry import DRIVES
from .base import Drive, common_fields

__all__ = ["DifferentialDrive"]

SCHEMA = Mapping({
    "wheel_radius": Field(Number(gt=0), doc="r [m]"),
    "axle_half_length": Field(Number(gt=0), doc="L [m]: half the distance between the wheels"),
    **common_fields(),
}, name="differential drive")


@DRIVES.register("differential", SCHEMA)
class DifferentialDrive(Drive):
    """Wheels ``(right, left)`` [rad/s]; command :class:`~arena.Wheels` or a Twist (v, omega)."""

    wheel_names = ("right", "left")
    command_type = Wheels
    pure_commands = True

    def __init__(self, params: dict) -> None:
        super().__init__(params)
        self.r = params["wheel_radius"]
        self.L = params["axle_half_length"]

    def twist_to_wheels(self, twist: Twist) -> np.ndarray:
        return np.array(self._twist_targets(twist))

    def _twist_targets(self, twist: Twist) -> list[float]:
        self.twist_feasible = twist.vy == 0.0
        return [float(w) for w in diff_ik(self.r, self.L, twist.v, twist.omega)]

    def body_twist(self, wheel_speeds: np.ndarray) -> tuple[float, float, float]:
        vx, _, omega = diff_fk(self.r, self.L, float(wheel_speeds[0]), float(wheel_speeds[1]))
        return (vx, 0.0, omega)

    def max_speed(self) -> float:
        return self.r * self.max_wheel_speed
