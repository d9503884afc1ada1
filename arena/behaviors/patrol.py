"""``patrol``: stop and go between guard points, waiting at each, in order or at random.

``{type: patrol, points: [[x, y], ...], speed: 0.5, wait: 1.0, order: sequence}``. Unlike
``waypoints`` the agent stops at every point for ``wait`` seconds; with ``order: random``
the next point is drawn (from the behaviour's seeded generator) among the others.
"""

from __future__ import annotations

import math

from ..config.behavior import behavior_fields
from ..config.registry import BEHAVIORS
from ..config.schema import Field, ListOf, Mapping, Number, Str, Vec
from .base import Behavior, MotionView, toward

__all__ = ["Patrol"]

SCHEMA = Mapping({
    **behavior_fields(None, points=True),
    "points": Field(ListOf(Vec(2), min_len=2, max_len=10_000), doc="[[x, y], ...] m: the guard points"),
    "wait": Field(Number(ge=0, le="1e9 s"), 1.0, "[s] pause at each point"),
    "order": Field(Str(("sequence", "random")), "sequence", "the next point: the next in the list, or drawn"),
}, name="patrol behavior")


@BEHAVIORS.register("patrol", SCHEMA)
class Patrol(Behavior):
    """Go to a point, wait there, go to the next."""

    def __init__(self, params, agent, rng) -> None:
        super().__init__(params, agent, rng)
        self.points = [tuple(p) for p in params["points"]]
        self.wait = float(params.get("wait", 1.0))
        self.random = params.get("order", "sequence") == "random"
        self.index = 0
        self.until: float | None = None   # waiting at the current point until this time

    def _next(self) -> int:
        n = len(self.points)
        if not self.random:
            return (self.index + 1) % n
        pick = int(self.rng.integers(0, n - 1))
        return pick if pick < self.index else pick + 1

    def decide(self, view: MotionView) -> tuple[float, float]:
        here = self.here(view)
        target = self.points[self.index]
        if self.until is not None:
            if view.t < self.until - 1e-9:
                return (0.0, 0.0)
            self.until = None
            self.index = self._next()
            target = self.points[self.index]
        elif math.hypot(target[0] - here[0], target[1] - here[1]) <= self.arrive:
            self.until = view.t + self.wait
            return (0.0, 0.0)
        return toward(here, target, self.speed, self.period)
