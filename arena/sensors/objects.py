"""Game-provided ground-truth object sensor (``type: objects``).

Not a physical sensor: it reports the exact world poses of movable objects (optionally only
those with given tags) and of the other robots, like an overhead camera with perfect
tracking. Game controllers (:mod:`controllers.games`) use it so that pushing and chasing
can be written before the perception sensors exist; say so when comparing controllers.

YAML: ``{type: objects, tags: [puck], robots: true, rate: null}``; ``tags`` default all
movable objects, ``robots`` (default true) adds every other robot after the objects.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..config.schema import Bool, Field, ListOf, Mapping, Str
from ..config.registry import SENSORS
from .base import Sensor, common_fields

__all__ = ["ObjectsSensor", "Objects"]


class Objects(NamedTuple):
    """Ground-truth poses: row i of ``poses`` is ``(x, y, theta)`` of ``names[i]`` (world frame).

    ``kinds[i]`` is ``"object"`` or ``"robot"``; ``tags[i]`` the object's tag or the robot's
    team (or None). The order is fixed for the whole run: objects in file order, then robots.
    """

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    tags: tuple[str | None, ...]
    poses: np.ndarray

    def of_kind(self, kind: str, tag: str | None = None) -> list[int]:
        """Row indices of ``kind`` (and ``tag`` when given)."""
        return [i for i, (k, t) in enumerate(zip(self.kinds, self.tags))
                if k == kind and (tag is None or t == tag)]


SCHEMA = Mapping({
    **common_fields(None),
    "tags": Field(ListOf(Str()), None, "tags of movable objects to report; default all"),
    "robots": Field(Bool(), True, "also report every other robot"),
}, name="objects sensor")


@SENSORS.register("objects", SCHEMA)
class ObjectsSensor(Sensor):
    """Reading: :class:`Objects`, exact (no noise, no occlusion, unlimited range)."""

    def __init__(self, name, params, rng) -> None:
        super().__init__(name, params, rng)
        self._bodies: list | None = None

    def _select(self, sim) -> None:
        tags = self.params.get("tags")
        entries = [("object", m.name, m.tag, m.body) for m in sim.world.movables
                   if tags is None or m.tag in tags]
        if self.params.get("robots", True):
            entries += [("robot", r.name, r.team, r.body) for r in sim.robots if r is not self.robot]
        self._names = tuple(e[1] for e in entries)
        self._kinds = tuple(e[0] for e in entries)
        self._tags = tuple(e[2] for e in entries)
        self._bodies = [e[3] for e in entries]

    def sample(self, sim) -> Objects:
        if self._bodies is None:
            self._select(sim)
        poses = np.empty((len(self._bodies), 3))
        for i, body in enumerate(self._bodies):
            x, y = body.position
            poses[i] = (x, y, body.angle)
        return Objects(self._names, self._kinds, self._tags, poses)
