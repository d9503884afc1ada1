"""Differential drive (McGough §3.12): two fixed wheels on an axle of length 2L."""

from __future__ import annotations

from typing import Any, Sequence

from ..config.schema import Field, Mapping, Number
from ..controller import Twist, Wheels
from ..kinematics import diff_fk, diff_ik
from ..config.registry import DRIVES
from .base import Drive, common_fields

__all__ = ["DifferentialDrive"]

SCHEMA = Mapping({
    "wheel_radius": Field(Number(ge="1 mm", le="10 m"), doc="r [m]"),
    "axle_half_length": Field(Number(ge="1 mm", le="100 m"), doc="L [m]: half the distance between the wheels"),
    **common_fields(),
}, name="differential drive")


@DRIVES.register("differential", SCHEMA)
class DifferentialDrive(Drive):
    """Wheels ``(right, left)`` [rad/s]; command :class:`~arena.Wheels` or a Twist (v, omega)."""

    wheel_names = ("right", "left")
    command_type = Wheels

    def __init__(self, params: Any) -> None:
        super().__init__(params)
        self.r = params["wheel_radius"]
        self.L = params["axle_half_length"]

    def targets(self, command: Any) -> list[float]:
        if not isinstance(command, Twist):
            return super().targets(command)
        self.twist_feasible = command.vy == 0.0
        return [float(w) for w in diff_ik(self.r, self.L, command.v, command.omega)]

    def twist(self, speeds: Sequence[float]) -> tuple[float, float, float]:
        vx, _, omega = diff_fk(self.r, self.L, speeds[0], speeds[1])
        return (vx, 0.0, omega)

    def max_speed(self) -> float:
        return self.r * self.max_wheel_speed
