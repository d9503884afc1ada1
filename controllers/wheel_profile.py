"""Wheel speeds as functions of time, the form of the book's exercises (McGough §3.12,
§3.15 #8 and #11, §5.8 #4 and #5): ``φ̇1 = 0.25 t²``, ``φ̇2 = 0.5 t``.

Each speed is an expression of ``t`` [s] (parsed safely by :mod:`arena.expr`, no ``eval``)
or a number, in the drive's wheel order: right, left (differential); FL, FR, BL, BR
(Mecanum); A, B, C, D (DDD); FL, FR, RL, RR (FWS); speed and steering angle [rad]
(Ackermann). Open loop: no sensing. With ``duration`` the controller finishes with
``Done("done")`` once that time has passed.

>>> import arena
>>> c = WheelProfile(speeds=["0.25*t**2", "0.5*t"])    # a differential drive: right, left
>>> c.step(arena.Observation(t=2.0, goal=None, readings={}, robot="r1"))
Wheels(right=1.0, left=1.0)
"""

from __future__ import annotations

import math
from typing import Any, Callable, Sequence

import arena
from arena.drives import AckermannCommand, DDDCommand, FWSCommand, MecanumWheels
from arena.errors import ControllerError
from arena.expr import ExpressionError, compile_expression

__all__ = ["WheelProfile"]

COMMANDS: dict[str, tuple[type, int]] = {
    "differential": (arena.Wheels, 2), "mecanum": (MecanumWheels, 4), "ackermann": (AckermannCommand, 2),
    "ddd": (DDDCommand, 4), "fws": (FWSCommand, 4),
}


def _speed(value: Any, i: int) -> Callable[[float], float]:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        v = float(value)
        return lambda t: v
    if isinstance(value, str):
        try:
            return compile_expression(value)
        except ExpressionError as exc:
            raise ControllerError(f"WheelProfile speeds[{i}]: {exc}") from None
    if callable(value):
        return value
    raise ControllerError(f"WheelProfile speeds[{i}] must be a number, an expression of t or a callable, "
                          f"got {value!r}")


class WheelProfile(arena.Controller):
    """Drive the wheels at ``speeds`` (expressions of t, numbers or callables) [rad/s]."""

    def __init__(self, speeds: Sequence[Any], duration: float | None = None) -> None:
        if isinstance(speeds, (str, bytes)) or not isinstance(speeds, Sequence):
            raise ControllerError(f"WheelProfile speeds must be a list, got {speeds!r}")
        self.speeds = [_speed(v, i) for i, v in enumerate(speeds)]
        if duration is not None and not (duration > 0 and math.isfinite(duration)):
            raise ControllerError(f"WheelProfile duration must be a number > 0, got {duration!r}")
        self.duration = duration
        self.command: type = arena.Wheels

    def reset(self, robot: arena.RobotInfo) -> None:
        kind = robot.drive.type
        if kind not in COMMANDS:
            raise ControllerError(f"WheelProfile drives {', '.join(COMMANDS)}, not {kind!r}")
        self.command, n = COMMANDS[kind]
        if len(self.speeds) != n:
            raise ControllerError(f"WheelProfile: a {kind} drive needs {n} speeds, got {len(self.speeds)}")

    def step(self, obs: arena.Observation) -> Any:
        if self.duration is not None and obs.t >= self.duration - 1e-9:
            return arena.Done("done")
        return self.command(*(f(obs.t) for f in self.speeds))

    def finish(self, obs: arena.Observation) -> Any:
        if self.duration is not None and obs.t >= self.duration - 1e-9:
            return arena.Done("done")
        return None
