"""The sensor log of a run (``record: {sensors: true}``).

A :class:`SensorLog` keeps every reading, column by column in growing numpy arrays (a
360-beam scan costs its 2,880 bytes of ranges and a few scalars, not 360 Python floats in a
dict, :mod:`.columns`); :class:`SensorRecords` reads it back as entries in the order the
readings were taken, building each entry only when it is read.
"""

from __future__ import annotations

import bisect
import heapq
from typing import Any, Iterator, Sequence

import numpy as np

from ..sensors.base import Sensor
from .columns import _Column, _Rows

__all__ = ["SensorLog", "SensorRecords"]


class _Stream:
    """The readings of one sensor of one robot: sequence numbers, times and field columns."""

    def __init__(self, robot: str, sensor: str, custom: bool) -> None:
        self.robot, self.sensor, self.custom = robot, sensor, custom
        self.seq = _Rows((), np.int64)
        self.t = _Rows((), np.float64)
        self.keys: tuple[str, ...] | None = None     # None: each reading is one value
        self.columns: list[_Column] = []
        self.n = 0

    def add(self, seq: int, t: float, data: Any) -> None:
        keys = tuple(data) if type(data) is dict and all(type(k) is str for k in data) else None
        if self.n == 0:
            self.keys = keys
            self.columns = ([_Column(data[k]) for k in keys] if keys is not None else [_Column(data)])
        elif keys != self.keys:   # the fields changed: keep whole readings from now on
            whole = _Column(None)
            whole.objects = [self.get(i)["reading"] for i in range(self.n)]
            self.keys, self.columns = None, [whole]
        if self.keys is not None:
            for column, key in zip(self.columns, self.keys):
                column.append(data[key])
        else:
            self.columns[0].append(data)
        self.seq.append(seq)
        self.t.append(t)
        self.n += 1

    def _entry(self, t: float, values: list[Any]) -> dict[str, Any]:
        reading = dict(zip(self.keys, values)) if self.keys is not None else values[0]
        return {"t": t, "robot": self.robot, "sensor": self.sensor, "reading": reading}

    def get(self, i: int) -> dict[str, Any]:
        return self._entry(float(self.t.get(i)), [c.get(i) for c in self.columns])

    def entries(self, n: int) -> Iterator[tuple[int, dict[str, Any]]]:
        """``(sequence number, entry)`` of the first ``n`` readings."""
        columns = [c.values(n) for c in self.columns]
        for seq, t, *values in zip(self.seq.rows(n), self.t.rows(n), *columns):
            yield int(seq), self._entry(float(t), values)


class SensorRecords(Sequence):
    """The sensor log of a run as a read-only sequence of entries ``{"t", "robot", "sensor",
    "reading"}`` in the order the readings were taken (``reading`` in its
    :meth:`~arena.sensors.base.Sensor.record` form). Entries are built when read; the
    numbers stay in the log's arrays."""

    def __init__(self, streams: list[_Stream]) -> None:
        self._streams = [(s, s.n) for s in streams]
        self._len = sum(n for _, n in self._streams)

    def __len__(self) -> int:
        return self._len

    def __iter__(self) -> Iterator[dict[str, Any]]:
        merged = heapq.merge(*(s.entries(n) for s, n in self._streams), key=lambda item: item[0])
        for _, entry in merged:
            yield entry

    def __getitem__(self, i: Any) -> Any:
        if isinstance(i, slice):
            return list(self)[i]
        i = range(self._len)[i]   # negative indices, IndexError
        for stream, n in self._streams:   # readings are numbered 0, 1, ... in the order taken
            k = bisect.bisect_left(_SeqView(stream.seq, n), i)
            if k < n and stream.seq.get(k) == i:
                return stream.get(k)
        raise IndexError(i)  # pragma: no cover - numbers are contiguous

    def __eq__(self, other: object) -> bool:
        if isinstance(other, (list, tuple, SensorRecords)):
            return len(self) == len(other) and all(a == b for a, b in zip(self, other))
        return NotImplemented

    def __repr__(self) -> str:
        return f"<SensorRecords: {self._len} readings from {len(self._streams)} sensors>"


class _SeqView:
    """``stream.seq`` as a sorted sequence for :mod:`bisect`."""

    def __init__(self, rows: _Rows, n: int) -> None:
        self.rows, self.n = rows, n

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i: int) -> int:
        return int(self.rows.get(i))


class SensorLog:
    """Every reading of a run, appended as it is sampled (``record: {sensors: true}``).

    >>> from arena.sensors.base import Sensor
    >>> from arena.sensors.readings import GPSFix
    >>> gps = Sensor("gps", {}, None)
    >>> log = SensorLog()
    >>> gps.reading = GPSFix(1.0, 2.0, True); log.add("r1", gps, 0.0)
    >>> gps.reading = GPSFix(1.5, 2.0, False); log.add("r1", gps, 0.1)
    >>> [e["reading"]["x"] for e in log.snapshot()], log.snapshot()[1]["t"]
    ([1.0, 1.5], 0.1)
    """

    def __init__(self) -> None:
        self._streams: dict[int, tuple[Any, _Stream]] = {}   # id(sensor) -> (sensor, its stream)
        self._order: list[_Stream] = []
        self._seq = 0

    def add(self, robot: str, sensor: Any, t: float) -> None:
        """Log ``sensor.reading`` (of ``robot``, a name) at time ``t``."""
        known = self._streams.get(id(sensor))
        if known is None:
            custom = type(sensor).record is not Sensor.record   # an own JSON form: log that
            stream = _Stream(robot, sensor.name, custom)
            self._streams[id(sensor)] = (sensor, stream)   # holding the sensor keeps its id unique
            self._order.append(stream)
        else:
            stream = known[1]
        data = sensor.record(sensor.reading) if stream.custom else sensor.fields(sensor.reading)
        stream.add(self._seq, t, data)
        self._seq += 1

    def __len__(self) -> int:
        return self._seq

    def snapshot(self) -> SensorRecords:
        """The entries logged so far (later readings do not appear in it)."""
        return SensorRecords(list(self._order))
