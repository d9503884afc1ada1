"""``follow``: keep a distance behind another robot or moving obstacle.

``{type: follow, target: r1, distance: 1.0, speed: 0.8}``. The agent heads for the target's
centre while it is farther than ``distance`` and stops when nearer, slowing down over the
last half ``distance`` (so it does not oscillate at the boundary). The target must be a
robot or another agent of the scenario (checked when the file is loaded).
"""

from __future__ import annotations

import math

from ..config.behavior import behavior_fields
from ..config.registry import BEHAVIORS
from ..config.schema import Field, Mapping, Number, Str
from .base import Behavior, MotionView

__all__ = ["Follow"]

SCHEMA = Mapping({
    **behavior_fields(None, speed=0.8),
    "target": Field(Str(), doc="name of the robot or moving obstacle to follow"),
    "distance": Field(Number(gt=0, le="1 km"), 1.0, "[m] centre-to-centre distance it keeps"),
}, name="follow behavior")


@BEHAVIORS.register("follow", SCHEMA)
class Follow(Behavior):
    """Pursuit at a distance."""

    @classmethod
    def check(cls, spec, where, scenario) -> None:
        names = {r.name for r in scenario.robots} | {o.name for o in scenario.world.moving_obstacles}
        target = spec["target"]
        if target not in names:
            raise where.child("target").error(
                f"no robot or moving obstacle named {target!r} to follow (there are: {', '.join(sorted(names))})")

    def decide(self, view: MotionView) -> tuple[float, float]:
        target = view.position_of(self.params["target"])
        if target is None:
            return (0.0, 0.0)
        here = self.here(view)
        dx, dy = target[0] - here[0], target[1] - here[1]
        d = math.hypot(dx, dy)
        keep = float(self.params.get("distance", 1.0))
        if d <= keep:
            return (0.0, 0.0)
        v = self.speed * min(1.0, (d - keep) / (0.5 * keep))
        v = min(v, (d - keep) / self.period)
        return (v * dx / d, v * dy / d)
