"""Limits made visible: which limit cut a robot's commands, on how many steps, and by how much.

Every limit that changes what a controller asked for reports itself here instead of acting
silently: the wheel speed limit (``max_wheel_speed``) and acceleration limit
(``max_wheel_accel``) in the drive base, a drive's own steering limits (``max_steer``,
``max_steer_rate``, ``max_axle``) and the body's coupling (``max_accel``,
``max_angular_accel`` of the robot model). A limit that acts calls :meth:`Limits.hit` with
its name, how far the command was beyond it and the unit; a step counts once however many
limits acted on it.

>>> limits = Limits()
>>> limits.steps = 1; limits.hit("max_wheel_speed", 3.5, "rad/s")
>>> limits.steps = 2
>>> limits.steps = 3; limits.hit("max_wheel_speed", 1.0, "rad/s"); limits.hit("max_accel", 2.0, "m/s^2")
>>> limits.clipped_steps, limits.summary()["max_wheel_speed"]
(2, {'steps': 2, 'excess': 3.5, 'unit': 'rad/s'})
>>> print(limits.warning("r1"))
r1: commands were limited on 2 of 3 steps (66.7 %): max_wheel_speed on 2 steps, up to 3.5 rad/s over; max_accel on 1 step, up to 2 m/s^2 over
"""

from __future__ import annotations

from typing import Any

__all__ = ["Limits", "LimitWarning", "WARN_FRACTION"]

#: a run whose commands were limited on more than this fraction of its steps is warned about
WARN_FRACTION = 0.01


class LimitWarning(UserWarning):
    """A robot's commands were limited (clipped) on more than 1 % of its steps."""


class Limits:
    """Per-robot count of the steps on which a limit changed a command, per limit and overall.

    ``steps`` is the number of steps the robot's drive ran (the drive advances it); a
    :meth:`hit` during a step is stamped with it, so each step counts once per limit.
    """

    __slots__ = ("steps", "clipped_steps", "_last", "_by_limit")

    def __init__(self) -> None:
        self.steps = 0
        self.clipped_steps = 0
        self._last = -1
        # limit name -> [steps, max excess, unit, last step stamped]
        self._by_limit: dict[str, list[Any]] = {}

    def hit(self, name: str, excess: float, unit: str) -> None:
        """Record that limit ``name`` cut this step's command by ``excess`` (in ``unit``)."""
        step = self.steps
        if self._last != step:
            self._last = step
            self.clipped_steps += 1
        entry = self._by_limit.get(name)
        if entry is None:
            entry = self._by_limit[name] = [0, 0.0, unit, -1]
        if entry[3] != step:
            entry[3] = step
            entry[0] += 1
        if excess > entry[1]:
            entry[1] = float(excess)

    def summary(self) -> dict[str, dict[str, Any]]:
        """``{limit: {steps, excess, unit}}``: each limit that acted, with its largest excess."""
        return {name: {"steps": e[0], "excess": e[1], "unit": e[2]} for name, e in self._by_limit.items()}

    @property
    def fraction(self) -> float:
        """The fraction of the steps on which some limit acted."""
        return self.clipped_steps / self.steps if self.steps else 0.0

    def warning(self, robot: str) -> str | None:
        """The warning text when more than :data:`WARN_FRACTION` of the steps were limited."""
        if self.fraction <= WARN_FRACTION:
            return None
        parts = [f"{name} on {e[0]} step{'s' if e[0] != 1 else ''}, up to {e[1]:.3g} {e[2]} over"
                 for name, e in sorted(self._by_limit.items(), key=lambda kv: -kv[1][0])]
        return (f"{robot}: commands were limited on {self.clipped_steps} of {self.steps} steps "
                f"({100 * self.fraction:.1f} %): " + "; ".join(parts))
