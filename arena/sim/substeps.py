"""How many physics sub-steps a step needs, so that nothing tunnels through a wall."""

from __future__ import annotations

import math
from typing import Any, Sequence

from ..robot import Robot

__all__ = ["physics_substeps", "MAX_SUBSTEPS", "MIN_REACH"]


#: physics sub-steps per step at most: a scenario that would need more is refused at load
MAX_SUBSTEPS = 128
#: [m] the reach of a body thinner than this is taken as this (the smallest shape is 1 mm)
MIN_REACH = 1e-3


def physics_substeps(robots: Sequence[Robot], movables: Sequence[Any], dt: float) -> int:
    """Physics sub-steps per step, so nothing moves more than half its inscribed radius
    per ``space.step``: pymunk has no continuous collision detection, and a body that
    moves further than its radius in one step is pushed through a thin wall.

    A robot's reach per sub-step is bounded by its top speed, the tip speed of its
    fastest turn (turn rate x bounding radius), and what its drive force can add within
    the sub-step (``max_accel`` and ``max_angular_accel``: a stiff drive pushes into a
    wall harder than its speed says); a movable object moves at most as fast as the
    fastest robot, and must not pass a wall within its own radius either. More than
    :data:`MAX_SUBSTEPS` needed is a :class:`~arena.errors.ConfigError` naming the robot
    (a step that cannot be made safe is refused, never run for hours).
    """
    n = 1.0
    fastest = 0.0
    for robot in robots:
        try:
            speed = robot.drive.max_speed()
            turn = robot.drive.max_turn_rate()
        except NotImplementedError:
            continue
        reach = 0.5 * max(robot.inner_radius, MIN_REACH)
        tip = speed + turn * robot.radius
        fastest = max(fastest, tip)
        model = robot.model
        need = max(tip * dt / reach,
                   # a drive force reaches max_accel x h^2 in a sub-step of h
                   dt * math.sqrt(model.max_accel / reach),
                   dt * math.sqrt(model.max_angular_accel * robot.radius / reach))
        if need > MAX_SUBSTEPS:
            raise robot.spec.source.child("model").error(
                f"robot {robot.name!r} can move {tip * dt:.3g} m per step of {dt:g} s (top speed "
                f"{speed:.3g} m/s, turning tip {turn * robot.radius:.3g} m/s, max_accel {model.max_accel:g}), "
                f"too far for its inscribed radius {robot.inner_radius:.3g} m even in {MAX_SUBSTEPS} "
                "physics sub-steps: lower dt, the wheel speed or radius, or max_accel")
        n = max(n, need)
    for movable in movables:
        inner = movable.shape.centred()[1].inscribed_radius
        reach = 0.5 * max(inner, MIN_REACH)
        need = fastest * dt / reach
        if need > MAX_SUBSTEPS:
            raise movable.spec.source.error(
                f"movable {movable.name!r} (inscribed radius {inner:.3g} m) "
                f"can be pushed {fastest * dt:.3g} m per step of {dt:g} s, too far even in {MAX_SUBSTEPS} "
                "physics sub-steps: lower dt or the robots' top speed, or make it larger")
        n = max(n, need)
    return max(1, math.ceil(n - 1e-9))
