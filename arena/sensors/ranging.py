"""The mechanism every range sensor (lidar, sonar, IR) shares: :class:`RangeSensor`.

A range sensor casts rays from its mount, adds its own seeded noise and applies its range
limits; the sensing frame reads all the range sensors due in a step in groups, with one
batched cast and the noise and limits of a whole group at once (see the class).
"""

from __future__ import annotations

from typing import Any, ClassVar, Sequence

import numpy as np

from .base import Sensor
from .group import fixed
from .noise import apply_range_noise_rows
from .raycast.kernels import HAVE_NUMBA

if HAVE_NUMBA:
    from .raycast.kernels import _nb_limit_rows

__all__ = ["RangeSensor"]


class RangeSensor(Sensor):
    """Shared mechanism: cast rays from the mount, add noise, apply the range limits.

    Range sensors are read in groups: the :class:`~arena.sensors.frame.SensingFrame` takes
    the range sensors due in a step, groups them by :meth:`batch_key` (class and rays per
    sample), gets each group's rays from :meth:`rays_of`, casts them in one batched call
    and turns the hits into readings with :meth:`readings_of`: the raw ranges of every
    sensor (:meth:`measure_rows`), their noise and range limits all at once
    (:meth:`finish_rows`), one reading each (:meth:`make_reading`). A sensor sampled alone is a
    group of one, so its reading is bit for bit the same either way. A subclass gives
    ``ray_count`` and ``range_count``, :meth:`rays`, :meth:`make_reading` and either :meth:`measure` or a
    vectorised :meth:`measure_rows`; one whose :meth:`rays_of` gives a
    :class:`~arena.sensors.raycast.Beams` table has its rays built inside the compiled
    kernel, and one that reads only the ranges of its hits sets ``hit_detail = False``.
    """

    #: rays cast per sample, and ranges in a reading (set by each subclass)
    ray_count: int = 1
    range_count: int = 1
    #: :meth:`measure` reads more of the hits than their ranges (points, normals, kinds, ids)
    hit_detail: ClassVar[bool] = True

    def __init__(self, name: str, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(name, params, rng)
        self.range_min, self.range_max = (float(v) for v in params["range"])
        self.noise = params["noise"]

    def rays(self, frame: Any) -> tuple[np.ndarray, np.ndarray]:
        """``(origins, directions)`` of this sample's rays in the world: one ``(2,)`` origin
        or one per ray, ``(R, 2)`` directions."""
        raise NotImplementedError

    def batch_key(self) -> tuple[Any, ...]:
        """Sensors with equal keys are cast and finished together."""
        return (type(self), self.ray_count, self.range_count)

    def sample(self, frame: Any) -> Any:
        return frame.reading(self)

    # the group mechanism (the frame calls these with sensors of one batch_key) ----------------
    @classmethod
    def rays_of(cls, sensors: Sequence["RangeSensor"], frame: Any) -> tuple[np.ndarray, np.ndarray]:
        """The rays of every sensor, sensor after sensor: origins ``(S, 2)`` (one per sensor)
        or ``(S * R, 2)`` (one per ray), directions ``(S * R, 2)`` or a
        :class:`~arena.sensors.raycast.Beams` table turned by each sensor's heading."""
        parts = [sensor.rays(frame) for sensor in sensors]
        origins = [np.reshape(o, (-1, 2)) for o, _ in parts]
        directions = np.concatenate([d for _, d in parts])
        if all(len(o) == 1 for o in origins):
            return np.concatenate(origins), directions
        rays = sensors[0].ray_count
        return np.concatenate([np.broadcast_to(o, (rays, 2)) for o in origins]), directions

    @classmethod
    def readings_of(cls, sensors: Sequence["RangeSensor"], hits: Any) -> list[Any]:
        """Each sensor's reading from ``hits`` (:class:`~arena.sensors.raycast.RayHits`
        of :meth:`rays_of`'s rays, ``ray_count`` rows a sensor; its ranges may be overwritten)."""
        ranges = cls.finish_rows(sensors, cls.measure_rows(sensors, hits), copy=False)
        return [sensor.make_reading(row) for sensor, row in zip(sensors, ranges)]

    @classmethod
    def measure_rows(cls, sensors: Sequence["RangeSensor"], hits: Any) -> np.ndarray:
        """``(S, K)`` noiseless ranges, a row per sensor (default: each sensor's :meth:`measure`;
        the hits' ranges as they are when the class keeps :class:`RangeSensor`'s)."""
        if cls.measure is RangeSensor.measure:
            return hits.ranges.reshape(len(sensors), -1)
        rays = sensors[0].ray_count
        return np.stack([sensor.measure(type(hits)(*(None if f is None else f[k * rays:(k + 1) * rays] for f in hits)))
                         for k, sensor in enumerate(sensors)])

    @classmethod
    def finish_rows(cls, sensors: Sequence["RangeSensor"], ranges: np.ndarray, copy: bool = True) -> np.ndarray:
        """Noise (each sensor's own, from its own generator), then :meth:`limit_rows`, of
        every row at once; a new array (``copy=False``: in ``ranges`` itself when it is a
        float64 array)."""
        out = np.array(ranges, dtype=np.float64) if copy else np.asarray(ranges, dtype=np.float64)
        out = apply_range_noise_rows(out, [s.noise for s in sensors], [s.rng for s in sensors])
        return cls.limit_rows(sensors, out)

    @classmethod
    def limit_rows(cls, sensors: Sequence["RangeSensor"], out: np.ndarray) -> np.ndarray:
        """In place: hits nearer than ``range_min`` read ``range_min``; beyond ``range_max``
        read ``inf``."""
        lo, hi = fixed(sensors, "limits", lambda: (np.array([s.range_min for s in sensors]),
                                                   np.array([s.range_max for s in sensors])))
        if HAVE_NUMBA and out.ndim == 2 and out.flags.c_contiguous:
            _nb_limit_rows(out, lo, hi)     # the same, one pass without temporaries
            return out
        lo, hi = lo[:, None], hi[:, None]
        np.maximum(out, lo, out=out, where=np.isfinite(out))
        out[out > hi] = np.inf
        return out

    # one sensor --------------------------------------------------------------------------------
    def measure(self, hits: Any) -> np.ndarray:
        """This sensor's noiseless ranges from its rays' hits."""
        return hits.ranges

    def make_reading(self, ranges: np.ndarray) -> Any:
        """The reading of finished (noisy, limited) ``ranges``."""
        raise NotImplementedError

    def finish(self, ranges: np.ndarray) -> np.ndarray:
        """Noise, then limits, of one sample's ranges (:meth:`finish_rows` of one row)."""
        return type(self).finish_rows([self], np.reshape(ranges, (1, -1)))[0]
