"""Groups of range sensors read together (see :class:`~arena.sensors.range.RangeSensor`).

The sensing frame reads the range sensors due in a step in groups of one class and ray count;
the same groups come back step after step, so what is fixed about a group's sensors
(robot indices, mounts, beam layouts) is computed once per group.

>>> group = SensorGroup(["a", "b"])
>>> fixed(group, "upper", lambda: [s.upper() for s in group])
['A', 'B']
>>> fixed(group, "upper", lambda: None)          # computed once
['A', 'B']
"""

from __future__ import annotations

from typing import Any, Callable, Sequence

__all__ = ["SensorGroup", "fixed"]


class SensorGroup(tuple):
    """Range sensors of one ``batch_key`` that are read together step after step (a tuple),
    with what is fixed about them (indices, mounts, beam layouts) computed once: see
    :func:`fixed`."""

    _fixed: dict[str, Any]

    def __new__(cls, sensors: Sequence[Any]) -> "SensorGroup":
        group = super().__new__(cls, sensors)
        group._fixed = {}
        return group


def fixed(sensors: Sequence[Any], name: str, make: Callable[[], Any]) -> Any:
    """``make()``, computed once per :class:`SensorGroup` (every time for a plain sequence)."""
    store = getattr(sensors, "_fixed", None)
    if store is None:
        return make()
    if name not in store:
        store[name] = make()
    return store[name]
