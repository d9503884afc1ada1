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
