"""Go to the goal by heading PID control with speed ramps (McGough §10.1).

The one-point case of :class:`controllers.waypoints.Waypoints`: the heading error
e = atan2(yg − y, xg − x) − θ (wrapped) drives the yaw rate ω = Kp e + Ki ∫e + Kd ė (the
discrete law of eq. 10.3, with the time between two control steps as Δt); the forward
speed ramps up at ``accel`` and down near the goal (v ≤ sqrt(2·accel·d)), and is reduced
while the heading error is large. Within ``tolerance`` of its goal it finishes with
``Done("done")`` (so a :class:`~controllers.sequence.Sequence` of GotoPIDs goes on to the
next one); when that goal is the scenario's and ``tolerance`` is below the scenario's
``goal_tolerance``, the run has already recorded ``reached_goal``. Sensing: the robot's own
pose (a ``pose`` sensor) and the goal; no obstacle sensing.

Params: ``speed`` [m/s] cruise speed (default: 0.4, clipped by the drive), ``kp`` (2),
``ki`` (0), ``kd`` (0.1), ``accel`` [m/s²] (0.5), ``tolerance`` [m] (0.05), ``max_time``
[s] (300, then ``Done("gave_up")``), ``pose_sensor`` (name; default: the first ``pose``
sensor), ``goal`` ``[x, y]`` (default: the scenario's), and the other
:class:`~controllers.waypoints.Waypoints` params but ``points``. Any drive, through
:func:`controllers._nav.steer_twist`.

>>> ctl = GotoPID(kp=2.0, kd=0.0)
>>> ctl.heading_rate(0.5, dt=0.05)       # P control: ω = Kp e
1.0
"""

from __future__ import annotations

from typing import Any

from .waypoints import Waypoints

__all__ = ["GotoPID"]


class GotoPID(Waypoints):
    """Go to the goal by heading P/PID control with speed ramps (McGough §10.1).

    Senses: own pose (no obstacles). Params: ``speed``, ``kp``, ``ki``, ``kd``, ``accel``,
    ``tolerance``, ``max_time``, ``pose_sensor``, ``goal`` (see the module docstring).
    """

    rate = 20
    needs_goal = True

    def __init__(self, speed: float = 0.4, kp: float = 2.0, ki: float = 0.0, kd: float = 0.1,
                 accel: float = 0.5, tolerance: float = 0.05, max_time: float = 300.0,
                 pose_sensor: str | None = None, goal: Any = None, **params: Any) -> None:
        if "points" in params:
            raise TypeError("GotoPID goes to one goal; use controllers.waypoints:Waypoints for points")
        super().__init__(speed=speed, kp=kp, ki=ki, kd=kd, accel=accel, tolerance=tolerance, max_time=max_time,
                         pose_sensor=pose_sensor, goal=goal, **params)

    def heading_rate(self, error: float, dt: float) -> float:
        """The §10.1 PID law on the heading error: ω = Kp e + Ki ∫e dt + Kd de/dt."""
        return self.pid(error, dt)
