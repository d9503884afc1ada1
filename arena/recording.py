"""Trajectories, sensor logs, events and the :class:`RunResult` of a run (DESIGN §5 JSON layout).

A :class:`Trajectory` keeps at most ``max_points`` samples: when full it drops every
other sample and halves its sampling rate, so memory stays flat over any run length.
A :class:`SensorLog` (``record: {sensors: true}``) keeps every reading, column by column
in growing numpy arrays (a 360-beam scan costs its 2,880 bytes of ranges and a few scalars,
not 360 Python floats in a dict), and :meth:`RunResult.to_json` streams it to the file
entry by entry, so neither recording nor writing holds the log as Python objects.

>>> tr = Trajectory(max_points=4, every=1)
>>> for k in range(9):
...     tr.maybe_add(k, (float(k), 0.0, 0.0, 0.0))
>>> tr.array()[:, 0].tolist()
[0.0, 4.0, 8.0]
"""

from __future__ import annotations

import bisect
import csv
import heapq
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator, Sequence

import numpy as np

from .geometry import wrap_angle
from .sensors.base import Sensor

__all__ = ["Trajectory", "SensorLog", "SensorRecords", "RobotResult", "RunResult"]


class Trajectory:
    """A bounded, decimating record of ``(t, x, y, theta, ...)`` rows."""

    def __init__(self, max_points: int, every: int, columns: int = 4) -> None:
        self.max_points = max_points
        self.every = max(1, every)
        self._data = np.empty((max_points, columns))
        self._n = 0

    def maybe_add(self, step: int, row: tuple[float, ...]) -> None:
        if step % self.every:
            return
        if self._n == self.max_points:
            kept = self._data[: self._n : 2].copy()
            self._n = len(kept)
            self._data[: self._n] = kept
            self.every *= 2
            if step % self.every:
                return
        self._data[self._n] = row
        self._n += 1

    def array(self) -> np.ndarray:
        return self._data[: self._n].copy()

    def __len__(self) -> int:
        return self._n


# --------------------------------------------------------------------------------------------
# sensor log
# --------------------------------------------------------------------------------------------

_CHUNK_BYTES = 1 << 20   # a column grows in chunks of up to ~1 MiB (the first ones smaller)


class _Rows:
    """An append-only array of rows of one shape and dtype, stored in chunks that double
    in size (16 rows, 32, ...) up to ~1 MiB, so appending never copies what is stored."""

    def __init__(self, shape: tuple[int, ...], dtype: Any) -> None:
        self.shape, self.dtype = shape, np.dtype(dtype)
        row_bytes = max(1, int(np.prod(shape, dtype=np.int64))) * self.dtype.itemsize
        self._cap = int(max(16, min(65536, _CHUNK_BYTES // row_bytes)))
        self.chunks: list[np.ndarray] = []
        self.starts: list[int] = []
        self.n = 0
        self._room = 0

    def append(self, value: Any) -> None:
        if self._room == 0:
            size = min(self._cap, max(16, self.n))
            self.chunks.append(np.empty((size, *self.shape), dtype=self.dtype))
            self.starts.append(self.n)
            self._room = size
        chunk = self.chunks[-1]
        chunk[len(chunk) - self._room] = value
        self._room -= 1
        self.n += 1

    def get(self, i: int) -> Any:
        k = bisect.bisect_right(self.starts, i) - 1
        return self.chunks[k][i - self.starts[k]]

    def rows(self, n: int) -> Iterator[Any]:
        """The first ``n`` rows, in order."""
        for start, chunk in zip(self.starts, self.chunks):
            if start >= n:
                return
            yield from chunk[: n - start]


def _plain(a: Any, b: Any) -> bool:
    """``a`` and ``b`` are the same plain value (same exact type, equal)."""
    return type(a) is type(b) and type(a) in (str, bool, int, float, type(None)) and a == b


class _Column:
    """One field of a sensor's readings: numbers and fixed-shape arrays in :class:`_Rows`,
    anything else as Python objects (a repeated tuple is stored once and referenced)."""

    def __init__(self, value: Any) -> None:
        self.kind, self.rows = self._kind(value)
        self.objects: list[Any] = []

    @staticmethod
    def _kind(value: Any) -> tuple[str, _Rows | None]:
        if isinstance(value, np.ndarray) and value.dtype.kind in "biuf":
            return "array", _Rows(value.shape, value.dtype)
        if isinstance(value, (bool, np.bool_)):
            return "bool", _Rows((), np.bool_)
        if isinstance(value, (float, np.floating)):
            return "float", _Rows((), np.float64)
        if isinstance(value, (int, np.integer)) and -2 ** 63 <= value < 2 ** 63:
            return "int", _Rows((), np.int64)
        return "object", None

    def _fits(self, value: Any) -> bool:
        kind = self.kind
        if kind == "array":
            return (isinstance(value, np.ndarray) and value.shape == self.rows.shape  # type: ignore[union-attr]
                    and value.dtype == self.rows.dtype)  # type: ignore[union-attr]
        if kind == "bool":
            return isinstance(value, (bool, np.bool_))
        if kind == "float":
            return isinstance(value, (float, np.floating)) and not isinstance(value, np.float16)
        if kind == "int":
            return (isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))
                    and -2 ** 63 <= value < 2 ** 63)
        return True

    def append(self, value: Any) -> None:
        if not self._fits(value):   # the field changed type or shape: keep it as objects from now on
            self.objects = [self._value(v) for v in self.rows.rows(self.rows.n)]  # type: ignore[union-attr]
            self.kind, self.rows = "object", None
        if self.rows is not None:
            self.rows.append(value)
            return
        if isinstance(value, np.ndarray):
            value = value.tolist()
        objects = self.objects
        if objects:
            last = objects[-1]
            if value is not last and type(value) is tuple and type(last) is tuple and len(value) == len(last) \
                    and all(_plain(a, b) for a, b in zip(value, last)):
                value = last
        objects.append(value)

    def _value(self, row: Any) -> Any:
        return row.tolist()   # arrays to lists, numpy scalars to Python's, as ``Sensor.record`` does

    def values(self, n: int) -> Iterator[Any]:
        if self.rows is None:
            yield from self.objects[:n]
        else:
            for row in self.rows.rows(n):
                yield row.tolist()

    def get(self, i: int) -> Any:
        return self.objects[i] if self.rows is None else self.rows.get(i).tolist()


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


@dataclass
class RobotResult:
    status: str
    time_to_goal: float | None
    path_length: float
    collisions: int
    final_pose: tuple[float, float, float]
    trajectory: np.ndarray = field(repr=False)
    reason: str = ""
    error: str | None = None
    score: float | None = None
    #: names of the trajectory's columns: t, x, y, theta, then the drive's ``state_columns``
    trajectory_columns: tuple[str, ...] = ("t", "x", "y", "theta")
    #: a robot with several goals: ``((x, y), time reached or None)`` per goal, in order
    goals: tuple[tuple[tuple[float, float], float | None], ...] = ()
    #: steps on which some limit cut the robot's command (:mod:`arena.drives.limits`) ...
    clipped_steps: int = 0
    #: ... each limit that acted: ``{limit: {"steps", "excess", "unit"}}`` (its largest excess)
    max_excess: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: the steps the robot's drive ran
    driven_steps: int = 0

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "status": self.status,
            "time_to_goal": self.time_to_goal,
            "path_length": self.path_length,
            "collisions": self.collisions,
            "final_pose": list(self.final_pose),
        }
        if self.reason:
            out["reason"] = self.reason
        if self.error:
            out["error"] = self.error
        if self.score is not None:
            out["score"] = self.score
        if self.goals:
            out["goals"] = [{"goal": [float(g[0]), float(g[1])], "t": t} for g, t in self.goals]
        if self.clipped_steps:   # like reason and error: written when there is something to say
            out["clipped_steps"] = self.clipped_steps
            out["driven_steps"] = self.driven_steps
            out["max_excess"] = {k: dict(v) for k, v in self.max_excess.items()}
        return out

    def clipped_text(self) -> str:
        """``-``, or the share of limited steps and the limit that acted most (for tables)."""
        if not self.clipped_steps:
            return "-"
        name, worst = max(self.max_excess.items(), key=lambda kv: kv[1]["steps"])
        share = 100.0 * self.clipped_steps / max(self.driven_steps, 1)
        return f"{share:.1f} % {name} +{worst['excess']:.3g} {worst['unit']}"


@dataclass
class RunResult:
    """Outcome of one run. ``to_json`` writes DESIGN §5's layout; ``wall_time`` is the only
    field that differs between two runs of the same scenario and seed."""

    scenario: str
    seed: int
    sim_time: float
    wall_time: float
    steps: int
    robots: dict[str, RobotResult]
    events: list[dict[str, Any]]
    scores: dict[str, float]
    ranking: list[str] = field(default_factory=list)
    #: record: {sensors: true}: every reading (a :class:`SensorRecords`, or a list of entries)
    sensors: Sequence[dict[str, Any]] = field(default_factory=list)
    #: robot name -> its deviation from a reference curve (``arena run --reference``;
    #: :meth:`arena.report.Reference.deviation`): file, max_deviation, mean_deviation [m], ...
    reference: dict[str, dict[str, Any]] = field(default_factory=dict)

    def to_dict(self, wall_time: bool = True) -> dict[str, Any]:
        """The result as plain data (the sensor log, if any, as a list of entries)."""
        return self._dict(wall_time, list(self.sensors))

    def _dict(self, wall_time: bool, sensors: Any) -> dict[str, Any]:
        out: dict[str, Any] = {
            "scenario": self.scenario,
            "seed": self.seed,
            "sim_time": self.sim_time,
            "steps": self.steps,
            "robots": {name: r.to_dict() for name, r in self.robots.items()},
            "events": self.events,
            "scores": self.scores,
        }
        if self.ranking:
            out["ranking"] = self.ranking
        if self.sensors:
            out["sensors"] = sensors
        if self.reference:
            out["reference"] = self.reference
        if wall_time:
            out["wall_time"] = self.wall_time
        return out

    def to_json(self, path: str | Path, trajectories: bool = True) -> Path:
        """Write the result; trajectories go to ``<stem>.trajectories.csv`` beside it."""
        path = Path(path)
        # the sensor log is streamed in place of a marker: the same text as json.dumps of
        # the whole result, without the whole log as Python objects
        marker = "\x00sensors\x00"
        data = self._dict(True, marker)
        if trajectories:
            traj_path = path.with_name(path.stem + ".trajectories.csv")
            self.trajectories_to_csv(traj_path)
            for name in data["robots"]:
                data["robots"][name]["trajectory_file"] = traj_path.name
        text = json.dumps(_finite(data), indent=1)
        if "sensors" not in data:
            path.write_text(text + "\n")
            return path
        head, tail = text.split(json.dumps(marker), 1)
        with open(path, "w") as fh:
            fh.write(head + "[")
            sep = "\n  "
            for entry in self.sensors:   # one level deeper than the top-level keys (indent 1)
                fh.write(sep + json.dumps(_finite(entry), indent=1).replace("\n", "\n  "))
                sep = ",\n  "
            fh.write("\n ]" + tail + "\n")
        return path

    def trajectories_to_csv(self, path: str | Path) -> None:
        with open(path, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(["robot", "t", "x", "y", "theta"])
            for name, r in self.robots.items():
                for row in r.trajectory:
                    writer.writerow([name, *(repr(float(v)) for v in row[:4])])

    def summary_rows(self) -> list[tuple[str, ...]]:
        """One row per robot for the run summary: status, time to goal, path length, collisions
        and final pose, its heading wrapped to (-180°, 180°] (``final_pose`` keeps the heading
        as integrated, turns included)."""
        rows = []
        for name, r in self.robots.items():
            ttg = "-" if r.time_to_goal is None else f"{r.time_to_goal:.2f}"
            rows.append((name, r.status, ttg, f"{r.path_length:.2f}", str(r.collisions),
                         "({:.2f}, {:.2f}, {:.0f}°)".format(r.final_pose[0], r.final_pose[1],
                                                            math.degrees(wrap_angle(r.final_pose[2]))),
                         r.clipped_text()))

        return rows


def _finite(obj: Any) -> Any:
    """JSON has no inf/nan: write them as strings so the file stays standard JSON."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return str(obj)
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _finite(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    return obj
