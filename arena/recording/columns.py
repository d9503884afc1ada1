"""Column storage for the sensor log: append-only arrays of rows in chunks
(:class:`_Rows`) and one field of a sensor's readings (:class:`_Column`: numbers and
fixed-shape arrays as numpy rows, anything else as Python objects)."""

from __future__ import annotations

import bisect
from typing import Any, Iterator

import numpy as np

__all__: list[str] = []   # used by arena.recording.sensor_log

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
