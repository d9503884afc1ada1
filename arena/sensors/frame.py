"""The sensing frame: what every sensor reads in one step, built once per step.

After each physics step the simulation reads every robot's pose once and hands the
sensors one :class:`SensingFrame`: the time, the step, the robots' poses and, built on
first use that step and then shared by every sensor, the moving geometry (robots and
movable objects at their poses, spatially indexed) and the movable objects' poses.
Sensors read the world through the frame only (and their own robot's body, drive and
contacts, which are the sensor's hardware); they never reach back into the simulation.

Ray casts through :meth:`SensingFrame.cast` see the static map, the movable objects and
every robot but the caster's own; the moving geometry is indexed in a bucket grid, so a
ray's cost does not grow with the number of robots, and the hits are bit for bit those
of testing every robot and object (see :mod:`arena.sensors.raycast`). Range sensors
(:class:`~arena.sensors.range.RangeSensor`: lidar, sonar, IR) get their readings from
:meth:`SensingFrame.reading`: on the first request in a step the frame reads every range
sensor due that step, in groups of one class and ray count: each group's rays built at
once, cast in one batched call, their noise and limits applied at once, so the per-sensor
overhead is paid once per group. Other sensors with rays (anything with ``rays(frame)``,
``range_max`` and ``index``) get their hits from :meth:`SensingFrame.hits`, cast in one
batch too.

>>> import arena
>>> sim = arena.load_text('''
... world: {size: [4, 4]}
... robots:
...   - {name: a, pose: [1, 2, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
...   - {name: b, pose: [3, 2, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
... ''')
>>> frame = sim.frame
>>> frame.t, frame.poses[1]
(0.0, (3.0, 2.0, 0.0))
>>> hits = frame.cast([1.0, 2.0], [[1.0, 0.0], [-1.0, 0.0]], 5.0, exclude_robot=0)
>>> hits.ranges.round(9).tolist()      # robot b's near side; the wall behind a
[1.8, 1.0]
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from .group import SensorGroup, fixed
from .raycast import _EMPTY_DYNAMIC, Bodies, Dynamic, RayCaster, RayHits, movable_poses, raycaster

if TYPE_CHECKING:  # pragma: no cover
    from ..world import World

__all__ = ["SensingFrame"]

#: rays per batched cast of one group of range sensors (the compiled kernel builds a scan's
#: rays itself, so a group's only large array is its ranges: big groups save kernel calls)
GROUP_RAYS = 1 << 18
_MISSING = object()


class SensingFrame:
    """One step's view of the world for the sensors.

    Built once per simulation by the simulation (``sim.frame``) and refreshed by
    :meth:`update` after every physics step.

    Attributes:
        world: the :class:`~arena.world.World` (static map, movable objects' names and tags).
        t: simulated time [s] of this frame.
        step: physics steps taken so far.
        poses: ``poses[i]`` is robot ``i``'s ``(x, y, theta)`` this step (robot index order).
        robot_names, robot_teams, robot_radii: per robot index, fixed for the run.
    """

    def __init__(self, world: "World", robots: Sequence[Any]) -> None:
        """``robots``: the simulation's robots; the frame reads their ``index``, ``name``,
        ``team``, pymunk ``shape`` and ``sensors`` (fixed for the run), never their state."""
        self.world = world
        #: the range sensors (``rays``), batched by :meth:`hits`
        self._ray_sensors = [s for r in robots for s in r.sensors if callable(getattr(s, "rays", None))]
        self._batch: dict[int, RayHits] = {}
        self._readings: dict[int, Any] = {}
        #: the groups of the range sensors due in a step, by which sensors are due
        self._plans: dict[bytes, tuple[list[SensorGroup], list[Any]]] = {}
        self._batch_serial = -1
        self.robot_names: tuple[str, ...] = tuple(r.name for r in robots)
        self.robot_teams: tuple[str | None, ...] = tuple(getattr(r, "team", None) for r in robots)
        #: each robot's inscribed radius (centre to outline) [m]
        self.robot_radii: tuple[float, ...] = tuple(float(getattr(r, "inner_radius", 0.0)) for r in robots)
        self._robots = tuple(robots)
        self.t = 0.0
        self.step = 0
        self.poses: list[tuple[float, float, float]] = []
        self._bodies: Bodies | None = None
        self._n_movables = -1
        self._serial = 0                 # counts updates: what was derived in an earlier frame is stale
        self._movable_poses: list[tuple[float, float, float]] = []
        self._movable_serial = -1
        self._caster: RayCaster | None = None   # the caster the frame's dynamic geometry was indexed for
        self._dynamic: Dynamic | None = None
        self._dynamic_serial = -1

    def update(self, t: float, step: int, poses: list[tuple[float, float, float]]) -> None:
        """Start a new frame: time, step and the robots' poses (read once, after physics).
        What is derived from them is rebuilt on first use in the new frame."""
        self.t = t
        self.step = step
        self.poses = poses
        self._serial += 1

    # what the sensors read ---------------------------------------------------------------------
    @property
    def caster(self) -> RayCaster:
        """The world's ray caster (static map preprocessed once per world)."""
        return raycaster(self.world)

    @property
    def movable_poses(self) -> list[tuple[float, float, float]]:
        """``(x, y, theta)`` of every movable object (``world.movables`` order), read once per frame."""
        if self._movable_serial != self._serial:
            self._movable_poses = movable_poses(self.world.movables)
            self._movable_serial = self._serial
        return self._movable_poses

    @property
    def dynamic(self) -> Dynamic:
        """The movable objects' and robots' geometry at this frame's poses, indexed for
        ray casting; built on first use in each frame."""
        if self._dynamic_serial != self._serial or self._dynamic is None:
            self._caster = caster = self.caster
            if self._bodies is None or self._n_movables != len(self.world.movables):   # objects added
                self._bodies = Bodies(self.world.movables, self._robots)
                self._n_movables = len(self.world.movables)
            geometry = self._bodies.geometry(self.movable_poses + self.poses)
            self._dynamic = caster.index(geometry, bodies=self._bodies.n_bodies)
            self._dynamic_serial = self._serial
        return self._dynamic

    def cast(self, origins: Any, directions: Any, max_range: Any, exclude_robot: Any = -1) -> RayHits:
        """Cast rays against the static map, the movable objects and the robots (all but
        ``exclude_robot``, an index, scalar or per ray); see
        :meth:`~arena.sensors.raycast.RayCaster.cast` for the arguments and result."""
        dynamic = self.dynamic
        return self._caster.cast(origins, directions, max_range, exclude_robot, dynamic=dynamic)  # type: ignore[union-attr]

    def reading(self, sensor: Any) -> Any:
        """``sensor``'s reading (a :class:`~arena.sensors.range.RangeSensor`'s): from this
        step's batch of every range sensor due now (each entry serves one sample), else read
        alone (a group of one: the same reading)."""
        if self._batch_serial != self._serial:
            self._cast_due()
        reading = self._readings.pop(id(sensor), _MISSING)
        if reading is _MISSING:
            reading = self._read([sensor])[0]
        return reading

    def hits(self, sensor: Any) -> RayHits:
        """The hits of ``sensor.rays(self)`` (up to ``sensor.range_max``, ignoring robot
        ``sensor.index``): for a sensor with rays that is not a range sensor, from this step's
        batch of those due now (each entry serves one sample); else cast alone."""
        if self._batch_serial != self._serial:
            self._cast_due()
        hits = self._batch.pop(id(sensor), None)
        if hits is None:
            origins, directions = sensor.rays(self)
            return self.cast(origins, directions, sensor.range_max, sensor.index)
        return hits

    def _moving(self) -> tuple[RayCaster, Dynamic]:
        """The caster and the moving geometry a batch is cast against."""
        if len(self._robots) == 1 and not self.world.movables:
            # every ray here ignores the one robot, the only moving body: nothing moving to see
            return self.caster, _EMPTY_DYNAMIC
        dynamic = self.dynamic
        return self._caster, dynamic  # type: ignore[return-value]

    def _read(self, sensors: Sequence[Any]) -> list[Any]:
        """The readings of range sensors of one ``batch_key``: rays, one cast, readings."""
        cls = type(sensors[0])
        origins, directions = cls.rays_of(sensors, self)
        caster, dynamic = self._moving()
        reach, robots = fixed(sensors, "reach", lambda: (np.array([s.range_max for s in sensors]),
                                                         np.array([s.index for s in sensors], dtype=np.int64)))
        hits = caster.cast_scans(origins, directions, sensors[0].ray_count, reach, robots, dynamic,
                                 detail=cls.hit_detail)
        return cls.readings_of(sensors, hits)

    def _cast_due(self) -> None:
        self._batch_serial = self._serial
        self._batch = {}
        self._readings = {}
        step = self.step
        due = bytes(step % s.period_steps == 0 for s in self._ray_sensors)
        plan = self._plans.get(due)
        if plan is None:
            plan = self._plan([s for s, d in zip(self._ray_sensors, due) if d])
            if len(self._plans) >= 64:     # many sampling patterns (rates): keep the cache small
                self._plans.clear()
            self._plans[due] = plan
        groups, others = plan
        for group in groups:
            self._readings.update(zip(map(id, group), self._read(group)))
        if others:
            casts = []
            for sensor in others:
                origins, directions = sensor.rays(self)
                casts.append((origins, directions, sensor.range_max, sensor.index))
            caster, dynamic = self._moving()
            hits = [caster.cast(*casts[0], dynamic=dynamic)] if len(casts) == 1 else caster.cast_many(casts, dynamic)
            self._batch = {id(sensor): h for sensor, h in zip(others, hits)}

    @staticmethod
    def _plan(due: list[Any]) -> tuple[list[SensorGroup], list[Any]]:
        """The due range sensors in groups of one ``batch_key`` of at most ``GROUP_RAYS`` rays,
        and the other sensors with rays."""
        by_key: dict[Any, list[Any]] = {}
        others = []
        for sensor in due:
            if hasattr(sensor, "readings_of"):
                by_key.setdefault(sensor.batch_key(), []).append(sensor)
            else:
                others.append(sensor)
        groups = []
        for members in by_key.values():
            size = max(1, GROUP_RAYS // max(members[0].ray_count, 1))
            groups.extend(SensorGroup(members[a:a + size]) for a in range(0, len(members), size))
        return groups, others

    def robot_pose_array(self) -> np.ndarray:
        """The robots' poses as an ``(N, 3)`` array (a new array each call)."""
        return np.array(self.poses, dtype=np.float64).reshape(-1, 3)
