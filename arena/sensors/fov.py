"""A field-of-view object detector (``type: fov``): a camera that finds robots and objects.

Unlike the ``objects`` sensor (exact, unlimited, through walls) it reports only what it can
see: targets whose centre is within ``range`` and within ``fov_deg`` of the mount's
heading, and not hidden by walls or other bodies — three rays of the world's ray caster
(to the target's centre and to either side of it, at 80 % of its angular half-width) must
not all stop short of it. Targets are the other robots (``robots: true``) and the movable
and moving obstacles (only those with one of ``tags``, when given), in a fixed order:
objects in file order, then robots. Noise from the sensor's own seeded stream: Gaussian
errors on each detection's range and bearing, and a probability of missing a visible target.

YAML: ``{type: fov, range: 5, fov_deg: 90, robots: true, tags: null, noise: {range: 0,
bearing_deg: 0, miss: 0}, rate: 10}``.

>>> import arena
>>> sim = arena.load_text('''
... world:
...   size: [8, 4]
...   obstacles: [{type: rect, center: [4, 3], size: [0.2, 2]}]
... robots:
...   - {name: cam, pose: [1, 2, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1},
...      sensors: [{type: fov, range: 6, fov_deg: 90}]}}
...   - {name: near, pose: [3, 2, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
...   - {name: hidden, pose: [6, 3, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
... ''')
>>> seen = sim.robots[0].sensors[0].reading
>>> seen.names, seen.visible.tolist(), seen.ranges.round(6).tolist()[0]
(('near', 'hidden'), [True, False], 2.0)
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from shapely.geometry import Point

from ..config.registry import SENSORS
from ..config.schema import Bool, Field, ListOf, Mapping, Number, Str
from .base import Sensor, common_fields
from .raycast import MOVABLE, ROBOT

__all__ = ["FOVSensor", "Detections"]


class Detections(NamedTuple):
    """What a ``fov`` sensor saw: one row per possible target, in a fixed order.

    ``visible[i]`` tells whether target ``i`` was detected; then ``ranges[i]`` [m] and
    ``bearings[i]`` [rad, body frame of the mount, counter-clockwise] locate its centre and
    ``positions[i]`` is that point in the world frame (all NaN when not visible).
    ``kinds[i]`` is ``"object"`` or ``"robot"``, ``tags[i]`` the object's tag or the robot's team.
    """

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    tags: tuple[str | None, ...]
    visible: np.ndarray
    ranges: np.ndarray
    bearings: np.ndarray
    positions: np.ndarray
    range_max: float


NOISE = Mapping({
    "range": Field(Number(ge=0, le="1 km"), 0.0, "[m] std of each detection's range error"),
    "bearing_deg": Field(Number(ge=0, le="360 deg"), 0.0, "std of each detection's bearing error"),
    "miss": Field(Number(ge=0, le=1), 0.0, "probability a visible target is not reported"),
}, name="fov noise")

SCHEMA = Mapping({
    **common_fields(10.0),
    "range": Field(Number(gt=0, le="10 km"), 5.0, "[m] the farthest centre it detects"),
    "fov_deg": Field(Number(gt=0, le=360), 90.0, "field of view centred on the mount heading"),
    "robots": Field(Bool(), True, "detect the other robots"),
    "tags": Field(ListOf(Str()), None, "detect only movable or moving obstacles with these tags; default all"),
    "noise": Field(NOISE, {"range": 0.0, "bearing": 0.0, "miss": 0.0}),
}, name="fov sensor")

#: the side rays aim this far out across a target's angular half-width (inside its outline)
SIDE = 0.8


@SENSORS.register("fov", SCHEMA)
class FOVSensor(Sensor):
    """Reading: :class:`Detections`, limited by range, field of view and occlusion."""

    def __init__(self, name, params, rng) -> None:
        super().__init__(name, params, rng)
        self.range = float(params.get("range", 5.0))
        self.fov = float(params.get("fov", math.radians(90.0)))
        noise = params.get("noise") or {}
        self.sigma_range = float(noise.get("range", 0.0))
        self.sigma_bearing = float(noise.get("bearing", 0.0))
        self.miss = float(noise.get("miss", 0.0))
        self._targets: list[tuple[int, int, float]] | None = None   # (ray kind, id, radius)

    def _select(self, frame: Any) -> None:
        tags = self.params.get("tags")
        movables = frame.world.movables
        objects = [i for i, m in enumerate(movables) if tags is None or m.tag in tags]
        robots = ([i for i in range(len(frame.robot_names)) if i != self.index]
                  if self.params.get("robots", True) else [])
        self._objects, self._robots = objects, robots
        self._names = tuple(movables[i].name for i in objects) + tuple(frame.robot_names[i] for i in robots)
        self._kinds = ("object",) * len(objects) + ("robot",) * len(robots)
        self._tags = tuple(movables[i].tag for i in objects) + tuple(frame.robot_teams[i] for i in robots)
        radii = [_inner_radius(movables[i]) for i in objects] + [frame.robot_radii[i] for i in robots]
        kinds = [MOVABLE] * len(objects) + [ROBOT] * len(robots)
        self._targets = list(zip(kinds, objects + robots, radii))

    def sample(self, frame: Any) -> Detections:
        if self._targets is None:
            self._select(frame)
        n = len(self._targets)
        x, y, th = self.mount_pose(frame)
        centres = np.array([frame.movable_poses[i][:2] for i in self._objects]
                           + [frame.poses[i][:2] for i in self._robots], dtype=np.float64).reshape(n, 2)
        rel = centres - (x, y)
        dist = np.hypot(rel[:, 0], rel[:, 1])
        bearing = np.array([_wrap(math.atan2(dy, dx) - th) for dx, dy in rel.tolist()]).reshape(n)
        candidate = (dist <= self.range) & (np.abs(bearing) <= 0.5 * self.fov) & (dist > 0.0)
        visible = np.zeros(n, dtype=bool)
        rows = np.nonzero(candidate)[0]
        if len(rows):
            visible[rows] = self._unoccluded(frame, (x, y), rel[rows], dist[rows], rows)
        # noise: one draw per target and kind every sample, so the stream does not depend on what is seen
        e_range = self.rng.standard_normal(n) * self.sigma_range if self.sigma_range else np.zeros(n)
        e_bearing = self.rng.standard_normal(n) * self.sigma_bearing if self.sigma_bearing else np.zeros(n)
        if self.miss:
            visible &= self.rng.random(n) >= self.miss
        ranges = np.where(visible, np.maximum(dist + e_range, 0.0), np.nan)
        bearings = np.where(visible, bearing + e_bearing, np.nan)
        world = th + bearings
        positions = np.column_stack([x + ranges * np.cos(world), y + ranges * np.sin(world)])
        return Detections(self._names, self._kinds, self._tags, visible, ranges, bearings, positions, self.range)

    def _unoccluded(self, frame: Any, origin: tuple[float, float], rel: np.ndarray, dist: np.ndarray,
                    rows: np.ndarray) -> np.ndarray:
        """Whether any of three rays to each target (centre, either side) reaches it first."""
        radius = np.array([self._targets[r][2] for r in rows.tolist()])
        half = np.arcsin(np.clip(SIDE * radius / np.maximum(dist, 1e-12), 0.0, 1.0))
        base = np.arctan2(rel[:, 1], rel[:, 0])
        angles = np.column_stack([base, base - half, base + half]).reshape(-1)
        directions = np.column_stack([np.cos(angles), np.sin(angles)])
        reach = np.repeat(dist + radius, 3)
        hits = frame.cast(origin, directions, reach, exclude_robot=self.index)
        kind = np.repeat([self._targets[r][0] for r in rows.tolist()], 3)
        ident = np.repeat([self._targets[r][1] for r in rows.tolist()], 3)
        seen = (hits.kinds == kind) & (hits.ids == ident)
        return seen.reshape(-1, 3).any(axis=1)


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _inner_radius(movable: Any) -> float:
    """The distance from a movable or moving obstacle's centre to its outline."""
    circle = movable.shape.circle()
    if circle is not None:
        return float(circle[2])
    return float(movable.local_polygon.exterior.distance(Point(0.0, 0.0)))
