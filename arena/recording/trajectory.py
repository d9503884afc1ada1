"""The trajectory of a robot: a bounded, decimating record of pose rows.

A :class:`Trajectory` keeps at most ``max_points`` samples: when full it drops every
other sample and halves its sampling rate, so memory stays flat over any run length.

>>> tr = Trajectory(max_points=4, every=1)
>>> for k in range(9):
...     tr.maybe_add(k, (float(k), 0.0, 0.0, 0.0))
>>> tr.array()[:, 0].tolist()
[0.0, 4.0, 8.0]
"""

from __future__ import annotations

import numpy as np

__all__ = ["Trajectory"]


class Trajectory:
    """A bounded, decimating record of ``(t, x, y, theta, ...)`` rows.

    Rows are gathered in a list and copied into the array :data:`CHUNK` at a time: one
    numpy row assignment costs as much as the rest of a simulation step of one robot, one
    per :data:`CHUNK` rows does not. The array and the rows it holds are those of copying
    each row as it comes.
    """

    #: rows gathered before they are copied into the array together
    CHUNK = 64

    def __init__(self, max_points: int, every: int, columns: int = 4) -> None:
        self.max_points = max_points
        self.every = max(1, every)
        self._data = np.empty((max_points, columns))
        self._n = 0                                  # rows in the array
        self._rows: list[tuple[float, ...]] = []     # rows after those, not copied yet

    def maybe_add(self, step: int, row: tuple[float, ...]) -> None:
        if step % self.every:
            return
        rows = self._rows
        if self._n + len(rows) == self.max_points:
            self._flush()
            kept = self._data[: self._n : 2].copy()
            self._n = len(kept)
            self._data[: self._n] = kept
            self.every *= 2
            if step % self.every:
                return
            rows = self._rows
        rows.append(row)
        if len(rows) == self.CHUNK:
            self._flush()

    def _flush(self) -> None:
        """Copy the gathered rows into the array."""
        rows = self._rows
        if rows:
            n = self._n
            self._data[n : n + len(rows)] = rows
            self._n = n + len(rows)
            self._rows = []

    def array(self) -> np.ndarray:
        self._flush()
        return self._data[: self._n].copy()

    def __len__(self) -> int:
        return self._n + len(self._rows)


class TrajectoryBatch:
    """The trajectories of many robots sampled together, as arrays.

    Every robot of a run is sampled at the same steps, so their :class:`Trajectory` records
    fill, thin and slow down together: one batch holds them all (the time once per sample,
    the poses of all robots as one row, the drive-state columns of the robots that have
    them) and :meth:`track` gives each robot's record with a :class:`Trajectory`'s reading
    interface and the very values it would hold.

    >>> batch = TrajectoryBatch(max_points=4, every=1, columns=[4, 5])
    >>> for k in range(9):
    ...     batch.add(k, float(k), np.array([k, -k]), np.zeros(2), np.zeros(2), [(1, (0.5 * k,))])
    >>> batch.track(1).array()[:, [0, 1, 4]].tolist()
    [[0.0, 0.0, 0.0], [4.0, -4.0, 2.0], [8.0, -8.0, 4.0]]
    """

    def __init__(self, max_points: int, every: int, columns: list[int]) -> None:
        self.max_points = max_points
        self.every = max(1, every)
        self._t = np.empty(max_points)
        self._pose = np.empty((max_points, len(columns), 3))
        #: robot index -> its drive-state columns (robots with more than t, x, y, theta)
        self._extra = {i: np.empty((max_points, c - 4)) for i, c in enumerate(columns) if c > 4}
        self._n = 0

    def add(self, step: int, t: float, x: np.ndarray, y: np.ndarray, theta: np.ndarray,
            extra: list[tuple[int, tuple[float, ...]]]) -> None:
        """Sample every robot at ``step`` (when it is a sampling step): ``x, y, theta`` per
        robot; ``extra``: ``(robot index, drive-state row)`` of the robots with state columns."""
        if step % self.every:
            return
        n = self._n
        if n == self.max_points:
            self._t[: (n + 1) // 2] = self._t[:n:2].copy()
            self._pose[: (n + 1) // 2] = self._pose[:n:2].copy()
            for data in self._extra.values():
                data[: (n + 1) // 2] = data[:n:2].copy()
            self._n = n = (n + 1) // 2
            self.every *= 2
            if step % self.every:
                return
        self._t[n] = t
        pose = self._pose[n]
        pose[:, 0], pose[:, 1], pose[:, 2] = x, y, theta
        for i, row in extra:
            self._extra[i][n] = row
        self._n = n + 1

    def track(self, index: int) -> "Track":
        """Robot ``index``'s trajectory."""
        return Track(self, index)


class Track:
    """One robot's trajectory in a :class:`TrajectoryBatch` (read like a :class:`Trajectory`)."""

    def __init__(self, batch: TrajectoryBatch, index: int) -> None:
        self._batch, self._index = batch, index

    @property
    def max_points(self) -> int:
        return self._batch.max_points

    @property
    def every(self) -> int:
        return self._batch.every

    def array(self) -> np.ndarray:
        batch, n = self._batch, self._batch._n
        parts = [batch._t[:n, None], batch._pose[:n, self._index]]
        extra = batch._extra.get(self._index)
        if extra is not None:
            parts.append(extra[:n])
        return np.concatenate(parts, axis=1)

    def __len__(self) -> int:
        return self._batch._n
