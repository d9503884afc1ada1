"""``waypoints``: through a list of points at a constant speed, looping, back and forth, or once.

``{type: waypoints, points: [[x, y], ...], speed: 0.5, mode: loop}``. The agent's centre
goes from where it starts to ``points[0]``, then on along the list; ``loop`` goes back to
the first point after the last, ``pingpong`` turns back at each end, ``once`` stops at the
last. It moves at ``speed`` in a straight line between points, arriving exactly on each.

>>> from arena.behaviors.base import Agent
>>> w = Waypoints({"points": [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)], "mode": "pingpong"},
...               Agent("m", "obstacle", 0, 0.1, (0.0, 0.0)), None)
>>> order = [0]
>>> for _ in range(6):
...     order.append(w.target_after(order[-1]))
>>> order
[0, 1, 2, 1, 0, 1, 2]
"""

from __future__ import annotations

import math
from ..config.behavior import behavior_fields
from ..config.registry import BEHAVIORS
from ..config.schema import Field, ListOf, Mapping, Str, Vec
from .base import Behavior, MotionView, toward

__all__ = ["Waypoints"]

SCHEMA = Mapping({
    **behavior_fields(None, points=True),
    "points": Field(ListOf(Vec(2), min_len=1, max_len=10_000), doc="[[x, y], ...] m: where the centre goes, in order"),
    "mode": Field(Str(("loop", "pingpong", "once")), "loop", "after the last point: loop, pingpong or once"),
}, name="waypoints behavior")


@BEHAVIORS.register("waypoints", SCHEMA)
class Waypoints(Behavior):
    """Constant speed along a polyline of waypoints."""

    def __init__(self, params, agent, rng) -> None:
        super().__init__(params, agent, rng)
        self.points = [tuple(p) for p in params["points"]]
        self.mode = params.get("mode", "loop")
        self.index = 0          # the point it heads for
        self.step = 1           # +1 or -1 (pingpong on its way back)
        self.done = False

    def target_after(self, index: int) -> int:
        """The index of the point after ``index`` (advancing this behaviour's direction)."""
        n = len(self.points)
        if n == 1:
            return 0
        nxt = index + self.step
        if self.mode == "loop":
            return nxt % n
        if self.mode == "pingpong" and not 0 <= nxt < n:
            self.step = -self.step
            nxt = index + self.step
        return min(max(nxt, 0), n - 1)

    def decide(self, view: MotionView) -> tuple[float, float]:
        if self.done:
            return (0.0, 0.0)
        here = self.here(view)
        target = self.points[self.index]
        if math.hypot(target[0] - here[0], target[1] - here[1]) <= self.arrive:
            if self.mode == "once" and self.index == len(self.points) - 1:
                self.done = True
                return (0.0, 0.0)
            self.index = self.target_after(self.index)
            target = self.points[self.index]
        return toward(here, target, self.speed, self.period)
