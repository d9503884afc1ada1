"""``wander``: to random points of a region, one after another (seeded).

``{type: wander, speed: 0.5, region: [x0, y0, x1, y1]}``. The agent heads for a point drawn
uniformly in ``region`` (default: the world, less the agent's radius from its edges) from
the behaviour's own generator, spawned from the run's seed; on arrival it draws the next.
The same seed gives the same walk.
"""

from __future__ import annotations

import math

from ..config.behavior import behavior_fields
from ..config.registry import BEHAVIORS
from ..config.schema import Field, Mapping, Vec
from .base import Behavior, MotionView, toward

__all__ = ["Wander"]


def _check(out: dict, ctx) -> None:
    region = out.get("region")
    if region is not None and not (region[0] < region[2] and region[1] < region[3]):
        raise ctx.error("region must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1", list(region))


SCHEMA = Mapping({
    **behavior_fields(None, points=True),
    "region": Field(Vec(4), None, "[x0, y0, x1, y1] m where it wanders; default the world"),
}, name="wander behavior", check_extra=_check)


@BEHAVIORS.register("wander", SCHEMA)
class Wander(Behavior):
    """A random walk between uniformly drawn targets."""

    def __init__(self, params, agent, rng) -> None:
        super().__init__(params, agent, rng)
        self.region = params.get("region")
        self.target: tuple[float, float] | None = None

    def _draw(self, view: MotionView) -> tuple[float, float]:
        if self.region is not None:
            x0, y0, x1, y1 = self.region
        else:
            r = self.agent.radius
            (w, h), (ox, oy) = view.world_size, view.world_origin
            x0, y0, x1, y1 = ox + r, oy + r, ox + max(r, w - r), oy + max(r, h - r)
        return (float(self.rng.uniform(x0, x1)), float(self.rng.uniform(y0, y1)))

    def decide(self, view: MotionView) -> tuple[float, float]:
        here = self.here(view)
        if self.target is None or math.hypot(self.target[0] - here[0], self.target[1] - here[1]) <= self.arrive:
            self.target = self._draw(view)
        return toward(here, self.target, self.speed, self.period)
