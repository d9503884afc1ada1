"""The mechanism every range sensor (lidar, sonar, IR) shares: :class:`RangeSensor`.

A range sensor casts rays from its mount, adds its own seeded noise and applies its range
limits; the sensing frame reads all the range sensors due in a step in groups, with one
batched cast and the noise and limits of a whole group at once (see the class).
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from .base import Sensor
from .noise import apply_range_noise_rows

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
    vectorised :meth:`measure_rows`.
    """

    #: rays cast per sample, and ranges in a reading (set by each subclass)
    ray_count: int = 1
    range_count: int = 1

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
        or ``(S * R, 2)`` (one per ray), directions ``(S * R, 2)``."""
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
        of :meth:`rays_of`'s rays, ``ray_count`` rows a sensor)."""
        ranges = cls.finish_rows(sensors, cls.measure_rows(sensors, hits))
        return [sensor.make_reading(row) for sensor, row in zip(sensors, ranges)]

    @classmethod
    def measure_rows(cls, sensors: Sequence["RangeSensor"], hits: Any) -> np.ndarray:
        """``(S, K)`` noiseless ranges, a row per sensor (default: each sensor's :meth:`measure`)."""
        rays = sensors[0].ray_count
        return np.stack([sensor.measure(type(hits)(*(f[k * rays:(k + 1) * rays] for f in hits)))
                         for k, sensor in enumerate(sensors)])

    @classmethod
    def finish_rows(cls, sensors: Sequence["RangeSensor"], ranges: np.ndarray) -> np.ndarray:
        """Noise (each sensor's own, from its own generator), then :meth:`limit_rows`, of
        every row at once; a new array."""
        out = apply_range_noise_rows(np.array(ranges, dtype=np.float64), [s.noise for s in sensors],
                                     [s.rng for s in sensors])
        return cls.limit_rows(sensors, out)

    @classmethod
    def limit_rows(cls, sensors: Sequence["RangeSensor"], out: np.ndarray) -> np.ndarray:
        """In place: hits nearer than ``range_min`` read ``range_min``; beyond ``range_max``
        read ``inf``."""
        lo = np.array([s.range_min for s in sensors])[:, None]
        hi = np.array([s.range_max for s in sensors])[:, None]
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
