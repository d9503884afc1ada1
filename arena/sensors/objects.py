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
        self._objects: list[int] | None = None   # indices in world.movables
        self._robots: list[int] = []              # robot indices

    def _select(self, frame) -> None:
        tags = self.params.get("tags")
        movables = frame.world.movables
        self._objects = [i for i, m in enumerate(movables) if tags is None or m.tag in tags]
        self._robots = ([i for i in range(len(frame.robot_names)) if i != self.index]
                        if self.params.get("robots", True) else [])
        self._names = (tuple(movables[i].name for i in self._objects)
                       + tuple(frame.robot_names[i] for i in self._robots))
        self._kinds = ("object",) * len(self._objects) + ("robot",) * len(self._robots)
        self._tags = (tuple(movables[i].tag for i in self._objects)
                      + tuple(frame.robot_teams[i] for i in self._robots))

    def sample(self, frame) -> Objects:
        if self._objects is None:
            self._select(frame)
        objects = frame.movable_poses if self._objects else ()
        rows = [objects[i] for i in self._objects] + [frame.poses[i] for i in self._robots]
        poses = np.array(rows, dtype=np.float64).reshape(-1, 3)
        return Objects(self._names, self._kinds, self._tags, poses)
