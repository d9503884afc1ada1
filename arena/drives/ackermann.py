"""Ackermann steering (McGough §5.4.4): driven rear axle, two steered front wheels.

The robot is a bicycle with one effective steering angle θS (``steer``); the front wheels
take the Ackermann angles of :func:`~arena.kinematics.ackermann_wheel_angles`. The steering
follows its target at no more than ``max_steer_rate_deg`` and stays within ``max_steer_deg``:
the wheels take time to turn, and the twist always comes from the current steering state.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple, Sequence

from ..config.schema import Ctx, Field, Mapping, Number
from ..controller import Twist
from ..errors import ControllerError
from ..kinematics import ackermann_min_turn_radius, ackermann_wheel_angles, ackermann_wheels, rolling_speeds
from ..config.registry import DRIVES
from .base import Drive, common_fields
from .memo import Memo

__all__ = ["AckermannDrive", "AckermannCommand", "feasible_ackermann_twist"]


class AckermannCommand(NamedTuple):
    """Ackermann wheel-level command: rear drive speed [rad/s] and effective steering angle [rad]."""

    speed: float
    steer: float


def _check(out: dict, ctx: Ctx) -> None:
    # At the steering limit the inner wheel must still point ahead of the axle line.
    left, _ = ackermann_wheel_angles(out["track"], out["wheelbase"], out["max_steer"])
    if left >= math.pi / 2:
        raise ctx.error(f"max_steer_deg {math.degrees(out['max_steer']):g} turns the inner wheel past 90 deg "
                        f"for track {out['track']:g} and wheelbase {out['wheelbase']:g}")


SCHEMA = Mapping({
    "wheel_radius": Field(Number(ge="1 mm", le="10 m"), doc="r [m]"),
    "track": Field(Number(ge="1 mm", le="100 m"), doc="2 L1 [m]: distance between the left and right wheels"),
    "wheelbase": Field(Number(ge="1 mm", le="100 m"), doc="L2 [m]: distance between the axles"),
    "max_steer_deg": Field(Number(gt=0, lt=90), 35.0, "[deg] limit of the effective steering angle"),
    "max_steer_rate_deg": Field(Number(gt=0, allow_inf=True), 90.0, "[deg/s] steering rate limit"),
    "rear_axle_x": Field(Number(ge="-100 m", le="100 m"), 0.0, "[m] body-frame x of the rear axle (0: the body origin is the "
                                        "rear-axle centre, which moves straight ahead)"),
    **common_fields(),
}, name="ackermann drive", check_extra=_check)


def feasible_ackermann_twist(v: float, omega: float, wheelbase: float, max_steer: float) -> tuple[float, float, bool]:
    """The feasible ``(v, ω)`` nearest to the command and whether the command was feasible.

    A car turns only while it moves: |ω| ≤ |v| tan(max_steer) / L2. Outside that cone the
    command is projected onto its edge (in the metric of v and L2·ω, so both are speeds),
    on the forward side unless v < 0; asked to spin in place it creeps forward on the
    tightest circle.

    >>> v, w, ok = feasible_ackermann_twist(0.0, 1.0, 1.0, math.pi / 4)
    >>> round(v, 9), round(w, 9), ok
    (0.5, 0.5, False)
    """
    k = math.tan(max_steer)
    q = omega * wheelbase
    if abs(q) <= k * abs(v) + 1e-12:
        return v, omega, True
    sv = -1.0 if v < 0 else 1.0
    u = (sv, k * math.copysign(1.0, q))
    norm = math.hypot(*u)
    c = (v * u[0] + q * u[1]) / norm
    if c <= 0.0:
        return 0.0, 0.0, False
    return c * u[0] / norm, c * u[1] / norm / wheelbase, False


@DRIVES.register("ackermann", SCHEMA)
class AckermannDrive(Drive):
    """One drive speed (the rear wheels through an ideal differential) and a steering angle.

    Commands: :class:`AckermannCommand` ``(speed, steer)`` or a Twist (``v``, ``omega``;
    ``vy`` is infeasible). The Twist is that of the body origin; with the origin ahead of
    the rear axle (``rear_axle_x < 0``) it also slides sideways at ω·(−rear_axle_x). ``state()`` adds ``steer`` (effective angle), ``steer_target``,
    ``wheel_angles_front`` (left, right) and ``wheel_speeds_all`` (rear left, rear right,
    front left, front right) [rad/s].
    """

    wheel_names = ("drive",)
    command_type = AckermannCommand
    motion = "car"
    state_columns = ("steer",)

    def __init__(self, params: dict[str, Any]) -> None:
        super().__init__(params)
        self.r = params["wheel_radius"]
        self.track = params["track"]
        self.wheelbase = params["wheelbase"]
        self.max_steer = params["max_steer"]
        # ideal kinematics: the steering takes its target at once
        self.max_steer_rate = math.inf if self.ideal else params["max_steer_rate"]
        self.rear_x = params["rear_axle_x"]
        self.steer = 0.0
        self.steer_target = 0.0
        self._wheel_set = Memo()   # steer -> the four wheels
        self._rolling = Memo()     # (twist, steer) -> every wheel's rolling speed

    def min_turn_radius(self) -> float:
        """Tightest circle of the body origin [m] (``max_steer_deg``)."""
        return ackermann_min_turn_radius(self.wheelbase, self.max_steer, -self.rear_x)

    def targets(self, command: Any) -> list[float]:
        if isinstance(command, Twist):
            v, omega, ok = feasible_ackermann_twist(command.v, command.omega, self.wheelbase, self.max_steer)
            self.twist_feasible = ok and command.vy == 0.0
            if not ok:   # the turn needs a steering angle beyond max_steer
                need = math.atan2(self.wheelbase * abs(command.omega), abs(command.v))
                self.clipped("max_steer", math.degrees(need - self.max_steer), "deg")
            if v != 0.0:
                self.steer_target = math.atan(self.wheelbase * omega / v)
            return [v / self.r]
        steer = float(command.steer)
        self.twist_feasible = True
        if not math.isfinite(steer):
            raise ControllerError(f"ackermann drive: command {command!r} has a non-finite steer")
        if abs(steer) > self.max_steer:
            self.clipped("max_steer", math.degrees(abs(steer) - self.max_steer), "deg")
        self.steer_target = max(-self.max_steer, min(self.max_steer, steer))
        return [float(command.speed)]

    def state_key(self) -> tuple:
        return (self.steer,)

    def twist(self, speeds: Sequence[float]) -> tuple[float, float, float]:
        v = self.r * speeds[0]
        omega = v * math.tan(self.steer) / self.wheelbase
        # The body origin sits -rear_x ahead of the rear axle, which moves straight ahead.
        return (v, -self.rear_x * omega, omega)

    def advance(self, speeds: list[float], dt: float) -> tuple[float, float, float]:
        # the steering follows its target at the rate limit, then carries the body
        step = self.max_steer_rate * dt
        gap = self.steer_target - self.steer
        if abs(gap) > step:
            self.limits.hit("max_steer_rate", math.degrees(abs(gap) / dt - self.max_steer_rate), "deg/s")
        self.steer += max(-step, min(step, gap))
        return self.twist(speeds)

    def wheel_model(self) -> tuple[list, list[float]]:
        wheels = self._wheels()
        return wheels, self._rolling_speeds(wheels)

    def _wheels(self) -> list:
        """The four wheels at the current steering (rebuilt only while the steering moves)."""
        return self._wheel_set((self.steer,), ackermann_wheels, self.r, self.track, self.wheelbase, self.steer,
                               self.rear_x)

    def _rolling_speeds(self, wheels: list) -> list[float]:
        """Every wheel's rolling speed at the current twist (a fresh list: state() reads it
        every observation)."""
        return list(self._rolling((*self.velocity, self.steer), rolling_speeds, wheels, self.velocity))

    def state(self) -> dict[str, Any]:
        out = super().state()
        wheels = self._wheels()
        out.update(steer=self.steer, steer_target=self.steer_target,
                   wheel_angles_front=[wheels[2].heading, wheels[3].heading],
                   wheel_speeds_all=self._rolling_speeds(wheels))
        return out

    def slip(self) -> float:
        # Every wheel speed follows from (drive speed, steer): the wheels never fight.
        return 0.0

    def state_row(self) -> tuple[float, ...]:
        return (self.steer,)

    def max_speed(self) -> float:
        return self.r * self.max_wheel_speed

    def max_turn_rate(self) -> float:
        # the tightest turn at top speed: omega = v tan(max_steer) / wheelbase
        return self.max_speed() * math.tan(self.max_steer) / self.wheelbase
