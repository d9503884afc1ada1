"""What controllers see: one robot's :class:`Observation`, and the :class:`Observations` of
many robots given to one batched controller call (:meth:`arena.Controller.step_many`).

>>> obs = Observation(1.5, (2.0, 0.0), {"bump": (False,)}, "r1")
>>> many = Observations(1.5, ("r1",), lambda k: obs, goals=[(2.0, 0.0)])
>>> len(many), many[0] is obs, many.goals.tolist(), many.names
(1, True, [[2.0, 0.0]], ('r1',))
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Any, Callable, Iterator, overload

import numpy as np

__all__ = ["Observation", "Observations"]

#: references to an object (CPython counts them); elsewhere nothing can tell, so every
#: observation counts as kept by its controller and is completed after the call
refcount: Callable[[object], int] = getattr(sys, "getrefcount", lambda obj: 1 << 30)


class Observation:
    """What a controller sees at one step: time, goal, its sensors' latest readings by
    sensor name (``obs["lidar"]``) and its drive's state (``obs.drive``: wheel speeds,
    steering angles, ...).

    The simulation builds it lazily (:meth:`lazy`): the readings dict and the drive state
    are made when the controller first reads them, so a controller that reads neither (or
    is not called this step) costs nothing for them; both are the values of the moment
    the observation was made.

    >>> obs = Observation(1.5, (2.0, 0.0), {"bump": (False,)}, "r1")
    >>> obs["bump"], "lidar" in obs, obs.drive
    ((False,), False, {})
    """

    __slots__ = ("t", "goal", "robot", "_readings", "_drive", "_sensors", "_source")

    def __init__(self, t: float, goal: tuple[float, float] | None, readings: dict[str, Any], robot: str,
                 drive: dict[str, Any] | None = None) -> None:
        self.t, self.goal, self.robot = t, goal, robot
        self._readings: dict[str, Any] | None = readings
        self._drive: dict[str, Any] | None = drive if drive is not None else {}
        self._sensors = self._source = None

    @classmethod
    def lazy(cls, t: float, goal: tuple[float, float] | None, robot: str, sensors: Any, drive: Any) -> "Observation":
        """An observation whose readings (``{s.name: s.reading for s in sensors}``) and drive
        state (``drive.state()``) are built on first access. The caller guarantees that
        neither changes while the observation can be read, or calls :meth:`freeze` first."""
        obs = cls.__new__(cls)
        obs.t, obs.goal, obs.robot = t, goal, robot
        obs._readings = obs._drive = None
        obs._sensors, obs._source = sensors, drive
        return obs

    @property
    def readings(self) -> dict[str, Any]:
        """Sensor name -> its latest reading."""
        readings = self._readings
        if readings is None:
            readings = self._readings = {s.name: s.reading for s in self._sensors}
        return readings

    @readings.setter
    def readings(self, value: dict[str, Any]) -> None:
        self._readings = value

    @property
    def drive(self) -> dict[str, Any]:
        """The drive's state (``wheel_speeds``, ``twist_feasible``, ``slip`` and the drive's own)."""
        drive = self._drive
        if drive is None:
            drive = self._drive = self._source.state()
        return drive

    @drive.setter
    def drive(self, value: dict[str, Any]) -> None:
        self._drive = value

    def freeze(self) -> None:
        """Build what is still lazy now (the observation outlives the moment it shows)."""
        self.readings, self.drive   # each property builds its part once

    def __getitem__(self, name: str) -> Any:
        readings = self._readings if self._readings is not None else self.readings
        try:
            return readings[name]
        except KeyError:
            raise KeyError(f"no sensor named {name!r}; available: {', '.join(readings)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.readings

    def get(self, name: str, default: Any = None) -> Any:
        return self.readings.get(name, default)

    def __repr__(self) -> str:
        return f"Observation(t={self.t:.3f}, goal={self.goal}, sensors={list(self.readings)})"


class Observations(Sequence):
    """The observations of the robots of one batched controller call, in robot order: item
    ``k`` is robot ``k``'s :class:`Observation` (made when it is first read, so a batched
    controller that reads none costs nothing for them), with array views of the whole batch.

    Attributes:
        t: the simulation time [s] (every robot's ``obs.t``).
        names: the robots' names.
        goals: the robots' current goals, an ``(n, 2)`` array (``nan`` for a robot without
            one): the same values as ``obs.goal`` of each item.

    An observation (or the whole batch) a controller keeps beyond the call keeps the values
    of the step it was made in, as one given to ``step`` does.
    """

    __slots__ = ("t", "names", "_goals", "_make", "_made", "_n")

    def __init__(self, t: float, names: Sequence[str], make: Callable[[int], Observation],
                 goals: Any = None) -> None:
        """``make(k)``: robot ``k``'s observation (called once per item read); ``goals``:
        the goals array, or a function giving it (called when first read)."""
        self.t, self.names, self._goals = t, names, goals
        self._make = make
        self._n = len(names)
        self._made: dict[int, Observation] = {}   # the items read so far, by position

    @property
    def goals(self) -> np.ndarray:
        """The robots' current goals, ``(n, 2)`` (``nan``: no goal)."""
        goals = self._goals
        if goals is None or callable(goals):
            goals = np.full((self._n, 2), np.nan) if goals is None else goals()
            self._goals = goals = np.asarray(goals, dtype=float).reshape(self._n, 2)
        elif not isinstance(goals, np.ndarray):
            self._goals = goals = np.asarray(goals, dtype=float).reshape(self._n, 2)
        return goals

    def __len__(self) -> int:
        return self._n

    @overload
    def __getitem__(self, k: int) -> Observation: ...

    @overload
    def __getitem__(self, k: slice) -> list[Observation]: ...

    def __getitem__(self, k: int | slice) -> Observation | list[Observation]:
        if isinstance(k, slice):
            return [self[i] for i in range(*k.indices(self._n))]
        obs = self._made.get(k)
        if obs is None:
            k = range(self._n)[k]   # a negative index as a list takes it; IndexError past the end
            obs = self._made.get(k)
            if obs is None:
                obs = self._made[k] = self._make(k)
        return obs

    def __iter__(self) -> Iterator[Observation]:
        for k in range(self._n):
            yield self[k]

    def freeze(self) -> None:
        """Make and complete every item now (the batch outlives the step it shows)."""
        self.goals   # noqa: B018 - made now, from this step's values
        for obs in self:
            obs.freeze()

    def __repr__(self) -> str:
        return f"Observations(t={self.t:.3f}, robots={len(self)})"
