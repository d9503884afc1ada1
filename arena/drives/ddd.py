"""Dual differential drive (McGough §13.5, §5.4.5): two differential pods on pivots.

Pod A/B sits on the front pivot (A front-right, B front-left), pod C/D on the rear pivot
(C rear-right, D rear-left), each pivot ``pod_offset`` (d) from the centroid, each pod's
wheels ``pod_half_axle`` (L) from its pivot. A pod's angle (``alpha`` front, ``beta`` rear,
relative to the body, 0 = rolling straight ahead) changes only while its pivot brake is
``free``: then the difference of its wheel speeds turns it (§13.5). With a brake ``locked``
the pod is part of the body and a speed difference that disagrees with the body's turn is slip.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple, Sequence

from ..config.schema import Field, Mapping, Number, Str
from ..controller import Twist
from ..geometry import wrap_angle
from ..kinematics import ddd_fk, ddd_slip, ddd_wheels
from ..config.registry import DRIVES
from .base import Drive, common_fields
from .memo import Memo
from .pivots import BRAKE_STATES, LeastSquares, parse_brake, wrap_half

__all__ = ["DDDDrive", "DDDCommand"]


class DDDCommand(NamedTuple):
    """DDD wheel-level command: wheel speeds A, B, C, D [rad/s] and the pivot brakes.

    ``front`` / ``rear``: ``"locked"``, ``"free"`` or ``None`` (keep the current state).
    """

    a: float
    b: float
    c: float
    d: float
    front: str | None = None
    rear: str | None = None


SCHEMA = Mapping({
    "wheel_radius": Field(Number(ge="1 mm", le="10 m"), doc="r [m]"),
    "pod_half_axle": Field(Number(ge="1 mm", le="100 m"), doc="L [m]: pivot to each wheel of a pod"),
    "pod_offset": Field(Number(ge="1 mm", le="100 m"), doc="d [m]: centroid to each pivot"),
    "pivots": Field(Str(BRAKE_STATES), "locked", "initial state of both pivot brakes"),
    "pod_gain": Field(Number(gt=0, le=1e4), 5.0, "[1/s] how fast a Twist command turns the pods"),
    **common_fields(),
}, name="ddd drive")


@DRIVES.register("ddd", SCHEMA)
class DDDDrive(Drive):
    """Commands: :class:`DDDCommand` or a Twist (v, omega, vy): the drive then frees both
    pivots and steers each pod toward the direction its pivot must move, by its wheels'
    speed difference, while driving. ``state()`` adds ``alpha``, ``beta`` [rad] and
    ``front`` / ``rear`` (brake states)."""

    wheel_names = ("a", "b", "c", "d")
    command_type = DDDCommand
    retarget_twist = True
    state_columns = ("alpha", "beta", "slip")

    def __init__(self, params: dict[str, Any]) -> None:
        super().__init__(params)
        self.r = params["wheel_radius"]
        self.L = params["pod_half_axle"]
        self.d = params["pod_offset"]
        self.gain = params["pod_gain"]
        self.alpha = 0.0
        self.beta = 0.0
        self.front = self.rear = params["pivots"]
        self._slip = 0.0
        self._ls = LeastSquares()
        self._solved = Memo()     # (speeds, state_key) -> solve()

    # commands ------------------------------------------------------------------------------
    def targets(self, command: Any) -> list[float]:
        if isinstance(command, Twist):
            return self._twist_targets(command)
        front = parse_brake(command.front, command, "DDDCommand.front")
        rear = parse_brake(command.rear, command, "DDDCommand.rear")
        self.front = front or self.front
        self.rear = rear or self.rear
        self.twist_feasible = True
        return [float(v) for v in command[:4]]

    def _twist_targets(self, twist: Twist) -> list[float]:
        self.front = self.rear = "free"
        self.twist_feasible = True
        vx, omega = twist.v, twist.omega
        r, L, gain = self.r, self.L, self.gain
        out = []
        for x, angle in ((self.d, self.alpha), (-self.d, self.beta)):
            vy = twist.vy + omega * x                          # the pivot's velocity is (vx, vy)
            target = math.atan2(vy, vx) if (vx or vy) else angle
            err = wrap_half(target - angle)                    # a pod may roll backwards
            u = vx * math.cos(angle) + vy * math.sin(angle)     # pivot speed along the pod
            rate = omega + gain * err                          # the pod's turn rate in the world
            out += [(u + L * rate) / r, (u - L * rate) / r]
        return out

    def state_key(self) -> tuple:
        return (self.alpha, self.beta, (self.front, self.rear))

    # kinematics ------------------------------------------------------------------------------
    def solve(self, speeds: Sequence[float]) -> tuple[tuple[float, float, float], float, float, float]:
        """Twist, slip and the pods' rates relative to the body for wheel speeds [rad/s] at the
        current pod angles and brakes (closed form with both pivots free, else least squares)."""
        r = self.r
        va, vb, vc, vd = r * float(speeds[0]), r * float(speeds[1]), r * float(speeds[2]), r * float(speeds[3])
        fl, rl = self.front == "locked", self.rear == "locked"
        if not fl and not rl:
            vx, vy, om, ad, bd = ddd_fk(self.L, self.d, va, vb, vc, vd, self.alpha, self.beta)
            return (vx, vy, om), ddd_slip(va, vb, vc, vd, self.alpha, self.beta), ad, bd
        w = [float(v) for v in speeds]
        driven = (w[0:2] if fl else [(w[0] + w[1]) / 2]) + (w[2:4] if rl else [(w[2] + w[3]) / 2])
        twist, slip = self._ls.solve(
            (self.alpha, self.beta, fl, rl),
            lambda: ddd_wheels(self.r, self.L, self.d, self.alpha, self.beta, fl, rl), driven)
        om = twist[2]
        ad = 0.0 if fl else (va - vb) / (2 * self.L) - om
        bd = 0.0 if rl else (vc - vd) / (2 * self.L) - om
        return twist, slip, ad, bd

    def twist(self, speeds: Sequence[float]) -> tuple[float, float, float]:
        return self._solved((*speeds, *self.state_key()), self.solve, speeds)[0]

    def advance(self, speeds: list[float], dt: float) -> tuple[float, float, float]:
        # the step's twist and slip at its starting pod angles; then the pods turn
        twist, self._slip, ad, bd = self._solved((*speeds, *self.state_key()), self.solve, speeds)
        self.alpha = wrap_angle(self.alpha + ad * dt)
        self.beta = wrap_angle(self.beta + bd * dt)
        return twist

    def wheel_model(self) -> tuple[list, list[float]]:
        fl, rl = self.front == "locked", self.rear == "locked"
        w = list(self._speeds)
        driven = (w[0:2] if fl else [(w[0] + w[1]) / 2]) + (w[2:4] if rl else [(w[2] + w[3]) / 2])
        return ddd_wheels(self.r, self.L, self.d, self.alpha, self.beta, fl, rl), driven

    def physical_wheels(self) -> list:
        """Both wheels of each pod at the current pod angles, for pictures: a free pod is one
        virtual wheel at its pivot in the kinematic model (§13.5), but keeps its two wheels."""
        return ddd_wheels(self.r, self.L, self.d, self.alpha, self.beta)

    def slip(self) -> float:
        return self._slip

    def state(self) -> dict[str, Any]:
        out = super().state()
        out.update(alpha=self.alpha, beta=self.beta, front=self.front, rear=self.rear)
        return out

    def state_row(self) -> tuple[float, ...]:
        return (self.alpha, self.beta, self._slip)

    def max_speed(self) -> float:
        return self.r * self.max_wheel_speed
