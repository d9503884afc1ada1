"""Mecanum drive (McGough §5.4.3): four Swedish wheels with 45° rollers, holonomic.

Wheel order FL, FR, BL, BR; ``half_wheelbase`` and ``half_track`` are the book's L2 and L1
measured from the centre to the wheels.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple, Sequence

from ..config.schema import Field, Mapping, Number
from ..controller import Twist
from ..kinematics import mecanum_fk, mecanum_ik, mecanum_wheels
from ..config.registry import DRIVES
from .base import Drive, common_fields

__all__ = ["MecanumDrive", "MecanumWheels"]


class MecanumWheels(NamedTuple):
    """Mecanum wheel-level command: front-left, front-right, back-left, back-right [rad/s]."""

    fl: float
    fr: float
    bl: float
    br: float


SCHEMA = Mapping({
    "wheel_radius": Field(Number(ge="1 mm", le="10 m"), doc="r [m]"),
    "half_wheelbase": Field(Number(ge="1 mm", le="100 m"), doc="L2 [m]: centre to the front (or back) axle"),
    "half_track": Field(Number(ge="1 mm", le="100 m"), doc="L1 [m]: centre to the left (or right) wheels"),
    **common_fields(),
}, name="mecanum drive")


@DRIVES.register("mecanum", SCHEMA)
class MecanumDrive(Drive):
    """Commands: :class:`MecanumWheels` or a Twist ``(v, omega, vy)`` (every twist is feasible)."""

    wheel_names = ("fl", "fr", "bl", "br")
    command_type = MecanumWheels
    motion = "holonomic"
    state_columns = ("slip",)

    def __init__(self, params: dict[str, Any]) -> None:
        super().__init__(params)
        self.r = params["wheel_radius"]
        self.L1 = params["half_track"]
        self.L2 = params["half_wheelbase"]

    def targets(self, command: Any) -> list[float]:
        if not isinstance(command, Twist):
            return super().targets(command)
        self.twist_feasible = True
        return [float(w) for w in mecanum_ik(self.r, self.L1, self.L2, command.v, command.vy, command.omega)]

    def twist(self, speeds: Sequence[float]) -> tuple[float, float, float]:
        return mecanum_fk(self.r, self.L1, self.L2, *speeds)

    def wheel_model(self) -> tuple[list, list[float]]:
        return mecanum_wheels(self.r, self.L1, self.L2), list(self._speeds)

    def slip(self) -> float:
        # Closed form of the general model's residual: (1, 1, -1, -1) spans the left null
        # space of the IK matrix, and the Swedish rows carry a factor cos 45°.
        fl, fr, bl, br = self._speeds
        return float(abs(self.r * (fl + fr - bl - br))) / (2.0 * math.sqrt(2.0))

    def state_row(self) -> tuple[float, ...]:
        return (self.slip(),)

    def max_speed(self) -> float:
        return self.r * self.max_wheel_speed
